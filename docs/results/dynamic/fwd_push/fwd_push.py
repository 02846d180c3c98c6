"""Fore-aft pushes split by their direction: a policy's successes under forward pushes (along the walk)
and backward ones, at impulses from 0.3 N s to the hard cell's 1.55 N s.

The episodes are the envelope's `push_fore_aft` axis (`eval.envelope.episode_setup`: flat ground, 20 s,
one push of the impulse at a random time in 2-10 s, its sign drawn by the seed), seeds 0-19 at every
impulse, so every policy meets the same pushes (9 forward, 11 backward). Success as everywhere: no fall
and >= 0.2 m.

    python docs/results/dynamic/fwd_push/fwd_push.py    # from the checkout's root; writes here
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from biped_slope_env.eval.envelope import episode_setup
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
POLICIES = (
    "cop",
    "models/dynamic",
    "docs/results/dynamic/push25/s1/model",
    "docs/results/dynamic/wide25/s1/model",
    "docs/results/dynamic/clock25/s1/model",
    "docs/results/dynamic/limit25/s1/model",
)
IMPULSES = (0.3, 0.45, 0.6, 0.9, 1.2, 1.55)  # [N s]
SEEDS = range(20)


def main(policies: tuple[str, ...] = POLICIES) -> None:
    rows = []
    for policy in policies:
        for impulse in IMPULSES:
            tasks = []
            for seed in SEEDS:
                slope, cross, kwargs, options = episode_setup("push_fore_aft", impulse, seed)
                tasks.append(Task(policy, slope, cross, seed, kwargs, options))
            recs = run_tasks(tasks, 20.0, 0.2, workers=2, desc=f"{policy} {impulse:g} N s")
            for name, sign in (("forward", 1.0), ("backward", -1.0)):
                part = [r for r in recs if sign * r["randomization"]["push_impulse"][0] > 0.0]
                rows.append(
                    {
                        "policy": policy,
                        "impulse_ns": impulse,
                        "direction": name,
                        "episodes": len(part),
                        "successes": sum(r["success"] for r in part),
                        "falls": sum(r["fell"] for r in part),
                        "seeds_failed": [r["seed"] for r in part if not r["success"]],
                    }
                )
            print(rows[-2], rows[-1], sep="\n", flush=True)
    record = {"command": command_line(), "versions": versions(), "rows": rows}
    (HERE / "fwd_push.json").write_text(json.dumps(record, indent=1) + "\n")
    cells = {(r["policy"], r["impulse_ns"], r["direction"]): r for r in rows}
    lines = [
        "| policy | " + " | ".join(f"{j:g} N s fwd / back" for j in IMPULSES) + " |",
        "|---|" + "---|" * len(IMPULSES),
    ]
    for policy in policies:
        parts = []
        for j in IMPULSES:
            f, b = cells[(policy, j, "forward")], cells[(policy, j, "backward")]
            parts.append(f"{f['successes']}/{f['episodes']} / {b['successes']}/{b['episodes']}")
        lines.append(f"| `{policy}` | " + " | ".join(parts) + " |")
    (HERE / "fwd_push.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(tuple(sys.argv[1:]) or POLICIES)
