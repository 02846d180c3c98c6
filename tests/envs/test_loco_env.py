"""BipedSlopeLoco-v0: spaces, finite values, the gait clock, the servo law, a zero action holding the
standing pose, every reward term in info and adding up, seeding, the vector engine, and the shipped
config's interface being the env's defaults."""

from __future__ import annotations

import inspect
import json
import math
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.vec_env import DummyVecEnv

import biped_slope_env  # noqa: F401
from biped_slope_env.control.servo import ServoGains, pd_command
from biped_slope_env.envs import BipedSlopeLocoEnv
from biped_slope_env.envs.reward import reward_terms
from biped_slope_env.envs.world import LocoWorld
from biped_slope_env.model import constants as C
from biped_slope_env.vector.engine import ThreadedVecEnv
from biped_slope_env.wrappers.curriculum import CommandCurriculum

ID = "BipedSlopeLoco-v0"
CONFIG = Path(__file__).resolve().parents[2] / "configs" / "ppo_loco.yaml"
TERMS = [t.key for t in reward_terms(BipedSlopeLocoEnv)]


def _finite(x) -> bool:
    """Every number in x (through dicts, lists, arrays) finite; strings, None and bools pass."""
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    if isinstance(x, list | tuple):
        return all(map(_finite, x))
    if isinstance(x, np.ndarray):
        return x.dtype == object and all(map(_finite, x.ravel())) or bool(np.isfinite(x).all())
    if isinstance(x, bool | np.bool_) or x is None or isinstance(x, str):
        return True
    return math.isfinite(float(x))


def test_spaces_and_observation_groups():
    env = gym.make(ID)
    assert env.action_space.shape == (C.N_ACTUATORS,)
    groups = env.unwrapped.observation_groups()
    assert list(groups) == [
        "sensors",
        "slope",
        "randomization",
        "clock",
        "previous_action",
        "command",
        "temperature",
    ]
    at = 0
    for lo, hi in groups.values():  # contiguous, in order, covering the observation
        assert lo == at and hi > lo
        at = hi
    assert at == env.observation_space.shape[0]
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    plain = gym.make(ID, observe_slope=False, observe_randomization=False, observe_temperature=False)
    assert plain.observation_space.shape == (C.OBS_SENSOR_DIM + 2 + C.N_ACTUATORS + 1,)


def test_gymnasium_env_checker():
    check_env(gym.make(ID).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("pd_rate", ["physics", "control"])
def test_every_value_finite_under_random_actions_and_randomisation(pd_rate):
    env = gym.make(ID, pd_rate=pd_rate, randomization="default", max_episode_steps=150)
    rng = np.random.default_rng(0)
    for seed in range(2):
        obs, info = env.reset(seed=seed)
        assert _finite(obs) and _finite(info)
        done = False
        while not done:
            obs, r, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
            assert _finite(obs) and _finite(r) and _finite(info), info
            assert env.observation_space.contains(obs)
            done = term or trunc


def test_clock_frequency_follows_the_command_and_is_observed():
    env = gym.make(ID, clock_hz=1.0, clock_hz_per_mps=5.0, command_ramp_s=0.0)
    lo, hi = env.unwrapped.observation_groups()["clock"]
    for v in (0.0, 0.1, 0.2):
        obs, info = env.reset(seed=0, options={"command_speed_mps": v})
        f = 1.0 + 5.0 * v
        assert info["clock_hz"] == pytest.approx(f) and info["command_speed_mps"] == v
        assert obs[lo:hi] == pytest.approx([0.0, 1.0])
        c = env.unwrapped.observation_groups()["command"][0]
        assert obs[c] == v
        for k in range(1, 40):
            obs, _, _, _, info = env.step(np.zeros(6))
            phase = (k * f * env.unwrapped.dt) % 1.0
            assert env.unwrapped.clock_phase == pytest.approx(phase, abs=1e-9)
            assert info["clock_phase"] == pytest.approx(((k - 1) * f * env.unwrapped.dt) % 1.0, abs=1e-9)
            assert obs[lo:hi] == pytest.approx([math.sin(2 * math.pi * phase), math.cos(2 * math.pi * phase)])


def test_tracked_speed_ramps_up_to_the_command():
    env = gym.make(ID, command_ramp_s=0.5)
    c = env.unwrapped.observation_groups()["command"][0]
    obs, _ = env.reset(seed=0, options={"command_speed_mps": 0.1})
    dt = env.unwrapped.dt
    assert obs[c] == pytest.approx(0.1 * dt / 0.5)
    for n in range(1, 80):
        obs, _, _, _, info = env.step(np.zeros(6))
        assert info["target_speed_mps"] == pytest.approx(0.1 * min(1.0, n * dt / 0.5))
        assert info["command_speed_mps"] == 0.1
        assert obs[c] == pytest.approx(0.1 * min(1.0, (n + 1) * dt / 0.5))
        err = info["speed_mps"] - info["target_speed_mps"]
        s = max(0.4 * 0.1, 0.02)
        assert info["reward_tracking"] == pytest.approx(math.exp(-err * err / s**2))


@pytest.mark.parametrize("slope_deg", [12.0, 3.0, -12.0])
def test_climb_power_caps_the_tracked_speed_on_a_climb(slope_deg):
    env = gym.make(ID, climb_power_w=1.5, command_ramp_s=0.0)
    c = env.unwrapped.observation_groups()["command"][0]
    env.reset(seed=0, options={"command_speed_mps": 0.3, "slope_deg": slope_deg})
    weight = 4.12 * 9.81  # the paper's mass (model.params) and gravity
    cap = 1.5 / (weight * math.sin(math.radians(slope_deg))) if slope_deg > 0 else math.inf
    assert (cap < 0.3) == (slope_deg == 12.0)  # 0.153 m/s on +12 deg; 0.73 on +3: no cap
    for _ in range(5):
        obs, _, _, _, info = env.step(np.zeros(6))
        assert info["target_speed_mps"] == pytest.approx(min(0.3, cap), rel=1e-3)
        assert obs[c] == 0.3  # the observed command is not capped
        err = info["speed_mps"] - info["target_speed_mps"]
        assert info["reward_tracking"] == pytest.approx(math.exp(-err * err / (0.4 * 0.3) ** 2))


@pytest.mark.parametrize("slope_deg", [12.0, 3.0, -12.0])
def test_capped_tracking_width_is_the_capped_commands(slope_deg):
    env = gym.make(ID, climb_power_w=1.5, command_ramp_s=0.0, tracking_sigma_capped=True)
    env.reset(seed=0, options={"command_speed_mps": 0.3, "slope_deg": slope_deg})
    cap = 1.5 / (4.12 * 9.81 * math.sin(math.radians(slope_deg))) if slope_deg > 0 else math.inf
    width = 0.4 * min(0.3, cap)  # 0.061 m/s on +12 deg, 0.12 elsewhere
    for _ in range(5):
        _, _, _, _, info = env.step(np.zeros(6))
        err = info["speed_mps"] - info["target_speed_mps"]
        assert info["reward_tracking"] == pytest.approx(math.exp(-err * err / width**2), rel=1e-3)
    with pytest.raises(ValueError, match="tracking_sigma_capped"):
        gym.make(ID, tracking_sigma_capped="yes")


@pytest.mark.parametrize("slope_deg", [12.0, 3.0, -12.0])
def test_command_governor_caps_the_observed_command_and_the_clock_on_a_climb(slope_deg):
    env = gym.make(ID, command_governor_w=1.5, command_ramp_s=0.0, clock_hz=1.0, clock_hz_per_mps=5.0)
    c = env.unwrapped.observation_groups()["command"][0]
    obs, info = env.reset(seed=0, options={"command_speed_mps": 0.3, "slope_deg": slope_deg})
    cap = 1.5 / (4.12 * 9.81 * math.sin(math.radians(slope_deg))) if slope_deg > 0 else math.inf
    governed = min(0.3, cap)  # 0.153 m/s on +12 deg; 0.3 on +3 and -12
    assert obs[c] == pytest.approx(governed, rel=1e-3)
    assert info["clock_hz"] == pytest.approx(1.0 + 5.0 * governed, rel=1e-3)
    for _ in range(5):
        obs, _, _, _, info = env.step(np.zeros(6))
        assert obs[c] == pytest.approx(governed, rel=1e-3)
        assert info["target_speed_mps"] == pytest.approx(governed, rel=1e-3)
        assert info["clock_hz"] == pytest.approx(1.0 + 5.0 * governed, rel=1e-3)
        assert info["command_speed_mps"] == 0.3  # the command asked for
    with pytest.raises(ValueError, match="command_governor_w"):
        gym.make(ID, command_governor_w=-1.0)


@pytest.mark.parametrize("slope_deg", [-12.0, -3.0, 12.0])
def test_descent_governor_caps_the_command_on_a_descent(slope_deg):
    # The same law on the gradient -s: 1.5 W / (m g sin 12 deg) = 0.153 m/s on -12 deg, 0.3 on -3 and +12.
    env = gym.make(ID, descent_governor_w=1.5, command_ramp_s=0.0, clock_hz=1.0, clock_hz_per_mps=5.0)
    c = env.unwrapped.observation_groups()["command"][0]
    obs, info = env.reset(seed=0, options={"command_speed_mps": 0.3, "slope_deg": slope_deg})
    cap = 1.5 / (4.12 * 9.81 * math.sin(math.radians(-slope_deg))) if slope_deg < 0 else math.inf
    governed = min(0.3, cap)
    assert obs[c] == pytest.approx(governed, rel=1e-3)
    obs, _, _, _, info = env.step(np.zeros(6))
    assert obs[c] == pytest.approx(governed, rel=1e-3)
    assert info["target_speed_mps"] == pytest.approx(governed, rel=1e-3)
    assert info["clock_hz"] == pytest.approx(1.0 + 5.0 * governed, rel=1e-3)
    with pytest.raises(ValueError, match="descent_governor_w"):
        gym.make(ID, descent_governor_w=-1.0)


def test_governors_lift_the_robot_alone_on_ramps():
    # On ramps the model holds the floor's boxes too (their mass is not the robot's): the governed command
    # on a ramp of +12 deg, then -12 deg, is that of the plane, the robot's 4.12 kg lifted.
    kw = {"command_governor_w": 1.5, "descent_governor_w": 1.5, "command_ramp_s": 0.0}
    env = gym.make(ID, terrain="ramps", **kw)
    c = env.unwrapped.observation_groups()["command"][0]
    cap = 1.5 / (4.12 * 9.81 * math.sin(math.radians(12.0)))
    for first in (12.0, -12.0):
        options = {"command_speed_mps": 0.3, "profile": [[5.0, first], [5.0, -first]], "cross_slope_deg": 0.0}
        obs, _ = env.reset(seed=0, options=options)
        assert obs[c] == pytest.approx(cap, rel=1e-3)


def test_command_drawn_from_its_range():
    env = gym.make(ID, command_speed_range=(0.05, 0.15))
    drawn = {env.reset(seed=s)[1]["command_speed_mps"] for s in range(10)}
    assert len(drawn) == 10 and all(0.05 <= v <= 0.15 for v in drawn)
    with pytest.raises(ValueError, match="command_speed_mps"):
        env.reset(seed=0, options={"command_speed_mps": 0.9})


def test_pd_law_closed_form():
    g = ServoGains(kp=2.0, kd=0.5)
    u = pd_command([0.1, 0.0, 1.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], g)
    assert u == pytest.approx([0.2, -0.5, 1.0])  # the last one saturates at 1
    with pytest.raises(ValueError, match="kp"):
        ServoGains(kp=0.0)
    with pytest.raises(ValueError, match="kd"):
        ServoGains(kd=-1.0)


def test_control_rate_servo_command_is_the_pd_of_the_observed_encoders():
    env = gym.make(ID, pd_rate="control", servo_kp=2.0, servo_kd=0.1, action_scale=0.2)
    obs, _ = env.reset(seed=0)
    base = env.unwrapped
    q_stand = obs[C.OBS_ENCODER_POS].copy()
    a = np.array([0.5, -0.3, 0.2, 0.0, -1.0, 0.7], dtype=np.float32)
    for _ in range(5):
        q, qd = obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL]
        expect = np.clip(2.0 * (q_stand + 0.2 * a.astype(np.float64) - q) - 0.1 * qd, -1, 1)
        obs, _, _, _, info = env.step(a)
        assert info["action"] == pytest.approx(expect, abs=1e-12)
        assert info["target"] == pytest.approx(q_stand + 0.2 * a.astype(np.float64), abs=1e-12)
        assert base.data.ctrl == pytest.approx(expect, abs=1e-12)


def test_physics_rate_servo_tracks_a_target():
    env = gym.make(ID, pd_rate="physics")
    obs, _ = env.reset(seed=0, options={"slope_deg": 0.0})
    q_stand = obs[C.OBS_ENCODER_POS].copy()
    a = np.zeros(6, dtype=np.float32)
    a[2] = 0.4  # the left ankle pitch 0.1 rad toe down (the feet on the floor close the chain: the
    # right ankle follows; the other joints hold)
    for _ in range(100):
        obs, _, term, _, info = env.step(a)
        assert not term
    target = q_stand + 0.25 * a
    assert info["target"] == pytest.approx(target)
    q = env.unwrapped.data.actuator_length
    assert abs(q[2] - target[2]) < 0.01


@pytest.mark.parametrize("pd_rate", ["physics", "control"])
@pytest.mark.parametrize("slope", [0.0, 8.0])
def test_zero_action_holds_the_start_pose(pd_rate, slope):
    env = gym.make(ID, pd_rate=pd_rate)
    obs, info = env.reset(seed=1, options={"slope_deg": slope, "cross_slope_deg": 3.0})
    q0 = obs[C.OBS_ENCODER_POS].copy()
    for _ in range(300):
        obs, _, term, trunc, info = env.step(np.zeros(6))
        assert not (term or trunc)
    assert np.abs(obs[C.OBS_ENCODER_POS] - q0).max() < 0.02
    assert abs(info["distance"]) < 0.01


def test_every_reward_term_in_info_and_the_terms_add_up():
    env = gym.make(ID, forward_reward_weight=1.0, ctrl_cost_weight=0.1)
    env.reset(seed=0)
    rng = np.random.default_rng(1)
    costs = {t.key for t in reward_terms(BipedSlopeLocoEnv) if t.cost}
    assert set(TERMS) >= {
        "reward_tracking",
        "reward_swing_load",
        "reward_action_rate",
        "reward_heading",
        "reward_overload",
        "reward_termination",
    }
    for _ in range(50):
        _, r, term, _, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        for key in TERMS:
            assert key in info
        total = sum(-info[k] if k in costs else info[k] for k in TERMS)
        assert r == pytest.approx(total, abs=1e-9)
        if term:
            break
    doc = BipedSlopeLocoEnv.__doc__
    assert all(f"`{k}`" in doc for k in TERMS)


def test_reward_terms_values():
    env = gym.make(ID, action_rate_weight=0.5, swing_load_weight=2.0, tracking_reward_weight=3.0)
    env.reset(seed=0, options={"command_speed_mps": 0.0})
    a1 = np.array([0.1, 0, 0, 0, 0, 0], dtype=np.float32)
    _, _, _, _, info = env.step(a1)
    assert info["reward_action_rate"] == pytest.approx(0.5 * 0.1**2, rel=1e-6)
    # Standing on both feet, the swing foot carries about half the load.
    assert 0.3 < info["swing_load_share"] < 0.7
    assert info["reward_swing_load"] == pytest.approx(2.0 * info["swing_load_share"])
    # At v_cmd = 0 and a still robot the tracking term is near its top.
    assert 0.9 * 3.0 < info["reward_tracking"] <= 3.0
    assert info["reward_termination"] == 0.0


def test_heading_term_is_one_minus_cos_of_the_yaw():
    env = gym.make(ID, heading_weight=2.0)
    env.reset(seed=0, options={"slope_deg": 6.0})
    base = env.unwrapped
    assert base.reward_heading(1.0) == pytest.approx(0.0, abs=1e-9)
    yaw = math.radians(30.0)
    q = base.data.qpos.copy()
    turned = np.zeros(4)
    mujoco.mju_mulQuat(turned, np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]), q[3:7])
    q[3:7] = turned
    base.set_state(q, base.data.qvel)
    assert base.reward_heading(2.0) == pytest.approx(2.0 * (1.0 - math.cos(yaw)), rel=1e-6)


def test_a_fall_pays_the_termination_penalty():
    env = gym.make(ID, max_tilt_deg=2.0, termination_penalty=7.0)
    env.reset(seed=0)
    a = np.array([0, 1, 0, 1, 0, 1], dtype=np.float32)  # sway hard: the hip structure tilts
    for _ in range(200):
        _, _, term, _, info = env.step(a)
        if term:
            break
    assert term and info["reward_termination"] == 7.0


def test_world_defaults_are_the_task_reward():
    w = gym.make(ID).unwrapped.world
    assert isinstance(w, LocoWorld)
    assert w.forward_reward_weight == 0.0 and w.tracking_reward_weight == 1.0
    assert gym.make("BipedSlope-v0").unwrapped.world.forward_reward_weight == 50.0  # others unchanged


def test_seeding_is_deterministic():
    def run(seed):
        env = gym.make(ID, randomization="default")
        obs, info = env.reset(seed=seed)
        out = [obs]
        rng = np.random.default_rng(5)
        for _ in range(60):
            obs, r, term, trunc, _ = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
            out += [obs, np.array([r])]
            if term or trunc:
                break
        return np.concatenate(out)

    a, b = run(3), run(3)
    assert np.array_equal(a, b)
    assert not np.array_equal(a[: len(run(4))], run(4)[: len(a)])


def test_bad_arguments_raise():
    for kw in (
        {"pd_rate": "fast"},
        {"action_scale": 0.0},
        {"command_speed_range": (0.2, 0.1)},
        {"clock_hz": 0.0},
        {"servo_kp": -1.0},
    ):
        with pytest.raises(ValueError):
            gym.make(ID, **kw)
    env = gym.make(ID)
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step(np.full(6, np.nan))
    with pytest.raises(ValueError, match="dimension"):
        env.step(np.zeros(5))


def test_threaded_vector_env_matches_single_envs():
    def make():
        return gym.make(ID, max_episode_steps=30, randomization="default")

    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, (70, 2, 6)).astype(np.float32)
    out = []
    for venv in (DummyVecEnv([make, make]), ThreadedVecEnv([make, make], n_threads=2)):
        venv.seed(11)
        rows = [venv.reset()]
        for a in actions:
            obs, r, done, _ = venv.step(a)
            rows += [obs, r.astype(np.float32)[:, None], done[:, None]]  # DummyVecEnv's rewards are float32
        out.append(np.concatenate(rows, axis=1))
        venv.close()
    assert np.array_equal(out[0], out[1])


def test_per_env_curriculum_drives_its_command():
    env = CommandCurriculum(gym.make(ID), command_min_mps=0.0, command_start_mps=0.1, command_max_mps=0.2)
    _, info = env.reset(seed=0)
    assert 0.0 <= info["command_speed_mps"] <= 0.1 and "curriculum_level" in info


@pytest.mark.parametrize("config", [CONFIG, CONFIG.with_name("ppo_loco_v1.yaml")], ids=lambda p: p.name)
def test_shipped_config_interface_is_the_env_default(config):
    """Every env kwarg of the config below its "interface" line is its id's default (the class's, or the
    registration's kwargs), so a model trained on it runs in a plain gym.make(env_id)."""
    text = config.read_text()
    cfg = yaml.safe_load(text)
    env_id = cfg["env_id"]
    interface = text.split("# interface")[1].split("max_episode_steps")[0]
    keys = [line.split(":")[0].strip() for line in interface.splitlines()[1:] if ":" in line]
    assert keys, "no interface keys found"
    params = inspect.signature(BipedSlopeLocoEnv.__init__).parameters
    defaults = {k: p.default for k, p in params.items()} | gym.spec(env_id).kwargs
    for k in keys:
        value = cfg["env_kwargs"][k]
        assert (tuple(value) if isinstance(value, list) else value) == tuple_or(defaults[k]), k
    trained = gym.make(env_id, **cfg["env_kwargs"])
    plain = gym.make(env_id)
    assert trained.observation_space == plain.observation_space
    assert trained.action_space == plain.action_space


def tuple_or(value):
    return tuple(value) if isinstance(value, list) else value


def test_v2_is_v0_with_the_governed_command_as_its_defaults_step_for_step():
    # models/dynamic was trained on v0 with these kwargs (configs/ppo_loco_governor25.yaml) and is
    # recorded as v2: the two must be one env, bit for bit, on a climb where the governor acts.
    kw = {"command_speed_range": (0.0, 0.25), "climb_power_w": 1.5, "command_governor_w": 1.5}
    assert gym.spec("BipedSlopeLoco-v2").kwargs == kw
    meta = json.loads((CONFIG.parents[1] / "models" / "dynamic" / "meta.json").read_text())
    assert meta["env_id"] == "BipedSlopeLoco-v2"
    assert {k: tuple_or(meta["env_kwargs"][k]) for k in kw} == kw
    v2 = gym.make("BipedSlopeLoco-v2", slope_range_deg=(12.0, 12.0))
    v0 = gym.make(ID, slope_range_deg=(12.0, 12.0), **kw)
    opts = {"command_speed_mps": 0.25}
    o2, i2 = v2.reset(seed=3, options=opts)
    o0, i0 = v0.reset(seed=3, options=opts)
    assert o2.tobytes() == o0.tobytes()
    rng = np.random.default_rng(3)
    command = slice(*v2.unwrapped.observation_groups()["command"])
    observed = []
    for _ in range(150):
        a = rng.uniform(-0.2, 0.2, 6).astype(np.float32)
        (o2, r2, t2, _, i2), (o0, r0, t0, _, i0) = v2.step(a), v0.step(a)
        assert o2.tobytes() == o0.tobytes() and r2 == r0 and t2 == t0
        assert i2["target_speed_mps"] == i0["target_speed_mps"]
        observed.append(float(o2[command][0]))
        if t2:
            break
    # Not vacuous: after the 1-s ramp, 1.5 W on 12 deg governs the observed 0.25 m/s to about 0.18 m/s
    # (v0 without the governor observes 0.25).
    assert len(observed) > 110 and 0.15 < max(observed) < 0.2


def test_v1_observes_the_last_action_and_a_history_of_encoders_and_actions():
    env = gym.make("BipedSlopeLoco-v1")
    u = env.unwrapped
    assert (u.previous_action_delay, u.history_steps) == (1, 3)
    groups = u.observation_groups()
    assert list(groups)[-1] == "history" and groups["history"][1] - groups["history"][0] == 3 * 18
    v0 = gym.make(ID)
    assert env.observation_space.shape[0] == v0.observation_space.shape[0] + 54
    prev, hist = slice(*groups["previous_action"]), slice(*groups["history"])
    enc = np.r_[C.OBS_ENCODER_POS, C.OBS_ENCODER_VEL]
    o0, _ = env.reset(seed=0)
    frame0 = np.concatenate([o0[enc], np.zeros(6)])
    assert np.array_equal(o0[hist], np.tile(frame0, 3))  # at reset: every frame is the reset's
    rng = np.random.default_rng(0)
    acts, obs = [], [o0]
    for _ in range(5):
        a = rng.uniform(-1, 1, 6).astype(np.float32)
        o, *_ = env.step(a)
        acts.append(a.astype(np.float64))
        obs.append(o)
        assert np.array_equal(o[prev], acts[-1])  # the last action
    o = obs[-1]  # o_5, after a_0 ... a_4
    frames = o[hist].reshape(3, 18)
    for j in range(1, 4):  # frame j: o_{5-j}'s encoders and the action a_{5-j-1} before it
        assert np.array_equal(frames[j - 1], np.concatenate([obs[5 - j][enc], acts[5 - j - 1]])), j
    assert env.observation_space.contains(o)
    # v0 keeps the action before the last (its shipped models were trained on it)
    v0.reset(seed=0)
    v0.step(acts[0].astype(np.float32))
    o, *_ = v0.step(acts[1].astype(np.float32))
    assert np.array_equal(o[slice(*v0.unwrapped.observation_groups()["previous_action"])], acts[0])


@pytest.mark.parametrize(
    "kw", [{"history_steps": -1}, {"history_steps": 11}, {"history_steps": 2.0}, {"previous_action_delay": 3}]
)
def test_bad_history_arguments_raise(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        gym.make(ID, **kw)


def test_current_limit_term_counts_the_drives_at_their_peak():
    env = gym.make(ID, current_limit_weight=1.0)
    env.reset(seed=0)
    u = env.unwrapped
    rng = np.random.default_rng(0)
    seen = set()
    for _ in range(100):
        _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        force, limit = u.data.actuator_force, u.model.actuator_forcerange[:, 1]
        n = int(np.sum(np.abs(force) >= limit * (1 - 1e-9)))
        assert info["reward_current_limit"] == pytest.approx(n / 6)
        seen.add(n)
        if term or trunc:
            break
    assert len(seen) > 1  # full-range random actions reach the limit on some steps, not on others
    assert gym.make(ID).unwrapped.world.current_limit_weight == 0.0  # off by default


def test_imitation_term_scores_the_axis_angles_against_the_reference_on_the_clock():
    from biped_slope_env.envs.biped_slope_loco_v0 import load_reference

    env = gym.make(ID, imitation_weight=0.5, imitation_sigma_rad=0.4, command_speed_range=(0.2, 0.2))
    env.reset(seed=0)
    u = env.unwrapped
    q_stand, ref = u.data.actuator_length.copy(), load_reference()
    values = []
    for _ in range(60):
        _, _, term, trunc, info = env.step(np.zeros(6, np.float32))
        phase = info["clock_phase"] + info["clock_hz"] * u.dt  # the clock at the end of the step
        e = u.data.actuator_length - q_stand - ref.offsets(phase)
        assert info["reward_imitation"] == pytest.approx(0.5 * np.exp(-np.sum(e**2) / 0.4**2))
        values.append(info["reward_imitation"])
        assert not (term or trunc)
    assert max(values) > 2 * min(values)  # standing still matches the stride at some phases only
    assert gym.make(ID).unwrapped.world.imitation_weight == 0.0  # off by default


def test_v0_and_v1_are_made_without_a_warning_to_upgrade():
    """v0, v1 and v2 are variants (a history in v1's observation, the governed command in v2's defaults),
    not successors: Gymnasium's "out of date" warning is silenced for v0 and v1 (every warning shown,
    -W default)."""
    code = (
        "import gymnasium as gym, biped_slope_env; "
        "gym.make('BipedSlopeLoco-v0'); gym.make('BipedSlopeLoco-v1')"
    )
    out = subprocess.run(
        [sys.executable, "-W", "default", "-c", code], capture_output=True, text=True, check=True
    )
    assert "out of date" not in out.stderr, out.stderr
