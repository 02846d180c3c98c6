"""The randomised draws that `models/dynamic` loses at 0.25 m/s (seeds 4, 5 and 7 of
`../governor25/s1/rand_0.25.md`), each with one term of its draw set back to nominal: which term alone
would save it. The same draw (every randomisation term on, the default ranges, the episode's seed) on
-5, 0 and +5 deg, 20 s; the term is reset after the reset's draw, before the first step (the model's
values re-applied, `mj_setConst` included; latency and push through the env's perturbations).

    python docs/results/dynamic/launch_ramp/ablate.py    # from the checkout's root; writes here
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from biped_slope_env.eval.runner import build_policy
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
SEEDS, SLOPES, STEPS = (4, 5, 7), (-5.0, 0.0, 5.0), 2000


def _strength(s, p):
    s.motor_strength[:] = 1.0


def _latency(s, p):
    p.actions.reset(0, len(s.motor_strength))
    p.active = p.push_at >= 0


def _push(s, p):
    p.push_at = -1
    p.active = p.actions.latency > 0


def _mass(s, p):
    s.mass_scale[:] = 1.0


def _com(s, p):
    s.com_offset[:] = 0.0


def _damping(s, p):
    s.joint_damping_scale[:] = 1.0


def _friction(s, p):
    s.friction = float(p.model_rand.friction[0])


TERMS = {
    "none": None,
    "motor_strength": _strength,
    "action_latency": _latency,
    "push": _push,
    "mass_scale": _mass,
    "com_offset": _com,
    "joint_damping_scale": _damping,
    "friction": _friction,
}


def main() -> None:
    env, policy = build_policy("models/dynamic", {"randomization": "default", "command_speed_mps": 0.25})
    u = env.unwrapped
    rows = []
    for seed in SEEDS:
        for term, edit in TERMS.items():
            for slope in SLOPES:
                obs, info = env.reset(seed=seed, options={"slope_deg": slope, "cross_slope_deg": 0.0})
                p = u.perturbations
                if edit is not None:
                    edit(p.sample, p)
                    p.model_rand.apply(p.sample)
                fell_at = None
                for t in range(STEPS):
                    obs, _, terminated, _, info = env.step(policy.predict(obs)[0])
                    if terminated:
                        fell_at = round((t + 1) * u.dt, 2)
                        break
                rows.append(
                    {
                        "seed": seed,
                        "nominal": term,
                        "slope_deg": slope,
                        "fell_at_s": fell_at,
                        "distance_m": float(info["distance"]),
                    }
                )
            print(seed, term, [r["fell_at_s"] for r in rows[-len(SLOPES) :]], flush=True)
    draws = {}
    for seed in SEEDS:
        env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
        s = u.perturbations.sample
        draws[seed] = {
            "motor_strength": np.round(s.motor_strength, 3).tolist(),
            "mass_scale": np.round(s.mass_scale, 3).tolist(),
            "joint_damping_scale": np.round(s.joint_damping_scale, 2).tolist(),
            "action_latency": s.action_latency,
            "friction": round(s.friction, 3),
        }
    record = {"command": command_line(), "versions": versions(), "draws": draws, "rows": rows}
    (HERE / "ablate.json").write_text(json.dumps(record, indent=1) + "\n")
    lines = [
        "| seed | term set to nominal | " + " | ".join(f"{s:+g}°" for s in SLOPES) + " |",
        "|---|---|" + "---|" * len(SLOPES),
    ]
    for seed in SEEDS:
        for term in TERMS:
            cells = [r for r in rows if r["seed"] == seed and r["nominal"] == term]
            lines.append(
                f"| {seed} | {term} | "
                + " | ".join(
                    "walks" if r["fell_at_s"] is None else f"falls {r['fell_at_s']} s" for r in cells
                )
                + " |"
            )
    (HERE / "ablate.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
