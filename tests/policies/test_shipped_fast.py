"""The shipped gait-modulating policy (models/fast): it loads, runs in its env, walks, and it is not the
analytic gait (the policy's output moves the gait)."""

from pathlib import Path

import numpy as np
import pytest

from biped_slope_env.eval.runner import run_tasks
from biped_slope_env.policies.registry import SEED_MODELS, resolve_policies
from biped_slope_env.training.saved_policy import SavedPolicy

ROOT = Path(__file__).resolve().parents[2]
FAST = ROOT / "models" / "fast"


def test_fast_is_a_default_policy_with_its_seeds():
    use, skipped = resolve_policies(["fast"], ROOT / "models" / "residual", ROOT / "models" / "scratch")
    assert use == [("fast", "models/fast")] or "fast" in skipped
    assert SEED_MODELS["fast"][0] == "models/fast" and len(SEED_MODELS["fast"]) >= 3


@pytest.mark.skipif(not (FAST / "model.zip").is_file(), reason="models/fast is not shipped in this tree")
def test_shipped_fast_model_loads_and_walks_faster_than_the_gait_on_flat_ground():
    """At its top command (the evaluation's default), on flat ground."""
    saved = SavedPolicy(FAST)
    assert saved.env_id == "BipedSlopeGait-v0"
    env = saved.make_env()
    assert env.observation_space.shape == saved.model.observation_space.shape
    assert env.action_space.shape == saved.model.action_space.shape == (11,)
    obs, _ = env.reset(seed=0)
    action, _ = saved.predict(obs)
    assert action.shape == (11,) and np.all(np.abs(action) <= 1.0) and np.any(action != 0.0)
    records = run_tasks(
        [(str(FAST), 0.0, 0.0, 3), ("cop", 0.0, 0.0, 3)], seconds=20.0, success_distance=0.0, workers=1
    )  # 20 s, the benchmark's episode: the learned gait's low-passed modulations take a few steps to act
    fast, cop = records
    assert not fast["fell"] and not cop["fell"]
    assert fast["distance_m"] > cop["distance_m"] > 0.05
