"""Evaluation: the episode measurements against closed forms and the simulator; statistics; the CLI."""

import json
import math
import subprocess
import sys

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.eval.metrics import (
    DEFINITIONS,
    EpisodeMeter,
    actuator_coordinate_matrix,
    default_success_distance,
    support_margin,
)
from biped_slope_env.eval.runner import run_episode, run_tasks
from biped_slope_env.eval.stats import mean_interval, summarize, wilson_interval
from biped_slope_env.experiments.evaluate import evaluate
from biped_slope_env.policies import HoldPolicy
from biped_slope_env.policies.zero import ZeroPolicy

RECT = np.array([[0.1, 0.05], [-0.1, 0.05], [-0.1, -0.05], [0.1, -0.05]])


# --- geometry and statistics: closed forms -------------------------------------------------------
def test_support_margin_closed_forms():
    assert support_margin(np.zeros(2), RECT) == pytest.approx(0.05)
    assert support_margin(np.array([0.08, 0.0]), RECT) == pytest.approx(0.02)
    assert support_margin(np.array([0.13, 0.0]), RECT) == pytest.approx(-0.03)  # outside, beyond an edge
    assert support_margin(np.array([0.13, 0.09]), RECT) == pytest.approx(-0.05)  # outside a corner: 3-4-5
    # Points inside the hull do not change it; the order of the points does not matter.
    pts = np.vstack([RECT, [[0.0, 0.0], [0.05, 0.01]]])
    assert support_margin(np.array([0.0, 0.02]), pts[::-1]) == pytest.approx(0.03)
    # Two rectangles side by side: the hull bridges the gap between them.
    two = np.vstack([RECT + [0, 0.07], RECT - [0, 0.07]])
    assert support_margin(np.zeros(2), two) == pytest.approx(0.1)
    assert math.isnan(support_margin(np.zeros(2), np.array([[0, 0], [1, 0], [2, 0], [3, 0]])))


def test_wilson_and_t_intervals_closed_forms():
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-4)
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)
    m = mean_interval([1.0, 2.0, 3.0, None, float("nan")])
    half = 4.302652729911275 / math.sqrt(3)  # t(0.975, 2) * s / sqrt(n), s = 1
    assert m["n"] == 3 and m["mean"] == 2.0 and m["ci"] == pytest.approx([2 - half, 2 + half])
    assert mean_interval([4.0])["ci"] == [None, None]
    assert mean_interval([])["mean"] is None


def test_default_success_distance_scales_with_episode_length():
    assert default_success_distance(60.0) == pytest.approx(0.6)
    assert default_success_distance(20.0) == pytest.approx(0.2)


# --- measurements against the simulator ------------------------------------------------------------
def test_actuator_coordinates_are_the_encoder_angles():
    env = gym.make("BipedSlope-v0")
    obs, _ = env.reset(seed=0)
    base = env.unwrapped
    A = actuator_coordinate_matrix(base.model)
    rng = np.random.default_rng(0)
    for _ in range(20):
        obs, *_ = env.step(rng.uniform(-0.3, 0.3, 6))
    # The encoders (sensordata, computed at the start of the last substep) read the same coordinates.
    mujoco.mj_forward(base.model, base.data)
    assert np.allclose(A @ base.data.qpos, base.data.sensordata[:6], atol=1e-9)
    env.close()


class _Sine:
    """The joint hold plus a sine on every drive (positive and negative work, without a fall)."""

    def __init__(self):
        self.t, self.hold = 0, HoldPolicy()

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        self.t += 1
        hold, _ = self.hold.predict(obs, episode_start=[self.t == 1])
        return hold + 0.06 * np.sin(0.2 * self.t + np.arange(6)), state


def test_work_matches_a_fine_integration_of_actuator_power():
    """The meter's per-control-step work of each drive (positive, and absolute) vs the actuator power
    F v summed over the 1 ms physics steps of the same trajectory, drive by drive and step by step."""
    env = gym.make("BipedSlope-v0", max_episode_steps=10**6)
    env.reset(seed=1, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
    meter = EpisodeMeter(env)
    meter.start()
    ref = gym.make("BipedSlope-v0").unwrapped
    ref.reset(seed=1, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
    m, d = ref.model, ref.data
    A_vel = actuator_coordinate_matrix(m, velocity=True)
    pi, fine_pos, fine_abs = _Sine(), 0.0, 0.0
    obs = ref._get_obs()
    for _ in range(150):
        a, _ = pi.predict(obs)
        obs, _, term, _, info = env.step(a)
        meter.step(info)
        d.ctrl[:] = np.clip(a, -1, 1)
        w = np.zeros(m.nu)
        for _ in range(ref.frame_skip):
            v0 = A_vel @ d.qvel
            mujoco.mj_step(m, d)
            w += d.actuator_force * 0.5 * (v0 + A_vel @ d.qvel) * m.opt.timestep
        fine_pos += float(np.maximum(w, 0.0).sum())
        fine_abs += float(np.abs(w).sum())
        assert not term
    assert meter.work_abs > 0.2  # the test moves the joints a lot
    assert meter.work_pos == pytest.approx(fine_pos, rel=0.03)
    assert meter.work_abs == pytest.approx(fine_abs, rel=0.03)
    env.close()


def test_standing_on_flat_ground_figures():
    env = gym.make("BipedSlope-v0", max_episode_steps=10**6)
    rec = run_episode(env, HoldPolicy(env), 0.0, 0.0, seed=0, steps=100, success_distance=-0.01)
    # Double support, CoP under the middle: the nearest polygon edge is the cells' front/back line at
    # +-0.075 m from the ankles.
    assert rec["cop_margin_mean_m"] == pytest.approx(0.075, abs=0.003)
    assert rec["cop_margin_min_m"] <= rec["cop_margin_mean_m"]
    assert abs(rec["heading_drift_deg"]) < 0.1 and abs(rec["distance_m"]) < 1e-3
    assert rec["saturation_fraction"] == 0.0 and not rec["fell"] and rec["end_reason"] == "time_limit"
    assert rec["cost_of_transport"] is None  # it did not move
    assert rec["success"]  # no fall, and any distance counts here
    assert set(DEFINITIONS) - {"policy"} <= set(rec)  # the runner of a task adds the policy
    env.close()


def test_saturation_fall_and_heading():
    env = gym.make("BipedSlope-v0", max_episode_steps=10**6)

    class Full:
        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            return np.full(6, 3.0), state  # clipped to 1: every actuator saturated

    rec = run_episode(env, Full(), 0.0, 0.0, seed=0, steps=400, success_distance=0.0)
    assert rec["saturation_fraction"] == 1.0
    # Every drive at full voltage all along: at its current limit (the peak torque) wherever its joint
    # is held or slow, below it only while it moves fast (the envelope's back-EMF: 7 rad/s at the
    # hip); so RMS at most 1 of the peak, twice the continuous rating, and not far below. The windings
    # heat up from ambient, the hottest being the one the env reports at the end.
    rms = np.array(rec["rms_torque_normalised"])
    assert (rms <= 1.0 + 1e-9).all() and (rms > 0.85).all()
    assert rec["rms_torque_over_continuous"] == pytest.approx(2.0)
    assert (
        rec["winding_temp_max_c"] == pytest.approx(max(rec["winding_temp_end_c"]))
        and rec["winding_temp_max_c"] > 25.5
    )
    rec = run_episode(env, ZeroPolicy(), 8.0, 0.0, seed=0, steps=1000, success_distance=0.0)
    assert rec["fell"] and rec["end_reason"] in ("tilt", "height", "contact") and not rec["success"]
    assert rec["steps"] < 1000 and rec["duration_s"] == pytest.approx(rec["steps"] * 0.01)
    # Heading: turn the robot 10 degrees about the floor normal and read the drift.
    env.reset(seed=0, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
    meter = EpisodeMeter(env)
    meter.start()
    base = env.unwrapped
    q = base.data.qpos.copy()
    turn = np.zeros(4)
    mujoco.mju_axisAngle2Quat(turn, np.array([0.0, 0.0, 1.0]), math.radians(10.0))
    mujoco.mju_mulQuat(q[3:7], turn, q[3:7].copy())
    base.data.qpos[:] = q
    mujoco.mj_forward(base.model, base.data)
    assert meter.heading_drift_deg() == pytest.approx(10.0, abs=1e-6)
    env.close()


# --- the runner, summaries and the command ---------------------------------------------------------
def test_records_do_not_depend_on_the_number_of_workers():
    tasks = [("hold", 2.0, 0.0, 0), ("hold", -2.0, 3.0, 1), ("zero", 0.0, 0.0, 2)]
    one = run_tasks(tasks, seconds=0.3, success_distance=0.0, workers=1)
    two = run_tasks(tasks, seconds=0.3, success_distance=0.0, workers=2)
    assert one == two


def test_ramps_tasks_draw_or_set_their_profile():
    ramps = {"terrain": "ramps", "slope_range_deg": (-6.0, 6.0)}
    profile = [[0.3, 4.0], [1.0, -4.0]]
    tasks = [
        ("hold", None, 0.0, 0, ramps),  # a profile drawn from the env's kwargs and the seed
        ("hold", None, 2.0, 0, ramps, {"profile": profile, "cross_slope_deg": 2.0}),
        ("hold", 3.0, 0.0, 0),  # the plane: no profile in the record
    ]
    drawn, given, plane = run_tasks(tasks, seconds=0.2, success_distance=0.0)
    assert drawn["slope_deg"] is None and len(drawn["profile"]) > 1
    assert all(abs(g) <= 6.0 for _, g in drawn["profile"])
    assert given["profile"] == profile and given["cross_slope_deg"] == 2.0
    assert "profile" not in plane and plane["slope_deg"] == 3.0


def test_summary_counts():
    rows = [
        {"policy": "p", "slope_deg": 0.0, "cross_slope_deg": 0.0, "success": s, "fell": f, "end_reason": e}
        | {k: 1.0 for k in ("distance_m", "mean_speed_mps", "heading_drift_deg", "cop_margin_min_m")}
        | {
            k: 1.0
            for k in ("cop_margin_mean_m", "cop_margin_p05_m", "cost_of_transport", "saturation_fraction")
        }
        for s, f, e in [(True, False, "time_limit"), (False, True, "tilt"), (False, False, "time_limit")]
    ]
    (row,) = summarize(rows)
    assert row["n"] == 3 and row["successes"] == 1 and row["falls"] == 1
    assert row["success_ci"] == pytest.approx(list(wilson_interval(1, 3)))
    assert row["end_reasons"] == {"tilt": 1, "time_limit": 2}
    assert row["distance_m"]["mean"] == 1.0


def test_evaluate_writes_json_with_the_documented_fields(tmp_path):
    res = evaluate(
        "hold",
        slopes=[0.0, 4.0],
        cross_slopes=[0.0, -3.0],
        episodes=2,
        seconds=0.3,
        seed=5,
        json_path=tmp_path / "e.json",
        md_path=tmp_path / "e.md",
    )
    data = json.loads((tmp_path / "e.json").read_text())
    assert data == json.loads(json.dumps(res))
    assert len(data["episodes"]) == 2 * 2 * 2 and len(data["summary"]) == 4
    for ep in data["episodes"]:
        assert set(DEFINITIONS) <= set(ep)
        assert ep["seed"] in (5, 6) and ep["steps"] == 30
    assert {(r["slope_deg"], r["cross_slope_deg"]) for r in data["summary"]} == {
        (0.0, 0.0),
        (0.0, -3.0),
        (4.0, 0.0),
        (4.0, -3.0),
    }
    for key in ("success_rate", "success_ci", "fall_ci", "distance_m", "cost_of_transport"):
        assert key in data["summary"][0]
    assert data["meta"]["success_distance_m"] == pytest.approx(0.003)
    assert data["meta"]["definitions"] == DEFINITIONS
    md = (tmp_path / "e.md").read_text()
    assert "| slope [°] |" in md and md.count("\n| ") >= 5


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"policy": "magic"}, "policy"),
        ({"slopes": [45.0]}, "slopes"),
        ({"slopes": []}, "slopes"),
        ({"cross_slopes": [float("nan")]}, "cross_slopes"),
        ({"episodes": 0}, "episodes"),
        ({"seconds": -1.0}, "seconds"),
        ({"workers": 0}, "workers"),
        ({"backend": "gpu"}, "backend must be one of"),
        ({"backend": "process", "address": "auto"}, "needs the ray backend"),
        ({"randomization": ["frction"]}, "unknown randomization terms \\['frction'\\]"),
        ({"randomization": ["default", "friction"]}, "name no others"),
        ({"randomization": {"friction": [1.2, 0.5]}}, "low <= high"),
    ],
)
def test_evaluate_bad_arguments(kwargs, match):
    args = {"policy": "zero", "slopes": [0.0], "episodes": 1, "seconds": 0.1, **kwargs}
    with pytest.raises(ValueError, match=match):
        evaluate(**args)


def test_cli_evaluate(tmp_path):
    out = tmp_path / "z.json"
    args = ["evaluate", "--policy", "zero", "--slopes", "0", "--episodes", "1", "--seconds", "0.2"]
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args, "--json", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["episodes"][0]["policy"] == "zero"
    assert "success [95 % CI]" in r.stdout
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", "evaluate", "--policy", "nope", "--slopes", "0"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and "policy must be one of" in r.stderr


def test_evaluate_the_walking_gait_briefly():
    res = evaluate("cop", slopes=[0.0], episodes=1, seconds=2.0)
    (ep,) = res["episodes"]
    assert ep["steps"] == 200 and not ep["fell"]


def test_randomised_episodes_record_their_draw():
    """Each seed draws its own friction; the record keeps the draw, the nominal run keeps none."""
    from biped_slope_env.sim.randomization import DEFAULT_RANGES

    res = evaluate("hold", slopes=[0.0], episodes=2, seconds=0.1, randomization=["friction"])
    lo, hi = DEFAULT_RANGES["friction"]
    drawn = [ep["randomization"]["friction"] for ep in res["episodes"]]
    assert all(lo <= f <= hi for f in drawn) and drawn[0] != drawn[1]
    assert res["meta"]["randomization"] == {"friction": [lo, hi]}
    assert all(ep["friction_insufficient"] is False for ep in res["episodes"])  # mu >= 0.5 on flat ground
    again = evaluate("hold", slopes=[0.0], episodes=2, seconds=0.1, randomization="friction")
    assert [e["randomization"] for e in again["episodes"]] == [e["randomization"] for e in res["episodes"]]
    nominal = evaluate("hold", slopes=[0.0], episodes=1, seconds=0.1)
    assert nominal["episodes"][0]["randomization"] is None and nominal["meta"]["randomization"] is None
    everything = evaluate("hold", slopes=[0.0], episodes=1, seconds=0.1, randomization=["default"])
    draw = everything["episodes"][0]["randomization"]
    assert {"friction", "mass_scale", "motor_strength", "action_latency", "push_impulse"} <= set(draw)
    assert len(draw["mass_scale"]) == 5 and draw["mass_scale"] != [1.0] * 5


def test_evaluate_on_ramps(tmp_path):
    res = evaluate("hold", [0.0], episodes=2, seconds=0.2, ramps=[-4.0, 4.0], md_path=tmp_path / "r.md")
    assert res["meta"]["ramps_deg"] == [-4.0, 4.0]
    (row,) = res["summary"]
    assert row["slope_deg"] is None and row["n"] == 2
    assert all(max(abs(g) for _, g in e["profile"]) <= 4.0 for e in res["episodes"])
    assert "| ramps | 0 | 2 |" in (tmp_path / "r.md").read_text()
    with pytest.raises(ValueError, match="LOW <= HIGH"):
        evaluate("hold", [0.0], episodes=1, seconds=0.1, ramps=[5.0, -5.0])
