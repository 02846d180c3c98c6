"""The rows' after-physics phase (envs.rows: `BaseRows` for BipedSlope-v0, `ResidualRows` for
BipedSlopeResidual-v0) against each env's own, in the whole vector step: `BipedSlopeVecEnv` with 16 envs
(zero action; for the residual env a zero residual on the CoP gait, bench-speed's `cop_gait_in_env`; one
thread per usable core), measured by bench-speed's `measure_vector` with the rows on and off in alternate
runs, PAIRS pairs per env.

    python docs/results/vector/rows_ab.py        # writes rows_ab.json and rows_ab.md here

Each run's fraction of the physical limit is against the raw physics measured in that run, and its CPU
microseconds per env step against the raw CPU per control step, so each pair is a ratio on the machine
as it was during the pair; the medians over the pairs are the figures.
"""

from __future__ import annotations

import json
import os
import statistics
from pathlib import Path

from biped_slope_env.experiments.bench_speed.measure import measure_vector
from biped_slope_env.provenance import cpu, versions

HERE = Path(__file__).resolve().parent
PAIRS, SECONDS = 6, 3.0
KEYS = ("env_steps_per_s", "fraction_of_limit", "cpu_us_per_env_step", "raw_cpu_us_per_control_step")
CASES = {  # env: (measure_vector's kwargs, the rows' class)
    "BipedSlope-v0": ({}, "BaseRows"),
    "BipedSlopeResidual-v0": ({"env_id": "BipedSlopeResidual-v0", "residual_scale": 0.0}, "ResidualRows"),
}


def summarise(pairs: list[dict]) -> dict[str, float]:
    def med(fn) -> float:
        return statistics.median(fn(p) for p in pairs)

    return {
        "fraction_of_limit_rows": med(lambda p: p["rows"]["fraction_of_limit"]),
        "fraction_of_limit_env": med(lambda p: p["env"]["fraction_of_limit"]),
        "steps_per_s_rows_over_env": med(
            lambda p: p["rows"]["env_steps_per_s"] / p["env"]["env_steps_per_s"]
        ),
        # CPU per env step above the raw physics per control step [us]: the Python the step adds
        "overhead_cpu_us_rows": med(
            lambda p: p["rows"]["cpu_us_per_env_step"] - p["rows"]["raw_cpu_us_per_control_step"]
        ),
        "overhead_cpu_us_env": med(
            lambda p: p["env"]["cpu_us_per_env_step"] - p["env"]["raw_cpu_us_per_control_step"]
        ),
    }


def main() -> None:
    load_start = [round(x, 2) for x in os.getloadavg()]
    pairs: dict[str, list] = {name: [] for name in CASES}
    for k in range(PAIRS):
        for name, (kwargs, _) in CASES.items():
            order = (True, False) if k % 2 == 0 else (False, True)
            runs = {rows: measure_vector(SECONDS, rows=rows, **kwargs) for rows in order}
            pairs[name].append({("rows" if r else "env"): {key: runs[r][key] for key in KEYS} for r in runs})
    summary = {name: summarise(p) for name, p in pairs.items()}
    meta = {
        "command": "python docs/results/vector/rows_ab.py",
        "cpu": cpu(),
        "versions": versions(),
        "pairs": PAIRS,
        "seconds": SECONDS,
        "load_start": load_start,
        "load_end": [round(x, 2) for x in os.getloadavg()],
    }
    (HERE / "rows_ab.json").write_text(
        json.dumps({"meta": meta, "summary": summary, "pairs": pairs}, indent=1) + "\n"
    )
    lines = [
        "Made by `python docs/results/vector/rows_ab.py` (its docstring: what is measured).",
        f"{meta['cpu']}; load average at the start {load_start}, at the end {meta['load_end']}.",
        "",
        "| env | after-physics | fraction of the limit (median of pairs) | CPU us per env step above the raw "
        "physics | env steps/s, rows over each env's own (median of pairs) |",
        "|---|---|---|---|---|",
    ]
    for name, (_, rows_class) in CASES.items():
        s = summary[name]
        lines += [
            f"| {name} | rows (`{rows_class}`) | {s['fraction_of_limit_rows']:.3f} | "
            f"{s['overhead_cpu_us_rows']:.1f} | {s['steps_per_s_rows_over_env']:.3f} |",
            f"| {name} | each env's own | {s['fraction_of_limit_env']:.3f} | "
            f"{s['overhead_cpu_us_env']:.1f} | 1 |",
        ]
    (HERE / "rows_ab.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
