"""Joint hold: a PD on the motor encoders (the standing reference, no balance feedback)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from biped_slope_env.control.balance import HoldGains
from biped_slope_env.model import constants as C
from biped_slope_env.policies.env_info import env_drive


class HoldPolicy:
    """PD hold of the motor encoders at the angles read at episode start (a joint hold).

    ``tau = K_p (q_0 - q) - K_d dq`` per motor axis (by default the gains of
    :class:`~biped_slope_env.control.balance.HoldGains`), over the env's drive's torque per unit action
    (``env.unwrapped.drive.action_scale``; the default drive without an env). Used for the
    standing checks and as the demo's reference behaviour; it has no balance feedback.
    """

    def __init__(
        self,
        env: gym.Env | None = None,
        kp: float | np.ndarray = HoldGains.K_p,
        kd: float | np.ndarray = HoldGains.K_d,
    ):
        self.kp = np.broadcast_to(np.asarray(kp, dtype=float), (C.N_ACTUATORS,)).copy()
        self.kd = np.broadcast_to(np.asarray(kd, dtype=float), (C.N_ACTUATORS,)).copy()
        self._scale = 1.0 / env_drive(env).action_scale
        self._q0: np.ndarray | None = None
        self._n = 1

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=float)
        single = obs.ndim == 1
        obs2 = np.atleast_2d(obs)
        q, dq = obs2[:, C.OBS_ENCODER_POS], obs2[:, C.OBS_ENCODER_VEL]
        starts = (
            np.ones(len(obs2), bool)
            if episode_start is None and self._q0 is None
            else np.zeros(len(obs2), bool)
            if episode_start is None
            else np.atleast_1d(np.asarray(episode_start, bool))
        )
        if self._q0 is None or self._q0.shape != q.shape:
            self._q0 = q.copy()
        self._q0[starts] = q[starts]
        self._n = len(obs2)
        tau = self.kp * (self._q0 - q) - self.kd * dq
        action = np.clip(tau * self._scale, -1.0, 1.0).astype(np.float32)
        return (action[0] if single else action), state

    def phase_features(self) -> np.ndarray:
        """Gait-phase features of the last ``predict`` call, shape (n, 3): zeros (a hold has no gait).

        Same layout as ``CoPWalkingPolicy.phase_features`` (sin, cos of 2 pi phase, phase id), so the
        residual wrapper can run on either base.
        """
        return np.zeros((self._n, 3))
