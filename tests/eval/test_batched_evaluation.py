"""Episodes side by side (run_episodes, run_tasks' batches): the same episodes as one at a time."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.eval.runner import NO_TIME_LIMIT, run_episode, run_episodes, run_tasks
from biped_slope_env.eval.stats import summarize
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

MODEL = Path(__file__).resolve().parents[2] / "models" / "residual"
GRID = [(s, c) for s in (-4.0, 3.0) for c in (0.0, 2.0)]


def test_more_jobs_than_envs_give_the_single_episodes_bit_for_bit():
    jobs = [(s, c, seed) for seed, (s, c) in enumerate(GRID + GRID[:1])]  # 5 jobs on 3 envs
    envs = [gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT) for _ in range(3)]
    batched = run_episodes(envs, CoPWalkingPolicy(envs[0]), jobs, 150, 0.0, n_threads=2)
    env = gym.make("BipedSlope-v0", max_episode_steps=NO_TIME_LIMIT)
    single = [run_episode(env, CoPWalkingPolicy(env), s, c, seed, 150, 0.0) for s, c, seed in jobs]
    assert batched == single


def test_an_episode_is_the_plain_gymnasium_loop():
    """The runner steps by phases (the vector engine's loop): the episode is env.step's, bit for bit."""
    env = gym.make("BipedSlopeLoco-v0", max_episode_steps=NO_TIME_LIMIT)
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1, 1, (120, 6))

    class Replay:  # the same actions for both loops, whatever the observation
        t = 0

        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            a = actions[self.t % len(actions)][None].repeat(len(obs), 0)
            self.t += 1
            return a, None

    rec = run_episode(env, Replay(), 4.0, 1.0, 7, 120, 0.0)
    env.reset(seed=7, options={"slope_deg": 4.0, "cross_slope_deg": 1.0})
    ret, n = 0.0, 0
    for a in actions:
        _, r, term, trunc, info = env.step(a)
        ret, n = ret + float(r), n + 1
        if term or trunc:
            break
    assert rec["steps"] == n and rec["return"] == ret and rec["distance_m"] == float(info["distance"])


@pytest.mark.parametrize("spec", ["cop", "hold", "zero"])
def test_run_tasks_records_do_not_depend_on_the_batch(spec):
    tasks = [(spec, s, c, seed, {"randomization": "default"}) for seed, (s, c) in enumerate(GRID)]
    tasks += [(spec, 1.0, 0.0, 9)]  # another variant: a batch of its own
    assert run_tasks(tasks, 1.0, 0.0, batch=3) == run_tasks(tasks, 1.0, 0.0, batch=1)


@pytest.mark.skipif(not (MODEL / "model.zip").is_file(), reason="the shipped residual model is absent")
def test_a_network_gives_the_same_statistics_batched():
    """Batched forward passes may differ in the last bits: the episodes agree within their intervals."""
    tasks = [(str(MODEL), s, c, seed) for s, c in GRID for seed in range(3)]
    one = summarize(run_tasks(tasks, 2.0, 0.0, batch=1))
    many = summarize(run_tasks(tasks, 2.0, 0.0, batch=6))
    for a, b in zip(one, many, strict=True):
        assert (a["slope_deg"], a["cross_slope_deg"], a["n"]) == (
            b["slope_deg"],
            b["cross_slope_deg"],
            b["n"],
        )
        assert abs(a["successes"] - b["successes"]) <= 1
        for key in ("distance_m", "mean_speed_mps"):
            lo, hi = a[key]["ci"]
            assert lo - 1e-6 <= b[key]["mean"] <= hi + 1e-6, (key, a[key], b[key])
