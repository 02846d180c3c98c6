"""Matrix products and means in a fixed order of exactly rounded operations: the same bits on every CPU.

NumPy's ``@`` hands float64 products to BLAS (OpenBLAS picks its kernel by the processor at load time),
and its sums along the innermost axis use a pairwise, vector-width-dependent order; each choice rounds
differently in the last bits. Where a result is recorded (the evaluation metrics) or feeds the
physics (a push's force), these functions are used instead: every product is one IEEE-754 multiply,
every sum runs over the inner index in order (a reduction over the outer axis of a C-contiguous array,
one elementwise add per term), so that the result does not depend on the CPU's vector units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for 1-D or 2-D float64 operands, each entry ``sum_k a_ik b_kj`` added in order of k."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    if b.ndim == 1:
        return matmul(a, b[:, None])[..., 0]
    if a.ndim == 1:
        return matmul(a[None, :], b)[0]
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[0]:
        raise ValueError(f"matmul needs (n, k) @ (k, m), got {a.shape} @ {b.shape}")
    products = np.multiply(a.T[:, :, None], b[:, None, :], order="C")  # (k, n, m): k the outer axis
    return np.add.reduce(products, axis=0)


def minimum(values: Sequence[float]) -> float:
    """The least of ``values``, a zero as +0.0: IEEE 754 leaves the sign of a minimum over -0.0 and 0.0
    open, and ``np.min`` picks it by the array's length and layout (its vector loop), so a record's zero
    margin would otherwise come out as -0.0 in one batching and 0.0 in another."""
    return float(min(values)) + 0.0  # x + 0.0 is x, but -0.0 + 0.0 is +0.0


def mean(values: Sequence[float]) -> float:
    """The mean of ``values``, their sum exactly rounded (:func:`math.fsum`) over their number."""
    return math.fsum(values) / len(values)
