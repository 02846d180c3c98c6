"""BipedSlope-v0's after-physics phase over rows (envs.rows.BaseRows, run by the vector engine's step loop):
each row has the bits of the env's own phase, in every value a step returns, and leaves the env's state
as its own step would."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from bits import same

import biped_slope_env  # noqa: F401
from biped_slope_env.envs.biped_slope_v0 import BipedSlopeEnv
from biped_slope_env.envs.rows import BaseRows, ResidualRows, rows_of
from biped_slope_env.vector.engine import EnvSteps, EnvThreads

N, STEPS, EPISODE = 4, 120, 40


GAIT_STATE = ("t", "phase", "t_phase", "t_ss", "t_sw", "k", "steps", "P_d", "X_d", "X", "dwell", "tau_ds")


def _state(env) -> tuple:
    core = env.unwrapped
    state = core.row_state(), list(core.thermal.winding), list(core.thermal.housing)
    if hasattr(core, "core"):  # the residual env: its composition and its base gait
        gaits = getattr(core.base, "controllers", [])
        state += (
            core.core.base_action,
            core.core.phase,
            [[getattr(g, n) for n in GAIT_STATE] for g in gaits],
        )
    return state


def _runs(kwargs, actions, spoil=None, env_id="BipedSlope-v0"):
    """The same envs and actions stepped by the engine's loop (rows on) and alone: every step's result
    and each env's state after it. ``spoil(k, envs)`` runs before step k in both."""
    out = []
    for by_rows in (True, False):
        envs = [gym.make(env_id, max_episode_steps=EPISODE, **kwargs) for _ in range(N)]
        steps = EnvSteps(envs, EnvThreads(N, 2), rows=by_rows)
        assert (steps.rows is not None) is by_rows
        run = [[e.reset(seed=5 + i) for i, e in enumerate(envs)]]
        for k, a in enumerate(actions):
            if spoil is not None:
                spoil(k, envs)
            results = steps.step(a) if by_rows else [e.step(x) for e, x in zip(envs, a, strict=True)]
            run.append([*results, [_state(e) for e in envs]])
            for i, r in enumerate(results):
                if r[2] or r[3]:
                    run[-1].append(envs[i].reset(seed=100 * k + i))
        steps.threads.close()
        out.append((run, steps.row_steps))
    return out


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"drive": "current", "slope_range_deg": (-12.0, 12.0)},
        {"randomization": "default", "randomization_share": 0.5},
        {"ambient_temp_c": 124.0, "truncate_on_overheat": True},
    ],
    ids=["nominal", "current-drive", "half-randomised", "overheat"],
)
def test_rows_are_the_envs_own_steps_bit_for_bit(kwargs):
    actions = np.random.default_rng(1).uniform(-1.2, 1.2, (STEPS, N, 6)).astype(np.float32)
    (by_rows, n_rows), (alone, _) = _runs(kwargs, actions)
    assert same(by_rows, alone)
    assert n_rows > 0  # the rows ran
    done = [r for step in alone[1:] for r in step[:N] if r[2] or r[3]]
    assert done  # episodes ended (falls, time limits, or overheating) inside the run
    if "truncate_on_overheat" in kwargs:
        assert any(r[4]["truncation_reason"] == "overheated" for r in done)
    if "randomization" in kwargs:
        assert n_rows < N * STEPS  # the randomised episodes ran as the envs' own


@pytest.mark.parametrize(
    "kwargs",
    [
        {},
        {"base_policy": "cop_fast", "residual_scale": 0.5},
        {"randomization": "default", "randomization_share": 0.5},
    ],
    ids=["cop", "cop_fast", "half-randomised"],
)
def test_residual_rows_are_the_envs_own_steps_bit_for_bit(kwargs):
    """BipedSlopeResidual-v0 over rows (envs.rows.ResidualRows): the composition, the base's steps and
    every value a step returns are the env's own, bit for bit."""
    actions = np.random.default_rng(3).uniform(-1.2, 1.2, (STEPS, N, 6)).astype(np.float32)
    (by_rows, n_rows), (alone, _) = _runs(kwargs, actions, env_id="BipedSlopeResidual-v0")
    assert same(by_rows, alone)
    assert n_rows > 0
    assert {"base_action", "residual", "action", "phase_features"} <= set(alone[1][0][4])
    if "randomization" in kwargs:
        assert n_rows < N * STEPS


def test_a_residual_row_with_a_mujoco_warning_is_left_to_its_env():
    def spoil(k, envs):
        if k == 10:
            envs[1].unwrapped.data.qvel[0] = np.inf

    actions = np.zeros((20, N, 6), np.float32)
    (by_rows, n_rows), (alone, _) = _runs({}, actions, spoil, env_id="BipedSlopeResidual-v0")
    assert same(by_rows, alone)
    assert by_rows[11][1][4]["truncation_reason"].startswith("mujoco_warning")
    assert n_rows == N * 20 - 1


def test_a_row_with_a_mujoco_warning_is_left_to_its_env():
    def spoil(k, envs):  # a bad velocity: MuJoCo warns and resets the data in the next mj_step
        if k == 10:
            envs[2].unwrapped.data.qvel[0] = np.inf

    actions = np.zeros((20, N, 6))
    (by_rows, n_rows), (alone, _) = _runs({}, actions, spoil)
    assert same(by_rows, alone)
    assert by_rows[11][2][4]["truncation_reason"].startswith("mujoco_warning")
    assert n_rows == N * 20 - 1


def test_rows_need_the_base_env_with_one_set_of_constants():
    base = [gym.make("BipedSlope-v0").unwrapped for _ in range(2)]
    assert BaseRows.supports(base)
    assert not BaseRows.supports([base[0], gym.make("BipedSlope-v0", ctrl_cost_weight=0.5).unwrapped])
    residual = [gym.make("BipedSlopeResidual-v0").unwrapped for _ in range(2)]
    assert not BaseRows.supports(residual) and ResidualRows.supports(residual)
    assert isinstance(rows_of(residual), ResidualRows) and isinstance(rows_of(base), BaseRows)
    other_scale = gym.make("BipedSlopeResidual-v0", residual_scale=0.3).unwrapped
    assert (
        not ResidualRows.supports([residual[0], other_scale]) and rows_of([residual[0], other_scale]) is None
    )
    with pytest.raises(ValueError, match="BipedSlopeResidualEnv itself .* one residual_scale"):
        ResidualRows(base)
    with pytest.raises(ValueError, match="BipedSlopeEnv itself"):
        BaseRows([gym.make("BipedSlopeLoco-v0").unwrapped])
    assert not gym.make("BipedSlope-v0", terrain="ramps").unwrapped.rows_ready()
    env = gym.make("BipedSlope-v0").unwrapped
    env.reset(seed=0)
    assert env.rows_ready() and isinstance(env, BipedSlopeEnv)
    env.push([0.1, 0.0, 0.0])
    assert not env.rows_ready()  # a push runs in the env's own phase


def test_the_overheat_switch_and_the_control_period_are_read_as_the_env_reads_them():
    def spoil(k, envs):  # the world's switch turned on mid-episode; a new timestep from the next reset on
        if k == 3:
            for e in envs:
                e.unwrapped.world = e.unwrapped.world.replace(truncate_on_overheat=True)
        if k == 0:
            envs[1].unwrapped.model.opt.timestep = 0.0008

    actions = np.random.default_rng(2).uniform(-1.2, 1.2, (60, N, 6))
    (by_rows, n_rows), (alone, _) = _runs({"ambient_temp_c": 124.0}, actions, spoil)
    assert same(by_rows, alone) and n_rows > 0
    done = [r for step in alone[1:] for r in step[:N] if r[2] or r[3]]
    assert any(r[4]["truncation_reason"] == "overheated" for r in done)
