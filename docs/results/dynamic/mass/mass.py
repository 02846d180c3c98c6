"""`models/dynamic` with every body's mass scaled by one factor (1.4, 1.6 and the hard cell's 1.75) at
commands of 0, 0.1 and 0.25 m/s on flat ground, 3 seeds of 20 s each: whether it falls, when, and the share
of control steps each drive spends at its peak torque (the current limit).

    python docs/results/dynamic/mass/mass.py    # from the checkout's root; writes here
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from biped_slope_env.eval.runner import build_policy
from biped_slope_env.model import constants as C
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
COMMANDS, SCALES, SEEDS, STEPS = (0.0, 0.1, 0.25), (1.4, 1.6, 1.75), range(3), 2000


def main() -> None:
    rows = []
    for v in COMMANDS:
        for scale in SCALES:
            kw = {"randomization": {"mass_scale": [scale, scale]}, "command_speed_mps": v}
            env, policy = build_policy("models/dynamic", kw)
            u = env.unwrapped
            limit = u.model.actuator_forcerange[:, 1] * (1.0 - 1e-9)
            for seed in SEEDS:
                obs, _ = env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
                at_limit, fell_at = np.zeros(C.N_ACTUATORS), None
                for t in range(STEPS):
                    obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
                    at_limit += np.abs(u.data.actuator_force) >= limit
                    if terminated:
                        fell_at = round((t + 1) * u.dt, 2)
                        break
                rows.append(
                    {
                        "command_mps": v,
                        "mass_scale": scale,
                        "seed": seed,
                        "fell_at_s": fell_at,
                        "at_peak_torque_share": dict(
                            zip(C.ACTUATORS, np.round(at_limit / (t + 1), 3).tolist(), strict=True)
                        ),
                    }
                )
            env.close()
            print(v, scale, [r["fell_at_s"] for r in rows[-len(SEEDS) :]], flush=True)
    (HERE / "mass.json").write_text(
        json.dumps({"command": command_line(), "versions": versions(), "rows": rows}, indent=1) + "\n"
    )
    lines = [
        "| command [m/s] | mass x | falls (at [s]) | at peak torque: hip sway, ankle pitch L, R |",
        "|---|---|---|---|",
    ]
    for v in COMMANDS:
        for scale in SCALES:
            cell = [r for r in rows if r["command_mps"] == v and r["mass_scale"] == scale]
            falls = [r["fell_at_s"] for r in cell if r["fell_at_s"] is not None]
            share = np.mean([[r["at_peak_torque_share"][a] for a in C.ACTUATORS] for r in cell], axis=0)
            lines.append(
                f"| {v:g} | {scale:g} | {len(falls)}/{len(cell)}"
                + (f" ({min(falls):g}-{max(falls):g})" if falls else "")
                + f" | {share[1]:.2f}, {share[2]:.2f}, {share[4]:.2f} |"
            )
    (HERE / "mass.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
