"""Walking layer: CoPWalkingPolicy's API contract, the gait's laws against the paper's, short walks."""

from __future__ import annotations

import dataclasses
import math
import multiprocessing

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env
from biped_slope_env import CoPWalkingPolicy
from biped_slope_env.control.gait import (
    LAND,
    LIFT,
    N_PHASE_FEATURES,
    SHIFT,
    START,
    SWING,
    GaitConfig,
    JointPD,
    WalkingGains,
    WalkingGait,
    min_jerk,
)
from biped_slope_env.control.law import CoPGains, FrontalCoPLaw, theta_from_encoders
from biped_slope_env.model import constants as C
from biped_slope_env.model.params import robot_params


@pytest.fixture
def env():
    e = gym.make("BipedSlope-v0", max_episode_steps=None)
    yield e
    e.close()


def _rollout(env, policy, steps, slope=0.0, cross=0.0, seed=0):
    obs, info = env.reset(seed=seed, options={"slope_deg": slope, "cross_slope_deg": cross})
    actions = []
    for t in range(steps):
        a, _ = policy.predict(obs, episode_start=np.array([t == 0]))
        actions.append(a)
        obs, _, terminated, truncated, info = env.step(a)
        if terminated or truncated:
            break
    return np.array(actions), info, terminated


# --- API contract -----------------------------------------------------------------------------------
def test_exports():
    assert biped_slope_env.CoPWalkingPolicy is CoPWalkingPolicy
    assert "CoPWalkingPolicy" in biped_slope_env.__all__
    from biped_slope_env import policies
    from biped_slope_env.policies import cop_walking

    assert policies.CoPWalkingPolicy is CoPWalkingPolicy
    assert cop_walking.N_PHASE_FEATURES == N_PHASE_FEATURES == 3


def test_single_observation_through_gym_make(env):
    pi = CoPWalkingPolicy(env)  # a TimeLimit/OrderEnforcing/PassiveEnvChecker stack
    assert pi.dt == pytest.approx(env.unwrapped.dt) == pytest.approx(0.01)
    obs, _ = env.reset(seed=0)
    sentinel = object()
    action, state = pi.predict(obs, state=sentinel)
    assert state is sentinel
    assert action.shape == (C.N_ACTUATORS,) and action.dtype == np.float32
    assert env.action_space.contains(action)
    feats = pi.phase_features()
    assert feats.shape == (1, N_PHASE_FEATURES)
    assert feats[0].tolist() == [0.0, 1.0, float(START)]


def test_batch_rows_are_independent_controllers(env):
    """A batch of two rows gives, row by row, what two single-observation policies give."""
    obs, _ = env.reset(seed=0, options={"slope_deg": 3.0})
    observations = []
    for _ in range(150):  # collect a short, real trajectory
        observations.append(obs)
        obs, *_ = env.step(np.zeros(6))
    batch = CoPWalkingPolicy(env)
    singles = [CoPWalkingPolicy(env), CoPWalkingPolicy(env)]
    lag = 40  # row 1 sees the same trajectory, 40 steps later
    for t in range(len(observations) - lag):
        rows = np.stack([observations[t + lag], observations[t]])
        a_batch, _ = batch.predict(rows, episode_start=np.array([t == 0, t == 0]))
        a0, _ = singles[0].predict(rows[0])
        a1, _ = singles[1].predict(rows[1])
        np.testing.assert_array_equal(a_batch, np.stack([a0, a1]))
    assert batch.phase_features().shape == (2, N_PHASE_FEATURES)
    np.testing.assert_array_equal(batch.phase_features()[1], singles[1].phase_features()[0])


def test_episode_start_resets_only_its_row(env):
    obs, _ = env.reset(seed=1)
    pi = CoPWalkingPolicy(env)
    rows = np.stack([obs, obs])
    for _ in range(120):  # past START (0.5 s) into the first shift
        pi.predict(rows)
    assert [c.phase for c in pi.controllers] == [SHIFT, SHIFT]
    pi.predict(rows, episode_start=[True, False])
    fresh = WalkingGait(pi.dt, robot_params())
    fresh.update(obs.tolist())
    c0, c1 = pi.controllers
    assert (c0.phase, c0.t, c0.steps, c0.P_d) == (fresh.phase, fresh.t, fresh.steps, fresh.P_d)
    assert c1.phase == SHIFT and c1.t == pytest.approx(1.21)
    # The first call of all restarts every row, as does a change of batch size.
    pi.predict(obs)
    assert len(pi.controllers) == 1 and pi.controllers[0].t == pytest.approx(0.01)


def test_episode_start_gives_the_fresh_action(env):
    a_first, _, _ = _rollout(env, CoPWalkingPolicy(env), 200, slope=-2.0)
    pi = CoPWalkingPolicy(env)
    _rollout(env, pi, 100, slope=4.0)  # another episode first
    a_again, _, _ = _rollout(env, pi, 200, slope=-2.0)
    np.testing.assert_array_equal(a_first, a_again)


def test_uses_only_the_sensor_values():
    """With observe_slope=True the appended slope is ignored: the same actions as without it."""
    plain = gym.make("BipedSlope-v0")
    told = gym.make("BipedSlope-v0", observe_slope=True)
    try:
        a_plain, _, _ = _rollout(plain, CoPWalkingPolicy(plain), 150, slope=5.0)
        pi = CoPWalkingPolicy(told)
        assert pi.obs_dim == C.OBS_SENSOR_DIM + 2
        a_told, _, _ = _rollout(told, pi, 150, slope=5.0)
        np.testing.assert_array_equal(a_plain, a_told)
    finally:
        plain.close()
        told.close()


@pytest.mark.parametrize("vec", ["dummy", "subproc"])
def test_through_sb3_vec_envs(vec):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    cls = DummyVecEnv if vec == "dummy" else SubprocVecEnv
    fork = "fork" in multiprocessing.get_all_start_methods()  # fast where it exists (no re-imports)
    kwargs = {"start_method": "fork"} if vec == "subproc" and fork else {}
    venv = make_vec_env("BipedSlope-v0", n_envs=2, seed=0, vec_env_cls=cls, vec_env_kwargs=kwargs)
    try:
        pi = CoPWalkingPolicy(venv)
        assert pi.dt == pytest.approx(0.01)
        obs = venv.reset()
        starts = np.ones(2, bool)
        for _ in range(150):
            actions, _ = pi.predict(obs, episode_start=starts)
            assert actions.shape == (2, C.N_ACTUATORS) and actions.dtype == np.float32
            obs, _, dones, infos = venv.step(actions)
            assert not dones.any(), [i.get("termination_reason") for i in infos]
            starts = dones
        feats = pi.phase_features()
        assert feats.shape == (2, N_PHASE_FEATURES)
        np.testing.assert_allclose(feats[:, 0] ** 2 + feats[:, 1] ** 2, 1.0)
        assert set(feats[:, 2]) <= {float(p) for p in (START, SHIFT, LIFT, SWING, LAND)}
    finally:
        venv.close()


def test_bad_input_raises(env):
    pi = CoPWalkingPolicy(env)
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        pi.predict(obs[:20])
    with pytest.raises(ValueError, match="shape"):
        pi.predict(np.zeros((2, 3, 30)))
    bad = obs.copy()
    bad[14] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        pi.predict(bad)
    pi.predict(np.stack([obs, obs]))
    with pytest.raises(ValueError, match="episode_start"):
        pi.predict(np.stack([obs, obs]), episode_start=[True])
    with pytest.raises(ValueError, match="GaitConfig"):
        CoPWalkingPolicy(env, gait={"step_angle": 0.1})
    with pytest.raises(ValueError, match="WalkingGains"):
        CoPWalkingPolicy(env, gains=CoPGains())
    with pytest.raises(ValueError, match="dt"):
        CoPWalkingPolicy(object())
    with pytest.raises(ValueError, match="dt"):
        WalkingGait(0.0, robot_params())


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"t_shift": 0.0}, "t_shift"),
        ({"t_swing": -1.0}, "t_swing"),
        ({"step_angle": float("nan")}, "step_angle"),
        ({"step_angle": 0.5}, "step_angle"),
        ({"t_shift_max": 0.5}, "t_shift_max"),
        ({"unload_share": 0.2, "touchdown_share": 0.1}, "unload_share"),
        ({"sway_cop": 0.2}, "sway_cop"),
        ({"clearance": 0.001}, "clearance"),
        ({"land_start": 0.0}, "land_start"),
        ({"cop_x": 0.1}, "cop_x"),
        ({"dwell": True}, "dwell"),
    ],
)
def test_gait_config_validation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GaitConfig(**kwargs)


def test_configs_are_frozen_and_gains_checked():
    cfg = GaitConfig()
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.step_angle = 0.2  # type: ignore[misc]
    assert cfg.t_step_nominal == pytest.approx(cfg.t_shift + cfg.t_clear + cfg.t_swing)
    assert GaitConfig(cop_x=-0.01).cop_x == -0.01
    with pytest.raises(ValueError, match="sagittal"):
        WalkingGains(sagittal=JointPD(1.0, 1.0))
    with pytest.raises(ValueError, match="K_p"):
        JointPD(-1.0, 0.0)
    with pytest.raises(ValueError, match="b_hip"):
        WalkingGains(b_hip=-1.0)
    assert WalkingGains().frontal == CoPGains()  # the paper's Fig. 5 gains in double support


# --- the laws against the paper's -------------------------------------------------------------------------
def test_min_jerk_closed_form():
    assert min_jerk(-1.0) == (0.0, 0.0, 0.0) and min_jerk(2.0) == (1.0, 0.0, 0.0)
    x, h = 0.3, 1e-6
    y, dy, ddy = min_jerk(x)
    assert y == pytest.approx(10 * x**3 - 15 * x**4 + 6 * x**5)
    assert dy == pytest.approx((min_jerk(x + h)[0] - min_jerk(x - h)[0]) / (2 * h), rel=1e-6)
    assert ddy == pytest.approx((min_jerk(x + h)[1] - min_jerk(x - h)[1]) / (2 * h), rel=1e-5)
    assert min_jerk(0.5)[0] == pytest.approx(0.5)


def _imu_roll(obs) -> float:
    """Roll of the hip structure from the vertical (left side up) from the observed quaternion."""
    from scipy.spatial.transform import Rotation

    w, x, y, z = obs[C.OBS_QUAT]
    up_in_torso = Rotation.from_quat([x, y, z, w]).inv().apply([0.0, 0.0, 1.0])
    return math.atan2(up_in_torso[1], up_in_torso[2])


def test_double_support_frontal_torques_are_the_papers_law(env):
    """Standing (P_d = 0, no reference motion) the gait's frontal torques are FrontalCoPLaw's, eqs. (2)-(4),
    with the legs' lean referred to the vertical through the IMU's roll (here on a 6 degree cross slope)."""
    obs, _ = env.reset(seed=3, options={"slope_deg": 2.0, "cross_slope_deg": 6.0})
    gait = WalkingGait(env.unwrapped.dt, robot_params(), GaitConfig(t_start=1.0))
    law = FrontalCoPLaw(robot_params(), CoPGains(), env.unwrapped.dt)
    for _ in range(60):
        tau = gait.update(obs.tolist())
        assert gait.phase == START
        q, dq, f = obs[C.OBS_ENCODER_POS], obs[C.OBS_ENCODER_VEL], obs[C.OBS_LOAD_CELLS]
        r = _imu_roll(obs)
        assert r == pytest.approx(math.radians(6.0), abs=0.01)  # the hip structure lies along the floor
        theta = theta_from_encoders(q[1], q[3], q[5]) + np.array([-r, 0.0, 0.0, r])
        dtheta = np.array([dq[5], -dq[1], dq[1], -dq[3]])
        forces = (f[4] + f[6], f[5] + f[7], f[1] + f[3], f[0] + f[2])
        tau_joint = law.update(theta, dtheta, forces, 0.0)
        expected = (tau_joint[2] - tau_joint[1], -tau_joint[3], tau_joint[0])  # sway, roll L, roll R
        np.testing.assert_allclose([tau[1], tau[3], tau[5]], expected, rtol=1e-9, atol=1e-12)
        assert gait.tau_cop_frontal == pytest.approx(law.state.tau_cop, abs=1e-15)
        obs, *_ = env.step(np.clip(np.array(tau) / biped_slope_env.control.ACTION_SCALE, -1, 1))


def test_phase_sequence_and_features(env):
    obs, _ = env.reset(seed=0)
    pi = CoPWalkingPolicy(env)
    seen, fractions = [], []
    for t in range(500):
        a, _ = pi.predict(obs, episode_start=[t == 0])
        c = pi.controllers[0]
        if not seen or seen[-1] != (c.phase, c.k):
            seen.append((c.phase, c.k))
        fractions.append(c.phase_fraction)
        s, co, pid = pi.phase_features()[0]
        assert s == pytest.approx(math.sin(2 * math.pi * c.phase_fraction))
        assert co == pytest.approx(math.cos(2 * math.pi * c.phase_fraction)) and pid == c.phase
        obs, *_ = env.step(a)
    step = [SHIFT, LIFT, SWING, LAND]
    assert seen[:9] == [(START, 1)] + [(p, 1) for p in step] + [(p, -1) for p in step]
    assert pi.controllers[0].steps >= 2
    assert 0.0 <= min(fractions) and max(fractions) < 1.0 and max(fractions) > 0.5


# --- short walks ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("slope", [0.0, 5.0, -5.0])
def test_short_walk_on_slopes(env, slope):
    """15 s with the default gait: no fall, at least 0.25 m along the slope, few saturated steps."""
    steps = 1500
    actions, info, terminated = _rollout(env, CoPWalkingPolicy(env), steps, slope=slope, seed=2)
    assert not terminated, info["termination_reason"]
    assert len(actions) == steps
    assert info["distance"] >= 0.25, info["distance"]
    saturated = np.mean(np.any(np.abs(actions) >= 1.0, axis=1))
    assert saturated < 0.1


def test_short_walk_on_a_cross_slope(env):
    actions, info, terminated = _rollout(env, CoPWalkingPolicy(env), 1200, slope=2.0, cross=-5.0, seed=4)
    assert not terminated, info["termination_reason"]
    assert info["distance"] >= 0.2, info["distance"]
