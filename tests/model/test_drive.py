"""The drives' torque-speed envelope (model/motor.py, sim/drive.py): the closed form, the simulator's
torque against it, the no-load speeds, the current drive, and bad arguments."""

import math

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env import BipedSlopeEnv
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.sim import drive as drive_sim

HIP, AP, AR = 0, 2, 3  # action indices of a hip motor, an ankle pitch, an ankle roll


def test_closed_form_of_the_voltage_drive():
    d = motor.Drive()
    g, b, t = d.stall_torque, d.back_emf_damping, d.torque_limits
    # G = eta N k_t V / R and b = eta N^2 (k_t^2 / R + k_t I_0 / w_0), by hand for the hip.
    assert g[HIP] == pytest.approx(0.70 * 111 * 23.5e-3 * 24 / 2.32)
    assert b[HIP] == pytest.approx(
        0.70 * 111**2 * (23.5e-3**2 / 2.32 + 23.5e-3 * 0.0319 / (9660 * math.pi / 30))
    )
    np.testing.assert_allclose(d.action_scale, g)
    # At standstill a command below tau_peak / G gives G u; above it the current limit.
    u = 0.5 * t / g
    np.testing.assert_allclose(d.torque(u, np.zeros(6)), 0.5 * t)
    np.testing.assert_allclose(d.torque(np.ones(6), np.zeros(6)), t)
    # Full command keeps the peak torque up to (G - tau_peak) / b, then the back-EMF line to G / b.
    w_knee = (g - t) / b
    np.testing.assert_allclose(d.torque(np.ones(6), 0.99 * w_knee), t)
    np.testing.assert_allclose(d.torque(np.ones(6), d.no_load_speed()), 0.0, atol=1e-12)
    assert w_knee[HIP] == pytest.approx(7.0, abs=0.05)
    # No load: V_s / (N k_t), less 0.3 % for the no-load friction (viscous here).
    assert d.no_load_speed()[HIP] == pytest.approx(24 / (111 * 23.5e-3), rel=0.005)
    # A zero command brakes: the winding is shorted through the driver.
    assert d.torque(np.zeros(6), np.full(6, 1.0))[HIP] == pytest.approx(-b[HIP])


def test_closed_form_of_the_current_drive():
    d = motor.Drive("current")
    t, g, b = d.torque_limits, d.stall_torque, d.back_emf_damping
    np.testing.assert_allclose(d.action_scale, t)
    np.testing.assert_allclose(d.damping, 0.0)
    np.testing.assert_allclose(d.torque(np.full(6, 0.3), np.full(6, 2.0)), 0.3 * t)  # no damping in the loop
    # The supply runs out of voltage: at speed w the torque is at most G - b w.
    w = 0.5 * (g / b + (g - t) / b)  # between the knee and the no-load speed
    np.testing.assert_allclose(d.torque(np.ones(6), w), g - b * w)
    lo, hi = d.command_limits(w.tolist())
    np.testing.assert_allclose(np.array(hi) * t, g - b * w)
    assert all(x == -1.0 for x in lo)
    np.testing.assert_allclose(d.friction[HIP], 0.70 * 111 * 23.5e-3 * 0.0319)


@pytest.mark.parametrize("mode", ["voltage", "current"])
def test_simulated_torque_is_the_envelope(mode):
    """On the no-load rig, the actuator force MuJoCo applies is Drive.torque of the command and the
    speed, for commands inside and past the current limit and at speed."""
    d = motor.Drive(mode)
    model, data = drive_sim.no_load_rig(d)
    for u in (0.05, -0.1, 0.6, 1.0):
        mujoco.mj_resetData(model, data)
        data.ctrl[:] = u
        for _ in range(40):
            drive_sim.step(model, data, d, 5)
            mujoco.mj_forward(model, data)  # the force at this state (mj_step's is of the state before)
            if mode == "voltage":
                want = d.torque(data.ctrl, data.actuator_velocity)
            else:  # the current loop at this command (the supply's limit acts inside step(): below)
                want = np.clip(data.ctrl, -1, 1) * d.torque_limits
            # The MJCF's numbers carry 8 digits of the derivation's.
            np.testing.assert_allclose(data.actuator_force, want, rtol=1e-6, atol=1e-6)


def test_no_load_top_speeds():
    """Full command, no load: each drive runs up to G / b = V_s / (N k_t) (both drives: the supply's
    back-EMF limit); the hip reaches 9.2 rad/s (1.5 rad/s when the back-EMF acted on top of a torque
    capped at the peak)."""
    for mode in ("voltage", "current"):
        d = motor.Drive(mode)
        for i in (HIP, AP, AR):
            w = drive_sim.top_speed(d, i, seconds=2.0)
            # The current drive's idle ankles have no damping: the free feet trade some momentum with
            # the legs, and the speed overshoots a little before the supply's limit brings it back.
            assert w == pytest.approx(d.no_load_speed()[i], rel=0.02 if mode == "voltage" else 0.05), (
                mode,
                i,
            )
    assert drive_sim.top_speed(motor.Drive(), HIP) >= 4.5


def test_supply_voltage_scales_the_stall_torque_and_the_top_speed():
    env = BipedSlopeEnv(supply_voltage=12.0)
    np.testing.assert_allclose(env.model.actuator_gainprm[:, 0], 0.5 * motor.Drive().stall_torque)
    np.testing.assert_allclose(env.drive.no_load_speed(), 0.5 * motor.Drive().no_load_speed())
    assert drive_sim.top_speed(env.drive, HIP, seconds=2.0) == pytest.approx(12 / (111 * 23.5e-3), rel=0.02)
    env.close()


def test_env_drive_arguments_and_errors():
    env = gym.make("BipedSlope-v0", drive="current")
    base = env.unwrapped
    assert base.drive.mode == "current" and (base.model.actuator_biasprm[:, 2] == 0).all()
    hip_tendon = base.model.actuator_trnid[0, 0]
    assert base.model.tendon_frictionloss[hip_tendon] == pytest.approx(motor.HIP.friction)
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(np.zeros(6))
    assert env.observation_space.contains(obs)
    env.close()
    for kwargs, match in (
        ({"drive": "pwm"}, "drive must be one of"),
        ({"supply_voltage": 3.0}, "supply_voltage must lie in"),
        ({"supply_voltage": 100.0}, "supply_voltage must lie in"),
        ({"supply_voltage": "24"}, "supply_voltage must be a number"),
        ({"supply_voltage": math.nan}, "supply_voltage must lie in"),
    ):
        with pytest.raises(ValueError, match=match):
            BipedSlopeEnv(**kwargs)


def test_the_drive_pickles_with_the_env():
    import pickle

    env = BipedSlopeEnv(drive="current", supply_voltage=18.0)
    clone = pickle.loads(pickle.dumps(env))
    assert (clone.drive.mode, clone.drive.supply_voltage) == ("current", 18.0)
    np.testing.assert_array_equal(clone.model.actuator_gainprm[:, 0], env.model.actuator_gainprm[:, 0])
    env.close()
    clone.close()


def test_controllers_map_torque_onto_the_drive_without_back_emf_compensation():
    """The analytic controllers divide their torque by the drive's action_scale: on the current drive
    the same torque is a larger action (G > tau_peak), and the gait's damping feedforward is the drive's."""
    from biped_slope_env.policies import CoPWalkingPolicy, HoldPolicy

    v, c = BipedSlopeEnv(), BipedSlopeEnv(drive="current")
    for env in (v, c):
        env.reset(seed=0, options={"slope_deg": 0.0})
    pv, pc = CoPWalkingPolicy(v), CoPWalkingPolicy(c)
    assert pv.gains.b_hip == pytest.approx(motor.HIP.damping) and pc.gains.b_hip == 0.0
    hv, hc = HoldPolicy(v), HoldPolicy(c)
    obs = v._get_obs()
    obs_off = obs.copy()
    obs_off[C.OBS_ENCODER_POS] += 0.01
    hv.predict(obs, episode_start=[True])
    hc.predict(obs, episode_start=[True])
    av, ac = hv.predict(obs_off)[0], hc.predict(obs_off)[0]
    np.testing.assert_allclose(av * v.drive.action_scale, ac * c.drive.action_scale, rtol=1e-6)
    v.close()
    c.close()


def test_thermal_current_is_the_drives():
    """The env's winding current is the actuator force over N eta k_t: at the current limit, i_peak."""
    env = BipedSlopeEnv(truncate_on_overheat=False)
    env.reset(seed=0, options={"slope_deg": 0.0})
    model = motor.WindingThermalModel(6, env.dt)
    for _ in range(20):
        env.step(np.ones(6))
        want = model.step((env.data.actuator_force * env.drive.amps_per_torque).tolist())
    np.testing.assert_allclose(env.thermal.winding, want, rtol=1e-12)
    i_peak = motor.PEAK_FACTOR * motor.T_CONTINUOUS / motor.K_T
    at_limit = np.abs(env.data.actuator_force) >= env.drive.torque_limits * (1 - 1e-9)
    np.testing.assert_allclose(np.abs(env.data.actuator_force * env.drive.amps_per_torque)[at_limit], i_peak)
    env.close()
