"""The named gaits: "paper" is the default GaitConfig, "fast" the search's winner (the policy cop_fast)."""

import numpy as np

from biped_slope_env.control.gait import GAITS, GaitConfig
from biped_slope_env.eval.runner import build_policy, run_episode


def test_named_gaits():
    assert GAITS["paper"] == GaitConfig()
    fast = GAITS["fast"]
    assert fast != GaitConfig() and fast.t_step_nominal < GaitConfig().t_step_nominal


def test_cop_fast_walks_faster_than_cop_on_flat_ground():
    speeds = {}
    for spec in ("cop", "cop_fast"):
        env, policy = build_policy(spec)
        rec = run_episode(env, policy, 0.0, 0.0, seed=0, steps=1000, success_distance=0.05)
        assert rec["success"], spec
        speeds[spec] = rec["mean_speed_mps"]
        env.close()
    assert speeds["cop_fast"] > 1.1 * speeds["cop"]
    assert np.isfinite(list(speeds.values())).all()
