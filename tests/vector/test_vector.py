"""Threaded vector envs: env i seeded s is the single env seeded s, bit for bit; SB3 and Gymnasium APIs."""

from __future__ import annotations

import functools

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from stable_baselines3.common.vec_env import DummyVecEnv

import biped_slope_env  # noqa: F401
from biped_slope_env.sim.randomization import DEFAULT_RANGES
from biped_slope_env.vector.engine import (
    BipedSlopeVecEnv,
    ThreadedSyncVectorEnv,
    ThreadedVecEnv,
    split_blocks,
    usable_cores,
)
from biped_slope_env.wrappers import SlopeCurriculum

IDS = ["BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"]
ACT_DIM = {"BipedSlope-v0": 6, "BipedSlopeResidual-v0": 6, "BipedSlopeGait-v0": 11}
STEPS = 80
EPISODE = 30  # short episodes: several auto-resets per env


def _same(x, y) -> bool:
    """Equal, bit for bit, through lists, tuples and dicts of arrays."""
    if isinstance(x, dict):
        return isinstance(y, dict) and sorted(x) == sorted(y) and all(_same(x[k], y[k]) for k in x)
    if isinstance(x, list | tuple):
        return type(x) is type(y) and len(x) == len(y) and all(map(_same, x, y))
    if isinstance(x, np.ndarray) and x.dtype == object:
        return x.shape == y.shape and all(map(_same, x.ravel(), y.ravel()))
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        return np.array_equal(x, y, equal_nan=x.dtype.kind == "f")
    return x == y or (x != x and y != y)


def _actions(n_envs: int, seed: int = 0, dim: int = 6) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1, 1, (STEPS, n_envs, dim)).astype(np.float32)


def _single(env_id, seed, actions, **kwargs):
    """One env alone, reset on done: what each step of the vector env's env i must return."""
    env = gym.make(env_id, max_episode_steps=EPISODE, **kwargs)
    obs, _ = env.reset(seed=seed)
    out = []
    for a in actions:
        o, r, term, trunc, _ = env.step(a)
        terminal = None
        if term or trunc:
            terminal, (o, _) = o, env.reset()
        out.append((o, r, term or trunc, terminal))
    return obs, out


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"randomization": DEFAULT_RANGES, "slope_range_deg": (-10.0, 10.0), "cross_slope_range_deg": (-5, 5)},
        {"terrain": "ramps", "slope_range_deg": (-10.0, 10.0), "ramp_length_m": (0.05, 0.2)},
    ],
    ids=["nominal", "randomised", "ramps"],
)
def test_env_i_is_the_single_env_seeded_s_plus_i(env_id, kwargs):
    n, seed = 3, 11
    actions = _actions(n, dim=ACT_DIM[env_id])
    venv = BipedSlopeVecEnv(n, env_id=env_id, seed=seed, n_threads=2, max_episode_steps=EPISODE, **kwargs)
    obs0 = venv.reset()
    got = [venv.step(a) for a in actions]
    venv.close()
    resets = 0
    for i in range(n):
        ref_obs0, ref = _single(env_id, seed + i, actions[:, i], **kwargs)
        assert np.array_equal(obs0[i], ref_obs0)
        for (o, r, d, infos), (ro, rr, rd, rterm) in zip(got, ref, strict=True):
            assert np.array_equal(o[i], ro)
            assert r[i] == rr and r.dtype == np.float64
            assert d[i] == rd
            if rd:
                resets += 1
                assert np.array_equal(infos[i]["terminal_observation"], rterm)
    assert resets >= n  # the run crossed episode ends


@pytest.mark.parametrize(
    "env_id, randomization",
    [("BipedSlopeResidual-v0", "default"), ("BipedSlopeResidual-v0", None), ("BipedSlope-v0", None)],
)  # the nominal ones: the rows' after-physics (envs.rows: ResidualRows, BaseRows)
def test_same_run_as_dummy_vec_env(env_id, randomization):
    fn = functools.partial(gym.make, env_id, max_episode_steps=EPISODE, randomization=randomization)
    runs = []
    threaded = ThreadedVecEnv([fn] * 4, n_threads=2)
    assert threaded.steps.rows is not None  # both ids have rows; a randomised episode runs as its env's
    for venv in (DummyVecEnv([fn] * 4), threaded):
        venv.seed(5)
        out = [venv.reset()]
        for a in _actions(4, seed=1):
            o, r, d, infos = venv.step(a)
            out += [o, r.astype(np.float32), d, infos]  # DummyVecEnv rounds rewards to float32
            out += [
                (k, i["terminal_observation"], i["TimeLimit.truncated"]) for k, i in enumerate(infos) if d[k]
            ]
        out.append(list(venv.reset_infos))
        venv.close()
        runs.append(out)
    assert _same(*runs)
    assert (threaded.steps.row_steps > 0) is (randomization is None)


def test_attr_and_method_access_with_indices():
    venv = BipedSlopeVecEnv(4, env_id="BipedSlopeResidual-v0", seed=0, residual_scale=0.2)
    venv.reset()
    assert venv.num_envs == 4 and venv.n_threads == min(4, usable_cores())
    assert venv.observation_space.shape == (33,) and venv.action_space.shape == (6,)
    assert venv.get_attr("dt") == [0.01] * 4
    assert venv.get_attr("residual_scale", indices=[1, 3]) == [0.2, 0.2]
    venv.env_method("reset", indices=[2], seed=9, options={"slope_deg": 3.0})
    assert venv.get_attr("slope_deg", indices=[2])[0] == pytest.approx(3.0)
    venv.set_attr("marker", 7, indices=[0])
    assert venv.get_attr("marker", indices=[0]) == [7]
    venv.close()


def test_curriculum_ranges_through_env_method():
    fn = functools.partial(lambda: SlopeCurriculum(gym.make("BipedSlope-v0"), (-1.0, 1.0)))
    venv = ThreadedVecEnv([fn] * 3, n_threads=2)
    venv.env_method("set_slope_ranges", (8.0, 8.0), (2.0, 2.0))
    venv.reset()
    assert venv.env_method("get_slope_ranges") == [((8.0, 8.0), (2.0, 2.0))] * 3
    assert venv.get_attr("slope_deg") == pytest.approx([8.0] * 3)
    venv.close()


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError, match="env_id must be one of"):
        BipedSlopeVecEnv(2, env_id="Walker2d-v5")
    with pytest.raises(ValueError, match="num_envs"):
        BipedSlopeVecEnv(0)
    with pytest.raises(ValueError, match="n_threads"):
        BipedSlopeVecEnv(2, n_threads=3)
    with pytest.raises(ValueError, match="seed"):
        BipedSlopeVecEnv(2, seed=-1)
    with pytest.raises(ValueError, match="slope_range_deg"):
        BipedSlopeVecEnv(2, slope_range_deg=(5, -5))
    assert split_blocks(5, 2) == [range(0, 3), range(3, 5)]


def test_an_env_error_reaches_the_caller():
    venv = BipedSlopeVecEnv(3, seed=0, n_threads=3)
    venv.reset()
    actions = np.zeros((3, 6))
    actions[2, 0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        venv.step(actions)
    venv.close()


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("randomization", ["default", None])  # None: BipedSlope-v0 steps as rows
def test_gymnasium_vector_entry_point_is_sync_vector_env_on_threads(env_id, mode, randomization):
    n, kwargs = 3, {"max_episode_steps": EPISODE, "randomization": randomization}
    venv = gym.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", autoreset_mode=mode, **kwargs
    )
    assert isinstance(venv, ThreadedSyncVectorEnv) and venv.metadata["autoreset_mode"] == mode
    ref = SyncVectorEnv([functools.partial(gym.make, env_id, **kwargs)] * n, autoreset_mode=mode)
    assert venv.single_observation_space == ref.single_observation_space
    outs, ended = [], 0
    for v in (venv, ref):
        o, info = v.reset(seed=[3, 4, 5])
        out = [o, info]
        for a in _actions(n, seed=2, dim=ACT_DIM[env_id]):
            o, r, te, tr, info = v.step(a)
            out += [o, r, te, tr, info]
            ended += int(np.sum(te | tr))
        outs.append(out)
        v.close()
    assert ended >= 2 * n  # episodes ended, in both
    assert _same(*outs)
    if env_id == "BipedSlope-v0" and randomization is None:
        assert venv.steps.row_steps > 0
