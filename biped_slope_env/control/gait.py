"""Straight walking with CoP feedback: phase machine, references and per-phase laws (pure Python).

The gait of Section 4.3 of the paper, built on its double-support CoP law, eqs. (2)-(4). One step:

1. ``SHIFT`` (double support). The CoP reference moves from under the old stance ankle to under the
   new one: laterally ``P_d`` (the paper's reference, tracked by eqs. (2)-(4) on the hip sway and the
   ankle rolls, :mod:`biped_slope_env.control.law`), and fore-aft ``X_d``, tracked by a law of the same
   form on the legs' common pitch (both ankle pitches; the hip differential holds the angle between
   the legs, so the legs and the floor leave the body free to pitch over the feet).
2. ``LIFT`` (single support). The hip sway rolls the hip structure about the stance hip, which raises
   the unloaded foot (the legs stay parallel) to ``clearance``; the stance ankle roll keeps the CoP at
   ``P_d`` (eq. (2) form), the stance ankle pitch keeps it at ``X_d`` (eq. (2) form).
3. ``SWING``. The hip differential swings the lifted leg forward to ``step_angle``; the stance laws go on.
4. ``LAND`` (it overlaps the end of the swing). The swing foot goes down until the load cells feel the
   floor; then the next ``SHIFT`` starts, towards it.

One CoP reference and one set of gains serve every slope: no law uses the gradient. The CoP references
live in the feet's frames (the load cells), so they are the same on every slope (the paper's Fig. 4);
each law's integral of the CoP error (eqs. (7)-(8)) moves the posture until the CoP is there, so the
joint angles, not the references, change with the slope. The gravity terms (eq. (2)'s ``G``) and the
posture feedforwards refer the legs to the vertical through the IMU's pitch and roll and the encoders,
so that a cross slope needs no help from the integrals.

Phase changes never wait on a force threshold alone: SHIFT ends when the CoP has reached its reference
(and has stayed there for ``dwell``) or at a time-out; LIFT needs a minimum time and an unloaded swing
foot (held for ``dwell``) or a time-out; LAND ends at a sustained load share on the swing foot or a
time-out; SWING and the references run on the clock.

The laws of the phases (:func:`double_support`, :func:`single_support`, :func:`height_reference`) and
the phase entries (:func:`start_shift`, :func:`start_single`) are functions written once for one robot
on floats and for n robots on arrays (:class:`~biped_slope_env.control.law.MathOps`). :class:`WalkingGait`
runs them on floats (pure Python: no numpy in the per-step path, no mujoco, no gymnasium): it takes the 30
sensor values of one BipedSlope-v0 observation and returns six motor torques [N m];
:class:`~biped_slope_env.control.gait_batch.WalkingGaitBatch` runs them on the rows of an array.

Symbols (the frontal ones as in :mod:`biped_slope_env.control.law`):

- ``k``: the stance side, +1 right foot, -1 left foot (the paper's lateral axis points to the right).
- ``delta``: the hip-differential encoder (= hip_pitch_R = -hip_pitch_L). The differential keeps the
  torso pitch ``theta`` (IMU; positive leaning forward) at the mean of the legs' pitches, so the stance
  leg pitches ``psi_s = theta + k delta`` and the swing leg ``psi_w = theta - k delta`` from the vertical
  (positive: hip ahead of the ankle); ``-a_p`` is a leg's pitch from its foot's normal.
- ``s``: the hip-sway encoder; ``r``: the IMU's roll of the hip structure (positive: left side up).
  The legs' roll from the vertical is ``lambda = r + s`` (positive leaning right), the torso's roll
  from the stance foot ``rho = -a_st - s`` (``a_st`` its ankle roll; the foot flat on the floor).
  Outward from the stance foot: ``lambda_o = k lambda``, ``rho_u = k rho`` (positive lifts the swing foot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from operator import itemgetter

from biped_slope_env.control.law import (
    FLOAT_MATH,
    CoPGains,
    MathOps,
    cop_lateral,
    dphi_of_dtheta,
    jacobian,
    joint_torques,
    motor_torques_frontal,
    phi_of_theta,
    rho,
    tau_phi_law,
    theta_from_encoders,
)
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.model.params import RobotParams

HALF_PI = 0.5 * math.pi

# Phase ids (the third phase feature).
START, SHIFT, LIFT, SWING, LAND = 0, 1, 2, 3, 4
PHASE_NAMES = ("start", "shift", "lift", "swing", "land")
N_PHASE_FEATURES = 3  # sin(2 pi phase), cos(2 pi phase), phase id
MODULATED = ("step_angle", "clearance", "cop_x", "sway_cop")  # GaitConfig fields WalkingGait.modulate sets

# Observation layout of BipedSlope-v0, from biped_slope_env.model.constants: the encoder angle of each drive
# (ACTUATORS order), the first index of the velocities, load cells (left: front-outer, front-inner,
# rear-outer, rear-inner; then right in the same order), gyro and quaternion.
OBS_DIFF, OBS_SWAY, OBS_AP_L, OBS_AR_L, OBS_AP_R, OBS_AR_R = (
    C.OBS_ENCODER_POS.start + C.ACTUATORS.index(a) for a in C.ACTUATORS
)
OBS_VEL = C.OBS_ENCODER_VEL.start
OBS_LOAD = C.OBS_LOAD_CELLS.start
OBS_GYRO, OBS_QUAT = C.OBS_GYRO.start, C.OBS_QUAT.start


def _check_number(owner: str, name: str, v, low: float | None = None, strict: bool = False) -> None:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ValueError(f"{owner}.{name} must be a finite number, got {v!r}")
    if low is not None and (v < low or (strict and v == low)):
        raise ValueError(f"{owner}.{name} must be {'>' if strict else '>='} {low}, got {v!r}")


@dataclass(frozen=True)
class GaitConfig:
    """Timing and geometry of the gait: lengths [m], angles [rad], times [s], shares of the total load.

    One configuration for every slope. With the defaults the robot makes a step of about 5 cm every
    1.65 s on flat ground, 3.1 cm/s (``docs/results/walking_slopes.md``).
    """

    sway_cop: float = 0.04
    """Lateral CoP reference under the stance foot, ``|P_d|`` from the ankle midpoint. The feet's centres
    are at +-x_f = +-0.07 m and their inner edges at +-0.01 m, so 0.04 keeps 3 cm to the inner edge; a
    larger value costs sway travel, which the hip drive's back-EMF makes slow."""
    step_angle: float = 0.11
    """Hip-differential angle at touchdown, ``|delta|``: the legs end 2 step_angle apart, a step of about
    L sin(2 step_angle) (the stance leg stands about upright)."""
    clearance: float = 0.014
    """Height of the swing sole above the stance sole's plane during the swing [m]. The torso roll that
    gives it is computed from the encoders (2 l_B sin(rho_u) plus the legs' pitch), so it holds on any
    slope."""
    cop_x: float = 0.0
    """Fore-aft CoP reference under the stance foot, from its ankle, forward positive [m]."""
    t_start: float = 0.5
    """Standing still in double support before the first shift."""
    t_shift: float = 0.8
    """Duration of the minimum-jerk move of the CoP reference from foot to foot."""
    t_shift_max: float = 1.5
    """Time-out of SHIFT."""
    shift_tolerance: float = 0.015
    """SHIFT ends once ``t_shift`` has passed and the CoP lies within this distance of its reference,
    laterally and fore-aft, for ``dwell`` [m]."""
    t_lift: float = 0.35
    """Duration of the lift of the swing foot to ``clearance`` (and of the torque hand-over from the
    double-support laws)."""
    t_clear: float = 0.2
    """Least time in LIFT before SWING may start; the swing foot must also carry less than
    ``unload_share`` for ``dwell``."""
    t_lift_max: float = 0.6
    """Time-out of LIFT."""
    t_swing: float = 0.5
    """Duration of the minimum-jerk swing of the hip differential to ``step_angle``."""
    land_start: float = 0.5
    """Fraction of the swing after which LAND starts lowering the foot (the swing goes on)."""
    t_land: float = 0.2
    """Duration of the descent of LAND from the clearance to ``touch_height``."""
    touch_height: float = 0.002
    """Height of the swing sole at the end of that descent [m]; then it goes on down at ``land_speed``."""
    land_speed: float = 0.03
    """Descent speed of the swing foot after ``t_land``, until touchdown [m/s]."""
    t_land_max: float = 0.8
    """Time-out of LAND."""
    unload_share: float = 0.03
    """The swing foot counts as lifted below this share of the total load-cell force."""
    touchdown_share: float = 0.05
    """The swing foot counts as landed above this share."""
    dwell: float = 0.02
    """A load or CoP condition must hold this long, without interruption, to end a phase [s]."""

    def __post_init__(self):
        for f in fields(self):
            low = None if f.name == "cop_x" else 0.0
            _check_number("GaitConfig", f.name, getattr(self, f.name), low=low)
        for name in (
            "sway_cop",
            "step_angle",
            "clearance",
            "t_shift",
            "t_lift",
            "t_swing",
            "t_land",
            "land_speed",
        ):
            _check_number("GaitConfig", name, getattr(self, name), low=0.0, strict=True)
        for short, long in (("t_shift", "t_shift_max"), ("t_clear", "t_lift_max"), ("t_lift", "t_lift_max")):
            if getattr(self, long) < getattr(self, short):
                raise ValueError(f"GaitConfig.{long} must be >= {short}, got {getattr(self, long)!r}")
        if not 0 < self.unload_share < self.touchdown_share < 1:
            raise ValueError(
                "GaitConfig needs 0 < unload_share < touchdown_share < 1, got "
                f"{self.unload_share!r}, {self.touchdown_share!r}"
            )
        if not 0 < self.land_start <= 1:
            raise ValueError(f"GaitConfig.land_start must lie in (0, 1], got {self.land_start!r}")
        if self.sway_cop >= 0.13:
            raise ValueError(f"GaitConfig.sway_cop must lie under a foot (< 0.13 m), got {self.sway_cop!r}")
        if self.step_angle > 0.3:
            raise ValueError(f"GaitConfig.step_angle must be <= 0.3 rad, got {self.step_angle!r}")
        if not self.touch_height < self.clearance <= 0.05:
            raise ValueError(
                f"GaitConfig needs touch_height < clearance <= 0.05 m, got {self.touch_height!r}, "
                f"{self.clearance!r}"
            )
        if abs(self.cop_x) > 0.07:
            raise ValueError(
                f"GaitConfig.cop_x must lie under the foot (|cop_x| <= 0.07 m), got {self.cop_x!r}"
            )

    @property
    def t_step_nominal(self) -> float:
        """Duration of one step without waits [s]: shift, clearing and swing (LAND overlaps the swing)."""
        return self.t_shift + self.t_clear + self.t_swing


# Named gaits. "paper": the default GaitConfig; the policy "cop" walks it. "fast": the fastest
# GaitConfig that `biped-slope gait-search` found among 40 random ones (docs/results/gait_search/: no
# fall on the benchmark's grid, every winding below 125 deg C over 10-minute walks on 0 and +10 deg;
# 1.31x the paper gait's speed, geometric mean over the grid's cells): the policy "cop_fast", the
# hand-tuned ceiling a learned gait has to beat. Its fields rounded to 4 digits.
GAITS: dict[str, GaitConfig] = {
    "paper": GaitConfig(),
    "fast": GaitConfig(
        step_angle=0.1223,
        clearance=0.0157,
        t_shift=0.7475,
        t_lift=0.2951,
        t_clear=0.1497,
        t_swing=0.2909,
        t_land=0.1674,
    ),
}


@dataclass(frozen=True)
class JointPD:
    """A PD on one coordinate: K_p [N m/rad], K_d [N m s/rad]."""

    K_p: float
    K_d: float

    def __post_init__(self):
        _check_number("JointPD", "K_p", self.K_p, low=0.0)
        _check_number("JointPD", "K_d", self.K_d, low=0.0)


@dataclass(frozen=True)
class WalkingGains:
    """Every gain of the gait; one set for every slope. SI units.

    - ``frontal``: eq. (2) in double support, the paper's Fig. 5 gains (K_d 0.0005, K_p 15, K_CoP 300);
    - ``frontal_single``: the same law on the stance ankle roll in single support (the foot's own
      damping is lower than the parallelogram's, so K_d is larger and K_CoP smaller);
    - ``sagittal``: the eq. (2)-form law on the fore-aft CoP, on the legs' common pitch in double
      support and on the stance leg in single support; ``tau_cop_limit`` bounds its integral;
    - joint PDs of the swing leg (``differential``), the lift (``torso_roll``) and the swing ankle;
    - ``b_hip``, ``b_ankle_roll``: the drives' back-EMF damping [N m s/rad]
      (:mod:`biped_slope_env.model.motor`), compensated by a velocity feedforward of the references
      (the drives are voltage driven).
    """

    frontal: CoPGains = field(default_factory=CoPGains)
    frontal_single: CoPGains = field(default_factory=lambda: CoPGains(K_d=1.0, K_p=30.0, K_cop=100.0))
    sagittal: CoPGains = field(
        default_factory=lambda: CoPGains(K_d=1.0, K_p=12.0, K_cop=60.0, tau_cop_limit=0.6)
    )
    differential: JointPD = field(default_factory=lambda: JointPD(K_p=40.0, K_d=0.5))
    torso_roll: JointPD = field(default_factory=lambda: JointPD(K_p=20.0, K_d=0.5))
    swing_ankle_pitch: JointPD = field(default_factory=lambda: JointPD(K_p=6.0, K_d=0.05))
    swing_ankle_roll: JointPD = field(default_factory=lambda: JointPD(K_p=10.0, K_d=0.1))
    b_hip: float = motor.HIP.damping
    b_ankle_roll: float = motor.ANKLE_ROLL.damping

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name.startswith("b_"):
                _check_number("WalkingGains", f.name, v, low=0.0)
                continue
            kind = CoPGains if f.name in ("frontal", "frontal_single", "sagittal") else JointPD
            if not isinstance(v, kind):
                raise ValueError(f"WalkingGains.{f.name} must be a {kind.__name__}, got {type(v).__name__}")


@dataclass(frozen=True)
class GaitConstants:
    """The robot's constants in the gait's laws, from its parameters and the gains (computed once).

    - ``c_sway``, ``c_roll_L``, ``c_roll_R``: eq. (4) for this robot, the motor torques per unit
      ``tau_phi`` (the Jacobian (B.11) of the parallel legs is constant);
    - ``k_P`` [m]: the static lateral CoP of a double-support sway ``phi``, ``P = k_P sin(phi)``
      (``y_G`` of eq. (B.3));
    - ``z_com`` [m]: the height of the whole CoM above the soles (the ZMP terms of the feedforwards);
    - ``c_gravity`` [N m]: ``-(m_B + 2 m_L) g 2 rho``, the constant factor of ``G`` of eq. (5);
    - ``b_phi`` [N m s/rad]: the drives' damping along ``phi`` (``J = +-1``);
    - ``m_lean`` [kg m]: the sum of ``m`` times (ankle to CoM) of the leaning parts;
    - ``A``, ``B`` [kg m]: the fore-aft CoM offset from the stance ankle in single support is
      ``(A sin psi_s - B sin psi_w + m_B h_B sin theta) / M``;
    - ``M`` [kg], ``g`` [m/s^2], ``weight`` [N], ``mBhB`` = ``m_B h_B`` [kg m];
    - ``c_roll_hip`` [kg m]: the torso's and the swing leg's mass moment about the stance hip;
    - ``lim_frontal``, ``lim_single``, ``lim_sagittal`` [m s]: the anti-windup bounds of the three CoP
      integrals, ``|K_CoP tau_CoP| <= tau_cop_limit``.
    """

    c_sway: float
    c_roll_L: float
    c_roll_R: float
    k_P: float
    z_com: float
    c_gravity: float
    b_phi: float
    m_lean: float
    A: float
    B: float
    M: float
    g: float
    weight: float
    mBhB: float
    c_roll_hip: float
    lim_frontal: float
    lim_single: float
    lim_sagittal: float

    @classmethod
    def of(cls, p: RobotParams, gains: WalkingGains) -> GaitConstants:
        J = jacobian(theta_from_encoders(0.0, 0.0, 0.0), p)
        c_sway, c_roll_L, c_roll_R = motor_torques_frontal(joint_torques(J, 1.0))  # Eq. (4)
        M = p.total_mass
        lim_frontal, lim_single, lim_sagittal = (
            c.tau_cop_limit / c.K_cop if c.K_cop > 0 else 0.0
            for c in (gains.frontal, gains.frontal_single, gains.sagittal)
        )
        return cls(
            c_sway=c_sway,
            c_roll_L=c_roll_L,
            c_roll_R=c_roll_R,
            k_P=2.0 * rho(p) * (p.m_B + 2.0 * p.m_L) / M,
            z_com=(p.m_B * (p.L + p.h_a + p.h_B) + 2.0 * p.m_L * (p.l + p.h_a) + p.m_F * p.h_a) / M,
            c_gravity=-(p.m_B + 2.0 * p.m_L) * p.g * 2.0 * rho(p),
            b_phi=gains.b_hip + 2.0 * gains.b_ankle_roll,
            m_lean=p.m_B * p.L + 2.0 * p.m_L * p.l,
            A=p.m_L * p.l + (p.m_B + p.m_L + p.m_F) * p.L,
            B=p.m_L * (p.L - p.l) + p.m_F * p.L,
            M=M,
            g=p.g,
            weight=M * p.g,
            mBhB=p.m_B * p.h_B,
            c_roll_hip=(p.m_B + 2.0 * (p.m_L + p.m_F)) * p.l_B,
            lim_frontal=lim_frontal,
            lim_single=lim_single,
            lim_sagittal=lim_sagittal,
        )


def gait_arguments(
    dt: float, params: RobotParams, config: GaitConfig | None, gains: WalkingGains | None
) -> tuple[float, RobotParams, GaitConfig, WalkingGains]:
    """The checked arguments of a gait, ``(dt, params, config, gains)``, with the defaults filled in."""
    if isinstance(dt, bool) or not isinstance(dt, int | float) or not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
    if not isinstance(params, RobotParams):
        raise ValueError(f"params must be a RobotParams, got {type(params).__name__}")
    if config is not None and not isinstance(config, GaitConfig):
        raise ValueError(f"config must be a GaitConfig, got {type(config).__name__}")
    if gains is not None and not isinstance(gains, WalkingGains):
        raise ValueError(f"gains must be a WalkingGains, got {type(gains).__name__}")
    return float(dt), params, config or GaitConfig(), gains or WalkingGains()


# --- the laws, once for floats (one robot) and arrays (n robots) ---------------------------------------
# Each function takes the math of its operands (law.FLOAT_MATH or law.ARRAY_MATH) and, where it needs
# the gait's state, the gait ``s``: a WalkingGait, or the rows of a WalkingGaitBatch (arrays of shape
# (n,), observations ``o[i]`` of shape (n,), one entry per row). It reads and writes the attributes of
# WalkingGait's state (``reset``) by their names, and ``s.cfg``, ``s.p``, ``s.gains``, ``s.const``,
# ``s.dt`` and ``s.rate``.


def min_jerk(x: float, m: MathOps = FLOAT_MATH) -> tuple[float, float, float]:
    """Minimum-jerk blend ``10 x^3 - 15 x^4 + 6 x^5`` on x in [0, 1] (clamped): value, d/dx, d2/dx2."""
    if m.scalar:  # the ends at once; arrays evaluate the polynomial everywhere and keep it inside
        if x <= 0.0:
            return 0.0, 0.0, 0.0
        if x >= 1.0:
            return 1.0, 0.0, 0.0
    x2 = x * x
    y, dy, ddy = (
        x2 * x * (10.0 + x * (-15.0 + 6.0 * x)),
        30.0 * x2 * m.pow(1.0 - x, 2.0),
        60.0 * x * (1.0 - x) * (1.0 - 2.0 * x),
    )
    if m.scalar:
        return y, dy, ddy
    inside = (x > 0.0) & (x < 1.0)
    return (
        m.where(inside, y, m.where(x >= 1.0, 1.0, 0.0)),
        m.where(inside, dy, 0.0),
        m.where(inside, ddy, 0.0),
    )


def torso_attitude(o, m: MathOps = FLOAT_MATH) -> tuple[float, float]:
    """Torso roll (positive: left side up) and pitch (positive: leaning forward) from the vertical [rad],
    from the IMU quaternion (w, x, y, z); yaw-free: they read the world's z axis in the torso frame,
    the last row of the rotation matrix."""
    qw, qx, qy, qz = o[OBS_QUAT], o[OBS_QUAT + 1], o[OBS_QUAT + 2], o[OBS_QUAT + 3]
    zz = 1.0 - 2.0 * (qx * qx + qy * qy)
    return m.atan2(2.0 * (qy * qz + qw * qx), zz), m.atan2(-2.0 * (qx * qz - qw * qy), zz)


def left_ankle_ahead(o, p: RobotParams, m: MathOps = FLOAT_MATH) -> float:
    """Fore-aft position of the left ankle from the ankle midpoint [m], by the ankle-pitch encoders."""
    return 0.5 * p.L * (m.sin(o[OBS_AP_L]) - m.sin(o[OBS_AP_R]))


def leg_height(p: RobotParams, k, ap_st, delta, m: MathOps = FLOAT_MATH) -> float:
    """The legs' part of the swing sole's height above the stance sole's plane [m]."""
    return p.L * (m.cos(ap_st) - m.cos(ap_st + 2.0 * k * delta))


def height_reference(s, m: MathOps = FLOAT_MATH, lift: tuple | None = None) -> tuple[float, float]:
    """Swing-sole height reference [m] and its rate: the lift to the clearance, then the landing.
    ``lift``: ``min_jerk(s.t_ss / s.cfg.t_lift)`` when the caller has it."""
    cfg, rate = s.cfg, s.rate
    land = s.phase == LAND
    any_land = m.any(land)
    if any_land:
        t_phase, h_land0 = s.t_phase, s.h_land0
        x = t_phase / cfg.t_land
        y, dy, _ = min_jerk(x, m)
        span = cfg.touch_height - h_land0
        down = x < 1.0
        # Not down yet after t_land: go on at the landing speed until the load cells feel the floor.
        h_land = m.where(down, h_land0 + span * y, cfg.touch_height - cfg.land_speed * (t_phase - cfg.t_land))
        dh_land = m.where(down, span * dy / cfg.t_land * rate, -cfg.land_speed * rate)
        if m.all(land):
            return h_land, dh_land
    x, dx, _ = min_jerk(s.t_ss / cfg.t_lift, m) if lift is None else lift
    h0 = s.h0
    span = s.clearance - h0
    h, dh = h0 + span * x, span * dx / cfg.t_lift * rate
    if not any_land:
        return h, dh
    return m.where(land, h_land, h), m.where(land, dh_land, dh)


# Observation items of the stance and the swing side: (a_st, ap_st, a_sw, ap_sw, da_st, da_sw, dap_sw,
# and the stance foot's cells fo, fi, ro, ri), stance on the right foot and on the left.
_STANCE_RIGHT = itemgetter(
    OBS_AR_R, OBS_AP_R, OBS_AR_L, OBS_AP_L, OBS_VEL + OBS_AR_R, OBS_VEL + OBS_AR_L, OBS_VEL + OBS_AP_L,
    *range(OBS_LOAD + 4, OBS_LOAD + 8),
)  # fmt: skip
_STANCE_LEFT = itemgetter(
    OBS_AR_L, OBS_AP_L, OBS_AR_R, OBS_AP_R, OBS_VEL + OBS_AR_L, OBS_VEL + OBS_AR_R, OBS_VEL + OBS_AP_R,
    *range(OBS_LOAD, OBS_LOAD + 4),
)  # fmt: skip
# The last double-support torques of (ankle pitch of the stance foot, of the swing foot, swing ankle roll).
_LAST_RIGHT = itemgetter(OBS_AP_R, OBS_AP_L, OBS_AR_L)
_LAST_LEFT = itemgetter(OBS_AP_L, OBS_AP_R, OBS_AR_R)
# (ankle roll, ankle pitch) of the right foot, then of the left, from (stance roll, pitch, swing roll, pitch).
_RIGHT_FIRST, _LEFT_FIRST = itemgetter(0, 1, 2, 3), itemgetter(2, 3, 0, 1)


def double_support(s, o, P: float, F: float, m: MathOps = FLOAT_MATH) -> list[float]:
    """The six motor torques [N m] of START and SHIFT; advances the frontal and fore-aft CoP integrals
    and sets ``P_d``, ``X_d``, ``X`` and ``tau_ds``. ``P``: the lateral CoP (NaN without load), ``F``
    the total load [N]."""
    cfg, p, g, c = s.cfg, s.p, s.gains, s.const
    sin, cos, asin, _, _, where, clamp, step, any_, _, pick, _ = m
    dt, rate, k = s.dt, s.rate, s.k
    shift = s.phase == SHIFT
    x, dx, ddx = min_jerk(s.t_phase / cfg.t_shift * shift, m)  # 0 in START (the clock is >= 0)
    dx, ddx = dx / cfg.t_shift * rate, ddx / cfg.t_shift**2 * rate * rate
    tau = [0.0] * 6

    # Frontal: eqs. (2)-(4) with the gravity term and the integral (7)-(8) on the paper's P_d.
    P_from = s.P_from
    span = where(shift, k * s.sway_cop - P_from, 0.0)
    s.P_d = P_d = P_from + span * x
    dP, ddP = span * dx, span * ddx
    sw = o[OBS_SWAY]
    theta_f = (o[OBS_AR_R], HALF_PI - sw, HALF_PI + sw, -o[OBS_AR_L])  # law.theta_from_encoders
    phi = phi_of_theta(theta_f)
    dphi = dphi_of_dtheta(
        (o[OBS_VEL + OBS_AR_R], -o[OBS_VEL + OBS_SWAY], o[OBS_VEL + OBS_SWAY], -o[OBS_VEL + OBS_AR_L])
    )
    # Not NaN: no integration without load (eq. (D.3) zero); eqs. (7)-(8).
    tcf = s.tau_cop_frontal
    s.tau_cop_frontal = tcf = step(P == P, tcf, (P_d - P) * dt, c.lim_frontal)
    # phi_d of eq. (2) as a trajectory: the sway whose CoM path has the ZMP P_d
    # (y_G - z_G y_G'' / g = P_d), with the drives' damping along it as a velocity feedforward.
    # Both refer the legs to gravity: the IMU's roll r of the hip structure (parallel to the line
    # between the ankles in double support) turns the legs' lean phi from the floor normal into
    # phi + r from the vertical, so a cross slope needs no help from the integral.
    r, theta = torso_attitude(o, m)
    phi_d = asin(clamp((P_d + c.z_com * ddP / p.g) / c.k_P, 0.99))
    dphi_d = dP / (c.k_P * cos(phi_d))
    phi_d = phi_d - r
    th0, th3 = theta_f[0] - r, theta_f[3] + r
    G = c.c_gravity * cos(0.5 * (th0 + th3)) * sin(0.5 * (th3 - th0))  # law.gravity_term, Eq. (5)
    tau_phi = tau_phi_law(phi - phi_d, dphi - dphi_d, tcf, G, g.frontal)  # Eq. (2)
    tau_phi = tau_phi + c.b_phi * dphi_d
    tau[OBS_SWAY] = c.c_sway * tau_phi  # Eq. (4)
    tau[OBS_AR_L] = c.c_roll_L * tau_phi
    tau[OBS_AR_R] = c.c_roll_R * tau_phi

    # Sagittal: eq. (2) form on the legs' common pitch theta (the differential holds delta) with
    # the fore-aft CoP of both feet; X_d moves from under the old stance ankle to the new one.
    delta, dtheta = o[OBS_DIFF], o[OBS_GYRO + 1]
    x_L = left_ankle_ahead(o, p, m)
    X_from = s.X_from
    span = where(shift, -k * x_L + s.cop_x - X_from, 0.0)  # the old stance ankle: -k x_L
    s.X_d = X_d = X_from + span * x
    dX, ddX = span * dx, span * ddx
    loaded = F > 0.05 * c.weight
    f0, f1, f2, f3, f4, f5, f6, f7 = o[OBS_LOAD : OBS_LOAD + 8]
    l_x = p.l_x  # the cells sit +-l_x fore and aft of their ankle
    X = (
        (f0 + f1) * (x_L + l_x) + (f2 + f3) * (x_L - l_x) + (f4 + f5) * (l_x - x_L) - (f6 + f7) * (x_L + l_x)
    ) / where(loaded, F, 1.0)
    s.X = where(loaded, X, s.X)  # eqs. (7)-(8) on the fore-aft CoP:
    tcs = s.tau_cop_sagittal
    s.tau_cop_sagittal = tcs = step(loaded, tcs, (X_d - X) * dt, c.lim_sagittal)
    # The pitch that holds the CoM above the CoP path (its ZMP): x_G = k_X sin(theta) from the
    # ankle midpoint, the feet's mass at the ankles.
    k_X = (c.m_lean * cos(delta) + c.mBhB) / c.M
    th_d = asin(clamp((X_d + c.z_com * ddX / p.g) / k_X, 0.9))
    dth_d = dX / (k_X * cos(th_d))
    G_th = -c.weight * k_X * sin(theta)  # dV/dtheta
    tau_th = tau_phi_law(theta - th_d, dtheta - dth_d, tcs, G_th, g.sagittal)  # Eq. (2) form
    tau[OBS_AP_L] = tau[OBS_AP_R] = -0.5 * tau_th  # minimum-norm split, as eq. (4)
    gd = g.differential
    tau[OBS_DIFF] = gd.K_p * (s.hold_delta - delta) - gd.K_d * o[OBS_VEL + OBS_DIFF]
    s.tau_ds = tau
    return tau


def single_support(s, o, P: float, m: MathOps = FLOAT_MATH) -> list[float]:
    """The six motor torques [N m] of LIFT, SWING and LAND; advances the stance foot's CoP integrals."""
    cfg, p, g, c = s.cfg, s.p, s.gains, s.const
    sin, cos, asin, _, _, where, clamp, step, any_, _, pick, _ = m
    dt, rate, k = s.dt, s.rate, s.k
    right = k > 0
    delta, sw, ddelta, ds = o[OBS_DIFF], o[OBS_SWAY], o[OBS_VEL + OBS_DIFF], o[OBS_VEL + OBS_SWAY]
    a_st, ap_st, a_sw, ap_sw, da_st, da_sw, dap_sw, fo, fi, ro, ri = pick(
        right, o, _STANCE_RIGHT, _STANCE_LEFT
    )
    r, theta = torso_attitude(o, m)
    dtheta = o[OBS_GYRO + 1]
    lift = min_jerk(s.t_ss / cfg.t_lift, m)  # the lift, and the hand-over from double support
    handover = lift[0]  # 1 from t_lift on
    handing = handover < 1.0
    any_handing = any_(handing)
    last = s.tau_ds

    # -- frontal, torso roll: the swing sole's height, with the gravity moment about the stance hip --
    rho_u, drho_u = k * (-a_st - sw), k * (-da_st - ds)  # from the stance foot (the lift)
    # From the vertical (the gravity terms): the IMU's roll r of the hip structure and the hip sway.
    rho_uw = k * r
    lam_o, dlam_o = k * (r + sw), k * (o[OBS_GYRO] + ds)
    h_legs = leg_height(p, k, ap_st, delta, m)
    h_ref, dh_ref = height_reference(s, m, lift)
    rho_ref = asin(clamp((h_ref - h_legs) / (2.0 * p.l_B), 0.9))
    drho_ref = dh_ref / (2.0 * p.l_B * cos(rho_ref))
    cr, sr = cos(rho_uw), sin(rho_uw)
    dV_drho = c.g * (c.c_roll_hip * cr - c.mBhB * sr)
    gr = g.torso_roll
    tau_rho = gr.K_p * (rho_ref - rho_u) + gr.K_d * (drho_ref - drho_u) + dV_drho + g.b_hip * drho_ref
    tau_s = -k * tau_rho  # the generalised force on rho_u is -k tau_s
    if any_handing:  # bumpless: from the last double-support sway torque while the foot unloads
        tau_s = where(handing, last[OBS_SWAY] + handover * (tau_s - last[OBS_SWAY]), tau_s)

    # -- frontal, stance ankle roll: eq. (2) form on lambda_o with the lateral CoP --
    tcs1 = s.tau_cop_single  # not NaN; eqs. (7)-(8), outward positive
    s.tau_cop_single = tcs1 = step(P == P, tcs1, k * (s.P_d - P) * dt, c.lim_single)
    # The lean that puts the whole CoM above P_d (outward offset u from the stance ankle), statically.
    u_ref = (k * s.P_d - p.x_f) * c.M
    sin_lam = (u_ref + c.c_roll_hip * cr - c.mBhB * sr) / c.m_lean
    lam_d = asin(clamp(sin_lam, 0.99))
    # dV/dlambda_o at fixed rho_u: the legs rotate, the parts above the stance hip translate.
    dV_dlam = -c.g * sin(lam_o) * c.m_lean
    tau_lam = tau_phi_law(lam_o - lam_d, dlam_o, tcs1, dV_dlam, g.frontal_single)  # Eq. (2) form
    # The generalised force on lambda_o is k (tau_s - b_hip ds - tau_ar_st): the stance ankle also
    # takes the sway's net torque (its drive damping included) off the stance leg.
    tau_ar_st = tau_s - g.b_hip * ds - k * tau_lam

    # -- sagittal, stance leg: eq. (2) form on psi_s with the fore-aft CoP of the stance foot --
    psi_s, psi_w = theta + k * delta, theta - k * delta
    dpsi_s = dtheta + k * ddelta
    sin_th, sin_w = sin(theta), sin(psi_w)
    # The stance pitch that keeps the CoM above the CoP reference while the swing leg moves,
    # blended in from the posture at the end of double support.
    psi_d = asin(clamp((s.cop_x * c.M + c.B * sin_w - c.mBhB * sin_th) / c.A, 0.9))
    psi0 = s.psi0
    psi_d = psi0 + (psi_d - psi0) * handover
    F_st = fo + fi + ro + ri
    loaded = F_st > 0.05 * c.weight
    X = p.l_x * (fo + fi - ro - ri) / where(loaded, F_st, 1.0)  # eqs. (7)-(8) on the stance foot's CoP:
    tcs = s.tau_cop_sagittal
    s.tau_cop_sagittal = tcs = step(loaded, tcs, (s.cop_x - X) * dt, c.lim_sagittal)
    torso = 0.5 * c.mBhB * sin_th
    dV_dpsi_s = -c.g * (c.A * sin(psi_s) + torso)
    dV_dpsi_w = c.g * (c.B * sin_w - torso)
    tau_psi = tau_phi_law(psi_s - psi_d, dpsi_s, tcs, dV_dpsi_s, g.sagittal)  # Eq. (2) form

    # -- sagittal, swing leg: the differential to the touchdown angle, with the swing leg's gravity --
    x, dx, _ = min_jerk(s.t_sw / cfg.t_swing * (s.phase != LIFT), m)  # 0 in LIFT (the clock is >= 0)
    dx = dx / cfg.t_swing * rate
    delta0 = s.delta0
    span = k * s.step_angle - delta0  # k = +1: the left foot swings forward, delta rises
    d_ref, dd_ref = delta0 + span * x, span * dx
    gd = g.differential
    tau_d = gd.K_p * (d_ref - delta) + gd.K_d * (dd_ref - ddelta) - 2.0 * k * dV_dpsi_w + g.b_hip * dd_ref
    # Generalised forces: on psi_s -tau_ap_st + k (tau_d - b_hip ddelta) / 2, the differential's net
    # torque (its drive damping included); on psi_w the opposite of the second term.
    tau_ap_st = 0.5 * k * (tau_d - g.b_hip * ddelta) - tau_psi

    # -- swing foot parallel to the stance foot --
    sp, sq = g.swing_ankle_pitch, g.swing_ankle_roll
    tau_ap_sw = sp.K_p * (ap_st + psi_s - psi_w - ap_sw) - sp.K_d * dap_sw
    tau_ar_sw = sq.K_p * (a_st - a_sw) + sq.K_d * (da_st - da_sw)

    if any_handing:
        # Bumpless hand-over from the last double-support torques while the swing foot unloads; the
        # stance ankle roll acts at once (it carries the whole lateral balance when the foot lifts).
        last_d = last[OBS_DIFF]
        last_ap_st, last_ap_sw, last_ar_sw = pick(right, last, _LAST_RIGHT, _LAST_LEFT)
        tau_d = where(handing, last_d + handover * (tau_d - last_d), tau_d)
        tau_ap_st = where(handing, last_ap_st + handover * (tau_ap_st - last_ap_st), tau_ap_st)
        tau_ap_sw = where(handing, last_ap_sw + handover * (tau_ap_sw - last_ap_sw), tau_ap_sw)
        tau_ar_sw = where(handing, last_ar_sw + handover * (tau_ar_sw - last_ar_sw), tau_ar_sw)
    tau = [0.0] * 6
    tau[OBS_DIFF], tau[OBS_SWAY] = tau_d, tau_s
    tau[OBS_AR_R], tau[OBS_AP_R], tau[OBS_AR_L], tau[OBS_AP_L] = pick(
        right, (tau_ar_st, tau_ap_st, tau_ar_sw, tau_ap_sw), _RIGHT_FIRST, _LEFT_FIRST
    )
    return tau


def start_shift(s, o, m: MathOps = FLOAT_MATH) -> None:
    """Enter SHIFT: the CoP references start where they are, the double-support integrals at zero."""
    s.phase, s.t_phase, s.dwell = SHIFT, 0.0, 0.0
    s.P_from = s.P_d
    # The fore-aft CoP reference starts under the old stance ankle (the other foot than the new
    # stance foot), placed from the ankle midpoint by the ankle-pitch encoders.
    x_L = left_ankle_ahead(o, s.p, m)
    s.X_from = s.X_d = s.X = s.cop_x + s.k * x_L
    s.tau_cop_frontal = 0.0
    s.tau_cop_sagittal = 0.0
    s.hold_delta = o[OBS_DIFF]


def start_single(s, o, m: MathOps = FLOAT_MATH) -> None:
    """Enter LIFT: the postures the single-support references start from; its integrals at zero."""
    k, delta = s.k, o[OBS_DIFF]
    a_st, ap_st = m.pick(k > 0, o, itemgetter(OBS_AR_R, OBS_AP_R), itemgetter(OBS_AR_L, OBS_AP_L))
    s.phase, s.t_phase, s.dwell = LIFT, 0.0, 0.0
    s.t_ss = 0.0
    # The swing sole's height above the stance sole's plane: the legs' part and 2 l_B sin(rho_u).
    s.h0 = leg_height(s.p, k, ap_st, delta, m) + 2.0 * s.p.l_B * m.sin(k * (-a_st - o[OBS_SWAY]))
    s.psi0 = torso_attitude(o, m)[1] + k * delta
    s.delta0 = delta
    s.X_d = s.X = s.cop_x
    s.tau_cop_single = 0.0
    s.tau_cop_sagittal = 0.0


class WalkingGait:
    """The walking controller of one robot: phase machine and per-phase laws.

    ``update(o)`` takes the 30 sensor values of BipedSlope-v0 (any sequence of floats, see
    ``biped_slope_env.model.constants.OBS_*``), advances the gait by ``dt`` and returns the six motor torques
    [N m] in action order. ``reset()`` restarts the clock, the phase and every integrator.
    """

    def __init__(
        self,
        dt: float,
        params: RobotParams,
        config: GaitConfig | None = None,
        gains: WalkingGains | None = None,
    ):
        self.dt, self.p, self.cfg, self.gains = gait_arguments(dt, params, config, gains)
        self.const = GaitConstants.of(self.p, self.gains)
        self.reset()

    # --- state --------------------------------------------------------------------------------------
    def reset(self) -> None:
        """Episode start: clock, phase, stance side and integrators back to their initial values."""
        self.t = 0.0
        self.phase = START
        self.t_phase = 0.0  # time in the current phase
        self.t_ss = 0.0  # time since the start of single support (LIFT)
        self.t_sw = 0.0  # time since the start of SWING
        self.k = 1  # stance side of the next single support: +1 right, -1 left
        self.steps = 0  # completed steps (touchdowns)
        self.P_d = self.P_from = 0.0  # lateral CoP reference [m], paper's frame (from the ankle midpoint)
        # Fore-aft CoP reference and last measurement [m]: from the ankle midpoint in double support,
        # from the stance ankle in single support (the same point at the hand-over).
        self.X_d = self.X_from = self.X = 0.0
        self.tau_cop_frontal = 0.0  # eq. (7), double support
        self.tau_cop_single = 0.0  # eq. (7) on the stance ankle roll
        self.tau_cop_sagittal = 0.0  # the fore-aft counterpart
        self.dwell = 0.0  # how long the condition that ends the phase has held [s]
        self.hold_delta: float | None = None  # differential angle held in double support
        self.psi0 = self.delta0 = 0.0  # stance pitch and differential at the start of single support
        self.h0 = self.h_land0 = 0.0  # swing-sole height reference at the start of LIFT and of LAND
        self.tau_ds = [0.0] * 6  # the last double-support torques (start of the LIFT hand-over)
        # Modulation (modulate()): the clock rate, and the geometry in force (the config's until the
        # first phase entry) and the values to latch at the next one.
        cfg = self.cfg
        self.rate = 1.0
        self.sway_cop, self.cop_x = cfg.sway_cop, cfg.cop_x
        self.step_angle, self.clearance = cfg.step_angle, cfg.clearance
        self._next = {name: getattr(cfg, name) for name in MODULATED}

    def modulate(
        self,
        rate: float = 1.0,
        step_angle: float | None = None,
        clearance: float | None = None,
        cop_x: float | None = None,
        sway_cop: float | None = None,
    ) -> None:
        """Reshape the gait from outside, as a trajectory generator modulated by a policy (PMTG,
        Iscen et al., 2018).

        ``rate`` (> 0) runs the gait's clock that many times faster from the next ``update``: every
        reference, duration and time-out of the phases scales by 1/rate, and the references' velocity and
        acceleration feedforwards by rate and rate^2; the integrators and ``dwell`` stay on real time.
        The geometry (a ``GaitConfig`` field's value, ``None`` for the config's) takes effect at the next
        phase entry that uses it, so a reference never jumps within a phase: ``sway_cop`` at the next
        SHIFT, ``step_angle`` and ``clearance`` at the next LIFT, ``cop_x`` at both. With every argument at
        its default the gait is the configured one, bit for bit.
        """
        if not (rate > 0.0 and math.isfinite(rate)):
            raise ValueError(f"rate must be a finite number > 0, got {rate!r}")
        cfg, nxt = self.cfg, self._next
        for name, v, lo, hi in (
            ("step_angle", step_angle, 0.0, 0.3),
            ("clearance", clearance, cfg.touch_height, 0.05),
            ("cop_x", cop_x, -0.07, 0.07),
            ("sway_cop", sway_cop, 0.0, 0.13),
        ):
            if v is None:
                nxt[name] = getattr(cfg, name)
            elif lo < v <= hi or (name == "cop_x" and v == lo):
                nxt[name] = v
            else:
                raise ValueError(f"{name} must lie in ({lo}, {hi}], got {v!r}")
        self.rate = rate

    @property
    def phase_fraction(self) -> float:
        """Position in the stride (two steps) in [0, 1): 0 at the start of a shift to the right foot.

        Each step is half the stride, divided by the nominal durations of SHIFT, LIFT (``t_clear``) and
        the swing; a phase that runs longer stays at its end.
        """
        cfg = self.cfg
        if self.phase == START:
            return 0.0
        if self.phase == SHIFT:
            x = min(self.t_phase, cfg.t_shift)
        elif self.phase == LIFT:
            x = cfg.t_shift + min(self.t_phase, cfg.t_clear)
        else:
            x = cfg.t_shift + cfg.t_clear + min(self.t_sw, cfg.t_swing)
        half = 0.5 * min(x / cfg.t_step_nominal, 1.0 - 1e-9)
        return half if self.k > 0 else 0.5 + half

    def _enter(self, phase: int) -> None:
        self.phase = phase
        self.t_phase = 0.0
        self.dwell = 0.0

    def _held(self, cond: bool) -> bool:
        """True once ``cond`` has held for ``dwell`` seconds without interruption (hysteresis)."""
        self.dwell = self.dwell + self.dt if cond else 0.0
        return self.dwell >= self.cfg.dwell - 1e-12

    # --- the control step ---------------------------------------------------------------------------
    def update(self, o) -> list[float]:
        """Six motor torques [N m] (action order) for one observation ``o`` (30 floats)."""
        cfg = self.cfg
        f0, f1, f2, f3, f4, f5, f6, f7 = o[OBS_LOAD : OBS_LOAD + 8]
        F_L = f0 + f1 + f2 + f3
        F = F_L + f4 + f5 + f6 + f7
        P = cop_lateral(f4 + f6, f5 + f7, f1 + f3, f0 + f2, self.p)  # Eq. (D.2): F_RO, F_RI, F_LI, F_LO
        if self.hold_delta is None:
            self.hold_delta = o[OBS_DIFF]
        dt_clock = self.dt * self.rate  # the gait's clock (modulate()); the integrators run on real time
        self.t += dt_clock
        self.t_phase += dt_clock
        self.t_ss += dt_clock
        self.t_sw += dt_clock

        phase = self.phase
        if phase == START:
            if self.t_phase >= cfg.t_start:
                self._start_shift(o)
        elif phase == SHIFT:
            tol = cfg.shift_tolerance
            ok = self.t_phase >= cfg.t_shift and abs(P - self.P_d) < tol and abs(self.X - self.X_d) < tol
            if self._held(ok) or self.t_phase >= cfg.t_shift_max:
                self._start_single(o)
        else:
            F_sw = F_L if self.k > 0 else F - F_L
            if phase == LIFT:
                ok = self.t_phase >= cfg.t_clear and F > 0.0 and F_sw < cfg.unload_share * F
                if self._held(ok) or self.t_phase >= cfg.t_lift_max:
                    self._enter(SWING)
                    self.t_sw = 0.0
            elif phase == SWING:
                if self.t_sw >= cfg.land_start * cfg.t_swing:
                    self.h_land0 = height_reference(self)[0]
                    self._enter(LAND)
            elif phase == LAND:
                ok = F > 0.0 and F_sw > cfg.touchdown_share * F
                if self._held(ok) or self.t_phase >= cfg.t_land_max:
                    self.steps += 1
                    self.k = -self.k
                    self._start_shift(o)
        if self.phase in (START, SHIFT):
            return double_support(self, o, P, F)
        return single_support(self, o, P)

    # --- phase entries, with the geometry latched for the step (modulate()) --------------------------
    def _start_shift(self, o) -> None:
        self.sway_cop, self.cop_x = self._next["sway_cop"], self._next["cop_x"]
        start_shift(self, o)

    def _start_single(self, o) -> None:
        self.step_angle, self.clearance = self._next["step_angle"], self._next["clearance"]
        self.cop_x = self._next["cop_x"]
        start_single(self, o)
