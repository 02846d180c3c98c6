"""The learned policies at equal env steps, on the benchmark's grid and hard cells: a table from the
committed benchmark's records (docs/results/benchmark/benchmark.json), this folder's evaluations of
configs/ppo_loco.yaml's seed-2 run (models/dynamic_base/seed2) at 1.0 M steps (grid*.json, hard/) and
those of the runs in EVALUATED (../protocol.sh). Run by make.sh."""

import json
import math
import sys
from pathlib import Path

from biped_slope_env.eval.stats import cell_speed_ratios, paired_speed_ratio
from biped_slope_env.training.saved_policy import total_steps

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[3]
LOCO = "BipedSlopeLoco-v0 (joint targets, gait clock)"
ONE_M = "dynamic (seed 2, 1.0 M)"
# Runs evaluated outside the benchmark: label -> (folder with grid.json, grid_cross.json and hard/, the
# model's folder, its env). A folder not yet made is left out.
BASE = "dynamic's base (seed 1, configs/ppo_loco.yaml)"
EVALUATED = {
    ONE_M: (HERE, HERE / "dynamic_1M", LOCO),
    BASE: (HERE.parent / "cross" / "base", ROOT / "models/dynamic_base/seed1", LOCO),
    "limit cost 0.3, curriculum to +-15/+-10 deg (seed 0)": (
        HERE.parent / "limit_wide",
        HERE.parent / "limit_wide" / "model",
        LOCO,
    ),
    "dynamic + reference gait (seed 0)": (
        HERE.parent / "imitation",
        HERE.parent / "imitation" / "model",
        LOCO + " + imitation of cop's stride",
    ),
}
EVALUATED = {k: v for k, v in EVALUATED.items() if (v[0] / "grid.json").is_file()}
bench = json.loads((ROOT / "docs/results/benchmark/benchmark.json").read_text())
key = ("slope_deg", "cross_slope_deg", "seed")
episodes = list(bench["episodes"])
hard_eps = list(bench["hard"]["episodes"])
for label, (folder, _, _) in EVALUATED.items():
    for f in ("grid.json", "grid_cross.json"):
        episodes += [{**r, "policy": label} for r in json.loads((folder / f).read_text())["episodes"]]
    hard = json.loads((folder / "hard" / "hard.json").read_text())["episodes"]
    hard_eps += [{**r, "policy": label} for r in hard if r["policy"] != "cop"]
cop = {tuple(r[k] for k in key): r for r in episodes if r["policy"] == "cop"}


steps = {
    label: total_steps(ROOT / spec, ROOT)
    for label, spec in bench["meta"]["policies"].items()
    if spec.startswith("models/")
}
envs = {
    "residual": "BipedSlopeResidual-v0 (residual on cop)",
    "scratch": "BipedSlope-v0 (torques, from scratch)",
    "fast": "BipedSlopeGait-v0 (gait modulation + residual, the PMTG route)",
    "dynamic": LOCO + ", fine-tuned on the grid's full ranges (configs/ppo_loco_cross.yaml)",
}
for label, (_, model, env) in EVALUATED.items():
    steps[label] = total_steps(model, ROOT)
    envs[label] = env
rows = []
order = [
    "residual",
    "scratch",
    ONE_M,
    "fast",
    BASE,
    "dynamic",
    *(k for k in EVALUATED if k not in (ONE_M, BASE)),
]
for label in (k for k in order if k in envs):
    rs = [r for r in episodes if r["policy"] == label]
    both = [(r, cop[tuple(r[k] for k in key)]) for r in rs]
    walked = [(r, c) for r, c in both if not r["fell"] and not c["fell"]]
    ratio = paired_speed_ratio(
        [r["mean_speed_mps"] for r, _ in walked], [c["mean_speed_mps"] for _, c in walked]
    )
    per_cell = list(cell_speed_ratios(both).values())
    geo = math.exp(sum(math.log(x) for x in per_cell) / len(per_cell)) if per_cell else None
    h = [r for r in hard_eps if r["policy"] == label]
    rows.append(
        {
            "policy": label,
            "env": envs[label],
            "steps": steps[label],
            "grid_success": sum(r["success"] for r in rs),
            "grid_falls": sum(r["fell"] for r in rs),
            "grid_n": len(rs),
            "ratio": ratio["ratio"],
            "ratio_ci": ratio["ci"],
            "ratio_geomean_cells": geo,
            "cells_walked": len(per_cell),
            "hard_success": sum(r["success"] for r in h),
            "hard_n": len(h),
        }
    )
(HERE / "table.json").write_text(json.dumps({"rows": rows, "versions": bench["meta"]["versions"]}, indent=1))
lines = [
    "| policy | env (action) | env steps | grid: success / falls (of 63) | speed / cop, paired [95 % CI] | "
    "geometric mean over cells walked | hard cells (of 160) |",
    "|---|---|---|---|---|---|---|",
]


def x(v):
    return "-" if v is None else f"{v:.2f}x"


for r in rows:
    ci = r["ratio_ci"]
    ratio = x(r["ratio"]) + ("" if ci[0] is None else f" [{ci[0]:.2f}, {ci[1]:.2f}]")
    lines.append(
        f"| {r['policy']} | {r['env']} | {r['steps'] / 1e6:.2f} M | "
        f"{r['grid_success']} / {r['grid_falls']} | "
        f"{ratio} | {x(r['ratio_geomean_cells'])} ({r['cells_walked']} of 9) | {r['hard_success']} |"
    )
(HERE / "table.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines), file=sys.stdout)
