"""Bit-identity of BipedSlope-v0 trajectories against a stored reference (the reward to rounding).

The reference in ``tests/data/reference_trajectories.npz`` was recorded from the env before its step
was optimised for speed; every later change to the step must reproduce it bit for bit. It stores the
MuJoCo and NumPy releases it was recorded on; on other releases these tests skip and say so (see
``golden.py``). Regenerate it (only for a deliberate change of behaviour or of release, and say why in
the commit) with::

    python tests/envs/test_speed_identity.py
"""

from __future__ import annotations

from pathlib import Path

import golden
import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env import BipedSlopeEnv
from biped_slope_env.model import constants as C

REFERENCE = Path(__file__).resolve().parents[1] / "data" / "reference_trajectories.npz"
STEPS = 300

# (name, seed, env kwargs, reset options, action kind, action amplitude, action dtype)
CASES = [
    ("flat_small", 0, {}, {"slope_deg": 0.0}, "random", 0.3, "float32"),
    ("up10_pd", 1, {}, {"slope_deg": 10.0, "cross_slope_deg": 0.0}, "pd", 0.2, "float64"),
    ("down8_cross5_pd", 2, {}, {"slope_deg": -8.0, "cross_slope_deg": 5.0}, "pd", 0.1, "float32"),
    ("cross_m12_clipped", 3, {}, {"slope_deg": 3.0, "cross_slope_deg": -12.0}, "random", 1.6, "float64"),
    ("random_slopes", 4, {"cross_slope_range_deg": (-6.0, 6.0)}, None, "random", 1.0, "float32"),
    ("observe_slope_pd", 5, {"observe_slope": True}, {"slope_deg": 15.0}, "pd", 0.05, "float64"),
    ("steep_down_limp", 6, {}, {"slope_deg": -20.0, "cross_slope_deg": 2.0}, "random", 0.05, "float32"),
    (
        "unwrapped_fs5",
        7,
        {"frame_skip": 5, "timestep": 0.002, "wrapped": False},
        None,
        "random",
        0.5,
        "float64",
    ),
    ("blow_up", 8, {"blow_up_at": (40, 170)}, {"slope_deg": 2.0}, "pd", 0.1, "float64"),
]

FIELDS = ("obs", "reward", "cop", "distance", "terminated", "truncated", "reward_terms", "reasons")
# The physics and what the policy sees are pinned bit for bit; the derived quantities (reward, CoP and
# distance in info), written plainly, to rounding.
DERIVED = ("reward", "reward_terms", "cop", "distance")


def rollout(seed, kwargs, options, kind, amp, dtype, steps=STEPS) -> dict[str, np.ndarray]:
    """Run one seeded episode sequence (reset on termination) and collect what the env returns."""
    kwargs = dict(kwargs)
    blow_up_at = kwargs.pop("blow_up_at", ())
    env = gym.make("BipedSlope-v0", **kwargs) if kwargs.pop("wrapped", True) else BipedSlopeEnv(**kwargs)
    rng = np.random.default_rng(seed)
    obs, info = env.reset(seed=seed, options=options)
    q0 = obs[C.OBS_ENCODER_POS].copy()
    out = {k: [] for k in FIELDS}

    def record(obs, reward, info, term, trunc):
        out["obs"].append(np.asarray(obs, dtype=np.float64).copy())
        out["reward"].append(reward)
        # The reference stores an undefined CoP as NaN; the env hands out [0, 0] with cop_valid False.
        assert info["cop_valid"] or np.array_equal(info["cop"], [0.0, 0.0])
        out["cop"].append(np.asarray(info["cop"]).copy() if info["cop_valid"] else np.full(2, np.nan))
        out["distance"].append(info["distance"])
        out["terminated"].append(term)
        out["truncated"].append(trunc)
        out["reward_terms"].append(
            [info.get(k, np.nan) for k in ("reward_forward", "reward_healthy", "reward_ctrl")]
        )
        out["reasons"].append(f"{info['termination_reason']}|{info['truncation_reason']}")

    record(obs, 0.0, info, False, False)
    for t in range(steps):
        if t in blow_up_at:  # a blown-up state, as an unstable integration would leave: truncates
            env.unwrapped.data.qvel[:] = 1e12
        noise = rng.uniform(-amp, amp, C.N_ACTUATORS)
        if kind == "pd":
            q, dq = obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL]
            action = np.clip(np.array([4.0, 4.0, 3.0, 3.0, 3.0, 3.0]) * (q0 - q) - 0.05 * dq, -1, 1) + noise
        else:
            action = noise
        obs, reward, term, trunc, info = env.step(action.astype(dtype))
        record(obs, reward, info, term, trunc)
        if term or trunc:
            obs, info = env.reset(options=options)
            q0 = obs[C.OBS_ENCODER_POS].copy()
            record(obs, 0.0, info, False, False)
    env.close()
    arrays = {k: np.array(v) for k, v in out.items()}
    arrays["reasons"] = arrays["reasons"].astype("U")
    return arrays


def regenerate(path: Path = REFERENCE) -> None:
    data = {}
    for name, seed, kwargs, options, kind, amp, dtype in CASES:
        for key, value in rollout(seed, kwargs, options, kind, amp, dtype).items():
            data[f"{name}/{key}"] = value
    golden.save(path, data)


@pytest.fixture(scope="module")
def reference():
    return golden.load(REFERENCE, "python tests/envs/test_speed_identity.py")


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_trajectory_is_bit_identical(case, reference):
    name, seed, kwargs, options, kind, amp, dtype = case
    got = rollout(seed, kwargs, options, kind, amp, dtype)
    for key in FIELDS:
        want = reference[f"{name}/{key}"]
        if key in DERIVED:
            np.testing.assert_allclose(got[key], want, rtol=1e-12, atol=1e-12, err_msg=f"{name}/{key}")
            continue
        equal_nan = want.dtype.kind == "f"
        assert got[key].shape == want.shape and np.array_equal(got[key], want, equal_nan=equal_nan), (
            f"{name}/{key}: {golden.first_difference(got[key], want)}"
        )


def test_reference_covers_falls_resets_and_nan_cop(reference):
    # The reference must exercise the branches of the step it guards: falls with each reset, a CoP
    # without load (NaN), clipped actions, and long alive stretches.
    terminated = sum(int(reference[f"{c[0]}/terminated"].sum()) for c in CASES)
    alive = sum(int((~reference[f"{c[0]}/terminated"]).sum()) for c in CASES)
    nan_cop = sum(int(np.isnan(reference[f"{c[0]}/cop"]).any(axis=1).sum()) for c in CASES)
    assert terminated >= 3 and alive > 1000
    assert nan_cop >= 1


def test_scalar_kernels_match_the_numpy_expressions():
    # Portable check (to rounding) of the kernels the step uses; the trajectories above check them to
    # the last bit on this machine's BLAS.
    from biped_slope_env.sim.accessors import cop_xy, dot3, slope_rotation

    rng = np.random.default_rng(0)
    for _ in range(200):
        a, b = rng.standard_normal(3), rng.standard_normal(3)
        assert dot3(a.tolist(), b.tolist()) == pytest.approx(float(a @ b), rel=1e-12, abs=1e-15)
        f = rng.uniform(0.0, 20.0, 8)
        p, ankles = rng.uniform(-0.3, 0.3, (8, 3)), rng.uniform(-0.3, 0.3, (2, 3))
        r = slope_rotation(*rng.uniform(-0.5, 0.5, 2))
        want = (f @ p / f.sum() - 0.5 * (ankles[0] + ankles[1])) @ r[:, :2]
        got = cop_xy(f.tolist(), tuple(p.ravel()), tuple(ankles.ravel()), r.ravel().tolist())
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
    assert np.isnan(cop_xy([0.0] * 8, (0.0,) * 24, (0.0,) * 6, np.eye(3).ravel().tolist())).all()


def test_index_cop_matches_the_step_info():
    env = BipedSlopeEnv()
    env.reset(seed=0, options={"slope_deg": 6.0, "cross_slope_deg": -3.0})
    for _ in range(20):
        _, _, _, _, info = env.step(np.zeros(C.N_ACTUATORS))
        np.testing.assert_array_equal(env.index.cop(env.data, env.slope_frame), info["cop"])


if __name__ == "__main__":
    regenerate()
    print(f"wrote {REFERENCE}")
