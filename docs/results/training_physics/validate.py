"""A cheaper training physics against the default one: the analytic gait and `models/dynamic` on the
quick benchmark's grid (slopes -15...15 deg at cross slope 0 and cross slopes +-10 deg at 0, seeds 0-6,
20 s) at each physics setting, and the physics' cost per control step while `models/dynamic` walks.

    python docs/results/training_physics/validate.py   (from the checkout's root; about 10 minutes)

Writes validate.json and validate.md beside this file. A setting is the env's `timestep` [s] and
`frame_skip` (their product, the 10 ms control period, is kept).
"""

from __future__ import annotations

import json
import math
import statistics
import sys
import time
from pathlib import Path

import biped_slope_env  # noqa: F401
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.experiments.benchmark import QUICK, grid_cells
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
SETTINGS = {  # name: env kwargs
    "default (1 ms x 10)": {},
    "2 ms x 5": {"timestep": 0.002, "frame_skip": 5},
    "2.5 ms x 4": {"timestep": 0.0025, "frame_skip": 4},
    "5 ms x 2": {"timestep": 0.005, "frame_skip": 2},
}
POLICIES = ("cop", "models/dynamic")


def physics_cost(kwargs: dict, steps: int = 1500) -> float:
    """us of the physics phase per control step while models/dynamic walks flat ground (seed 0)."""
    policy = make_policy("models/dynamic")
    env = policy.make_env(**kwargs)
    base = env.unwrapped
    obs, _ = env.reset(seed=0)
    t_phys, n = 0.0, 0
    for _ in range(steps):
        action = policy.predict(obs, deterministic=True)[0]
        base.before_physics(action)
        t0 = time.perf_counter()
        base.physics()
        t_phys += time.perf_counter() - t0
        obs, _, term, trunc, _ = base.after_physics()
        n += 1
        if term or trunc:
            obs, _ = env.reset()
    env.close()
    return 1e6 * t_phys / n


def main() -> None:
    cells = grid_cells(QUICK.slopes, QUICK.cross_slopes)
    seconds, distance = QUICK.seconds, default_success_distance(QUICK.seconds)
    out = {
        "command": command_line(sys.argv),
        "versions": versions(),
        "grid": [list(c) for c in cells],
        "seeds": QUICK.seeds,
        "seconds": seconds,
        "settings": {},
    }
    for name, kw in SETTINGS.items():
        tasks = [
            Task(p, s, c, seed, dict(kw)) for p in POLICIES for s, c in cells for seed in range(QUICK.seeds)
        ]
        t0 = time.perf_counter()
        records = run_tasks(tasks, seconds, distance, workers=2, desc=name)
        wall = time.perf_counter() - t0
        rows = {}
        for p in POLICIES:
            for s, c in cells:
                rs = [
                    r
                    for t, r in zip(tasks, records, strict=True)
                    if t.policy == p and (t.slope_deg, t.cross_slope_deg) == (s, c)
                ]
                rows[f"{p} {s:g}/{c:g}"] = {
                    "falls": sum(bool(r["fell"]) for r in rs),
                    "speed_mps": statistics.mean(r["mean_speed_mps"] for r in rs),
                }
        out["settings"][name] = {"env_kwargs": kw, "cells": rows, "wall_s": wall}
        print(name, f"{wall:.0f} s", flush=True)
    costs = {name: [] for name in SETTINGS}
    for _ in range(3):  # the settings in turn, so that the machine's load hits them alike
        for name, kw in SETTINGS.items():
            costs[name].append(physics_cost(kw))
    for name, c in costs.items():
        out["settings"][name]["physics_us"] = min(c)
        print(name, f"physics {min(c):.1f} us per control step (fastest of 3 in turn)")
    ref = out["settings"]["default (1 ms x 10)"]
    for st in out["settings"].values():
        for p in POLICIES:
            keys = [k for k in st["cells"] if k.startswith(p + " ")]
            ratios = [st["cells"][k]["speed_mps"] / ref["cells"][k]["speed_mps"] for k in keys]
            st[p] = {
                "falls": sum(st["cells"][k]["falls"] for k in keys),
                "speed_ratio_geomean": math.exp(statistics.mean(map(math.log, ratios))),
                "speed_ratio_min": min(ratios),
                "speed_ratio_max": max(ratios),
            }
        st["cost_over_default"] = st["physics_us"] / ref["physics_us"]
    (HERE / "validate.json").write_text(json.dumps(out, indent=1))
    lines = [
        "# A cheaper training physics against the default",
        "",
        f"`{out['command']}`; {', '.join(f'{k} {v}' for k, v in out['versions'].items())}.",
        "",
        f"The quick grid ({len(cells)} cells, seeds 0-{QUICK.seeds - 1}, {seconds:g} s): falls of "
        f"{len(cells) * QUICK.seeds} per policy; each cell's mean speed over the default physics' "
        "(geometric mean over the cells, and the extremes); the physics phase's cost per control step "
        "while `models/dynamic` walks (fastest of 3 runs of 1,500 steps, the settings in turn), over the "
        "default's.",
        "",
        "| physics | cost | cop falls | cop speed ratio (min-max) | dynamic falls | dynamic speed ratio "
        "(min-max) |",
        "|---|---|---|---|---|---|",
    ]
    for name, st in out["settings"].items():
        c, d = st["cop"], st["models/dynamic"]
        lines.append(
            f"| {name} | {st['cost_over_default']:.2f} | {c['falls']} | {c['speed_ratio_geomean']:.3f} "
            f"({c['speed_ratio_min']:.3f}-{c['speed_ratio_max']:.3f}) | {d['falls']} | "
            f"{d['speed_ratio_geomean']:.3f} ({d['speed_ratio_min']:.3f}-{d['speed_ratio_max']:.3f}) |"
        )
    (HERE / "validate.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
