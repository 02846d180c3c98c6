"""Zero torque: the robot's passive behaviour, as a policy with the SB3 ``predict`` API."""

from __future__ import annotations

import numpy as np

from biped_slope_env.model import constants as C


class ZeroPolicy:
    """Zero torque on every actuator (the robot's passive behaviour)."""

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation)
        return np.zeros((*obs.shape[:-1], C.N_ACTUATORS), np.float32), state
