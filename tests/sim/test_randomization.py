"""Randomisation terms: validation, sampling, model application, sensor and action pipelines."""

import math

import mujoco
import numpy as np
import pytest

from biped_slope_env.model import constants as C
from biped_slope_env.sim.randomization import (
    DEFAULT_RANGES,
    PRIVILEGED_DIM,
    ActionPipeline,
    ModelRandomizer,
    Randomization,
    SensorPipeline,
    push_vector,
    sample,
)


def test_off_by_default_and_draws_nothing():
    cfg = Randomization()
    assert not cfg.active
    rng = np.random.default_rng(0)
    state = rng.bit_generator.state
    s = sample(cfg, rng, 0.9, 0.0, 0.0)
    assert rng.bit_generator.state == state
    assert s.friction == 0.9 and s.push_time == math.inf and not s.friction_insufficient
    assert s.vector().shape == (PRIVILEGED_DIM,)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"friction": (1.0, 0.5)}, "friction must have low <= high"),
        ({"friction": (-0.1, 0.5)}, "friction must lie within"),
        ({"mass_scale": 1.0}, "mass_scale must be a pair"),
        ({"com_offset": -0.01}, "com_offset must lie within"),
        ({"load_cell_noise": float("nan")}, "load_cell_noise"),
        ({"action_latency": (0, 1.5)}, "action_latency must be whole"),
        ({"action_latency": (0, 9)}, "action_latency must lie within"),
        ({"push_direction": "up"}, "push_direction"),
        ({"push_impulse": (0, 50)}, "push_impulse must lie within"),
    ],
)
def test_bad_ranges_name_the_term(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Randomization(**kwargs)


def test_from_any():
    assert Randomization.from_any(None) == Randomization()
    full = Randomization.from_any("default")
    assert all(getattr(full, k) is not None for k in DEFAULT_RANGES)
    assert Randomization.from_any({"friction": [0.4, 0.6]}).friction == (0.4, 0.6)
    with pytest.raises(ValueError, match="unknown randomization terms \\['frction'\\]"):
        Randomization.from_any({"frction": [0.4, 0.6]})
    with pytest.raises(ValueError, match="'default'"):
        Randomization.from_any("everything")
    with pytest.raises(ValueError, match="unknown randomization term"):
        Randomization.single("gravity")


def test_sample_is_seeded_and_in_range():
    cfg = Randomization(**DEFAULT_RANGES)
    a = sample(cfg, np.random.default_rng(3), 0.9, 0.05, 0.0)
    b = sample(cfg, np.random.default_rng(3), 0.9, 0.05, 0.0)
    np.testing.assert_array_equal(a.vector(), b.vector())
    assert 0.5 <= a.friction <= 1.2
    assert np.all((a.mass_scale >= 0.85) & (a.mass_scale <= 1.15))
    assert 0 <= a.action_latency <= 2 and 0 <= a.obs_delay <= 1
    assert 2.0 <= a.push_time <= 10.0 and 0 <= np.linalg.norm(a.push_impulse) <= 0.4


def test_mass_scale_common_scales_every_body_by_one_draw():
    per_body = sample(Randomization(mass_scale=(0.8, 1.8)), np.random.default_rng(4), 0.9, 0.0, 0.0)
    common = sample(
        Randomization(mass_scale=(0.8, 1.8), mass_scale_common=True), np.random.default_rng(4), 0.9, 0.0, 0.0
    )
    assert np.ptp(per_body.mass_scale) > 0.0  # five draws
    np.testing.assert_array_equal(common.mass_scale, np.full(5, common.mass_scale[0]))
    assert 0.8 <= common.mass_scale[0] <= 1.8
    assert common.vector().shape == (PRIVILEGED_DIM,)
    with pytest.raises(ValueError, match="mass_scale_common must be true or false"):
        Randomization(mass_scale=(0.8, 1.8), mass_scale_common="yes")


def test_friction_flag():
    cfg = Randomization(friction=(0.2, 0.2))
    assert sample(cfg, np.random.default_rng(0), 0.9, math.radians(15), 0.0).friction_insufficient
    assert not sample(cfg, np.random.default_rng(0), 0.9, math.radians(5), 0.0).friction_insufficient


@pytest.mark.parametrize("direction, axis", [("lateral", 1), ("fore_aft", 0)])
def test_push_vector(direction, axis):
    v = push_vector(0.3, direction, np.random.default_rng(0))
    assert abs(v[axis]) == pytest.approx(0.3) and np.count_nonzero(v) == 1
    assert np.linalg.norm(push_vector(0.3, "any", np.random.default_rng(1))) == pytest.approx(0.3)


def test_model_randomizer_applies_and_restores():
    m = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    bodies = np.array([m.body(n).id for n in C.BODIES])
    geoms = np.array([m.geom(C.FLOOR).id] + [m.geom(n).id for n in C.PADS])
    dofs = np.array([m.joint(n).dofadr[0] for n in C.JOINTS])
    r = ModelRandomizer(m, bodies, geoms, dofs)
    nominal_mass = m.body_mass.copy()
    s = sample(Randomization(**DEFAULT_RANGES), np.random.default_rng(0), r.nominal_friction, 0.0, 0.0)
    r.apply(s)
    np.testing.assert_allclose(m.body_mass[bodies], nominal_mass[bodies] * s.mass_scale)
    assert m.geom_friction[geoms[0], 0] == s.friction
    np.testing.assert_allclose(m.actuator_gear[:, 0], r.gear * s.motor_strength)
    r.apply(sample(Randomization(), np.random.default_rng(0), r.nominal_friction, 0.0, 0.0))
    np.testing.assert_array_equal(m.body_mass, nominal_mass)
    np.testing.assert_array_equal(m.actuator_gear[:, 0], r.gear)


def test_model_randomizer_derived_constants_match_the_compiler():
    # The randomised model must be the one the compiler would build from an MJCF with the sampled
    # masses, inertias and CoM offsets: compare with MjSpec (the compiler runs mj_setConst itself).
    m = mujoco.MjModel.from_xml_path(C.SCENE_XML)
    bodies = np.array([m.body(n).id for n in C.BODIES])
    geoms = np.array([m.geom(C.FLOOR).id] + [m.geom(n).id for n in C.PADS])
    dofs = np.array([m.joint(n).dofadr[0] for n in C.JOINTS])
    r = ModelRandomizer(m, bodies, geoms, dofs)
    s = sample(
        Randomization(com_offset=0.01, mass_scale=(0.85, 1.15)),
        np.random.default_rng(3),
        r.nominal_friction,
        0.0,
        0.0,
    )
    stale = m.dof_invweight0.copy()
    r.apply(s)
    spec = mujoco.MjSpec.from_file(C.SCENE_XML)
    for i, name in enumerate(C.BODIES):
        b = spec.body(name)
        b.ipos = r.ipos[i] + s.com_offset[i]
        b.mass = r.mass[i] * s.mass_scale[i]
        b.inertia = r.inertia[i] * s.mass_scale[i]
    ref = spec.compile()
    np.testing.assert_allclose(m.body_ipos, ref.body_ipos, rtol=0, atol=1e-12)
    assert np.abs(stale - ref.dof_invweight0).max() > 1e-3  # the sample does change them
    for field in ("body_subtreemass", "body_invweight0", "dof_invweight0", "tendon_invweight0"):
        np.testing.assert_allclose(getattr(m, field), getattr(ref, field), rtol=1e-9, err_msg=field)


def test_sensor_pipeline_lowpass_bias_delay():
    cfg = Randomization(load_cell_bias=0.5, load_cell_lowpass_hz=5.0, obs_delay=(1, 1))
    pipe = SensorPipeline(cfg, 0.01, C.OBS_LOAD_CELLS, C.OBS_ENCODER_POS, C.OBS_ENCODER_VEL)
    s = sample(cfg, np.random.default_rng(0), 0.9, 0.0, 0.0)
    pipe.reset(s, np.random.default_rng(0))
    obs = np.zeros(C.OBS_SENSOR_DIM)
    first = pipe(obs)
    np.testing.assert_allclose(first[C.OBS_LOAD_CELLS], s.load_cell_bias)
    step = obs.copy()
    step[C.OBS_LOAD_CELLS] = 10.0
    delayed = pipe(step)  # one step of delay: still the first reading
    np.testing.assert_allclose(delayed[C.OBS_LOAD_CELLS], s.load_cell_bias)
    after = pipe(step)  # the filtered step: 1 - exp(-2 pi 5 0.01) of the way
    alpha = 1 - math.exp(-2 * math.pi * 5 * 0.01)
    np.testing.assert_allclose(after[C.OBS_LOAD_CELLS], s.load_cell_bias + alpha * 10.0)


def test_action_latency():
    pipe = ActionPipeline()
    pipe.reset(2, 6)
    outs = [pipe(np.full(6, float(k)))[0] for k in range(1, 5)]
    assert outs == [0.0, 0.0, 1.0, 2.0]


# --- in the env ----------------------------------------------------------------------------------------
import gymnasium as gym  # noqa: E402

import biped_slope_env  # noqa: E402, F401
from biped_slope_env import BipedSlopeEnv  # noqa: E402


def test_env_resamples_every_episode_and_reports_it():
    env = BipedSlopeEnv(randomization="default")
    _, a = env.reset(seed=1)
    m1 = env.model.body_mass.copy()
    _, b = env.reset(seed=2)
    assert a["randomization"]["friction"] != b["randomization"]["friction"]
    assert not np.array_equal(m1, env.model.body_mass)
    assert env.model.geom_friction[env.index.floor, 0] == b["randomization"]["friction"]
    _, c = env.reset(seed=1)  # the seed fixes the draw
    assert c["randomization"] == a["randomization"]
    np.testing.assert_array_equal(m1, env.model.body_mass)
    env.close()


def test_env_off_by_default_reports_none():
    _, info = BipedSlopeEnv().reset(seed=0)
    assert info["randomization"] is None and info["friction_insufficient"] is False


def test_observe_randomization_appends_privileged_vector():
    env = gym.make("BipedSlope-v0", randomization={"friction": (0.6, 0.6)}, observe_randomization=True)
    obs, info = env.reset(seed=0)
    assert obs.shape == (C.OBS_SENSOR_DIM + PRIVILEGED_DIM,)
    assert obs[C.OBS_SENSOR_DIM] == pytest.approx(0.6)
    assert env.observation_space.contains(obs)
    env.close()


def test_push_delivers_the_impulse():
    """A lateral push changes the robot's momentum by about the impulse (a short one: 10 ms)."""
    env = BipedSlopeEnv()
    env.reset(seed=0, options={"slope_deg": 0.0})
    m = env.model.body_subtreemass[env.index.torso]

    def momentum_y():
        mujoco.mj_subtreeVel(env.model, env.data)
        return m * env.data.subtree_linvel[env.index.torso][1]

    p0 = momentum_y()
    env.push([0.0, 0.3, 0.0], duration=0.01)
    *_, info = env.step(np.zeros(6))
    assert info["push_active"]
    # Ground friction takes some of it during the 10 ms; most of the 0.3 N s arrives.
    assert 0.15 < momentum_y() - p0 <= 0.3 + 1e-6
    *_, info = env.step(np.zeros(6))
    assert not info["push_active"] and not env.data.xfrc_applied.any()


@pytest.mark.parametrize(
    "impulse, match", [([0, 1], "3 numbers"), ([0, np.nan, 0], "finite"), ([0, 99, 0], "20")]
)
def test_push_rejects_bad_impulse(impulse, match):
    env = BipedSlopeEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.push(impulse)


def test_action_latency_in_env():
    env = BipedSlopeEnv(randomization={"action_latency": (2, 2)})
    env.reset(seed=0)
    env.step(np.full(6, 0.5))
    assert not env.data.ctrl.any()  # two steps late
    env.step(np.zeros(6))
    env.step(np.zeros(6))
    np.testing.assert_array_equal(env.data.ctrl, np.full(6, 0.5))


def test_bad_randomization_kwargs_name_the_term():
    with pytest.raises(ValueError, match="unknown randomization terms"):
        BipedSlopeEnv(randomization={"gravity": (9, 10)})
    with pytest.raises(ValueError, match="friction must have low <= high"):
        BipedSlopeEnv(randomization={"friction": (1.0, 0.5)})
    with pytest.raises(ValueError, match="observe_randomization"):
        BipedSlopeEnv(observe_randomization="yes")


def test_all_randomisation_steps_without_warnings():
    env = BipedSlopeEnv(randomization={**DEFAULT_RANGES, "push_time": (0.1, 0.3)})
    rng = np.random.default_rng(0)
    for ep in range(3):
        obs, _ = env.reset(seed=ep)
        for _ in range(60):
            obs, _, term, trunc, info = env.step(rng.uniform(-0.3, 0.3, 6))
            assert env.observation_space.contains(obs) and info["truncation_reason"] is None
            if term:
                break


@pytest.mark.parametrize("seed", [1, 3])
def test_walking_survives_a_com_offset(seed):
    # Seeds whose 1 cm CoM offsets made the gait fall while the derived constants stayed nominal.
    from biped_slope_env.policies.cop_walking import CoPWalkingPolicy

    env = BipedSlopeEnv(randomization={"com_offset": 0.01})
    policy = CoPWalkingPolicy(env)
    obs, _ = env.reset(seed=seed, options={"slope_deg": 0.0, "cross_slope_deg": 0.0})
    start = np.array([True])
    for _ in range(800):  # 8 s
        action, _ = policy.predict(obs, episode_start=start)
        start = np.array([False])
        obs, _, term, trunc, info = env.step(action)
        assert not term, f"fell: {info['termination_reason']}"
    assert info["distance"] > 0.1


def test_randomization_share_mixes_nominal_episodes_that_are_the_nominal_env_bit_for_bit():
    import gymnasium as gym

    env = gym.make("BipedSlope-v0", randomization="default", randomization_share=0.5, reset_noise_scale=0.0)
    ref = gym.make("BipedSlope-v0", reset_noise_scale=0.0)
    kinds, compared = [], 0
    for seed in range(12):
        _, info = env.reset(seed=seed)
        nominal = info["randomization"] is None
        run = [env.step(np.full(6, 0.1))[0] for _ in range(40)]
        if nominal and kinds and not kinds[-1]:  # a nominal episode right after a randomised one
            ref.reset(seed=seed, options={"slope_deg": info["slope_deg"]})
            assert np.array_equal(run, [ref.step(np.full(6, 0.1))[0] for _ in range(40)])
            compared += 1
        kinds.append(nominal)
    assert compared >= 1 and 3 <= sum(kinds) <= 9  # both kinds, about half each
    # share 1 draws exactly what the plain randomised env draws; bad shares fail clearly
    full = gym.make("BipedSlope-v0", randomization="default", randomization_share=1.0)
    plain = gym.make("BipedSlope-v0", randomization="default")
    assert np.array_equal(full.reset(seed=3)[0], plain.reset(seed=3)[0])
    for bad in (-0.1, 1.5, "half", True):
        with pytest.raises(ValueError, match="randomization_share"):
            gym.make("BipedSlope-v0", randomization_share=bad)
