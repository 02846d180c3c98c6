"""The policy registry: each kind's declared capabilities hold for the policy it builds, and the jobs'
names come from it."""

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env.errors import UsageError
from biped_slope_env.policies import registry
from biped_slope_env.policies.residual import BASE_POLICIES


@pytest.fixture(scope="module")
def env():
    e = gym.make("BipedSlope-v0")
    yield e
    e.close()


@pytest.mark.parametrize("name", registry.NAMED_POLICIES)
def test_declared_capabilities_hold(env, name):
    kind = registry.KINDS[name]
    policy = registry.make_policy(name, env)
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs)
    assert np.shape(action) == (6,) and np.all(np.isfinite(action))
    if kind.batched:
        batch, _ = policy.predict(np.stack([obs, obs, obs]))
        assert np.shape(batch) == (3, 6)
    assert hasattr(policy, "phase_features") == kind.residual_base
    if kind.gait_phase:  # the phase moves as the gait walks
        ids = set()
        for _ in range(200):
            obs, *_ = env.step(policy.predict(obs)[0])
            ids.add(int(round(float(np.asarray(policy.phase_features()).reshape(-1, 3)[0, 2]))))
        assert len(ids) > 1


def test_names_filter_by_capability():
    assert registry.names(residual_base=True) == BASE_POLICIES == ("cop", "cop_fast", "hold")
    assert set(registry.names(gait_phase=True)) == {"cop", "cop_fast"}
    assert "saved" not in registry.NAMED_POLICIES
    with pytest.raises(TypeError, match="no policy capability 'walks'.*residual_base"):
        registry.names(walks=True)


def test_random_policy_is_seeded(env):
    obs, _ = env.reset(seed=0)
    a = registry.make_policy("random", env, seed=3).predict(np.stack([obs, obs]))[0]
    b = registry.make_policy("random", env, seed=3).predict(np.stack([obs, obs]))[0]
    assert np.array_equal(a, b) and a.shape == (2, 6) and np.all(np.abs(a) <= 1)


def test_resolve_gives_a_value_for_every_spec(tmp_path):
    assert registry.resolve("cop") == registry.PolicySpec("cop")
    spec = registry.resolve("residual")
    assert spec.kind.saved and spec.path == "models/residual" and registry.resolve(spec) is spec
    with pytest.raises(UsageError, match="policy must be one of .*'random'.*'dynamic'"):
        registry.resolve(str(tmp_path / "nope"))


def test_every_shipped_model_names_its_training_command():
    for name, m in registry.SHIPPED.items():
        assert m.train.startswith("biped-slope train --config configs/") and m.folder in m.train, name
        assert name in registry.DEFAULT_POLICIES.split(",")


def test_balance_tracks_its_reference_cop():
    """The kind "balance" (eqs. (2)-(4)) moves the lateral CoP to P_d in double support (P = -cop_y)."""
    env = gym.make("BipedSlope-v0")
    policy = registry.make_policy("balance", env, reference=0.02)
    obs, _ = env.reset(seed=0, options={"slope_deg": 0.0})
    cop = []
    for _ in range(300):
        obs, _, terminated, truncated, info = env.step(policy.predict(obs)[0])
        assert not (terminated or truncated)
        cop.append(-info["cop"][1])
    env.close()
    assert abs(np.mean(cop[-50:]) - 0.02) < 0.004 and abs(np.mean(cop[:5]) - 0.02) > 0.01
    with pytest.raises(ValueError, match="one env"):
        policy.predict(np.zeros((2, obs.shape[0])))
