"""``biped-slope evaluate``: run a policy on a grid of slopes, measure each episode, summarise with 95 % CIs.

    biped-slope evaluate --policy {cop,hold,zero,PATH} --slopes -5 0 5 [--cross-slopes 0] --episodes 10
                         --seconds 60 --seed 0 --json FILE [--md FILE] [--success-distance M]
                         [--randomization {default,TERM,...}] [--ramps LOW HIGH] [--workers N]
                         [--backend B] [--address ADDR]

``--ramps LOW HIGH`` replaces the slopes by ramps (``terrain="ramps"``): every episode walks a profile
of segments whose gradients the env draws from [LOW, HIGH] deg (seeded; lengths 0.3-1.0 m), one cell
per cross slope, labelled ``slope_deg`` null (``ramps`` in the table); each record holds its profile.

Every (slope, cross slope) pair of the grid gets ``--episodes`` episodes with the seeds ``seed, seed+1,
...`` (the seed draws the small initial root velocity; the same seeds on every cell and for every
policy). ``PATH`` is a model folder written by ``biped-slope train`` (``model.zip``, ``vecnormalize.pkl``,
``meta.json``); the env it was trained on (for a residual, ``BipedSlopeResidual-v0`` with its base
controller) is rebuilt from ``meta.json``. The policy sees only its observation; the measurements below
read the simulator.

Each episode's record and its definitions: :mod:`biped_slope_env.eval.metrics`; per cell (``summary``):
success and fall rates with Wilson 95 % intervals, means with Student-t 95 % intervals
(:mod:`biped_slope_env.eval.stats`). Success: no fall, the full episode, and at least
``--success-distance`` along the slope; by default 0.6 m per 60 s, scaled linearly with ``--seconds``.

``--randomization`` turns on domain randomisation (``biped_slope_env.sim.randomization``): ``default`` (every
term at its default range) or the names of terms, each at its default range; each episode's draw is in
its record (``randomization``, ``friction_insufficient``).

Episodes are independent (each reset with its seed). They run ``EPISODE_BATCH`` at a time side by
side in one process (:func:`biped_slope_env.eval.runner.run_episodes`: one batched policy forward per
control step, the physics in threads), and the batches are sharded over ``--workers``: local processes
by default, Ray tasks with ``--backend ray`` or an ``--address`` / ``RAY_ADDRESS``
(:mod:`biped_slope_env.eval.distributed`); the records
are the same on every backend and bit for bit those of one episode at a time (a saved network runs on
fixed blocks of rows, ``SavedPolicy.predict``, so its rounding does not depend on the batch).

The layers below: :mod:`biped_slope_env.eval` (runner, metrics, statistics, checks, reports); the policy
comes from :func:`biped_slope_env.policies.registry.make_policy` (a saved model is loaded once per process).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import (
    check_angles,
    check_backend,
    check_command_speed,
    check_model_path,
    check_randomization,
    check_run_args,
)
from biped_slope_env.eval.metrics import DEFINITIONS, default_success_distance
from biped_slope_env.eval.outputs import write_files
from biped_slope_env.eval.report import markdown_table
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.stats import summarize
from biped_slope_env.model.motor import DEFAULT_DRIVE, SUPPLY_VOLTAGE, Drive
from biped_slope_env.policies.registry import NAMED_POLICIES
from biped_slope_env.provenance import command_line, versions

__all__ = ["evaluate"]


def _success_distance(value: float | None, seconds: float) -> float:
    """The distance [m] a successful episode covers: ``value``, or 0.6 m per 60 s of ``seconds``."""
    if value is None:
        return default_success_distance(seconds)
    if not math.isfinite(value):
        raise UsageError(f"success_distance must be finite, got {value}")
    return value


def _world_kwargs(
    policy: str,
    randomization: Any,
    drive: str,
    supply_voltage: float,
    command_speed: float | None,
    ramps: tuple[float, float] | None,
) -> dict[str, Any]:
    """The env kwargs of every task: the randomisation, a drive other than the default, the commanded
    speed, the ramps; UsageError for a bad one."""
    env_kwargs = {"randomization": randomization} if randomization is not None else {}
    try:
        Drive(drive, supply_voltage)
    except ValueError as e:
        raise UsageError(str(e)) from None
    if (drive, float(supply_voltage)) != (DEFAULT_DRIVE, SUPPLY_VOLTAGE):
        env_kwargs.update(drive=drive, supply_voltage=float(supply_voltage))
    if command_speed is not None:
        if policy in NAMED_POLICIES:
            raise UsageError(f"command_speed is for models trained at a commanded speed, not {policy!r}")
        env_kwargs["command_speed_mps"] = check_command_speed(command_speed)
    if ramps is not None:
        lo, hi = check_angles("ramps", ramps) if len(ramps) == 2 else (None, None)
        if lo is None or lo > hi:
            raise UsageError(f"ramps must be two angles LOW <= HIGH [deg], got {list(ramps)}")
        env_kwargs.update(terrain="ramps", slope_range_deg=[lo, hi])
    return env_kwargs


def evaluate(
    policy: str,
    slopes: Sequence[float] = (0.0,),
    cross_slopes: Sequence[float] = (0.0,),
    episodes: int = 10,
    seconds: float = 60.0,
    seed: int = 0,
    json_path: opt.JsonPath = None,
    md_path: opt.MdPath = None,
    success_distance: float | None = None,
    workers: int = 1,
    argv: opt.Argv = None,
    randomization: tuple[str, ...] | None = None,
    backend: opt.Backend = "auto",
    address: str | None = None,
    ramps: tuple[float, float] | None = None,
    drive: opt.Drive = "voltage",
    supply_voltage: float = 24.0,
    command_speed: float | None = None,
) -> dict[str, Any]:
    """Evaluate ``policy`` on every (slope, cross slope) of the grid; returns (and writes) the results.

    The signature is the command line's (``biped-slope evaluate``): its options and defaults are the
    parameters below, their help the ``Args:`` lines.

    Args:
        policy: cop (the CoP-feedback walking gait), cop_fast (it with the fastest hand-tuned
            GaitConfig), hold, zero, or the folder of a model saved by train (or a shipped model's
            name: one of `policies.registry.SHIPPED`).
        slopes: slopes along the walk [deg]
        cross_slopes: slopes across it [deg]
        episodes: episodes (seeds) per (slope, cross slope)
        seconds: episode length [s]
        seed: seed of the first episode of each cell
        json_path: write episodes and summary to this JSON file
        md_path: write the summary table to this markdown file
        success_distance: distance [m] a successful episode covers (default 0.6 m per 60 s, scaled with
            --seconds)
        workers: parallel workers (episodes are independent)
        argv: the command line, for the record (default: this process's)
        randomization: domain randomisation: default (every term) or term names, each at its default
            range
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        ramps: random ramps (segments 0.3-1.0 m) of gradients in [LOW, HIGH] deg instead of the slopes
        drive: the drive model (model/motor.py): voltage-mode drivers with a current limit (default), or
            current-mode drivers (the paper's wording)
        supply_voltage: the drivers' supply [V] (24 V is the winding's)
        command_speed: commanded speed [m/s] of a model trained at one (default: the top of its training
            range)

    Returns:
        ``{"meta", "summary", "episodes"}``: the run's settings and versions, the per-cell summary
        (:func:`~biped_slope_env.eval.stats.summarize`) and every episode's record
        (:data:`~biped_slope_env.eval.metrics.DEFINITIONS`).

    Raises:
        UsageError: A bad argument (the message names it), a policy that is none of the above, or a
            saved model whose files are missing, corrupt or do not fit its env.
    """
    slopes = check_angles("slopes", slopes)
    cross_slopes = check_angles("cross_slopes", cross_slopes)
    check_run_args(episodes, seconds, seed, workers)
    kind = check_backend(backend, workers, address)
    success_distance = _success_distance(success_distance, seconds)
    if policy not in NAMED_POLICIES:
        check_model_path(policy)
    randomization = check_randomization(randomization)
    env_kwargs = _world_kwargs(policy, randomization, drive, supply_voltage, command_speed, ramps)
    if ramps is not None:
        slopes = [None]
    world = env_kwargs or None
    tasks = [
        Task(policy, s, c, seed + i, world) for s in slopes for c in cross_slopes for i in range(episodes)
    ]
    records = run_tasks(
        tasks,
        seconds,
        success_distance,
        workers=workers,
        desc=f"evaluate {policy}",
        backend=backend,
        address=address,
    )
    summary = summarize(records)
    result = {
        "meta": {
            "policy": policy,
            "slopes_deg": slopes,
            "cross_slopes_deg": cross_slopes,
            "episodes_per_cell": episodes,
            "seconds": seconds,
            "seed": seed,
            "success_distance_m": success_distance,
            "randomization": randomization,
            "ramps_deg": None if ramps is None else env_kwargs["slope_range_deg"],
            "drive": drive,
            "supply_voltage": float(supply_voltage),
            "command_speed_mps": command_speed,
            "backend": kind,
            "workers": workers,
            "command": command_line(argv),
            "versions": versions(),
            "definitions": DEFINITIONS,
        },
        "summary": summary,
        "episodes": records,
    }
    table = markdown_table(summary)
    print(table)
    rand = "" if randomization is None else f" Randomisation: `{json.dumps(randomization)}`."
    md = (
        f"# Evaluation of `{policy}`\n\n{episodes} episodes of {seconds:g} s per cell, seeds {seed}.."
        f"{seed + episodes - 1}; success = no fall and >= {success_distance:g} m along the slope.{rand} "
        "± is the half-width of the 95 % t interval; success intervals are Wilson's.\n\n"
        f"Command: `{result['meta']['command']}`\n\n{table}"
    )
    write_files(result, md, json_path, md_path)
    return result
