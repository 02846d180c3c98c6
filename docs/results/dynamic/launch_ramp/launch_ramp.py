"""models/dynamic with every randomisation term on at its top command (0.25 m/s), with the command's
launch ramp (`command_ramp_s`, 1 s by default and in training) at 1, 2 and 3 s: whether a gentler launch
saves the draws that fall in it (seeds 4 and 5 tip over 1.5-2.7 s in, both with the left ankle-pitch
drive at 0.82-0.84 strength; ../governor25/s1/rand_0.25.md).

    python docs/results/dynamic/launch_ramp/launch_ramp.py    # from the checkout's root; writes here
"""

from __future__ import annotations

import json
from pathlib import Path

from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.provenance import versions

HERE = Path(__file__).resolve().parent
SLOPES, SEEDS, RAMPS = (-5.0, 0.0, 5.0), range(8), (1.0, 2.0, 3.0)


def main() -> None:
    rows = []
    for ramp in RAMPS:
        kw = {"randomization": "default", "command_speed_mps": 0.25, "command_ramp_s": ramp}
        tasks = [Task("models/dynamic", s, 0.0, k, kw) for s in SLOPES for k in SEEDS]
        recs = run_tasks(tasks, 20.0, 0.2, workers=2, desc=f"ramp {ramp:g} s")
        rows.append(
            {
                "command_ramp_s": ramp,
                "episodes": len(recs),
                "successes": sum(r["success"] for r in recs),
                "failed": [[r["slope_deg"], r["seed"]] for r in recs if not r["success"]],
                "mean_speed_mps": sum(r["mean_speed_mps"] for r in recs) / len(recs),
            }
        )
    record = {"versions": versions(), "rows": rows}
    (HERE / "launch_ramp.json").write_text(json.dumps(record, indent=1) + "\n")
    lines = [
        "| launch ramp [s] | successes | failed (slope, seed) | mean speed [cm/s] |",
        "|---|---|---|---|",
        *(
            f"| {r['command_ramp_s']:g} | {r['successes']}/{r['episodes']} | "
            f"{', '.join(f'({s:g}, {k})' for s, k in r['failed'])} | {100 * r['mean_speed_mps']:.2f} |"
            for r in rows
        ),
    ]
    (HERE / "launch_ramp.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
