"""The training curricula, over the rows of a vector env or as a wrapper of one env.

Each curriculum is written once, as its state over ``n`` envs (rows: one entry per env, in arrays, and one
generator per env): :class:`SlopeRows` (each env's slope ranges) and :class:`CommandRows` (each env's own
level, legged_gym style). A vector env holds one for all its envs and calls it around each env's reset and
step (``vector.engine.ThreadedVecEnv``'s ``curriculum``: training's threaded vec env); the wrappers
:class:`SlopeCurriculum` and :class:`CommandCurriculum` are the same code with one row, for one env (any
other vec env, or a user's env). Both ways give the same draws and levels, bit for bit
(``tests/vector/test_phases.py``).

A curriculum's interface to its caller: ``reset_options(i, env, seed, options)`` (the options of row
``i``'s next reset; ``env`` its unwrapped env), ``after_reset(i, info)`` and ``after_step(i, env,
terminated, truncated, info)``. ``ROW_METHODS`` are the public methods that take the row first (a vector
env's ``env_method`` calls them for each index), ``ROW_ATTRS`` the per-row arrays (its ``get_attr``
reads row ``i``'s entry) and ``SHARED_ATTRS`` the attributes every row shares.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.envs.biped_slope_gait_v0 import MAX_COMMAND_MPS
from biped_slope_env.envs.biped_slope_v0 import check_range
from biped_slope_env.validation import check_int


class SlopeRows:
    """The slope curriculum of ``n`` envs: each draws its episodes' slope and cross slope uniformly from
    its ranges, which training widens between episodes (``set_slope_ranges``).

    At every reset without explicit ``slope_deg`` / ``cross_slope_deg`` options the row draws them from
    its ranges and passes them as reset options (so the env's own ``slope_range_deg`` /
    ``cross_slope_range_deg`` are not used), from its own generator, seeded by the reset's seed. On ramps
    (``terrain="ramps"``) the slope range is the range of the segments' gradients: the row sets it on the
    env (``set_ranges``) and leaves the profile to the env's draw (from the env's generator, seeded by the
    same reset seed), passing only the cross slope.
    """

    ROW_METHODS = ("set_slope_ranges", "get_slope_ranges")
    ROW_ATTRS: tuple[str, ...] = ()
    SHARED_ATTRS: tuple[str, ...] = ()

    def __init__(
        self,
        n: int,
        slope_range_deg: tuple[float, float] = (-5.0, 5.0),
        cross_slope_range_deg: tuple[float, float] = (0.0, 0.0),
    ):
        self.n = check_int("n", n, 1)
        self.rngs = [np.random.default_rng() for _ in range(self.n)]
        self.slope: list[tuple[float, float]] = [(0.0, 0.0)] * self.n
        self.cross: list[tuple[float, float]] = [(0.0, 0.0)] * self.n
        for i in range(self.n):
            self.set_slope_ranges(i, slope_range_deg, cross_slope_range_deg)

    def set_slope_ranges(self, i: int, slope_range_deg: Any, cross_slope_range_deg: Any) -> None:
        """Row ``i``'s ranges [deg] for its next episodes; ValueError if a range is not (low <= high)
        within +-30."""
        self.slope[i] = check_range("slope_range_deg", slope_range_deg)
        self.cross[i] = check_range("cross_slope_range_deg", cross_slope_range_deg)

    def get_slope_ranges(self, i: int) -> tuple[tuple[float, float], tuple[float, float]]:
        return self.slope[i], self.cross[i]

    def reset_options(self, i: int, env: Any, seed: int | None, options: dict[str, Any] | None) -> dict:
        if seed is not None:
            self.rngs[i] = np.random.default_rng(seed)
        options = dict(options or {})
        draws = [("slope_deg", self.slope[i]), ("cross_slope_deg", self.cross[i])]
        if "profile" in options:  # the profile sets the gradients
            draws = draws[1:]
        elif getattr(env, "terrain_kind", "plane") == "ramps" and "slope_deg" not in options:
            env.set_ranges(slope_range_deg=self.slope[i])
            draws = draws[1:]
        for key, (lo, hi) in draws:
            if key not in options:
                options[key] = float(self.rngs[i].uniform(lo, hi)) if lo < hi else lo
        return options

    def after_reset(self, i: int, info: dict[str, Any]) -> None:
        pass

    def after_step(self, i: int, env: Any, terminated: bool, truncated: bool, info: dict[str, Any]) -> None:
        pass


class CommandRows:
    """A curriculum on the policy's own success, per env, over slope, cross slope and commanded speed,
    for ``n`` envs: the arguments and rules of :class:`CommandCurriculum`, each env's level an entry of
    ``curriculum_level`` (and the running episode's of ``episode_level``)."""

    ROW_METHODS = ("set_curriculum_level",)
    ROW_ATTRS = ("curriculum_level", "episode_level")
    SHARED_ATTRS = ("levels", "promote_ratio", "demote_ratio", "random_share", "count_randomized")

    def __init__(
        self,
        n: int,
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
        self.n = check_int("n", n, 1)
        self.count_randomized = bool(count_randomized)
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
        self.rngs = [np.random.default_rng() for _ in range(self.n)]
        self.curriculum_level = np.zeros(self.n, dtype=np.int64)
        self.episode_level = np.zeros(self.n, dtype=np.int64)
        self.counts = np.zeros(self.n, dtype=bool)  # whether the running episode's result moves the level
        self.steps = np.zeros(self.n, dtype=np.int64)

    @staticmethod
    def check_env(env: gym.Env) -> None:
        """ValueError unless ``env`` has a commanded speed (the rows' command draws replace its range)."""
        if getattr(env.unwrapped, "command_speed_range", None) is None:
            raise ValueError(
                "CommandCurriculum needs an env with a commanded speed: BipedSlopeGait-v0 with "
                "command_speed_range=(lo, hi)"
            )

    def level_ranges(self, k: int) -> tuple[float, float, tuple[float, float]]:
        """(slope bound, cross bound [deg], command range [m/s]) of level ``k``."""
        f = k / (self.levels - 1) if self.levels > 1 else 0.0
        s = self._slope[0] + f * (self._slope[1] - self._slope[0])
        c = self._cross[0] + f * (self._cross[1] - self._cross[0])
        lo, start, top = self._command
        return s, c, (lo, start + f * (top - start))

    def set_curriculum_level(self, i: int, k: int) -> None:
        """Row ``i``'s level (a resumed run's), clipped to ``[0, levels - 1]``."""
        self.curriculum_level[i] = int(np.clip(int(k), 0, self.levels - 1))

    def reset_options(self, i: int, env: Any, seed: int | None, options: dict[str, Any] | None) -> dict:
        if seed is not None:
            self.rngs[i] = np.random.default_rng(seed)
        rng = self.rngs[i]
        options = dict(options or {})
        if rng.random() < self.random_share:
            k, counts = int(rng.integers(self.levels)), False
        else:
            k, counts = int(self.curriculum_level[i]), True
        self.episode_level[i], self.counts[i] = k, counts
        s, c, (lo, hi) = self.level_ranges(k)
        # On ramps the level's slope bound is the range of the segments' gradients, as SlopeRows': set on
        # the env, the profile left to its draw (a slope option would make the floor one plane).
        ramps = getattr(env, "terrain_kind", "plane") == "ramps" and "slope_deg" not in options
        if ramps and "profile" not in options:
            env.set_ranges(slope_range_deg=(-s, s))
        draws = (("slope_deg", -s, s), ("cross_slope_deg", -c, c), ("command_speed_mps", lo, hi))
        for key, a, b in draws:  # drawn always: the stream does not depend on the options
            value = float(rng.uniform(a, b)) if a < b else a
            if not (ramps and key == "slope_deg"):
                options.setdefault(key, value)
        self.steps[i] = 0
        return options

    def after_reset(self, i: int, info: dict[str, Any]) -> None:
        if info.get("randomization") is not None and not self.count_randomized:
            self.counts[i] = False
        info["curriculum_level"] = int(self.episode_level[i])

    def after_step(self, i: int, env: Any, terminated: bool, truncated: bool, info: dict[str, Any]) -> None:
        """Row ``i``'s step: at an episode's end its level moves on the result (where it counts)."""
        self.steps[i] += 1
        if (terminated or truncated) and self.counts[i]:
            need = env.command_speed_mps * int(self.steps[i]) * env.dt
            walked = float(info.get("distance", 0.0))
            level = int(self.curriculum_level[i])
            if terminated or (need > 0 and walked < self.demote_ratio * need):
                self.curriculum_level[i] = max(0, level - 1)
            elif walked >= self.promote_ratio * need and info.get("truncation_reason") is None:
                self.curriculum_level[i] = min(self.levels - 1, level + 1)
        info["curriculum_level"] = int(self.episode_level[i])


class _OneRow(gym.Wrapper):
    """A curriculum of one row around one env: its reset options before the env's reset, its books after
    the env's reset and step."""

    passes_action = True  # the action goes down unchanged (the vector engine may step by phases)
    rows: SlopeRows | CommandRows

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        options = self.rows.reset_options(0, self.env.unwrapped, seed, options)
        obs, info = self.env.reset(seed=seed, options=options)
        self.rows.after_reset(0, info)
        return obs, info

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.rows.after_step(0, self.env.unwrapped, terminated, truncated, info)
        return obs, reward, terminated, truncated, info


class SlopeCurriculum(_OneRow):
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
        self.rows = SlopeRows(1, slope_range_deg, cross_slope_range_deg)

    def set_slope_ranges(self, slope_range_deg: Any, cross_slope_range_deg: Any) -> None:
        """Ranges [deg] for the next episodes; ValueError if a range is not (low <= high) within +-30."""
        self.rows.set_slope_ranges(0, slope_range_deg, cross_slope_range_deg)

    def get_slope_ranges(self) -> tuple[tuple[float, float], tuple[float, float]]:
        return self.rows.get_slope_ranges(0)


class CommandCurriculum(_OneRow):
    """A curriculum on the policy's own success, per env, over slope, cross slope and commanded speed.

    After legged_gym's terrain curriculum (Rudin et al., 2022). Each env has its own level ``k`` in
    ``[0, levels - 1]``; at level k (``f = k / (levels - 1)``, 0 with one level) an episode draws

    - the slope uniformly from ``+-(slope_start + f (slope_max - slope_start))`` [deg],
    - the cross slope from ``+-(cross_start + f (cross_max - cross_start))`` [deg],
    - the commanded speed from ``[command_min, command_start + f (command_max - command_start)]`` [m/s],

    and passes them as reset options (on ramps, ``terrain="ramps"``, the slope bound is the range of the
    segments' gradients instead: set on the env, its profile drawn by the env). When an episode ends the
    env's level moves on its result:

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

    def __init__(self, env: gym.Env, **kwargs: Any):
        CommandRows.check_env(env)
        super().__init__(env)
        self.rows = CommandRows(1, **kwargs)

    @property
    def levels(self) -> int:
        return self.rows.levels

    @property
    def curriculum_level(self) -> int:
        """The env's level."""
        return int(self.rows.curriculum_level[0])

    @property
    def episode_level(self) -> int:
        """The running episode's level."""
        return int(self.rows.episode_level[0])

    def level_ranges(self, k: int) -> tuple[float, float, tuple[float, float]]:
        """(slope bound, cross bound [deg], command range [m/s]) of level ``k``."""
        return self.rows.level_ranges(k)

    def set_curriculum_level(self, k: int) -> None:
        self.rows.set_curriculum_level(0, k)
