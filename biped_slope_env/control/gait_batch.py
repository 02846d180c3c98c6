"""The walking gait of :mod:`biped_slope_env.control.gait` for n robots at once, vectorised over rows.

:class:`WalkingGaitBatch` holds the state of n :class:`~biped_slope_env.control.gait.WalkingGait`
controllers as arrays (one entry per row) and runs the phase machine on all the rows of an ``(n, 30)``
observation array with NumPy; each phase's rows are gathered (:class:`GaitRows`) and handed to the laws
of :mod:`biped_slope_env.control.gait`, which a ``WalkingGait`` runs on floats, here on arrays
(:data:`~biped_slope_env.control.law.ARRAY_MATH`). Row ``i`` gives, bit for bit, what a ``WalkingGait``
fed the same observations gives (``tests/policies/test_policy_identity.py``,
``tests/control/test_gait_batch.py``). The batch runs the configured gait (no ``modulate``).
"""

from __future__ import annotations

import math

import numpy as np

from biped_slope_env.control.gait import (
    LAND,
    LIFT,
    OBS_DIFF,
    OBS_LOAD,
    SHIFT,
    START,
    SWING,
    GaitConfig,
    GaitConstants,
    WalkingGains,
    double_support,
    gait_arguments,
    height_reference,
    single_support,
    start_shift,
    start_single,
)
from biped_slope_env.control.law import ARRAY_MATH, cop_lateral
from biped_slope_env.model.params import RobotParams
from biped_slope_env.validation import check_int

# The per-row state of WalkingGait (its reset values); hold_delta's None is NaN here.
_STATE = {
    "t": 0.0,
    "t_phase": 0.0,
    "t_ss": 0.0,
    "t_sw": 0.0,
    "k": 1.0,
    "P_d": 0.0,
    "P_from": 0.0,
    "X_d": 0.0,
    "X_from": 0.0,
    "X": 0.0,
    "tau_cop_frontal": 0.0,
    "tau_cop_single": 0.0,
    "tau_cop_sagittal": 0.0,
    "dwell": 0.0,
    "hold_delta": math.nan,
    "psi0": 0.0,
    "delta0": 0.0,
    "h0": 0.0,
    "h_land0": 0.0,
}


class GaitRow:
    """Read-only view of one row of a :class:`WalkingGaitBatch`, with ``WalkingGait``'s attribute names."""

    def __init__(self, batch: WalkingGaitBatch, i: int):
        self._batch, self._i = batch, i

    def __getattr__(self, name: str):
        b, i = self.__dict__["_batch"], self.__dict__["_i"]
        if name in ("phase", "steps"):
            return int(getattr(b, name)[i])
        if name == "k":
            return int(b.k[i])
        if name in _STATE:
            return float(getattr(b, name)[i])
        if name == "phase_fraction":
            return float(b.phase_fraction()[i])
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")


class GaitRows:
    """Some rows ``idx`` of a :class:`WalkingGaitBatch` as the gait ``s`` of the laws of
    :mod:`biped_slope_env.control.gait`: reading a per-row attribute gathers those rows' entries (shape
    (m,); ``tau_ds``, stored (n, 6), as (6, m)), setting one scatters into them; the rest (``cfg``,
    ``const``, ``rate`` ...) is the batch's."""

    def __init__(self, batch: WalkingGaitBatch, idx: np.ndarray):
        self.__dict__.update(batch.shared, _batch=batch, _idx=idx)

    def __getattr__(self, name: str):
        v = getattr(self._batch, name)
        if type(v) is np.ndarray:
            v = v[self._idx] if v.ndim == 1 else v[self._idx].T
        self.__dict__[name] = v  # read once
        return v

    def __setattr__(self, name: str, value) -> None:
        a = getattr(self._batch, name)
        a[self._idx] = value if a.ndim == 1 else np.array(value).T
        self.__dict__[name] = value


class WalkingGaitBatch:
    """n walking controllers (module docstring): ``update(O)`` on an ``(n, 30)`` array, ``reset(rows)``."""

    def __init__(
        self,
        n: int,
        dt: float,
        params: RobotParams,
        config: GaitConfig | None = None,
        gains: WalkingGains | None = None,
    ):
        check_int("n", n, 1)
        self.n = int(n)
        self.dt, self.p, self.cfg, self.gains = gait_arguments(dt, params, config, gains)
        self.const = GaitConstants.of(self.p, self.gains)
        cfg = self.cfg  # the configured gait: clock rate 1, the config's geometry
        self.rate = 1.0
        self.sway_cop, self.cop_x = cfg.sway_cop, cfg.cop_x
        self.step_angle, self.clearance = cfg.step_angle, cfg.clearance
        # What every row shares, as the laws read it (GaitRows).
        self.shared = {
            name: getattr(self, name)
            for name in (
                "dt",
                "p",
                "cfg",
                "gains",
                "const",
                "rate",
                "sway_cop",
                "cop_x",
                "step_angle",
                "clearance",
            )
        }
        for name in _STATE:
            setattr(self, name, np.empty(self.n))
        self.phase = np.empty(self.n, dtype=np.int64)
        self.steps = np.empty(self.n, dtype=np.int64)
        self.tau_ds = np.empty((self.n, 6))  # WalkingGait.tau_ds of each row
        self.reset()

    def rows(self) -> list[GaitRow]:
        """A ``WalkingGait``-like view of each row (phase, clock, integrators)."""
        return [GaitRow(self, i) for i in range(self.n)]

    def reset(self, rows: np.ndarray | None = None) -> None:
        """Episode start of ``rows`` (a boolean mask or indices; all rows by default)."""
        rows = slice(None) if rows is None else rows
        for name, value in _STATE.items():
            getattr(self, name)[rows] = value
        self.phase[rows] = START
        self.steps[rows] = 0
        self.tau_ds[rows] = 0.0

    def phase_fraction(self) -> np.ndarray:
        """:attr:`WalkingGait.phase_fraction` of each row."""
        cfg, ph = self.cfg, self.phase
        x = np.where(
            ph == SHIFT,
            np.minimum(self.t_phase, cfg.t_shift),
            np.where(
                ph == LIFT,
                cfg.t_shift + np.minimum(self.t_phase, cfg.t_clear),
                cfg.t_shift + cfg.t_clear + np.minimum(self.t_sw, cfg.t_swing),
            ),
        )
        half = 0.5 * np.minimum(x / cfg.t_step_nominal, 1.0 - 1e-9)
        return np.where(ph == START, 0.0, np.where(self.k > 0, half, 0.5 + half))

    # --- the control step -------------------------------------------------------------------------
    def update(self, O: np.ndarray) -> np.ndarray:  # noqa: N803 (a matrix of observations)
        """``(n, 6)`` motor torques [N m] for the ``(n, 30)`` observations ``O`` (float64)."""
        with np.errstate(invalid="ignore", divide="ignore"):  # rows a branch does not select
            return self._update(O)

    def _update(self, O: np.ndarray) -> np.ndarray:  # noqa: N803
        cfg, dt = self.cfg, self.dt
        f0, f1, f2, f3, f4, f5, f6, f7 = O.T[OBS_LOAD : OBS_LOAD + 8]  # each item of every row
        F_L = f0 + f1 + f2 + f3
        F = F_L + f4 + f5 + f6 + f7
        P = cop_lateral(f4 + f6, f5 + f7, f1 + f3, f0 + f2, self.p, ARRAY_MATH)  # Eq. (D.2)
        self.hold_delta = np.where(self.hold_delta != self.hold_delta, O[:, OBS_DIFF], self.hold_delta)
        self.t += dt
        self.t_phase += dt
        self.t_ss += dt
        self.t_sw += dt

        phase = self.phase.copy()
        go = (phase == START) & (self.t_phase >= cfg.t_start)
        if go.any():
            self._run(start_shift, go, O)
        shift = phase == SHIFT
        if shift.any():
            tol = cfg.shift_tolerance
            ok = (
                (self.t_phase >= cfg.t_shift)
                & (np.abs(P - self.P_d) < tol)
                & (np.abs(self.X - self.X_d) < tol)
            )
            go = shift & (self._held(shift, ok) | (self.t_phase >= cfg.t_shift_max))
            if go.any():
                self._run(start_single, go, O)
        if (phase >= LIFT).any():
            F_sw = np.where(self.k > 0, F_L, F - F_L)
            lift = phase == LIFT
            if lift.any():
                ok = (self.t_phase >= cfg.t_clear) & (F > 0.0) & (F_sw < cfg.unload_share * F)
                go = lift & (self._held(lift, ok) | (self.t_phase >= cfg.t_lift_max))
                self._enter(go, SWING)
                self.t_sw[go] = 0.0
            go = (phase == SWING) & (self.t_sw >= cfg.land_start * cfg.t_swing)
            if go.any():
                idx = np.flatnonzero(go)
                self.h_land0[idx] = height_reference(GaitRows(self, idx), ARRAY_MATH)[0]
                self._enter(go, LAND)
            land = phase == LAND
            if land.any():
                ok = (F > 0.0) & (F_sw > cfg.touchdown_share * F)
                go = land & (self._held(land, ok) | (self.t_phase >= cfg.t_land_max))
                if go.any():
                    self.steps[go] += 1
                    self.k[go] = -self.k[go]
                    self._run(start_shift, go, O)
        tau = np.empty((self.n, 6))
        double = self.phase <= SHIFT
        idx = np.flatnonzero(double)
        if idx.size:
            tau[idx] = np.array(double_support(GaitRows(self, idx), O[idx].T, P[idx], F[idx], ARRAY_MATH)).T
        idx = np.flatnonzero(~double)
        if idx.size:
            tau[idx] = np.array(single_support(GaitRows(self, idx), O[idx].T, P[idx], ARRAY_MATH)).T
        return tau

    def _run(self, entry, rows: np.ndarray, O: np.ndarray) -> None:  # noqa: N803
        """A phase entry of :mod:`biped_slope_env.control.gait` on the rows of the mask ``rows``."""
        idx = np.flatnonzero(rows)
        entry(GaitRows(self, idx), O[idx].T, ARRAY_MATH)

    def _enter(self, rows: np.ndarray, phase: int) -> None:
        self.phase[rows] = phase
        self.t_phase[rows] = 0.0
        self.dwell[rows] = 0.0

    def _held(self, rows: np.ndarray, cond: np.ndarray) -> np.ndarray:
        """``WalkingGait``'s dwell test on ``rows`` (their dwell timers advance or restart)."""
        self.dwell = np.where(rows, np.where(cond, self.dwell + self.dt, 0.0), self.dwell)
        return self.dwell >= self.cfg.dwell - 1e-12
