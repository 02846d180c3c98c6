"""The per-env curriculum (wrappers.CommandCurriculum): an env climbs on its own success, falls back on
its own falls or short walks, draws within its level's ranges, sends a share to random levels, is
reproducible by seed; the training config that uses it validates, trains and resumes its levels."""

import json

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.envs.biped_slope_gait_v0 import ACTION_DIM
from biped_slope_env.training.config import ConfigError, load_config
from biped_slope_env.wrappers.curriculum import CommandCurriculum

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


def _env(steps=40, **kwargs):
    env = gym.make("BipedSlopeGait-v0", command_speed_range=(0.0, 0.1), max_episode_steps=steps, **kwargs)
    return env


def _episode(env, seed):
    obs, info = env.reset(seed=seed)
    while True:
        obs, _, term, trunc, step_info = env.step(np.zeros(ACTION_DIM))
        if term or trunc:
            return info, step_info


def test_levels_span_slope_cross_slope_and_command():
    cur = CommandCurriculum(
        _env(),
        levels=5,
        slope_start_deg=2,
        slope_max_deg=10,
        cross_start_deg=0,
        cross_max_deg=4,
        command_min_mps=0.01,
        command_start_mps=0.03,
        command_max_mps=0.07,
        random_share=0.0,
    )
    assert cur.level_ranges(0) == (2.0, 0.0, (0.01, 0.03))
    assert cur.level_ranges(4) == (10.0, 4.0, (0.01, pytest.approx(0.07)))
    s, c, (lo, hi) = cur.level_ranges(2)
    assert (s, c) == (6.0, 2.0) and hi == pytest.approx(0.05)
    cur.set_curriculum_level(2)
    for seed in range(10):
        info = cur.reset(seed=seed)[1]
        assert abs(info["slope_deg"]) <= 6.0 + 1e-9 and abs(info["cross_slope_deg"]) <= 2.0 + 1e-9
        assert 0.01 <= info["command_speed_mps"] <= 0.05 and info["curriculum_level"] == 2


def test_promoted_on_success_demoted_on_a_fall_or_a_short_walk():
    # A command the gait easily walks (0.5 cm/s, 2.5-s episodes): every full episode promotes.
    cur = CommandCurriculum(
        _env(steps=250),
        levels=4,
        command_min_mps=0.005,
        command_start_mps=0.005,
        command_max_mps=0.005,
        random_share=0.0,
        slope_start_deg=0,
        slope_max_deg=0,
    )
    for k in range(1, 6):
        _episode(cur, k)
        assert cur.curriculum_level == min(k, 3)
    # Falls (a tiny tilt limit) demote, one level per episode
    falls = CommandCurriculum(_env(max_tilt_deg=0.2), levels=4, random_share=0.0)
    falls.set_curriculum_level(3)
    _, end = _episode(falls, 0)
    assert end["termination_reason"] is not None and falls.curriculum_level == 2
    # A command far past what the gait walks (10 cm/s): short walks demote
    short = CommandCurriculum(
        _env(steps=250),
        levels=4,
        command_min_mps=0.1,
        command_start_mps=0.1,
        command_max_mps=0.1,
        random_share=0.0,
    )
    short.set_curriculum_level(2)
    _episode(short, 0)
    assert short.curriculum_level == 1


def test_random_share_goes_to_random_levels_without_moving_the_env():
    cur = CommandCurriculum(
        _env(), levels=10, random_share=1.0, command_min_mps=0.0, command_start_mps=0.0, command_max_mps=0.0
    )
    seen = {cur.reset(seed=s)[1]["curriculum_level"] for s in range(30)}
    assert len(seen) > 5
    _episode(cur, 0)
    assert cur.curriculum_level == 0


def test_draws_are_reproducible_by_seed():
    a = CommandCurriculum(_env(), levels=3)
    b = CommandCurriculum(_env(), levels=3)
    for s in (0, 5, 9):
        ia, ib = a.reset(seed=s)[1], b.reset(seed=s)[1]
        assert (ia["slope_deg"], ia["command_speed_mps"]) == (ib["slope_deg"], ib["command_speed_mps"])


def test_needs_a_commanded_env_and_sane_arguments():
    with pytest.raises(ValueError, match="command_speed_range"):
        CommandCurriculum(gym.make("BipedSlopeGait-v0"))
    with pytest.raises(ValueError, match="demote_ratio"):
        CommandCurriculum(_env(), promote_ratio=0.3, demote_ratio=0.5)
    with pytest.raises(ValueError, match="levels"):
        CommandCurriculum(_env(), levels=0)


def test_per_env_mode_needs_the_gait_env_with_a_command(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("env_id: BipedSlopeGait-v0\ncurriculum: {enabled: true, mode: per_env}\n")
    with pytest.raises(ConfigError, match="command_speed_range"):
        load_config(p)
    p.write_text("env_id: BipedSlopeGait-v0\npolicy_kwargs: {critic_only: [wind]}\n")
    with pytest.raises(ConfigError, match="critic_only"):
        load_config(p)
    cfg = load_config(ROOT / "configs" / "ppo_gait.yaml")
    assert cfg["curriculum"]["mode"] == "per_env" and cfg["policy_kwargs"]["critic_only"]


def test_the_gait_config_trains_logs_its_levels_and_resumes_them(tmp_path):
    import subprocess
    import sys

    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from biped_slope_env.training.saved_policy import SavedPolicy

    over = [
        "n_envs=2",
        "hyperparameters.n_steps=64",
        "hyperparameters.batch_size=64",
        "vec_env=dummy",
        "n_timesteps=256",
        "checkpoint_freq=128",
        "progress_bar=false",
        "max_episode_steps=60",
    ]

    def cli(*args):
        r = subprocess.run(
            [sys.executable, "-m", "biped_slope_env.cli", *map(str, args)],
            capture_output=True,
            text=True,
            timeout=300,
            cwd=tmp_path,
        )
        assert r.returncode == 0, r.stderr
        return r

    cli(
        "train",
        "--config",
        ROOT / "configs" / "ppo_gait.yaml",
        "--runs-dir",
        tmp_path,
        "--run-name",
        "g",
        *over,
    )
    run = tmp_path / "g"
    state = json.loads(sorted((run / "checkpoints").glob("ckpt_*.json"))[-1].read_text())
    levels = state["extra"]["curriculum_levels"] if "extra" in state else state["curriculum_levels"]
    assert len(levels) == 2 and all(0 <= k < 10 for k in levels)
    tags = set()
    for f in (run / "tb").rglob("events.*"):
        acc = EventAccumulator(str(f))
        acc.Reload()
        tags |= set(acc.Tags()["scalars"])
    assert {"curriculum/level_mean", "curriculum/top_share", "episode/command_mps"} <= tags
    saved = SavedPolicy(run)
    assert type(saved.model.policy).__name__ == "AsymmetricActorCriticPolicy"
    cli("train", "--resume", run, "n_timesteps=384", "progress_bar=false")
    assert json.loads((run / "meta.json").read_text())["steps"] == 384


def test_on_ramps_the_level_bounds_the_segments_gradients():
    # The level's slope bound is the range of the segments' gradients (not one plane at a drawn slope), as
    # the slope curriculum's on ramps; the cross slope and the command are drawn as on the plane.
    env = gym.make("BipedSlopeLoco-v2", terrain="ramps", max_episode_steps=5)
    cur = CommandCurriculum(env, levels=3, slope_start_deg=4, slope_max_deg=20, random_share=0.0)
    cur.set_curriculum_level(2)
    plane_env = gym.make("BipedSlopeLoco-v2", max_episode_steps=5)
    plane = CommandCurriculum(plane_env, levels=3, slope_start_deg=4, slope_max_deg=20, random_share=0.0)
    plane.set_curriculum_level(2)
    gradients = []
    for seed in range(4):
        _, info = cur.reset(seed=seed)
        _, on_plane = plane.reset(seed=seed)
        profile = info["profile"]
        assert len(profile) > 1 and all(-20.0 <= g <= 20.0 for _, g in profile)
        gradients += [g for _, g in profile]
        # the same stream as on the plane: the cross slope and the command are the plane's draws
        assert info["cross_slope_deg"] == pytest.approx(on_plane["cross_slope_deg"])
        assert info["command_speed_mps"] == on_plane["command_speed_mps"]
    assert max(gradients) - min(gradients) > 20.0  # segments of many gradients, not one plane
