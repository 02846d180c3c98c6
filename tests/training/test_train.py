"""Training: a subprocess smoke run that saves, reloads and predicts; resume; SIGKILL; atomic checkpoints."""

import json
import os
import pickle
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from biped_slope_env.training.checkpoint import (
    CKPT_DIR,
    LATEST,
    latest_checkpoint,
    rng_state,
    save_checkpoint,
    set_rng_state,
)
from biped_slope_env.training.config import load_config

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "configs" / "smoke.yaml"
SMOKE_STEPS = 384  # smoke.yaml: 3 rollouts of 2 envs x 64 steps


def cli(*args, cwd, timeout=180):
    return subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=cwd,
    )


def vecnormalize_count(path) -> float:
    with open(path, "rb") as f:
        return float(pickle.load(f).obs_rms.count)


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("train")
    r = cli("train", "--config", SMOKE, "--runs-dir", tmp / "runs", "--run-name", "smoke", cwd=tmp)
    assert r.returncode == 0, r.stderr
    return tmp / "runs" / "smoke"


def test_smoke_run_writes_the_run_folder(smoke_run):
    for name in ("config.yaml", "command.txt", "meta.json", "model.zip", "vecnormalize.pkl", "progress.json"):
        assert (smoke_run / name).is_file(), name
    # The resolved config is the loaded file with every default filled in.
    import yaml

    assert yaml.safe_load((smoke_run / "config.yaml").read_text()) == load_config(SMOKE)
    cmd = (smoke_run / "command.txt").read_text()
    assert "train --config" in cmd and "\tstart\t" in cmd
    meta = json.loads((smoke_run / "meta.json").read_text())
    assert meta["env_id"] == "BipedSlopeResidual-v0" and meta["env_kwargs"]["base_policy"] == "hold"
    assert meta["steps"] == SMOKE_STEPS and meta["wall_s"] > 0 and meta["train_episodes"] >= 2
    ckpt = latest_checkpoint(smoke_run)
    assert ckpt.step == SMOKE_STEPS
    # TensorBoard: the reward terms, success rate, distance and slope of the finished episodes.
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    (events,) = (smoke_run / "tb").glob("PPO_1/events.*")
    acc = EventAccumulator(str(events))
    acc.Reload()
    tags = set(acc.Tags()["scalars"])
    for tag in ("reward/forward", "reward/healthy", "reward/ctrl", "episode/success_rate"):
        assert tag in tags, tag
    assert "episode/distance" in tags and "episode/slope_deg" in tags


def test_saved_model_reloads_and_predicts(smoke_run):
    from biped_slope_env.training.saved_policy import SavedPolicy

    policy = SavedPolicy(smoke_run)
    env = policy.make_env()
    obs, _ = env.reset(seed=0)
    a1, _ = policy.predict(obs)
    a2, _ = policy.predict(obs)
    assert a1.shape == (6,) and np.array_equal(a1, a2) and np.all(np.abs(a1) <= 1)
    batch, _ = policy.predict(np.stack([obs, obs]))
    assert batch.shape == (2, 6) and np.allclose(batch[0], a1, atol=1e-6)
    obs, r, term, trunc, info = env.step(a1)
    assert np.array_equal(info["residual"], np.clip(a1, -1, 1))
    env.close()
    # A checkpoint file loads too (its statistics and the run's meta found beside it).
    ckpt = latest_checkpoint(smoke_run)
    assert SavedPolicy(ckpt.model_path).vec_normalize.obs_rms.count == pytest.approx(
        policy.vec_normalize.obs_rms.count
    )


def test_evaluate_runs_a_trained_model(smoke_run, tmp_path):
    from biped_slope_env.experiments.evaluate import evaluate

    out = tmp_path / "ev.json"
    evaluate(str(smoke_run), slopes=[0.0], episodes=1, seconds=0.3, json_path=out)
    (ep,) = json.loads(out.read_text())["episodes"]
    assert ep["policy"] == str(smoke_run) and ep["steps"] == 30 and ep["end_reason"] == "time_limit"


def test_zero_initialised_actor_starts_at_the_base_controller(tmp_path):
    """With zero_init_actor, the deterministic residual is exactly 0: the run starts at the base."""
    from biped_slope_env.training.ppo import build_model, make_vec_env

    cfg = load_config(SMOKE, ["vec_env=dummy", "n_envs=1", "hyperparameters.batch_size=32"])
    saved = rng_state()
    venv = make_vec_env(cfg)
    try:
        model, venv = build_model(cfg, tmp_path, venv)
        obs = venv.reset()
        action, _ = model.predict(obs, deterministic=True)
        assert np.array_equal(action, np.zeros((1, 6)))
        assert model.policy.log_std.detach().numpy() == pytest.approx(np.full(6, -2.0))
    finally:
        venv.close()
        set_rng_state(saved)


def test_init_from_starts_a_new_run_from_a_saved_model(smoke_run, tmp_path):
    """init_from: the new run's policy weights and observation statistics are the saved model's; another
    network shape is a ConfigError that names the key."""
    from stable_baselines3 import PPO

    from biped_slope_env.training.config import ConfigError
    from biped_slope_env.training.ppo import build_model, make_vec_env

    over = ["vec_env=dummy", "n_envs=1", "hyperparameters.batch_size=32", "zero_init_actor=false"]
    cfg = load_config(SMOKE, [*over, f"init_from={smoke_run}"])
    saved_rng = rng_state()
    venv = make_vec_env(cfg)
    try:
        model, venv = build_model(cfg, tmp_path, venv)
        want = PPO.load(smoke_run / "model.zip").policy.state_dict()
        got = model.policy.state_dict()
        assert set(got) == set(want)
        for k in want:
            assert np.array_equal(got[k].numpy(), want[k].numpy()), k
        with open(smoke_run / "vecnormalize.pkl", "rb") as f:
            stats = pickle.load(f)
        assert np.array_equal(venv.obs_rms.mean, stats.obs_rms.mean)
        assert venv.obs_rms.count == stats.obs_rms.count and model.num_timesteps == 0
    finally:
        venv.close()
    wide = load_config(SMOKE, [*over, f"init_from={smoke_run}", "policy_kwargs.net_arch=[32]"])
    venv = make_vec_env(wide)
    try:
        with pytest.raises(ConfigError, match="init_from.*another policy shape"):
            build_model(wide, tmp_path, venv)
    finally:
        venv.close()
        set_rng_state(saved_rng)


def test_resume_continues_the_step_count(smoke_run, tmp_path):
    run = tmp_path / "runs" / "r"
    shutil.copytree(smoke_run, run)
    ckpt = latest_checkpoint(run)
    count0 = vecnormalize_count(ckpt.vecnormalize_path)
    # vec_env=threaded: the same envs in one process, physics in threads (resuming may change how envs run).
    r = cli(
        "train",
        "--resume",
        "r",
        "--runs-dir",
        tmp_path / "runs",
        f"n_timesteps={SMOKE_STEPS + 128}",
        "vec_env=threaded",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert f"resuming at step {SMOKE_STEPS}" in r.stdout
    meta = json.loads((run / "meta.json").read_text())
    assert meta["steps"] == SMOKE_STEPS + 128
    from stable_baselines3 import PPO

    assert PPO.load(run / "model.zip").num_timesteps == SMOKE_STEPS + 128
    lines = (run / "command.txt").read_text().splitlines()
    assert len(lines) == 2 and f"resume from step {SMOKE_STEPS}" in lines[1]
    # VecNormalize statistics carried over: the count grows by one reset (2 envs) and 128 steps.
    assert vecnormalize_count(run / "vecnormalize.pkl") == pytest.approx(count0 + 2 + 128)
    # TensorBoard continues the same run's curves.
    assert sorted(p.name for p in (run / "tb").iterdir()) == ["PPO_1"]


def test_resume_refuses_to_change_the_run_definition(smoke_run, tmp_path):
    run = tmp_path / "runs" / "r"
    shutil.copytree(smoke_run, run)
    r = cli("train", "--resume", run, "hyperparameters.n_steps=32", cwd=tmp_path)
    assert r.returncode == 2 and "hyperparameters.n_steps" in r.stderr and "Traceback" not in r.stderr
    r = cli("train", "--resume", tmp_path / "nowhere", cwd=tmp_path)
    assert r.returncode == 2 and "nowhere" in r.stderr


def test_resume_restores_rng_states_and_statistics(smoke_run):
    from biped_slope_env.training.ppo import build_model, make_vec_env

    ckpt = latest_checkpoint(smoke_run)
    cfg = load_config(SMOKE, ["vec_env=dummy"])
    saved = rng_state()
    venv = make_vec_env(cfg)
    try:
        model, venv = build_model(cfg, smoke_run, venv, ckpt)
        assert rng_state() == ckpt.state["rng"]
        assert model.num_timesteps == ckpt.step
        assert venv.obs_rms.count == vecnormalize_count(ckpt.vecnormalize_path)
        assert venv.training
    finally:
        venv.close()
        set_rng_state(saved)


def test_sigkill_then_resume_loses_at_most_one_checkpoint_interval(tmp_path):
    interval = 256  # two rollouts of 128 steps
    runs = tmp_path / "runs"
    run = runs / "k"
    log = open(tmp_path / "train.log", "w")
    proc = subprocess.Popen(
        [sys.executable, "-m", "biped_slope_env.cli", "train", "--config", str(SMOKE), "n_timesteps=1000000"]
        + [f"checkpoint_freq={interval}", "--runs-dir", str(runs), "--run-name", "k"],
        cwd=tmp_path,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 120
        while True:  # kill between two checkpoints, after at least two of them
            assert proc.poll() is None, (tmp_path / "train.log").read_text()
            assert time.monotonic() < deadline, "training made no progress"
            time.sleep(0.05)
            try:
                step = json.loads((run / "progress.json").read_text())["step"]
            except (OSError, ValueError):
                continue
            if step >= 2 * interval and step % interval != 0:
                break
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
        try:  # the env workers of the killed run (same session) exit on EOF; make sure
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        log.close()
    killed_at = json.loads((run / "progress.json").read_text())["step"]
    ckpt = latest_checkpoint(run)
    assert ckpt is not None and ckpt.step % interval == 0
    assert 0 <= killed_at - ckpt.step < interval
    count0 = vecnormalize_count(ckpt.vecnormalize_path)

    r = cli("train", "--resume", run, f"n_timesteps={ckpt.step + 128}", "vec_env=dummy", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert f"resuming at step {ckpt.step} " in r.stdout
    meta = json.loads((run / "meta.json").read_text())
    assert meta["steps"] == ckpt.step + 128
    assert vecnormalize_count(run / "vecnormalize.pkl") == pytest.approx(count0 + 2 + 128)
    assert f"resume from step {ckpt.step}" in (run / "command.txt").read_text().splitlines()[-1]


# --- atomic checkpoint writes -----------------------------------------------------------------------
class _FakeModel:
    def __init__(self, payload: bytes):
        self.payload = payload

    def save(self, f):
        f.write(self.payload)


def test_checkpoint_writes_are_atomic(tmp_path, monkeypatch):
    first = save_checkpoint(tmp_path, _FakeModel(b"model-1"), {"stats": 1}, 100, extra={"wall_s": 1.0})
    assert latest_checkpoint(tmp_path).step == 100
    # A write killed half way (here: the rename of the second checkpoint's model file never happens).
    real_replace = os.replace
    calls = {"n": 0}

    def dying_replace(src, dst):
        calls["n"] += 1
        if calls["n"] == 1:
            raise KeyboardInterrupt("killed")
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", dying_replace)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(tmp_path, _FakeModel(b"model-2"), {"stats": 2}, 200)
    monkeypatch.setattr(os, "replace", real_replace)
    got = latest_checkpoint(tmp_path)
    assert got.step == 100 and got.model_path.read_bytes() == b"model-1"
    assert json.loads((tmp_path / CKPT_DIR / LATEST).read_text())["step"] == 100
    assert not list((tmp_path / CKPT_DIR).glob(".*.tmp"))  # the temp file was removed
    assert first.state["wall_s"] == 1.0


def test_a_damaged_newest_checkpoint_falls_back_to_the_previous(tmp_path):
    save_checkpoint(tmp_path, _FakeModel(b"a"), {"s": 1}, 10)
    newest = save_checkpoint(tmp_path, _FakeModel(b"b" * 1000), {"s": 2}, 20)
    newest.model_path.write_bytes(b"b" * 10)  # truncated
    assert latest_checkpoint(tmp_path).step == 10
    (tmp_path / CKPT_DIR / LATEST).write_text("{ not json")  # a damaged pointer is not needed
    assert latest_checkpoint(tmp_path).step == 10


def test_old_checkpoints_are_pruned(tmp_path):
    for step in (1, 2, 3, 4, 5):
        save_checkpoint(tmp_path, _FakeModel(b"m"), {"s": step}, step, keep=2)
    names = sorted(p.name for p in (tmp_path / CKPT_DIR).iterdir())
    assert len(names) == 2 * 3 + 1 and all("00004" in n or "00005" in n or n == LATEST for n in names)


def test_rng_state_round_trips():
    import random

    import torch

    saved = rng_state()
    state = json.loads(json.dumps(rng_state()))
    expected = (random.random(), np.random.rand(), torch.rand(1).item())  # noqa: NPY002
    set_rng_state(state)
    assert (random.random(), np.random.rand(), torch.rand(1).item()) == expected  # noqa: NPY002
    set_rng_state(saved)


# --- curriculum ---------------------------------------------------------------------------------------
def test_curriculum_widens_with_success_and_keeps_its_state():
    from biped_slope_env.training.callbacks import CurriculumSchedule

    cur = CurriculumSchedule(5.0, 15.0, 0.0, 10.0, levels=4, success_threshold=0.75, window=4)
    assert cur.ranges() == ((-5.0, 5.0), (-0.0, 0.0))
    assert not any(cur.record(s) for s in (True, False, True, False))  # 50 %: stays
    # The window slides: [F, T, F, T] is 50 %, then [T, F, T, T] is 75 %: next level, window emptied.
    assert [cur.record(True) for _ in range(2)] == [False, True]
    assert cur.level == 1 and cur.ranges() == ((-7.5, 7.5), (-2.5, 2.5))
    again = CurriculumSchedule(5.0, 15.0, 0.0, 10.0, levels=4, success_threshold=0.75, window=4)
    again.load_state(json.loads(json.dumps(cur.state())))
    assert again.level == 1 and again.ranges() == cur.ranges()
    for _ in range(100):
        cur.record(True)
    assert cur.level == 4 and cur.ranges() == ((-15.0, 15.0), (-10.0, 10.0))


def test_export_writes_a_model_folder_with_its_readme(smoke_run, tmp_path):
    from biped_slope_env.training.run import export_model
    from biped_slope_env.training.saved_policy import SavedPolicy

    out = export_model(smoke_run, tmp_path / "models" / "residual")
    for name in ("model.zip", "vecnormalize.pkl", "meta.json", "config.yaml", "command.txt", "README.md"):
        assert (out / name).is_file(), name
    readme = (out / "README.md").read_text()
    meta = json.loads((out / "meta.json").read_text())
    assert f"| steps | {SMOKE_STEPS} |" in readme and f"{meta['wall_s']} s" in readme
    assert "biped-slope train --config" in readme
    assert SavedPolicy(out).env_id == "BipedSlopeResidual-v0"


def test_threaded_envs_train_the_same_model_as_subproc(smoke_run, tmp_path):
    # vec_env says how the envs run, not what they compute: the smoke run (subproc) again on
    # ThreadedVecEnv gives the same weights, bit for bit.
    import torch
    from stable_baselines3 import PPO

    r = cli(
        "train",
        "--config",
        SMOKE,
        "--runs-dir",
        tmp_path / "runs",
        "--run-name",
        "threaded",
        "vec_env=threaded",
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    a = PPO.load(smoke_run / "model.zip").policy.state_dict()
    b = PPO.load(tmp_path / "runs" / "threaded" / "model.zip").policy.state_dict()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_training_runs_on_ramps_with_the_curriculum(tmp_path):
    """A residual config trains on ramps (env_kwargs.terrain=ramps, the curriculum on)."""
    over = ["env_kwargs.terrain=ramps", "curriculum.enabled=true", "n_timesteps=128", "vec_env=dummy"]
    r = cli(
        "train",
        "--config",
        SMOKE,
        "--runs-dir",
        tmp_path / "runs",
        "--run-name",
        "ramps",
        *over,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    meta = json.loads((tmp_path / "runs" / "ramps" / "meta.json").read_text())
    assert meta["env_kwargs"]["terrain"] == "ramps"
    assert load_config(ROOT / "configs" / "ppo_residual_ramps.yaml")["env_kwargs"]["terrain"] == "ramps"
