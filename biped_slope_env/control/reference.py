"""A clock-driven reference gait: the analytic gait's joint trajectories over one stride, as a function
of the stride's phase (pure NumPy).

The analytic gait (:mod:`biped_slope_env.control.gait`) is event-driven: each step runs SHIFT, LIFT, SWING
and LAND, and a phase ends when its load or CoP condition holds, so a step lasts as long as the robot
needs. A clock-driven task (BipedSlopeLoco-v0) needs the same motion as a function of a phase that a clock
advances. :func:`stride_phase` gives every recorded control step its phase: each step of the record is
stretched onto half a stride, [0, 0.5) while the left foot swings and [0.5, 1) while the right one does
(the loco task's clock convention), by the time it actually took. :func:`phase_table` averages the joint
angles of the steady strides into equal phase bins; :class:`ReferenceGait` interpolates that table,
periodically, at any phase. Time-scaled by a clock whose frequency the command sets, the table is the
analytic gait's motion at any speed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

SHIFT = 1  # control.gait's phase id of the CoP shift that starts every step (0 is START)


def step_starts(phase_ids: np.ndarray) -> np.ndarray:
    """Indices of the control steps where a step starts: the gait enters SHIFT (from START or LAND)."""
    ids = np.asarray(phase_ids)
    entering = (ids[1:] == SHIFT) & (ids[:-1] != SHIFT)
    return np.flatnonzero(entering) + 1


def stride_phase(phase_ids: np.ndarray, left_swings: np.ndarray, skip_steps: int = 2) -> np.ndarray:
    """The stride phase in [0, 1) of every recorded control step, NaN outside complete steps.

    ``phase_ids`` are the gait's phase ids per control step (0 START, 1 SHIFT, 2 LIFT, 3 SWING, 4 LAND),
    ``left_swings`` whether the step under way swings the left foot. A step runs from one entry into SHIFT
    to the next; its samples map linearly onto [0, 0.5) (left swing) or [0.5, 1) (right swing) by their
    time in the step. The first ``skip_steps`` complete steps (the start from standing) and the samples
    after the last complete step are NaN.
    """
    ids = np.asarray(phase_ids)
    left = np.asarray(left_swings, dtype=bool)
    if ids.shape != left.shape or ids.ndim != 1:
        raise ValueError(f"phase_ids and left_swings must be 1-D of one length: {ids.shape}, {left.shape}")
    out = np.full(ids.shape, np.nan)
    starts = step_starts(ids)
    for a, b in zip(starts[skip_steps:-1], starts[skip_steps + 1 :], strict=True):
        half = 0.0 if left[a] else 0.5
        out[a:b] = half + 0.5 * np.arange(b - a) / (b - a)
    return out


def phase_table(phase: np.ndarray, q: np.ndarray, n_bins: int = 50) -> np.ndarray:
    """The mean of ``q`` (samples x joints) in each of ``n_bins`` equal bins of ``phase`` in [0, 1)
    (NaN phases left out): an ``(n_bins, joints)`` table. Every bin must hold a sample."""
    phase, q = np.asarray(phase, dtype=float), np.asarray(q, dtype=float)
    keep = np.isfinite(phase)
    bins = np.minimum((phase[keep] * n_bins).astype(int), n_bins - 1)
    counts = np.bincount(bins, minlength=n_bins)
    if np.any(counts == 0):
        raise ValueError(f"phase bins {np.flatnonzero(counts == 0).tolist()} hold no sample: record longer")
    sums = np.stack([np.bincount(bins, weights=col, minlength=n_bins) for col in q[keep].T], axis=1)
    return sums / counts[:, None]


@dataclass(frozen=True)
class ReferenceGait:
    """Joint-angle offsets from the standing pose [rad] over one stride, ``table[k]`` at phase
    ``(k + 0.5) / n_bins``; ``meta`` says how it was recorded."""

    table: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self):
        t = np.asarray(self.table, dtype=float)
        if t.ndim != 2 or t.shape[0] < 2 or not np.all(np.isfinite(t)):
            raise ValueError(f"table must be a finite (n_bins >= 2, joints) array, got shape {t.shape}")
        object.__setattr__(self, "table", t)

    def offsets(self, phase: float) -> np.ndarray:
        """The offsets at ``phase`` (any real: taken mod 1), linear between bin centres, periodic."""
        n = self.table.shape[0]
        x = (phase % 1.0) * n - 0.5
        i = int(np.floor(x))
        f = x - i
        return (1.0 - f) * self.table[i % n] + f * self.table[(i + 1) % n]

    def similarity(self, q: Sequence[float], q_stand: Sequence[float], phase: float, sigma: float) -> float:
        """exp(-sum((q - q_stand - q_ref(phase))^2) / sigma^2): how close the angles ``q`` are to the
        stride at ``phase``, 1 on it (the imitation term of ``BipedSlopeLoco-v0``)."""
        total = 0.0
        for x, x0, r in zip(q, q_stand, self.offsets(phase).tolist(), strict=True):
            e = x - x0 - r
            total += e * e
        return math.exp(-total / (sigma * sigma))

    def save(self, path: str | Path) -> None:
        """Write ``path`` (.npz) whole: a temporary file, then a rename."""
        path = Path(path)
        tmp = path.with_name(f".{path.stem}.tmp.npz")
        np.savez(tmp, table=self.table, meta=json.dumps(self.meta, sort_keys=True))
        tmp.replace(path)

    @classmethod
    def load(cls, path: str | Path) -> ReferenceGait:
        with np.load(path) as f:
            return cls(f["table"], json.loads(str(f["meta"])))
