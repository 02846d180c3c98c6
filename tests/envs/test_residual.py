"""Residual wrapper: identity at zero residual, info, bad input, registration; the slope curriculum."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.model import constants as C
from biped_slope_env.policies.cop_walking import CoPWalkingPolicy
from biped_slope_env.wrappers import N_PHASE_FEATURES, ResidualAction, SlopeCurriculum, make_residual_env

STEPS = 300  # 3 s


def _base_policy(name, env):
    if name == "cop":
        return CoPWalkingPolicy(env)
    from biped_slope_env.policies import HoldPolicy

    return HoldPolicy(env)


def _run_base_directly(name, seed, options, steps):
    env = gym.make("BipedSlope-v0")
    pi = _base_policy(name, env)
    obs, info = env.reset(seed=seed, options=options)
    out = [(obs.copy(), None, None, info["distance"])]
    action, _ = pi.predict(obs, episode_start=np.array([True]))
    actions = []
    for _ in range(steps):
        actions.append(np.asarray(action, dtype=np.float64).copy())
        obs, r, term, trunc, info = env.step(action)
        out.append((obs.copy(), r, (term, trunc), info["distance"]))
        if term or trunc:
            break
        action, _ = pi.predict(obs, episode_start=np.array([False]))
    env.close()
    return out, actions


def _run_wrapped(name, seed, options, steps, residual_scale, residual_fn):
    env = gym.make("BipedSlopeResidual-v0", base_policy=name, residual_scale=residual_scale)
    obs, info = env.reset(seed=seed, options=options)
    out = [(obs[: C.OBS_SENSOR_DIM].copy(), None, None, info["distance"])]
    base_actions = []
    rng = np.random.default_rng(1)
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(residual_fn(rng))
        base_actions.append(info["base_action"])
        out.append((obs[: C.OBS_SENSOR_DIM].copy(), r, (term, trunc), info["distance"]))
        if term or trunc:
            break
    env.close()
    return out, base_actions


@pytest.mark.parametrize("base", ["hold", "cop"])
@pytest.mark.parametrize(
    "scale,residual_fn",
    [
        (0.3, lambda rng: np.zeros(6, np.float32)),  # zero residual
        (0.0, lambda rng: rng.uniform(-1, 1, 6).astype(np.float32)),  # residual_scale 0
    ],
    ids=["zero_residual", "scale_0"],
)
def test_identity_with_base_run_directly(base, scale, residual_fn):
    """A zero residual (or residual_scale 0) reproduces the base controller on BipedSlope-v0 bit for bit."""
    options = {"slope_deg": 3.0, "cross_slope_deg": -2.0}
    direct, actions = _run_base_directly(base, 7, options, STEPS)
    wrapped, base_actions = _run_wrapped(base, 7, options, STEPS, scale, residual_fn)
    assert len(direct) == len(wrapped)
    for (o1, r1, d1, x1), (o2, r2, d2, x2) in zip(direct, wrapped, strict=True):
        assert np.array_equal(o1, o2)
        assert r1 == r2 and d1 == d2 and x1 == x2
    for a1, a2 in zip(actions, base_actions, strict=True):
        assert np.array_equal(a1, a2)


def test_info_contents_and_action_composition():
    from biped_slope_env.policies import HoldPolicy

    env = make_residual_env(base_policy="hold", residual_scale=0.4)
    ref = HoldPolicy()  # a second copy of the base, fed the same observations
    obs, info = env.reset(seed=0)
    assert obs.shape == (C.OBS_SENSOR_DIM + N_PHASE_FEATURES,)
    assert env.observation_space.contains(obs)
    assert info["base_action"].shape == (6,) and info["phase_features"].shape == (3,)
    assert np.array_equal(info["base_action"], ref.predict(obs[:30], episode_start=[True])[0])
    base = info["base_action"]
    residual = np.array([0.5, -0.5, 2.0, -3.0, 0.1, 0.0])  # two entries beyond [-1, 1]: clipped
    obs, r, term, trunc, info = env.step(residual)
    for key in ("base_action", "residual", "action", "phase_features", "cop", "distance", "reward_forward"):
        assert key in info
    assert np.array_equal(info["base_action"], base)
    assert np.array_equal(info["residual"], np.clip(residual, -1, 1))
    assert np.allclose(info["action"], np.clip(base + 0.4 * np.clip(residual, -1, 1), -1, 1))
    # The env really received that action (its ctrl after clipping).
    assert np.array_equal(env.unwrapped.data.ctrl, info["action"])
    # The hold base has no gait: its phase features are zeros.
    assert np.array_equal(info["phase_features"], np.zeros(3))
    assert np.array_equal(obs[C.OBS_SENSOR_DIM :], np.zeros(3))
    # The next step applies the base action computed on the observation this step returned.
    expected = ref.predict(obs[:30], episode_start=[False])[0]
    _, _, _, _, info2 = env.step(np.zeros(6))
    assert np.array_equal(info2["base_action"], expected)


@pytest.mark.parametrize(
    "bad",
    [np.full(6, np.nan), np.array([0, 0, np.inf, 0, 0, 0]), np.zeros(5), np.zeros((2, 6)), "abcdef", None],
    ids=["nan", "inf", "short", "batched", "string", "none"],
)
def test_bad_residual_raises_value_error(bad):
    env = make_residual_env(base_policy="hold")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="residual"):
        env.step(bad)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"residual_scale": -0.1}, "residual_scale"),
        ({"residual_scale": float("nan")}, "residual_scale"),
        ({"residual_scale": "big"}, "residual_scale"),
        ({"residual_scale": True}, "residual_scale"),
        ({"base_policy": "pid"}, "base_policy"),
        ({"slope_range_deg": (5, -5)}, "slope_range_deg"),
    ],
)
def test_bad_kwargs_raise_value_error(kwargs, match):
    kwargs = {"base_policy": "hold", **kwargs}
    with pytest.raises(ValueError, match=match):
        gym.make("BipedSlopeResidual-v0", **kwargs)


def test_registration_accepts_env_kwargs():
    env = gym.make(
        "BipedSlopeResidual-v0",
        base_policy="hold",
        residual_scale=0.2,
        slope_range_deg=(2.0, 2.0),
        cross_slope_range_deg=(-1.0, -1.0),
        observe_slope=True,
    )
    assert env.spec.max_episode_steps == biped_slope_env.EPISODE_STEPS
    obs, info = env.reset(seed=3)
    assert obs.shape == (32 + N_PHASE_FEATURES,)
    assert info["slope_deg"] == pytest.approx(2.0) and info["cross_slope_deg"] == pytest.approx(-1.0)
    assert env.action_space.shape == (6,)
    env.close()


def test_default_base_is_the_walking_gait():
    env = gym.make("BipedSlopeResidual-v0")
    assert isinstance(env.get_wrapper_attr("base"), CoPWalkingPolicy)
    env.close()


def test_env_checkers_pass():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=".*different from the unwrapped version.*")
        check_env(make_residual_env(base_policy="hold"), skip_render_check=True)
        sb3_check_env(make_residual_env(base_policy="hold"), warn=True)


def test_base_policy_object_and_factory():
    from biped_slope_env.policies import HoldPolicy

    inner = biped_slope_env.BipedSlopeEnv()
    pi = HoldPolicy(inner)
    assert ResidualAction(inner, base_policy=pi).base is pi
    assert isinstance(ResidualAction(inner, base_policy=HoldPolicy).base, HoldPolicy)
    with pytest.raises(ValueError, match="base_policy"):
        ResidualAction(inner, base_policy=42)


# --- slope curriculum ----------------------------------------------------------------------------
def test_curriculum_sets_ranges_through_a_vec_env():
    from stable_baselines3.common.vec_env import DummyVecEnv

    def make():
        return SlopeCurriculum(gym.make("BipedSlope-v0"), (-1.0, 1.0), (0.0, 0.0))

    venv = DummyVecEnv([make, make])
    venv.seed(0)
    venv.reset()
    assert all(abs(s) <= 1.0 for s in venv.get_attr("slope_deg"))
    venv.env_method("set_slope_ranges", (12.0, 14.0), (-6.0, -5.0))
    assert venv.env_method("get_slope_ranges")[0] == ((12.0, 14.0), (-6.0, -5.0))
    venv.reset()
    for s, c in zip(venv.get_attr("slope_deg"), venv.get_attr("cross_slope_deg"), strict=True):
        assert 12.0 <= s <= 14.0 and -6.0 <= c <= -5.0
    with pytest.raises(ValueError, match="slope_range_deg"):
        venv.env_method("set_slope_ranges", (5.0, -5.0), (0.0, 0.0))
    venv.close()


def test_curriculum_is_seeded_and_respects_explicit_options():
    env = SlopeCurriculum(gym.make("BipedSlope-v0"), (-10.0, 10.0), (-5.0, 5.0))
    draws = [env.reset(seed=4)[1]["slope_deg"] for _ in range(2)]
    assert draws[0] == draws[1]
    _, info = env.reset(options={"slope_deg": 7.5})
    assert info["slope_deg"] == pytest.approx(7.5) and -5.0 <= info["cross_slope_deg"] <= 5.0
    env.close()
