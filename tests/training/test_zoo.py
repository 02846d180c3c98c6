"""rl-baselines3-zoo as a client: configs/rl_zoo3/ppo.yml matches our configs and trains through the zoo."""

from __future__ import annotations

import ast
import importlib.util
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from stable_baselines3 import PPO

import biped_slope_env  # noqa: F401
from biped_slope_env.training.callbacks import CurriculumSchedule
from biped_slope_env.training.config import load_config

ROOT = Path(__file__).resolve().parents[2]
ZOO_FILE = ROOT / "configs" / "rl_zoo3" / "ppo.yml"
OURS = {"BipedSlopeResidual-v0": "ppo_residual.yaml", "BipedSlope-v0": "ppo_scratch.yaml"}
ACTIVATIONS = {"nn.Tanh": "tanh", "nn.ReLU": "relu", "nn.ELU": "elu", "nn.LeakyReLU": "leaky_relu"}


def _zoo() -> dict:
    return yaml.safe_load(ZOO_FILE.read_text())


def _policy_kwargs(expr: str) -> dict:
    """The zoo evaluates policy_kwargs with torch.nn in scope; read it without torch (names as strings)."""
    call = ast.parse(expr, mode="eval").body

    def value(node):
        if isinstance(node, ast.Call):  # dict(...)
            return {kw.arg: value(kw.value) for kw in node.keywords}
        if isinstance(node, ast.Attribute):  # nn.Tanh
            return ACTIVATIONS[f"{node.value.id}.{node.attr}"]
        return ast.literal_eval(node)

    return value(call)


@pytest.mark.parametrize("env_id", sorted(OURS))
def test_zoo_file_carries_our_config(env_id):
    zoo, ours = _zoo()[env_id], load_config(ROOT / "configs" / OURS[env_id])
    assert ours["env_id"] == env_id
    ppo_defaults = {
        k: p.default
        for k, p in inspect.signature(PPO.__init__).parameters.items()
        if p.default is not p.empty
    }
    for key, value in ours["hyperparameters"].items():
        got = zoo.get(key, ppo_defaults.get(key))  # a key the zoo file leaves out takes PPO's default
        assert got == value, f"{env_id}: {key} is {got!r} for the zoo, {value!r} in ours"
    assert zoo["n_envs"] == ours["n_envs"] and zoo["n_timesteps"] == ours["n_timesteps"]
    assert zoo["env_kwargs"] == ours["env_kwargs"]
    assert ast.literal_eval(zoo["normalize"]) == ours["normalize"]
    assert _policy_kwargs(zoo["policy_kwargs"]) == ours["policy_kwargs"]
    zero_init = zoo["policy"] == "biped_slope_env.training.zoo.ZeroInitActorPolicy"
    assert zero_init == ours["zero_init_actor"]
    (callback,) = zoo["callback"]
    kwargs = callback["biped_slope_env.training.zoo.CurriculumCallback"]
    assert kwargs.pop("success_speed") == ours["success_speed"]
    cur = dict(ours["curriculum"])
    assert cur.pop("enabled") is True and cur.pop("mode") == "global"  # the zoo runs the global schedule
    cur = {k: v for k, v in cur.items() if k in inspect.signature(CurriculumSchedule).parameters}
    assert kwargs == cur
    (wrapper,) = zoo["env_wrapper"]
    ranges = wrapper["biped_slope_env.wrappers.curriculum.SlopeCurriculum"]
    s, c = cur["slope_start_deg"], cur["cross_start_deg"]
    assert ranges == {"slope_range_deg": [-s, s], "cross_slope_range_deg": [-c, c]}


def test_zero_init_actor_policy_starts_at_the_base_action():
    from biped_slope_env.training.zoo import ZeroInitActorPolicy

    env = gym.make("BipedSlopeResidual-v0")
    model = PPO(ZeroInitActorPolicy, env, n_steps=64, batch_size=64, seed=0, device="cpu")
    assert not model.policy.action_net.weight.any() and not model.policy.action_net.bias.any()
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    np.testing.assert_array_equal(action, np.zeros(6, dtype=np.float32))


def test_zoo_trains_the_residual_a_few_hundred_steps(tmp_path):
    # Looked up, not imported: importing rl_zoo3 patches Gymnasium's TimeLimit in this process (its
    # gym_patches add info["TimeLimit.truncated"]), which every later test's gym.make would carry.
    if importlib.util.find_spec("rl_zoo3") is None:
        pytest.skip("rl_zoo3 is in the dev extra: pip install -e '.[dev]'")
    cmd = [
        sys.executable, "-m", "rl_zoo3.train", "--algo", "ppo", "--env", "BipedSlopeResidual-v0",
        "--gym-packages", "biped_slope_env", "--conf-file", str(ZOO_FILE), "-n", "512",
        "--num-threads", "1", "--eval-freq", "-1", "--seed", "0", "--log-folder", str(tmp_path / "logs"),
        "-params", "n_envs:2", "n_steps:128", "batch_size:128", "n_epochs:1",
    ]  # fmt: skip
    env = {**os.environ, "MUJOCO_GL": "egl"}
    r = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    run = tmp_path / "logs" / "ppo" / "BipedSlopeResidual-v0_1"
    assert (run / "BipedSlopeResidual-v0.zip").is_file()
    assert (run / "BipedSlopeResidual-v0" / "vecnormalize.pkl").is_file()
    assert "curriculum/" in r.stdout and re.search(r"total_timesteps\s*\|\s*512\b", r.stdout)
