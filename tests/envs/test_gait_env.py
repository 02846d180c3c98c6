"""BipedSlopeGait-v0 and WalkingGait.modulate: zero output is the analytic gait, bit for bit."""

import math

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.control.gait import LIFT, SHIFT, SWING, GaitConfig, WalkingGait
from biped_slope_env.envs.biped_slope_gait_v0 import ACTION_DIM, MODULATIONS, modulation_values
from biped_slope_env.model.params import robot_params
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.sim.randomization import DEFAULT_RANGES

STEPS = 400


def _cop_run(kwargs, seed):
    env = gym.make("BipedSlope-v0", **kwargs)
    policy = CoPWalkingPolicy(env)
    obs, _ = env.reset(seed=seed)
    out = []
    for t in range(STEPS):
        a, _ = policy.predict(obs, episode_start=np.array([t == 0]))
        obs, r, term, trunc, _ = env.step(a)
        out.append((obs.copy(), r, term))
        if term or trunc:
            break
    return out


@pytest.mark.parametrize(
    "kwargs",
    [
        {"slope_range_deg": (10.0, 10.0)},
        {"slope_range_deg": (-5.0, 5.0), "cross_slope_range_deg": (-5, 5), "randomization": DEFAULT_RANGES},
        {"terrain": "ramps", "slope_range_deg": (-10.0, 10.0)},
    ],
    ids=["uphill", "randomised", "ramps"],
)
def test_zero_action_is_the_analytic_gait_bit_for_bit(kwargs):
    ref = _cop_run(kwargs, seed=4)
    env = gym.make("BipedSlopeGait-v0", **kwargs)
    obs, _ = env.reset(seed=4)
    assert obs.shape == (38,) and np.array_equal(obs[30:], [0.0, 1.0, 0.0, 0, 0, 0, 0, 0])
    for t, (r_obs, r_rew, r_term) in enumerate(ref):
        obs, r, term, _, info = env.step(np.zeros(ACTION_DIM))
        assert np.array_equal(obs[:30], r_obs), f"observations differ at step {t}"
        assert r == r_rew and term == r_term
        assert info["gait_rate"] == 1.0 and np.array_equal(info["action"], info["base_action"])
    assert info["gait_steps"] >= 1  # the run walked


def test_modulation_maps_the_action_to_the_gait_parameters():
    cfg = GaitConfig()
    zero = modulation_values([0.0] * 5, cfg, math.log(2.5))
    assert zero == {name: getattr(cfg, name) for name in MODULATIONS if name != "rate"} | {"rate": 1.0}
    top = modulation_values([1.0] * 5, cfg, math.log(2.5))
    assert top["rate"] == pytest.approx(2.5) and top["step_angle"] == pytest.approx(1.8 * cfg.step_angle)
    assert top["cop_x"] == pytest.approx(0.03) and top["clearance"] == pytest.approx(1.5 * cfg.clearance)
    low = modulation_values([-1.0] * 5, cfg, math.log(2.5))
    assert low["rate"] == pytest.approx(0.4) and low["sway_cop"] == pytest.approx(0.5 * cfg.sway_cop)
    # every value of the box is one the gait accepts
    gait = WalkingGait(0.01, robot_params())
    for m in np.random.default_rng(0).uniform(-1, 1, (200, 5)):
        gait.modulate(**modulation_values(m.tolist(), cfg, math.log(2.5)))


def _obs_of(env):
    return env.reset(seed=2)[0]


def test_rate_runs_the_clock_faster_and_geometry_waits_for_the_phase_entry():
    env = gym.make("BipedSlope-v0", slope_range_deg=(0.0, 0.0))
    obs = _obs_of(env)
    params = robot_params()
    slow, fast = WalkingGait(env.unwrapped.dt, params), WalkingGait(env.unwrapped.dt, params)
    fast.modulate(rate=2.0)
    for _ in range(10):
        slow.update(obs.tolist())
        fast.update(obs.tolist())
    assert fast.t == pytest.approx(2.0 * slow.t)
    # geometry is latched at phase entries: a new step angle in the middle of SWING changes nothing now
    gait = WalkingGait(env.unwrapped.dt, params)
    policy_env = gym.make("BipedSlope-v0", slope_range_deg=(0.0, 0.0))
    o, _ = policy_env.reset(seed=2)
    seen = set()
    for _ in range(400):
        tau = gait.update(o.tolist())
        seen.add(gait.phase)
        if gait.phase == SWING:
            before = gait.step_angle
            gait.modulate(step_angle=0.2)
            assert gait.step_angle == before
            break
        o = policy_env.step(np.array(tau) / 10.0)[0]  # any action: only the bookkeeping is checked
    assert {SHIFT, LIFT, SWING} <= seen


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"rate": 0.0}, "rate must be"),
        ({"rate": float("nan")}, "rate must be"),
        ({"step_angle": 0.5}, "step_angle must lie"),
        ({"clearance": 0.001}, "clearance must lie"),
        ({"cop_x": 0.1}, "cop_x must lie"),
        ({"sway_cop": -0.01}, "sway_cop must lie"),
    ],
)
def test_modulate_rejects_values_outside_the_gait(kwargs, match):
    with pytest.raises(ValueError, match=match):
        WalkingGait(0.01, robot_params()).modulate(**kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"rate_max": 0.5}, "rate_max must be"),
        ({"rate_max": True}, "rate_max must be"),
        ({"residual_scale": 3}, "residual_scale"),
    ],
)
def test_bad_arguments_say_what_is_allowed(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make("BipedSlopeGait-v0", **kwargs)


def test_step_before_reset_and_non_finite_actions_raise():
    env = gym.make("BipedSlopeGait-v0", disable_env_checker=True).unwrapped
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(ACTION_DIM))
    env.reset(seed=0)
    bad = np.zeros(ACTION_DIM)
    bad[7] = np.inf
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)


def test_modulation_changes_the_walk_and_is_reported():
    env = gym.make("BipedSlopeGait-v0", slope_range_deg=(0.0, 0.0))
    env.reset(seed=1)
    a = np.zeros(ACTION_DIM)
    a[6] = 0.5  # rate 2.5 ** 0.5
    for _ in range(600):
        obs, _, term, _, info = env.step(a)
        assert not term
    assert info["gait_rate"] == pytest.approx(2.5**0.5) and obs[33] == 0.5
    ref = gym.make("BipedSlopeGait-v0", slope_range_deg=(0.0, 0.0))
    ref.reset(seed=1)
    for _ in range(600):
        _, _, _, _, ref_info = ref.step(np.zeros(ACTION_DIM))
    assert info["gait_steps"] > ref_info["gait_steps"]  # a faster clock, more steps in 6 s
