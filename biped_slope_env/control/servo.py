"""A joint servo: PD on joint-angle targets, its output the drive's normalised command.

The field's locomotion tasks (legged_gym, Isaac Lab, MuJoCo Playground) act through joint position
targets tracked by a PD law. Here the law's output is not a torque but the drive command u in [-1, 1]
(`biped_slope_env.model.motor`): the voltage drive then gives the joint torque
``clip(G u - b omega, +-tau_peak)``, so the torque-speed envelope, the current limit and the windings'
heat stay those of the RE25 drives. The back-EMF term ``-b omega`` already damps; ``K_d`` adds to it.

    u = clip(K_p (q* - q) - K_d qdot, -1, 1)

with q*, q [rad] the target and measured motor-axis angles (the encoders' coordinates, actuator order),
qdot [rad/s] their rates, K_p [1/rad] and K_d [s/rad] in units of the normalised command (K_p = 1.5 is
1.5 G per rad of error: about 28 N m/rad on the hips at 24 V). The targets are the action a in [-1, 1]
around a standing pose, q* = q_stand + s a, s the action scale [rad] (:class:`JointTargets`). Pure
floats: no mujoco, no gymnasium.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class ServoGains:
    """The PD law's gains, in normalised drive command per unit of error."""

    kp: float = 1.5
    """K_p [1/rad]: command per rad of angle error (u saturates at 1/K_p rad)."""
    kd: float = 0.0
    """K_d [s/rad]: command per rad/s of joint rate, on top of the drive's own back-EMF damping."""

    def __post_init__(self):
        for name in ("kp", "kd"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v < 0:
                raise ValueError(f"servo gain {name} must be a finite number >= 0, got {v!r}")
            object.__setattr__(self, name, float(v))
        if self.kp == 0:
            raise ValueError("servo gain kp must be > 0: with kp = 0 no target is tracked")


MAX_ACTION_SCALE = 1.0  # [rad]: targets within +-1 rad of the standing pose (the joint ranges are ~0.5-1)


class JointTargets:
    """The servo's targets q* = q_stand + s a of an action ``a`` in [-1, 1] (actuator order), ``s`` the
    action scale [rad] in (0, MAX_ACTION_SCALE]; :meth:`stand` sets the standing pose (at each reset)."""

    def __init__(self, action_scale: float, gains: ServoGains):
        self.scale, self.gains = float(action_scale), gains
        self.stand([0.0] * 6)

    def stand(self, q_stand: list[float]) -> None:
        """The standing pose [rad] the targets are around, and the targets at it."""
        self.q_stand = q_stand
        self.target = list(q_stand)

    def of(self, a: Sequence[float]) -> list[float]:
        """The targets of the action ``a``: q_stand + s a."""
        s = self.scale
        return [q + s * x for q, x in zip(self.q_stand, a, strict=True)]


def pd_command(
    target: Sequence[float], q: Sequence[float], qdot: Sequence[float], gains: ServoGains
) -> list[float]:
    """u = clip(K_p (q* - q) - K_d qdot, -1, 1), element-wise (module docstring), as Python floats."""
    kp, kd = gains.kp, gains.kd
    out = []
    for t, x, v in zip(target, q, qdot, strict=True):
        u = kp * (t - x) - kd * v
        out.append(1.0 if u > 1.0 else -1.0 if u < -1.0 else u)
    return out


__all__ = ["MAX_ACTION_SCALE", "JointTargets", "ServoGains", "pd_command"]
