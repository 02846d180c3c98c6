"""The shipped learned dynamic gait (models/dynamic, BipedSlopeLoco-v2): it loads the plain SB3 way into
gym.make("BipedSlopeLoco-v2") with the env's defaults, and walks faster than the analytic gait."""

from pathlib import Path

import gymnasium as gym
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

import biped_slope_env  # noqa: F401
from biped_slope_env.eval.runner import run_tasks
from biped_slope_env.policies.registry import SHIPPED_MODELS
from biped_slope_env.training.saved_policy import SavedPolicy

ROOT = Path(__file__).resolve().parents[2]
DYNAMIC = ROOT / SHIPPED_MODELS["dynamic"]
shipped = pytest.mark.skipif(
    not (DYNAMIC / "model.zip").is_file(), reason="models/dynamic is not shipped here"
)


@shipped
def test_loads_the_plain_sb3_way_in_the_default_env():
    model = PPO.load(DYNAMIC / "model.zip", device="cpu")
    venv = VecNormalize.load(
        str(DYNAMIC / "vecnormalize.pkl"), DummyVecEnv([lambda: gym.make("BipedSlopeLoco-v2")])
    )
    venv.training, venv.norm_reward = False, False
    assert venv.observation_space == model.observation_space
    venv.seed(0)
    obs = venv.reset()
    for _ in range(300):  # 3 s
        action, _ = model.predict(obs, deterministic=True)
        obs, _, done, info = venv.step(action)
        assert not done[0]
    assert info[0]["distance"] > 0.15
    assert SavedPolicy(DYNAMIC).env_id == "BipedSlopeLoco-v2"


@shipped
def test_walks_faster_than_the_analytic_gait_on_flat_ground():
    records = run_tasks(
        [(str(DYNAMIC), 0.0, 0.0, 0), ("cop", 0.0, 0.0, 0)], seconds=10.0, success_distance=0.0, workers=1
    )
    dynamic, cop = records
    assert not dynamic["fell"] and not cop["fell"]
    assert dynamic["distance_m"] > 3 * cop["distance_m"] > 0.05


@shipped
def test_on_ramps_the_standing_pose_follows_the_floor_over_a_kink():
    # Up 4 deg for 0.3 m, then down 4 deg: once the ankles pass the kink, q_stand's ankle pitch is the
    # descent's standing pose (+4 deg), 8 deg above the climb's, and the rest of the pose is unchanged.
    import math

    import numpy as np

    from biped_slope_env.envs.floor import stance_axes
    from biped_slope_env.eval.runner import build_policy

    env, policy = build_policy(str(DYNAMIC), {"terrain": "ramps", "command_speed_mps": 0.25})
    options = {"profile": [[0.3, 4.0], [10.0, -4.0]], "cross_slope_deg": 0.0}
    obs, _ = env.reset(seed=0, options=options)
    u = env.unwrapped
    start = list(u.servo.q_stand)
    assert start == pytest.approx(stance_axes(math.radians(4.0), 0.0), abs=1e-6)
    for _ in range(300):
        action, _ = policy.predict(obs, deterministic=True)
        obs, _, terminated, _, _ = env.step(action)
        assert not terminated
    assert u.floor.segment == 1
    moved = np.array(u.servo.q_stand) - np.array(start)
    assert moved == pytest.approx([0.0, 0.0, math.radians(8.0), 0.0, math.radians(8.0), 0.0], abs=1e-12)
