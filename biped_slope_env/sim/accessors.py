"""Named, precomputed-index reads of the biped's state from MuJoCo (dm_control style).

Everything here is looked up once, in :class:`BipedIndex`, so the per-step reads are array slices.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from biped_slope_env import constants as C


def slope_rotation(slope: float, cross_slope: float) -> np.ndarray:
    """Rotation matrix of the slope frame in the world frame, angles in radians.

    The slope frame's x axis is the walking direction, rising by ``slope`` (positive = uphill when
    walking forward); its y axis points left, rising by ``cross_slope`` (positive = left side higher);
    its z axis is the floor normal. R = R_y(-slope) R_x(cross_slope).
    """
    cs, ss = math.cos(slope), math.sin(slope)
    cc, sc = math.cos(cross_slope), math.sin(cross_slope)
    r_y = np.array([[cs, 0.0, -ss], [0.0, 1.0, 0.0], [ss, 0.0, cs]])
    r_x = np.array([[1.0, 0.0, 0.0], [0.0, cc, -sc], [0.0, sc, cc]])
    return r_y @ r_x


class BipedIndex:
    """Ids and address slices of the biped's named elements in one compiled model."""

    def __init__(self, model: mujoco.MjModel):
        def oid(kind: mujoco.mjtObj, name: str) -> int:
            i = mujoco.mj_name2id(model, kind, name)
            if i < 0:
                raise ValueError(f"model has no {kind.name} named {name!r}")
            return i

        self.torso = oid(mujoco.mjtObj.mjOBJ_BODY, C.TORSO)
        self.feet = np.array([oid(mujoco.mjtObj.mjOBJ_BODY, n) for n in (C.FOOT_L, C.FOOT_R)])
        self.floor = oid(mujoco.mjtObj.mjOBJ_GEOM, C.FLOOR)
        self.floor_mocap = int(model.body_mocapid[oid(mujoco.mjtObj.mjOBJ_BODY, C.FLOOR_FRAME)])
        self.pads = np.array([oid(mujoco.mjtObj.mjOBJ_GEOM, n) for n in C.PADS])
        self.load_cell_sites = np.array([oid(mujoco.mjtObj.mjOBJ_SITE, n) for n in C.LOAD_CELLS])
        self.actuators = np.array([oid(mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in C.ACTUATORS])
        if not np.array_equal(self.actuators, np.arange(C.N_ACTUATORS)):
            raise ValueError(f"actuators must be declared in the order {C.ACTUATORS}")
        joints = [oid(mujoco.mjtObj.mjOBJ_JOINT, n) for n in C.JOINTS]
        self.joint_qpos = np.array([model.jnt_qposadr[j] for j in joints])
        self.joint_dof = np.array([model.jnt_dofadr[j] for j in joints])
        self.qpos = {n: int(model.jnt_qposadr[j]) for n, j in zip(C.JOINTS, joints, strict=True)}
        # The observation is the first OBS_SENSOR_DIM entries of sensordata, in constants' order.
        names = C.ENCODERS + C.ENCODER_VELOCITIES + C.LOAD_CELLS + (C.IMU_GYRO, C.IMU_ACCEL, C.IMU_QUAT)
        adr = [model.sensor_adr[oid(mujoco.mjtObj.mjOBJ_SENSOR, n)] for n in names]
        fall = [model.sensor_adr[oid(mujoco.mjtObj.mjOBJ_SENSOR, n)] for n in C.FALL_CONTACT_SENSORS]
        if adr != sorted(adr) or adr[0] != 0 or fall != list(range(*C.SENSOR_FALL_CONTACTS.indices(99))):
            raise ValueError("sensors must be declared in the order of constants.OBS_* and SENSOR_*")

    # --- reads ------------------------------------------------------------------------------------
    def load_cells(self, data: mujoco.MjData) -> np.ndarray:
        """The eight load-cell forces [N], LOAD_CELLS order (a view)."""
        return data.sensordata[C.OBS_LOAD_CELLS]

    def ankle_midpoint(self, data: mujoco.MjData) -> np.ndarray:
        """Midpoint of the two ankle axes in the world frame [m]."""
        return 0.5 * (data.xpos[self.feet[0]] + data.xpos[self.feet[1]])

    def cop(self, data: mujoco.MjData, r_slope: np.ndarray) -> np.ndarray:
        """CoP from the load cells (eq. (D.2), in 2-D) in the slope frame at the ankle midpoint.

        Returns ``[x_forward, y_left]`` [m]; NaN when the load cells carry no load.
        """
        f = data.sensordata[C.OBS_LOAD_CELLS]
        f_all = f.sum()  # eq. (D.3)
        if f_all <= 1e-9:
            return np.array([np.nan, np.nan])
        xpos = data.xpos
        p = f @ data.site_xpos[self.load_cell_sites] / f_all
        p -= 0.5 * (xpos[self.feet[0]] + xpos[self.feet[1]])
        return p @ r_slope[:, :2]

    def coupling_error(self, data: mujoco.MjData) -> tuple[float, float]:
        """Violation of the differential and parallel-sway couplings [rad]."""
        q = data.qpos
        diff = q[self.qpos[C.HIP_PITCH_L]] + q[self.qpos[C.HIP_PITCH_R]]
        sway = q[self.qpos[C.HIP_ROLL_L]] - q[self.qpos[C.HIP_ROLL_R]]
        return float(diff), float(sway)

    def non_sole_contact(self, data: mujoco.MjData) -> bool:
        """True if the hip structure or a leg touches anything (a fall); feet touch only by their pads."""
        return bool(data.sensordata[C.SENSOR_FALL_CONTACTS].any())
