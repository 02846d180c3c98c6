"""Bit-for-bit equality of step results, the identity tests' one comparison."""

from __future__ import annotations

import numpy as np


def same(x, y) -> bool:
    """Equal bit for bit (NaN equal to NaN), through tuples, lists and dicts (their keys in order), of the
    same types; arrays of the same dtype and shape with the same bytes."""
    if isinstance(x, dict):
        return isinstance(y, dict) and list(x) == list(y) and all(same(x[k], y[k]) for k in x)
    if isinstance(x, list | tuple):
        return type(x) is type(y) and len(x) == len(y) and all(map(same, x, y))
    if isinstance(x, np.ndarray):
        return (
            isinstance(y, np.ndarray)
            and x.dtype == y.dtype
            and x.shape == y.shape
            and np.array_equal(x.view(np.uint8), y.view(np.uint8))
        )
    return type(x) is type(y) and (x == y or (x != x and y != y))
