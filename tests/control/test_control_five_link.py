"""Control layer, the frontal five-link model (Appendices B-D) against closed forms and its own
numerical derivatives. Pure numpy: no simulator."""

import math
from dataclasses import replace

import numpy as np
import pytest

from biped_slope_env.control.five_link import (
    J_PHI1,
    J_PHI2,
    J_THETA,
    FiveLinkModel,
    FrontalParams,
    gravity_in_slope_frame,
)
from biped_slope_env.control.law import gravity_term, jacobian, phi_of_cop
from biped_slope_env.model.params import robot_params


@pytest.fixture(scope="module")
def robot():
    return FiveLinkModel()


@pytest.fixture(scope="module")
def general():
    """A non-parallelogram chain (hips narrower than the ankles) with the body's CoM on the hip line."""
    return FiveLinkModel(replace(FrontalParams.from_robot(), l_B=0.05, h_B=0.0))


def _d(f, x, h=1e-6):
    return (f(x + h) - f(x - h)) / (2 * h)


def test_paper_constant_matrices_are_consistent():
    # (C.2): phi = J_phi1 theta = J_phi2 X with theta = J_theta X.
    np.testing.assert_allclose(J_PHI1 @ J_THETA, J_PHI2)


@pytest.mark.parametrize("phi", [-0.4, -0.1, 0.0, 0.2, 0.5])
def test_jacobian_is_constant_for_the_parallelogram(robot, phi):
    th = robot.theta_of_phi(phi)
    np.testing.assert_allclose(robot.J(th), [-1.0, -1.0, 1.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(jacobian(th, robot_params()), robot.J(th))
    assert robot.phi(th) == pytest.approx(phi)
    assert -th[0] + th[1] + th[2] - th[3] == pytest.approx(math.pi)  # Eq. (B.7)


@pytest.mark.parametrize("phi", [-0.3, 0.0, 0.15, 0.35])
def test_jacobian_b11_matches_numerical_derivative_of_the_closed_chain(general, phi):
    th = general.theta_of_phi(phi)
    np.testing.assert_allclose(np.abs(general.C_C(general.X(th))).max(), 0.0, atol=1e-12)
    J_num = _d(general.theta_of_phi, phi)
    np.testing.assert_allclose(general.J(th), J_num, rtol=1e-6, atol=1e-8)
    assert not np.allclose(J_num, [-1, -1, 1, 1], atol=0.05)  # a real test of (B.11), not the trivial case


@pytest.mark.parametrize("model", ["robot", "general"])
def test_constraint_jacobian_velocity_and_c0_match_finite_differences(model, request):
    m = request.getfixturevalue(model)
    th = m.theta_of_phi(0.2)
    X = m.X(th)
    h = 1e-6
    JX_num = np.column_stack([(m.C_C(X + h * e) - m.C_C(X - h * e)) / (2 * h) for e in np.eye(9)])
    np.testing.assert_allclose(m.J_X(X), JX_num, atol=1e-8)  # Eq. (C.12)
    dth = m.J(th) * 0.8
    Xd_num = (m.X(m.theta_of_phi(0.2 + 0.8 * h)) - m.X(m.theta_of_phi(0.2 - 0.8 * h))) / (2 * h)
    np.testing.assert_allclose(m.Xdot(th, dth), Xd_num, atol=1e-7)
    assert np.abs(m.J_X(X) @ m.Xdot(th, dth)).max() < 1e-12  # tangent to the chain
    # Eq. (C.16): along X(t) = X + Xd t, d2/dt2 C_C = J_X' X'.
    Xd = np.random.default_rng(1).normal(size=9)
    h = 1e-4
    C0_num = (m.C_C(X + h * Xd) - 2 * m.C_C(X) + m.C_C(X - h * Xd)) / h**2
    np.testing.assert_allclose(m.C_0(X, Xd), C0_num, atol=1e-5)


@pytest.mark.parametrize("phi", [-0.3, 0.0, 0.12, 0.4])
def test_gravity_term_closed_form_and_potential(robot, general, phi):
    p = robot.p
    th = robot.theta_of_phi(phi)
    closed = -(p.m_B + 2 * p.m_L) * p.g * 2 * p.rho * math.sin(phi)
    assert robot.G(th) == pytest.approx(closed, rel=1e-9, abs=1e-12)
    assert gravity_term(th, robot_params()) == pytest.approx(closed, rel=1e-9, abs=1e-12)

    def V(model, f):  # potential energy of the links along the chain (the feet do not move)
        X = model.X(model.theta_of_phi(f))
        q = model.p
        return q.g * (q.m_B * X[1] + q.m_L * X[4] + q.m_L * X[7])

    for m in (robot, general):
        assert m.G(m.theta_of_phi(phi)) == pytest.approx(_d(lambda f, m=m: V(m, f), phi), rel=1e-6, abs=1e-8)


def test_inertia_and_coriolis(robot, general):
    p = robot.p
    th = robot.theta_of_phi(0.2)
    M_closed = p.m_B * p.L**2 + 2 * (p.m_L * p.l**2 + p.I_L) + sum(p.I_a)  # J = +-1 on every joint
    assert robot.M_phi(th) == pytest.approx(M_closed, rel=1e-12)
    assert robot.C_phi(th, robot.J(th) * 2.0) == pytest.approx(0.0, abs=1e-12)
    # One-DoF Lagrangian: C = 1/2 M'(phi) dphi^2.
    for phi in (-0.2, 0.25):
        th = general.theta_of_phi(phi)
        dphi = 1.5
        C_lagrange = 0.5 * _d(lambda f: general.M_phi(general.theta_of_phi(f)), phi) * dphi**2
        assert general.C_phi(th, general.J(th) * dphi) == pytest.approx(C_lagrange, rel=1e-5)


def test_damping_along_phi_is_the_motors_back_emf(robot):
    p = robot_params()
    th = robot.theta_of_phi(0.0)
    assert robot.damping_phi(th) == pytest.approx(2 * p.damping_hip + 2 * p.damping_ankle_roll)
    assert FiveLinkModel(FrontalParams.from_robot(motor_damping=False)).damping_phi(th) == 0.0


def test_virtual_work_null_space_torques_change_neither_motion_nor_cop(general):
    rng = np.random.default_rng(0)
    g = gravity_in_slope_frame(2.0, -4.0)
    for phi in (-0.2, 0.1):
        th = general.theta_of_phi(phi)
        J = general.J(th)
        dth = J * 0.6
        tau = rng.normal(size=4)
        n = rng.normal(size=4)
        n -= J * (J @ n) / (J @ J)  # J^T n = 0
        a, b = general.dynamics(th, dth, tau, g), general.dynamics(th, dth, tau + n, g)
        assert b.phidd == pytest.approx(a.phidd, abs=1e-10)
        assert b.P_cop == pytest.approx(a.P_cop, abs=1e-12)
        # Eq. (5): M phi'' = J^T tau - C - G - xi - damping.
        rhs = (
            J @ tau
            - general.C_phi(th, dth)
            - general.G(th)
            - general.xi(th, g)
            - general.damping_phi(th) * 0.6
        )
        assert general.M_phi(th) * a.phidd == pytest.approx(rhs, rel=1e-9)


@pytest.mark.parametrize(("slope", "cross"), [(0.0, 0.0), (0.0, 5.0), (3.0, -2.0)])
def test_cop_d8_equals_the_whole_body_moment_balance(robot, general, slope, cross):
    """(D.8) with the corrections (factor of (D.4)-(D.7), ankle height, feet) equals the ZMP of the
    whole robot computed from the accelerations, for any torques."""
    rng = np.random.default_rng(3)
    g = gravity_in_slope_frame(slope, cross)
    for m in (robot, general):
        for phi in (-0.15, 0.2):
            th = m.theta_of_phi(phi)
            dth = m.J(th) * rng.normal()
            tau = rng.normal(size=4)
            d = m.dynamics(th, dth, tau, g)
            assert d.P_cop == pytest.approx(m.cop_zmp(th, dth, d.Xdd, g), abs=1e-12)


def test_cop_decomposition_d1_and_ground_forces(robot):
    g = gravity_in_slope_frame(0.0, 3.0)
    th = robot.theta_of_phi(0.1)
    dth = robot.J(th) * 0.3
    for tau_phi in (-1.0, 0.5):
        P = robot.P(th, g) * tau_phi + robot.Q(th, dth, g) + robot.R(th, g)  # Eq. (D.1)
        assert robot.cop(th, dth, tau_phi, g) == pytest.approx(P, abs=1e-12)
    # At rest (tau_phi = G + xi) the feet carry the weight and (D.2) of the ground forces is the CoP.
    tau_rest = robot.G(th) + robot.xi(th, g)
    J = robot.J(th)
    d = robot.dynamics(th, np.zeros(4), J * tau_rest / (J @ J), g)
    assert abs(d.phidd) < 1e-10
    F_RO, F_RI, F_LI, F_LO = d.ground
    p = robot.p
    assert F_RO + F_RI + F_LI + F_LO == pytest.approx(robot.F_all(g), rel=1e-9)
    P_d2 = (
        F_RO * (p.x_f + p.l_f) + F_RI * (p.x_f - p.l_f) - F_LI * (p.x_f - p.l_f) - F_LO * (p.x_f + p.l_f)
    ) / (F_RO + F_RI + F_LI + F_LO)
    assert P_d2 == pytest.approx(d.P_cop, abs=1e-12)


def test_cop_closed_forms_for_the_parallelogram(robot):
    p = robot.p
    th = robot.theta_of_phi(0.0)
    # The CoP's direct response to tau_phi: -(angular momentum about the floor point) / (M F_all).
    num = p.m_B * p.L * (p.L + p.h_B + p.h_a) + 2 * p.m_L * p.l * (p.l + p.h_a) + 2 * p.I_L
    assert robot.P(th) == pytest.approx(-num / (robot.M_phi(th) * p.m_total * p.g), rel=1e-9)
    for phi in (-0.3, 0.1):
        # At rest on flat ground the CoP is the ground projection of the CoM of all masses.
        P_static = (p.m_B * p.L + 2 * p.m_L * p.l) * math.sin(phi) / p.m_total
        assert robot.cop_static(phi) == pytest.approx(P_static, rel=1e-9)
        assert phi_of_cop(P_static, robot_params()) == pytest.approx(phi, rel=1e-9)


def test_phi_b1_matches_b5_without_body_offset(general):
    th = general.theta_of_phi(0.2)
    assert general.phi_B1(th) == pytest.approx(general.phi(th), rel=1e-9)


def test_leg_pitch_shortens_the_frontal_legs():
    p = robot_params()
    fp = FrontalParams.from_robot(leg_pitch=0.1)
    assert fp.L == pytest.approx(p.L * math.cos(0.1)) and fp.l == pytest.approx(p.l * math.cos(0.1))


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda m: m.theta_of_phi(2.0), "phi must be"),
        (lambda m: m.theta_of_phi(float("nan")), "phi must be"),
        (lambda m: m.dynamics(np.zeros(3), np.zeros(4), np.zeros(4)), "shape"),
        (lambda m: m.external_force(np.array([1.0, 2.0, 3.0])), "g_vec"),
        (lambda m: FrontalParams.from_robot(leg_pitch=2.0), "leg_pitch"),
        (lambda m: gravity_in_slope_frame(95.0, 0.0), "slope_deg"),
        (lambda m: FiveLinkModel(replace(m.p, l=0.3)), "between ankle and hip"),
        (lambda m: FiveLinkModel(replace(m.p, m_B=-1.0)), "positive"),
    ],
)
def test_bad_arguments_raise(robot, call, match):
    with pytest.raises(ValueError, match=match):
        call(robot)
