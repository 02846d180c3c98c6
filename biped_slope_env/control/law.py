"""CoP feedback with gravity compensation in double support, eqs. (2)-(4) and (7)-(8) of the paper.

Pure numpy: no mujoco, no gymnasium. Conventions (the paper's frontal plane, Appendix A, Fig. A1):

- the lateral axis points from the left foot towards the right foot (the sign of eq. (D.2), which
  counts the right foot's forces positive), so ``P`` and ``phi`` are positive towards the right foot;
- ``theta = [theta_RA, theta_RH, theta_LH, theta_LA]``: each ankle angle is its leg's inward lean from
  the floor normal, each hip angle the interior angle between leg and body, so that eq. (B.7),
  ``-theta_RA + theta_RH + theta_LH - theta_LA = pi``, holds; upright is ``[0, pi/2, pi/2, 0]``.

From the robot's encoders (motor axes, see ``biped_slope_env.model.constants``): the hip sway ``s``
(= hip_roll_L = hip_roll_R, positive moves the feet left under the body) and the ankle rolls
``a_L, a_R`` (positive raises the foot's left edge). With the feet flat on the floor, a leg leans right
by ``-a`` relative to the floor normal, so

    theta_RA = a_R,  theta_RH = pi/2 - s,  theta_LH = pi/2 + s,  theta_LA = -a_L,

and by virtual work the motor torques follow from the paper's joint torques ``tau``:

    tau_sway = tau_LH - tau_RH,  tau_ankle_roll_L = -tau_LA,  tau_ankle_roll_R = tau_RA.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from biped_slope_env.model.params import RobotParams

HALF_PI = 0.5 * math.pi


# --- the elementary functions of the laws, on floats or on arrays ------------------------------------
class MathOps(NamedTuple):
    """The functions a law written once for one robot (floats) and for n robots (arrays of shape (n,))
    calls besides the arithmetic operators, which work on both: :data:`FLOAT_MATH` and
    :data:`ARRAY_MATH`. The two give the same result, bit for bit, for each entry.

    ``pow(x, y)``: the C library's ``pow`` (Python's ``x ** y`` on floats); ``where(c, a, b)``: ``a``
    where ``c`` holds, else ``b`` (both evaluated); ``clamp(x, lim)``: ``x`` limited to ``[-lim, lim]``;
    ``step(c, x, dx, lim)``: ``clamp(x + dx, lim)`` where ``c`` holds, else ``x`` (an integrator's
    step with anti-windup, eqs. (7)-(8));
    ``any(c)``, ``all(c)``: whether ``c`` holds anywhere, everywhere; ``pick(c, seq, a, b)``: the items
    ``a(seq)`` where ``c`` holds, else ``b(seq)`` (``a``, ``b``: :func:`operator.itemgetter` of several
    items). ``scalar``: True for floats (a law may take a shortcut that only floats allow).
    """

    sin: Callable
    cos: Callable
    asin: Callable
    atan2: Callable
    pow: Callable
    where: Callable
    clamp: Callable
    step: Callable
    any: Callable
    all: Callable
    pick: Callable
    scalar: bool


def _where(c, a, b):
    return a if c else b


def _clamp(x: float, lim: float) -> float:
    return lim if x > lim else -lim if x < -lim else x


def _step(c, x: float, dx: float, lim: float) -> float:
    if not c:
        return x
    x += dx
    return lim if x > lim else -lim if x < -lim else x


def _pick(c, seq, a, b) -> tuple:
    return (a if c else b)(seq)


FLOAT_MATH = MathOps(
    math.sin, math.cos, math.asin, math.atan2, math.pow, _where, _clamp, _step, bool, bool, _pick, True
)
"""The laws on floats: the functions of :mod:`math`, ``if`` for ``where``."""

# Element by element through math: NumPy's arcsin (and, on some builds, sin and cos) and its x ** 2
# (x * x) differ from the C library's in the last bit.
_sin1, _cos1, _asin1 = (np.frompyfunc(f, 1, 1) for f in (math.sin, math.cos, math.asin))
_atan21, _pow1 = np.frompyfunc(math.atan2, 2, 1), np.frompyfunc(math.pow, 2, 1)


def _clamp_array(x: np.ndarray, lim: float) -> np.ndarray:
    return np.where(x > lim, lim, np.where(x < -lim, -lim, x))


def _pick_array(c: np.ndarray, seq, a, b) -> list[np.ndarray]:
    return [np.where(c, u, v) for u, v in zip(a(seq), b(seq), strict=True)]


ARRAY_MATH = MathOps(
    lambda x: _sin1(x).astype(np.float64),
    lambda x: _cos1(x).astype(np.float64),
    lambda x: _asin1(x).astype(np.float64),
    lambda y, x: _atan21(y, x).astype(np.float64),
    lambda x, y: _pow1(x, y).astype(np.float64),
    np.where,
    _clamp_array,
    lambda c, x, dx, lim: np.where(c, _clamp_array(x + dx, lim), x),
    lambda c: np.count_nonzero(c) > 0,
    lambda c: np.count_nonzero(c) == c.size,
    _pick_array,
    False,
)
"""The laws on float64 arrays, entry by entry as :data:`FLOAT_MATH` on floats (the transcendental
functions through :mod:`math`, element by element)."""


# --- kinematics of the frontal five-link model (Appendix B) -----------------------------------------
def theta_from_encoders(sway: float, roll_L: float, roll_R: float) -> np.ndarray:
    """The paper's frontal joint angles ``theta`` [rad] from the hip-sway and ankle-roll encoders."""
    return np.array([roll_R, HALF_PI - sway, HALF_PI + sway, -roll_L])


def phi_of_theta(theta: np.ndarray) -> float:
    """Lateral sway angle, eqs. (B.1) and (B.5): ``phi = atan(x_G / y_G) = (theta_LA - theta_RA) / 2``."""
    return 0.5 * (theta[3] - theta[0])  # Eq. (B.5)


def dphi_of_dtheta(dtheta: np.ndarray) -> float:
    """Eq. (B.6): ``dphi = (dtheta_LA - dtheta_RA) / 2``."""
    return 0.5 * (dtheta[3] - dtheta[0])


def jacobian(theta: np.ndarray, p: RobotParams) -> np.ndarray:
    """``J(theta)`` of eq. (1), ``dtheta = J dphi``, eqs. (B.11)-(B.14). Shape (4,).

    For this robot's parallel legs (a parallelogram, ``theta_RH + theta_LH = pi``) it is the constant
    ``[-1, -1, 1, 1]``.
    """
    J1 = 2.0 * p.l_B * math.sin(theta[2])  # Eq. (B.12)
    J2 = p.L * math.sin(theta[2] + theta[1])  # Eq. (B.13)
    J3 = 2.0 * p.l_B * math.sin(theta[1])  # Eq. (B.14)
    return 2.0 / (J1 + J3) * np.array([-J1, -J1 + J2, J3 - J2, J3])  # Eq. (B.11)


def rho(p: RobotParams) -> float:
    """Eq. (B.4): ``rho = (m_B L + 2 m_L l) / (2 (m_B + 2 m_L))``, half the CoM height [m]."""
    return (p.m_B * p.L + 2.0 * p.m_L * p.l) / (2.0 * (p.m_B + 2.0 * p.m_L))


def gravity_term(theta: np.ndarray, p: RobotParams, m: MathOps = FLOAT_MATH) -> float:
    """``G(theta, g)`` of eq. (5) [N m]: the derivative along ``phi`` of the potential energy.

    With ``y_G`` of eq. (B.3) the potential is ``V = (m_B + 2 m_L) g y_G``; for the parallelogram
    ``theta_RA = -theta_LA`` and ``y_G = 2 rho cos(phi)``, so ``G = dV/dphi = -(m_B + 2 m_L) g 2 rho
    sin(phi)`` (the body's CoM offset above the hip axes is constant along ``phi``). This is eq. (C.24)
    for the robot's geometry; ``biped_slope_env.control.five_link`` evaluates (C.24) in general.
    """
    phi = phi_of_theta(theta)
    half_sum = 0.5 * (theta[0] + theta[3])
    # Eq. (B.3) differentiated along phi at fixed (theta_RA + theta_LA).
    return -(p.m_B + 2.0 * p.m_L) * p.g * 2.0 * rho(p) * m.cos(half_sum) * m.sin(phi)


# --- CoP from the load cells (Appendix D) ------------------------------------------------------------
def cop_lateral(
    F_RO: float, F_RI: float, F_LI: float, F_LO: float, p: RobotParams, m: MathOps = FLOAT_MATH
) -> float:
    """Eqs. (D.2)-(D.3): the lateral CoP [m] from the outer/inner vertical forces of each foot.

    Positive towards the right foot; ``x_f`` is half the ankle spacing, ``l_f`` the lateral distance from
    an ankle to a sole edge. NaN when the feet carry no load.
    """
    F_all = F_RO + F_RI + F_LI + F_LO  # Eq. (D.3)
    outer, inner = p.x_f + p.l_f, p.x_f - p.l_f
    return (F_RO * outer + F_RI * inner - F_LI * inner - F_LO * outer) / m.where(  # Eq. (D.2)
        F_all <= 1e-9, math.nan, F_all
    )


# --- the control law ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class CoPGains:
    """Gains of eq. (2), SI units. Defaults: Fig. 5 of the paper (K_d 0.0005, K_p 15, K_CoP 300).

    K_d [N m s/rad], K_p [N m/rad], K_cop [N m / (m s)], phi_d [rad]. ``tau_cop_limit`` [N m] bounds
    ``|K_cop tau_CoP|`` (anti-windup of the integral (7)); ``lowpass_hz`` is the cut-off of the optional
    first-order low-pass on the load cells (the paper's 5 Hz of Section 4.2; None = unfiltered).

    ``sway_feedforward`` (not in the paper, off by default): use as ``phi_d`` the sway angle at which the
    robot at rest on flat ground has its CoP at ``P_d`` (:func:`phi_of_cop`, the stationary-state
    relation of Section 3.2.2), plus the constant ``phi_d``. The law then tracks the moving stationary
    state instead of pulling towards ``phi_d``; the integrator takes up what the slope changes. Its rate
    is not fed forward through ``K_d``: at a kink of ``P_d`` that would be a torque step, and the CoP
    answers a torque step in the wrong direction first (``P(theta) < 0``, eq. (D.12)).
    """

    K_d: float = 0.0005
    K_p: float = 15.0
    K_cop: float = 300.0
    phi_d: float = 0.0
    gravity_compensation: bool = True
    tau_cop_limit: float = 8.0
    lowpass_hz: float | None = None
    sway_feedforward: bool = False

    def __post_init__(self):
        for name in ("K_d", "K_p", "K_cop", "tau_cop_limit"):
            v = getattr(self, name)
            if isinstance(v, bool) or not (isinstance(v, int | float) and math.isfinite(v) and v >= 0):
                raise ValueError(f"CoPGains.{name} must be a finite number >= 0, got {v!r}")
        if isinstance(self.phi_d, bool) or not (
            isinstance(self.phi_d, int | float) and math.isfinite(self.phi_d)
        ):
            raise ValueError(f"CoPGains.phi_d must be a finite number [rad], got {self.phi_d!r}")
        if self.lowpass_hz is not None and not (
            isinstance(self.lowpass_hz, int | float)
            and math.isfinite(self.lowpass_hz)
            and self.lowpass_hz > 0
        ):
            raise ValueError(
                f"CoPGains.lowpass_hz must be None or a number > 0 [Hz], got {self.lowpass_hz!r}"
            )
        for name in ("gravity_compensation", "sway_feedforward"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"CoPGains.{name} must be True or False, got {getattr(self, name)!r}")


FIG5_GAINS = CoPGains()
"""The gains of the paper's Fig. 5 (CoPGains' defaults): K_d 0.0005, K_p 15, K_CoP 300."""


def phi_of_cop(P: float, p: RobotParams) -> float:
    """The sway angle [rad] at which the robot at rest on flat ground has its CoP at ``P`` [m].

    At rest the CoP is the ground projection of the CoM of all masses; the feet (at ``+-x_f``) and the
    body's CoM height do not move it, so ``P = (m_B L + 2 m_L l) sin(phi) / m_total`` (eqs. (B.2), (B.4)
    and (15), with ``tau_phi = G``) and ``phi = asin(P m_total / (m_B L + 2 m_L l))``. Clipped to the
    reachable range.
    """
    k = (p.m_B * p.L + 2.0 * p.m_L * p.l) / p.total_mass
    return math.asin(min(max(P / k, -1.0), 1.0))


def tau_phi_law(
    phi: float,
    dphi: float,
    tau_cop: float,
    G: float,
    gains: CoPGains,
    phi_d: float | None = None,
    dphi_d: float = 0.0,
) -> float:
    """Eq. (2): ``tau_phi = -K_d (dphi - dphi_d) + K_p (phi_d - phi) + K_CoP tau_CoP + G`` [N m].

    ``phi_d`` defaults to ``gains.phi_d``; ``dphi_d`` (0 in the paper) to 0.
    """
    phi_d = gains.phi_d if phi_d is None else phi_d
    return (
        -gains.K_d * (dphi - dphi_d)
        + gains.K_p * (phi_d - phi)
        + gains.K_cop * tau_cop
        + (G if gains.gravity_compensation else 0.0)
    )


def joint_torques(J: np.ndarray, tau_phi: float) -> np.ndarray:
    """Eq. (4): ``tau = (J^T)^* tau_phi`` with the Moore-Penrose inverse ``(J^T)^* = J / (J^T J)``.

    It satisfies eq. (3), ``J^T tau = tau_phi``, with the least joint-torque norm.
    """
    return J * (tau_phi / float(J @ J))


def motor_torques_frontal(tau: np.ndarray) -> tuple[float, float, float]:
    """``(tau_sway, tau_ankle_roll_L, tau_ankle_roll_R)`` [N m] from the paper's joint torques ``tau``.

    By virtual work, with the encoder mapping of the module docstring.
    """
    return float(tau[2] - tau[1]), float(-tau[3]), float(tau[0])


class LowPass:
    """First-order low-pass, ``y += alpha (x - y)`` with ``alpha = 1 - exp(-2 pi f_c dt)``."""

    def __init__(self, cutoff_hz: float, dt: float):
        if not (cutoff_hz > 0 and dt > 0):
            raise ValueError(f"LowPass needs cutoff_hz > 0 and dt > 0, got {cutoff_hz}, {dt}")
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * dt)
        self.y: np.ndarray | None = None

    def reset(self) -> None:
        self.y = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        if self.y is None:
            self.y = np.array(x, dtype=float)
        else:
            self.y += self.alpha * (x - self.y)
        return self.y


@dataclass
class FrontalState:
    """The integrator state ``tau_CoP`` of eq. (7) [m s] and the last quantities, for logging."""

    tau_cop: float = 0.0
    phi: float = 0.0
    dphi: float = 0.0
    P_cop: float = 0.0
    tau_phi: float = 0.0
    G: float = 0.0
    extra: dict = field(default_factory=dict)


class FrontalCoPLaw:
    """The double-support CoP tracking law (2)-(4) with its integrator (7)-(8), one robot.

    ``update(theta, dtheta, forces, P_d)`` integrates ``tau_CoP`` by one step ``dt`` (eq. (8), explicit
    Euler, clamped for anti-windup) and returns the paper's joint torques ``tau`` (4,) [N m].
    ``forces = (F_RO, F_RI, F_LI, F_LO)`` [N]. With ``gains.sway_feedforward`` the reference sway
    ``phi_d`` follows ``P_d`` (see :class:`CoPGains`).
    """

    def __init__(self, params: RobotParams, gains: CoPGains, dt: float):
        if not dt > 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        self.p, self.gains, self.dt = params, gains, dt
        self.reset()

    def reset(self) -> None:
        self.state = FrontalState()

    def reference(self, P_d: float) -> tuple[float, float]:
        """``(phi_d, dphi_d)`` of eq. (2) for this step: the constant ``phi_d``, plus with
        ``sway_feedforward`` the stationary sway for ``P_d``; ``dphi_d`` is 0 (see :class:`CoPGains`)."""
        g = self.gains
        if not g.sway_feedforward:
            return g.phi_d, 0.0
        return g.phi_d + phi_of_cop(P_d, self.p), 0.0

    def preset(self, theta: np.ndarray, dtheta: np.ndarray, tau_phi: float, P_d: float) -> None:
        """Set ``tau_CoP`` so that eq. (2) gives ``tau_phi`` [N m] now (a bumpless switch-over from
        another controller, e.g. the joint hold before control starts); clamped like the integral."""
        g = self.gains
        if g.K_cop <= 0:
            return
        phi_d, _ = self.reference(P_d)
        G = gravity_term(theta, self.p)
        rest = tau_phi_law(phi_of_theta(theta), dphi_of_dtheta(dtheta), 0.0, G, g, phi_d, 0.0)
        lim = g.tau_cop_limit / g.K_cop
        self.state.tau_cop = min(max((tau_phi - rest) / g.K_cop, -lim), lim)

    def update(self, theta: np.ndarray, dtheta: np.ndarray, forces, P_d: float) -> np.ndarray:
        if not math.isfinite(P_d):
            raise ValueError(f"P_d must be a finite CoP position [m], got {P_d!r}")
        g, s = self.gains, self.state
        P = cop_lateral(*forces, self.p)
        if math.isfinite(P):  # no update of the integral without load (a lifted robot)
            s.tau_cop += (P_d - P) * self.dt  # Eqs. (7)-(8)
            if g.K_cop > 0:
                lim = g.tau_cop_limit / g.K_cop
                s.tau_cop = min(max(s.tau_cop, -lim), lim)
        s.phi, s.dphi, s.P_cop = phi_of_theta(theta), dphi_of_dtheta(dtheta), P
        s.G = gravity_term(theta, self.p)
        phi_d, dphi_d = self.reference(P_d)
        s.extra["phi_d"] = phi_d
        s.tau_phi = tau_phi_law(s.phi, s.dphi, s.tau_cop, s.G, g, phi_d, dphi_d)  # Eq. (2)
        return joint_torques(jacobian(theta, self.p), s.tau_phi)  # Eq. (4)
