"""Uniform random actions, as a policy with the SB3 ``predict`` API (the soak job's load)."""

from __future__ import annotations

import numpy as np

from biped_slope_env.model import constants as C


class RandomPolicy:
    """Actions uniform in [-1, 1], a row of 6 per observation, from ``rng`` (or a generator seeded by
    ``seed``): the same seed and the same sequence of calls give the same actions. One generator serves
    every row, so an episode's actions depend on the episodes run beside it and before it (unlike the
    other kinds' records, which depend on the episode's task alone)."""

    def __init__(self, rng: np.random.Generator | None = None, seed: int = 0):
        self.rng = rng if rng is not None else np.random.default_rng(seed)

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation)
        return self.rng.uniform(-1.0, 1.0, (*obs.shape[:-1], C.N_ACTUATORS)), state
