"""Clients no one here wrote: SB3's SubprocVecEnv, Gymnasium's AsyncVectorEnv, check_env with a
render mode that cannot work, a corrupt saved model, wrongly-typed reset options; and jobs that leave
the checkout clean."""

from __future__ import annotations

import inspect
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env import cli

ROOT = Path(__file__).resolve().parents[2]


def _single_env_obs(seed: int) -> np.ndarray:
    env = gym.make("BipedSlope-v0")
    obs, _ = env.reset(seed=seed)
    return obs


def make_biped_env() -> gym.Env:
    """An env factory, as a user writes it: imports the package (registering the ids) in the worker."""
    import biped_slope_env  # noqa: F401, F811  (a user's factory imports it; here it is already)

    return gym.make("BipedSlope-v0")


@pytest.mark.parametrize("how", ["prefix", "factory"])
def test_sb3_subproc_vec_env(how):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    env_id = "biped_slope_env:BipedSlope-v0" if how == "prefix" else make_biped_env
    venv = make_vec_env(env_id, n_envs=2, seed=3, vec_env_cls=SubprocVecEnv)
    try:
        obs = venv.reset()
        assert obs.shape == (2, 30)
        np.testing.assert_array_equal(obs[1], _single_env_obs(4))  # env i is seeded seed + i
        obs, reward, done, info = venv.step(np.zeros((2, 6), dtype=np.float32))
        assert obs.shape == (2, 30) and np.isfinite(reward).all() and "slope_deg" in info[0]
    finally:
        venv.close()


def test_gymnasium_async_vector_env():
    envs = gym.make_vec("biped_slope_env:BipedSlope-v0", num_envs=2, vectorization_mode="async")
    try:
        obs, info = envs.reset(seed=5)
        np.testing.assert_array_equal(obs[0], _single_env_obs(5))
        obs, reward, term, trunc, info = envs.step(np.zeros((2, 6), dtype=np.float32))
        assert obs.shape == (2, 30) and np.isfinite(reward).all()
    finally:
        envs.close()
    factory = gym.vector.AsyncVectorEnv([lambda: gym.make("biped_slope_env:BipedSlope-v0")] * 2)
    try:
        assert factory.reset(seed=0)[0].shape == (2, 30)
    finally:
        factory.close()


HUMAN_WITHOUT_DISPLAY = """
import gymnasium as gym
import biped_slope_env
from gymnasium.utils.env_checker import check_env
for make in (lambda: gym.make("BipedSlope-v0", render_mode="human"),
             lambda: check_env(biped_slope_env.BipedSlopeEnv(render_mode="human"))):
    try:
        make()
    except RuntimeError as e:
        print("RuntimeError:", e)
print("interpreter alive")
"""


def test_human_render_without_display_raises_instead_of_aborting():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    r = subprocess.run(
        [sys.executable, "-c", HUMAN_WITHOUT_DISPLAY], env=env, capture_output=True, text=True, timeout=120
    )
    assert r.returncode == 0, f"the interpreter died (rc {r.returncode}): {r.stderr[-500:]}"
    errors = [line for line in r.stdout.splitlines() if line.startswith("RuntimeError:")]
    assert len(errors) == 2, r.stdout
    for line in errors:
        assert "display" in line and "rgb_array" in line and "MUJOCO_GL=egl" in line
    assert "interpreter alive" in r.stdout


@pytest.mark.parametrize("broken", ["model.zip", "vecnormalize.pkl", "meta.json"])
def test_corrupt_saved_model_gives_exit_2_and_one_line(tmp_path, broken, capsys):
    model = tmp_path / "model"
    shutil.copytree(ROOT / "models" / "residual", model)
    (model / broken).write_bytes(b"not what it should be\n")
    rc = cli.main(["evaluate", "--policy", str(model), "--episodes", "1", "--seconds", "0.1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2
    assert len(err) == 1 and broken in err[0] and "error" in err[0], err


def test_incompatible_saved_model_is_named(tmp_path, capsys):
    model = tmp_path / "model"
    shutil.copytree(ROOT / "models" / "residual", model)  # trained on the residual env (33-dim)
    meta = json.loads((model / "meta.json").read_text())
    meta["env_id"], meta["env_kwargs"] = "BipedSlope-v0", {}  # an env of 30-dim observations
    (model / "meta.json").write_text(json.dumps(meta))
    rc = cli.main(["evaluate", "--policy", str(model), "--episodes", "1", "--seconds", "0.1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "incompatible" in err[0] and "model.zip" in err[0], err


@pytest.mark.parametrize("key", ["slope_deg", "cross_slope_deg"])
@pytest.mark.parametrize("value", ["5", b"5", True])
def test_reset_rejects_non_numbers(key, value):
    env = gym.make("BipedSlope-v0")
    with pytest.raises(ValueError, match=f"{key} must be a number of degrees"):
        env.reset(seed=0, options={key: value})
    env.reset(seed=0, options={key: np.float32(2.0)})  # numbers of any numeric type still pass


WRITING_JOBS = [
    "benchmark", "push-recovery", "robustness", "hard", "envelope", "render", "video", "reproduce"
]  # fmt: skip


@pytest.mark.parametrize("job", WRITING_JOBS)
def test_jobs_default_to_a_fresh_run_folder(job):
    argv = [job, "fig5"] if job == "reproduce" else [job]
    fn = cli.job_function(job)
    given = {
        **{k: p.default for k, p in inspect.signature(fn).parameters.items()},
        **cli.parse(job, argv[1:]),
    }
    assert given["out"] is None  # resolved to runs/<job>/<time>/ when the job writes


def test_job_functions_default_to_a_run_folder():
    from biped_slope_env.experiments import benchmark, envelope, hard, push_recovery, reproduce, robustness

    for fn in (
        benchmark.benchmark,
        hard.hard,
        envelope.envelope,
        push_recovery.push_recovery,
        robustness.robustness,
        reproduce.reproduce_fig5,
        reproduce.reproduce_fig6,
    ):
        assert inspect.signature(fn).parameters["out"].default is None, fn.__name__


def test_render_writes_a_run_folder_and_prints_it(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["render", "--slope", "5"]) == 0
    (png,) = (tmp_path / "runs" / "render").glob("*/standing_on_slope.png")
    assert str(png.relative_to(tmp_path)) in capsys.readouterr().out


def test_fresh_run_folders_do_not_collide(tmp_path):
    from biped_slope_env.eval.outputs import fresh_run_folder

    a, b = fresh_run_folder("job", tmp_path), fresh_run_folder("job", tmp_path)
    assert a != b and a.is_dir() and b.is_dir() and a.parent == b.parent == tmp_path / "job"
