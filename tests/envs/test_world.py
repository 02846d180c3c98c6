"""The world as one value (envs.world): a World or flat keywords, one reward table, the keywords derived."""

import copy
import dataclasses
import inspect
import pickle

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401
from biped_slope_env.envs import BipedSlopeEnv, BipedSlopeGaitEnv, BipedSlopeResidualEnv
from biped_slope_env.envs.reward import reward_terms
from biped_slope_env.envs.world import GaitWorld, World, added_kwarg_names, env_kwarg_names
from biped_slope_env.eval.runner import WORLD_KWARGS
from biped_slope_env.sim.randomization import Randomization

CLASSES = (BipedSlopeEnv, BipedSlopeResidualEnv, BipedSlopeGaitEnv)


def _steps(env, n=30, seed=4):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in np.random.default_rng(0).uniform(-0.5, 0.5, (n, env.action_space.shape[0])):
        obs, r, term, trunc, info = env.step(a)
        out.append(np.append(obs, [r, info["reward_forward"], info["reward_ctrl"]]))
        if term or trunc:
            out.append(env.reset()[0])
    return out


def _same(a, b):
    return len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_a_world_is_the_same_env_as_its_flat_keywords():
    kw = {"slope_range_deg": (-3, 2), "forward_reward_weight": 10, "randomization": "default"}
    flat, value = BipedSlopeEnv(**kw), BipedSlopeEnv(World(**kw))
    assert flat.world == value.world == World(**kw)
    assert _same(_steps(flat), _steps(value))


def test_a_flat_keyword_overrides_its_field_of_the_world():
    env = BipedSlopeEnv(world=World(healthy_reward=2.0, ctrl_cost_weight=0.5), healthy_reward=1.0)
    assert env.world == World(healthy_reward=1.0, ctrl_cost_weight=0.5)
    env.reset(seed=0)
    assert env.step(np.zeros(6))[4]["reward_healthy"] == 1.0


def test_fields_are_normalised_and_checked():
    w = World(slope_range_deg=[-2, 3], randomization=None, supply_voltage=12)
    assert w.slope_range_deg == (-2.0, 3.0) and w.supply_voltage == 12.0
    assert w.randomization == Randomization()
    assert World().replace(terrain="ramps").terrain == "ramps"
    with pytest.raises(ValueError, match="low <= high"):
        World(slope_range_deg=(3, -3))
    with pytest.raises(ValueError, match="termination_penalty"):
        GaitWorld(termination_penalty=-1.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        w.terrain = "ramps"


def test_unknown_keywords_and_foreign_worlds_raise():
    with pytest.raises(TypeError, match="unexpected keyword argument 'slope_range'"):
        BipedSlopeEnv(slope_range=(-2, 2))
    with pytest.raises(TypeError, match="tracking_reward_weight"):  # the gait env's, not BipedSlope-v0's
        gym.make("BipedSlope-v0", tracking_reward_weight=1.0)
    with pytest.raises(ValueError, match="termination_penalty"):
        BipedSlopeEnv(world=GaitWorld(termination_penalty=1.0))
    with pytest.raises(TypeError, match="world must be"):
        BipedSlopeEnv(world={"terrain": "plane"})
    env = BipedSlopeGaitEnv(world=World(healthy_reward=1.0), termination_penalty=2.0)  # a World grows
    assert env.world == GaitWorld(healthy_reward=1.0, termination_penalty=2.0)


@pytest.mark.parametrize("cls", CLASSES)
def test_pickle_and_copy_give_the_same_env(cls):
    env = cls(slope_range_deg=(-4, 4), ctrl_cost_weight=0.2, observe_slope=True)
    for clone in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        assert type(clone) is cls and clone.world == env.world
        assert clone.observation_space == env.observation_space
        assert _same(_steps(clone), _steps(env))
    assert not env._ezpickle_args  # by keyword


def test_set_ranges_keeps_the_world_current():
    env = BipedSlopeEnv()
    env.set_ranges(slope_range_deg=(-1, 1))
    assert env.world.slope_range_deg == (-1.0, 1.0) and env.world.cross_slope_range_deg == (0.0, 0.0)


@pytest.mark.parametrize("cls", [BipedSlopeEnv, BipedSlopeGaitEnv])
def test_the_docstring_names_every_reward_term_and_world_field_of_its_class(cls):
    doc = cls.__doc__
    rewards = doc[doc.index("## Rewards") :]
    rewards = rewards[: rewards.index("## ", 3)]
    for term in cls.REWARD_TERMS:
        assert f"`{term.key}" in rewards and f"{term.weight}" in rewards, term
    arguments = doc[doc.index("## Arguments") :]
    for name in cls.WORLD.own_field_names():
        assert f"`{name}`" in arguments, name


@pytest.mark.parametrize(
    "env_id, kwargs, keys",
    [
        ("BipedSlope-v0", {}, ["forward", "healthy", "ctrl"]),
        ("BipedSlopeResidual-v0", {}, ["forward", "healthy", "ctrl"]),
        ("BipedSlopeGait-v0", {}, ["forward", "healthy", "ctrl"]),
        (
            "BipedSlopeGait-v0",
            {"command_speed_range": (0.02, 0.04), "tracking_reward_weight": 1.0, "overload_cost_weight": 2.0},
            ["forward", "healthy", "ctrl", "tracking", "overload"],
        ),
    ],
)
def test_every_term_computed_is_in_info_and_they_add_up(env_id, kwargs, keys):
    env = gym.make(env_id, **kwargs)
    env.reset(seed=0)
    _, r, *_, info = env.step(np.zeros(env.action_space.shape))
    assert sorted(k for k in info if k.startswith("reward_")) == sorted("reward_" + k for k in keys)
    terms = {t.key: t for t in reward_terms(type(env.unwrapped))}
    total = sum(-info[k] if terms[k].cost else info[k] for k in info if k.startswith("reward_"))
    assert r == pytest.approx(total, rel=1e-12, abs=1e-12)


def test_keywords_are_derived_from_the_signatures_and_the_world():
    assert env_kwarg_names("BipedSlope-v0") >= set(World.field_names()) | {"observe_slope", "frame_skip"}
    assert "world" not in env_kwarg_names("BipedSlope-v0")
    assert added_kwarg_names("BipedSlope-v0") == frozenset()
    assert added_kwarg_names("BipedSlopeResidual-v0") == {"residual_scale", "base_policy"}
    gait = added_kwarg_names(BipedSlopeGaitEnv)
    assert gait >= set(GaitWorld.own_field_names()) | {"rate_max", "command_speed_range", "tracking_sigma"}
    assert not gait & env_kwarg_names(BipedSlopeEnv)
    params = inspect.signature(BipedSlopeEnv.__init__).parameters
    assert all(params[n].default == d for n, d in World.defaults().items())
    for env_id in ("BipedSlope-v0", "BipedSlopeResidual-v0", "BipedSlopeGait-v0"):
        gym.make(env_id, **{n: World.defaults()[n] for n in World.field_names()}).close()


def test_the_evaluation_world_is_every_world_field():
    assert WORLD_KWARGS == GaitWorld.field_names()
    assert set(WORLD_KWARGS) >= {"randomization", "terrain", "forward_reward_weight", "housing_temp_range_c"}


def test_a_model_trained_on_another_physics_is_evaluated_on_the_default(tmp_path):
    """A saved model whose env had a cheaper physics (timestep, frame_skip) runs on the default physics in
    an evaluation, unless the job sets one (eval.runner.PHYSICS_DEFAULTS)."""
    import json
    import shutil

    from biped_slope_env.eval.runner import PHYSICS_DEFAULTS, build_policy_envs

    assert PHYSICS_DEFAULTS == {"timestep": 0.001, "frame_skip": 10}
    root = __import__("pathlib").Path(__file__).resolve().parents[2]
    model = tmp_path / "model"
    shutil.copytree(root / "models" / "residual", model)
    meta = json.loads((model / "meta.json").read_text())
    meta["env_kwargs"].update(timestep=0.002, frame_skip=5)
    (model / "meta.json").write_text(json.dumps(meta))
    envs, policy = build_policy_envs(str(model), None, 1)
    assert policy.env_kwargs["timestep"] == 0.002  # what it was trained on
    base = envs[0].unwrapped
    assert base.model.opt.timestep == 0.001 and base.frame_skip == 10 and base.dt == 0.01
    envs, _ = build_policy_envs(str(model), {"timestep": 0.002, "frame_skip": 5}, 1)
    base = envs[0].unwrapped
    assert base.model.opt.timestep == 0.002 and base.frame_skip == 5 and base.dt == 0.01
