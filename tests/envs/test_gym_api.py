"""Every id as a Gymnasium env in their own right: checkers, determinism, pickling, action dimensions."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env, data_equivalence
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import biped_slope_env  # noqa: F401
from biped_slope_env.envs import BipedSlopeEnv, BipedSlopeGaitEnv, BipedSlopeResidualEnv
from biped_slope_env.model import constants as C
from biped_slope_env.sim.randomization import DEFAULT_RANGES
from biped_slope_env.wrappers import make_residual_env

IDS = ["BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"]
OBS_DIM = {
    "BipedSlope-v0": C.OBS_SENSOR_DIM,
    "BipedSlopeResidual-v0": C.OBS_SENSOR_DIM + 3,
    "BipedSlopeGait-v0": C.OBS_SENSOR_DIM + 3 + 5,
}
ACT_DIM = {"BipedSlope-v0": 6, "BipedSlopeResidual-v0": 6, "BipedSlopeGait-v0": 11}
CLASS = {"BipedSlope-v0": BipedSlopeEnv, "BipedSlopeResidual-v0": BipedSlopeResidualEnv}
CLASS["BipedSlopeGait-v0"] = BipedSlopeGaitEnv


def _rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs.copy()]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.append(obs, r))
        if term or trunc:
            obs, _ = env.reset()
            out.append(obs.copy())
    return out


@pytest.mark.parametrize("env_id", IDS)
def test_unwrapped_is_the_env_with_its_own_spaces(env_id):
    env = gym.make(env_id)
    base = env.unwrapped
    assert type(base) is CLASS[env_id]
    assert base.observation_space.shape == env.observation_space.shape == (OBS_DIM[env_id],)
    assert base.action_space == env.action_space == gym.spaces.Box(-1.0, 1.0, (ACT_DIM[env_id],), np.float32)
    obs, _ = env.reset(seed=0)
    assert base.observation_space.contains(obs)
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_checkers_pass(env_id):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id).unwrapped, skip_render_check=True)
        sb3_check_env(gym.make(env_id).unwrapped, warn=True)


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("randomization", [None, DEFAULT_RANGES], ids=["nominal", "randomised"])
def test_seeded_runs_are_identical(env_id, randomization):
    actions = np.random.default_rng(0).uniform(-1, 1, (150, ACT_DIM[env_id])).astype(np.float32)
    a = _rollout(gym.make(env_id, randomization=randomization), 7, actions)
    b = _rollout(gym.make(env_id, randomization=randomization), 7, actions)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("env_id", IDS)
def test_pickled_env_continues_identically(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    clone = pickle.loads(pickle.dumps(env))
    assert type(clone) is type(env)
    actions = np.random.default_rng(1).uniform(-0.5, 0.5, (50, ACT_DIM[env_id]))
    a, b = _rollout(env, 11, actions), _rollout(clone, 11, actions)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize(
    "action",
    [lambda n: np.zeros(n - 1), lambda n: np.zeros(n + 1), lambda n: np.array(0.1)]
    + [lambda n: np.zeros((1, n)), lambda n: np.zeros((n, 1))],
    ids=["short", "long", "scalar", "batched", "column"],
)
def test_wrong_action_dimension_raises_like_gymnasium_mujoco(env_id, action):
    env = gym.make(env_id, disable_env_checker=True)
    env.reset(seed=0)
    n = ACT_DIM[env_id]
    with pytest.raises(ValueError, match=rf"Action dimension mismatch\. Expected \({n},\), found"):
        env.step(action(n))


@pytest.mark.parametrize("env_id", IDS)
def test_out_of_bound_actions_act_as_the_bound(env_id):
    for scale in (1.0, -1.0):
        envs = [gym.make(env_id).unwrapped for _ in range(2)]
        obs = [e.reset(seed=5)[0] for e in envs]
        for _ in range(20):
            obs = [
                e.step(a)[0]
                for e, a in zip(
                    envs,
                    (np.full(ACT_DIM[env_id], scale), np.full(ACT_DIM[env_id], 3.0 * scale)),
                    strict=True,
                )
            ]
            assert np.array_equal(*obs)


def test_residual_env_equals_the_wrapper():
    """The id's env and the ResidualAction wrapper run the same composition, bit for bit."""
    actions = np.random.default_rng(2).uniform(-1.5, 1.5, (200, 6))
    for kwargs in ({}, {"residual_scale": 0.0}, {"residual_scale": 1.0, "randomization": DEFAULT_RANGES}):
        a = _rollout(gym.make("BipedSlopeResidual-v0", **kwargs).unwrapped, 4, actions)
        b = _rollout(make_residual_env(**kwargs), 4, actions)
        assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def _non_finite(x, path=""):
    """The paths of every non-finite number in ``x`` (nested dicts, lists, arrays, floats)."""
    if isinstance(x, dict):
        return [p for k, v in x.items() for p in _non_finite(v, f"{path}.{k}")]
    if isinstance(x, list | tuple):
        return [p for i, v in enumerate(x) for p in _non_finite(v, f"{path}[{i}]")]
    if isinstance(x, np.ndarray) and x.dtype.kind in "fc":
        return [] if np.isfinite(x).all() else [path]
    if isinstance(x, float | np.floating):
        return [] if np.isfinite(x) else [path]
    return []


@pytest.mark.parametrize("env_id", [*IDS, "BipedSlopeLoco-v0", "BipedSlopeLoco-v1", "BipedSlopeLoco-v2"])
@pytest.mark.parametrize("drive", ["voltage", "current"])
@pytest.mark.parametrize("terrain", ["plane", "ramps"])
@pytest.mark.parametrize("randomization", [None, "default"])
def test_every_value_handed_out_is_finite_under_random_actions(env_id, drive, terrain, randomization):
    # Random full-range actions throw the robot off the ground within a few steps: the CoP is then
    # undefined, handed out as [0, 0] with cop_valid False (never NaN, which breaks every logger's mean
    # and every equality check).
    env = gym.make(env_id, drive=drive, terrain=terrain, randomization=randomization)
    env.action_space.seed(1)
    for ep in range(2):
        obs, info = env.reset(seed=ep)
        assert _non_finite(obs, "obs") + _non_finite(info, "info") == []
        for _ in range(120):
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            assert _non_finite(obs, "obs") + _non_finite(reward, "reward") + _non_finite(info, "info") == []
            assert isinstance(info["cop_valid"], bool)
            if not info["cop_valid"]:
                assert np.array_equal(info["cop"], [0.0, 0.0])
            if term or trunc:
                break
    env.close()


def test_cop_valid_is_false_exactly_when_the_cells_carry_no_load():
    env = gym.make("BipedSlope-v0")
    env.action_space.seed(0)
    env.reset(seed=0)
    seen = set()
    for _ in range(200):
        _, _, term, trunc, info = env.step(env.action_space.sample())
        load = env.unwrapped.data.sensordata[C.OBS_LOAD_CELLS].sum()
        assert info["cop_valid"] == (load > 1e-9)
        seen.add(info["cop_valid"])
        if term or trunc:
            env.reset()
    assert seen == {True, False}  # both cases met: the check above is not vacuous


NUM_STEPS = 50  # Gymnasium's tests/envs/test_envs.py


@pytest.mark.parametrize("env_id", [*IDS, "BipedSlopeLoco-v0", "BipedSlopeLoco-v1", "BipedSlopeLoco-v2"])
def test_gymnasium_env_determinism_rollout(env_id):
    """Gymnasium 1.4's own ``test_env_determinism_rollout``: two envs made from the spec, seeded the same,
    random actions, every output compared with ``data_equivalence(exact=True)`` (NaN != NaN fails it)."""
    spec = gym.spec(env_id)
    env_1, env_2 = spec.make(disable_env_checker=True), spec.make(disable_env_checker=True)
    obs_1, info_1 = env_1.reset(seed=0)
    obs_2, info_2 = env_2.reset(seed=0)
    assert data_equivalence(obs_1, obs_2, exact=True) and data_equivalence(info_1, info_2, exact=True)
    env_1.action_space.seed(0)
    for t in range(NUM_STEPS):
        action = env_1.action_space.sample()
        out_1, out_2 = env_1.step(action), env_2.step(action)
        assert env_1.observation_space.contains(out_1[0]), t
        for a, b in zip(out_1, out_2, strict=True):
            assert data_equivalence(a, b, exact=True), t
        if out_1[2] or out_1[3]:
            env_1.reset(seed=0), env_2.reset(seed=0)
    env_1.close(), env_2.close()
