"""What a job writes beside its numbers: JSON-safe values and markdown tables (the command line and the
versions are :mod:`biped_slope_env.provenance`'s)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np


def jsonable(x: Any) -> Any:
    """Plain JSON types for a (nested) info value: arrays to lists, numpy scalars to Python numbers."""
    if isinstance(x, dict):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None  # e.g. push_time = inf: no push this episode
    return x


def _fmt(stat: dict[str, Any], scale: float = 1.0, digits: int = 2) -> str:
    if stat["mean"] is None:
        return "-"
    m = stat["mean"] * scale
    lo, hi = stat["ci"]
    if lo is None:
        return f"{m:.{digits}f}"
    return f"{m:.{digits}f} ± {(hi - lo) / 2 * scale:.{digits}f}"


def markdown_table(summary: Sequence[dict[str, Any]], with_policy: bool = False) -> str:
    """Markdown table of :func:`summarize` rows; ± is the half-width of the 95 % interval.

    The CoP margins are means over the episodes of each episode's minimum, 5th percentile and mean.
    """
    head = ["policy"] if with_policy else []
    head += [
        "slope [°]",
        "cross [°]",
        "n",
        "success [95 % CI]",
        "falls",
        "distance [m]",
        "speed [cm/s]",
        "heading drift [°]",
        "CoP margin min / 5 % / mean [mm]",
        "CoT",
        "saturated [%]",
        "hottest winding [°C]",
        "RMS torque / continuous",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in summary:
        lo, hi = r["success_ci"]
        cells = [f"`{r['policy']}`"] if with_policy else []
        cells += [
            "ramps" if r["slope_deg"] is None else f"{r['slope_deg']:g}",
            f"{r['cross_slope_deg']:g}",
            str(r["n"]),
            f"{r['success_rate'] * 100:.0f} % [{lo * 100:.0f}, {hi * 100:.0f}]",
            str(r["falls"]),
            _fmt(r["distance_m"], 1, 3),
            _fmt(r["mean_speed_mps"], 100, 2),
            _fmt(r["heading_drift_deg"], 1, 1),
            " / ".join(
                "-" if r[k]["mean"] is None else f"{r[k]['mean'] * 1000:.1f}"
                for k in ("cop_margin_min_m", "cop_margin_p05_m", "cop_margin_mean_m")
            ),
            _fmt(r["cost_of_transport"], 1, 2),
            _fmt(r["saturation_fraction"], 100, 1),
            _fmt(r["winding_temp_max_c"], 1, 1),
            _fmt(r["rms_torque_over_continuous"], 1, 2),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
