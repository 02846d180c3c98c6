"""The peers' vector-env contracts: a wrong number of actions is a ValueError before any env steps;
observations are deep copies for non-Box spaces; an info never hands out env state; the reward dtype."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv

import biped_slope_env  # noqa: F401
from biped_slope_env.vector.engine import BipedSlopeVecEnv, ThreadedSyncVectorEnv, make_vector_env


def _steps(env) -> int:
    return env.unwrapped.perturbations.k  # control steps since the last reset


@pytest.mark.parametrize("env_id", ["BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"])
@pytest.mark.parametrize("n_actions", [2, 4])
def test_wrong_action_count_raises_before_any_env_steps(env_id, n_actions):
    sb3 = BipedSlopeVecEnv(3, env_id=env_id, seed=0, n_threads=2)
    sb3.reset()
    dim = sb3.action_space.shape[0]
    with pytest.raises(ValueError, match="actions for 3 envs"):
        sb3.step(np.zeros((n_actions, dim)))
    assert [_steps(e) for e in sb3.envs] == [0, 0, 0]
    sb3.close()
    gv = make_vector_env(env_id, num_envs=3, n_threads=2)
    gv.reset(seed=0)
    with pytest.raises(ValueError, match="actions for 3 envs|do not fit"):
        gv.step(np.zeros((n_actions, dim)))
    assert [_steps(e) for e in gv.envs] == [0, 0, 0]
    gv.close()


class _DictEnv(gym.Env):
    """A tiny env whose observation is a Dict holding an array (the case a shallow copy gets wrong)."""

    observation_space = spaces.Dict({"x": spaces.Box(-10, 10, (2,)), "n": spaces.Discrete(5)})
    action_space = spaces.Box(-1, 1, (1,))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return {"x": np.zeros(2, np.float32), "n": 0}, {}

    def step(self, action):
        self.t += 1
        return {"x": np.full(2, self.t, np.float32), "n": self.t % 5}, 0.0, False, False, {}


class _TupleEnv(_DictEnv):
    observation_space = spaces.Tuple((spaces.Box(-10, 10, (2,)), spaces.Discrete(5)))

    def reset(self, *, seed=None, options=None):
        obs, info = super().reset(seed=seed)
        return (obs["x"], obs["n"]), info

    def step(self, action):
        obs, *rest = super().step(action)
        return ((obs["x"], obs["n"]), *rest)


@pytest.mark.parametrize("env_cls", [_DictEnv, _TupleEnv])
def test_threaded_sync_vector_env_returns_deep_copies_like_sync_vector_env(env_cls):
    ours = ThreadedSyncVectorEnv([env_cls, env_cls], n_threads=2)
    ref = gym.vector.SyncVectorEnv([env_cls, env_cls])
    for v in (ours, ref):
        v.reset(seed=0)
        kept, *_ = v.step(np.zeros((2, 1)))
        snapshot = kept["x"].copy() if env_cls is _DictEnv else kept[0].copy()
        v.step(np.zeros((2, 1)))
        now = kept["x"] if env_cls is _DictEnv else kept[0]
        np.testing.assert_array_equal(now, snapshot)  # the kept observation did not change
        v.close()


def test_ramps_info_does_not_alias_the_profile():
    env = gym.make("BipedSlope-v0", terrain="ramps")
    _, info = env.reset(seed=0)
    profile = [list(p) for p in info["profile"]]
    _, _, _, _, info = env.step(np.zeros(6))
    info["profile"][0][0] = -1.0
    info["profile"].append([1.0, 1.0])
    _, _, _, _, info2 = env.step(np.zeros(6))
    assert info2["profile"] == profile
    env.close()


def test_rewards_are_the_envs_float64_where_dummy_vec_env_rounds_them():
    """The documented difference: the same rewards, float64 (SubprocVecEnv's), DummyVecEnv's float32."""
    ours = BipedSlopeVecEnv(2, seed=0, n_threads=1)
    ref = DummyVecEnv([lambda: gym.make("BipedSlope-v0", disable_env_checker=True)] * 2)
    ref.seed(0)
    ours.reset()
    ref.reset()
    a = np.zeros((2, 6))
    _, r_ours, *_ = ours.step(a)
    _, r_ref, *_ = ref.step(a)
    assert r_ours.dtype == np.float64 and r_ref.dtype == np.float32
    np.testing.assert_array_equal(r_ours.astype(np.float32), r_ref)
    ours.close()
    ref.close()


@pytest.mark.parametrize("env_id", ["BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"])
@pytest.mark.parametrize("n_threads", [1, 2])
@pytest.mark.parametrize("action", [0, 0.5, np.float32(0.0), np.array(0.0)])
def test_a_scalar_action_is_a_type_error_as_in_sync_vector_env(env_id, n_threads, action):
    # Gymnasium's own SyncVectorEnv raises TypeError here (it iterates the batch); so do both engines,
    # before any env steps, and the gym.make_vec path is the same engine.
    ref = gym.vector.SyncVectorEnv([lambda: gym.make(env_id)] * 2)
    ref.reset(seed=0)
    with pytest.raises(TypeError):
        ref.step(action)
    ref.close()
    gv = gym.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point", n_threads=n_threads)
    gv.reset(seed=0)
    with pytest.raises(TypeError, match="batch of 2 actions"):
        gv.step(action)
    assert [_steps(e) for e in gv.unwrapped.envs] == [0, 0]
    gv.close()
    sb3 = BipedSlopeVecEnv(2, env_id=env_id, seed=0, n_threads=n_threads)
    sb3.reset()
    with pytest.raises(TypeError, match="one action per env"):
        sb3.step(action)
    assert [_steps(e) for e in sb3.envs] == [0, 0]
    sb3.close()
