"""Named, precomputed-index reads of the biped's state from MuJoCo (dm_control style).

Everything here is looked up once, in :class:`BipedIndex`, so the per-step reads are array slices.
:class:`BipedViews` goes one step further for a hot loop: it binds the numpy views of one ``MjData``
once (they are views into MjData's memory and stay valid for its lifetime), so a per-step read costs
no attribute lookup and no fancy-indexing copy, and the scalar kernels below do the arithmetic of
a step on Python floats.
"""

from __future__ import annotations

import math
import operator

import mujoco
import numpy as np

from biped_slope_env.model import constants as C
from biped_slope_env.sim.terrain import slope_rotation

__all__ = ["BipedIndex", "BipedViews", "cop_of_sums", "cop_xy", "dot3", "load_sums", "slope_rotation"]


# --- Kernels, on floats or on rows ------------------------------------------------------------
# The per-step reads below work on Python floats: for vectors of three to eight elements, NumPy's
# per-call overhead (about 1 us warm, several us right after mj_step has flushed the caches) is far
# larger than the arithmetic. They agree with the NumPy expressions named in their docstrings to
# rounding (tests/envs/test_speed_identity.py, rtol 1e-12). Each one is only + - * / on the entries of
# its arguments, so an entry may also be an array holding that entry for N rows (a column, e.g.
# ``sensordata[:, i]`` of N stacked rows): the same operations in the same order then give each row the
# bits of the float call (tests/sim/test_row_kernels.py); a batched step calls them so.


def dot3(a: list[float], b: list[float]) -> float:
    """``np.dot(a, b)`` of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def load_sums(f, p) -> tuple:
    """Eq. (D.3)'s total force and eq. (D.2)'s numerator: ``(f_all, x, y, z)`` with ``f_all = sum_i f_i``
    and ``(x, y, z) = sum_i f_i p_i`` (running sums in cell order); ``f`` the eight cell forces [N],
    ``p`` their positions ``(x0, y0, z0, x1, ...)`` [m]."""
    f_all = sum(f)
    x = y = z = 0.0
    for i, fi in enumerate(f):
        x = x + fi * p[3 * i]
        y = y + fi * p[3 * i + 1]
        z = z + fi * p[3 * i + 2]
    return f_all, x, y, z


def swing_share(sensordata, left_swings: bool) -> float:
    """The swing foot's share of the load, F_swing / (F_L + F_R) (0 with no load), F each sole's four
    load cells (``C.OBS_LOAD_CELLS``: the left sole's first), each sum at least 0."""
    cells = C.OBS_LOAD_CELLS
    left = max(float(sensordata[cells.start : cells.start + 4].sum()), 0.0)
    right = max(float(sensordata[cells.start + 4 : cells.stop].sum()), 0.0)
    total = left + right
    swing = left if left_swings else right
    return swing / total if total > 0.0 else 0.0


def heading_cos(xmat) -> float:
    """cos psi of a body's yaw psi off the world's +x: x_x / sqrt(x_x^2 + x_y^2), x its x axis in the world
    frame (``xmat`` row-major: R[0, 0], R[1, 0]); 0 when that axis is vertical."""
    xx, xy = float(xmat[0]), float(xmat[3])
    norm = math.hypot(xx, xy)
    return xx / norm if norm > 0.0 else 0.0


def cop_of_sums(f_all, x, y, z, ankles, r_slope) -> tuple:
    """The CoP ``P = (x, y, z) / f_all`` minus the ankle midpoint, on the slope frame's x and y axes:
    ``(x_forward, y_left)`` [m]; ``f_all`` must be > 0 (the caller guards the unloaded cells)."""
    px = x / f_all - 0.5 * (ankles[0] + ankles[3])  # minus the ankle midpoint
    py = y / f_all - 0.5 * (ankles[1] + ankles[4])
    pz = z / f_all - 0.5 * (ankles[2] + ankles[5])
    r = r_slope
    return r[0] * px + r[3] * py + r[6] * pz, r[1] * px + r[4] * py + r[7] * pz


def cop_xy(
    f: list[float], p: tuple[float, ...], ankles: tuple[float, ...], r_slope: list[float]
) -> tuple[float, float]:
    """CoP of the load cells, eq. (D.2) in 2-D, in the slope frame at the ankle midpoint.

    ``P = sum_i f_i p_i / f_all`` with ``f_all = sum_i f_i`` (eq. (D.3)): ``f`` the eight cell forces
    [N], LOAD_CELLS order; ``p`` their positions in the world frame [m], ``(x0, y0, z0, x1, ...)``;
    ``ankles`` the left then the right ankle position [m]; ``r_slope`` the slope frame's rotation,
    flattened row-major. Returns ``(x_forward, y_left)`` [m] of P minus the ankle midpoint, projected
    on the slope frame's x and y axes; NaN when the cells carry no load (f_all <= 1e-9 N).
    :func:`load_sums` then :func:`cop_of_sums` (on rows, the caller masks the unloaded ones).

    ``(f @ p.reshape(8, 3) / f.sum() - 0.5 * (a_l + a_r)) @ r_slope[:, :2]`` in NumPy.
    """
    f_all, x, y, z = load_sums(f, p)
    if f_all <= 1e-9:
        return math.nan, math.nan
    return cop_of_sums(f_all, x, y, z, ankles, r_slope)


class BipedViews:
    """Numpy views of one ``MjData`` for the quantities read every control step.

    Created by :meth:`BipedIndex.views`. The arrays are views into MjData's memory (they always show
    the current state), bound once so that a per-step read costs no attribute lookup and no
    fancy-indexing copy; they must not be kept past the life of ``data``. The ``*_of`` getters pick
    a body's or site's coordinates out of the flat lists ``xpos.tolist()`` and ``site_xpos.tolist()``.
    """

    __slots__ = (
        "data",
        "ctrl",
        "actuator_force",
        "actuator_velocity",
        "qvel",
        "obs",
        "sensordata",
        "warning_number",
        "xpos",
        "site_xpos",
        "torso_com",
        "torso_xmat",
        "torso_xpos_of",
        "ankles_of",
        "load_cells_of",
    )

    def __init__(self, index: BipedIndex, data: mujoco.MjData):
        self.data = data
        self.ctrl = data.ctrl
        self.actuator_force = data.actuator_force
        self.actuator_velocity = data.actuator_velocity
        self.qvel = data.qvel
        self.obs = data.sensordata[: C.OBS_SENSOR_DIM]
        self.sensordata = data.sensordata
        self.warning_number = data.warning.number
        self.xpos = data.xpos.reshape(-1)
        self.site_xpos = data.site_xpos.reshape(-1)
        if not (np.shares_memory(self.xpos, data.xpos) and np.shares_memory(self.site_xpos, data.site_xpos)):
            raise ValueError("MjData.xpos and site_xpos must be contiguous")
        self.torso_com = data.subtree_com[index.torso]
        self.torso_xmat = data.xmat[index.torso]

        def coords(ids) -> list[int]:
            return [3 * int(i) + j for i in ids for j in range(3)]

        self.torso_xpos_of = operator.itemgetter(*coords([index.torso]))
        self.ankles_of = operator.itemgetter(*coords(index.feet))
        self.load_cells_of = operator.itemgetter(*coords(index.load_cell_sites))

    def cop(
        self, r_slope: list[float], sensordata: list[float] | None = None, xpos: list[float] | None = None
    ) -> tuple[float, float]:
        """:func:`cop_xy` of the current state, ``r_slope`` flattened row-major; ``sensordata`` and
        ``xpos`` are this step's ``tolist()`` of the views if already read (read here if None)."""
        s = self.sensordata.tolist() if sensordata is None else sensordata
        x = self.xpos.tolist() if xpos is None else xpos
        return cop_xy(
            s[C.OBS_LOAD_CELLS], self.load_cells_of(self.site_xpos.tolist()), self.ankles_of(x), r_slope
        )

    def non_sole_contact(self, sensordata: list[float] | None = None) -> bool:
        """Same as :meth:`BipedIndex.non_sole_contact`."""
        s = self.sensordata.tolist() if sensordata is None else sensordata
        return any(s[C.SENSOR_FALL_CONTACTS])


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
        return np.array(self.views(data).cop(np.asarray(r_slope, dtype=float).ravel().tolist()))

    def views(self, data: mujoco.MjData) -> BipedViews:
        """The per-step views of ``data`` this index names, bound once (see :class:`BipedViews`)."""
        return BipedViews(self, data)

    def coupling_error(self, data: mujoco.MjData) -> tuple[float, float]:
        """Violation of the differential and parallel-sway couplings [rad]."""
        q = data.qpos
        diff = q[self.qpos[C.HIP_PITCH_L]] + q[self.qpos[C.HIP_PITCH_R]]
        sway = q[self.qpos[C.HIP_ROLL_L]] - q[self.qpos[C.HIP_ROLL_R]]
        return float(diff), float(sway)

    def non_sole_contact(self, data: mujoco.MjData) -> bool:
        """True if the hip structure or a leg touches anything (a fall); feet touch only by their pads."""
        return bool(data.sensordata[C.SENSOR_FALL_CONTACTS].any())
