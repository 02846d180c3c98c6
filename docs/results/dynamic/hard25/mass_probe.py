"""Both robots heavier all over: `models/dynamic` and `hard25/s1` (trained with one mass factor for every
body, 0.85-1.85x) at 1.3, 1.5, 1.6 and the hard cell's 1.75x, commanded 0 and 0.25 m/s on flat ground,
3 seeds of 10 s: whether each falls and when, and the distance it walked.

    python docs/results/dynamic/hard25/mass_probe.py   # from the root (about a minute); writes here
"""

from __future__ import annotations

import json
from pathlib import Path

from biped_slope_env.eval.runner import build_policy
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
MODELS = {"models/dynamic": "models/dynamic", "hard25/s1": str(HERE / "s1" / "model")}
COMMANDS, SCALES, SEEDS, STEPS = (0.0, 0.25), (1.3, 1.5, 1.6, 1.75), range(3), 1000


def main() -> None:
    rows = []
    for name, path in MODELS.items():
        for v in COMMANDS:
            for scale in SCALES:
                kw = {"randomization": {"mass_scale": [scale, scale]}, "command_speed_mps": v}
                env, policy = build_policy(path, kw)
                for seed in SEEDS:
                    obs, _ = env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
                    fell_at = None
                    for t in range(STEPS):
                        obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
                        if terminated:
                            fell_at = round((t + 1) * env.unwrapped.dt, 2)
                            break
                    rows.append(
                        {
                            "model": name,
                            "command_mps": v,
                            "mass_scale": scale,
                            "seed": seed,
                            "fell_at_s": fell_at,
                            "distance_m": round(float(info["distance"]), 3),
                        }
                    )
                env.close()
                print(name, v, scale, [r["fell_at_s"] for r in rows[-len(SEEDS) :]], flush=True)
    (HERE / "mass_probe.json").write_text(
        json.dumps({"command": command_line(), "versions": versions(), "rows": rows}, indent=1) + "\n"
    )
    lines = [
        "| model | command [m/s] | "
        + " | ".join(f"{s:g}x: falls (at [s]), distance [m]" for s in SCALES)
        + " |",
        "|---|---|" + "---|" * len(SCALES),
    ]
    for name in MODELS:
        for v in COMMANDS:
            cells = []
            for scale in SCALES:
                c = [
                    r
                    for r in rows
                    if r["model"] == name and r["command_mps"] == v and r["mass_scale"] == scale
                ]
                falls = [r["fell_at_s"] for r in c if r["fell_at_s"] is not None]
                at = f" ({min(falls):g}-{max(falls):g})" if falls else ""
                dist = ", ".join(f"{r['distance_m']:.2f}" for r in c)
                cells.append(f"{len(falls)}/{len(c)}{at}, {dist}")
            lines.append(f"| `{name}` | {v:g} | " + " | ".join(cells) + " |")
    (HERE / "mass_probe.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
