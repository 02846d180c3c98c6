"""How much friction each gait asks of the floor: on 10 deg uphill (the hard cells' friction axis,
`eval/envelope.FRICTION_SLOPE_DEG`) with the nominal friction, the ratio |F_t| / F_n of the floor's force on
each foot that carries at least a tenth of the body's weight, per control step; then the same episodes at
the hard cell's friction coefficient, 0.236, where the robot slips. `cop`, and `models/dynamic` at
commands of 0.1 and 0.25 m/s; 3 seeds of 20 s each (nominal otherwise).

    python docs/results/dynamic/friction/friction.py    # from the checkout's root; writes here

A foot slips where the ratio it needs passes the coefficient; the gravity of the slope alone asks
tan(10 deg) = 0.176 of the whole robot.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import mujoco
import numpy as np

from biped_slope_env.eval.envelope import FRICTION_SLOPE_DEG
from biped_slope_env.eval.hard import CELLS
from biped_slope_env.eval.runner import build_policy
from biped_slope_env.model import constants as C
from biped_slope_env.provenance import command_line, versions

HERE = Path(__file__).resolve().parent
MU = next(c.value for c in CELLS if c.axis == "friction_uphill")
CASES = (("cop", None), ("models/dynamic", 0.1), ("models/dynamic", 0.25))
SEEDS, STEPS = range(3), 2000


def foot_ratios(
    model: mujoco.MjModel, data: mujoco.MjData, feet: tuple[int, int], weight: float
) -> list[float]:
    """|F_t| / F_n of the floor's force on each foot that carries >= weight / 10 (contact frame: the floor's
    normal first)."""
    f6 = np.zeros(6)
    total = {b: np.zeros(3) for b in feet}
    for k in range(data.ncon):
        c = data.contact[k]
        body = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])} & set(feet)
        if not body:
            continue
        mujoco.mj_contactForce(model, data, k, f6)
        total[body.pop()] += f6[:3]  # normal, t1, t2: every foot-floor contact shares the floor's frame
    return [math.hypot(f[1], f[2]) / f[0] for f in total.values() if f[0] >= 0.1 * weight]


def episode(policy_name: str, command: float | None, friction: float | None, seed: int) -> dict:
    kw = {} if command is None else {"command_speed_mps": command}
    if friction is not None:
        kw["randomization"] = {"friction": [friction, friction]}
    env, policy = build_policy(policy_name, kw)
    u = env.unwrapped
    feet = (
        mujoco.mj_name2id(u.model, mujoco.mjtObj.mjOBJ_BODY, C.FOOT_L),
        mujoco.mj_name2id(u.model, mujoco.mjtObj.mjOBJ_BODY, C.FOOT_R),
    )
    weight = float(u.model.body_subtreemass[1]) * 9.81
    obs, _ = env.reset(seed=seed, options={"slope_deg": FRICTION_SLOPE_DEG, "cross_slope_deg": 0.0})
    ratios, fell, distance = [], False, 0.0
    for _ in range(STEPS):
        obs, _, terminated, _, info = env.step(policy.predict(obs, deterministic=True)[0])
        ratios += foot_ratios(u.model, u.data, feet, weight)
        distance = info["distance"]
        if terminated:
            fell = True
            break
    env.close()
    r = np.array(ratios)
    return {
        "policy": policy_name,
        "command_mps": command,
        "friction": friction,
        "seed": seed,
        "fell": fell,
        "distance_m": round(distance, 4),
        "ratio_p50": float(np.percentile(r, 50)),
        "ratio_p95": float(np.percentile(r, 95)),
        "share_over_mu": float(np.mean(r > MU)),
    }


def main() -> None:
    rows = []
    for name, v in CASES:
        for friction in (None, MU):
            for seed in SEEDS:
                rows.append(episode(name, v, friction, seed))
                print(rows[-1], flush=True)
    (HERE / "friction.json").write_text(
        json.dumps({"command": command_line(), "versions": versions(), "mu": MU, "rows": rows}, indent=1)
        + "\n"
    )
    lines = [
        f"| policy | command [m/s] | friction | falls | distance [m] | foot's friction ratio, median / 95th "
        f"percentile | loaded foot-steps over {MU:.3f} |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, v in CASES:
        for friction in (None, MU):
            cell = [
                r for r in rows if r["policy"] == name and r["command_mps"] == v and r["friction"] == friction
            ]
            fric = "nominal" if friction is None else f"{friction:.3f}"
            p50, p95 = (np.mean([r[k] for r in cell]) for k in ("ratio_p50", "ratio_p95"))
            over = 100 * np.mean([r["share_over_mu"] for r in cell])
            distances = ", ".join(f"{r['distance_m']:.2f}" for r in cell)
            falls = f"{sum(r['fell'] for r in cell)}/{len(cell)}"
            lines.append(
                f"| `{name}` | {'-' if v is None else v} | {fric} | {falls} | {distances} "
                f"| {p50:.3f} / {p95:.3f} | {over:.0f} % |"
            )
    (HERE / "friction.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
