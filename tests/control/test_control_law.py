"""Control layer, the law (2)-(4), (7)-(8) and the observation-only controller. Pure numpy."""

import math

import numpy as np
import pytest

from biped_slope_env.control.balance import TORQUE_LIMITS, CoPBalanceController, load_cell_sides
from biped_slope_env.control.law import (
    CoPGains,
    FrontalCoPLaw,
    cop_lateral,
    joint_torques,
    motor_torques_frontal,
    phi_of_cop,
    tau_phi_law,
    theta_from_encoders,
)
from biped_slope_env.model import constants as C
from biped_slope_env.model.params import robot_params

P = robot_params()


def test_cop_d2_on_hand_made_forces():
    x_f, l_f = P.x_f, P.l_f
    assert cop_lateral(10.0, 0.0, 0.0, 0.0, P) == pytest.approx(x_f + l_f)  # right outer edge
    assert cop_lateral(0.0, 0.0, 0.0, 7.0, P) == pytest.approx(-(x_f + l_f))  # left outer edge
    assert cop_lateral(5.0, 5.0, 0.0, 0.0, P) == pytest.approx(x_f)  # right ankle
    assert cop_lateral(1.0, 2.0, 2.0, 1.0, P) == pytest.approx(0.0)
    # A weighted mean of the four lateral positions: 3 N at +0.13, 1 N at +0.01, 4 N at -0.01.
    assert cop_lateral(3.0, 1.0, 4.0, 0.0, P) == pytest.approx((3 * 0.13 + 1 * 0.01 - 4 * 0.01) / 8)
    assert math.isnan(cop_lateral(0.0, 0.0, 0.0, 0.0, P))


def test_load_cell_sides_follow_the_sensor_order():
    f = np.zeros(8)
    for i, name in enumerate(C.LOAD_CELLS):
        f[i] = {"R_front_outer": 1, "R_rear_outer": 2, "R_front_inner": 10, "R_rear_inner": 20}.get(
            name[5:], 0
        )
        f[i] += {"L_front_inner": 100, "L_rear_inner": 200, "L_front_outer": 1000, "L_rear_outer": 2000}.get(
            name[5:], 0
        )
    assert load_cell_sides(f) == (3, 30, 300, 3000)


def test_motor_torques_do_the_same_virtual_work():
    rng = np.random.default_rng(0)
    for _ in range(5):
        s, aL, aR = rng.normal(scale=0.1, size=3)
        ds, daL, daR = rng.normal(scale=1e-3, size=3)
        th0 = theta_from_encoders(s, aL, aR)
        dth = theta_from_encoders(s + ds, aL + daL, aR + daR) - th0
        tau = rng.normal(size=4)
        t_s, t_l, t_r = motor_torques_frontal(tau)
        assert t_s * ds + t_l * daL + t_r * daR == pytest.approx(tau @ dth, rel=1e-9)


def test_joint_torques_satisfy_eq3_with_least_norm():
    J = np.array([-1.0, -1.0, 1.0, 1.0])
    tau = joint_torques(J, 2.0)
    assert J @ tau == pytest.approx(2.0)  # Eq. (3)
    np.testing.assert_allclose(tau, J / 2.0)


def test_tau_phi_law_and_its_references():
    g = CoPGains(K_d=0.5, K_p=10.0, K_cop=100.0, phi_d=0.1)
    assert tau_phi_law(0.05, 0.2, 0.01, 0.3, g) == pytest.approx(-0.1 + 0.5 + 1.0 + 0.3)
    assert tau_phi_law(0.05, 0.2, 0.01, 0.3, g, phi_d=0.0, dphi_d=0.2) == pytest.approx(-0.5 + 1.0 + 0.3)
    g0 = CoPGains(gravity_compensation=False)
    assert tau_phi_law(0.0, 0.0, 0.0, 0.3, g0) == 0.0


def test_sway_feedforward_follows_the_stationary_relation():
    law = FrontalCoPLaw(P, CoPGains(sway_feedforward=True, phi_d=0.01), 0.01)
    assert law.reference(0.01) == (pytest.approx(0.01 + phi_of_cop(0.01, P)), 0.0)
    assert FrontalCoPLaw(P, CoPGains(), 0.01).reference(0.01) == (0.0, 0.0)
    assert phi_of_cop(10.0, P) == pytest.approx(math.pi / 2)  # clipped, not a math error


def test_integrator_anti_windup_and_reset():
    g = CoPGains(K_cop=300.0, tau_cop_limit=0.3)
    law = FrontalCoPLaw(P, g, 0.01)
    th = theta_from_encoders(0.0, 0.0, 0.0)
    for _ in range(2000):  # all the load on the left outer edge: a large, persistent CoP error
        law.update(th, np.zeros(4), (0.0, 0.0, 0.0, 40.0), 0.0)
    assert g.K_cop * law.state.tau_cop == pytest.approx(0.3)
    law.reset()
    assert law.state.tau_cop == 0.0
    with pytest.raises(ValueError, match="P_d"):
        law.update(th, np.zeros(4), (10.0, 10.0, 10.0, 10.0), float("nan"))


def test_preset_makes_the_switch_bumpless():
    law = FrontalCoPLaw(P, CoPGains(), 0.01)
    th = theta_from_encoders(0.03, -0.03, -0.03)
    law.preset(th, np.zeros(4), 0.4, 0.0)
    tau = law.update(th, np.zeros(4), (10.0, 10.0, 10.0, 10.0), 0.0)  # P = P_d: the integral stays
    assert law.state.tau_phi == pytest.approx(0.4)
    assert np.array([-1, -1, 1, 1]) @ tau == pytest.approx(0.4)


def _obs(q=None, forces=None):
    obs = np.zeros(C.OBS_SENSOR_DIM)
    if q is not None:
        obs[C.OBS_ENCODER_POS] = q
    obs[C.OBS_LOAD_CELLS] = 5.0 if forces is None else forces
    return obs


def test_controller_holds_then_runs_the_law_and_resets():
    ctrl = CoPBalanceController(0.01, t_start=0.02, bumpless=True)
    q0 = np.array([0.0, 0.02, 0.0, -0.02, 0.0, -0.02])
    hold = ctrl.torques(_obs(q0), 0.0)
    np.testing.assert_allclose(hold, 0.0)  # at the held posture
    q1 = q0 + np.array([0, 0.01, 0, -0.01, 0, -0.01])  # the robot swayed a little
    before = ctrl.torques(_obs(q1), 0.0)
    after = ctrl.torques(_obs(q1), 0.0)  # t = t_start: the law takes over the frontal motors
    tau_phi = lambda t: t[1] - t[3] - t[5]  # noqa: E731  (virtual work along phi)
    assert tau_phi(after) == pytest.approx(tau_phi(before), abs=1e-9)  # bumpless
    assert ctrl.law.state.tau_cop != 0.0
    a = ctrl.act(_obs(q1), 0.0)
    assert a.dtype == np.float32 and np.all(np.abs(a) <= 1)
    ctrl.reset()
    assert ctrl.t == 0.0 and ctrl.q_ref is None and ctrl.law.state.tau_cop == 0.0
    assert TORQUE_LIMITS.shape == (6,)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"K_p": -1.0}, "K_p"),
        ({"K_cop": float("nan")}, "K_cop"),
        ({"K_d": True}, "K_d"),
        ({"phi_d": float("inf")}, "phi_d"),
        ({"lowpass_hz": 0.0}, "lowpass_hz"),
        ({"sway_feedforward": 1}, "sway_feedforward"),
    ],
)
def test_bad_gains_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        CoPGains(**kwargs)


def test_bad_controller_arguments_raise():
    with pytest.raises(ValueError, match="dt"):
        CoPBalanceController(0.0)
    with pytest.raises(ValueError, match="t_start"):
        CoPBalanceController(0.01, t_start=-1.0)
