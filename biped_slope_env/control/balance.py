"""The double-support balance controller that runs from the robot's observations alone.

Frontal plane: the paper's CoP law, eqs. (2)-(4) (``FrontalCoPLaw``), on the hip sway and the ankle
rolls. Sagittal plane: a PD hold of the hip differential and the ankle pitches at the posture read at
episode start (the paper's double-support experiments hold the sagittal posture; the walking gait in
``biped_slope_env.policies.cop_walking`` replaces it with its own sagittal feedback).

Inputs are the observation vector of BipedSlope-v0 (encoders and load cells only, as on the robot); the
output is the normalised action. Keeps its own clock and integrator state; ``reset()`` at episode start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from biped_slope_env.control.law import CoPGains, FrontalCoPLaw, LowPass, motor_torques_frontal
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.model.params import RobotParams, robot_params

TORQUE_LIMITS = motor.TORQUE_LIMITS  # peak torque per actuator [N m], action order (the motor model's)
# Torque per unit action of the default drive [N m], action order: the 24 V voltage drive's stall torque
# G, so that a torque tau is the action tau / G (motor.Drive.action_scale).
ACTION_SCALE = motor.Drive().action_scale
I_DIFF, I_SWAY, I_AP_L, I_AR_L, I_AP_R, I_AR_R = range(6)


@dataclass(frozen=True)
class HoldGains:
    """PD gains of a joint hold on the motor axes, action order: K_p [N m/rad], K_d [N m s/rad]."""

    K_p: tuple[float, ...] = (40.0, 40.0, 10.0, 20.0, 10.0, 20.0)
    K_d: tuple[float, ...] = (0.2, 0.2, 0.2, 0.2, 0.2, 0.2)

    def __post_init__(self):
        for name in ("K_p", "K_d"):
            v = getattr(self, name)
            if len(v) != C.N_ACTUATORS or not all(math.isfinite(x) and x >= 0 for x in v):
                raise ValueError(f"HoldGains.{name} must be {C.N_ACTUATORS} finite numbers >= 0, got {v!r}")


def load_cell_sides(f: np.ndarray) -> tuple[float, float, float, float]:
    """``(F_RO, F_RI, F_LI, F_LO)`` of eq. (D.2) [N] from the eight cells (constants.LOAD_CELLS order)."""
    return (f[4] + f[6], f[5] + f[7], f[1] + f[3], f[0] + f[2])


class CoPBalanceController:
    """Double-support CoP tracking (eqs. (2)-(4)) plus a sagittal joint hold, from observations.

    Call ``act(obs, P_d)`` once per control step of length ``dt``; ``P_d`` is the desired lateral CoP
    [m], positive towards the right foot (the paper's convention; ``-P_d`` is ``info["cop"][1]``).
    Before ``t_start`` [s] it holds every joint at the initial posture (the paper starts control 2 s in).
    With ``bumpless=True`` the integrator ``tau_CoP`` starts where eq. (2) continues the hold's last
    frontal torque (off by default: the paper's integrator starts at zero). ``action_scale``: the
    drive's torque per unit action [N m] (``env.unwrapped.drive.action_scale``; the default drive's
    :data:`ACTION_SCALE` when None).
    """

    def __init__(
        self,
        dt: float,
        gains: CoPGains | None = None,
        hold: HoldGains | None = None,
        params: RobotParams | None = None,
        t_start: float = 0.0,
        bumpless: bool = False,
        action_scale: np.ndarray | None = None,
    ):
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
        if not t_start >= 0:  # math.inf: hold for ever
            raise ValueError(f"t_start must be a number of seconds >= 0 (inf: never), got {t_start!r}")
        self.bumpless = bool(bumpless)
        scale = ACTION_SCALE if action_scale is None else np.asarray(action_scale, dtype=float)
        if scale.shape != (C.N_ACTUATORS,) or not (np.isfinite(scale).all() and (scale > 0).all()):
            raise ValueError(f"action_scale must be {C.N_ACTUATORS} torques > 0 [N m], got {action_scale!r}")
        self.action_scale = scale
        self.dt = dt
        self.gains = gains or CoPGains()
        self.hold = hold or HoldGains()
        self.params = params or robot_params()
        self.t_start = t_start
        self.law = FrontalCoPLaw(self.params, self.gains, dt)
        self._lowpass = LowPass(self.gains.lowpass_hz, dt) if self.gains.lowpass_hz else None
        self._kp = np.array(self.hold.K_p)
        self._kd = np.array(self.hold.K_d)
        self.reset()

    def reset(self) -> None:
        """Restart the clock, the integrator, the filter and the held posture (episode start)."""
        self.t = 0.0
        self.q_ref: np.ndarray | None = None
        self._law_started = False
        self.law.reset()
        if self._lowpass is not None:
            self._lowpass.reset()

    def torques(self, obs: np.ndarray, P_d: float) -> np.ndarray:
        """Motor torques [N m] (action order) for one observation; advances the clock by ``dt``."""
        q, dq = obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL]
        f = obs[C.OBS_LOAD_CELLS]
        if self._lowpass is not None:
            f = self._lowpass(f)
        if self.q_ref is None:
            self.q_ref = q.copy()
        tau = self._kp * (self.q_ref - q) - self._kd * dq  # joint hold on every motor axis
        if self.t >= self.t_start:
            theta = np.array([q[I_AR_R], 0.5 * math.pi - q[I_SWAY], 0.5 * math.pi + q[I_SWAY], -q[I_AR_L]])
            dtheta = np.array([dq[I_AR_R], -dq[I_SWAY], dq[I_SWAY], -dq[I_AR_L]])
            if self.bumpless and not self._law_started:
                # The hold's frontal torques along phi by virtual work: d(sway)/dphi = 1, d(roll)/dphi = -1.
                self.law.preset(theta, dtheta, tau[I_SWAY] - tau[I_AR_L] - tau[I_AR_R], P_d)
            self._law_started = True
            tau_theta = self.law.update(theta, dtheta, load_cell_sides(f), P_d)
            tau[I_SWAY], tau[I_AR_L], tau[I_AR_R] = motor_torques_frontal(tau_theta)
        self.t += self.dt
        return tau

    def act(self, obs: np.ndarray, P_d: float) -> np.ndarray:
        """The action in [-1, 1] (float32) for one observation: the torques over ``action_scale``."""
        return np.clip(self.torques(obs, P_d) / self.action_scale, -1.0, 1.0).astype(np.float32)
