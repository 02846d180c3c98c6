"""``biped-slope bench-speed``: how close env.step comes to the raw MuJoCo limit, side by side.

    biped-slope bench-speed [--json FILE] [--md FILE] [--seconds S] [--config YAML]
                            [--ppo-override KEY=VALUE ...] [--ppo-rollouts N] [--ppo-rounds N]
                            [--start-method M]

One run measures, on this machine and in this process (the measurements: :mod:`.measure`, their
markdown: :mod:`.report`):

- **Control loops** (``loops``): ``env.step`` at the default 100 Hz control rate with a zero action, under
  the joint hold (standing), with ``CoPWalkingPolicy`` in the loop (walking), and through the residual
  wrapper with an SB3 policy's forward pass; Gymnasium's ``Walker2d-v5`` (frame skip 4, zero action)
  the same way, as the peer. Each loop is timed in blocks against bare ``mj_step`` replayed on the
  states it visited (``measure_loop``): ``fraction = raw / loop`` and ``overhead = loop - raw`` (us per
  control step), also from CPU time (``cpu_fraction_of_raw``, ``cpu_overhead_us``). ``loop`` is the
  controller (or SB3 forward pass) plus ``env.step`` of the ``gym.make`` env (with Gymnasium's wrappers,
  as a user runs it); the controller's cost is also given alone. The walking loop runs a second time on
  ``terrain="ramps"`` (``RAMPS_KWARGS``): ``terrain_cost`` is its loop and raw time over the plane's.
- **Vector env** (``vector``): env steps/s of ``BipedSlopeVecEnv`` (16 envs in one process, the physics
  in one thread per usable core) against the physical limit, ``cores x raw single-thread control
  steps/s`` (``measure_vector``). Cases: zero action; the CoP gait in the loop
  (``BipedSlopeResidual-v0`` at zero residual: the gait runs in each env's step, in the env's thread,
  bit for bit the gait on ``BipedSlope-v0``); the CoP gait as one batched ``CoPWalkingPolicy.predict``
  on all the observations in the calling thread; zero action on one thread (the thread scaling); zero
  action with each env's whole ``step`` per thread instead of the engine's phases; zero action with each
  env's own after-physics phase instead of the rows' (``envs.rows``). Beside them, the
  ceiling: bare ``mj_step`` on 16 MjData in one thread and in one thread per core (``bare_physics``).
- **One step by phase** (``phase_profile``): us per control step in ``before_physics``, ``physics`` and
  ``after_physics`` of one ``BipedSlope-v0`` and one ``BipedSlopeLoco-v0`` (zero action), and the share
  of the step spent outside the physics (``measure_phase_profile``); and ``rows_profile``, the
  after-physics phase over 16 rows against each env's own, us per env step (``measure_rows_profile``).
- **Batched controller** (``cop_predict``): us per ``CoPWalkingPolicy.predict`` call on ``n`` rows of
  walking observations, vectorised over the rows against one ``WalkingGait`` per row.
- **Workers** (``workers``): total env steps/s of SB3's ``SubprocVecEnv`` and Gymnasium's
  ``AsyncVectorEnv`` with 1 and 2 worker processes (one env each, zero actions, autoreset), the ratios.
- **PPO** (``ppo``, ``ppo_walker2d``, ``ppo_physics_only``, ``ppo_null``): env steps/s of
  ``model.learn`` for the residual config (``configs/ppo_residual.yaml``, built by ``biped-slope
  train``'s own functions, on its ``vec_env``) over ``ppo_rollouts`` rollouts, the time split into
  collection and update; and the same PPO (the same config and hyperparameters, built the same way) on
  ``Walker2d-v5`` in SB3's ``DummyVecEnv``, as the peer; ``ppo_rounds`` rounds of every run in turn, the
  fastest round of each (``rounds_env_steps_per_s``: every round's rate). Beside them the two ceilings
  of any engine (``measure.measure_ppo``): the config env's physics alone, ``mj_step`` on states a walk
  of the env visited with no env Python (``ReplayPhysicsEnv``, on the config's threaded vec env), and an
  env that does nothing (PPO's own cost per step). The target ``ppo_physics_only_over_walker2d`` tells
  whether ``ppo_residual_over_walker2d``'s goal is within the physics' reach at all.
- **Memory** (``memory``): RSS growth per env created in this process, and the RSS of each worker.

A part that cannot run is reported as ``"not available: <why>"`` rather than failing the run.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import torch
import tyro

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import write_files
from biped_slope_env.experiments.bench_speed import measure as speed
from biped_slope_env.experiments.bench_speed.report import to_markdown
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions
from biped_slope_env.training.config import TrainConfig
from biped_slope_env.validation import check_int

START_METHODS = ("fork", "forkserver", "spawn")
RAMPS_KWARGS = {"terrain": "ramps", "slope_range_deg": (-10.0, 10.0)}
VECTOR_CASES: dict[str, dict[str, Any]] = {
    "zero_action": {},
    "cop_gait_in_env": {"env_id": "BipedSlopeResidual-v0", "residual_scale": 0.0},
    "cop_gait_batched_predict": {"batched_cop": True},
    "zero_action_one_thread": {"n_threads": 1},
    "zero_action_whole_steps": {"phases": False},
    "zero_action_env_after_physics": {"rows": False},
}
# The PPO runs (result key: measure_ppo's peer): the config's env, the peer, and the two ceilings.
PPO_RUNS = {"ppo": "env", "ppo_walker2d": "walker2d", "ppo_physics_only": "physics_only", "ppo_null": "null"}
TARGETS = {
    "fraction_in_physics_with_cop_walking": 0.85,
    "overhead_above_walker2d_us": 15.0,
    "worker_scaling_2_over_1": 1.7,
    "ppo_env_steps_per_s": 3000.0,
    "vector_zero_action_fraction_of_limit": 0.75,
    "vector_cop_gait_fraction_of_limit": 0.6,
    "vector_thread_scaling_2_over_1": 1.6,
    "ppo_residual_over_walker2d": 1.2,
}


def _loops(seconds: float, config: str | Path) -> dict[str, Any]:
    env_id, walking = "BipedSlope-v0", "BipedSlope-v0, CoPWalkingPolicy (walking)"

    def cop(env):
        return speed.policy_act(make_policy("cop", env))

    def residual() -> dict[str, Any]:  # an untrained SB3 policy of the config's architecture in the loop
        cfg = TrainConfig.load(config)
        what = f"{cfg.env_id} {cfg.env_kwargs}, SB3 {cfg.policy} forward pass"
        act = functools.partial(speed.ppo_act, cfg)
        return speed.measure_env_loop(what, cfg.env_id, act, seconds, **cfg.env_kwargs)

    def hold(env):
        return speed.policy_act(make_policy("hold", env))

    zero = functools.partial(speed.zero_act, dtype=np.float64)  # a float64 zero, as np.zeros(6) gives
    loop, maybe = speed.measure_env_loop, speed.or_not_available
    return {
        "zero_action": loop(f"{env_id}, zero action", env_id, zero, seconds),
        "standing_hold": loop(f"{env_id}, HoldPolicy (standing)", env_id, hold, seconds),
        "cop_walking": maybe(loop, walking, env_id, cop, seconds),
        "cop_walking_ramps": maybe(loop, f"{walking}, {RAMPS_KWARGS}", env_id, cop, seconds, **RAMPS_KWARGS),
        "residual_sb3": maybe(residual),
        "walker2d_v5": maybe(
            loop, "Gymnasium Walker2d-v5, zero action", "Walker2d-v5", speed.zero_act, seconds
        ),
    }


def _vector(seconds: float) -> dict[str, Any]:
    out = {
        name: speed.or_not_available(speed.measure_vector, seconds, **kw) for name, kw in VECTOR_CASES.items()
    }
    zero, one = out["zero_action"], out["zero_action_one_thread"]
    if _ran(zero, one):
        out["thread_scaling"] = zero["env_steps_per_s"] / one["env_steps_per_s"]
    out["bare_physics"] = speed.or_not_available(speed.measure_bare_physics, seconds)
    return out


def _ppo_rounds(ppo_args: tuple, rounds: int) -> dict[str, Any]:
    """Every PPO run of :data:`PPO_RUNS`, ``rounds`` rounds of all of them in turn (the machine's load
    drifts between runs a few seconds apart): each run's fastest round, with every round's rate."""
    runs: dict[str, list[Any]] = {name: [] for name in PPO_RUNS}
    for _ in range(rounds):
        for name, peer in PPO_RUNS.items():
            runs[name].append(speed.or_not_available(speed.measure_ppo, *ppo_args, peer=peer))
    out: dict[str, Any] = {}
    for name, rs in runs.items():
        ran = [r for r in rs if _ran(r)]
        if not ran:  # "not available: <why>"
            out[name] = rs[0]
            continue
        rates = [r["env_steps_per_s"] if _ran(r) else None for r in rs]
        out[name] = {**max(ran, key=lambda r: r["env_steps_per_s"]), "rounds_env_steps_per_s": rates}
    return out


def _ran(*parts: Any) -> bool:
    """Whether the parts ran (a part that ran is a dict, one that did not a "not available" string)."""
    return all(isinstance(p, dict) for p in parts)


def _met(value: float | None, goal: float | None, higher: bool) -> bool | None:
    return None if value is None or goal is None else bool(value >= goal if higher else value <= goal)


def _target(value: float | None, goal: float | None, cpu: tuple | None = None, higher: bool = True) -> dict:
    """A target against its value from wall-clock time (the definition), and ``cpu``: (value, goal) from
    CPU time."""
    out = {"target": goal, "value": value, "met": _met(value, goal, higher)}
    if cpu is not None:
        out.update(value_cpu_time=cpu[0], target_cpu_time=cpu[1], met_cpu_time=_met(*cpu, higher))
    return out


def _targets(res: dict[str, Any]) -> dict[str, Any]:
    """The issue's targets against this run."""
    cop, walker = res["loops"]["cop_walking"], res["loops"]["walker2d_v5"]
    sub, ppo, peer = res["workers"].get("subproc"), res["ppo"], res["ppo_walker2d"]
    physics = res["ppo_physics_only"]

    def fraction(part: Any, key: str, name: str) -> dict[str, Any]:
        goal = TARGETS[name]
        return _target(part[key], goal, (part[f"cpu_{key}"], goal)) if _ran(part) else _target(None, goal)

    extra = TARGETS["overhead_above_walker2d_us"]
    overhead = (
        (
            cop["overhead_us"],
            walker["overhead_us"] + extra,
            (cop["cpu_overhead_us"], walker["cpu_overhead_us"] + extra),
        )
        if _ran(cop, walker)
        else (None, None)
    )
    return {
        "fraction_in_physics_with_cop_walking": fraction(
            cop, "fraction_of_raw", "fraction_in_physics_with_cop_walking"
        ),
        "overhead_us_with_cop_walking": _target(*overhead, higher=False),
        "worker_scaling_2_over_1_subproc": _target(
            sub["ratio_2_over_1"] if _ran(sub) else None, TARGETS["worker_scaling_2_over_1"]
        ),
        "vector_zero_action_fraction_of_limit": fraction(
            res["vector"]["zero_action"], "fraction_of_limit", "vector_zero_action_fraction_of_limit"
        ),
        "vector_cop_gait_fraction_of_limit": fraction(
            res["vector"]["cop_gait_in_env"], "fraction_of_limit", "vector_cop_gait_fraction_of_limit"
        ),
        "vector_thread_scaling_2_over_1": _target(
            res["vector"].get("thread_scaling"), TARGETS["vector_thread_scaling_2_over_1"]
        ),
        "ppo_residual_over_walker2d": _target(
            ppo["env_steps_per_s"] / peer["env_steps_per_s"] if _ran(ppo, peer) else None,
            TARGETS["ppo_residual_over_walker2d"],
        ),
        "ppo_env_steps_per_s": _target(
            ppo["env_steps_per_s"] if _ran(ppo) else None, TARGETS["ppo_env_steps_per_s"]
        ),
        # The ceiling: the same PPO on the config env's physics alone, against the same goal.
        "ppo_physics_only_over_walker2d": _target(
            physics["env_steps_per_s"] / peer["env_steps_per_s"] if _ran(physics, peer) else None,
            TARGETS["ppo_residual_over_walker2d"],
        ),
    }


# --ppo-override KEY=VALUE, once per override
PpoOverrides = Annotated[tyro.conf.UseAppendAction[tuple[str, ...]], tyro.conf.arg(name="ppo-override")]


def bench_speed(
    json_path: opt.JsonPath = None,
    md_path: opt.MdPath = None,
    seconds: float = 3.0,
    config: str = "configs/ppo_residual.yaml",
    ppo_overrides: Annotated[
        tyro.conf.UseAppendAction[tuple[str, ...]], tyro.conf.arg(name="ppo-override")
    ] = (),
    ppo_rollouts: int = 2,
    ppo_rounds: int = 3,
    start_method: Literal["fork", "forkserver", "spawn"] | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """Run every measurement; print the markdown, write the JSON and markdown; return the result.

    Args:
        json_path: write the result to this JSON file.
        md_path: write the markdown tables to this file.
        seconds: time per measurement [s].
        config: PPO config of the residual runs.
        ppo_overrides: overrides of the PPO config, ``KEY=VALUE``.
        ppo_rollouts: PPO rollouts to time.
        ppo_rounds: rounds of the PPO runs (each round runs every env in turn; the fastest round of each).
        start_method: start method of the worker processes (default: each vec env's own).
        argv: the command line to record (default: ``sys.argv``).
    """
    if not (isinstance(seconds, int | float) and math.isfinite(seconds) and seconds > 0):
        raise ValueError(f"seconds must be a finite number > 0, got {seconds!r}")
    check_int("ppo_rollouts", ppo_rollouts, 1)
    check_int("ppo_rounds", ppo_rounds, 1)
    if start_method is not None and start_method not in START_METHODS:
        raise ValueError(f"start_method must be one of {START_METHODS} or None, got {start_method!r}")
    torch.set_num_threads(1)
    res: dict[str, Any] = {
        "command": command_line(argv),
        "machine": speed.machine(),
        "load_average_at_start": speed.load_average(),
        "versions": versions(),
        "settings": {
            "seconds": seconds,
            "block": speed.BLOCK,
            "min_blocks": speed.MIN_BLOCKS,
            "seed": speed.SEED,
        },
        "memory": speed.measure_memory(),
        "loops": _loops(seconds, config),
    }
    stand, walk = res["loops"]["standing_hold"], res["loops"]["cop_walking"]
    res["raw_mj_step_per_s"] = {
        "standing": stand["raw_physics_steps_per_s"],
        "walking": walk["raw_physics_steps_per_s"] if isinstance(walk, dict) else walk,
    }
    res["controller_us_per_call"] = {"cop_walking": walk["controller_us"] if isinstance(walk, dict) else walk}
    res["vector"] = _vector(seconds)
    res["cop_predict"] = speed.or_not_available(speed.measure_cop_predict)
    res["phase_profile"] = {
        env_id: speed.or_not_available(speed.measure_phase_profile, env_id, max(400, round(1000 * seconds)))
        for env_id in speed.PROFILE_IDS
    }
    res["rows_profile"] = speed.or_not_available(speed.measure_rows_profile)
    res["terrain_cost"] = speed.terrain_cost(walk, res["loops"]["cop_walking_ramps"])
    res["workers"] = speed.measure_worker_scaling(seconds, start_method)
    ppo_args = (config, list(ppo_overrides), ppo_rollouts)
    res.update(_ppo_rounds(ppo_args, ppo_rounds))
    res["targets"] = _targets(res)
    res["load_average_at_end"] = speed.load_average()

    md = to_markdown(res, RAMPS_KWARGS["slope_range_deg"])
    print(md, end="")
    write_files(res, md, json_path or None, md_path or None, indent=2)
    return res
