"""The privileged critic: the actor's output does not depend on the critic-only entries, the value does;
it trains, saves and loads as a plain PPO model; bad group names fail clearly."""

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3 import PPO

import biped_slope_env  # noqa: F401
from biped_slope_env.training.asymmetric import AsymmetricActorCriticPolicy, critic_only_indices


@pytest.fixture(scope="module")
def model_and_indices(tmp_path_factory):
    env = gym.make("BipedSlopeGait-v0", observe_slope=True, observe_randomization=True, max_episode_steps=64)
    idx = critic_only_indices(env.unwrapped.observation_groups(), ["slope", "randomization"])
    model = PPO(
        AsymmetricActorCriticPolicy,
        env,
        policy_kwargs={"critic_only": idx, "net_arch": {"pi": [16], "vf": [16]}},
        n_steps=64,
        batch_size=32,
        n_epochs=2,
        seed=0,
        device="cpu",
    )
    model.learn(128)
    return model, idx, env


def test_actor_is_blind_to_the_critic_only_entries_and_the_critic_is_not(model_and_indices):
    model, idx, env = model_and_indices
    assert idx == list(range(30, 32 + 44))
    obs = th.as_tensor(
        np.random.default_rng(0).normal(size=(5, env.observation_space.shape[0])), dtype=th.float32
    )
    moved = obs.clone()
    moved[:, idx] += 3.0
    p = model.policy
    with th.no_grad():
        assert th.equal(
            p.get_distribution(obs).distribution.mean, p.get_distribution(moved).distribution.mean
        )
        assert not th.equal(p.predict_values(obs), p.predict_values(moved))
        # and the actor does see the rest
        other = obs.clone()
        other[:, 0] += 3.0
        assert not th.equal(
            p.get_distribution(obs).distribution.mean, p.get_distribution(other).distribution.mean
        )
    # the training updated the critic's first layer on those entries, and the actor never uses them
    assert p.pi_features_extractor is not p.vf_features_extractor
    assert float(p.pi_features_extractor.mask[idx].abs().sum()) == 0.0


def test_saves_and_loads_with_its_mask(model_and_indices, tmp_path):
    model, idx, _ = model_and_indices
    model.save(tmp_path / "m.zip")
    loaded = PPO.load(tmp_path / "m.zip", device="cpu")
    assert isinstance(loaded.policy, AsymmetricActorCriticPolicy) and loaded.policy.critic_only == idx
    obs = np.random.default_rng(1).normal(size=(3, model.observation_space.shape[0])).astype(np.float32)
    assert np.array_equal(
        model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0]
    )


def test_bad_groups_and_indices_raise():
    groups = {"sensors": (0, 30), "phase": (30, 33), "slope": (33, 35)}
    with pytest.raises(ValueError, match="not in this env's observation"):
        critic_only_indices(groups, ["randomization"])
    with pytest.raises(ValueError, match="what the robot itself senses"):
        critic_only_indices(groups, ["sensors"])
    env = gym.make("BipedSlopeGait-v0")
    with pytest.raises(ValueError, match="outside the observation"):
        PPO(AsymmetricActorCriticPolicy, env, policy_kwargs={"critic_only": [999]}, device="cpu")
    with pytest.raises(ValueError, match="share_features_extractor=False"):
        PPO(
            AsymmetricActorCriticPolicy,
            env,
            policy_kwargs={"critic_only": [0], "share_features_extractor": True},
            device="cpu",
        )
