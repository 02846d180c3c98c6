"""The deprecated BatchedSubprocVecEnv (a ThreadedVecEnv now): the same run as SubprocVecEnv; its API."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from stable_baselines3.common.vec_env import SubprocVecEnv

from biped_slope_env.training.vec_env import BatchedSubprocVecEnv, split_envs


def _make(max_episode_steps: int = 40):
    import gymnasium as gym

    import biped_slope_env  # noqa: F401

    return gym.make("BipedSlope-v0", max_episode_steps=max_episode_steps, randomization="default")


def _run(venv, steps: int = 60):
    venv.seed(7)
    obs = [venv.reset()]
    rng = np.random.default_rng(0)
    rewards, dones, terminal = [], [], []
    for _ in range(steps):
        o, r, d, infos = venv.step(rng.uniform(-1, 1, (venv.num_envs, 6)).astype(np.float32))
        obs.append(o)
        rewards.append(r)
        dones.append(d)
        terminal += [
            (k, i["terminal_observation"], i["TimeLimit.truncated"]) for k, i in enumerate(infos) if d[k]
        ]
    return np.array(obs), np.array(rewards), np.array(dones), terminal, list(venv.reset_infos)


def test_split_envs():
    assert split_envs(8, 2) == [range(0, 4), range(4, 8)]
    assert split_envs(5, 3) == [range(0, 2), range(2, 4), range(4, 5)]
    for bad in (0, 6, 2.0, True):
        with pytest.raises(ValueError, match="n_workers"):
            split_envs(5, bad)


def test_same_run_as_subproc_vec_env():
    fns = [functools.partial(_make)] * 5
    ref = SubprocVecEnv(fns)
    try:
        expected = _run(ref)
    finally:
        ref.close()
    with pytest.warns(DeprecationWarning, match="ThreadedVecEnv"):
        venv = BatchedSubprocVecEnv(fns, n_workers=2)
    try:
        got = _run(venv)
        assert venv.n_threads == 2 and venv.num_envs == 5
        # The API with indices, across the two workers, in the order asked for.
        assert venv.get_attr("dt") == [0.01] * 5
        venv.env_method("reset", indices=[4, 1], seed=3)
        assert venv.get_attr("slope_deg", indices=[4, 1])[0] == venv.get_attr("slope_deg", indices=[1])[0]
        venv.set_attr("marker", 1.5, indices=[0, 3])
        assert venv.get_attr("marker", indices=[3, 0]) == [1.5, 1.5]
        assert venv.has_attr("dt") and not venv.has_attr("no_such_attribute")
        assert venv.env_is_wrapped(__import__("gymnasium").wrappers.TimeLimit) == [True] * 5
    finally:
        venv.close()
    obs, rew, done, terminal, reset_infos = got
    np.testing.assert_array_equal(obs, expected[0])
    np.testing.assert_array_equal(rew, expected[1])
    np.testing.assert_array_equal(done, expected[2])
    assert rew.dtype == expected[1].dtype and done.sum() > 0  # episodes ended and were reset
    assert len(terminal) == len(expected[3])
    for (k, o, t), (k2, o2, t2) in zip(terminal, expected[3], strict=True):
        assert k == k2 and t == t2
        np.testing.assert_array_equal(o, o2)
    assert [i.get("randomization") for i in reset_infos] == [i.get("randomization") for i in expected[4]]
