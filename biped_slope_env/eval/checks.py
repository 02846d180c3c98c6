"""Validation of the jobs' common arguments: a bad value raises UsageError naming it and what is allowed."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from biped_slope_env.envs.biped_slope_gait_v0 import MAX_COMMAND_MPS
from biped_slope_env.envs.biped_slope_v0 import MAX_SLOPE_DEG
from biped_slope_env.errors import UsageError
from biped_slope_env.eval.distributed import resolve_backend
from biped_slope_env.eval.report import jsonable
from biped_slope_env.policies.registry import NAMED_POLICIES, check_saved
from biped_slope_env.sim.randomization import DEFAULT_RANGES, Randomization
from biped_slope_env.validation import check_int


def check_command_speed(value: Any) -> float:
    """A commanded speed [m/s] as a float in [0, MAX_COMMAND_MPS]; UsageError otherwise (evaluate's and
    hard's ``--command-speed``)."""
    if not (isinstance(value, int | float) and 0.0 <= value <= MAX_COMMAND_MPS):
        raise UsageError(f"command_speed must be a speed in [0, {MAX_COMMAND_MPS}] m/s, got {value!r}")
    return float(value)


def check_randomization(value: Any) -> Any:
    """A randomisation setting for the env kwargs: None, "default", or {term: range}; names checked.

    A list (or comma-separated string) of term names turns each named term on at its default range;
    "none" (or ``["none"]``) is off.
    """

    if value is None or value in ("none", [], ["none"], ("none",)):
        return None
    if isinstance(value, str):
        value = "default" if value == "default" else [v.strip() for v in value.split(",") if v.strip()]
    if isinstance(value, list | tuple):
        if "default" in value:
            if len(value) > 1:
                raise UsageError(f"randomization: 'default' turns every term on; name no others, got {value}")
            value = "default"
        else:
            unknown = sorted(set(value) - set(DEFAULT_RANGES))
            if unknown:
                raise UsageError(
                    f"unknown randomization terms {unknown}; allowed: 'default' or {sorted(DEFAULT_RANGES)}"
                )
            value = {t: jsonable(DEFAULT_RANGES[t]) for t in value}
    try:
        Randomization.from_any(value)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return value


def check_angles(name: str, values: Sequence[float]) -> list[float]:

    out = []
    for v in values:
        v = float(v)
        if not math.isfinite(v) or abs(v) > MAX_SLOPE_DEG:
            raise UsageError(f"{name} must be finite angles within +-{MAX_SLOPE_DEG} degrees, got {v}")
        out.append(v)
    if not out:
        raise UsageError(f"{name} must name at least one angle")
    return out


def check_model_path(path: str) -> None:
    """UsageError unless ``path`` is a saved model (a shipped model's name, or a folder) whose files read
    (a corrupt zip names itself) and whose spaces are its env's; the weights are not loaded here (the
    job's episodes load them, once per process: ``policies.registry.check_saved``)."""
    if path in NAMED_POLICIES:
        raise UsageError(f"{path!r} is an analytic controller, not the path of a trained model")
    check_saved(path)


def check_run_args(
    episodes: int, seconds: float, seed: int, workers: int, episodes_name: str = "episodes"
) -> None:
    """Validate the common episode arguments (ValueError naming the bad one, ``episodes`` as
    ``episodes_name``: "seeds" where the episodes of a cell are its seeds)."""
    check_int(episodes_name, episodes, 1)
    if (
        isinstance(seconds, bool)
        or not isinstance(seconds, int | float)
        or not math.isfinite(seconds)
        or seconds <= 0
    ):
        raise UsageError(f"seconds must be a finite number > 0, got {seconds!r}")
    if not isinstance(seed, int) or seed < 0:
        raise UsageError(f"seed must be an integer >= 0, got {seed!r}")
    check_int("workers", workers, 1)


def check_backend(backend: str, workers: int, address: str | None) -> str:
    """The backend episodes will run on (see :mod:`biped_slope_env.distributed`); UsageError if it
    cannot be used (unknown name, an address without Ray, Ray not installed: the message says how)."""

    try:
        return resolve_backend(backend, workers, address)
    except (ValueError, ImportError) as e:
        raise UsageError(str(e)) from None
