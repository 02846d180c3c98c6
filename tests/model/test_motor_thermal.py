"""The RE25's two-node thermal model against closed forms, and the winding temperatures in the env."""

import math

import numpy as np
import pytest

from biped_slope_env import BipedSlopeEnv
from biped_slope_env.model import motor
from biped_slope_env.model.motor import ThermalParameters, WindingThermalModel


def _run(model: WindingThermalModel, currents, seconds: float) -> tuple[list[float], list[float]]:
    for _ in range(int(round(seconds / model.dt))):
        model.step(currents)
    return model.winding, model.housing


def test_steady_state_is_ambient_plus_loss_times_both_resistances():
    p = ThermalParameters(alpha=0.0)  # constant resistance: P = I^2 R
    current = 1.0
    loss = current**2 * p.resistance
    t_w, t_h = p.steady_state(current)
    assert t_w == pytest.approx(p.ambient + loss * (p.r_th1 + p.r_th2))
    assert t_h == pytest.approx(p.ambient + loss * p.r_th1)
    # The simulated model settles there (the slow mode is slower than tau_m: the nodes are coupled).
    w, h = _run(WindingThermalModel(1, 1.0, p), [current], 40 * p.tau_motor)
    assert w[0] == pytest.approx(t_w, abs=1e-3) and h[0] == pytest.approx(t_h, abs=1e-3)


def test_steady_state_with_the_copper_coefficient():
    p = ThermalParameters()
    current = 1.2
    t_w, _ = p.steady_state(current)
    # T_w = T_a + P(T_w) (R1 + R2), P rising with T_w.
    assert t_w == pytest.approx(p.ambient + p.loss(current, t_w) * (p.r_th1 + p.r_th2))
    assert t_w > ThermalParameters(alpha=0.0).steady_state(current)[0]
    w, _ = _run(WindingThermalModel(1, 1.0, p), [current], 40 * p.tau_motor)
    assert w[0] == pytest.approx(t_w, abs=1e-2)
    # The continuous current settles at the max winding temperature; it is near the data sheet's
    # nominal current T_c / k_t (1.23 A).
    i_c = p.continuous_current()
    assert p.steady_state(i_c)[0] == pytest.approx(p.t_max)
    assert i_c == pytest.approx(motor.T_CONTINUOUS / motor.K_T, rel=0.15)
    # Past the point where the losses grow faster than the cooling: runaway.
    assert p.steady_state(10.0) == (math.inf, math.inf)


def test_step_response_time_constants():
    """Housing held (huge motor time constant): the winding rises as T_a + P R2 (1 - exp(-t/tau_w));
    winding of no capacity: the housing rises as T_a + P R1 (1 - exp(-t/tau_m)), the winding P R2 above."""
    current = 1.0
    p = ThermalParameters(alpha=0.0, tau_motor=1e12)
    loss = current**2 * p.resistance
    m = WindingThermalModel(1, 0.01, p)
    for t in (p.tau_winding, 3 * p.tau_winding):
        m.reset()
        w, _ = _run(m, [current], t)
        assert w[0] == pytest.approx(
            p.ambient + loss * p.r_th2 * (1 - math.exp(-t / p.tau_winding)), rel=1e-6
        )
    p = ThermalParameters(alpha=0.0, tau_winding=1e-6)
    m = WindingThermalModel(1, 1.0, p)
    for t in (p.tau_motor, 2 * p.tau_motor):
        m.reset()
        w, h = _run(m, [current], t)
        want = p.ambient + loss * p.r_th1 * (1 - math.exp(-t / p.tau_motor))
        assert h[0] == pytest.approx(want, rel=1e-4)
        assert w[0] - h[0] == pytest.approx(loss * p.r_th2, rel=1e-4)


def test_zero_current_stays_at_ambient_and_motors_are_independent():
    m = WindingThermalModel(3, 0.01, ThermalParameters(ambient=30.0))
    w, _ = _run(m, [0.0, 2.0, -2.0], 5.0)
    assert w[0] == pytest.approx(30.0) and w[1] > 31.0 and w[1] == pytest.approx(w[2])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"r_th1": 0.0}, "r_th1"),
        ({"tau_winding": float("nan")}, "tau_winding"),
        ({"ambient": 130.0}, "below t_max"),
        ({"alpha": float("inf")}, "alpha"),
    ],
)
def test_bad_thermal_parameters_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ThermalParameters(**kwargs)


def test_current_from_the_joint_torque():
    # The continuous joint torque of a drive is the motor's T_c behind the gear: I = T_c / k_t.
    for d in (motor.HIP, motor.ANKLE_PITCH, motor.ANKLE_ROLL):
        assert motor.winding_current(d.torque_continuous, d) == pytest.approx(motor.T_CONTINUOUS / motor.K_T)


# --- env ------------------------------------------------------------------------------------------
def test_env_reports_winding_temperatures_from_the_drive_currents():
    env = BipedSlopeEnv(ambient_temp_c=20.0)
    _, info = env.reset(seed=0)
    np.testing.assert_array_equal(info["winding_temp_c"], np.full(6, 20.0))
    action = np.array([0.2, -0.1, 0.0, 0.0, 0.0, 0.0])  # below the current limit: 3.8 and 1.9 N m at rest
    model = WindingThermalModel(6, env.dt, ThermalParameters(ambient=20.0))
    for _ in range(50):
        _, _, term, trunc, info = env.step(action)
        torque = env.data.actuator_force * env.model.actuator_gear[:, 0]
        want = model.step([motor.winding_current(t, d) for t, d in zip(torque, motor.DRIVES, strict=True)])
        if term or trunc:
            break
    np.testing.assert_allclose(info["winding_temp_c"], want, rtol=1e-12)
    w = info["winding_temp_c"]
    # An idle drive (u = 0: its winding shorted through the driver) still carries the back-EMF's current
    # while its joint moves, a little of it.
    assert w[0] > w[1] > 20.0 and 20.0 <= w[2] < 20.05
    _, info = env.reset(seed=0)  # every episode starts at ambient
    np.testing.assert_array_equal(info["winding_temp_c"], np.full(6, 20.0))


def test_overheating_truncates_when_asked():
    from biped_slope_env.policies import HoldPolicy

    extra = np.array([0.5, 0.0, 0.0, 0.0, 0.0, 0.0])  # standing, the hip differential loaded
    for flag in (True, False):
        env = BipedSlopeEnv(truncate_on_overheat=flag, ambient_temp_c=124.0)
        obs, _ = env.reset(seed=0, options={"slope_deg": 0.0})
        policy = HoldPolicy(env)
        for k in range(300):
            action, _ = policy.predict(obs, episode_start=np.array([k == 0]))
            obs, _, term, trunc, info = env.step(action + extra)
            if term or trunc:
                break
        if flag:
            assert trunc and not term and info["truncation_reason"] == "overheated"
            assert info["winding_temp_c"].max() > motor.T_WINDING_MAX
        else:
            assert not (trunc or term) and info["winding_temp_c"].max() > motor.T_WINDING_MAX


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"ambient_temp_c": 200.0}, "ambient_temp_c"),
        ({"truncate_on_overheat": "yes"}, "truncate_on_overheat"),
    ],
)
def test_bad_thermal_kwargs_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BipedSlopeEnv(**kwargs)


@pytest.mark.parametrize("dt", [0.001, 0.01, 1.0])
def test_closed_form_discretisation_matches_a_50_digit_reference(dt):
    # The constants are computed on floats (no BLAS/LAPACK, whose kernels differ by CPU); against mpmath's
    # expm at 50 digits they are within 1e-15 (A_d) and 1e-11 (B_d, whose housing entry is O(dt^2)).
    import mpmath as mp

    from biped_slope_env.model.motor import ThermalParameters, discretize_2x2

    mp.mp.dps = 50
    a, b = ThermalParameters().system()
    ad_ref = mp.expm(mp.matrix(a.tolist()) * dt)
    bd_ref = mp.inverse(mp.matrix(a.tolist())) * (ad_ref - mp.eye(2)) * mp.matrix(b.tolist())
    ad, bd = discretize_2x2(a, b, dt)
    ad_ref = np.array([float(ad_ref[i, j]) for i in range(2) for j in range(2)])
    bd_ref = np.array([float(bd_ref[0]), float(bd_ref[1])])
    assert np.allclose(ad, ad_ref, rtol=1e-15, atol=0)
    assert np.allclose(bd, bd_ref, rtol=1e-11, atol=0)


def test_discretisation_refuses_a_system_without_real_distinct_eigenvalues():
    from biped_slope_env.model.motor import discretize_2x2

    with pytest.raises(ValueError, match="real, distinct, non-zero eigenvalues"):
        discretize_2x2(np.array([[0.0, 1.0], [-1.0, 0.0]]), np.array([1.0, 0.0]), 0.01)
