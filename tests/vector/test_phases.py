"""The engine's three-phase step: every env's Python before and after, the physics of all envs in GIL-free
blocks; on for the engine's own envs, off (whole env.step per thread) for any other wrapper."""

from __future__ import annotations

import functools
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from bits import same
from gymnasium.vector import SyncVectorEnv
from gymnasium.wrappers import ClipAction

import biped_slope_env  # noqa: F401
from biped_slope_env.training.ppo import build_env
from biped_slope_env.vector import BipedSlopeVecEnv, ThreadedSyncVectorEnv, ThreadedVecEnv, make_vector_env
from biped_slope_env.vector.engine import phased, stepped_bare

ROOT = Path(__file__).resolve().parents[2]
IDS = ["BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"]
DIM = {"BipedSlope-v0": 6, "BipedSlopeResidual-v0": 6, "BipedSlopeGait-v0": 11}


def _run(venv, actions):
    out = [venv.reset()]
    for a in actions:
        o, r, d, infos = venv.step(a)
        out += [o, r, d, [sorted(i) for i in infos]]
    venv.close()
    return out


@pytest.mark.parametrize("env_id", IDS)
def test_the_engines_envs_step_by_phases_the_same_run(env_id):
    fn = functools.partial(gym.make, env_id, max_episode_steps=25, disable_env_checker=True)
    actions = np.random.default_rng(0).uniform(-1, 1, (60, 4, DIM[env_id]))
    runs = []
    for phases in (True, False):
        venv = ThreadedVecEnv([fn] * 4, n_threads=2, phases=phases)
        assert venv.steps.by_phases is phases
        venv.seed(3)
        runs.append(_run(venv, actions))
    for x, y in zip(*runs, strict=True):
        assert all(map(np.array_equal, x, y)) if isinstance(x, list) else np.array_equal(x, y)


def test_wrappers_that_change_the_action_step_whole_envs():
    clip = ClipAction(gym.make("BipedSlope-v0"))
    assert phased([gym.make("BipedSlope-v0")]) is not None and phased([clip]) is None
    assert ThreadedVecEnv([lambda: ClipAction(gym.make("BipedSlope-v0"))]).steps.by_phases is False
    assert BipedSlopeVecEnv(2).steps.by_phases
    assert make_vector_env("BipedSlopeResidual-v0", num_envs=2).steps.by_phases


def test_training_envs_step_by_phases_the_same_run():
    """The training chain (curriculum, episode statistics) on phases: the same run, the same episodes."""
    fn = functools.partial(
        build_env, "BipedSlopeGait-v0", {"command_speed_range": (0.02, 0.06)}, 20, None,
        {"levels": 3, "slope_start_deg": 2.0, "slope_max_deg": 5.0, "cross_max_deg": 0.0,
         "command_min_mps": 0.02, "command_start_mps": 0.03, "command_max_mps": 0.06},
    )  # fmt: skip
    actions = np.random.default_rng(1).uniform(-1, 1, (50, 3, 11))
    runs = []
    for phases in (True, False):
        venv = ThreadedVecEnv([fn] * 3, n_threads=2, phases=phases)
        assert venv.steps.by_phases is phases
        venv.seed(0)
        out = [venv.reset()]
        for a in actions:
            o, r, d, infos = venv.step(a)
            out += [o, r, d, [(i.get("curriculum_level"), i.get("episode", {}).get("r")) for i in infos]]
        venv.close()
        runs.append(out)
    assert any(x[1] is not None for step in runs[0][4::4] for x in step)  # episodes ended
    for x, y in zip(*runs, strict=True):
        assert x == y if isinstance(x, list) else np.array_equal(x, y)


BOOKS = {  # config overrides: the per-env curriculum on the loco task, the slope schedule on ramps
    "per_env": [
        "env_id=BipedSlopeLoco-v0", "env_kwargs={}", "curriculum.enabled=true", "curriculum.mode=per_env",
        "curriculum.levels=3", "curriculum.random_share=0.3", "max_episode_steps=15",
    ],
    "slope_ramps": [
        "env_id=BipedSlopeResidual-v0", "env_kwargs={terrain: ramps}", "curriculum.enabled=true",
        "max_episode_steps=20",
    ],
    "none": ["env_id=BipedSlope-v0", "env_kwargs={}", "max_episode_steps=12"],
}  # fmt: skip


@pytest.mark.parametrize("case", list(BOOKS))
def test_the_threaded_vec_envs_books_are_the_wrappers_run(case):
    """Training's threaded vec env (bare envs; the time limit, the curriculum and the episode statistics
    over the rows) against build_env's wrappers on every env in a DummyVecEnv: the same observations,
    rewards, dones, infos (but each episode's wall time) and levels, bit for bit; env_method and get_attr
    reach the curriculum as they reach the wrappers."""
    from biped_slope_env.training.config import TrainConfig
    from biped_slope_env.training.ppo import make_vec_env

    ranges = ((-4.0, 4.0), (-1.0, 1.0)) if case == "slope_ramps" else None
    dim = 6
    actions = np.random.default_rng(4).uniform(-1, 1, (70, 3, dim)).astype(np.float32)
    runs, levels, step_infos = [], [], []
    for vec in ("threaded", "dummy"):
        cfg = TrainConfig.load(ROOT / "configs" / "smoke.yaml", ["n_envs=3", f"vec_env={vec}", *BOOKS[case]])
        venv = make_vec_env(cfg, ranges)
        assert isinstance(venv, ThreadedVecEnv) is (vec == "threaded")
        if vec == "threaded":
            assert all(e is e.unwrapped for e in venv.envs)  # no wrapper: the books are the vector env's
        if case == "per_env":
            venv.env_method("set_curriculum_level", 2, indices=[1])
        if case == "slope_ramps":
            venv.env_method("set_slope_ranges", (-6.0, 6.0), (0.0, 2.0), indices=[0])
        venv.seed(7)
        out = [venv.reset(), list(venv.reset_infos)]
        for k, a in enumerate(actions):
            o, r, d, infos = venv.step(a)
            for i in infos:
                i.get("episode", {}).pop("t", None)  # its wall time
            out += [o, r.astype(np.float32), d, infos]  # DummyVecEnv rounds rewards to float32
            step_infos += infos if vec == "threaded" else []
            if case == "per_env" and k == 30:
                out.append(venv.get_attr("curriculum_level") + venv.get_attr("levels", indices=0))
        if case == "slope_ramps":
            out.append(venv.env_method("get_slope_ranges"))
        levels.append(venv.get_attr("curriculum_level") if case == "per_env" else None)
        venv.close()
        runs.append(out)
    assert same(*runs)
    ended = [i for i in step_infos if "episode" in i]
    assert ended and all(set(i["episode"]) == {"r", "l"} for i in ended)
    if case == "per_env":
        assert all("curriculum_level" in i for i in step_infos)
        assert levels[0] == levels[1]
        assert {i["curriculum_level"] for i in step_infos} >= {0, 2}  # row 1 set to 2, demoted on falls


@pytest.mark.parametrize("rows", [True, False])
def test_the_time_limit_is_the_vector_envs_over_its_bare_envs(rows):
    venv = BipedSlopeVecEnv(2, seed=0, max_episode_steps=7, n_threads=2, rows=rows)
    assert all(e is e.unwrapped for e in venv.envs)  # no wrapper: the result is the step's
    with pytest.raises(gym.error.ResetNeeded):
        venv.step(np.zeros((2, 6)))
    venv.reset()
    for k in range(1, 15):
        _, _, done, infos = venv.step(np.zeros((2, 6)))
        assert list(done) == [k % 7 == 0] * 2 and venv.get_attr("elapsed_steps") == [k % 7] * 2
        if k % 7 == 0:
            assert all(i["TimeLimit.truncated"] for i in infos)
    assert venv.steps.row_steps == (28 if rows else 0)  # the rows' steps count as the env's own
    venv.env_method("reset", indices=[1])  # an env's own reset restarts its count
    for _ in range(3):
        _, _, done, _ = venv.step(np.zeros((2, 6)))
    assert venv.get_attr("elapsed_steps") == [3, 3] and not done.any()
    venv.close()


def test_the_time_limit_is_the_wrappers_where_the_envs_have_their_own():
    fn = functools.partial(gym.make, "BipedSlope-v0", max_episode_steps=7)
    venv = ThreadedVecEnv([fn] * 2, n_threads=2)
    venv.reset()
    for k in range(1, 15):
        _, _, done, infos = venv.step(np.zeros((2, 6)))
        assert list(done) == [k % 7 == 0] * 2
    venv.close()


def test_a_bad_action_raises_before_any_env_steps():
    venv = BipedSlopeVecEnv(3, seed=0, n_threads=2)
    ref = BipedSlopeVecEnv(3, seed=0, n_threads=2)
    venv.reset(), ref.reset()
    bad = np.zeros((3, 6))
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        venv.step(bad)
    a = np.full((3, 6), 0.1)
    assert np.array_equal(venv.step(a)[0], ref.step(a)[0])  # nothing had moved
    venv.close(), ref.close()


def test_gymnasium_engine_resets_through_a_mask():
    fn = functools.partial(gym.make, "BipedSlope-v0", max_episode_steps=5)
    runs = []
    for venv in (ThreadedSyncVectorEnv([fn] * 2, n_threads=2), SyncVectorEnv([fn] * 2)):
        venv.reset(seed=[1, 2])
        out = [venv.step(np.zeros((2, 6)))[2:4] for _ in range(3)]
        venv.reset(options={"reset_mask": np.array([True, False])})
        out += [venv.step(np.zeros((2, 6)))[2:4] for _ in range(8)]
        runs.append(np.array(out))
        venv.close()
    assert np.array_equal(*runs) and runs[0][:, 1].any()  # the same time limits, which were reached


def test_only_bookkeeping_wrappers_are_stepped_past():
    long = gym.make("BipedSlope-v0", max_episode_steps=1000)
    assert stepped_bare(long, 1000) is long.unwrapped  # the limit is never reached: the core steps
    assert stepped_bare(long, 1001) is long  # the limit would act: the env itself
    clipped = ClipAction(long)
    assert stepped_bare(clipped, 10) is clipped  # a wrapper that changes the action stays
