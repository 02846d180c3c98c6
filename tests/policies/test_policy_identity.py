"""Bit-identity of the walking controller and the residual wrapper against a stored reference.

``tests/data/reference_policies.npz`` was recorded before ``CoPWalkingPolicy.predict`` and
``ResidualAction`` were optimised for speed; every later change to them must reproduce it bit for bit.
It stores the MuJoCo and NumPy releases it was recorded on; on other releases these tests skip and say
so (see ``golden.py``). Regenerate it (only for a deliberate change of behaviour or of release, and say
why in the commit) with::

    python tests/policies/test_policy_identity.py
"""

from __future__ import annotations

from pathlib import Path

import golden
import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.sim.randomization import DEFAULT_RANGES

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "reference_policies.npz"
STEPS = 400

# (name, seed, env id, env kwargs, reset options, residual amplitude)
CASES = [
    ("cop_flat", 0, "BipedSlope-v0", {}, {"slope_deg": 0.0, "cross_slope_deg": 0.0}, None),
    ("cop_up5_cross3", 1, "BipedSlope-v0", {}, {"slope_deg": 5.0, "cross_slope_deg": 3.0}, None),
    ("cop_randomised", 2, "BipedSlope-v0", {"randomization": DEFAULT_RANGES}, {"slope_deg": -5.0}, None),
    ("residual_down5", 3, "BipedSlopeResidual-v0", {"residual_scale": 0.5}, {"slope_deg": -5.0}, 0.3),
    ("residual_clipped", 4, "BipedSlopeResidual-v0", {"residual_scale": 1.0}, None, 1.5),
]


def rollout(seed, env_id, kwargs, options, amp, steps=STEPS) -> dict[str, np.ndarray]:
    """One seeded run (reset on termination): observations, actions and, for the residual, its info."""
    env = gym.make(env_id, **kwargs)
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed, options=options)
    out = {"obs": [], "action": [], "base_action": [], "phase_features": []}
    policy = None if amp is not None else CoPWalkingPolicy(env)
    start = True
    for _ in range(steps):
        if policy is None:
            action = rng.uniform(-amp, amp, 6).astype(np.float32)
        else:
            action, _ = policy.predict(obs, episode_start=np.array([start]), deterministic=True)
        obs, _, term, trunc, info = env.step(action)
        out["obs"].append(np.asarray(obs, dtype=np.float64).copy())
        out["action"].append(np.asarray(action, dtype=np.float64).copy())
        if policy is None:
            out["base_action"].append(info["base_action"].copy())
            out["phase_features"].append(info["phase_features"].copy())
        start = term or trunc
        if start:
            obs, info = env.reset()
    env.close()
    return {k: np.array(v) for k, v in out.items() if v}


def batched_rollout(steps=200) -> dict[str, np.ndarray]:
    """Two controllers in one batched predict (one row each), on two envs."""
    envs = [gym.make("BipedSlope-v0") for _ in range(2)]
    policy = CoPWalkingPolicy(envs[0])
    obs = np.stack([e.reset(seed=10 + i, options={"slope_deg": 4.0 * i})[0] for i, e in enumerate(envs)])
    starts = np.array([True, True])
    actions = []
    for _ in range(steps):
        a, _ = policy.predict(obs, episode_start=starts)
        actions.append(a.astype(np.float64))
        for i, e in enumerate(envs):
            o, _, term, trunc, _ = e.step(a[i])
            starts[i] = term or trunc
            obs[i] = e.reset()[0] if starts[i] else o
    return {"action": np.array(actions)}


def _all() -> dict[str, np.ndarray]:
    ref = {}
    for name, seed, env_id, kwargs, options, amp in CASES:
        for k, v in rollout(seed, env_id, kwargs, options, amp).items():
            ref[f"{name}/{k}"] = v
    for k, v in batched_rollout().items():
        ref[f"batched/{k}"] = v
    return ref


@pytest.fixture(scope="module")
def reference():
    return golden.load(REFERENCE, "python tests/policies/test_policy_identity.py")


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_policy_trajectory_is_bit_identical(case, reference):
    name, seed, env_id, kwargs, options, amp = case
    got = rollout(seed, env_id, kwargs, options, amp)
    for k, v in got.items():
        want = reference[f"{name}/{k}"]
        assert np.array_equal(v, want), f"{name}/{k}: {golden.first_difference(v, want)}"


def test_batched_predict_is_bit_identical(reference):
    got, want = batched_rollout()["action"], reference["batched/action"]
    assert np.array_equal(got, want), f"batched/action: {golden.first_difference(got, want)}"


if __name__ == "__main__":
    golden.save(REFERENCE, _all())
    print(f"wrote {REFERENCE}")
