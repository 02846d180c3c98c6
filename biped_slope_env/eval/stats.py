"""Statistics of episode outcomes, from scipy.stats and rliable: intervals, per-cell summaries, paired
tests, paired ratios, aggregates across training seeds.

- :func:`wilson_interval` / :func:`wilson_ci`: Wilson score interval of a success rate
  (``binomtest(...).proportion_ci``); :func:`mean_interval`: a mean with its Student-t interval;
- :func:`summarize`: one row per (policy, slope, cross slope) of a job's records;
- :func:`paired_success_test`: the exact McNemar test of two policies run on the same seeds: the
  binomial test of the discordant pairs (one succeeded, the other did not) against p = 1/2;
- :func:`paired_speed_ratio`: the ratio of two policies' mean speeds over the pairs where both walked,
  with a percentile bootstrap interval over the pairs (``scipy.stats.bootstrap``, paired);
- :func:`across_seeds`: IQM and mean over training seeds with stratified bootstrap intervals (rliable).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from scipy import stats


def wilson_interval(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion at the normal quantile ``z`` (95 % by default)."""
    return wilson_ci(successes, n, confidence=float(2.0 * stats.norm.cdf(z) - 1.0))


def mean_interval(values: Iterable[float | None]) -> dict[str, Any]:
    """Mean and Student-t 95 % interval of the finite values (None/NaN left out)."""
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    n = len(v)
    if n == 0:
        return {"mean": None, "ci": [None, None], "n": 0}
    m = float(v.mean())
    if n == 1:
        return {"mean": m, "ci": [None, None], "n": 1}
    half = float(stats.t.ppf(0.975, n - 1) * v.std(ddof=1) / math.sqrt(n))
    return {"mean": m, "ci": [m - half, m + half], "n": n}


SUMMARY_METRICS = (
    "distance_m",
    "mean_speed_mps",
    "heading_drift_deg",
    "cop_margin_min_m",
    "cop_margin_mean_m",
    "cop_margin_p05_m",
    "cost_of_transport",
    "saturation_fraction",
    "winding_temp_max_c",
    "rms_torque_over_continuous",
)


def summarize(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (policy, slope, cross slope): rates with Wilson CIs, means with t CIs."""
    groups: dict[tuple[str, float, float], list[dict[str, Any]]] = {}
    for r in records:
        groups.setdefault((r.get("policy", ""), r["slope_deg"], r["cross_slope_deg"]), []).append(r)
    rows = []
    for (policy, slope, cross), rs in groups.items():
        n = len(rs)
        k = sum(r["success"] for r in rs)
        f = sum(r["fell"] for r in rs)
        row: dict[str, Any] = {
            "policy": policy,
            "slope_deg": slope,
            "cross_slope_deg": cross,
            "n": n,
            "successes": k,
            "success_rate": k / n,
            "success_ci": list(wilson_interval(k, n)),
            "falls": f,
            "fall_rate": f / n,
            "fall_ci": list(wilson_interval(f, n)),
            "end_reasons": {
                e: sum(r["end_reason"] == e for r in rs) for e in sorted({r["end_reason"] for r in rs})
            },
        }
        for m in SUMMARY_METRICS:
            row[m] = mean_interval(r.get(m) for r in rs)  # (records written before a metric existed lack it)
        rows.append(row)
    return rows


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
    there is none), the difference of the success rates ``a - b``, and :func:`outcomes_to_cross`: how
    many changed episodes would take p across 0.05.
    """
    if len(a) != len(b):
        raise ValueError(f"paired outcomes must have the same length, got {len(a)} and {len(b)}")
    a_only = sum(bool(x) and not bool(y) for x, y in zip(a, b, strict=True))
    b_only = sum(bool(y) and not bool(x) for x, y in zip(a, b, strict=True))
    n = len(a)
    p = _mcnemar_p(a_only, b_only)
    return {
        "pairs": n,
        "a_only": a_only,
        "b_only": b_only,
        "p_value": float(p),
        "rate_difference": (sum(map(bool, a)) - sum(map(bool, b))) / n if n else None,
        "outcomes_to_cross": outcomes_to_cross(a_only, b_only),
    }


def _mcnemar_p(a_only: int, b_only: int) -> float:
    return float(stats.binomtest(a_only, a_only + b_only, 0.5).pvalue) if a_only + b_only else 1.0


def outcomes_to_cross(a_only: int, b_only: int, alpha: float = 0.05, most: int = 20) -> int | None:
    """The fewest episode outcomes whose change takes the exact McNemar p across ``alpha``.

    One changed outcome moves one pair into or out of the discordant ones (``a_only`` or ``b_only`` by
    one). Significant now: the fewest changes, each shrinking the larger count or growing the smaller,
    that give p >= alpha; not significant: the fewest that give p < alpha, each the other way. A
    conclusion that 1 or 2 changed episodes would reverse is not one to state. None past ``most``."""
    significant = _mcnemar_p(a_only, b_only) < alpha
    hi, lo = max(a_only, b_only), min(a_only, b_only)
    for m in range(1, most + 1):
        for i in range(m + 1):  # i changes on the larger count, m - i on the smaller
            if significant and hi - i >= 0 and _mcnemar_p(hi - i, lo + m - i) >= alpha:
                return m
            if not significant and lo - i >= 0 and _mcnemar_p(hi + m - i, lo - i) < alpha:
                return m
    return None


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


def cell_speed_ratios(
    pairs: Iterable[tuple[dict[str, Any], dict[str, Any]]],
) -> dict[tuple[float, float], float]:
    """Speed against a reference per cell: ``pairs`` are (record, the reference's record of the same
    episode); per (slope, cross slope) cell, the sum of the records' mean speeds over the sum of the
    reference's where neither fell. A cell where every pair has a fall is left out."""
    sums: dict[tuple[float, float], list[float]] = {}
    for r, ref in pairs:
        if not r["fell"] and not ref["fell"]:
            cell = sums.setdefault((r["slope_deg"], r["cross_slope_deg"]), [0.0, 0.0])
            cell[0] += r["mean_speed_mps"]
            cell[1] += ref["mean_speed_mps"]
    return {c: a / b for c, (a, b) in sorted(sums.items())}


def across_seeds(
    scores: dict[str, np.ndarray], reps: int = 2000, seed: int = 0, confidence: float = 0.95
) -> dict[str, dict[str, Any]]:
    """Aggregate scores of learned policies over training seeds, as Agarwal et al. (2021) recommend.

    ``scores[name]`` is a matrix ``(n_seeds, n_tasks)`` (one row per trained model, one column per grid
    cell). Returns, per name, the interquartile mean and the mean over every (seed, task) score, each
    with its stratified bootstrap interval (resampling the seeds within each task), from rliable.
    """
    from rliable import library as rly
    from rliable import metrics

    def aggregate(x: np.ndarray) -> np.ndarray:
        return np.array([metrics.aggregate_iqm(x), metrics.aggregate_mean(x)])

    clean = {}
    for name, m in scores.items():
        m = np.asarray(m, dtype=np.float64)
        if m.ndim != 2 or m.shape[0] < 1 or m.shape[1] < 1 or not np.isfinite(m).all():
            raise ValueError(
                f"scores[{name!r}] must be a finite (n_seeds, n_tasks) matrix, got shape {m.shape}"
            )
        clean[name] = m
    # arch (under rliable) draws part of the bootstrap from NumPy's global generator as well as from
    # random_state: seed both, and give the global one back as it was.
    saved = np.random.get_state()  # noqa: NPY002
    try:
        np.random.seed(seed)  # noqa: NPY002
        with warnings.catch_warnings():  # arch warns that random_state is deprecated
            warnings.simplefilter("ignore", FutureWarning)
            point, interval = rly.get_interval_estimates(
                clean,
                aggregate,
                reps=reps,
                confidence_interval_size=confidence,
                random_state=np.random.RandomState(seed),
            )
    finally:
        np.random.set_state(saved)  # noqa: NPY002
    return {
        name: {
            "n_seeds": int(clean[name].shape[0]),
            "n_tasks": int(clean[name].shape[1]),
            "iqm": float(point[name][0]),
            "iqm_ci": [float(interval[name][0][0]), float(interval[name][1][0])],
            "mean": float(point[name][1]),
            "mean_ci": [float(interval[name][0][1]), float(interval[name][1][1])],
        }
        for name in clean
    }
