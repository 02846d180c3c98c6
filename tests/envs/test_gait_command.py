"""BipedSlopeGait-v0's commanded speed, its reward terms, the modulation filter, the hip residual's own
gain and the temperatures: each does what the docstring says, and all off is the env unchanged."""

import math

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.envs.biped_slope_gait_v0 import ACTION_DIM, MAX_COMMAND_MPS, TORQUE_CONTINUOUS
from biped_slope_env.model import motor

COMMAND = {"command_speed_range": (0.02, 0.06)}


def _run(env, steps, action=None, seed=0, options=None):
    obs, info = env.reset(seed=seed, options=options)
    out = [(obs, None, info)]
    a = np.zeros(ACTION_DIM) if action is None else action
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(a)
        out.append((obs, r, info))
        if term or trunc:
            break
    return out


def test_new_arguments_off_by_default_leave_the_env_unchanged():
    plain = _run(gym.make("BipedSlopeGait-v0"), 150)
    same = _run(
        gym.make(
            "BipedSlopeGait-v0",
            tracking_reward_weight=0.0,
            termination_penalty=0.0,
            overload_cost_weight=0.0,
            modulation_filter_hz=None,
            hip_residual_scale=None,
        ),
        150,
    )
    for (o1, r1, _), (o2, r2, _) in zip(plain, same, strict=True):
        assert np.array_equal(o1, o2) and r1 == r2


def test_command_is_drawn_observed_reported_and_set_by_reset_option():
    env = gym.make("BipedSlopeGait-v0", **COMMAND)
    groups = env.unwrapped.observation_groups()
    lo, hi = groups["command"]
    assert hi == lo + 1 == env.observation_space.shape[0]
    drawn = []
    for seed in range(20):
        obs, info = env.reset(seed=seed)
        v = info["command_speed_mps"]
        assert 0.02 <= v <= 0.06 and obs[lo] == v == env.unwrapped.command_speed_mps
        drawn.append(v)
    assert len(set(drawn)) == 20
    obs, info = env.reset(seed=0, options={"command_speed_mps": 0.05, "slope_deg": 3.0})
    assert obs[lo] == info["command_speed_mps"] == 0.05 and info["slope_deg"] == pytest.approx(3.0)
    obs, _, _, _, info = env.step(np.zeros(ACTION_DIM))
    assert obs[lo] == info["command_speed_mps"] == 0.05 and "speed_mps" in info
    # The same seed draws the same command
    assert env.reset(seed=7)[1]["command_speed_mps"] == env.reset(seed=7)[1]["command_speed_mps"]


def test_tracking_reward_is_the_exponential_of_the_filtered_speed_error():
    w, sigma, tau = 2.0, 0.001, 0.5
    env = gym.make(
        "BipedSlopeGait-v0", tracking_reward_weight=w, tracking_sigma=sigma, tracking_tau_s=tau, **COMMAND
    )
    plain = gym.make("BipedSlopeGait-v0")
    run = _run(env, 300, options={"command_speed_mps": 0.04})
    ref = _run(plain, 300)
    alpha = 1.0 - math.exp(-0.01 / tau)
    v_f, d_prev = 0.0, 0.0
    for (_, r, info), (_, r_ref, _) in zip(run[1:], ref[1:], strict=True):
        v_f += alpha * ((info["distance"] - d_prev) / 0.01 - v_f)
        d_prev = info["distance"]
        assert info["speed_mps"] == pytest.approx(v_f, rel=1e-9, abs=1e-12)
        track = w * math.exp(-((v_f - 0.04) ** 2) / sigma)
        assert info["reward_tracking"] == pytest.approx(track, rel=1e-9)
        assert r == pytest.approx(r_ref + track, rel=1e-12, abs=1e-12)  # the same walk, plus the term
    assert run[-1][2]["speed_mps"] > 0.01  # it walked, and the filter followed


def test_a_fall_costs_the_termination_penalty_once():
    env = gym.make("BipedSlopeGait-v0", termination_penalty=500.0, max_tilt_deg=0.2)
    plain = gym.make("BipedSlopeGait-v0", max_tilt_deg=0.2)
    run, ref = _run(env, 200), _run(plain, 200)
    assert len(run) == len(ref) < 201  # the tiny tilt limit ends it early
    for (_, r, info), (_, r_ref, _) in zip(run[1:-1], ref[1:-1], strict=True):
        assert info["reward_termination"] == 0.0 and r == r_ref
    _, r, info = run[-1]
    assert info["termination_reason"] is not None
    assert info["reward_termination"] == 500.0 and r == pytest.approx(ref[-1][1] - 500.0)


def test_overload_cost_charges_torque_above_the_continuous_rating():
    assert TORQUE_CONTINUOUS == pytest.approx([d.torque_continuous for d in motor.DRIVES])
    env = gym.make("BipedSlopeGait-v0", overload_cost_weight=3.0, residual_scale=1.0)
    env.reset(seed=0)
    a = np.zeros(ACTION_DIM)
    a[:6] = [0.8, -0.6, 0.9, -0.9, 0.9, 0.9]  # hard commands: some drives above their rating
    seen = 0.0
    for _ in range(30):
        _, _, term, _, info = env.step(a)
        force = env.unwrapped.data.actuator_force
        x = np.maximum(0.0, np.abs(force) / TORQUE_CONTINUOUS - 1.0)
        assert info["reward_overload"] == pytest.approx(3.0 * float(np.sum(x * x)), rel=1e-12, abs=1e-15)
        seen = max(seen, info["reward_overload"])
        if term:
            break
    assert seen > 0.0


def test_modulation_filter_is_a_first_order_low_pass_and_hip_gain_is_its_own():
    f = 2.0
    env = gym.make("BipedSlopeGait-v0", modulation_filter_hz=f, hip_residual_scale=0.05, residual_scale=0.2)
    env.reset(seed=0)
    alpha = 1.0 - math.exp(-2 * math.pi * f * 0.01)
    a = np.zeros(ACTION_DIM)
    a[0], a[2], a[6] = 1.0, 1.0, 1.0
    for k in range(1, 40):
        _, _, _, _, info = env.step(a)
        expected = 1.0 - (1.0 - alpha) ** k
        assert info["modulation"][0] == pytest.approx(expected, rel=1e-12)
        assert info["action"][0] == pytest.approx(np.clip(info["base_action"][0] + 0.05, -1, 1))
        assert info["action"][2] == pytest.approx(np.clip(info["base_action"][2] + 0.2, -1, 1))


def test_temperatures_start_in_the_drawn_range_and_are_observed():
    env = gym.make("BipedSlopeGait-v0", observe_temperature=True, housing_temp_range_c=(40.0, 70.0))
    lo, hi = env.unwrapped.observation_groups()["temperature"]
    obs, info = env.reset(seed=3)
    start = info["winding_temp_c"]
    assert np.all((start >= 40.0) & (start <= 70.0)) and len(set(start.tolist())) == 6
    assert np.array_equal(obs[lo:hi], start)
    assert env.unwrapped.thermal.housing == start.tolist()
    obs, _, _, _, info = env.step(np.zeros(ACTION_DIM))
    assert np.array_equal(obs[lo:hi], info["winding_temp_c"])
    cold = gym.make("BipedSlopeGait-v0")
    assert np.all(cold.reset(seed=3)[1]["winding_temp_c"] == motor.T_AMBIENT)


def test_observation_groups_tile_the_observation():
    env = gym.make(
        "BipedSlopeGait-v0",
        observe_slope=True,
        observe_randomization=True,
        observe_temperature=True,
        **COMMAND,
    )
    groups = env.unwrapped.observation_groups()
    spans = sorted(groups.values())
    assert spans[0][0] == 0 and spans[-1][1] == env.observation_space.shape[0]
    assert all(a[1] == b[0] for a, b in zip(spans, spans[1:], strict=False))
    assert list(groups) == [
        "sensors",
        "slope",
        "randomization",
        "phase",
        "modulation",
        "command",
        "temperature",
    ]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"command_speed_range": (0.05, 0.02)}, "low <= high"),
        ({"command_speed_range": (0.0, MAX_COMMAND_MPS + 0.1)}, "command_speed_range"),
        ({"command_speed_range": 0.05}, "pair"),
        ({"tracking_reward_weight": 1.0}, "needs a command_speed_range"),
        ({"tracking_sigma": 0.0, **COMMAND}, "tracking_sigma"),
        ({"termination_penalty": -1.0}, "termination_penalty"),
        ({"overload_cost_weight": "1"}, "overload_cost_weight"),
        ({"modulation_filter_hz": 0.0}, "modulation_filter_hz"),
        ({"hip_residual_scale": 3.0}, "residual_scale"),
        ({"observe_temperature": 1}, "observe_temperature"),
        ({"housing_temp_range_c": (30.0, 200.0)}, "housing_temp_range_c"),
    ],
)
def test_bad_arguments_raise_clear_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make("BipedSlopeGait-v0", **kwargs)


def test_bad_command_options_raise():
    with pytest.raises(ValueError, match="needs an env built with a command_speed_range"):
        gym.make("BipedSlopeGait-v0").reset(options={"command_speed_mps": 0.03})
    env = gym.make("BipedSlopeGait-v0", **COMMAND)
    with pytest.raises(ValueError, match="command_speed_mps"):
        env.reset(options={"command_speed_mps": -0.1})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"command": 0.03})


def test_pickles_by_keyword():
    import pickle

    env = gym.make("BipedSlopeGait-v0", observe_temperature=True, termination_penalty=3.0, **COMMAND)
    clone = pickle.loads(pickle.dumps(env.unwrapped))
    assert clone.observation_space == env.observation_space
    assert clone.command_speed_range == (0.02, 0.06) and clone.world.termination_penalty == 3.0
