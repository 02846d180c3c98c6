"""validation.py: each check returns the value as its type, or raises UsageError (a ValueError) with one
line naming the input, what is allowed and what came."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.validation import (
    check_choice,
    check_flag,
    check_int,
    check_number,
    check_pair,
    check_positive,
)


def test_check_int_takes_integers_within_bounds():
    assert check_int("n", 3, 1) == 3 and type(check_int("n", np.int64(3), 1, 3)) is int
    cases = ((0, 1, None), (4, 1, 3), (True, 0, None), (2.0, 1, None), ("2", 1, None), (None, 0, 9))
    for bad, lo, hi in cases:
        what = f">= {lo}" if hi is None else f"in [{lo}, {hi}]"
        with pytest.raises(UsageError, match=rf"^n must be an integer {re.escape(what)}, got"):
            check_int("n", bad, lo, hi)


def test_check_number_bounds_and_open_low():
    assert check_number("x", 0.5, 0.0, 1.0) == 0.5 and check_number("x", 1, 0.0, 1.0) == 1.0
    for bad in (math.nan, math.inf, -0.1, True, "0.5", None):
        with pytest.raises(UsageError, match=r"^x must be a number in \[0.0, 1.0\]"):
            check_number("x", bad, 0.0, 1.0)
    with pytest.raises(UsageError, match=r"\(0.0, 1.0\]"):
        check_number("x", 0.0, 0.0, 1.0, open_low=True)


def test_check_positive_pair_flag_choice():
    assert check_positive("t", 0) == 0.0
    with pytest.raises(UsageError, match="> 0"):
        check_positive("t", 0, allow_zero=False)
    with pytest.raises(UsageError, match="finite"):
        check_positive("t", math.inf)
    assert check_pair("r", [0, 0.2], 0.0, 0.5) == (0.0, 0.2)
    for bad in ((0.3, 0.1), (0, 1.0), 0.2, (0, 0.1, 0.2)):
        with pytest.raises(UsageError, match="^r must"):
            check_pair("r", bad, 0.0, 0.5)
    assert check_flag("f", np.bool_(True)) is True
    with pytest.raises(UsageError, match="True or False"):
        check_flag("f", 1)
    assert check_choice("c", "a", ("a", "b")) == "a"
    with pytest.raises(UsageError, match=r"^c must be one of \['a', 'b'\], got 'z'"):
        check_choice("c", "z", ("a", "b"))


def test_usage_errors_are_value_errors():
    """The envs keep Gymnasium's contract (a bad argument is a ValueError)."""
    with pytest.raises(ValueError):
        check_int("n", -1, 0)
