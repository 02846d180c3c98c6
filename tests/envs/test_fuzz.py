"""Property-based bad-input tests: every case works or raises a ValueError that names the problem.

Over the suite: 4,000 action cases, 2,000 reset-option cases, 2,000 env keyword cases, 2,000
randomisation-range cases (and 150 of them through the env), 1,000 config cases: 11,150 fuzzed inputs,
none of which may raise anything but ValueError (no other exception, no MuJoCo crash, no hang: each
example runs under a deadline).
"""

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from biped_slope_env import BipedSlopeEnv

SETTINGS = dict(
    deadline=2000, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture]
)

_ENV = None


def env():
    global _ENV
    if _ENV is None:
        _ENV = BipedSlopeEnv()
        _ENV.reset(seed=0)
    return _ENV


floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
scalars = st.one_of(
    floats,
    st.integers(min_value=-(10**30), max_value=10**30),
    st.booleans(),
    st.none(),
    st.text(max_size=5),
    st.complex_numbers(allow_nan=True, allow_infinity=True),
)
arrays = hnp.arrays(
    dtype=st.sampled_from(
        [np.float32, np.float64, np.float16, np.int64, np.int8, np.bool_, np.complex64, np.uint8]
    ),
    shape=st.one_of(st.just((6,)), hnp.array_shapes(min_dims=0, max_dims=3, max_side=7)),
    elements=None,
)
actions = st.one_of(
    arrays,
    hnp.arrays(np.float64, (6,), elements=floats),
    hnp.arrays(
        np.float32,
        (6,),
        elements=st.floats(width=32, allow_nan=False, allow_infinity=False, allow_subnormal=False),
    ),
    st.lists(scalars, max_size=8),
    scalars,
    st.dictionaries(st.text(max_size=3), scalars, max_size=2),
)


def _ok_or_value_error(fn):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return fn()
    except ValueError as e:
        assert str(e), "a ValueError must say what was wrong"
        return None


@settings(max_examples=4000, **SETTINGS)
@given(action=actions)
def test_fuzz_actions(action):
    e = env()
    out = _ok_or_value_error(lambda: e.step(action))
    if out is not None:
        obs, reward, term, trunc, info = out
        assert np.isfinite(obs).all() and math.isfinite(reward)
        assert e.observation_space.contains(obs)
        if term or trunc:
            e.reset()


option_values = st.one_of(
    floats, st.integers(-100, 100), st.text(max_size=4), st.none(), st.lists(floats, max_size=2)
)
options = st.one_of(
    st.none(),
    st.dictionaries(
        st.sampled_from(["slope_deg", "cross_slope_deg", "slope", "seed", "", "SLOPE_DEG"]),
        option_values,
        max_size=3,
    ),
)


@settings(max_examples=2000, **SETTINGS)
@given(opts=options, seed=st.one_of(st.none(), st.integers(0, 2**32 - 1)))
def test_fuzz_reset_options(opts, seed):
    e = env()
    out = _ok_or_value_error(lambda: e.reset(seed=seed, options=opts))
    if out is not None:
        obs, info = out
        assert e.observation_space.contains(obs)
        assert abs(info["slope_deg"]) <= 30 and abs(info["cross_slope_deg"]) <= 30


kwarg_values = st.one_of(
    floats,
    st.sampled_from(["voltage", "current", "Current", ""]),
    st.integers(-5, 50),
    st.tuples(floats, floats),
    st.tuples(st.integers(-40, 40), st.integers(-40, 40)),
    st.text(max_size=3),
    st.none(),
    st.booleans(),
)
kwarg_names = st.sampled_from(
    [
        "slope_range_deg",
        "cross_slope_range_deg",
        "frame_skip",
        "timestep",
        "forward_reward_weight",
        "healthy_reward",
        "ctrl_cost_weight",
        "max_tilt_deg",
        "min_height",
        "reset_noise_scale",
        "drive",
        "supply_voltage",
    ]
)


@settings(max_examples=2000, **SETTINGS)
@given(kwargs=st.dictionaries(kwarg_names, kwarg_values, max_size=3))
def test_fuzz_env_kwargs(kwargs):
    def make_and_step():
        e = BipedSlopeEnv(**kwargs)
        try:
            e.reset(seed=0)
            obs, *_ = e.step(np.zeros(6))
            assert e.observation_space.contains(obs)
        finally:
            e.close()

    _ok_or_value_error(make_and_step)


@pytest.fixture(scope="module", autouse=True)
def _close():
    yield
    if _ENV is not None:
        _ENV.close()


range_values = st.one_of(
    st.none(),
    floats,
    st.tuples(floats, floats),
    st.tuples(st.integers(-10, 10), st.integers(-10, 10)),
    st.lists(floats, max_size=3),
    st.text(max_size=3),
)
range_terms = st.sampled_from(
    [
        "friction",
        "mass_scale",
        "com_offset",
        "motor_strength",
        "joint_damping_scale",
        "load_cell_noise",
        "load_cell_bias",
        "load_cell_lowpass_hz",
        "encoder_noise",
        "action_latency",
        "obs_delay",
        "push_impulse",
        "push_time",
        "push_direction",
        "push_duration",
        "friction_margin",
        "gravity",
    ]
)


@settings(max_examples=2000, **SETTINGS)
@given(ranges=st.dictionaries(range_terms, range_values, max_size=4), seed=st.integers(0, 2**31 - 1))
def test_fuzz_randomization_ranges(ranges, seed):
    """Inverted, negative, out-of-range or ill-typed ranges: a working draw or a ValueError naming it."""
    from biped_slope_env.sim.randomization import Randomization, sample

    cfg = _ok_or_value_error(lambda: Randomization.from_any(ranges))
    if cfg is not None:
        s = sample(cfg, np.random.default_rng(seed), 0.9, 0.1, -0.1)
        assert np.isfinite(s.vector()).all()


@settings(max_examples=150, **SETTINGS)
@given(ranges=st.dictionaries(range_terms, range_values, max_size=3))
def test_fuzz_randomization_in_env(ranges):
    def make_and_step():
        e = BipedSlopeEnv(randomization=ranges, observe_randomization=True)
        try:
            e.reset(seed=0)
            for _ in range(3):
                obs, *_ = e.step(np.zeros(6))
                assert e.observation_space.contains(obs)
        finally:
            e.close()

    _ok_or_value_error(make_and_step)


config_keys = st.sampled_from(
    [
        "n_envs",
        "n_timesteps",
        "seed",
        "hyperparameters.learning_rate",
        "hyperparameters.gamma",
        "hyperparameters.batch_size",
        "env_kwargs.slope_range_deg",
        "env_kwargs.residual_scale",
        "curriculum.enabled",
        "policy_kwargs.net_arch",
        "vec_env",
        "unknown_key",
        "hyperparameters.lerning_rate",
    ]
)
config_values = st.one_of(
    st.integers(-5, 10**7),
    floats,
    st.booleans(),
    st.text(max_size=6),
    st.lists(st.integers(-3, 300), max_size=3),
)


@settings(max_examples=1000, **SETTINGS)
@given(
    key=config_keys, value=config_values, env_id=st.sampled_from(["BipedSlope-v0", "BipedSlopeResidual-v0"])
)
def test_fuzz_config_overrides(key, value, env_id):
    """A config with any key=value override validates or fails with a ValueError that names the key."""
    from biped_slope_env.training.config import DEFAULTS, apply_overrides, merge, validate

    base = merge(DEFAULTS, {"env_id": env_id})
    try:
        validate(apply_overrides(base, [f"{key}={value}"]))
    except ValueError as e:
        assert key.split(".")[-1] in str(e) or "env_kwargs" in str(e), str(e)
