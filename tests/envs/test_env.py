"""Env layer: checkers, slopes, determinism, rewards, terminations, bad input, rendering."""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env import BipedSlopeEnv
from biped_slope_env.model import constants as C


@pytest.fixture
def env():
    e = gym.make("BipedSlope-v0")
    yield e
    e.close()


def test_registered_ids():
    for env_id in ("BipedSlope-v0", "biped_slope_env:BipedSlope-v0"):
        e = gym.make(env_id)
        assert e.spec.max_episode_steps == biped_slope_env.EPISODE_STEPS
        assert e.observation_space.shape == (C.OBS_SENSOR_DIM,)
        assert e.action_space.shape == (6,)
        e.close()


def test_gymnasium_check_env_no_warnings():
    from gymnasium.utils.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(BipedSlopeEnv(), skip_render_check=True)


def test_sb3_check_env_no_warnings():
    from stable_baselines3.common.env_checker import check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(BipedSlopeEnv(), warn=True)


def test_slope_changes_between_episodes_of_one_instance(env):
    seen, normals = [], []
    base = env.unwrapped
    for ep in range(5):
        _, info = env.reset(seed=ep)
        seen.append(info["slope_deg"])
        # The floor really tilts: its normal (geom_xmat z column) follows the sampled slope.
        env.step(np.zeros(6))
        z = base.data.geom_xmat[base.index.floor].reshape(3, 3)[:, 2]
        normals.append(z.copy())
        assert math.degrees(math.atan2(-z[0], z[2])) == pytest.approx(info["slope_deg"], abs=1e-6)
        assert -5 <= info["slope_deg"] <= 5
    assert len(set(np.round(seen, 6))) == 5
    assert np.ptp(np.array(normals)[:, 0]) > 1e-3


def test_reset_options_and_feet_flat(env):
    base = env.unwrapped
    _, info = env.reset(seed=0, options={"slope_deg": 7.5, "cross_slope_deg": -4.0})
    assert info["slope_deg"] == pytest.approx(7.5)
    assert info["cross_slope_deg"] == pytest.approx(-4.0)
    # All eight pads touch the plane: their distance along the floor normal is their radius.
    n = base.slope_frame[:, 2]
    heights = base.data.geom_xpos[base.index.pads] @ n
    assert np.allclose(heights, base.model.geom_size[base.index.pads, 0], atol=1e-9)
    # The CoM stands over the feet (legs vertical): its horizontal offset from the ankle midpoint is small.
    com = base.data.subtree_com[base.index.torso]
    assert np.linalg.norm((com - base.index.ankle_midpoint(base.data))[:2]) < 0.02


def test_observe_slope_appends_the_angles():
    e = gym.make("BipedSlope-v0", observe_slope=True)
    obs, _ = e.reset(seed=0, options={"slope_deg": 3.0, "cross_slope_deg": 1.0})
    assert obs.shape == (C.OBS_SENSOR_DIM + 2,)
    assert obs[C.OBS_SLOPE] == pytest.approx(np.radians([3.0, 1.0]))
    e.close()


def _rollout(seed, steps=100):
    e = gym.make("BipedSlope-v0")
    obs, _ = e.reset(seed=seed)
    rng = np.random.default_rng(seed)
    traj = [obs]
    for _ in range(steps):
        obs, *_ = e.step(rng.uniform(-0.3, 0.3, 6).astype(np.float32))
        traj.append(obs)
    e.close()
    return np.array(traj)


def test_same_seed_same_trajectory():
    a, b = _rollout(3), _rollout(3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, _rollout(4))


def test_reward_terms_add_up(env):
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        _, r, term, trunc, info = env.step(rng.uniform(-1, 1, 6))
        assert r == pytest.approx(info["reward_forward"] + info["reward_healthy"] - info["reward_ctrl"])
        if term or trunc:
            break
    assert info["reward_ctrl"] > 0


def test_info_distance_and_cop(env):
    _, info = env.reset(seed=0, options={"slope_deg": 0.0})
    _, _, _, _, info = env.step(np.zeros(6))
    assert info["cop"].shape == (2,)
    assert abs(info["cop"][1]) < 0.01 and abs(info["cop"][0]) < 0.02
    assert isinstance(info["distance"], float)
    assert info["termination_reason"] is None and info["truncation_reason"] is None


@pytest.mark.parametrize("slope", [-15.0, -5.0, 0.0, 5.0, 15.0])
def test_no_mujoco_warnings_under_random_actions(slope):
    e = BipedSlopeEnv()
    e.reset(seed=1, options={"slope_deg": slope, "cross_slope_deg": slope / 3})
    rng = np.random.default_rng(1)
    for _ in range(100):  # 1 s
        _, _, term, trunc, info = e.step(rng.uniform(-1, 1, 6))
        assert info["truncation_reason"] is None
        assert not e.data.warning.number.any()
        if term:
            e.reset(options={"slope_deg": slope})


def test_fall_terminates_with_reason(env):
    env.reset(seed=0, options={"slope_deg": 10.0})
    for _ in range(500):
        _, _, term, trunc, info = env.step(np.zeros(6))  # limp: it falls
        if term:
            break
    assert term and info["termination_reason"] in {"tilt", "height", "contact"}


@pytest.mark.parametrize(
    "action, match",
    [
        (np.full(6, np.nan), "finite"),
        (np.array([0, 0, np.inf, 0, 0, 0]), "finite"),
        (np.zeros(5), "shape"),
        (np.zeros((2, 6)), "shape"),
        ("abcdef", "numeric"),
    ],
)
def test_bad_actions_raise(env, action, match):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)


def test_out_of_range_actions_are_clipped(env):
    env.reset(seed=0)
    env.step(np.full(6, 50.0))
    np.testing.assert_array_equal(env.unwrapped.data.ctrl, np.ones(6))


@pytest.mark.parametrize(
    "options, match",
    [
        ({"slope": 3.0}, "unknown reset options"),
        ({"slope_deg": 31.0}, "30"),
        ({"cross_slope_deg": -45.0}, "30"),
        ({"slope_deg": "steep"}, "number"),
        ({"slope_deg": float("nan")}, "30"),
    ],
)
def test_bad_reset_options_raise(env, options, match):
    with pytest.raises(ValueError, match=match):
        env.reset(options=options)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"slope_range_deg": (5, -5)}, "low <= high"),
        ({"slope_range_deg": (-40, 5)}, "30"),
        ({"cross_slope_range_deg": 3}, "pair"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"frame_skip": 2.5}, "frame_skip"),
        ({"timestep": -0.001}, "timestep"),
        ({"timestep": 1e-300}, r"timestep must be a number in \[1e-05, 0.005\]"),
        ({"ctrl_cost_weight": -1}, "ctrl_cost_weight"),
    ],
)
def test_bad_kwargs_raise(kwargs, match):
    with pytest.raises(ValueError, match=match):
        BipedSlopeEnv(**kwargs)


def test_timestep_and_frame_skip_kwargs():
    e = BipedSlopeEnv(timestep=0.002, frame_skip=5)
    assert e.model.opt.timestep == 0.002
    assert e.dt == pytest.approx(0.01)
    assert e.metadata["render_fps"] == 100


def test_divergence_truncates_instead_of_raising(env):
    env.reset(seed=0)
    base = env.unwrapped
    base.data.qvel[:] = 1e12  # a blown-up state, as an unstable integration would leave
    obs, _, term, trunc, info = env.step(np.zeros(6))
    assert trunc and not term
    assert info["truncation_reason"] is not None
    assert np.isfinite(obs).all()


@pytest.mark.parametrize("mode", ["rgb_array", "depth_array"])
def test_render_headless(mode):
    e = gym.make("BipedSlope-v0", render_mode=mode, width=160, height=120)
    e.reset(seed=0, options={"slope_deg": 10.0})
    frame = e.render()
    e.close()
    assert frame.shape[:2] == (120, 160)
    assert np.ptp(frame) > 0  # not a blank image


@pytest.mark.parametrize("terrain", ["plane", "ramps"])
def test_privileged_part_follows_each_episode_s_draw_and_slope(terrain):
    # The randomisation vector is made once per draw and slope (_privileged): across nominal and
    # randomised episodes and, on ramps, across segments, it must stay what the draw says at each step.
    from biped_slope_env.envs.observation import PRIVILEGED_BOUND
    from biped_slope_env.sim.randomization import PRIVILEGED_DIM, Randomization, sample

    env = gym.make(
        "BipedSlope-v0",
        observe_randomization=True,
        randomization="default",
        randomization_share=0.5,
        terrain=terrain,
        slope_range_deg=(-10.0, 10.0),
    )
    u = env.unwrapped
    kinds, slopes = set(), set()
    for ep in range(6):
        obs, _ = env.reset(seed=ep)
        for _ in range(120):
            p, f = u.perturbations, u.floor
            if p.sample is None:  # nominal: the nominal values, the friction check on this slope
                draw = sample(
                    Randomization(), np.random.default_rng(0), p.model_rand.nominal_friction, f.slope, f.cross
                )
            else:
                draw = p.sample
            bound = PRIVILEGED_BOUND
            np.testing.assert_array_equal(obs[-PRIVILEGED_DIM:], np.clip(draw.vector(), -bound, bound))
            kinds.add(u.perturbations.sample is None)
            slopes.add(u.floor.slope)
            obs, _, term, trunc, _ = env.step(np.zeros(6, np.float32))
            if term or trunc:
                break
    assert kinds == {True, False}  # both nominal and randomised episodes were seen
    assert len(slopes) >= 6
