"""SB3 callbacks of a training run: episode statistics for TensorBoard, the slope curriculum, checkpoints."""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from biped_slope_env.training.checkpoint import atomic_write_json, save_checkpoint


class CurriculumSchedule:
    """Slope ranges that widen, level by level, as the training success rate rises.

    Level ``k`` of ``levels`` draws the slope from ``+-(s0 + (s1 - s0) k / levels)`` and the cross slope
    from ``+-(c0 + (c1 - c0) k / levels)`` (degrees). After ``window`` episodes at a level, if at least
    ``success_threshold`` of the last ``window`` succeeded, the next level starts (its window empty).
    """

    def __init__(
        self,
        slope_start_deg: float,
        slope_max_deg: float,
        cross_start_deg: float,
        cross_max_deg: float,
        levels: int,
        success_threshold: float,
        window: int,
        level: int = 0,
    ):
        if levels < 1 or window < 1 or not 0 < success_threshold <= 1:
            raise ValueError("levels and window must be >= 1 and success_threshold in (0, 1]")
        if not (0 <= slope_start_deg <= slope_max_deg and 0 <= cross_start_deg <= cross_max_deg):
            raise ValueError("curriculum start angles must lie in [0, max]")
        self.s0, self.s1, self.c0, self.c1 = slope_start_deg, slope_max_deg, cross_start_deg, cross_max_deg
        self.levels, self.threshold, self.window = levels, success_threshold, window
        self.level = int(np.clip(level, 0, levels))
        self._outcomes: deque[bool] = deque(maxlen=window)

    @classmethod
    def from_config(cls, cur: dict[str, Any], level: int = 0) -> CurriculumSchedule:
        return cls(
            cur["slope_start_deg"],
            cur["slope_max_deg"],
            cur["cross_start_deg"],
            cur["cross_max_deg"],
            cur["levels"],
            cur["success_threshold"],
            cur["window"],
            level=level,
        )

    def ranges(self) -> tuple[tuple[float, float], tuple[float, float]]:
        f = self.level / self.levels
        s = self.s0 + (self.s1 - self.s0) * f
        c = self.c0 + (self.c1 - self.c0) * f
        return (-s, s), (-c, c)

    def record(self, success: bool) -> bool:
        """Count one finished episode; True if this moved the curriculum to the next level."""
        self._outcomes.append(bool(success))
        if self.level >= self.levels or len(self._outcomes) < self.window:
            return False
        if np.mean(self._outcomes) >= self.threshold:
            self.level += 1
            self._outcomes.clear()
            return True
        return False

    def state(self) -> dict[str, Any]:
        return {"level": self.level, "outcomes": list(self._outcomes)}

    def load_state(self, state: dict[str, Any]) -> None:
        self.level = int(np.clip(state.get("level", 0), 0, self.levels))
        self._outcomes = deque((bool(x) for x in state.get("outcomes", [])), maxlen=self.window)


class EpisodeLogger(BaseCallback):
    """Per-episode statistics from ``info`` into TensorBoard; feeds the curriculum.

    Logged at the end of each rollout, as means over the episodes that ended in it:
    ``reward/<term>`` (episode sum of each reward term of ``info``; ``reward/ctrl`` is the cost that is
    subtracted), ``episode/success_rate`` (no fall, reached the time limit, mean speed >= success_speed),
    ``episode/fall_rate``, ``episode/distance`` [m], ``episode/slope_deg``, ``episode/cross_slope_deg``,
    ``episode/abs_slope_deg``; and ``curriculum/level``, ``curriculum/slope_max_deg``,
    ``curriculum/cross_max_deg`` when a curriculum runs. With a commanded speed also
    ``episode/command_mps`` and ``episode/command_ratio`` (distance over the commanded distance); with
    per-env levels (``per_env_levels``, wrappers.CommandCurriculum) ``curriculum/level_mean``,
    ``curriculum/level_min``, ``curriculum/level_max``, ``curriculum/top_share`` (envs at the last level)
    and ``curriculum/episode_level`` (mean level of the episodes that ended, random ones included).
    """

    def __init__(
        self,
        success_speed: float,
        curriculum: CurriculumSchedule | None = None,
        verbose: int = 0,
        per_env_levels: bool = False,
    ):
        super().__init__(verbose)
        self.per_env_levels = per_env_levels
        self.success_speed = success_speed
        self.curriculum = curriculum
        self._sums: list[dict[str, float]] = []
        self._steps: np.ndarray = np.zeros(0, int)
        self._ended: list[dict[str, float]] = []
        self._dt = 0.01
        self.n_episodes = 0  # episodes that ended in this invocation
        self.recent_success: deque[bool] = deque(maxlen=100)

    def _on_training_start(self) -> None:
        n = self.training_env.num_envs
        self._sums = [{} for _ in range(n)]
        self._steps = np.zeros(n, int)
        self._dt = float(self.training_env.get_attr("dt")[0])
        if self.curriculum is not None:
            self.apply_curriculum()

    def apply_curriculum(self) -> None:
        slope, cross = self.curriculum.ranges()
        self.training_env.env_method("set_slope_ranges", slope, cross)

    def _on_step(self) -> bool:
        infos, dones = self.locals["infos"], self.locals["dones"]
        for i, (info, done) in enumerate(zip(infos, dones, strict=True)):
            sums = self._sums[i]
            for k, v in info.items():
                if k.startswith("reward_"):
                    sums[k] = sums.get(k, 0.0) + float(v)
            self._steps[i] += 1
            if done:
                self._episode_end(i, info)
        return True

    def _episode_end(self, i: int, info: dict[str, Any]) -> None:
        steps = int(self._steps[i])
        fell = info.get("termination_reason") is not None
        diverged = info.get("truncation_reason") is not None
        distance = float(info.get("distance", 0.0))
        time_limit = bool(info.get("TimeLimit.truncated", False)) and not fell and not diverged
        success = time_limit and distance >= self.success_speed * steps * self._dt
        row = {f"reward/{k.removeprefix('reward_')}": v for k, v in self._sums[i].items()}
        row.update(
            {
                "episode/success_rate": float(success),
                "episode/fall_rate": float(fell),
                "episode/distance": distance,
                "episode/slope_deg": float(info.get("slope_deg", np.nan)),
                "episode/cross_slope_deg": float(info.get("cross_slope_deg", np.nan)),
                "episode/abs_slope_deg": abs(float(info.get("slope_deg", np.nan))),
            }
        )
        if info.get("command_speed_mps") is not None:
            v = float(info["command_speed_mps"])
            row["episode/command_mps"] = v
            if v > 0:
                row["episode/command_ratio"] = distance / (v * steps * self._dt)
        if "curriculum_level" in info:
            row["curriculum/episode_level"] = float(info["curriculum_level"])
        self._ended.append(row)
        self.n_episodes += 1
        self.recent_success.append(success)
        self._sums[i] = {}
        self._steps[i] = 0
        if self.curriculum is not None and self.curriculum.record(success):
            self.apply_curriculum()

    def _on_rollout_end(self) -> None:
        if self._ended:
            keys = sorted({k for row in self._ended for k in row})
            for k in keys:
                vals = [row[k] for row in self._ended if k in row and np.isfinite(row[k])]
                if vals:
                    self.logger.record(k, float(np.mean(vals)))
            self.logger.record("episode/count", len(self._ended))
            self._ended = []
        if self.per_env_levels:
            levels = np.array(self.training_env.get_attr("curriculum_level"), dtype=float)
            top = self.training_env.get_attr("levels", indices=0)[0] - 1
            self.logger.record("curriculum/level_mean", float(levels.mean()))
            self.logger.record("curriculum/level_min", float(levels.min()))
            self.logger.record("curriculum/level_max", float(levels.max()))
            self.logger.record("curriculum/top_share", float(np.mean(levels >= top)))
        if self.curriculum is not None:
            slope, cross = self.curriculum.ranges()
            self.logger.record("curriculum/level", self.curriculum.level)
            self.logger.record("curriculum/slope_max_deg", slope[1])
            self.logger.record("curriculum/cross_max_deg", cross[1])


class CheckpointEvery(BaseCallback):
    """Atomic checkpoint at the first rollout boundary after every ``interval`` env steps.

    Checkpoints are taken when a rollout starts, i.e. after the previous policy update, so the saved
    model, optimiser, step count and VecNormalize statistics agree. ``progress.json`` in the run folder
    (written atomically at every rollout start) records the step count reached, for monitoring.
    """

    def __init__(
        self,
        run_dir: str | Path,
        interval: int,
        keep: int,
        start_step: int,
        extra_state: Callable[[], dict[str, Any]],
        verbose: int = 0,
    ):
        super().__init__(verbose)
        self.run_dir = Path(run_dir)
        self.interval, self.keep = int(interval), int(keep)
        self.last_step = int(start_step)
        self.extra_state = extra_state
        self.t_start = time.monotonic()

    def save_now(self) -> None:
        save_checkpoint(
            self.run_dir,
            self.model,
            self.model.get_vec_normalize_env(),
            self.model.num_timesteps,
            extra=self.extra_state(),
            keep=self.keep,
        )
        self.last_step = self.model.num_timesteps

    def _on_rollout_start(self) -> None:
        step = self.model.num_timesteps
        atomic_write_json(self.run_dir / "progress.json", {"step": int(step), "time": time.time()})
        if step - self.last_step >= self.interval:
            self.save_now()

    def _on_step(self) -> bool:
        return True
