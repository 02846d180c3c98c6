"""``biped-slope demo``: a few episodes on random slopes, one line of figures per episode.

The default policy is the paper's CoP-feedback walking gait; ``hold`` (a joint hold) and ``zero`` (no
torque) show the robot's passive behaviour.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env.model import constants as C
from biped_slope_env.training.policies import make_policy


def run_demo(policy: str = "cop", episodes: int = 3, seconds: float = 5.0, seed: int = 0) -> list[dict]:
    if episodes < 1 or not math.isfinite(seconds) or seconds <= 0:
        raise ValueError(f"episodes must be >= 1 and seconds > 0, got {episodes}, {seconds}")
    env = gym.make("BipedSlope-v0", max_episode_steps=None)
    steps = int(round(seconds / env.unwrapped.dt))
    if policy not in ("cop", "hold", "zero"):
        raise ValueError(f"policy must be cop, hold or zero, got {policy!r}")
    pi = make_policy(policy, env)
    rows = []
    print(
        f"{'ep':>3} {'seed':>5} {'slope':>7} {'steps':>6} {'return':>8} {'distance':>9} "
        f"{'load/weight':>11} {'cop_y':>7} end"
    )
    for ep in range(episodes):
        obs, info = env.reset(seed=seed + ep)
        ret, t, end, ratio = 0.0, 0, "time limit", np.nan
        weight = C.TOTAL_MASS * C.GRAVITY
        for t in range(1, steps + 1):
            action = pi.predict(obs, episode_start=[t == 1])[0]
            obs, r, term, trunc, info = env.step(action)
            ret += r
            if term or trunc:
                end = info["termination_reason"] or info["truncation_reason"]
                break
        ratio = obs[C.OBS_LOAD_CELLS].sum() / weight
        row = dict(
            episode=ep,
            seed=seed + ep,
            slope_deg=info["slope_deg"],
            steps=t,
            ret=ret,
            distance=info["distance"],
            load_ratio=ratio,
            cop_y=float(info["cop"][1]),
            end=end,
        )
        rows.append(row)
        print(
            f"{ep:>3} {seed + ep:>5} {row['slope_deg']:>6.2f}° {t:>6} {ret:>8.2f} {row['distance']:>8.4f}m "
            f"{ratio:>11.3f} {row['cop_y'] * 1000:>5.1f}mm {end}"
        )
    env.close()
    return rows
