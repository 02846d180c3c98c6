"""The env's components on their own: the loco task's command and clock (envs.command), the observation
history (envs.observation.History), the step checks (envs.falls), the info (envs.info) and the windings'
heat (envs.heat)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import biped_slope_env  # noqa: F401
from biped_slope_env.envs.command import SpeedCommand, power_capped
from biped_slope_env.envs.falls import StepChecks
from biped_slope_env.envs.heat import Windings
from biped_slope_env.envs.info import step_info
from biped_slope_env.envs.observation import History
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor

WEIGHT = 4.12 * 9.81  # [N]


def command(**kw) -> SpeedCommand:
    args = {
        "command_speed_range": (0.0, 0.25),
        "clock_hz": 1.25,
        "clock_hz_per_mps": 5.0,
        "tracking_sigma_rel": 0.4,
        "tracking_sigma_floor_mps": 0.02,
        "tracking_sigma_capped": False,
        "command_governor_w": 1.5,
        "tracking_tau_s": 0.1,
        "command_ramp_s": 1.0,
    }
    c = SpeedCommand(**{**args, **kw})
    c.bind(0.01, WEIGHT)
    return c


def test_power_cap_acts_on_climbs_only():
    s = math.radians(10.0)
    cap = 1.5 / (WEIGHT * math.sin(s))  # P / (m g sin s): 0.21 m/s on +10 deg
    assert power_capped(0.25, 1.5, WEIGHT, s) == pytest.approx(cap)
    assert power_capped(0.1, 1.5, WEIGHT, s) == 0.1  # below the cap: unchanged
    assert power_capped(0.25, 1.5, WEIGHT, -s) == 0.25  # downhill: no cap
    assert power_capped(0.25, 0.0, WEIGHT, s) == 0.25  # 0 W: off


def test_command_ramps_up_governs_and_clocks():
    c = command()
    up = math.radians(15.0)
    c.start(0.25, up)
    governed = 1.5 / (WEIGHT * math.sin(up))
    assert c.freq == pytest.approx(1.25 + 5.0 * governed)  # the clock of the governed command
    assert c.observed(0.0, 0.01) == pytest.approx(0.25 * 0.01)  # step 1 of a 1-s ramp, on the flat
    for _ in range(200):
        c.advance(0.2, up, 0.01, 0.0)
    assert c.v_target == pytest.approx(governed)  # ramped up to the command, then governed
    assert c.speed == pytest.approx(0.2, rel=1e-6)  # the low-pass settled on the measured speed
    c.phase = 0.99
    c.tick(0.01)
    assert 0.0 <= c.phase < 1.0  # the phase wraps
    info = c.info()
    assert info["command_speed_mps"] == 0.25 and all(math.isfinite(v) for v in info.values())


def test_tracking_pays_one_on_target():
    c = command(command_ramp_s=0.0)
    c.start(0.1, 0.0)
    c.advance(0.1, 0.0, 0.01, 0.0)
    assert c.v_target == 0.1
    c.speed = c.v_target
    assert c.tracking(2.0, 0.0, 0.0) == 2.0
    c.speed = c.v_target + 0.04  # one width off (0.4 x 0.1 m/s): exp(-1)
    assert c.tracking(2.0, 0.0, 0.0) == pytest.approx(2.0 * math.exp(-1.0))


@pytest.mark.parametrize(
    "kw, match",
    [
        ({"command_speed_range": (0.3, 0.1)}, "command_speed_range"),
        ({"clock_hz": 0.0}, "clock_hz"),
        ({"clock_hz_per_mps": 50.0}, "clock at the top command"),
        ({"tracking_tau_s": 0.0}, "tracking_tau_s"),
        ({"command_governor_w": -1.0}, "command_governor_w"),
    ],
)
def test_command_settings_are_checked(kw, match):
    with pytest.raises(ValueError, match=match):
        command(**kw)


def test_history_shifts_frames():
    h = History(2)
    obs = np.arange(C.OBS_SENSOR_DIM, dtype=float)
    h.push(obs, [0.0] * 6, reset=True)
    assert len(h.frames) == 2 and all(np.array_equal(f, h.current) for f in h.frames)
    first = h.current
    h.push(obs + 1.0, [1.0] * 6)
    assert np.array_equal(h.frames[0], first)  # the frame replaced is the history's newest
    assert h.current[-1] == 1.0
    empty = History(0)
    empty.push(obs, [0.0] * 6, reset=True)
    assert empty.frames == []


def test_step_checks_and_info_of_a_fall():
    env = gym.make("BipedSlope-v0").unwrapped
    env.reset(seed=0)
    checks = StepChecks(40.0, 0.15)
    v = env.views
    distance, term, trunc = checks(v, v.sensordata.tolist(), v.xpos.tolist(), env.floor, env.row_episode[0])
    assert (term, trunc) == (None, None) and abs(distance) < 1e-3  # standing where it reset
    tight = StepChecks(40.0, 1.0)  # a hip 1 m above the floor: the robot is "too low"
    assert tight(v, v.sensordata.tolist(), v.xpos.tolist(), env.floor, env.row_episode[0])[1] == "height"
    with pytest.raises(ValueError, match="max_tilt_deg"):
        StepChecks(0.0, 0.15)
    info = step_info(env.floor, env.perturbations, 0.0, [math.nan, math.nan], [25.0] * 6, reset=True)
    assert info["cop_valid"] is False and info["cop"].tolist() == [0.0, 0.0]  # unloaded cells: finite
    assert info["randomization"] is None and info["slope_deg"] == env.floor.slope_deg


def test_windings_heat_by_the_drive_current_and_flag_the_maximum():
    drive, params = motor.Drive(), motor.ThermalParameters(ambient=30.0)
    heat = Windings(drive, C.N_ACTUATORS, 0.01, params)
    ref = motor.WindingThermalModel(C.N_ACTUATORS, 0.01, params)
    forces = [4.0, -2.0, 1.0, 0.5, -1.2, 0.0]  # [N m] at the joints
    for _ in range(100):
        got = heat.step(forces)
        want = ref.step([f * a for f, a in zip(forces, drive.amps_per_torque.tolist(), strict=True)])
    assert got == want and got[0] > got[5] == pytest.approx(30.0, abs=1e-9)  # no current, no heat
    assert not heat.overheated(got) and heat.overheated([params.t_max + 0.1] + got[1:])
    heat.reset()
    assert heat.thermal.winding == [30.0] * C.N_ACTUATORS


def test_clock_modulation_sets_the_clock_rate_from_a_seventh_action():
    base = gym.make("BipedSlopeLoco-v0")
    env = gym.make("BipedSlopeLoco-v0", clock_modulation=0.5)
    assert env.action_space.shape == (7,) and base.action_space.shape == (6,)
    check_env(env.unwrapped, skip_render_check=True)
    ob, _ = base.reset(seed=3)
    om, _ = env.reset(seed=3)
    assert np.array_equal(ob, om)
    rng = np.random.default_rng(0)
    for _ in range(30):  # the 7th entry at 0: the default env's steps, bit for bit
        a = rng.uniform(-1, 1, 6).astype(np.float32)
        ob, rb, *_ = base.step(a)
        om, rm, *_ = env.step(np.append(a, 0.0).astype(np.float32))
        assert np.array_equal(ob, om) and rb == rm
    u = env.unwrapped
    f, p0 = u.speed_command.freq, u.clock_phase
    _, _, _, _, info = env.step(np.append(np.zeros(6), 1.0).astype(np.float32))
    assert (u.clock_phase - p0) % 1.0 == pytest.approx(1.5 * f * u.dt)  # 1 + 0.5 x 1
    assert info["clock_hz"] == pytest.approx(1.5 * f)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(6, np.float32))
    with pytest.raises(ValueError, match="clock_modulation"):
        gym.make("BipedSlopeLoco-v0", clock_modulation=0.95)


def test_a_saved_actor_widens_to_appended_actions():
    import torch

    from biped_slope_env.training.ppo import widened_actor

    saved = {
        "action_net.weight": torch.ones(6, 4),
        "action_net.bias": torch.ones(6),
        "log_std": -3 * torch.ones(6),
    }
    new = {"action_net.weight": torch.full((7, 4), 5.0), "action_net.bias": torch.full((7,), 5.0)}
    new["log_std"] = -torch.ones(7)
    out = widened_actor(saved, new)
    assert out["action_net.weight"][:6].eq(1).all() and out["action_net.weight"][6].eq(0).all()
    assert out["action_net.bias"].tolist() == [1.0] * 6 + [0.0]
    assert out["log_std"].tolist() == [-3.0] * 6 + [-1.0]  # the new entry: the new policy's initial one
    narrower = {k: v[:5] for k, v in saved.items()}
    assert widened_actor(saved, narrower) is saved  # fewer actions: left for load_state_dict to refuse
