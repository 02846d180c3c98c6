"""Stationary state, linearisation, controllability and gain design of the CoP loop, Section 3.2.

Pure numpy/scipy. The plant is the five-link model of :mod:`biped_slope_env.control.five_link` on the
closed chain, eq. (5), with the CoP of eq. (6) and the integrator state of eqs. (7)-(8); the state is
``x = [phi, dphi, tau_CoP]`` and the input ``u = Delta tau_phi``, the feedback part of eq. (2):

    u = -K_p Delta phi - K_d Delta dphi + K_CoP Delta tau_CoP.

Sign note: eq. (10) prints ``-K_CoP Delta tau_CoP``, which contradicts eq. (2) (``+K_CoP tau_CoP`` with
``tau_CoP = int(P_d - P_CoP) dt``); with a positive ``K_CoP``, eq. (2)'s sign is the stabilising one
for this robot (more sway to the right moves the CoP to the right). Gains here are in eq. (2)'s sign,
so ``K`` of eq. (11) reads ``[K_p, K_d, -K_CoP]`` in ``u = -K x``.

The gravity compensation ``G`` of eq. (2), when on, is part of the plant (it is what makes eq. (13)'s
second row ``-xi' J / M`` only); so is the motors' damping along ``phi`` (the back-EMF, which the paper
leaves out; from the MJCF, on by default in :class:`FiveLinkModel`). The paper's eqs. (13)-(14) lose the
minus of eq. (8) in the third row, and (13) prints ``P' G'`` for ``P G'`` (the CoP's direct response
to the compensation torque); here ``d tau_CoP/dt = P_d - P_CoP`` throughout, so the controllability
determinant (16) comes out as ``+ (1/M^3) dP_CoP/dphi`` (the print has ``-``; either way it is nonzero,
which is the paper's point, and the damping does not change it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg
from scipy.optimize import brentq

from biped_slope_env.control.five_link import FiveLinkModel, FrontalParams, gravity_in_slope_frame
from biped_slope_env.control.law import CoPGains

PHI_MAX = 0.6  # [rad] the hip-roll joint range of the MJCF: no stationary state beyond it


def _model(model: FiveLinkModel | None, motor_damping: bool = True) -> FiveLinkModel:
    if model is not None:
        if not isinstance(model, FiveLinkModel):
            raise ValueError(f"model must be a FiveLinkModel, got {type(model).__name__}")
        return model
    return FiveLinkModel(FrontalParams.from_robot(motor_damping=motor_damping))


def _finite(name: str, v, positive: bool = False) -> float:
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {v!r}") from None
    if not math.isfinite(f) or (positive and f <= 0):
        raise ValueError(f"{name} must be a finite number{' > 0' if positive else ''}, got {v!r}")
    return f


# --- 3.2.2 the stationary state -------------------------------------------------------------------
@dataclass(frozen=True)
class StationaryState:
    """The equilibrium ``x_bar = [phi, 0, tau_CoP]`` of Section 3.2.2 and what holds it.

    ``phi`` [rad], ``tau_cop`` [m s] (NaN when ``K_CoP = 0``: no integral action to hold it),
    ``tau_phi = G + xi`` [N m] (eq. (15)), ``theta`` (4,), ``P_d`` [m], ``g_vec`` the gravity in the
    slope frame.
    """

    phi: float
    tau_cop: float
    tau_phi: float
    theta: np.ndarray
    P_d: float
    g_vec: np.ndarray


def stationary_state(
    P_d: float = 0.0,
    gains: CoPGains | None = None,
    *,
    model: FiveLinkModel | None = None,
    slope_deg: float = 0.0,
    cross_slope_deg: float = 0.0,
) -> StationaryState:
    """Solve ``x' = 0`` for the desired CoP ``P_d`` [m] on a floor of the given gradients [deg].

    From eq. (8), ``P_CoP = P_d``; at rest eq. (5) gives ``tau_phi = G + xi`` (15), and the CoP (6) is
    then a function of ``phi`` alone, solved here for ``phi``. The control law's stationary value
    ``tau_phi = K_p (phi_d - phi) + K_CoP tau_CoP + G`` then fixes ``tau_CoP``.
    """
    m = _model(model)
    P_d = _finite("P_d", P_d)
    edge = m.p.x_f + m.p.l_f
    if abs(P_d) >= edge:
        raise ValueError(f"P_d must lie inside the support polygon, |P_d| < {edge} m, got {P_d}")
    g_vec = gravity_in_slope_frame(slope_deg, cross_slope_deg, m.p.g)
    gains = gains or CoPGains()

    def residual(phi: float) -> float:
        return m.cop_static(phi, g_vec) - P_d

    lo, hi = -PHI_MAX, PHI_MAX
    if residual(lo) * residual(hi) > 0:
        raise ValueError(
            f"no stationary state for P_d={P_d} m on slope {slope_deg} / cross slope {cross_slope_deg} deg "
            f"within |phi| < {PHI_MAX} rad"
        )
    phi = brentq(residual, lo, hi, xtol=1e-14, rtol=1e-14)
    th = m.theta_of_phi(phi)
    tau_phi = m.G(th) + m.xi(th, g_vec)  # Eq. (15)
    G_hat = m.G(th) if gains.gravity_compensation else 0.0
    phi_d = gains.phi_d
    if gains.sway_feedforward:  # the law's reference, law.phi_of_cop, with this model's masses
        k = (m.p.m_B * m.p.L + 2.0 * m.p.m_L * m.p.l) / m.p.m_total
        phi_d += math.asin(min(max(P_d / k, -1.0), 1.0))
    if gains.K_cop > 0:
        tau_cop = (tau_phi - gains.K_p * (phi_d - phi) - G_hat) / gains.K_cop  # Section 3.2.2
    else:
        tau_cop = math.nan
    return StationaryState(phi=phi, tau_cop=tau_cop, tau_phi=tau_phi, theta=th, P_d=P_d, g_vec=g_vec)


# --- 3.2.3 linearisation ----------------------------------------------------------------------------
@dataclass(frozen=True)
class LinearModel:
    """Eq. (12), ``x' = A x + B u``, and the CoP output ``Delta P_CoP = C x + D u``.

    ``A`` (3, 3), ``B`` (3,), ``C`` (3,), ``D`` (scalar) [m/(N m)], ``M`` the inertia along ``phi``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: float
    M: float
    state: StationaryState
    gravity_compensation: bool


def _plant(m: FiveLinkModel, st: StationaryState, comp: bool):
    """The nonlinear plant ``f(x, u)`` and CoP ``P(x, u)`` about the stationary state."""
    G_hat = (lambda th: m.G(th)) if comp else (lambda th: 0.0)
    tau_fb_bar = st.tau_phi - G_hat(st.theta)

    def evaluate(x: np.ndarray, u: float) -> tuple[np.ndarray, float]:
        phi, dphi = x[0], x[1]
        th = m.theta_of_phi(phi)
        J = m.J(th)
        tau_phi = tau_fb_bar + u + G_hat(th)  # Eq. (2): feedback + gravity compensation
        d = m.dynamics(th, J * dphi, J * (tau_phi / float(J @ J)), st.g_vec)  # Eqs. (4), (5), (6)
        return np.array([dphi, d.phidd, st.P_d - d.P_cop]), d.P_cop  # Eq. (8)

    return evaluate


def linearise(
    state: StationaryState,
    *,
    model: FiveLinkModel | None = None,
    gravity_compensation: bool = True,
    eps: float = 1e-6,
) -> LinearModel:
    """Eqs. (12)-(15) by central differences of the nonlinear plant about ``state``."""
    m = _model(model)
    eps = _finite("eps", eps, positive=True)
    f = _plant(m, state, gravity_compensation)
    x0 = np.array([state.phi, 0.0, state.tau_cop if math.isfinite(state.tau_cop) else 0.0])
    A = np.zeros((3, 3))
    C = np.zeros(3)
    for j in range(2):  # tau_CoP enters only through u
        e = np.zeros(3)
        e[j] = eps
        (fp, Pp), (fm, Pm) = f(x0 + e, 0.0), f(x0 - e, 0.0)
        A[:, j] = (fp - fm) / (2 * eps)
        C[j] = (Pp - Pm) / (2 * eps)
    (fp, Pp), (fm, Pm) = f(x0, eps), f(x0, -eps)
    B = (fp - fm) / (2 * eps)
    D = (Pp - Pm) / (2 * eps)
    return LinearModel(
        A=A,
        B=B,
        C=C,
        D=float(D),
        M=m.M_phi(state.theta),
        state=state,
        gravity_compensation=gravity_compensation,
    )


def linearise_eq13(
    state: StationaryState, *, model: FiveLinkModel | None = None, gravity_compensation: bool = True
) -> tuple[np.ndarray, np.ndarray]:
    """Eqs. (13)-(14) term by term, the primes (``d/dtheta`` times ``J``) as derivatives along the chain.

    ``A[1, 0] = -(xi' + G' - G_hat') J / M`` (``G_hat`` the compensation, so ``-xi' J / M`` with it, as
    printed), ``A[2, 0] = -(P' tau_phi + P G_hat' + R') J``, ``B = [0, 1/M, -P]``; and, beyond the
    paper, the damping terms ``A[1, 1] = -J^T b J / M`` and ``A[2, 1] = -dQ/d(dphi)``.
    """
    m = _model(model)
    th, g = state.theta, state.g_vec
    h = 1e-6

    def along(fun):  # d/dphi along the chain = (d/dtheta) J
        return (fun(m.theta_of_phi(state.phi + h)) - fun(m.theta_of_phi(state.phi - h))) / (2 * h)

    M = m.M_phi(th)
    dG = along(m.G)
    dxi = along(lambda t: m.xi(t, g))
    dP = along(lambda t: m.P(t, g))
    dR = along(lambda t: m.R(t, g))
    P_bar = m.P(th, g)
    c = 1.0 if gravity_compensation else 0.0
    J = m.J(th)
    dQ = (m.Q(th, J * h, g) - m.Q(th, -J * h, g)) / (2 * h)
    A = np.array(
        [
            [0.0, 1.0, 0.0],
            [-(dxi + dG - c * dG) / M, -m.damping_phi(th) / M, 0.0],  # Eq. (13), row 2
            [-(dP * state.tau_phi + P_bar * c * dG + dR), -dQ, 0.0],  # Eq. (13), row 3, with eq. (8)'s sign
        ]
    )
    B = np.array([0.0, 1.0 / M, -P_bar])  # Eq. (14), with eq. (8)'s sign
    return A, B


def controllability_matrix(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``[B, A B, A^2 B]`` (3, 3)."""
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float).reshape(-1)
    if A.shape != (3, 3) or B.shape != (3,):
        raise ValueError(f"A must be (3, 3) and B (3,), got {A.shape} and {B.shape}")
    return np.column_stack([B, A @ B, A @ A @ B])


def controllability_determinant(A: np.ndarray, B: np.ndarray) -> float:
    """Eq. (16): the determinant of the controllability matrix."""
    return float(np.linalg.det(controllability_matrix(A, B)))


def controllability_determinant_eq16(state: StationaryState, *, model: FiveLinkModel | None = None) -> float:
    """Eq. (16)'s closed form, ``(1/M^3) dP_CoP/dphi`` at rest (the CoP's shift as the CoM moves along
    ``phi``); the same with or without gravity compensation and damping."""
    m = _model(model)
    h = 1e-6
    dP = (m.cop_static(state.phi + h, state.g_vec) - m.cop_static(state.phi - h, state.g_vec)) / (2 * h)
    return dP / m.M_phi(state.theta) ** 3


# --- closed loop ------------------------------------------------------------------------------------
def _check_gains(gains) -> CoPGains:
    if not isinstance(gains, CoPGains):
        raise ValueError(f"gains must be a CoPGains, got {type(gains).__name__}")
    return gains


def _lowpass_alpha(lowpass_hz: float, dt: float) -> float:
    return 1.0 - math.exp(-2.0 * math.pi * lowpass_hz * dt)  # as law.LowPass


def closed_loop_matrix(lin: LinearModel, gains: CoPGains, dt: float | None = None) -> np.ndarray:
    """The closed loop of eq. (12) under eq. (2).

    Continuous (``dt`` None): ``A + B k`` with ``k = [-K_p, -K_d, K_CoP]``; with ``gains.lowpass_hz`` a
    fourth state, the filtered CoP ``y' = w_c (P - y)``, feeds the integrator.

    Sampled at ``dt`` [s] (as the controller runs): the plant ``[phi, dphi]`` under a zero-order hold, the
    load cells read with the torque of the previous period, the integrator updated by explicit Euler
    before the torque is computed (``FrontalCoPLaw.update``). State ``[phi, dphi, tau_CoP, u_prev(, y)]``.
    """
    gains = _check_gains(gains)
    A, B, C, D = lin.A, lin.B, lin.C, lin.D
    k = np.array([-gains.K_p, -gains.K_d, gains.K_cop])
    f_c = gains.lowpass_hz
    if dt is None:
        Acl = A + np.outer(B, k)
        if f_c is None:
            return Acl
        w = 2.0 * math.pi * f_c
        A4 = np.zeros((4, 4))
        A4[:3, :3] = Acl
        A4[2, :] = [0.0, 0.0, 0.0, -1.0]  # tau_CoP' = P_d - y
        A4[3, :3] = w * (C + D * k)
        A4[3, 3] = -w
        return A4
    dt = _finite("dt", dt, positive=True)
    # Zero-order-hold discretisation of the mechanical part.
    aug = np.zeros((3, 3))
    aug[:2, :2] = A[:2, :2]
    aug[:2, 2] = B[:2]
    E = scipy.linalg.expm(aug * dt)
    Phi, Gam = E[:2, :2], E[:2, 2]
    n = 4 if f_c is None else 5
    T = np.zeros((n, n))
    # Measured CoP P_k = C_z z_k + D u_{k-1}, as a row over the state [phi, dphi, tau, u_prev, (y_prev)].
    P_row = np.zeros(n)
    P_row[:2], P_row[3] = C[:2], D
    if f_c is None:
        y_row = P_row
    else:
        a = _lowpass_alpha(f_c, dt)
        y_row = a * P_row
        y_row[4] += 1.0 - a
    tau_next = np.zeros(n)
    tau_next[2] = 1.0
    tau_next -= dt * y_row  # Eq. (8), explicit Euler
    u_row = gains.K_cop * tau_next
    u_row[0] -= gains.K_p
    u_row[1] -= gains.K_d
    T[:2, :2] = Phi
    T[:2, :] += np.outer(Gam, u_row)
    T[2, :] = tau_next
    T[3, :] = u_row
    if f_c is not None:
        T[4, :] = y_row
    return T


def closed_loop_eigenvalues(
    gains: CoPGains,
    *,
    P_d: float = 0.0,
    slope_deg: float = 0.0,
    cross_slope_deg: float = 0.0,
    model: FiveLinkModel | None = None,
    motor_damping: bool = True,
    dt: float | None = None,
) -> np.ndarray:
    """Eigenvalues of the closed loop about the stationary state: in the s-plane (``dt`` None) or the
    z-plane (sampled at ``dt``). Gravity compensation and the load-cell filter as ``gains`` say;
    ``motor_damping`` (when no ``model`` is given) includes the motors' back-EMF damping along ``phi``."""
    gains = _check_gains(gains)
    m = _model(model, motor_damping)
    st = stationary_state(P_d, gains, model=m, slope_deg=slope_deg, cross_slope_deg=cross_slope_deg)
    lin = linearise(st, model=m, gravity_compensation=gains.gravity_compensation)
    return np.linalg.eigvals(closed_loop_matrix(lin, gains, dt))


def is_stabilising(gains: CoPGains, **kwargs) -> tuple[bool, np.ndarray]:
    """``(stable, eigenvalues)``: whether ``gains`` make the stationary state locally asymptotically
    stable (all ``Re < 0``, or all ``|z| < 1`` with ``dt``). Keyword arguments as
    :func:`closed_loop_eigenvalues`."""
    ev = closed_loop_eigenvalues(gains, **kwargs)
    stable = bool(np.all(np.abs(ev) < 1.0)) if kwargs.get("dt") is not None else bool(np.all(ev.real < 0.0))
    return stable, ev


# --- gain design by LQR -----------------------------------------------------------------------------
@dataclass(frozen=True)
class LQRDesign:
    """An LQR design: ``K = [K_p, K_d, K_CoP]`` in eq. (2)'s sign, as :class:`CoPGains` too.

    ``eigenvalues`` of the closed loop the design was made for (s-plane, or z-plane with ``dt``);
    ``S`` the Riccati solution; ``Q``, ``R``, ``N`` the cost.
    """

    K: np.ndarray
    gains: CoPGains
    eigenvalues: np.ndarray
    S: np.ndarray
    Q: np.ndarray
    R: float
    N: np.ndarray
    dt: float | None


def lqr(A, B, Q, R, N=None, *, discrete: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Infinite-horizon LQR: ``(K, S, eigenvalues)`` with ``u = -K x``.

    Continuous: minimises ``int (x'Qx + 2 x'N u + u'Ru) dt`` for ``x' = A x + B u``
    (``scipy.linalg.solve_continuous_are``, ``K = R^-1 (B'S + N')``); discrete (``discrete=True``):
    ``sum (x'Qx + 2 x'N u + u'Ru)`` for ``x+ = A x + B u`` (``solve_discrete_are``,
    ``K = (R + B'SB)^-1 (B'SA + N')``). Raises ``ValueError`` on bad shapes and when no stabilising
    solution exists (an uncontrollable unstable mode, or ``Q`` that hides one).
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    n = A.shape[0]
    B = np.asarray(B, dtype=float).reshape(n, -1)
    m = B.shape[1]
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    R = np.atleast_2d(np.asarray(R, dtype=float))
    N = np.zeros((n, m)) if N is None else np.asarray(N, dtype=float).reshape(n, m)
    if A.shape != (n, n) or Q.shape != (n, n) or R.shape != (m, m):
        raise ValueError(
            f"lqr needs A (n, n), B (n, m), Q (n, n), R (m, m); "
            f"got {A.shape}, {B.shape}, {Q.shape}, {R.shape}"
        )
    for name, M in (("A", A), ("B", B), ("Q", Q), ("R", R), ("N", N)):
        if not np.isfinite(M).all():
            raise ValueError(f"lqr: {name} must be finite")
    if np.linalg.eigvalsh(0.5 * (R + R.T)).min() <= 0:
        raise ValueError("lqr: R must be positive definite")
    try:
        if discrete:
            S = scipy.linalg.solve_discrete_are(A, B, Q, R, s=N)
            K = np.linalg.solve(R + B.T @ S @ B, B.T @ S @ A + N.T)
        else:
            S = scipy.linalg.solve_continuous_are(A, B, Q, R, s=N)
            K = np.linalg.solve(R, B.T @ S + N.T)
    except (np.linalg.LinAlgError, ValueError) as err:
        raise ValueError(f"the LQR problem has no stabilising solution ({err})") from err
    ev = np.linalg.eigvals(A - B @ K)
    stable = np.all(np.abs(ev) < 1.0) if discrete else np.all(ev.real < 0.0)
    if not (np.isfinite(K).all() and stable):
        raise ValueError(f"the LQR problem has no stabilising solution (closed-loop eigenvalues {ev})")
    return K, S, ev


def lqr_gains(
    Q=None,
    R: float = 1.0,
    *,
    cop_weight: float = 0.0,
    P_d: float = 0.0,
    slope_deg: float = 0.0,
    cross_slope_deg: float = 0.0,
    model: FiveLinkModel | None = None,
    gravity_compensation: bool = True,
    dt: float | None = None,
    base: CoPGains | None = None,
) -> LQRDesign:
    """Design ``K`` by LQR on eq. (12) ("based on the framework of optimal control", Section 3.2.3).

    Minimises ``int (x^T Q x + cop_weight Delta P_CoP^2 + R u^2) dt`` with ``x = [phi, dphi, tau_CoP]``
    (``Delta P_CoP = C x + D u``, a cross term). ``Q`` (3, 3) symmetric positive semi-definite (default
    ``diag(0, 0, 1e4)``), ``R > 0`` [1/(N m)^2]. Continuous (``solve_continuous_are``) or, with ``dt``,
    discrete on the zero-order-hold model (``solve_discrete_are``, cost ``Q dt``, ``R dt``); the result is
    then checked on the sampled loop of :func:`closed_loop_matrix`. ``base`` supplies the other fields
    of the returned ``CoPGains`` (``phi_d``, limits, filter).

    Raises ``ValueError`` on bad weights and when the problem has no stabilising solution.
    """
    Qm = np.diag([0.0, 0.0, 1e4]) if Q is None else np.asarray(Q, dtype=float)
    if Qm.shape != (3, 3) or not np.isfinite(Qm).all():
        raise ValueError(f"Q must be a finite (3, 3) matrix over [phi, dphi, tau_CoP], got shape {Qm.shape}")
    if not np.allclose(Qm, Qm.T):
        raise ValueError("Q must be symmetric")
    if np.linalg.eigvalsh(Qm).min() < -1e-12 * max(1.0, np.abs(Qm).max()):
        raise ValueError(f"Q must be positive semi-definite, its eigenvalues are {np.linalg.eigvalsh(Qm)}")
    R = _finite("R", R, positive=True)
    cop_weight = _finite("cop_weight", cop_weight)
    if cop_weight < 0:
        raise ValueError(f"cop_weight must be >= 0, got {cop_weight}")
    if dt is not None:
        dt = _finite("dt", dt, positive=True)
    base = base or CoPGains()
    base = replace(base, gravity_compensation=gravity_compensation)
    m = _model(model)
    st = stationary_state(P_d, base, model=m, slope_deg=slope_deg, cross_slope_deg=cross_slope_deg)
    lin = linearise(st, model=m, gravity_compensation=gravity_compensation)
    A, B = lin.A, lin.B.reshape(3, 1)
    Cy = lin.C.reshape(1, 3)
    Qc = Qm + cop_weight * Cy.T @ Cy
    Nc = cop_weight * Cy.T * lin.D
    Rc = np.array([[R + cop_weight * lin.D**2]])
    if dt is None:
        Kl, S, _ = lqr(A, B, Qc, Rc, Nc)
    else:  # zero-order hold; the cost sampled as Q dt, R dt, N dt
        aug = np.zeros((4, 4))
        aug[:3, :3], aug[:3, 3] = A, B.ravel()
        E = scipy.linalg.expm(aug * dt)
        Kl, S, _ = lqr(E[:3, :3], E[:3, 3:], Qc * dt, Rc * dt, Nc * dt, discrete=True)
    Kl = Kl.ravel()
    K = np.array([Kl[0], Kl[1], -Kl[2]])  # u = -Kl x  ->  eq. (2)'s signs
    if K[0] < 0 or K[1] < 0 or K[2] < 0:
        raise ValueError(
            f"the LQR gain K = [K_p, K_d, K_CoP] = {K} has a negative entry, which eq. (2) with "
            "CoPGains does not allow; change the weights (a negative K_d means the motors' damping "
            "already exceeds the optimum: weight dphi or u more)"
        )
    gains = replace(base, K_p=float(K[0]), K_d=float(K[1]), K_cop=float(K[2]))
    ev = np.linalg.eigvals(closed_loop_matrix(lin, gains, dt))
    stable = np.all(np.abs(ev) < 1.0) if dt is not None else np.all(ev.real < 0.0)
    if not stable:
        raise ValueError(
            f"the LQR gains {K} do not stabilise the loop they were designed for: eigenvalues {ev}"
        )
    return LQRDesign(K=K, gains=gains, eigenvalues=ev, S=S, Q=Qm, R=R, N=Nc.ravel(), dt=dt)
