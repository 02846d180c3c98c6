"""Statistics of episode outcomes, from scipy.stats: binomial intervals, paired tests, paired ratios.

- :func:`wilson_ci`: Wilson score interval of a success rate (``binomtest(...).proportion_ci``).
- :func:`paired_success_test`: the exact McNemar test of two policies run on the same seeds: the
  binomial test of the discordant pairs (one succeeded, the other did not) against p = 1/2.
- :func:`paired_speed_ratio`: the ratio of two policies' mean speeds over the pairs where both walked,
  with a percentile bootstrap interval over the pairs (``scipy.stats.bootstrap``, paired).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy import stats


def wilson_ci(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of ``successes`` out of ``n`` (NaNs for n = 0)."""
    if n <= 0:
        return (math.nan, math.nan)
    ci = stats.binomtest(int(successes), int(n)).proportion_ci(confidence_level=confidence, method="wilson")
    return (float(ci.low), float(ci.high))


def paired_success_test(a: Sequence[bool], b: Sequence[bool]) -> dict[str, Any]:
    """Exact McNemar test of paired successes ``a[i]``, ``b[i]`` (the same seed and cell).

    Returns the counts of the discordant pairs (``a_only``: a succeeded and b did not; ``b_only``), the
    two-sided p-value of the binomial test of ``a_only`` out of the discordant pairs at 1/2 (1.0 when
    there is none), and the difference of the success rates ``a - b``.
    """
    if len(a) != len(b):
        raise ValueError(f"paired outcomes must have the same length, got {len(a)} and {len(b)}")
    a_only = sum(bool(x) and not bool(y) for x, y in zip(a, b, strict=True))
    b_only = sum(bool(y) and not bool(x) for x, y in zip(a, b, strict=True))
    n = len(a)
    p = stats.binomtest(a_only, a_only + b_only, 0.5).pvalue if a_only + b_only else 1.0
    return {
        "pairs": n,
        "a_only": a_only,
        "b_only": b_only,
        "p_value": float(p),
        "rate_difference": (sum(map(bool, a)) - sum(map(bool, b))) / n if n else None,
    }


def paired_speed_ratio(
    a: Sequence[float], b: Sequence[float], confidence: float = 0.95, n_resamples: int = 2000, seed: int = 0
) -> dict[str, Any]:
    """mean(a) / mean(b) over paired speeds, with a percentile bootstrap interval resampling the pairs.

    ``a`` and ``b`` are the two policies' speeds on the same episodes (e.g. those where neither fell).
    Fewer than two pairs, or a mean of b that is not positive: ratio and interval None.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise ValueError(f"paired speeds must have the same length, got {a.shape} and {b.shape}")
    out: dict[str, Any] = {"pairs": int(a.size), "ratio": None, "ci": [None, None]}
    if a.size == 0 or b.mean() <= 0:
        return out
    out["ratio"] = float(a.mean() / b.mean())
    if a.size < 2:
        return out

    def ratio(x, y, axis=-1):
        return np.mean(x, axis=axis) / np.mean(y, axis=axis)

    res = stats.bootstrap(
        (a, b),
        ratio,
        paired=True,
        vectorized=True,
        confidence_level=confidence,
        n_resamples=n_resamples,
        method="percentile",
        rng=np.random.default_rng(seed),
    )
    lo, hi = float(res.confidence_interval.low), float(res.confidence_interval.high)
    out["ci"] = [None if math.isnan(lo) else lo, None if math.isnan(hi) else hi]
    return out
