"""bench-speed: a smoke run with tiny sizes (every part runs, the JSON has its figures), bad input."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

from biped_slope_env.experiments.bench_speed import bench_speed

ROOT = Path(__file__).resolve().parents[2]
LOOP_FIELDS = (
    "loop_us",
    "env_step_us",
    "raw_mj_step_us",
    "raw_physics_steps_per_s",
    "physics_steps_per_s",
    "control_steps_per_s",
    "fraction_of_raw",
    "control_steps",
)


def _check_loop(name, r):
    assert isinstance(r, dict), f"{name}: {r}"
    for key in LOOP_FIELDS:
        assert r[key] > 0, f"{name}.{key} = {r[key]}"
    assert r["controller_us"] >= 0
    # The bare replay of the same states cannot take twice as long as the loop that includes it.
    assert r["fraction_of_raw"] < 2.0 and 0 < r["cpu_fraction_of_raw"] < 2.0
    assert math.isfinite(r["overhead_us"]) and math.isfinite(r["cpu_overhead_us"])
    assert r["physics_steps_per_s"] == pytest.approx(r["frame_skip"] * r["control_steps_per_s"])


def test_bench_speed_smoke(tmp_path):
    out, md = tmp_path / "bench.json", tmp_path / "bench.md"
    cmd = [sys.executable, "-m", "biped_slope_env.cli", "bench-speed", "--seconds", "0.02"]
    # fork: the workers start in a fraction of a second; a DummyVecEnv for PPO, for the same reason.
    cmd += [
        "--json",
        str(out),
        "--md",
        str(md),
        "--ppo-rollouts",
        "1",
        "--ppo-rounds",
        "2",
        "--start-method",
        "fork",
    ]
    for o in ("hyperparameters.n_steps=32", "hyperparameters.batch_size=32", "hyperparameters.n_epochs=1"):
        cmd += ["--ppo-override", o]
    cmd += ["--ppo-override", "vec_env=dummy"]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    res = json.loads(out.read_text())

    loops = res["loops"]
    for name in ("zero_action", "standing_hold", "walker2d_v5"):
        _check_loop(name, loops[name])
    assert loops["zero_action"]["frame_skip"] == 10 and loops["zero_action"]["control_hz"] == 100
    assert loops["walker2d_v5"]["frame_skip"] == 4
    for name in ("cop_walking", "cop_walking_ramps", "residual_sb3"):  # may be missing, then said so
        if isinstance(loops[name], str):
            assert loops[name].startswith("not available")
        else:
            _check_loop(name, loops[name])
    assert res["raw_mj_step_per_s"]["standing"] > 0
    cost = res["terrain_cost"]
    if isinstance(cost, dict):
        assert "ramps" in loops["cop_walking_ramps"]["what"]
        assert cost["loop_ratio"] == pytest.approx(cost["ramps"]["loop_us"] / cost["plane"]["loop_us"])

    for kind in ("subproc", "async"):
        w = res["workers"][kind]
        assert w["1"]["env_steps_per_s"] > 0 and w["2"]["env_steps_per_s"] > 0 and w["ratio_2_over_1"] > 0
        assert all(p > 0 for p in w["2"]["worker_peak_rss_mb"])
    vec = res["vector"]
    for case in ("zero_action", "cop_gait_in_env", "cop_gait_batched_predict", "zero_action_one_thread"):
        r = vec[case]
        assert isinstance(r, dict), f"{case}: {r}"
        assert r["n_envs"] == 16 and r["env_steps_per_s"] > 0 and r["raw_control_steps_per_s_one_thread"] > 0
        assert r["physical_limit_env_steps_per_s"] == pytest.approx(
            r["cores"] * r["raw_control_steps_per_s_one_thread"]
        )
        assert 0 < r["fraction_of_limit"] < 2.0 and 0 < r["cpu_fraction_of_limit"] < 2.0
        assert r["cpu_us_per_env_step"] > 0 and 0 < r["cores_in_use"] <= r["n_threads"] + 0.5
    assert vec["zero_action_one_thread"]["n_threads"] == 1 and vec["thread_scaling"] > 0
    # the base id's after-physics ran over the rows, except where the case turns them off
    assert vec["zero_action"]["rows"] is True and vec["zero_action"]["row_steps"] > 0
    assert vec["zero_action_env_after_physics"]["rows"] is False
    assert vec["zero_action_env_after_physics"]["row_steps"] == 0
    assert vec["cop_gait_in_env"]["row_steps"] > 0  # the residual env over rows too (ResidualRows)
    rows = res["rows_profile"]
    assert rows["n_envs"] == 16 and rows["rows_us"] > 0 and rows["env_after_physics_us"] > 0
    assert rows["rows_over_env"] > 0 and "over 16 rows" in md.read_text()
    for env_id, prof in res["phase_profile"].items():
        phases = prof["before_physics_us"], prof["physics_us"], prof["after_physics_us"]
        assert all(p > 0 for p in phases) and 0 < prof["python_share"] < 1, env_id
        assert prof["python_us"] == pytest.approx(prof["step_us"] - prof["physics_us"])
    assert set(res["phase_profile"]) == {"BipedSlope-v0", "BipedSlopeLoco-v0"}
    cop = res["cop_predict"]
    assert all(cop[str(n)]["vectorised_us"] > 0 and cop[str(n)]["per_row_us"] > 0 for n in (8, 16, 48, 128))
    runs = {"ppo": "env", "ppo_walker2d": "walker2d", "ppo_physics_only": "physics_only", "ppo_null": "null"}
    for name, peer in runs.items():
        ppo = res[name]
        env_id = "Walker2d-v5" if peer == "walker2d" else "BipedSlopeResidual-v0"
        assert ppo["peer"] == peer and ppo["env_id"] == env_id and ppo["env_steps"] == 32 * ppo["n_envs"]
        assert ppo["env_steps_per_s"] > 0 and ppo["wall_s"] > 0 and ppo["collect_env_steps_per_s"] > 0
        assert len(ppo["rounds_env_steps_per_s"]) == 2 and ppo["env_steps_per_s"] == max(
            ppo["rounds_env_steps_per_s"]
        )
    ceiling = res["targets"]["ppo_physics_only_over_walker2d"]
    assert ceiling["value"] == pytest.approx(
        res["ppo_physics_only"]["env_steps_per_s"] / res["ppo_walker2d"]["env_steps_per_s"]
    )
    assert res["memory"]["rss_mb_per_env"] > 0
    assert set(res["targets"]) == {
        "fraction_in_physics_with_cop_walking",
        "overhead_us_with_cop_walking",
        "worker_scaling_2_over_1_subproc",
        "ppo_env_steps_per_s",
        "vector_zero_action_fraction_of_limit",
        "vector_cop_gait_fraction_of_limit",
        "vector_thread_scaling_2_over_1",
        "ppo_residual_over_walker2d",
        "ppo_physics_only_over_walker2d",
    }
    scaling = res["targets"]["vector_thread_scaling_2_over_1"]
    assert scaling["value"] == vec["thread_scaling"] and scaling["target"] == 1.6
    text = re.sub(r" +", " ", md.read_text())  # the tables' cells without their padding
    assert "| zero_action | 100 |" in text and "walker2d_v5" in text and "| subproc |" in text
    assert "| zero_action | BipedSlope-v0 | zero |" in text and "| Walker2d-v5 | 8 envs DummyVecEnv |" in text
    assert "| cop_walking_ramps |" in text and "Terrain cost" in text
    assert "| BipedSlopeLoco-v0 |" in text and "by phase" in text
    assert "| BipedSlopeResidual-v0, physics only |" in text and "| null env |" in text
    assert "over that best fraction" in text and "zero_action " in text.split("over that best fraction")[1]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"seconds": 0}, "seconds"),
        ({"seconds": float("nan")}, "seconds"),
        ({"ppo_rollouts": 0}, "ppo_rollouts"),
        ({"ppo_rounds": 0}, "ppo_rounds"),
        ({"start_method": "thread"}, "start_method"),
    ],
)
def test_bench_speed_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        bench_speed(**kwargs)


def test_replay_physics_env_steps_the_recorded_states():
    """The PPO ceiling's env: the config env's spaces, zero observations, the time limit, and the
    physics of the states a walk visited (a step from recorded state k lands on state k + 1)."""
    import mujoco
    import numpy as np

    from biped_slope_env.experiments.bench_speed.measure import NullEnv, ReplayPhysicsEnv, walking_states
    from biped_slope_env.training.config import TrainConfig

    cfg = TrainConfig.load(ROOT / "configs" / "ppo_residual.yaml", ["max_episode_steps=5"])
    rec = walking_states(cfg, steps=20)
    assert rec["states"].shape[0] == 20 and rec["max_episode_steps"] == 5
    env = ReplayPhysicsEnv(rec, offset=3)
    assert env.observation_space.shape == (33,) and env.action_space.shape == (6,)
    obs, _ = env.reset(seed=0)
    assert not obs.any() and env.observation_space.contains(obs)
    for t in range(5):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert not obs.any() and reward == 0.0 and not terminated and truncated == (t == 4) and info == {}
    # the last step ran from recorded state 8 (offset 3, five steps) and landed on state 9
    after = np.empty(rec["states"].shape[1])
    mujoco.mj_getState(env.model, env.data, after, rec["spec"])
    qpos = slice(1, 1 + env.model.nq)  # the state's time, then qpos
    np.testing.assert_allclose(after[qpos], rec["states"][9][qpos], rtol=0, atol=1e-9)
    null = NullEnv(rec)
    null.reset()
    assert null.step(null.action_space.sample())[3] is False and null.data.time == 0.0
