"""A saved model with every drive's motor strength (torque constant) scaled by one factor: 3 seeds of 20 s
at 0.15 m/s on flat ground per factor (the protocol of finetune/motor_strength.py, models/dynamic);
prints the episodes and writes them to OUT. Run from the checkout's root:
    python docs/results/dynamic/motor_strength.py MODEL_FOLDER OUT.json
"""

import json
import sys
from pathlib import Path

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env.policies import make_policy
from biped_slope_env.provenance import command_line, versions

if len(sys.argv) != 3:
    sys.exit("usage: python docs/results/dynamic/motor_strength.py MODEL_FOLDER OUT.json")
MODEL, OUT = sys.argv[1], Path(sys.argv[2])
policy = make_policy(MODEL)
rows = []
for s in (0.8, 0.85, 0.9, 1.1):
    for seed in range(3):
        env = policy.make_env(
            randomization={"motor_strength": [s, s]},
            randomization_share=1.0,
            command_speed_range=(0.15, 0.15),
            max_episode_steps=2000,
        )
        obs, _ = env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
        steps, done = 0, False
        while not done:
            obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
            steps += 1
            done = terminated or truncated
        rows.append(
            {
                "motor_strength": s,
                "seed": seed,
                "seconds": steps * env.unwrapped.dt,
                "fell": bool(terminated),
                "distance_m": float(info["distance"]),
            }
        )
        env.close()
        print(rows[-1], flush=True)
meta = {"model": MODEL, "command": command_line(), "versions": versions()}
OUT.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
