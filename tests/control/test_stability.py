"""Control layer, the stability analysis of Section 3.2: stationary state, linearisation (12)-(15),
controllability (16), closed-loop eigenvalues and LQR, against closed forms. Pure numpy/scipy."""

import math
from dataclasses import replace

import numpy as np
import pytest

from biped_slope_env.control.five_link import FiveLinkModel, FrontalParams
from biped_slope_env.control.law import CoPGains
from biped_slope_env.control.stability import (
    closed_loop_eigenvalues,
    closed_loop_matrix,
    controllability_determinant,
    controllability_determinant_eq16,
    is_stabilising,
    linearise,
    linearise_eq13,
    lqr,
    lqr_gains,
    stationary_state,
)


@pytest.fixture(scope="module")
def m():
    return FiveLinkModel()


def _static_numbers(m):
    p = m.p
    a = p.m_B * p.L + 2 * p.m_L * p.l
    b = p.m_B * (p.h_B + p.h_a) + 2 * p.m_L * p.h_a + 2 * p.m_F * (p.h_a - p.d_F)
    return a, b


@pytest.mark.parametrize(("cross", "P_d"), [(0.0, 0.0), (0.0, 0.015), (3.0, 0.0), (-2.0, -0.01)])
def test_stationary_state_closed_form(m, cross, P_d):
    """At rest: P F_all = sum m (x (-g_y) + (y + h_a) g_x) = P_d F_all. For the parallelogram this is
    a sin(phi) cos(c) + (a cos(phi) + b) sin(c) = P_d m_total cos(c)."""
    st = stationary_state(P_d, CoPGains(), model=m, cross_slope_deg=cross)
    a, b = _static_numbers(m)
    c = math.radians(cross)
    lhs = a * math.sin(st.phi) * math.cos(c) + (a * math.cos(st.phi) + b) * math.sin(c)
    assert lhs == pytest.approx(P_d * m.p.m_total * math.cos(c), abs=1e-12)
    if P_d == 0:
        assert st.phi == pytest.approx(-c - math.asin(b * math.sin(c) / a), abs=1e-12)
    # Eq. (15) and the stationary value of the law: tau_phi = G + xi = K_p (phi_d - phi) + K_CoP tau_CoP + G.
    g = CoPGains()
    assert st.tau_phi == pytest.approx(m.G(st.theta) + m.xi(st.theta, st.g_vec))
    assert g.K_p * (g.phi_d - st.phi) + g.K_cop * st.tau_cop + m.G(st.theta) == pytest.approx(st.tau_phi)


def test_sway_feedforward_leaves_nothing_for_the_integrator_on_flat_ground(m):
    st = stationary_state(0.012, CoPGains(sway_feedforward=True), model=m)
    assert st.tau_cop == pytest.approx(0.0, abs=1e-12)  # phi_d = phi_bar and G holds it
    assert stationary_state(0.012, CoPGains(), model=m).tau_cop > 1e-4  # K_p pulls towards upright


def test_stationary_sway_leans_uphill_on_a_cross_slope(m):
    up = stationary_state(0.0, model=m, cross_slope_deg=2.0)  # left side higher
    assert up.phi < math.radians(-2.0)  # leans left, more than the floor's tilt (the CoM is above the ankles)
    assert stationary_state(0.0, model=m, slope_deg=5.0).phi == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("comp", [True, False])
@pytest.mark.parametrize(
    ("cross", "P_d", "damping"), [(0.0, 0.0, True), (3.0, 0.01, True), (-2.0, 0.0, False)]
)
def test_numerical_linearisation_matches_eq13(comp, cross, P_d, damping):
    m = FiveLinkModel(FrontalParams.from_robot(motor_damping=damping))
    st = stationary_state(P_d, model=m, cross_slope_deg=cross)
    lin = linearise(st, model=m, gravity_compensation=comp)
    A13, B13 = linearise_eq13(st, model=m, gravity_compensation=comp)
    np.testing.assert_allclose(lin.A, A13, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(lin.B, B13, rtol=1e-6, atol=1e-9)
    assert lin.C == pytest.approx(-lin.A[2]) and lin.D == pytest.approx(-lin.B[2])
    if comp and cross == 0:
        assert abs(lin.A[1, 0]) < 1e-6  # with G compensated, eq. (13)'s -xi' J / M vanishes on flat ground


@pytest.mark.parametrize("damping", [True, False])
@pytest.mark.parametrize("comp", [True, False])
def test_controllability_determinant_is_nonzero_and_matches_eq16(damping, comp):
    m = FiveLinkModel(FrontalParams.from_robot(motor_damping=damping))
    for cross, P_d in ((0.0, 0.0), (2.0, -0.01)):
        st = stationary_state(P_d, model=m, cross_slope_deg=cross)
        lin = linearise(st, model=m, gravity_compensation=comp)
        det = controllability_determinant(lin.A, lin.B)
        assert det == pytest.approx(controllability_determinant_eq16(st, model=m), rel=1e-5)
        assert abs(det) > 10.0  # (1/M^3) dP/dphi with M ~ 0.12 kg m^2, dP/dphi ~ 0.13 m/rad


def test_closed_loop_eigenvalues_are_the_roots_of_the_hand_derived_cubic(m):
    """Flat ground, gravity compensated: M s^3 + (D + K_d + K_CoP P M) s^2 + K_p s + K_CoP dP/dphi."""
    th = m.theta_of_phi(0.0)
    M, D, P = m.M_phi(th), m.damping_phi(th), m.P(th)
    h = 1e-6
    k_s = (m.cop_static(h) - m.cop_static(-h)) / (2 * h)
    for g in (CoPGains(), CoPGains(K_p=10, K_cop=75), CoPGains(K_p=40, K_d=3.0, K_cop=900)):
        roots = np.roots([M, D + g.K_d + g.K_cop * P * M, g.K_p, g.K_cop * k_s])
        ev = closed_loop_eigenvalues(g, model=m)
        np.testing.assert_allclose(np.sort_complex(ev), np.sort_complex(roots), rtol=1e-5)


def test_paper_gains_need_the_motor_damping():
    """The feasibility finding: K_d = 0.0005 alone cannot stabilise the loop; the back-EMF damping does."""
    assert is_stabilising(CoPGains())[0]
    assert is_stabilising(CoPGains(), dt=0.01)[0]
    assert not is_stabilising(CoPGains(), motor_damping=False)[0]


def test_small_kp_without_gravity_compensation_loses_stability():
    """Without G the loop sees the toppling stiffness (m_B + 2 m_L) g 2 rho (about 5.3 N m/rad)."""
    g = CoPGains(K_p=10.0, K_cop=75.0, lowpass_hz=5.0)
    assert is_stabilising(g, dt=0.01)[0]
    assert is_stabilising(replace(g, gravity_compensation=False), dt=0.01)[0]
    assert not is_stabilising(replace(g, K_p=5.0, gravity_compensation=False), dt=0.01)[0]
    assert is_stabilising(replace(g, K_p=5.0), dt=0.01)[0]


def test_sampled_loop_tends_to_the_continuous_one(m):
    g = CoPGains()
    ev_c = closed_loop_eigenvalues(g, model=m)
    slow = np.sort_complex(ev_c[np.abs(ev_c) < 10])
    dt = 1e-4
    z = closed_loop_eigenvalues(g, model=m, dt=dt)
    s = np.log(z[np.abs(z) > 1e-6].astype(complex)) / dt
    s_slow = np.sort_complex(s[np.abs(s) < 10])
    np.testing.assert_allclose(s_slow, slow, rtol=2e-3)
    # The motors' damping makes the paper's gains tolerate slow sampling; stiffer gains tolerate less.
    assert is_stabilising(g, dt=0.2)[0] and not is_stabilising(g, dt=0.5)[0]
    stiff = CoPGains(K_p=48.5, K_d=4.67, K_cop=925.0)
    assert is_stabilising(stiff, dt=0.01)[0] and not is_stabilising(stiff, dt=0.1)[0]


def test_lowpass_adds_a_state_and_slows_nothing_unstable(m):
    st = stationary_state(0.0, model=m)
    lin = linearise(st, model=m)
    g = CoPGains(K_p=10.0, K_cop=75.0, lowpass_hz=5.0)
    assert closed_loop_matrix(lin, g).shape == (4, 4)
    assert closed_loop_matrix(lin, g, dt=0.01).shape == (5, 5)
    assert closed_loop_matrix(lin, replace(g, lowpass_hz=None), dt=0.01).shape == (4, 4)


def test_lqr_double_integrator_known_solution():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    K, S, ev = lqr(A, B, np.eye(2), np.array([[1.0]]))
    r3 = math.sqrt(3.0)
    np.testing.assert_allclose(K, [[1.0, r3]], rtol=1e-10)
    np.testing.assert_allclose(S, [[r3, 1.0], [1.0, r3]], rtol=1e-10)
    assert np.all(ev.real < 0)
    # Discrete: the Riccati difference equation iterated to its fixed point.
    dt = 0.1
    Ad, Bd = np.array([[1.0, dt], [0.0, 1.0]]), np.array([[0.5 * dt**2], [dt]])
    Q, R = np.eye(2), np.array([[0.5]])
    P = Q.copy()
    for _ in range(5000):
        Kk = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
        P = Q + Ad.T @ P @ (Ad - Bd @ Kk)
    Kd, Sd, evd = lqr(Ad, Bd, Q, R, discrete=True)
    np.testing.assert_allclose(Sd, P, rtol=1e-8)
    np.testing.assert_allclose(Kd, Kk, rtol=1e-8)
    assert np.all(np.abs(evd) < 1)


def test_lqr_raises_without_a_stabilising_solution():
    A = np.diag([1.0, -1.0])  # the unstable mode is not controllable
    B = np.array([[0.0], [1.0]])
    with pytest.raises(ValueError, match="no stabilising solution"):
        lqr(A, B, np.eye(2), np.array([[1.0]]))
    with pytest.raises(ValueError, match="positive definite"):
        lqr(A, B, np.eye(2), np.array([[0.0]]))


@pytest.mark.parametrize("dt", [None, 0.01])
def test_lqr_gains_stabilise_the_robot(dt):
    d = lqr_gains(np.diag([0.0, 0.0, 1e5]), 0.1, dt=dt)
    assert np.all(d.K > 0)
    assert d.gains.K_p == pytest.approx(d.K[0]) and d.gains.K_cop == pytest.approx(d.K[2])
    ok, ev = is_stabilising(d.gains, dt=dt)
    assert ok
    np.testing.assert_allclose(np.sort_complex(ev), np.sort_complex(d.eigenvalues))
    for cross in (-3.0, 3.0):
        assert is_stabilising(d.gains, dt=0.01, cross_slope_deg=cross)[0]


def test_paper_gains_are_an_lqr_design():
    """K_CoP = sqrt(q_tau / R) for a weight on tau_CoP alone: q_tau = 1e4, R = 0.1 gives K_CoP 316,
    K_p 23.5, near the paper's 300 and 15."""
    d = lqr_gains(np.diag([0.0, 0.0, 1e4]), 0.1)
    assert d.K[2] == pytest.approx(math.sqrt(1e4 / 0.1), rel=1e-6)
    assert 10 < d.K[0] < 30


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: stationary_state(0.2), "support polygon"),
        (lambda: stationary_state(float("nan")), "finite"),
        (lambda: stationary_state(0.0, cross_slope_deg=120.0), "cross_slope_deg"),
        (lambda: closed_loop_eigenvalues("paper"), "CoPGains"),
        (lambda: closed_loop_eigenvalues(CoPGains(), dt=0.0), "dt"),
        (lambda: closed_loop_eigenvalues(CoPGains(), model="robot"), "FiveLinkModel"),
        (lambda: lqr_gains(np.eye(2)), r"\(3, 3\)"),
        (lambda: lqr_gains(np.diag([0.0, 0.0, -1.0])), "semi-definite"),
        (lambda: lqr_gains(np.array([[0, 1, 0], [0, 0, 0], [0, 0, 1.0]])), "symmetric"),
        (lambda: lqr_gains(R=-1.0), "R must be"),
        (lambda: lqr_gains(cop_weight=-1.0), "cop_weight"),
        (lambda: lqr_gains(np.diag([0.0, 0.0, 1e3]), 1.0, cop_weight=1e4), "negative entry"),
    ],
)
def test_bad_arguments_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()
