"""What an episode measures: the record's definitions and the meter that reads them from the simulator.

Per episode (the keys of the JSON's ``episodes``; see ``DEFINITIONS``): distance along the slope,
mean speed, fall and why, heading drift, CoP margin to the support polygon, cost of transport, the
fraction of steps with a saturated actuator (:mod:`biped_slope_env.eval.stats` summarises them per cell).

Success: no fall, the full episode, and at least ``success_distance`` along the slope; by default
0.6 m per 60 s (1 cm/s on average, the walking baseline's criterion), scaled linearly with the episode length.

Cost of transport (mechanical, positive work only): ``CoT = W+ / (m g d)`` with ``W+`` the sum, over
control steps and the six drives, of the drive's work ``W_i`` at its output over the step (where the
drive is within its current limit, its torque ``G u - b v`` integrated with the speed linear over the
step; at the limit, the torque times the change ``dq_i`` of its motor-axis coordinate, the encoder
angle: a joint, or a hip tendon), counted where positive; ``m`` the robot's mass, ``g`` gravity and
``d`` the distance walked along the slope. Negative work (braking) is not credited;
``cost_of_transport_abs`` counts it as positive. The CoT is undefined (null) below 1 cm of progress. It
is the work at the output shafts, not the electrical energy (no winding losses).

Thermal load: the hottest winding over the episode (the env's two-node RE25 model, from ambient at
reset) and, per drive, the RMS of its torque over its peak torque; ``rms_torque_over_continuous`` is
the largest over the continuous rating (0.5 of the peak), > 1 meaning a drive above its continuous
torque on average.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.sim import fixed_order

SUCCESS_SPEED = 0.01  # [m/s]: 0.6 m in 60 s, the success criterion of the walking baseline


LOADED_FOOT_FRACTION = 0.02  # a foot is in the support polygon when it carries > 2 % of the weight


MIN_COT_DISTANCE = 0.01  # [m]: below this forward distance the cost of transport is undefined (null)


DEFINITIONS = {
    "policy": "the policy spec: cop, hold, zero or the model folder (the benchmark's label)",
    "slope_deg": "gradient along the walking direction, positive uphill [deg]",
    "cross_slope_deg": "gradient across it, positive = left side higher [deg]",
    "seed": "reset seed of the episode (draws the small initial root velocity)",
    "steps": "control steps run (100 Hz by default)",
    "distance_m": "displacement of the robot's centre of mass along the slope's walking direction, at the "
    "end of the episode (info['distance']) [m]",
    "mean_speed_mps": "distance_m / duration_s [m/s]",
    "duration_s": "simulated time until the episode ended (fall, divergence or the time limit) [s]",
    "fell": "the env terminated the episode (a fall); a divergence is not a fall, nor a success",
    "end_reason": "'time_limit', a fall ('tilt', 'height', 'contact') or a divergence ('mujoco_warning:...', "
    "'diverged')",
    "success": "end_reason == 'time_limit' and distance_m >= success_distance_m",
    "heading_drift_deg": "yaw of the hip structure about the floor normal at the end minus at the start "
    "(x axis projected on the slope plane; positive = turned left) [deg]",
    "cop_margin_min_m": "smallest signed distance of the CoP (info['cop']) to the edge of the support "
    "polygon over the steps with load (positive inside) [m]; the polygon is the convex hull, in the "
    "slope plane, of the load-cell positions of the feet that carry more than 2 % of the weight",
    "cop_margin_mean_m": "mean of the same signed distance over the steps with load [m]",
    "cop_margin_p05_m": "its 5th percentile over the steps with load [m] (0 = the CoP on an edge: the "
    "foot about to tip)",
    "positive_work_j": "mechanical positive work of the six drives at their output shafts: per control "
    "step and actuator W = int tau dq (tau = G u - b v within the current limit, v linear over the step; "
    "at the limit tau dq, dq the change of the motor-axis coordinate), summed over max(W, 0) [J]",
    "cost_of_transport": "positive_work_j / (m g distance_m), m the robot's mass; null when distance_m < "
    "0.01 m (dimensionless)",
    "cost_of_transport_abs": "the same with |W| (positive and negative work) instead of max(W, 0)",
    "saturation_fraction": "fraction of control steps with any drive at its current limit (peak torque)",
    "return": "sum of the env's rewards",
    "winding_temp_max_c": "hottest motor winding over the episode and the six drives "
    "(info['winding_temp_c'], the RE25's two-node thermal model of biped_slope_env.model.motor, from ambient "
    "at reset) [deg C]",
    "winding_temp_end_c": "the six windings' temperatures at the end, actuator order [deg C]",
    "rms_torque_normalised": "RMS over the episode of each drive's torque over its peak torque, actuator "
    "order (the continuous rating is 1 / motor.PEAK_FACTOR = 0.5)",
    "rms_torque_over_continuous": "the largest of rms_torque_normalised over the continuous rating (> 1: a "
    "drive above its continuous torque on average)",
    "friction_insufficient": "the env's flag at reset: the sampled floor friction cannot hold the slope "
    "(mu < tan(steepest gradient) + margin); null when the env does not report it",
    "randomization": "the values the env drew for the episode (info['randomization'] at reset; a "
    "non-finite value, such as push_time without a push, as null); null when randomisation is off",
}


def default_success_distance(seconds: float) -> float:
    """0.6 m per 60 s (1 cm/s on average), scaled linearly with the episode length [m]."""
    return SUCCESS_SPEED * seconds


def _pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    i, j = np.triu_indices(n, k=1)
    return i, j


_PAIRS = {n: _pairs(n) for n in (4, 8)}


def support_margin(p: np.ndarray, points: np.ndarray) -> float:
    """Signed distance of ``p`` to the boundary of the convex hull of ``points`` (2-D): positive inside.

    The hull's edges are the point pairs with every other point on one side of their line; inside, the
    margin is the smallest distance to an edge line, outside it is minus the distance to the nearest
    edge segment. NaN if the points span no area.
    """
    n = len(points)
    i, j = _PAIRS[n] if n in _PAIRS else _pairs(n)
    a, e = points[i], points[j] - points[i]
    length = np.hypot(e[:, 0], e[:, 1])
    ok = length > 1e-9
    a, e, length = a[ok], e[ok], length[ok]
    side = e[:, :1] * (points[None, :, 1] - a[:, None, 1]) - e[:, 1:] * (points[None, :, 0] - a[:, None, 0])
    tol = 1e-12
    left, right = (side >= -tol).all(axis=1), (side <= tol).all(axis=1)
    edge = (left | right) & ~(left & right)  # all points on one line: no area
    if not edge.any():
        return math.nan
    a, e, length = a[edge], e[edge], length[edge]
    sign = np.where(left[edge], 1.0, -1.0)
    d_line = sign * (e[:, 0] * (p[1] - a[:, 1]) - e[:, 1] * (p[0] - a[:, 0])) / length
    if (d_line >= 0).all():
        return float(d_line.min())
    t = np.clip(((p - a) * e).sum(axis=1) / (length * length), 0.0, 1.0)
    closest = a + t[:, None] * e
    return -float(np.hypot(closest[:, 0] - p[0], closest[:, 1] - p[1]).min())


def actuator_coordinate_matrix(model: mujoco.MjModel, velocity: bool = False) -> np.ndarray:
    """Matrix A (nu x nq) with A @ qpos = each actuator's motor-axis coordinate (joint or fixed tendon);
    with ``velocity=True`` (nu x nv), A @ qvel = its speed."""
    jnt = model.jnt_dofadr if velocity else model.jnt_qposadr
    A = np.zeros((model.nu, model.nv if velocity else model.nq))
    for i in range(model.nu):
        trn, tid = model.actuator_trntype[i], model.actuator_trnid[i, 0]
        if trn == mujoco.mjtTrn.mjTRN_JOINT:
            A[i, jnt[tid]] = 1.0
        elif trn == mujoco.mjtTrn.mjTRN_TENDON:
            adr, num = model.tendon_adr[tid], model.tendon_num[tid]
            for w in range(adr, adr + num):
                if model.wrap_type[w] != mujoco.mjtWrap.mjWRAP_JOINT:
                    raise ValueError(
                        f"actuator {i} drives a spatial tendon; only fixed tendons are supported"
                    )
                A[i, jnt[model.wrap_objid[w]]] += model.wrap_prm[w]
        else:
            raise ValueError(f"actuator {i} has an unsupported transmission {trn}")
    return A


class EpisodeMeter:
    """Measures one episode from the simulator (the policy never sees any of this)."""

    def __init__(self, env: gym.Env):
        base = env.unwrapped
        self.base = base
        model = base.model
        self.index = base.index
        self.A = actuator_coordinate_matrix(model)
        self.A_vel = actuator_coordinate_matrix(model, velocity=True)
        self.gear = model.actuator_gear[:, 0].copy()
        self.mass = float(model.body_subtreemass[self.index.torso])
        self.g = float(np.linalg.norm(model.opt.gravity))
        self.dt = float(base.dt)
        self.loaded = LOADED_FOOT_FRACTION * self.mass * self.g
        # Joint-side torque over the drive's peak torque: actuator force x gear / tau_max.
        self.torque_scale = self.gear / np.array([d.torque_limit for d in motor.DRIVES])
        # A drive at its current limit: the actuator force at its forcerange (MuJoCo's clamp).
        self.force_limit = model.actuator_forcerange[:, 1] * (1.0 - 1e-9)

    def start(self) -> None:
        data = self.base.data
        self.r = self.base.slope_frame.copy()
        self.yaw0 = self._yaw()
        self.q_prev = fixed_order.matmul(self.A, data.qpos)
        self.v_prev = fixed_order.matmul(self.A_vel, data.qvel)
        self.work_pos = 0.0
        self.work_abs = 0.0
        self.saturated = 0
        self.steps = 0
        self.margins: list[float] = []
        self.torque_sq = np.zeros(len(self.gear))
        self.winding_max = -math.inf
        self.winding_end: list[float] | None = None

    def _yaw(self) -> float:
        x_body = self.base.data.xmat[self.index.torso].reshape(3, 3)[:, 0]
        x = fixed_order.matmul(self.r.T, x_body)
        return math.atan2(x[1], x[0])

    def step(self, info: dict[str, Any]) -> None:
        data = self.base.data
        self.steps += 1
        if np.any(np.abs(data.actuator_force) >= self.force_limit):
            self.saturated += 1
        q, v = fixed_order.matmul(self.A, data.qpos), fixed_order.matmul(self.A_vel, data.qvel)
        # Work of each drive over the step, in actuator units (length gear x q, force F): within the
        # current limit F = g u + beta v (the envelope's affine law, u held over the step), so
        # W = g u dL + beta int v^2 dt with v linear over the step; at the limit F is constant, W = F dL;
        # across it, the mean of the forces at the step's two ends times dL.
        m = self.base.model
        gear = m.actuator_gear[:, 0]
        g, beta = m.actuator_gainprm[:, 0], m.actuator_biasprm[:, 2]
        v0, v1, dL = gear * self.v_prev, gear * v, gear * (q - self.q_prev)
        f_free0 = g * data.ctrl + beta * v0
        f0 = np.clip(f_free0, m.actuator_forcerange[:, 0], m.actuator_forcerange[:, 1])
        f1 = data.actuator_force
        free = (f0 == f_free0) & (np.abs(f1) < self.force_limit)
        v_sq_dt = (v0 * v0 + v0 * v1 + v1 * v1) / 3.0 * self.dt
        w = np.where(free, g * data.ctrl * dL + beta * v_sq_dt, 0.5 * (f0 + f1) * dL)
        self.q_prev, self.v_prev = q, v
        self.work_pos += float(np.maximum(w, 0.0).sum())
        self.work_abs += float(np.abs(w).sum())
        self.torque_sq += (data.actuator_force * self.torque_scale) ** 2
        windings = info.get("winding_temp_c")
        if windings is not None:
            self.winding_max = max(self.winding_max, float(np.max(windings)))
            self.winding_end = [float(t) for t in windings]
        if info["cop_valid"]:
            cop = np.asarray(info["cop"], dtype=float)
            f = data.sensordata[C.OBS_LOAD_CELLS]
            per_foot = f.reshape(2, 4).sum(axis=1)
            feet = per_foot > self.loaded
            if feet.any():
                sites = self.index.load_cell_sites.reshape(2, 4)[feet].ravel()
                # In the frame info["cop"] is in: the slope's (on ramps, the segment's under the ankles).
                rel = data.site_xpos[sites] - self.index.ankle_midpoint(data)
                pts = fixed_order.matmul(rel, self.base.slope_frame[:, :2])
                margin = support_margin(cop, pts)
                if math.isfinite(margin):
                    self.margins.append(margin)

    def heading_drift_deg(self) -> float:
        d = self._yaw() - self.yaw0
        return math.degrees((d + math.pi) % (2 * math.pi) - math.pi)
