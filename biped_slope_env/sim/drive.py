"""The drive model in the simulator: an MjModel's actuators set to a
:class:`~biped_slope_env.model.motor.Drive`, the current drive's voltage limit stepped, a no-load rig.

The MJCF's actuators are the default drive (24 V, voltage mode: ``<general>`` with gain G, velocity
bias -b and ``forcerange`` +-tau_peak). :func:`apply_drive` rewrites them for another drive or supply;
:func:`step` runs the physics steps of one control step, applying the current drive's supply limit
(:meth:`Drive.command_limits`) before every one of them.
"""

from __future__ import annotations

import mujoco

from biped_slope_env.model import constants as C
from biped_slope_env.model import motor


def is_default(drive: motor.Drive) -> bool:
    """Whether ``drive`` is the one the MJCF carries (nothing to rewrite)."""
    return drive.mode == motor.DEFAULT_DRIVE and drive.supply_voltage == motor.SUPPLY_VOLTAGE


def apply_drive(model: mujoco.MjModel, drive: motor.Drive) -> None:
    """Set the actuators of ``model`` (compiled from the MJCF) to ``drive``: gain (the torque per unit
    command), velocity bias (the back-EMF damping, none in current mode) and, for the current drive,
    the motors' Coulomb friction on their axes (the hip motors' on their tendons)."""
    if is_default(drive):
        return
    model.actuator_gainprm[:, 0] = drive.action_scale
    model.actuator_biasprm[:, 2] = -drive.damping
    for i in range(model.nu):
        target = int(model.actuator_trnid[i, 0])
        if model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_TENDON:
            model.tendon_frictionloss[target] = drive.friction[i]
        else:
            model.dof_frictionloss[model.jnt_dofadr[target]] = drive.friction[i]


def step(model: mujoco.MjModel, data: mujoco.MjData, drive: motor.Drive, n: int) -> None:
    """``n`` physics steps with the command in ``data.ctrl`` held. For the current drive the command is
    bounded by the supply's voltage limit at each step's start (at the speeds of the previous step:
    ``actuator_velocity`` is computed inside ``mj_step``), then restored."""
    if drive.mode != "current":
        mujoco.mj_step(model, data, nstep=n)
        return
    u = data.ctrl.tolist()
    for _ in range(n):
        lo, hi = drive.command_limits(data.actuator_velocity.tolist())
        data.ctrl[:] = [min(max(a, lo_), hi_) for a, lo_, hi_ in zip(u, lo, hi, strict=True)]
        mujoco.mj_step(model, data)
    data.ctrl[:] = u


def at_force_limit(model: mujoco.MjModel, data: mujoco.MjData) -> int:
    """How many actuators the last physics step clipped at their force range (the peak torque of the
    current limit, motor strength included)."""
    n = 0
    for f, lim in zip(data.actuator_force.tolist(), model.actuator_forcerange[:, 1].tolist(), strict=True):
        n += abs(f) >= lim * (1.0 - 1e-9)
    return n


def no_load_rig(drive: motor.Drive | None = None) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The robot alone (``biped.xml``) with the hip structure fixed in the air: no gravity, no contacts,
    no joint limits, so that every drive can run up to its no-load speed. The couplings stay."""
    spec = mujoco.MjSpec.from_file(C.ROBOT_XML)
    spec.delete(spec.body(C.TORSO).first_joint())
    for key in list(spec.keys):
        spec.delete(key)
    for joint in spec.joints:
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    model = spec.compile()
    apply_drive(model, drive or motor.Drive())
    return model, mujoco.MjData(model)


def top_speed(drive: motor.Drive, actuator: int, seconds: float = 3.0) -> float:
    """The largest speed [rad/s] that ``actuator`` reaches from rest under full command on
    :func:`no_load_rig`, the other drives' commands at 0."""
    model, data = no_load_rig(drive)
    data.ctrl[actuator] = 1.0
    fastest = 0.0
    for _ in range(int(round(seconds / model.opt.timestep / 10))):
        step(model, data, drive, 10)
        fastest = max(fastest, abs(float(data.actuator_velocity[actuator])))
    return fastest
