"""A shipped model runs in the env its id makes with the defaults, loaded the plain SB3 way.

SB3 and rl-zoo3 users make the env from its id (``gym.make(id)``) and load ``model.zip`` with
``PPO.load`` and the statistics with ``VecNormalize.load``: no project code in between. Each shipped
model's recorded env kwargs must then be the id's defaults, except the training-only ones (the
randomisation it was trained under), and the model must walk there.
"""

import inspect
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

import biped_slope_env  # noqa: F401
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

ROOT = Path(__file__).resolve().parents[2]
# The env kwargs a model may have been trained with that do not change what it acts on.
# The start temperatures' range is a draw at reset, as the randomisation is (the actor observes no
# temperature).
TRAINING_ONLY = {"randomization", "randomization_share", "housing_temp_range_c"}
DEFAULT_ENV_MODELS = (
    "residual",
    "residual_rand",
    "scratch",
    "dynamic",
    "dynamic_seeds/seed0",
    "dynamic_seeds/seed2",
)


def _defaults(env_id: str) -> dict:
    """The keyword arguments ``gym.make(env_id)`` passes: the class's defaults under the registered
    kwargs, as the YAML and JSON records hold them (lists for tuples)."""
    sig = inspect.signature(type(gym.make(env_id).unwrapped).__init__)
    out = {k: p.default for k, p in sig.parameters.items() if p.default is not inspect.Parameter.empty}
    out.update(gym.spec(env_id).kwargs)
    return json.loads(json.dumps(out, default=str))


@pytest.mark.parametrize("name", DEFAULT_ENV_MODELS)
def test_a_shipped_models_env_kwargs_are_its_ids_defaults(name):
    meta = json.loads((ROOT / "models" / name / "meta.json").read_text())
    defaults = _defaults(meta["env_id"])
    differ = {
        k: (v, defaults.get(k, "<no such keyword>"))
        for k, v in meta["env_kwargs"].items()
        if k not in TRAINING_ONLY and defaults.get(k) != v
    }
    assert differ == {}, f"models/{name} was trained with {differ} (model, default)"


def _plain_sb3(name: str, env_id: str, slope: float, steps: int):
    folder = ROOT / "models" / name
    venv = DummyVecEnv([lambda: gym.make(env_id, slope_range_deg=(slope, slope), max_episode_steps=steps)])
    venv = VecNormalize.load(str(folder / "vecnormalize.pkl"), venv)
    venv.training, venv.norm_reward = False, False
    return PPO.load(str(folder / "model.zip"), env=venv, device="cpu"), venv


def _walks(act, venv, steps: int) -> bool:
    obs = venv.reset()
    for _ in range(steps):
        obs, _, done, info = venv.step(act(obs))
        if done[0]:
            return info[0].get("TimeLimit.truncated", False) and info[0]["termination_reason"] is None
    return True


@pytest.mark.parametrize("slope", [-8.0, 8.0])
def test_the_shipped_residual_walks_in_the_default_env_loaded_plainly(slope):
    # Unseen slopes (trained on -5...5 deg), 30 s: with the old default authority (0.3, 2.5x the model's)
    # it fell on every one of them.
    model, venv = _plain_sb3("residual", "BipedSlopeResidual-v0", slope, 3000)
    venv.seed(3)
    assert _walks(lambda o: model.predict(o, deterministic=True)[0], venv, 3000)
    cop_env = gym.make("BipedSlope-v0", slope_range_deg=(slope, slope), max_episode_steps=3000)
    cop = CoPWalkingPolicy(cop_env)
    obs, _ = cop_env.reset(seed=3)
    for k in range(3000):
        obs, _, term, trunc, _ = cop_env.step(cop.predict(obs, episode_start=[k == 0])[0])
        assert not term
        if trunc:
            break


def test_the_gait_envs_default_residual_authority_is_the_shipped_models():
    meta = json.loads((ROOT / "models" / "fast" / "meta.json").read_text())
    assert _defaults("BipedSlopeGait-v0")["residual_scale"] == meta["env_kwargs"]["residual_scale"]
    assert np.isclose(_defaults("BipedSlopeResidual-v0")["residual_scale"], 0.12)


@pytest.mark.slow
@pytest.mark.parametrize("slope", [-9.0, -8.5, -8.0, -7.0, 7.0, 8.0, 8.5, 9.0])
def test_the_shipped_residual_finishes_every_unseen_minute_the_analytic_gait_finishes(slope):
    # The contract in full: 60-s episodes on unseen slopes, the plain SB3 load into gym.make(id).
    model, venv = _plain_sb3("residual", "BipedSlopeResidual-v0", slope, 6000)
    venv.seed(0)
    assert _walks(lambda o: model.predict(o, deterministic=True)[0], venv, 6000)
