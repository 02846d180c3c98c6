"""The frontal five-link model of the double-support phase, Appendices A-D of the paper.

Pure numpy: no mujoco, no gymnasium. One body (the hip structure), two legs and two feet in the
frontal plane; the feet stand on the floor, so the closed chain has one DoF, the sway angle ``phi``.

Conventions (those of :mod:`biped_slope_env.control.law`, stated there in full):

- the frontal frame has its origin at the midpoint of the ankle axes, ``x`` along the floor from the
  left foot towards the right foot, ``y`` along the floor normal; the right ankle is at ``+x_f``, the
  left at ``-x_f`` (as eqs. (B.2), (D.2) and (D.9) have it; eq. (B.9) is printed mirrored);
- ``theta = [theta_RA, theta_RH, theta_LH, theta_LA]``: ankle angles are each leg's inward lean from
  the floor normal, hip angles the interior angles between leg and body; upright is
  ``[0, pi/2, pi/2, 0]`` and eq. (B.7) holds;
- ``X = [x_B, y_B, theta_B, x_L, y_L, theta_L, x_R, y_R, theta_R]`` (Appendix C): the CoMs of body and
  legs [m], the body's clockwise tilt ``theta_B`` and the legs' sway angles ``theta_L = theta_LA``
  (clockwise), ``theta_R = theta_RA`` (counter-clockwise), so that eqs. (C.2)-(C.6) hold as printed.

Gravity: ``G_G`` (C.14) is the weight along the floor normal, ``g`` straight down in this frame; on a
slope the difference between the true gravity (in the slope frame, see :func:`gravity_in_slope_frame`)
and that is the external force ``F_e`` on the CoM of eq. (C.13) (the paper's way of describing a
slope). The controller never knows it.

Where the printed equations are wrong or leave out something the robot has, this module does what is
physically right and says so at the line:

- (C.8): the body terms have sin and cos swapped (at ``theta_B = 0`` they would put the hips above
  and below the body's CoM instead of beside it), and rows 5 and 7 lack the ankle positions ``-+x_f``;
  the body's CoM sits ``h_B`` above the hip axes (``h_B = 0`` gives the paper's model);
- (C.14): the legs weigh ``m_L g`` (the print repeats ``m_B g``);
- (C.23)-(C.25): with (C.1) written as ``M phi'' + C + G + xi = tau_phi``, the terms are
  ``-M J_phi2 N (...)``; the print lacks the minus (it would give ``G = +(m_B + 2 m_L) g 2 rho sin phi``,
  the force that tips the robot over rather than the one that holds it);
- (D.4)-(D.7): a foot's outer and inner forces differ by ``tau / l_f`` (the moment arm is ``l_f``),
  not ``2 tau / l_f``; hence (D.10) ``J_Z2 = [1, 0, 0, -1] / F_all``;
- the robot's ankle axes lie ``h_a`` above the sole: the horizontal ankle forces then add
  ``-h_a (F_x^LA + F_x^RA)`` to ``P F_all`` (entries of ``J_Z1``), and the feet (mass ``m_F``, CoM
  ``d_F`` below the ankle) add their weight to ``F_all`` and, on a cross slope, a moment;
- the motors' reflected rotor inertia (armature) and back-EMF damping, as the MJCF gives them per
  joint, enter as joint torques ``-I_a theta'' - b theta'`` (optional, on by default).

Eqs. (C.4)-(C.6) are consistent with each other and with (B.6) in these conventions
(``J_phi1 J_theta = J_phi2``), and eq. (B.11) matches a numerical derivative of the closed chain for
any geometry (``tests/control/test_control_five_link.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from biped_slope_env.model.params import RobotParams, robot_params

HALF_PI = 0.5 * math.pi
THETA_UPRIGHT = np.array([0.0, HALF_PI, HALF_PI, 0.0])

# Eq. (C.4): phi = J_phi1 theta (the constant part of theta cancels).
J_PHI1 = np.array([-0.5, 0.0, 0.0, 0.5])
# Eq. (C.5): phi = J_phi2 X.
J_PHI2 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, -0.5])
# Eq. (C.6): theta = J_theta X + THETA_UPRIGHT (rows RA, RH, LH, LA).
J_THETA = np.array(
    [
        [0, 0, 0, 0, 0, 0, 0, 0, 1],
        [0, 0, 1, 0, 0, 0, 0, 0, 1],
        [0, 0, -1, 0, 0, 1, 0, 0, 0],
        [0, 0, 0, 0, 0, 1, 0, 0, 0],
    ],
    dtype=float,
)
IX_B, IY_B, ITH_B, IX_L, IY_L, ITH_L, IX_R, IY_R, ITH_R = range(9)


def gravity_in_slope_frame(
    slope_deg: float = 0.0, cross_slope_deg: float = 0.0, g: float = 9.81
) -> np.ndarray:
    """Gravity ``(g_x, g_y)`` [m/s^2] in the frontal frame on a floor of the given gradients.

    ``slope_deg`` rises along the walking direction, ``cross_slope_deg`` is positive with the left side
    higher (the conventions of BipedSlope-v0). With the slope frame ``R = R_y(-slope) R_x(cross)``,
    gravity is ``R^T (0, 0, -g)``; its lateral component points to the right (``+x``) on a positive cross
    slope: ``g_x = g cos(slope) sin(cross)``, ``g_y = -g cos(slope) cos(cross)``.
    """
    for name, v in (("slope_deg", slope_deg), ("cross_slope_deg", cross_slope_deg)):
        if not (isinstance(v, int | float) and math.isfinite(v) and abs(v) < 90.0):
            raise ValueError(f"{name} must be a finite angle within (-90, 90) degrees, got {v!r}")
    s, c = math.radians(slope_deg), math.radians(cross_slope_deg)
    return np.array([g * math.cos(s) * math.sin(c), -g * math.cos(s) * math.cos(c)])


@dataclass(frozen=True)
class FrontalParams(RobotParams):
    """The five-link model's parameters: a :class:`RobotParams` (Table 1 symbols, SI units) as the
    frontal plane sees it (:meth:`RobotParams.frontal`), with the joints' motor terms in ``theta``
    order (:attr:`I_a`, :attr:`b`)."""

    @classmethod
    def from_robot(
        cls,
        p: RobotParams | None = None,
        *,
        motor_inertia: bool = True,
        motor_damping: bool = True,
        leg_pitch: float = 0.0,
    ) -> FrontalParams:
        """The frontal model of the MJCF robot (:meth:`RobotParams.frontal`; zero armature/damping
        switches the motor terms off)."""
        fp = (p or robot_params()).frontal(
            motor_inertia=motor_inertia, motor_damping=motor_damping, leg_pitch=leg_pitch
        )
        return cls(**{f.name: getattr(fp, f.name) for f in fields(RobotParams)})

    @property
    def I_a(self) -> tuple[float, float, float, float]:
        """The joints' armature [kg m^2], ``theta`` order (RA, RH, LH, LA)."""
        return (self.armature_ankle_roll, self.armature_hip, self.armature_hip, self.armature_ankle_roll)

    @property
    def b(self) -> tuple[float, float, float, float]:
        """The joints' damping [N m s/rad], ``theta`` order (RA, RH, LH, LA)."""
        return (self.damping_ankle_roll, self.damping_hip, self.damping_hip, self.damping_ankle_roll)

    @property
    def m_links(self) -> float:
        """Mass of the moving links, body and legs [kg]."""
        return self.m_B + 2.0 * self.m_L

    @property
    def m_total(self) -> float:
        return self.m_links + 2.0 * self.m_F

    @property
    def rho(self) -> float:
        """Eq. (B.4): ``rho = (m_B L + 2 m_L l) / (2 (m_B + 2 m_L))`` [m]."""
        return (self.m_B * self.L + 2.0 * self.m_L * self.l) / (2.0 * self.m_links)

    @property
    def is_parallelogram(self) -> bool:
        """Hip spacing equal to ankle spacing: ``J`` is constant and the body never tilts."""
        return math.isclose(self.l_B, self.x_f, rel_tol=0.0, abs_tol=1e-12)


@dataclass(frozen=True)
class Dynamics:
    """One evaluation of the constrained dynamics (C.17)-(C.19) and the CoP (D.8).

    ``Xdd`` (9,) and ``F`` (8,) solve (C.17); ``tau_joint`` (4,) are the joint torques that act on the
    links (motor torque minus damping and armature reaction); ``P_cop`` [m] the CoP of (D.8);
    ``ground`` = ``(F_RO, F_RI, F_LI, F_LO)`` [N], (D.4)-(D.7); ``phidd`` [rad/s^2].
    """

    Xdd: np.ndarray
    F: np.ndarray
    tau_joint: np.ndarray
    P_cop: float
    ground: tuple[float, float, float, float]
    phidd: float


class FiveLinkModel:
    """Kinematics, dynamics and CoP of the frontal five-link model (Appendices B-D).

    Build it with ``FiveLinkModel()`` for the MJCF robot (motor armature and damping included) or from
    any :class:`FrontalParams`. All methods take ``theta`` on the closed chain (see
    :meth:`theta_of_phi`); velocities ``dtheta`` must be tangent to it (``dtheta = J dphi``).
    """

    def __init__(self, params: FrontalParams | None = None):
        self.p = params or FrontalParams.from_robot()
        p = self.p
        if min(p.m_B, p.m_L, p.L, p.l_B, p.x_f, p.l_f, p.g) <= 0 or min(p.I_B, p.I_L, p.m_F) < 0:
            raise ValueError(f"masses, lengths and g must be positive and inertias >= 0, got {p}")
        if not 0 < p.l < p.L:
            raise ValueError(
                f"the leg's CoM must lie between ankle and hip (0 < l < L), got l={p.l}, L={p.L}"
            )
        self.l_s = p.L - p.l  # Eq. (C.9)
        self.I_a = np.asarray(p.I_a, dtype=float)
        self.b = np.asarray(p.b, dtype=float)
        # Eq. (C.11), plus the armature as joint-space inertia J_theta^T diag(I_a) J_theta.
        self.M = np.diag([p.m_B, p.m_B, p.I_B, p.m_L, p.m_L, p.I_L, p.m_L, p.m_L, p.I_L])
        self.M = self.M + J_THETA.T @ np.diag(self.I_a) @ J_THETA
        # Eq. (C.14), with the legs' weights m_L g (the print repeats m_B g).
        self.G_G = np.array([0.0, -p.m_B * p.g, 0.0, 0.0, -p.m_L * p.g, 0.0, 0.0, -p.m_L * p.g, 0.0])
        # CoM Jacobian of the moving links, (xG', yG') = J_e X' (below eq. (C.14)).
        self.J_e = np.zeros((2, 9))
        for i, m in ((IX_B, p.m_B), (IX_L, p.m_L), (IX_R, p.m_L)):
            self.J_e[0, i] = self.J_e[1, i + 1] = m / p.m_links
        # Constraint rows of eq. (C.8) (corrected), as  C_i = lin_i . X + const_i + sum coef * trig(angle):
        # rows 1-2 left hip (body minus leg L), 3-4 right hip (body minus leg R), 5-6 left ankle,
        # 7-8 right ankle of the legs at (-x_f, 0) and (x_f, 0).
        l, ls, lB, hB = p.l, self.l_s, p.l_B, p.h_B
        self._lin = np.zeros((8, 9))
        self._const = np.zeros(8)
        for row, (a, b_) in enumerate(((IX_B, IX_L), (IY_B, IY_L), (IX_B, IX_R), (IY_B, IY_R))):
            self._lin[row, a], self._lin[row, b_] = 1.0, -1.0
        for row, i in ((4, IX_L), (5, IY_L), (6, IX_R), (7, IY_R)):
            self._lin[row, i] = 1.0
        self._const[4], self._const[6] = p.x_f, -p.x_f
        sin, cos = "sin", "cos"
        self._trig = [
            [(-lB, cos, ITH_B), (-hB, sin, ITH_B), (-ls, sin, ITH_L)],
            [(lB, sin, ITH_B), (-hB, cos, ITH_B), (-ls, cos, ITH_L)],
            [(lB, cos, ITH_B), (-hB, sin, ITH_B), (ls, sin, ITH_R)],
            [(-lB, sin, ITH_B), (-hB, cos, ITH_B), (-ls, cos, ITH_R)],
            [(-l, sin, ITH_L)],
            [(-l, cos, ITH_L)],
            [(l, sin, ITH_R)],
            [(-l, cos, ITH_R)],
        ]
        # Eqs. (D.9)-(D.10) times F_all (corrected, see the module docstring).
        self._JZ1 = np.array([0.0, 0.0, 0.0, 0.0, -p.h_a, -p.x_f, -p.h_a, p.x_f])
        self._JZ2 = np.array([1.0, 0.0, 0.0, -1.0])

    # --- Appendix B: the coordinate phi and the Jacobian --------------------------------------------
    @staticmethod
    def phi(theta: np.ndarray) -> float:
        """Eqs. (B.5), (C.2): ``phi = (theta_LA - theta_RA) / 2`` [rad], positive towards the right foot."""
        return float(J_PHI1 @ theta)

    def phi_B1(self, theta: np.ndarray) -> float:
        """Eq. (B.1) as defined, ``atan(x_G / y_G)`` of the links' CoM.

        It equals :meth:`phi` (eq. (B.5)) when ``h_B = 0``, as in the paper's model.
        """
        xG, yG = self.J_e @ self.X(theta)
        return math.atan2(xG, yG)

    def J(self, theta: np.ndarray) -> np.ndarray:
        """Eqs. (B.11)-(B.14): ``dtheta = J(theta) dphi``, shape (4,)."""
        th = np.asarray(theta, dtype=float)
        J1 = 2.0 * self.p.l_B * math.sin(th[2])  # Eq. (B.12)
        J2 = self.p.L * math.sin(th[2] + th[1])  # Eq. (B.13)
        J3 = 2.0 * self.p.l_B * math.sin(th[1])  # Eq. (B.14)
        return 2.0 / (J1 + J3) * np.array([-J1, -J1 + J2, J3 - J2, J3])  # Eq. (B.11)

    def theta_of_phi(self, phi: float, tol: float = 1e-13) -> np.ndarray:
        """The joint angles on the closed chain at sway ``phi`` (the branch through upright).

        For the parallelogram ``theta = [-phi, pi/2 - phi, pi/2 + phi, phi]``; otherwise Newton's method
        on the hip closure (rows 1-4 of (C.8)) in ``(theta_RA, theta_B)``, ``theta_LA = theta_RA + 2 phi``.
        """
        if not (math.isfinite(phi) and abs(phi) < HALF_PI):
            raise ValueError(f"phi must be a finite angle within (-pi/2, pi/2) rad, got {phi!r}")
        if self.p.is_parallelogram:
            return np.array([-phi, HALF_PI - phi, HALF_PI + phi, phi])
        p = self.p
        u = np.array([-phi, 0.0])  # (theta_RA, theta_B)

        def closure(u: np.ndarray) -> np.ndarray:
            tRA, tB = u
            tLA = tRA + 2.0 * phi
            H_R = np.array([p.x_f - p.L * math.sin(tRA), p.L * math.cos(tRA)])
            H_L = np.array([-p.x_f + p.L * math.sin(tLA), p.L * math.cos(tLA)])
            return H_L + 2.0 * p.l_B * np.array([math.cos(tB), -math.sin(tB)]) - H_R

        for _ in range(50):
            r = closure(u)
            if np.max(np.abs(r)) < tol:
                break
            h = 1e-7
            Jc = np.column_stack([(closure(u + h * e) - closure(u - h * e)) / (2 * h) for e in np.eye(2)])
            u = u - np.linalg.solve(Jc, r)
        else:
            raise ValueError(
                f"the closed chain has no configuration at phi={phi} (|residual| {np.abs(r).max()})"
            )
        tRA, tB = u
        tLA = tRA + 2.0 * phi
        return np.array([tRA, HALF_PI + tRA + tB, HALF_PI + tLA - tB, tLA])

    # --- Appendix C: coordinates, constraints, dynamics ---------------------------------------------
    def X(self, theta: np.ndarray) -> np.ndarray:
        """``X(theta)`` (9,): CoMs of body and legs and their angles (the note below eq. (C.25))."""
        p = self.p
        tR, tL = theta[0], theta[3]
        tB = theta[1] - HALF_PI - theta[0]  # Eq. (C.6), row RH
        sB, cB = math.sin(tB), math.cos(tB)
        hip_R = np.array([p.x_f - p.L * math.sin(tR), p.L * math.cos(tR)])
        body = hip_R + p.l_B * np.array([-cB, sB]) + p.h_B * np.array([sB, cB])
        return np.array(
            [
                body[0],
                body[1],
                tB,
                -p.x_f + p.l * math.sin(tL),
                p.l * math.cos(tL),
                tL,
                p.x_f - p.l * math.sin(tR),
                p.l * math.cos(tR),
                tR,
            ]
        )

    def Xdot(self, theta: np.ndarray, dtheta: np.ndarray) -> np.ndarray:
        """``X'`` (9,) for joint velocities ``dtheta`` tangent to the chain (derivative of :meth:`X`)."""
        p = self.p
        tR, tL = theta[0], theta[3]
        tB = theta[1] - HALF_PI - theta[0]
        dR, dL, dB = dtheta[0], dtheta[3], dtheta[1] - dtheta[0]
        sB, cB = math.sin(tB), math.cos(tB)
        d_body = (
            np.array([-p.L * math.cos(tR), -p.L * math.sin(tR)]) * dR
            + p.l_B * np.array([sB, cB]) * dB
            + p.h_B * np.array([cB, -sB]) * dB
        )
        return np.array(
            [
                d_body[0],
                d_body[1],
                dB,
                p.l * math.cos(tL) * dL,
                -p.l * math.sin(tL) * dL,
                dL,
                -p.l * math.cos(tR) * dR,
                -p.l * math.sin(tR) * dR,
                dR,
            ]
        )

    def C_C(self, X: np.ndarray) -> np.ndarray:
        """Eqs. (C.7)-(C.8) (corrected): the eight closure constraints, zero on the chain [m]."""
        out = self._lin @ X + self._const
        for i, terms in enumerate(self._trig):
            for coef, f, k in terms:
                out[i] += coef * (math.sin(X[k]) if f == "sin" else math.cos(X[k]))
        return out

    def J_X(self, X: np.ndarray) -> np.ndarray:
        """Eq. (C.12): ``J_X = dC_C / dX``, shape (8, 9)."""
        out = self._lin.copy()
        for i, terms in enumerate(self._trig):
            for coef, f, k in terms:
                out[i, k] += coef * (math.cos(X[k]) if f == "sin" else -math.sin(X[k]))
        return out

    def C_0(self, X: np.ndarray, Xd: np.ndarray) -> np.ndarray:
        """Eq. (C.16): ``C_0 = J_X' X'`` (8,), the velocity-product part of ``C_C''``."""
        out = np.zeros(8)
        for i, terms in enumerate(self._trig):
            for coef, f, k in terms:
                # d2/dt2 coef*sin(q) = coef*(cos q q'' - sin q q'^2); likewise for cos.
                out[i] += coef * (-math.sin(X[k]) if f == "sin" else -math.cos(X[k])) * Xd[k] ** 2
        return out

    def N(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Eq. (C.18): the blocks ``N_0`` (9, 9), ``N_1`` (8, 9), ``N_2`` (8, 8) of the inverse of (C.17)."""
        JX = self.J_X(X)
        Minv = np.linalg.inv(self.M)
        S_inv = np.linalg.inv(JX @ Minv @ JX.T)
        N_0 = Minv - Minv @ JX.T @ S_inv @ JX @ Minv
        N_1 = -S_inv @ JX @ Minv
        N_2 = -S_inv
        return N_0, N_1, N_2

    def external_force(self, g_vec: np.ndarray | None) -> np.ndarray:
        """Eq. (C.13): ``F_e`` [N] on the links' CoM that turns the weight ``G_G`` into gravity ``g_vec``."""
        if g_vec is None:
            return np.zeros(2)
        g_vec = np.asarray(g_vec, dtype=float)
        if g_vec.shape != (2,) or not np.isfinite(g_vec).all():
            raise ValueError(f"g_vec must be a finite (g_x, g_y) pair [m/s^2], got {g_vec!r}")
        return self.p.m_links * (g_vec - np.array([0.0, -self.p.g]))

    def M_phi(self, theta: np.ndarray) -> float:
        """Eq. (C.22): ``M = (J_phi2 N_0 J_theta^T J_phi1^T)^-1`` [kg m^2] (armature included if set)."""
        N_0, _, _ = self.N(self.X(theta))
        return 1.0 / float(J_PHI2 @ N_0 @ J_THETA.T @ J_PHI1)

    def C_phi(self, theta: np.ndarray, dtheta: np.ndarray) -> float:
        """Eq. (C.23), sign-corrected: ``C = -M J_phi2 N_1^T C_0`` [N m]; zero for the parallelogram."""
        X = self.X(theta)
        N_0, N_1, _ = self.N(X)
        M = 1.0 / float(J_PHI2 @ N_0 @ J_THETA.T @ J_PHI1)
        return -M * float(J_PHI2 @ N_1.T @ self.C_0(X, self.Xdot(theta, dtheta)))

    def G(self, theta: np.ndarray) -> float:
        """Eq. (C.24), sign-corrected: ``G = -M J_phi2 N_0 G_G`` [N m], the torque that holds ``phi``.

        For the parallelogram it is ``-(m_B + 2 m_L) g 2 rho sin(phi)``.
        """
        N_0, _, _ = self.N(self.X(theta))
        M = 1.0 / float(J_PHI2 @ N_0 @ J_THETA.T @ J_PHI1)
        return -M * float(J_PHI2 @ N_0 @ self.G_G)

    def xi(self, theta: np.ndarray, g_vec: np.ndarray | None) -> float:
        """Eq. (C.25), sign-corrected: ``xi = -M J_phi2 N_0 J_e^T F_e`` [N m], the slope's share."""
        N_0, _, _ = self.N(self.X(theta))
        M = 1.0 / float(J_PHI2 @ N_0 @ J_THETA.T @ J_PHI1)
        return -M * float(J_PHI2 @ N_0 @ self.J_e.T @ self.external_force(g_vec))

    def damping_phi(self, theta: np.ndarray) -> float:
        """The joints' damping along ``phi``, ``J^T diag(b) J`` [N m s/rad] (the motors' back-EMF)."""
        J = self.J(theta)
        return float(J @ (self.b * J))

    # --- Appendix D: the CoP ----------------------------------------------------------------------
    def F_all(self, g_vec: np.ndarray | None = None) -> float:
        """Eq. (D.3), with the paper's assumption that it is the constant weight: ``-m_total g_y`` [N]."""
        g_y = -self.p.g if g_vec is None else float(g_vec[1])
        return -self.p.m_total * g_y

    def J_Z1(self, g_vec: np.ndarray | None = None) -> np.ndarray:
        """Eq. (D.9) (with the ankle height): ``[0,0,0,0,-h_a,-x_f,-h_a,x_f] / F_all``."""
        return self._JZ1 / self.F_all(g_vec)

    def J_Z2(self, g_vec: np.ndarray | None = None) -> np.ndarray:
        """Eq. (D.10) (factor corrected): ``[1, 0, 0, -1] / F_all``."""
        return self._JZ2 / self.F_all(g_vec)

    def dynamics(
        self,
        theta: np.ndarray,
        dtheta: np.ndarray,
        tau: np.ndarray,
        g_vec: np.ndarray | None = None,
    ) -> Dynamics:
        """Solve eq. (C.17) for ``X''`` and ``F`` and evaluate the CoP, eqs. (D.4)-(D.8).

        ``tau`` (4,) [N m] are the motor torques on the joints ``theta`` (the paper's ``tau``); the
        model's damping and armature are added here. ``g_vec`` is the gravity in the slope frame
        (None: straight down, flat ground).
        """
        theta, dtheta, tau = (np.asarray(a, dtype=float) for a in (theta, dtheta, tau))
        if theta.shape != (4,) or dtheta.shape != (4,) or tau.shape != (4,):
            raise ValueError(
                f"theta, dtheta and tau must have shape (4,), got {theta.shape}, {dtheta.shape}, {tau.shape}"
            )
        p = self.p
        gv = np.array([0.0, -p.g]) if g_vec is None else np.asarray(g_vec, dtype=float)
        X = self.X(theta)
        Xd = self.Xdot(theta, dtheta)
        JX = self.J_X(X)
        tau_tot = tau - self.b * dtheta  # the motors' damping acts as joint torque
        G_0 = self.G_G + self.J_e.T @ self.external_force(gv)  # Eq. (C.13)
        C_0 = self.C_0(X, Xd)  # Eq. (C.16)
        # Eq. (C.17): [[M, -J_X^T], [-J_X, 0]] [X''; F] = [G_0 + J_theta^T tau; C_0].
        K = np.block([[self.M, -JX.T], [-JX, np.zeros((8, 8))]])
        sol = np.linalg.solve(K, np.concatenate([G_0 + J_THETA.T @ tau_tot, C_0]))
        Xdd, F = sol[:9], sol[9:]
        tau_joint = tau_tot - self.I_a * (J_THETA @ Xdd)  # the armature's reaction is a joint torque
        # Feet (massless in the paper): vertical and moment balance about each ankle axis; the friction
        # under a foot balances the horizontal ankle force and the foot's lateral weight.
        w_F = -p.m_F * gv[1]
        m_gx = (p.h_a - p.d_F) * p.m_F * gv[0]
        d_R = (tau_joint[0] - p.h_a * F[6] + m_gx) / p.l_f
        d_L = (tau_joint[3] + p.h_a * F[4] - m_gx) / p.l_f
        S_R, S_L = F[7] + w_F, F[5] + w_F
        F_RO, F_RI = 0.5 * (S_R + d_R), 0.5 * (S_R - d_R)  # Eqs. (D.6)-(D.7), corrected
        F_LO, F_LI = 0.5 * (S_L + d_L), 0.5 * (S_L - d_L)  # Eqs. (D.4)-(D.5), corrected
        # Eq. (D.8): P = J_Z1^T F + J_Z2^T tau (+ the feet's lateral weight on a cross slope).
        F_all = self.F_all(gv)
        P = float(self.J_Z1(gv) @ F + self.J_Z2(gv) @ tau_joint) + 2.0 * m_gx / F_all
        return Dynamics(
            Xdd=Xdd,
            F=F,
            tau_joint=tau_joint,
            P_cop=P,
            ground=(float(F_RO), float(F_RI), float(F_LI), float(F_LO)),
            phidd=float(J_PHI2 @ Xdd),
        )

    def cop(self, theta, dtheta, tau_phi: float, g_vec=None) -> float:
        """Eq. (D.1): ``P_CoP = P(theta) tau_phi + Q(theta, dtheta) + R(theta, g, F_e)`` [m].

        ``tau_phi`` is distributed by eq. (4); by virtual work any ``tau`` with ``J^T tau = tau_phi``
        gives the same CoP.
        """
        J = self.J(theta)
        return self.dynamics(theta, dtheta, J * (tau_phi / float(J @ J)), g_vec).P_cop

    def P(self, theta: np.ndarray, g_vec=None) -> float:
        """Eq. (D.12): ``dP_CoP / dtau_phi`` [m/(N m)] (negative: the CoP first moves against the torque)."""
        zero = np.zeros(4)
        J = self.J(theta)
        a = self.dynamics(theta, zero, J / float(J @ J), g_vec).P_cop
        return a - self.dynamics(theta, zero, zero, g_vec).P_cop

    def Q(self, theta: np.ndarray, dtheta: np.ndarray, g_vec=None) -> float:
        """Eq. (D.13): the velocity terms of the CoP [m] (centrifugal, plus the motors' damping if set)."""
        zero = np.zeros(4)
        return self.dynamics(theta, dtheta, zero, g_vec).P_cop - self.dynamics(theta, zero, zero, g_vec).P_cop

    def R(self, theta: np.ndarray, g_vec=None) -> float:
        """Eq. (D.14): the CoP [m] with no torque and at rest (gravity and the slope's force only)."""
        zero = np.zeros(4)
        return self.dynamics(theta, zero, zero, g_vec).P_cop

    def cop_static(self, phi: float, g_vec=None) -> float:
        """The CoP [m] held at rest at ``phi``: ``P(theta) (G + xi) + R``; on flat ground ``x_G`` of all
        masses (the feet included)."""
        th = self.theta_of_phi(phi)
        tau_phi = self.G(th) + self.xi(th, g_vec)  # Eq. (15): tau_phi = G + xi at rest
        return self.cop(th, np.zeros(4), tau_phi, g_vec)

    def cop_zmp(self, theta: np.ndarray, dtheta: np.ndarray, Xdd: np.ndarray, g_vec=None) -> float:
        """The CoP from the whole robot's moment balance about the floor point under the origin [m].

        ``P F_all = sum_k m_k [x_k (y_k'' - g_y) - (y_k + h_a)(x_k'' - g_x)] + sum_k I_k omega_k'``
        over body, legs and feet (angular accelerations counter-clockwise). A check of (D.8): the
        two agree for any joint torques.
        """
        p = self.p
        gx, gy = (0.0, -p.g) if g_vec is None else (float(g_vec[0]), float(g_vec[1]))
        X = self.X(theta)
        num = 0.0
        for ix, m in ((IX_B, p.m_B), (IX_L, p.m_L), (IX_R, p.m_L)):
            x, y = X[ix], X[ix + 1]
            num += m * (x * (Xdd[ix + 1] - gy) - (y + p.h_a) * (Xdd[ix] - gx))
        num += -p.I_B * Xdd[ITH_B] - p.I_L * Xdd[ITH_L] + p.I_L * Xdd[ITH_R]
        num += 2.0 * p.m_F * (p.h_a - p.d_F) * gx  # the feet (at +-x_f: their x terms cancel)
        return num / self.F_all(g_vec)
