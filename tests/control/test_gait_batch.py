"""The vectorised gait (WalkingGaitBatch): row i is a WalkingGait, bit for bit."""

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.control.gait import LAND, LIFT, SHIFT, START, SWING, min_jerk
from biped_slope_env.control.gait_batch import GaitRow, WalkingGaitBatch
from biped_slope_env.control.law import ARRAY_MATH, FLOAT_MATH
from biped_slope_env.policies.cop_walking import VECTORIZE_FROM, CoPWalkingPolicy
from biped_slope_env.sim.randomization import DEFAULT_RANGES

N = 5


def _envs():
    kw = {"slope_range_deg": (-10.0, 10.0), "cross_slope_range_deg": (-5.0, 5.0)}
    return [
        gym.make("BipedSlope-v0", randomization=DEFAULT_RANGES if i % 2 else None, **kw) for i in range(N)
    ]


def test_vectorised_rows_are_single_controllers_bit_for_bit():
    envs = _envs()
    obs = np.stack([e.reset(seed=i)[0] for i, e in enumerate(envs)])
    batch = CoPWalkingPolicy(envs[0], vectorize_from=2)
    singles = [CoPWalkingPolicy(e) for e in envs]
    starts = np.ones(N, dtype=bool)
    phases, resets = set(), 0
    for t in range(900):
        if t == 400:
            starts[2] = True  # a reset in mid-walk, of one row only
            obs[2] = envs[2].reset(seed=50)[0]
        action, _ = batch.predict(obs, episode_start=starts)
        assert isinstance(batch.controllers[0], GaitRow) and action.dtype == np.float32
        expected = [
            s.predict(o, episode_start=np.array([b]))[0] for s, o, b in zip(singles, obs, starts, strict=True)
        ]
        np.testing.assert_array_equal(action, np.stack(expected))
        np.testing.assert_array_equal(
            batch.phase_features(), np.concatenate([s.phase_features() for s in singles])
        )
        for row, s in zip(batch.controllers, singles, strict=True):
            c = s.controllers[0]
            assert (row.phase, row.k, row.steps, row.t, row.P_d, row.tau_cop_single) == (
                c.phase, c.k, c.steps, c.t, c.P_d, c.tau_cop_single
            )  # fmt: skip
            phases.add(row.phase)
        for i, e in enumerate(envs):
            obs[i], _, term, trunc, _ = e.step(action[i])
            starts[i] = term or trunc
            if starts[i]:
                obs[i] = e.reset()[0]
                resets += 1
    assert phases == {START, SHIFT, LIFT, SWING, LAND}
    assert min(r.steps for r in batch.controllers) >= 1


def test_batch_size_picks_the_implementation():
    env = gym.make("BipedSlope-v0")
    obs, _ = env.reset(seed=0)
    pi = CoPWalkingPolicy(env)
    pi.predict(np.stack([obs] * (VECTORIZE_FROM - 1)))
    assert type(pi.controllers[0]).__name__ == "WalkingGait"
    a, _ = pi.predict(np.stack([obs] * VECTORIZE_FROM))
    assert isinstance(pi.controllers[0], GaitRow) and a.shape == (VECTORIZE_FROM, 6)
    single, _ = CoPWalkingPolicy(env).predict(obs)
    np.testing.assert_array_equal(a, np.stack([single] * VECTORIZE_FROM))


def test_bad_input_raises_value_error():
    env = gym.make("BipedSlope-v0")
    obs, _ = env.reset(seed=0)
    for bad in (1, 0, 2.5, True):
        with pytest.raises(ValueError, match="vectorize_from"):
            CoPWalkingPolicy(env, vectorize_from=bad)
    pi = CoPWalkingPolicy(env, vectorize_from=2)
    rows = np.stack([obs] * 3)
    rows[1, 14] = np.nan
    with pytest.raises(ValueError, match="row 1 holds a non-finite value"):
        pi.predict(rows)
    with pytest.raises(ValueError, match="one flag per observation"):
        pi.predict(np.stack([obs] * 3), episode_start=[True, False])
    with pytest.raises(ValueError, match="n must be an integer >= 1"):
        WalkingGaitBatch(0, 0.01, pi.params)


def test_the_laws_give_floats_and_arrays_the_same_bits():
    """law.FLOAT_MATH and law.ARRAY_MATH: each entry of an array as the float, bit for bit."""
    x = np.concatenate(
        [[-1.0, 0.0, 1e-300, 0.5, 1.0 - 1e-16, 1.0, 2.0], np.random.default_rng(0).random(200)]
    )
    for a, f in zip(
        min_jerk(x, ARRAY_MATH), zip(*(min_jerk(v) for v in x.tolist()), strict=True), strict=True
    ):
        np.testing.assert_array_equal(np.broadcast_to(a, x.shape), np.array(f))
    y = np.random.default_rng(1).uniform(-1.5, 1.5, 200)
    for name in ("sin", "cos"):
        np.testing.assert_array_equal(getattr(ARRAY_MATH, name)(y), [getattr(FLOAT_MATH, name)(v) for v in y])
    np.testing.assert_array_equal(ARRAY_MATH.asin(y / 2), [FLOAT_MATH.asin(v / 2) for v in y])
    np.testing.assert_array_equal(ARRAY_MATH.pow(y, 2.0), [v**2 for v in y])
    np.testing.assert_array_equal(ARRAY_MATH.clamp(y, 0.9), [FLOAT_MATH.clamp(v, 0.9) for v in y])
    run = y > 0
    np.testing.assert_array_equal(
        ARRAY_MATH.step(run, y, y / 3, 1.0),
        [FLOAT_MATH.step(c, v, v / 3, 1.0) for c, v in zip(run.tolist(), y.tolist(), strict=True)],
    )
