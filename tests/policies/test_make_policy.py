"""make_policy, the one policy factory: every spec kind, the aliases, bad specs, kwargs, one load."""

import os
import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import biped_slope_env  # noqa: F401  (registers the env ids)
from biped_slope_env.control.gait import GAITS
from biped_slope_env.errors import UsageError
from biped_slope_env.eval.runner import run_episode
from biped_slope_env.experiments.evaluate import evaluate
from biped_slope_env.model import constants as C
from biped_slope_env.policies import CoPWalkingPolicy, HoldPolicy, ZeroPolicy, make_policy
from biped_slope_env.policies import registry as tp
from biped_slope_env.training import saved_policy as sp

ROOT = Path(__file__).resolve().parents[2]
RESIDUAL = ROOT / "models" / "residual"


@pytest.fixture
def env():
    e = gym.make("BipedSlope-v0")
    yield e
    e.close()


@pytest.mark.parametrize(
    ("spec", "cls"), [("cop", CoPWalkingPolicy), ("cop_fast", CoPWalkingPolicy), ("hold", HoldPolicy)]
)
def test_analytic_specs_build_and_predict(env, spec, cls):
    policy = make_policy(spec, env)
    assert isinstance(policy, cls)
    obs, _ = env.reset(seed=0)
    action, state = policy.predict(obs, episode_start=np.array([True]))
    assert action.shape == (C.N_ACTUATORS,) and state is None and np.isfinite(action).all()
    batch, _ = policy.predict(np.stack([obs, obs]), episode_start=np.array([True, True]))
    assert batch.shape == (2, C.N_ACTUATORS)


def test_zero_and_hold_need_no_env(env):
    obs, _ = env.reset(seed=0)
    assert isinstance(make_policy("zero"), ZeroPolicy)
    assert not make_policy("zero").predict(obs)[0].any()
    assert make_policy("hold").predict(obs)[0].shape == (C.N_ACTUATORS,)


def test_cop_fast_is_the_fast_gait(env):
    assert make_policy("cop", env).gait == GAITS["paper"]
    assert make_policy("cop_fast", env).gait == GAITS["fast"]


def test_kwargs_pass_through(env):
    """A cop with GAITS["fast"] walks as cop_fast does, and differently from the paper gait."""
    assert make_policy("cop", env, gait=GAITS["fast"]).gait == GAITS["fast"]
    hold = make_policy("hold", env, kp=1.0, kd=0.5)
    assert (hold.kp == 1.0).all() and (hold.kd == 0.5).all()
    steps = 150
    paper = run_episode(env, make_policy("cop", env), 0.0, 0.0, 0, steps, 0.0)
    fast = run_episode(env, make_policy("cop", env, gait=GAITS["fast"]), 0.0, 0.0, 0, steps, 0.0)
    named = run_episode(env, make_policy("cop_fast", env), 0.0, 0.0, 0, steps, 0.0)
    assert fast["distance_m"] == named["distance_m"]
    assert fast["distance_m"] != paper["distance_m"]
    with pytest.raises(TypeError):
        make_policy("zero", env, gait=GAITS["fast"])  # an argument the constructor does not take


@pytest.mark.parametrize("spec", ["nope", "models/nothing-here", 42, None])
def test_bad_spec_names_what_is_allowed(spec):
    with pytest.raises(UsageError, match="policy must be one of") as e:
        make_policy(spec)
    for name in ("cop", "cop_fast", "hold", "zero", "residual", "residual_rand", "scratch", "fast"):
        assert repr(name) in str(e.value)
    assert "folder of a trained model" in str(e.value)


def test_missing_shipped_model_says_how_to_train_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no models/ here
    with pytest.raises(UsageError, match="configs/ppo_residual.yaml"):
        make_policy("residual")


@pytest.mark.skipif(not (RESIDUAL / "model.zip").is_file(), reason="models/residual is not shipped here")
def test_saved_model_and_alias(monkeypatch):
    monkeypatch.chdir(ROOT)
    saved = make_policy(str(RESIDUAL))
    assert isinstance(saved, sp.SavedPolicy)
    assert make_policy("residual") is saved  # the alias resolves to the same folder, loaded once
    assert make_policy(RESIDUAL) is saved  # a Path too
    env = saved.make_env()
    try:
        obs, _ = env.reset(seed=0)
        assert saved.predict(obs)[0].shape == (C.N_ACTUATORS,)
        assert saved.predict(np.stack([obs] * 3))[0].shape == (3, C.N_ACTUATORS)
        assert make_policy("residual", env) is saved  # its own env fits
    finally:
        env.close()
    plain = gym.make("BipedSlope-v0")  # 30-dim observations, the model takes 33
    try:
        with pytest.raises(UsageError, match="incompatible"):
            make_policy("residual", plain)
    finally:
        plain.close()
    for alias, folder in tp.SHIPPED_MODELS.items():
        assert tp.saved_model_path(alias) == Path(folder)


@pytest.mark.skipif(not (RESIDUAL / "model.zip").is_file(), reason="models/residual is not shipped here")
def test_saved_model_loads_once_per_evaluate(tmp_path, monkeypatch):
    """One `evaluate` (its checks, its episodes) and the runs after it load a model once."""
    model = tmp_path / "model"
    shutil.copytree(RESIDUAL, model)  # a fresh path: not yet in the process's cache
    loads = []

    class Counting(sp.SavedPolicy):
        def __init__(self, path, device="cpu"):
            loads.append(Path(path))
            super().__init__(path, device)

    monkeypatch.setattr(sp, "SavedPolicy", Counting)
    evaluate(str(model), slopes=[0.0, 2.0], episodes=2, seconds=0.1, backend="serial")
    assert len(loads) == 1
    evaluate(str(model), slopes=[0.0], episodes=1, seconds=0.1, backend="serial")
    tp.resolve_policies([str(model)], "models/residual", "models/scratch")
    assert len(loads) == 1
    mtime = (model / "model.zip").stat().st_mtime_ns
    os.utime(model / "model.zip", ns=(mtime, mtime + 10**9))  # written anew: loaded anew
    make_policy(model)
    assert len(loads) == 2


def test_checking_a_saved_model_does_not_load_its_weights(monkeypatch):
    """A job's main process checks a spec that its workers will load: the check reads the archive and
    builds the env, and never loads the model (a SavedPolicy built here would fail the test)."""
    from biped_slope_env.eval.checks import check_model_path
    from biped_slope_env.policies.registry import check_saved, resolve_policies

    saved_policy = sp

    def no_load(*args, **kwargs):
        raise AssertionError("the check loaded the model")

    monkeypatch.setattr(saved_policy.SavedPolicy, "__init__", no_load)
    monkeypatch.setattr(saved_policy, "load_saved_policy", no_load)  # nor from the process's cache
    check_model_path("models/residual")
    check_saved("dynamic")
    use, skipped = resolve_policies("cop,residual,dynamic", "models/residual", "models/scratch")
    assert [label for label, _ in use] == ["cop", "residual", "dynamic"] and skipped == {}
