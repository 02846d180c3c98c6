"""Slope curriculum: the wrapper owns the slope ranges, so training can widen them between episodes."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.envs.biped_slope_gait_v0 import MAX_COMMAND_MPS
from biped_slope_env.envs.biped_slope_v0 import check_range
from biped_slope_env.validation import check_int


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

    passes_action = True  # the action goes down unchanged (the vector engine may step by phases)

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


class CommandCurriculum(gym.Wrapper):
    """A curriculum on the policy's own success, per env, over slope, cross slope and commanded speed.

    After legged_gym's terrain curriculum (Rudin et al., 2022). Each env has its own level ``k`` in
    ``[0, levels - 1]``; at level k (``f = k / (levels - 1)``, 0 with one level) an episode draws

    - the slope uniformly from ``+-(slope_start + f (slope_max - slope_start))`` [deg],
    - the cross slope from ``+-(cross_start + f (cross_max - cross_start))`` [deg],
    - the commanded speed from ``[command_min, command_start + f (command_max - command_start)]`` [m/s],

    and passes them as reset options. When an episode ends the env's level moves on its result:

    - **promoted** when it did not fall and walked at least ``promote_ratio`` of the commanded distance
      (``v_cmd`` times the episode's duration);
    - **demoted** when it fell or walked less than ``demote_ratio`` of it;
    - otherwise kept.

    A share ``random_share`` of the episodes goes to a level drawn uniformly instead (their results
    move nothing), so that the easy levels are not forgotten. Episodes that the env randomised
    (``info["randomization"]`` at reset; see ``randomization_share``) move nothing either unless
    ``count_randomized``: the level measures slope and command, and a shove or a weak motor that fells
    the robot says nothing about those. The env must be ``BipedSlopeGait-v0`` with
    a ``command_speed_range`` (the wrapper's command draws replace it). Draws come from the wrapper's own
    generator, seeded by ``reset(seed=...)``. ``curriculum_level`` is the env's level, and
    ``episode_level`` that of the running episode; ``set_curriculum_level(k)`` restores a level (resume).
    """

    passes_action = True  # the action goes down unchanged (the vector engine may step by phases)

    def __init__(
        self,
        env: gym.Env,
        levels: int = 10,
        slope_start_deg: float = 5.0,
        slope_max_deg: float = 15.0,
        cross_start_deg: float = 0.0,
        cross_max_deg: float = 10.0,
        command_min_mps: float = 0.02,
        command_start_mps: float = 0.035,
        command_max_mps: float = 0.08,
        promote_ratio: float = 0.8,
        demote_ratio: float = 0.5,
        random_share: float = 0.2,
        count_randomized: bool = False,
    ):
        super().__init__(env)
        self.count_randomized = bool(count_randomized)
        if getattr(env.unwrapped, "command_speed_range", None) is None:
            raise ValueError(
                "CommandCurriculum needs an env with a commanded speed: BipedSlopeGait-v0 with "
                "command_speed_range=(lo, hi)"
            )
        check_int("levels", levels, 1)
        if not (0 <= slope_start_deg <= slope_max_deg <= 30 and 0 <= cross_start_deg <= cross_max_deg <= 30):
            raise ValueError("curriculum angles need 0 <= start <= max <= 30 degrees")
        if not 0 <= command_min_mps <= command_start_mps <= command_max_mps <= MAX_COMMAND_MPS:
            raise ValueError(
                "curriculum commands need 0 <= command_min <= command_start <= command_max <= "
                f"{MAX_COMMAND_MPS} m/s"
            )
        if not 0 <= demote_ratio <= promote_ratio:
            raise ValueError(f"need 0 <= demote_ratio <= promote_ratio, got {demote_ratio}, {promote_ratio}")
        if not 0 <= random_share <= 1:
            raise ValueError(f"random_share must lie in [0, 1], got {random_share}")
        self.levels = levels
        self._slope = (slope_start_deg, slope_max_deg)
        self._cross = (cross_start_deg, cross_max_deg)
        self._command = (command_min_mps, command_start_mps, command_max_mps)
        self.promote_ratio, self.demote_ratio, self.random_share = promote_ratio, demote_ratio, random_share
        self._rng = np.random.default_rng()
        self.curriculum_level = 0
        self.episode_level = 0
        self._counts = False  # whether the running episode's result moves the level
        self._steps = 0

    def level_ranges(self, k: int) -> tuple[float, float, tuple[float, float]]:
        """(slope bound, cross bound [deg], command range [m/s]) of level ``k``."""
        f = k / (self.levels - 1) if self.levels > 1 else 0.0
        s = self._slope[0] + f * (self._slope[1] - self._slope[0])
        c = self._cross[0] + f * (self._cross[1] - self._cross[0])
        lo, start, top = self._command
        return s, c, (lo, start + f * (top - start))

    def set_curriculum_level(self, k: int) -> None:
        self.curriculum_level = int(np.clip(int(k), 0, self.levels - 1))

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        rng = self._rng
        options = dict(options or {})
        if rng.random() < self.random_share:
            k, self._counts = int(rng.integers(self.levels)), False
        else:
            k, self._counts = self.curriculum_level, True
        self.episode_level = k
        s, c, (lo, hi) = self.level_ranges(k)
        draws = (("slope_deg", -s, s), ("cross_slope_deg", -c, c), ("command_speed_mps", lo, hi))
        for key, a, b in draws:
            v = (
                float(rng.uniform(a, b)) if a < b else a
            )  # drawn always: the stream does not depend on options
            options.setdefault(key, v)
        self._steps = 0
        obs, info = self.env.reset(seed=seed, options=options)
        if info.get("randomization") is not None and not self.count_randomized:
            self._counts = False
        info["curriculum_level"] = k
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._steps += 1
        if (terminated or truncated) and self._counts:
            base = self.env.unwrapped
            need = base.command_speed_mps * self._steps * base.dt
            walked = float(info.get("distance", 0.0))
            if terminated or (need > 0 and walked < self.demote_ratio * need):
                self.curriculum_level = max(0, self.curriculum_level - 1)
            elif walked >= self.promote_ratio * need and info.get("truncation_reason") is None:
                self.curriculum_level = min(self.levels - 1, self.curriculum_level + 1)
        info["curriculum_level"] = self.episode_level
        return obs, reward, terminated, truncated, info
