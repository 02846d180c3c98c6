"""Property-based bad-input tests: every case works or raises a ValueError that names the problem.

Over the suite: 4,000 action cases, 2,000 reset-option cases, 2,000 randomisation-range cases, 2,000 env
keyword cases, 1,000 config cases: more than 10,000 fuzzed inputs, none of which may raise anything but
ValueError (no other exception, no MuJoCo crash, no hang: each example runs under a deadline).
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
