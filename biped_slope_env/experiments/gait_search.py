"""``biped-slope gait-search``: the fastest hand-tunable ``GaitConfig`` that never falls on the grid.

    biped-slope gait-search [--candidates 40] [--seeds 2] [--finalists 3] [--seed 0] [--workers 2]
                            [--out DIR]

A random search over the timing and geometry of the analytic gait (:data:`SPACE`: shift, lift, swing
and landing times, step angle, clearance), the gains and everything else as they are. The speed it
reports is the ceiling a hand-tuned gait reaches on these drives: the bar a learned gait has to beat.

1. **Screen.** Each candidate walks the benchmark's grid of cells (-15…15° along, cross ±10°) with
   ``--seeds`` episodes of 20 s per cell, on seeds 1000… (disjoint from the benchmark's 0…6); so does
   the paper's ``GaitConfig`` on the same episodes. A candidate that falls anywhere is out; the rest
   are ranked by the geometric mean over the cells of their mean speed over the paper gait's.
2. **Check.** The best ``--finalists`` in that order, until one passes: the benchmark's own grid
   (7 seeds per cell, 20 s, seeds 0…6) with no fall, and two 10-minute walks (0° and +10°, from 25 °C)
   with every winding below the data sheet's 125 °C. The first to pass is the result (its speed ratio
   on the benchmark grid is the one reported).

Writes ``gait_search.json`` (every candidate, its cells and episodes' summary, the finalists' checks,
the command and versions) and ``gait_search.md``. The winner is committed by hand as
``biped_slope_env.control.gait.GAITS["fast"]`` (the ``cop_fast`` policy), not as the default gait.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, replace
from pathlib import Path
from typing import Annotated, Any

import numpy as np
import tyro

from biped_slope_env.control.gait import GaitConfig
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.distributed import parallel_map
from biped_slope_env.eval.outputs import output_folder, write_files
from biped_slope_env.eval.runner import EPISODE_BATCH, NO_TIME_LIMIT, run_episodes
from biped_slope_env.model import motor
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions
from biped_slope_env.validation import check_int

# The benchmark's quick grid (experiments/benchmark.py): slopes along at cross 0, then cross slopes.
GRID = [(s, 0.0) for s in (-15.0, -10.0, -5.0, 0.0, 5.0, 10.0, 15.0)] + [(0.0, -10.0), (0.0, 10.0)]
GRID_SEEDS = 7  # the benchmark's quick grid
SCREEN_SEED = 1000  # first seed of the screen (the benchmark's are 0..6)
SECONDS = 20.0
THERMAL_SLOPES = (0.0, 10.0)
THERMAL_SECONDS = 600.0

# The search space: (field, low, high), drawn uniformly; the paper's GaitConfig lies inside it.
SPACE = (
    ("t_shift", 0.4, 0.8),
    ("t_lift", 0.2, 0.35),
    ("t_clear", 0.1, 0.2),
    ("t_swing", 0.25, 0.5),
    ("t_land", 0.1, 0.2),
    ("step_angle", 0.10, 0.17),
    ("clearance", 0.010, 0.018),
)


def candidates(n: int, seed: int) -> list[GaitConfig]:
    """``n`` GaitConfigs drawn from :data:`SPACE` (a lift no shorter than its clearing time)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        v = {name: float(rng.uniform(lo, hi)) for name, lo, hi in SPACE}
        v["t_lift"] = max(v["t_lift"], v["t_clear"])
        out.append(replace(GaitConfig(), **v))
    return out


def walk(
    gait: dict[str, float], jobs: list[tuple[float, float, int]], seconds: float
) -> list[dict[str, Any]]:
    """Episodes ``(slope, cross, seed)`` of ``CoPWalkingPolicy`` with this gait, 8 side by side."""
    import gymnasium as gym

    cfg = GaitConfig(**gait)
    n = min(EPISODE_BATCH, len(jobs))
    envs = [gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT) for _ in range(n)]
    try:
        policy = make_policy("cop", envs[0], gait=cfg)
        steps = int(round(seconds / envs[0].unwrapped.dt))
        recs = run_episodes(envs, policy, [(s, c, k, None) for s, c, k in jobs], steps, 0.01 * seconds)
    finally:
        for e in envs:
            e.close()
    keep = ("slope_deg", "cross_slope_deg", "seed", "end_reason", "mean_speed_mps", "winding_temp_max_c")
    # A fall, or a divergence: anything but the full episode fails.
    return [{**{k: r[k] for k in keep}, "failed": r["end_reason"] != "time_limit"} for r in recs]


def _cell_speeds(recs: list[dict[str, Any]]) -> dict[tuple[float, float], float]:
    by: dict[tuple[float, float], list[float]] = {}
    for r in recs:
        by.setdefault((r["slope_deg"], r["cross_slope_deg"]), []).append(r["mean_speed_mps"])
    return {k: float(np.mean(v)) for k, v in by.items()}


def speed_ratio(recs: list[dict[str, Any]], base: list[dict[str, Any]]) -> tuple[float, float]:
    """(geometric mean, worst) over the cells of the mean speed over the base's on the same episodes."""
    a, b = _cell_speeds(recs), _cell_speeds(base)
    ratios = [max(a[k] / b[k], 1e-6) for k in b]  # a fall can walk backwards: no log of a negative
    return float(math.exp(np.mean(np.log(ratios)))), float(min(ratios))


def _screened(configs: list[GaitConfig], results: list[list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """One row per candidate of the screen: its falls and its speed ratios to the first (the paper's)."""
    rows = []
    for i, (g, recs) in enumerate(zip(configs, results, strict=True)):
        geo, worst = speed_ratio(recs, results[0])
        falls = sum(r["failed"] for r in recs)
        rows.append(
            {
                "index": i,
                "gait": asdict(g),
                "falls": falls,
                "speed_ratio_geomean": geo,
                "speed_ratio_worst": worst,
            }
        )
    return rows


def _final_check(
    index: int, gait: dict[str, Any], grid: list, paper_grid: list[dict[str, Any]], workers: int
) -> dict[str, Any]:
    """A finalist on the full grid (against the paper's gait there) and the thermal walks; "passed" when
    it never falls and no winding reaches its limit."""
    thermal = [(s, 0.0, 0) for s in THERMAL_SLOPES]
    g_recs, t_recs = parallel_map(
        walk, [(gait, grid, SECONDS), (gait, thermal, THERMAL_SECONDS)], workers=workers, backend="auto"
    )
    geo, worst = speed_ratio(g_recs, paper_grid)
    hottest = max(t["winding_temp_max_c"] for t in t_recs)
    check = {
        "index": index,
        "grid_falls": sum(x["failed"] for x in g_recs),
        "grid_speed_ratio_geomean": geo,
        "grid_speed_ratio_worst": worst,
        "grid_cell_speeds_mps": {f"{s:g}/{c:g}": v for (s, c), v in _cell_speeds(g_recs).items()},
        "thermal_falls": sum(t["failed"] for t in t_recs),
        "thermal_speed_mps": [t["mean_speed_mps"] for t in t_recs],
        "hottest_winding_c": hottest,
    }
    check["passed"] = (
        check["grid_falls"] == 0 and check["thermal_falls"] == 0 and hottest < motor.T_WINDING_MAX
    )
    return check


def gait_search(
    candidates_n: Annotated[int, tyro.conf.arg(name="candidates")] = 40,
    seeds: int = 2,
    finalists: int = 3,
    seed: int = 0,
    workers: int = 2,
    out: str | Path | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The search (module docstring); returns the result and writes it to ``out``.

    Args:
        candidates_n: random GaitConfigs
        seeds: screening episodes per grid cell
        finalists: the best screened, checked in order
        seed: seed of the candidates' draw
        workers: local worker processes
        out: folder (default: a fresh runs/gait_search/<time>)
        argv: the command line, for the record (default: this process's)
    """
    for name, v, lo in (("candidates", candidates_n, 1), ("seeds", seeds, 1), ("finalists", finalists, 1)):
        check_int(name, v, lo)
    check_int("workers", workers, 1)
    folder = output_folder(out, "gait_search")
    configs = [GaitConfig(), *candidates(candidates_n, seed)]
    screen = [(s, c, SCREEN_SEED + k) for s, c in GRID for k in range(seeds)]
    results = parallel_map(
        walk, [(asdict(g), screen, SECONDS) for g in configs], workers=workers, backend="auto"
    )
    rows = _screened(configs, results)
    ranked = sorted((r for r in rows[1:] if r["falls"] == 0), key=lambda r: -r["speed_ratio_geomean"])
    grid = [(s, c, k) for s, c in GRID for k in range(GRID_SEEDS)]
    paper_grid = walk(asdict(GaitConfig()), grid, SECONDS)
    checks, winner = [], None
    for r in ranked[:finalists]:
        check = _final_check(r["index"], r["gait"], grid, paper_grid, workers)
        checks.append(check)
        if check["passed"]:
            winner = {**r, **check}
            break
    result = {
        "meta": {
            "candidates": candidates_n,
            "screen_seeds": seeds,
            "finalists": finalists,
            "seed": seed,
            "space": [list(s) for s in SPACE],
            "grid": GRID,
            "command": command_line(argv),
            "versions": versions(),
        },
        "paper_grid_cell_speeds_mps": {f"{s:g}/{c:g}": v for (s, c), v in _cell_speeds(paper_grid).items()},
        "candidates": rows,
        "checks": checks,
        "winner": winner,
    }
    write_files(result, markdown(result), folder / "gait_search.json", folder / "gait_search.md")
    print(markdown(result))
    print(f"wrote {folder}/gait_search.json, .md")
    return result


def markdown(res: dict[str, Any]) -> str:
    m = res["meta"]
    n_ok = sum(r["falls"] == 0 for r in res["candidates"][1:])
    lines = [
        "# The fastest GaitConfig that never falls on the grid",
        "",
        f"Command: `{m['command']}`",
        "",
        f"{m['candidates']} random GaitConfigs (the space in the JSON), screened on the benchmark's 9 cells "
        f"with {m['screen_seeds']} episodes of 20 s each (seeds from {SCREEN_SEED}): {n_ok} never fell. "
        f"The best {m['finalists']} by the geometric mean of their speed over the paper gait's were checked "
        "in order on the benchmark's grid (7 seeds, 20 s, no fall allowed) and on 10-minute walks on 0° and "
        "+10° (every winding below 125 °C).",
        "",
        "| candidate | screen: speed ratio (geo. mean / worst cell) | grid falls | grid: speed ratio | "
        "10-min walks: falls, hottest winding | passed |",
        "|---|---|---|---|---|---|",
    ]
    by_index = {r["index"]: r for r in res["candidates"]}
    for c in res["checks"]:
        r = by_index[c["index"]]
        lines.append(
            f"| {c['index']} | {r['speed_ratio_geomean']:.2f} / {r['speed_ratio_worst']:.2f} | "
            f"{c['grid_falls']}/63 | {c['grid_speed_ratio_geomean']:.2f} "
            f"(worst {c['grid_speed_ratio_worst']:.2f}) | "
            f"{c['thermal_falls']}, {c['hottest_winding_c']:.1f} °C | {'yes' if c['passed'] else 'no'} |"
        )
    w = res["winner"]
    lines.append("")
    if w is None:
        lines.append("No finalist passed: the paper's GaitConfig stays the fastest one checked.")
    else:
        changed = {k: round(v, 4) for k, v in w["gait"].items() if v != asdict(GaitConfig())[k]}
        lines += [
            f"**Winner: candidate {w['index']}**, {w['grid_speed_ratio_geomean']:.2f}x the paper gait's "
            "speed "
            f"(geometric mean over the grid's cells; worst cell {w['grid_speed_ratio_worst']:.2f}x), hottest "
            f"winding {w['hottest_winding_c']:.1f} °C in 10 minutes. Its fields that differ from the paper "
            f"GaitConfig: `{json.dumps(changed)}`.",
        ]
    return "\n".join(lines) + "\n"
