"""The paper's CoP-feedback walking gait as an observation-only policy with the SB3 ``predict`` API."""

from __future__ import annotations

import math
from operator import mul

import gymnasium as gym
import numpy as np

from biped_slope_env.control.gait import N_PHASE_FEATURES, GaitConfig, WalkingGains, WalkingGait
from biped_slope_env.control.gait_batch import GaitRow, WalkingGaitBatch
from biped_slope_env.model import constants as C
from biped_slope_env.model.params import RobotParams, robot_params
from biped_slope_env.policies.env_info import env_drive, env_dt
from biped_slope_env.validation import check_int

__all__ = ["N_PHASE_FEATURES", "CoPWalkingPolicy"]


# Rows from which a batch runs the gait vectorised over the rows (WalkingGaitBatch) rather than one
# WalkingGait per row: its NumPy calls cost about the same for 1 or 100 rows (~0.3-0.5 ms a step), a
# WalkingGait 10-20 us a row; the two cross near 48 rows (`biped-slope bench-speed`, "cop_predict").
VECTORIZE_FROM = 48


class CoPWalkingPolicy:
    """Straight walking with the paper's CoP feedback (:mod:`biped_slope_env.control.gait`).

    ``CoPWalkingPolicy(env, gait=None, gains=None, params=None, vectorize_from=VECTORIZE_FROM)``:
    ``env`` is a BipedSlope env, any wrapper of one or an SB3 VecEnv of them; only its control period,
    its spaces and its drive (``env.unwrapped.drive``: the torque per unit action, and the damping the
    gait's feedforward compensates) are read. ``gait`` is a
    :class:`~biped_slope_env.control.gait.GaitConfig`, ``gains`` a
    :class:`~biped_slope_env.control.gait.WalkingGains` (one set for every slope; by default the
    drive's damping as ``b_hip`` and ``b_ankle_roll``).

    ``predict(observation, state=None, episode_start=None, deterministic=True) -> (action, state)``
    as in Stable-Baselines3, for one observation ``(obs_dim,)`` or a batch ``(n, obs_dim)`` (one
    controller per row; a batch of ``vectorize_from`` rows or more runs the gait vectorised over the
    rows, :class:`~biped_slope_env.control.gait_batch.WalkingGaitBatch`, row by row bit-identical to
    single controllers and cheaper than single calls from there on). Only the 30 sensor values are
    used (encoders, load cells, IMU); an appended slope (``observe_slope=True``) is ignored. Each row's
    clock, phase and integrators restart where ``episode_start`` is true, and on the first call.
    ``state`` is passed through (the controller keeps its own). The action is the gait's torque over
    the drive's torque per unit action (``Drive.action_scale``: the stall torque G of the voltage drive,
    the peak torque of the current drive), float32, clipped to [-1, 1].

    ``phase_features()`` gives, for the last ``predict`` call, an ``(n, 3)`` array: sin and cos of
    2 pi times the stride phase, and the phase id (0 start, 1 shift, 2 lift, 3 swing, 4 land).
    """

    def __init__(
        self,
        env,
        gait: GaitConfig | None = None,
        gains: WalkingGains | None = None,
        params: RobotParams | None = None,
        vectorize_from: int = VECTORIZE_FROM,
    ):
        if gait is not None and not isinstance(gait, GaitConfig):
            raise ValueError(f"gait must be a GaitConfig or None, got {type(gait).__name__}")
        if gains is not None and not isinstance(gains, WalkingGains):
            raise ValueError(f"gains must be a WalkingGains or None, got {type(gains).__name__}")
        check_int("vectorize_from", vectorize_from, 2)
        self.vectorize_from = vectorize_from
        self.dt = env_dt(env)
        self.drive = env_drive(env)
        obs_space, act_space = env.observation_space, env.action_space
        if not isinstance(obs_space, gym.spaces.Box) or len(obs_space.shape) != 1:
            raise ValueError(f"env must have a flat Box observation space, got {obs_space}")
        if obs_space.shape[0] < C.OBS_SENSOR_DIM:
            raise ValueError(
                f"env's observations must start with the {C.OBS_SENSOR_DIM} sensor values, got shape "
                f"{obs_space.shape}"
            )
        if not isinstance(act_space, gym.spaces.Box) or act_space.shape != (C.N_ACTUATORS,):
            raise ValueError(f"env must have a Box action space of shape ({C.N_ACTUATORS},), got {act_space}")
        self.obs_dim = int(obs_space.shape[0])
        self.gait = gait or GaitConfig()
        # The gait's damping feedforward is the env's drive's (none for the current drive).
        self.gains = gains or WalkingGains(
            b_hip=float(self.drive.damping[0]), b_ankle_roll=float(self.drive.damping[3])
        )
        self.params = params or robot_params()
        # Torque [N m] to action: divided by the drive's torque per unit action (no back-EMF compensation).
        self._inv_limit = [1.0 / float(v) for v in self.drive.action_scale]
        self._inv_limit_array = np.array(self._inv_limit)
        self._controllers: list[WalkingGait] = []
        self._batch: WalkingGaitBatch | None = None  # the controllers of a batch of n > 1 rows
        self._single_shape = (self.obs_dim,)

    @property
    def controllers(self) -> list[WalkingGait] | list[GaitRow]:
        """The per-row controllers of the last ``predict`` call (phase, clock, integrators); for a batch
        of n > 1 rows, read-only views of the rows of the vectorised controller."""
        return self._controllers if self._batch is None else self._batch.rows()

    def reset(self) -> None:
        """Forget every controller: the next ``predict`` starts new episodes."""
        self._controllers = []
        self._batch = None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        # Fast path, one observation of one running controller (what the env loop and the residual
        # wrapper call 100 times a second): the same arithmetic without the batch bookkeeping.
        ctrls = self._controllers
        if (
            type(observation) is np.ndarray
            and observation.shape == self._single_shape
            and len(ctrls) == 1
            and (episode_start is None or (type(episode_start) is np.ndarray and episode_start.size == 1))
        ):
            if episode_start is not None and episode_start.item():
                ctrls[0].reset()
            o = observation.tolist()
            if not math.isfinite(sum(o[: C.OBS_SENSOR_DIM])):
                raise ValueError("observation row 0 holds a non-finite value (NaN or inf)")
            return np.array(self._normalised(ctrls[0].update(o)), dtype=np.float32), state
        obs = observation if type(observation) is np.ndarray else np.asarray(observation, dtype=np.float64)
        single = obs.ndim == 1
        if obs.ndim not in (1, 2) or obs.shape[-1] != self.obs_dim:
            raise ValueError(
                f"observation must have shape ({self.obs_dim},) or (n, {self.obs_dim}), got {obs.shape}"
            )
        n = 1 if single else obs.shape[0]
        starts = None if episode_start is None else self._starts(episode_start, n)
        if n > 1 and n >= self.vectorize_from:
            return self._predict_batch(obs, starts), state
        self._batch = None
        rows = [obs.tolist()] if single else obs.tolist()
        ctrls = self._controllers
        if len(ctrls) != n:  # first call, or another batch size: new controllers, new episodes
            ctrls = self._controllers = [
                WalkingGait(self.dt, self.params, self.gait, self.gains) for _ in range(n)
            ]
        elif starts is not None:
            for i in np.flatnonzero(starts).tolist():
                ctrls[i].reset()
        out = np.empty((n, C.N_ACTUATORS), dtype=np.float32)
        for i in range(n):
            o = rows[i]
            if not math.isfinite(sum(o[: C.OBS_SENSOR_DIM])):  # the sensors are bounded: no overflow
                raise ValueError(f"observation row {i} holds a non-finite value (NaN or inf)")
            out[i] = self._normalised(ctrls[i].update(o))
        return (out[0] if single else out), state

    def _predict_batch(self, obs: np.ndarray, starts: np.ndarray | None) -> np.ndarray:
        """n > 1 rows: the gait vectorised over the rows (WalkingGaitBatch), row i as a WalkingGait."""
        n = obs.shape[0]
        batch = self._batch
        if batch is None or batch.n != n:  # first call, or another batch size: new episodes
            batch = self._batch = WalkingGaitBatch(n, self.dt, self.params, self.gait, self.gains)
            self._controllers = []
        elif starts is not None and starts.any():
            batch.reset(starts)
        O = np.asarray(obs, dtype=np.float64)  # noqa: N806 (a matrix of observations)
        bad = ~np.isfinite(O[:, : C.OBS_SENSOR_DIM]).all(axis=1)
        if bad.any():
            raise ValueError(f"observation row {int(np.argmax(bad))} holds a non-finite value (NaN or inf)")
        a = batch.update(O) * self._inv_limit_array
        return np.where(a > 1.0, 1.0, np.where(a < -1.0, -1.0, a)).astype(np.float32)

    @staticmethod
    def _starts(episode_start, n: int) -> np.ndarray:
        if type(episode_start) is np.ndarray:
            starts = episode_start.reshape(-1)
        else:
            starts = np.asarray(episode_start, dtype=bool).reshape(-1)
        if starts.size != n:
            raise ValueError(f"episode_start must hold one flag per observation ({n}), got {episode_start!r}")
        return starts.astype(bool, copy=False)

    def _normalised(self, tau) -> list[float]:
        """Six motor torques [N m] as the normalised action, clipped to [-1, 1]."""
        return [1.0 if a > 1.0 else -1.0 if a < -1.0 else a for a in map(mul, tau, self._inv_limit)]

    def phase_features(self) -> np.ndarray:
        """``(n, 3)``: sin(2 pi phase), cos(2 pi phase), phase id, of the last ``predict`` call."""
        if self._batch is not None:
            a = (2.0 * math.pi * self._batch.phase_fraction()).tolist()  # math's sin and cos, as below
            return np.array(
                [(math.sin(x), math.cos(x), float(p)) for x, p in zip(a, self._batch.phase, strict=True)]
            )
        if len(self._controllers) == 1:  # the residual wrapper's case, every step
            a = 2.0 * math.pi * self._controllers[0].phase_fraction
            return np.array([(math.sin(a), math.cos(a), float(self._controllers[0].phase))])
        feats = np.zeros((max(len(self._controllers), 1), N_PHASE_FEATURES))
        for i, c in enumerate(self._controllers):
            a = 2.0 * math.pi * c.phase_fraction
            feats[i] = (math.sin(a), math.cos(a), float(c.phase))
        return feats
