"""The project's one vocabulary of input checks, shared by the worlds (``envs.world``), the env and
vector-engine arguments, the training config and the jobs' arguments.

Each check takes the input's name and value, and returns the value as the type it names, or raises
:class:`~biped_slope_env.errors.UsageError` (a ``ValueError``, so the envs keep Gymnasium's contract)
with one line: the name, what is allowed, and what came. The command line prints that line and exits 2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from biped_slope_env.errors import UsageError


def check_int(name: str, value: Any, lo: int, hi: int | None = None) -> int:
    """``value`` as an int in [lo, hi] (no upper bound when ``hi`` is None): an integer (NumPy's too),
    not a bool or a float."""
    ok = not isinstance(value, bool | np.bool_) and isinstance(value, int | np.integer)
    if not ok or value < lo or (hi is not None and value > hi):
        what = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        raise UsageError(f"{name} must be an integer {what}, got {value!r}")
    return int(value)


def check_number(name: str, value: Any, lo: float, hi: float, open_low: bool = False) -> float:
    """``value`` as a float in [lo, hi] (``(lo, hi]`` with ``open_low``); no bool or string, no NaN."""
    what = f"{'(' if open_low else '['}{lo}, {hi}]"
    if isinstance(value, bool | str | bytes | np.bool_):
        raise UsageError(f"{name} must be a number in {what}, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a number in {what}, got {value!r}") from None
    if math.isnan(v) or v < lo or v > hi or (open_low and v == lo):
        raise UsageError(f"{name} must be a number in {what}, got {v}")
    return v


def check_positive(name: str, value: Any, allow_zero: bool = True) -> float:
    """A finite number >= 0 (> 0 without ``allow_zero``)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise UsageError(f"{name} must be a finite number {'>=' if allow_zero else '>'} 0, got {v}")
    return v


def check_pair(name: str, value: Any, lo: float, hi: float) -> tuple[float, float]:
    """``value`` as a pair (low <= high) within [lo, hi]."""
    try:
        a, b = value
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a pair (low, high) within [{lo}, {hi}], got {value!r}") from None
    a, b = check_number(name, a, lo, hi), check_number(name, b, lo, hi)
    if a > b:
        raise UsageError(f"{name} must have low <= high, got {value!r}")
    return a, b


def check_flag(name: str, value: Any) -> bool:
    """True or False (NumPy's bool too), nothing else."""
    if not isinstance(value, bool | np.bool_):
        raise UsageError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_choice(name: str, value: Any, choices: Sequence[Any]) -> Any:
    """``value`` if it is one of ``choices``."""
    if isinstance(value, list | dict | set) or value not in choices:
        raise UsageError(f"{name} must be one of {list(choices)}, got {value!r}")
    return value


__all__ = ["check_choice", "check_flag", "check_int", "check_number", "check_pair", "check_positive"]
