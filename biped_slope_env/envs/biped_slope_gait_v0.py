"""BipedSlopeGait-v0: BipedSlope-v0 driven by a policy that reshapes the paper's walking gait."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces, utils

from biped_slope_env.control.gait import GaitConfig
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.policies.residual import (
    PHASE_HIGH,
    PHASE_LOW,
    check_residual_scale,
    checked_vector,
)

# The gait parameters the policy modulates, in action order after the 6 torque residuals: how each
# normalised action m in [-1, 1] maps to the value (the config's value at m = 0).
MODULATIONS = ("rate", "step_angle", "cop_x", "clearance", "sway_cop")
N_MODULATIONS = len(MODULATIONS)
ACTION_DIM = C.N_ACTUATORS + N_MODULATIONS
DEFAULT_RATE_MAX = 2.5  # the clock rate spans [1/rate_max, rate_max]
STEP_ANGLE_SPAN = 0.8  # step_angle * (1 + 0.8 m)
COP_X_SPAN = 0.03  # cop_x + 0.03 m [m]
CLEARANCE_SPAN = 0.5  # clearance * (1 + 0.5 m)
SWAY_COP_SPAN = 0.5  # sway_cop * (1 + 0.5 m)


def modulation_values(m: list[float], cfg: GaitConfig, log_rate_max: float) -> dict[str, float]:
    """Gait parameters for the normalised modulation ``m`` (5 floats in [-1, 1], MODULATIONS order)."""
    return {
        "rate": math.exp(m[0] * log_rate_max),
        "step_angle": cfg.step_angle * (1.0 + STEP_ANGLE_SPAN * m[1]),
        "cop_x": cfg.cop_x + COP_X_SPAN * m[2],
        "clearance": cfg.clearance * (1.0 + CLEARANCE_SPAN * m[3]),
        "sway_cop": cfg.sway_cop * (1.0 + SWAY_COP_SPAN * m[4]),
    }


class BipedSlopeGaitEnv(BipedSlopeEnv):
    r"""
    ## Description
    `BipedSlope-v0` (same robot, floor, rewards, terminations, randomisation; every keyword argument of
    `BipedSlopeEnv`) driven by a policy that reshapes the paper's CoP-feedback walking gait
    (`CoPWalkingPolicy`, :mod:`biped_slope_env.control.gait`) rather than only adding torques to it,
    after Policies Modulating Trajectory Generators (Iscen et al., 2018). Each step the policy sets

    - the gait's clock rate (every phase's duration and time-out divided by it), its step angle, its
      fore-aft CoP reference, its foot clearance and its lateral CoP reference
      (`WalkingGait.modulate`: the rate acts at once, the geometry at the next phase entry);
    - a torque residual: `a = clip(a_gait(o) + residual_scale * clip(r, -1, 1), -1, 1)`.

    The gait sees each of the robot's observations exactly once, in order, as it would running on
    `BipedSlope-v0`, so with a zero action the trajectory is that of the analytic gait on
    `BipedSlope-v0`, bit for bit (tests/envs/test_gait_env.py). Unlike `BipedSlopeResidual-v0` the gait runs
    inside `step`, after the policy has chosen the modulation, so the modulation acts on this step.

    ## Action Space
    `Box(-1, 1, (11,), float32)`: the torque residual (6, `BipedSlope-v0`'s actuator order), then the
    modulations, each 0 for the analytic gait:

    | Index | Modulation   | Value for m in [-1, 1]                       |
    |-------|--------------|----------------------------------------------|
    | 6     | clock rate   | `rate_max ** m` (default [0.4, 2.5])         |
    | 7     | step angle   | `step_angle * (1 + 0.8 m)` [rad]             |
    | 8     | CoP fore-aft | `cop_x + 0.03 m` [m]                         |
    | 9     | clearance    | `clearance * (1 + 0.5 m)` [m]                |
    | 10    | CoP lateral  | `sway_cop * (1 + 0.5 m)` [m]                 |

    Values outside [-1, 1] are clipped; NaN, inf or a non-numeric value raise `ValueError`, a wrong shape
    raises `ValueError("Action dimension mismatch ...")` as Gymnasium's MuJoCo envs do.

    ## Observation Space
    `BipedSlope-v0`'s observation (30, or more with `observe_slope` / `observe_randomization`), then the
    gait's 3 phase features before this step (sin, cos of 2 pi phase, phase id in [0, 16]), then the
    modulation in force (5, normalised as the action: the rate, and the latched geometry).

    ## Rewards, Starting State, Episode End
    As `BipedSlope-v0`; the control cost is on the action the motors receive.

    ## Info
    `BipedSlope-v0`'s info plus `base_action` (6, the gait's command this step), `residual` (6, after
    clipping), `action` (6, what the motors received), `modulation` (5, after clipping),
    `gait_rate` (the clock rate this step), `gait_steps` (touchdowns so far) and `phase_features` (3).

    ## Arguments
    | Argument         | Default | Meaning                                                          |
    |------------------|---------|------------------------------------------------------------------|
    | `residual_scale` | 0.5     | gain of the torque residual on the drive commands, in [0, 2]     |
    | `rate_max`       | 2.5     | the clock rate spans [1/rate_max, rate_max], rate_max in [1, 4]  |
    | `**env_kwargs`   |         | every `BipedSlopeEnv` argument                                   |

    ## Version History
    * v0: initial version.
    """

    def __init__(self, residual_scale: float = 0.5, rate_max: float = DEFAULT_RATE_MAX, **env_kwargs: Any):
        residual_scale = check_residual_scale(residual_scale)
        if isinstance(rate_max, bool) or not isinstance(rate_max, int | float) or not 1.0 <= rate_max <= 4.0:
            raise ValueError(f"rate_max must be a number in [1, 4], got {rate_max!r}")
        super().__init__(**env_kwargs)
        utils.EzPickle.__init__(self, residual_scale=residual_scale, rate_max=rate_max, **env_kwargs)
        self.residual_scale = residual_scale
        self.rate_max = float(rate_max)
        self._log_rate_max = math.log(self.rate_max)
        # The analytic gait, built on the plain env's spaces (it reads the 30 sensor values).
        self.base = CoPWalkingPolicy(self)
        self.sensor_observation_space = inner = self.observation_space
        mod_low, mod_high = -np.ones(N_MODULATIONS), np.ones(N_MODULATIONS)
        self.observation_space = spaces.Box(
            np.concatenate([inner.low, PHASE_LOW, mod_low]),
            np.concatenate([inner.high, PHASE_HIGH, mod_high]),
            dtype=np.float64,
        )
        self.action_space = spaces.Box(-1.0, 1.0, (ACTION_DIM,), np.float32)
        self._sensor_obs: np.ndarray | None = None
        self._episode_start = True
        self._phase = [0.0, 1.0, 0.0]
        self._mod_obs = [0.0] * N_MODULATIONS

    @property
    def gait(self):
        """The running :class:`~biped_slope_env.control.gait.WalkingGait` (None before the first step)."""
        ctrls = self.base.controllers
        return ctrls[0] if ctrls else None

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        return np.concatenate([obs, self._phase, self._mod_obs])

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None):
        obs, info = super().reset(seed=seed, options=options)
        self._sensor_obs = obs
        self._episode_start = True
        self._phase = [0.0, 1.0, 0.0]  # START, phase 0
        self._mod_obs = [0.0] * N_MODULATIONS
        info["phase_features"] = np.array(self._phase)
        return self._observation(obs), info

    def step(self, action):
        if self._sensor_obs is None:
            raise RuntimeError("call reset() before step()")
        u = checked_vector(action, "action", ACTION_DIM)
        residual, m = u[: C.N_ACTUATORS], u[C.N_ACTUATORS :]
        base = self.base
        start = self._episode_start
        if start:  # the gait's first update builds (or restarts) its controller; modulate after it
            base_action, _ = base.predict(self._sensor_obs, episode_start=_START, deterministic=True)
            self._episode_start = False
            mod = self._modulate(m)  # acts from the next step on (the first step is START anyway)
        else:
            mod = self._modulate(m)
            base_action, _ = base.predict(self._sensor_obs, episode_start=_RUNNING, deterministic=True)
        gait = self.gait
        b = base_action.tolist()
        scale = self.residual_scale
        a = [_clip1(r * scale + x) for r, x in zip(residual, b, strict=True)]
        obs, reward, terminated, truncated, info = super().step(np.array(a))
        self._sensor_obs = obs
        self._phase = base.phase_features()[0].tolist()
        info["base_action"] = base_action.astype(np.float64)
        info["residual"] = np.array(residual)
        info["action"] = np.array(a)
        info["modulation"] = np.array(m)
        info["gait_rate"] = mod["rate"] if not start else 1.0
        info["gait_steps"] = gait.steps
        info["phase_features"] = np.array(self._phase)
        return self._observation(obs), reward, terminated, truncated, info

    def _modulate(self, m: list[float]) -> dict[str, float]:
        gait = self.gait
        values = modulation_values(m, gait.cfg, self._log_rate_max)
        gait.modulate(**values)
        # In force: the rate now, the geometry latched at the last phase entry (normalised back).
        cfg = gait.cfg
        self._mod_obs = [
            _clip1(v)
            for v in (
                m[0],
                (gait.step_angle / cfg.step_angle - 1.0) / STEP_ANGLE_SPAN,
                (gait.cop_x - cfg.cop_x) / COP_X_SPAN,
                (gait.clearance / cfg.clearance - 1.0) / CLEARANCE_SPAN,
                (gait.sway_cop / cfg.sway_cop - 1.0) / SWAY_COP_SPAN,
            )
        ]
        return values

    def zero_action(self) -> np.ndarray:
        """The action under which the env runs the analytic gait unchanged."""
        return np.zeros(ACTION_DIM, dtype=np.float32)


def _clip1(x: float) -> float:
    return 1.0 if x > 1.0 else -1.0 if x < -1.0 else x


_START, _RUNNING = np.array([True]), np.array([False])
__all__ = ["ACTION_DIM", "MODULATIONS", "BipedSlopeGaitEnv", "modulation_values"]
