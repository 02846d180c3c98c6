"""Slope curriculum: the wrapper owns the slope ranges, so training can widen them between episodes."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.envs.biped_slope_v0 import check_range


class SlopeCurriculum(gym.Wrapper):
    """Draws each episode's slope and cross slope from ranges that can change during training.

    At every ``reset`` without explicit ``slope_deg`` / ``cross_slope_deg`` options, the wrapper draws
    them uniformly from its current ranges and passes them to the env as reset options (so the env's own
    ``slope_range_deg`` / ``cross_slope_range_deg`` are not used). ``set_slope_ranges`` changes the
    ranges for the following episodes; with a VecEnv, call it through
    ``venv.env_method("set_slope_ranges", slope, cross)``. The draws come from the wrapper's own
    generator, seeded by ``reset(seed=...)``.

    On ramps (``terrain="ramps"``) the slope range is the range of the segments' gradients: the wrapper
    sets it on the env (``set_ranges``) and leaves the profile to the env's draw (from the env's
    generator, seeded by the same reset seed), passing only the cross slope.
    """

    def __init__(
        self,
        env: gym.Env,
        slope_range_deg: tuple[float, float] = (-5.0, 5.0),
        cross_slope_range_deg: tuple[float, float] = (0.0, 0.0),
    ):
        super().__init__(env)
        self._rng = np.random.default_rng()
        self.set_slope_ranges(slope_range_deg, cross_slope_range_deg)

    def set_slope_ranges(self, slope_range_deg: Any, cross_slope_range_deg: Any) -> None:
        """Ranges [deg] for the next episodes; ValueError if a range is not (low <= high) within +-30."""
        self._slope_range = check_range("slope_range_deg", slope_range_deg)
        self._cross_range = check_range("cross_slope_range_deg", cross_slope_range_deg)

    def get_slope_ranges(self) -> tuple[tuple[float, float], tuple[float, float]]:
        return self._slope_range, self._cross_range

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        options = dict(options or {})
        draws = [("slope_deg", self._slope_range), ("cross_slope_deg", self._cross_range)]
        base = self.env.unwrapped
        if "profile" in options:  # the profile sets the gradients
            draws = draws[1:]
        elif getattr(base, "terrain_kind", "plane") == "ramps" and "slope_deg" not in options:
            base.set_ranges(slope_range_deg=self._slope_range)
            draws = draws[1:]
        for key, (lo, hi) in draws:
            if key not in options:
                options[key] = float(self._rng.uniform(lo, hi)) if lo < hi else lo
        return self.env.reset(seed=seed, options=options)
