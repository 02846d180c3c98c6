"""``biped-slope demo``: a few episodes on random slopes, one line of figures per episode.

The default policy is the paper's CoP-feedback walking gait; ``hold`` (a joint hold) and ``zero`` (no
torque) show the robot's passive behaviour. The episodes run on the one episode runner
(:func:`~biped_slope_env.eval.runner.run_episodes`); :class:`DemoLines` prints them.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.runner import NO_TIME_LIMIT, Episode, EpisodeHooks, run_episodes
from biped_slope_env.model import constants as C
from biped_slope_env.policies.registry import make_policy, resolve


class DemoLines(EpisodeHooks):
    """One row (and one printed line) per episode: seed, slope, steps, return, distance, the load cells'
    total over the robot's weight, the CoP's lateral position, the end."""

    HEADER = (
        f"{'ep':>3} {'seed':>5} {'slope':>7} {'steps':>6} {'return':>8} {'distance':>9} "
        f"{'load/weight':>11} {'cop_y':>7} end"
    )

    def __init__(self, steps: int):
        self.steps = steps
        self.rows: list[dict[str, Any]] = []
        self.weight = C.TOTAL_MASS * C.GRAVITY

    def on_reset(self, ep: Episode, obs: np.ndarray, info: dict[str, Any]) -> None:
        self.obs, self.end = obs.copy(), "time limit"

    def before_step(self, ep: Episode, obs: np.ndarray, action: np.ndarray) -> bool:
        return ep.t < self.steps  # (the runner takes one step at least; a demo of 0 steps takes none)

    def on_step(self, ep: Episode, obs, action, reward, terminated, truncated, info) -> None:
        self.obs = obs.copy()
        if terminated or truncated:
            self.end = info["termination_reason"] or info["truncation_reason"]

    def on_end(self, ep: Episode, record: dict[str, Any]) -> None:
        info, t, ret = ep.info, record["steps"], record["return"]
        ratio = self.obs[C.OBS_LOAD_CELLS].sum() / self.weight
        row = dict(
            episode=ep.job,
            seed=ep.seed,
            slope_deg=info["slope_deg"],
            steps=t,
            ret=ret,
            distance=info["distance"],
            load_ratio=ratio,
            cop_y=float(info["cop"][1]) if info["cop_valid"] else None,
            end=self.end,
        )
        self.rows.append(row)
        cop_mm = "-" if row["cop_y"] is None else f"{row['cop_y'] * 1000:5.1f}"
        print(
            f"{ep.job:>3} {ep.seed:>5} {row['slope_deg']:>6.2f}° {t:>6} {ret:>8.2f} {row['distance']:>8.4f}m "
            f"{ratio:>11.3f} {cop_mm:>5}mm {self.end}"
        )


def run_demo(
    policy: str = "cop", episodes: int = 3, seconds: float = 5.0, seed: int = 0
) -> list[dict[str, Any]]:
    """The ``demo`` job: ``episodes`` episodes on slopes the env draws; prints one line per episode.

    Args:
        policy: a policy of the registry: cop (the paper's CoP feedback; walks), hold, zero, random, a
            shipped model's name or a saved model's folder (run on the env it was trained on)
        episodes: number of episodes
        seconds: episode length [s]
        seed: seed of the first episode

    Returns:
        One row per episode (the printed figures).

    Raises:
        UsageError: a bad argument (the message names what is allowed).
    """
    if episodes < 1 or not math.isfinite(seconds) or seconds <= 0:
        raise UsageError(f"episodes must be >= 1 and seconds > 0, got {episodes}, {seconds}")
    spec = resolve(policy)  # UsageError naming the allowed specs
    if spec.kind.saved:
        pi = make_policy(spec)
        env = pi.make_env(max_episode_steps=NO_TIME_LIMIT)
    else:
        env = gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT)
        pi = make_policy(spec, env)
    steps = int(round(seconds / env.unwrapped.dt))
    lines = DemoLines(steps)
    print(DemoLines.HEADER)
    jobs = [(None, 0.0, seed + ep, {}) for ep in range(episodes)]
    run_episodes([env], pi, jobs, max(steps, 1), 0.0, hooks=lines)
    env.close()
    return lines.rows
