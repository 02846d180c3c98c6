"""The walking gait of :mod:`biped_slope_env.control.gait` for n robots at once, vectorised over rows.

:class:`WalkingGaitBatch` holds the state of n :class:`~biped_slope_env.control.gait.WalkingGait`
controllers as arrays (one entry per row) and runs the phase machine and the per-phase laws on all the
rows of an ``(n, 30)`` observation array with NumPy: each phase's rows are gathered, their law computed
on arrays, the results scattered back. Row ``i`` gives, bit for bit, what a ``WalkingGait`` fed the
same observations gives (``tests/policies/test_policy_identity.py``, ``tests/policies/test_walking.py``):
every expression is the scalar one, in the same order of evaluation, and the transcendental functions
go through ``math`` element by element, because NumPy's ``arcsin`` (and, on some builds, ``sin`` and
``cos``) and its ``x ** 2`` (``x * x``) differ from the C library's in the last bit. The symbols,
equations and phases are those of the scalar module.
"""

from __future__ import annotations

import math

import numpy as np

from biped_slope_env.control.gait import (
    HALF_PI,
    LAND,
    LIFT,
    OBS_AP_L,
    OBS_AP_R,
    OBS_AR_L,
    OBS_AR_R,
    OBS_DIFF,
    OBS_GYRO,
    OBS_LOAD,
    OBS_QUAT,
    OBS_SWAY,
    OBS_VEL,
    SHIFT,
    START,
    SWING,
    GaitConfig,
    WalkingGains,
    WalkingGait,
)
from biped_slope_env.control.law import dphi_of_dtheta, phi_of_theta, rho, tau_phi_law
from biped_slope_env.model.params import RobotParams

_sin1, _cos1, _asin1 = (np.frompyfunc(f, 1, 1) for f in (math.sin, math.cos, math.asin))
_atan21 = np.frompyfunc(math.atan2, 2, 1)
_pow1 = np.frompyfunc(math.pow, 2, 1)  # Python's x ** 2 is the C library's pow, not x * x rounded


def _sin(x: np.ndarray) -> np.ndarray:
    return _sin1(x).astype(np.float64)


def _cos(x: np.ndarray) -> np.ndarray:
    return _cos1(x).astype(np.float64)


def _asin(x: np.ndarray) -> np.ndarray:
    return _asin1(x).astype(np.float64)


def _atan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    return _atan21(y, x).astype(np.float64)


def _square(x: np.ndarray) -> np.ndarray:
    return _pow1(x, 2.0).astype(np.float64)


def min_jerk(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`biped_slope_env.control.gait.min_jerk` of each entry (clamped to [0, 1])."""
    x2 = x * x
    inside = (x > 0.0) & (x < 1.0)
    return (
        np.where(inside, x2 * x * (10.0 + x * (-15.0 + 6.0 * x)), np.where(x >= 1.0, 1.0, 0.0)),
        np.where(inside, 30.0 * x2 * _square(1.0 - x), 0.0),
        np.where(inside, 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x), 0.0),
    )


def _clamp(x: np.ndarray, lim: float) -> np.ndarray:
    return np.where(x > lim, lim, np.where(x < -lim, -lim, x))


def _torso_roll(o: np.ndarray) -> np.ndarray:
    qw, qx, qy, qz = o[:, OBS_QUAT], o[:, OBS_QUAT + 1], o[:, OBS_QUAT + 2], o[:, OBS_QUAT + 3]
    return _atan2(2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy))


def _torso_pitch(o: np.ndarray) -> np.ndarray:
    qw, qx, qy, qz = o[:, OBS_QUAT], o[:, OBS_QUAT + 1], o[:, OBS_QUAT + 2], o[:, OBS_QUAT + 3]
    return _atan2(-2.0 * (qx * qz - qw * qy), 1.0 - 2.0 * (qx * qx + qy * qy))


# The per-row state of WalkingGait (its reset values); _hold_delta's None is NaN here.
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
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ValueError(f"n must be a positive integer, got {n!r}")
        one = WalkingGait(dt, params, config, gains)  # validates, and computes the constants once
        self.n = int(n)
        self.dt, self.p, self.cfg, self.gains = one.dt, one.p, one.cfg, one.gains
        for name in (
            "_c_sway", "_c_roll_L", "_c_roll_R", "_k_P", "_z_com", "_b_phi", "_m_lean", "_A", "_B",
            "_weight", "_M", "_g", "_mBhB", "_c_roll_hip", "_lim_frontal", "_lim_single", "_lim_sagittal",
        ):  # fmt: skip
            setattr(self, name, getattr(one, name))
        p = self.p
        # Constant factors of gravity_term (Eq. (5)/(C.24)), evaluated as the scalar expression does.
        self._c_gravity = -(p.m_B + 2.0 * p.m_L) * p.g * 2.0 * rho(p)
        for name in _STATE:
            setattr(self, name, np.empty(self.n))
        self.phase = np.empty(self.n, dtype=np.int64)
        self.steps = np.empty(self.n, dtype=np.int64)
        self.tau_ds = np.empty((self.n, 6))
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
        f0, f1, f2, f3, f4, f5, f6, f7 = (O[:, OBS_LOAD + j] for j in range(8))
        F_L = f0 + f1 + f2 + f3
        F = F_L + f4 + f5 + f6 + f7
        P = self._cop_lateral(f4 + f6, f5 + f7, f1 + f3, f0 + f2)  # Eq. (D.2): F_RO, F_RI, F_LI, F_LO
        self.hold_delta = np.where(self.hold_delta != self.hold_delta, O[:, OBS_DIFF], self.hold_delta)
        self.t += dt
        self.t_phase += dt
        self.t_ss += dt
        self.t_sw += dt

        phase = self.phase.copy()
        go = (phase == START) & (self.t_phase >= cfg.t_start)
        if go.any():
            self._start_shift(go, O)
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
                self._start_single(go, O)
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
                self.h_land0[idx] = self._height_reference(idx)[0]
                self._enter(go, LAND)
            land = phase == LAND
            if land.any():
                ok = (F > 0.0) & (F_sw > cfg.touchdown_share * F)
                go = land & (self._held(land, ok) | (self.t_phase >= cfg.t_land_max))
                if go.any():
                    self.steps[go] += 1
                    self.k[go] = -self.k[go]
                    self._start_shift(go, O)
        tau = np.empty((self.n, 6))
        double = self.phase <= SHIFT
        idx = np.flatnonzero(double)
        if idx.size:
            tau[idx] = self._double_support(idx, O[idx], P[idx], F[idx])
        idx = np.flatnonzero(~double)
        if idx.size:
            tau[idx] = self._single_support(idx, O[idx], P[idx])
        return tau

    def _cop_lateral(self, F_RO, F_RI, F_LI, F_LO) -> np.ndarray:
        """:func:`biped_slope_env.control.law.cop_lateral` of each row, Eqs. (D.2)-(D.3)."""
        p = self.p
        F_all = F_RO + F_RI + F_LI + F_LO  # Eq. (D.3)
        P = (  # Eq. (D.2)
            F_RO * (p.x_f + p.l_f) + F_RI * (p.x_f - p.l_f) - F_LI * (p.x_f - p.l_f) - F_LO * (p.x_f + p.l_f)
        ) / F_all
        return np.where(F_all <= 1e-9, math.nan, P)

    def _enter(self, rows: np.ndarray, phase: int) -> None:
        self.phase[rows] = phase
        self.t_phase[rows] = 0.0
        self.dwell[rows] = 0.0

    def _held(self, rows: np.ndarray, cond: np.ndarray) -> np.ndarray:
        """:meth:`WalkingGait._held` on ``rows`` (their dwell timers advance or restart)."""
        self.dwell = np.where(rows, np.where(cond, self.dwell + self.dt, 0.0), self.dwell)
        return self.dwell >= self.cfg.dwell - 1e-12

    # --- double support ---------------------------------------------------------------------------
    def _double_support(self, idx: np.ndarray, o: np.ndarray, P: np.ndarray, F: np.ndarray) -> np.ndarray:
        cfg, p, g = self.cfg, self.p, self.gains
        dt = self.dt
        shift = self.phase[idx] == SHIFT
        k = self.k[idx]
        x, dx, ddx = min_jerk(self.t_phase[idx] / cfg.t_shift)
        x = np.where(shift, x, 0.0)
        dx, ddx = np.where(shift, dx / cfg.t_shift, 0.0), np.where(shift, ddx / cfg.t_shift**2, 0.0)
        tau = np.zeros((idx.size, 6))

        # Frontal: eqs. (2)-(4), as WalkingGait._double_support.
        P_from = self.P_from[idx]
        span = np.where(shift, k * cfg.sway_cop - P_from, 0.0)
        P_d = P_from + span * x
        self.P_d[idx] = P_d
        dP, ddP = span * dx, span * ddx
        s = o[:, OBS_SWAY]
        theta_f = (o[:, OBS_AR_R], HALF_PI - s, HALF_PI + s, -o[:, OBS_AR_L])
        phi = phi_of_theta(theta_f)
        dphi = dphi_of_dtheta(
            (
                o[:, OBS_VEL + OBS_AR_R],
                -o[:, OBS_VEL + OBS_SWAY],
                o[:, OBS_VEL + OBS_SWAY],
                -o[:, OBS_VEL + OBS_AR_L],
            )
        )
        tcf = self.tau_cop_frontal[idx]
        tcf = np.where(P == P, _clamp(tcf + (P_d - P) * dt, self._lim_frontal), tcf)  # Eqs. (7)-(8)
        self.tau_cop_frontal[idx] = tcf
        r = _torso_roll(o)
        phi_d = _asin(_clamp((P_d + self._z_com * ddP / p.g) / self._k_P, 0.99))
        dphi_d = dP / (self._k_P * _cos(phi_d))
        phi_d = phi_d - r
        th0, th3 = theta_f[0] - r, theta_f[3] + r
        G = self._c_gravity * _cos(0.5 * (th0 + th3)) * _sin(0.5 * (th3 - th0))  # law.gravity_term, Eq. (5)
        tau_phi = tau_phi_law(phi - phi_d, dphi - dphi_d, tcf, G, g.frontal)  # Eq. (2)
        tau_phi = tau_phi + self._b_phi * dphi_d
        tau[:, OBS_SWAY] = self._c_sway * tau_phi  # Eq. (4)
        tau[:, OBS_AR_L] = self._c_roll_L * tau_phi
        tau[:, OBS_AR_R] = self._c_roll_R * tau_phi

        # Sagittal: the eq. (2) form on the legs' common pitch with the fore-aft CoP of both feet.
        delta = o[:, OBS_DIFF]
        theta, dtheta = _torso_pitch(o), o[:, OBS_GYRO + 1]
        x_L = 0.5 * p.L * (_sin(o[:, OBS_AP_L]) - _sin(o[:, OBS_AP_R]))
        X_from = self.X_from[idx]
        span = np.where(shift, np.where(k < 0, x_L, -x_L) + cfg.cop_x - X_from, 0.0)
        X_d = X_from + span * x
        self.X_d[idx] = X_d
        dX, ddX = span * dx, span * ddx
        loaded = F > 0.05 * self._weight
        f0, f1, f2, f3, f4, f5, f6, f7 = (o[:, OBS_LOAD + j] for j in range(8))
        l_x = p.l_x
        X = (
            (f0 + f1) * (x_L + l_x)
            + (f2 + f3) * (x_L - l_x)
            + (f4 + f5) * (l_x - x_L)
            - (f6 + f7) * (x_L + l_x)
        ) / F
        self.X[idx] = np.where(loaded, X, self.X[idx])
        tcs = self.tau_cop_sagittal[idx]
        tcs = np.where(loaded, _clamp(tcs + (X_d - X) * dt, self._lim_sagittal), tcs)
        self.tau_cop_sagittal[idx] = tcs
        k_X = (self._m_lean * _cos(delta) + self._mBhB) / self._M
        th_d = _asin(_clamp((X_d + self._z_com * ddX / p.g) / k_X, 0.9))
        dth_d = dX / (k_X * _cos(th_d))
        G_th = -self._weight * k_X * _sin(theta)
        tau_th = tau_phi_law(theta - th_d, dtheta - dth_d, tcs, G_th, g.sagittal)  # Eq. (2) form
        tau[:, OBS_AP_L] = tau[:, OBS_AP_R] = -0.5 * tau_th
        gd = g.differential
        tau[:, OBS_DIFF] = gd.K_p * (self.hold_delta[idx] - delta) - gd.K_d * o[:, OBS_VEL + OBS_DIFF]
        self.tau_ds[idx] = tau
        return tau

    # --- single support ---------------------------------------------------------------------------
    def _height_reference(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`WalkingGait._height_reference` of rows ``idx``."""
        cfg = self.cfg
        land = self.phase[idx] == LAND
        x, dx, _ = min_jerk(self.t_ss[idx] / cfg.t_lift)
        h0 = self.h0[idx]
        span = cfg.clearance - h0
        h, dh = h0 + span * x, span * dx / cfg.t_lift
        if not land.any():
            return h, dh
        t_phase = self.t_phase[idx]
        xl = t_phase / cfg.t_land
        y, dy, _ = min_jerk(xl)
        h_land0 = self.h_land0[idx]
        span = cfg.touch_height - h_land0
        down = xl < 1.0
        h_land = np.where(
            down, h_land0 + span * y, cfg.touch_height - cfg.land_speed * (t_phase - cfg.t_land)
        )
        dh_land = np.where(down, span * dy / cfg.t_land, -cfg.land_speed)
        return np.where(land, h_land, h), np.where(land, dh_land, dh)

    def _single_support(self, idx: np.ndarray, o: np.ndarray, P: np.ndarray) -> np.ndarray:
        cfg, p, g = self.cfg, self.p, self.gains
        dt = self.dt
        k = self.k[idx]
        right = k > 0  # stance on the right foot
        delta, s, ddelta, ds = (
            o[:, OBS_DIFF],
            o[:, OBS_SWAY],
            o[:, OBS_VEL + OBS_DIFF],
            o[:, OBS_VEL + OBS_SWAY],
        )

        def side(i_right: int, i_left: int) -> np.ndarray:
            return np.where(right, o[:, i_right], o[:, i_left])

        a_st, ap_st, a_sw, ap_sw = (
            side(OBS_AR_R, OBS_AR_L),
            side(OBS_AP_R, OBS_AP_L),
            side(OBS_AR_L, OBS_AR_R),
            side(OBS_AP_L, OBS_AP_R),
        )
        da_st, da_sw = (
            side(OBS_VEL + OBS_AR_R, OBS_VEL + OBS_AR_L),
            side(OBS_VEL + OBS_AR_L, OBS_VEL + OBS_AR_R),
        )
        dap_sw = side(OBS_VEL + OBS_AP_L, OBS_VEL + OBS_AP_R)
        fo, fi, ro, ri = (side(OBS_LOAD + 4 + j, OBS_LOAD + j) for j in range(4))
        theta, dtheta = _torso_pitch(o), o[:, OBS_GYRO + 1]
        t_ss = self.t_ss[idx]
        handover = np.where(t_ss < cfg.t_lift, min_jerk(t_ss / cfg.t_lift)[0], 1.0)
        handing = handover < 1.0
        last = self.tau_ds[idx]

        # -- frontal, torso roll --
        rho_u, drho_u = k * (-a_st - s), k * (-da_st - ds)
        r = _torso_roll(o)
        rho_uw = k * r
        lam_o, dlam_o = k * (r + s), k * (o[:, OBS_GYRO] + ds)
        h_legs = p.L * (_cos(ap_st) - _cos(ap_st + 2.0 * k * delta))
        h_ref, dh_ref = self._height_reference(idx)
        rho_ref = _asin(_clamp((h_ref - h_legs) / (2.0 * p.l_B), 0.9))
        drho_ref = dh_ref / (2.0 * p.l_B * _cos(rho_ref))
        cr, sr = _cos(rho_uw), _sin(rho_uw)
        dV_drho = self._g * (self._c_roll_hip * cr - self._mBhB * sr)
        gr = g.torso_roll
        tau_rho = gr.K_p * (rho_ref - rho_u) + gr.K_d * (drho_ref - drho_u) + dV_drho + g.b_hip * drho_ref
        tau_s = -k * tau_rho
        tau_s = np.where(handing, last[:, OBS_SWAY] + handover * (tau_s - last[:, OBS_SWAY]), tau_s)

        # -- frontal, stance ankle roll --
        tcs1 = self.tau_cop_single[idx]
        tcs1 = np.where(P == P, _clamp(tcs1 + k * (self.P_d[idx] - P) * dt, self._lim_single), tcs1)
        self.tau_cop_single[idx] = tcs1
        u_ref = (k * self.P_d[idx] - p.x_f) * self._M
        sin_lam = (u_ref + self._c_roll_hip * cr - self._mBhB * sr) / self._m_lean
        lam_d = _asin(_clamp(sin_lam, 0.99))
        dV_dlam = -self._g * _sin(lam_o) * self._m_lean
        tau_lam = tau_phi_law(lam_o - lam_d, dlam_o, tcs1, dV_dlam, g.frontal_single)  # Eq. (2) form
        tau_ar_st = tau_s - g.b_hip * ds - k * tau_lam

        # -- sagittal, stance leg --
        psi_s, psi_w = theta + k * delta, theta - k * delta
        dpsi_s = dtheta + k * ddelta
        sin_th = _sin(theta)
        psi_d = _asin(
            _clamp((cfg.cop_x * self._M + self._B * _sin(psi_w) - self._mBhB * sin_th) / self._A, 0.9)
        )
        psi0 = self.psi0[idx]
        psi_d = psi0 + (psi_d - psi0) * handover
        F_st = fo + fi + ro + ri
        X = p.l_x * (fo + fi - ro - ri) / F_st
        tcs = self.tau_cop_sagittal[idx]
        loaded = F_st > 0.05 * self._weight
        tcs = np.where(loaded, _clamp(tcs + (cfg.cop_x - X) * dt, self._lim_sagittal), tcs)
        self.tau_cop_sagittal[idx] = tcs
        dV_dpsi_s = -self._g * (self._A * _sin(psi_s) + 0.5 * self._mBhB * sin_th)
        dV_dpsi_w = self._g * (self._B * _sin(psi_w) - 0.5 * self._mBhB * sin_th)
        tau_psi = tau_phi_law(psi_s - psi_d, dpsi_s, tcs, dV_dpsi_s, g.sagittal)  # Eq. (2) form

        # -- sagittal, swing leg --
        lift = self.phase[idx] == LIFT
        x, dx, _ = min_jerk(self.t_sw[idx] / cfg.t_swing)
        x, dx = np.where(lift, 0.0, x), np.where(lift, 0.0, dx / cfg.t_swing)
        delta0 = self.delta0[idx]
        span = k * cfg.step_angle - delta0
        d_ref, dd_ref = delta0 + span * x, span * dx
        gd = g.differential
        tau_d = gd.K_p * (d_ref - delta) + gd.K_d * (dd_ref - ddelta) - 2.0 * k * dV_dpsi_w + g.b_hip * dd_ref
        tau_ap_st = 0.5 * k * (tau_d - g.b_hip * ddelta) - tau_psi

        # -- swing foot parallel to the stance foot --
        sp, sq = g.swing_ankle_pitch, g.swing_ankle_roll
        tau_ap_sw = sp.K_p * (ap_st + psi_s - psi_w - ap_sw) - sp.K_d * dap_sw
        tau_ar_sw = sq.K_p * (a_st - a_sw) + sq.K_d * (da_st - da_sw)

        tau = np.empty((idx.size, 6))
        tau[:, OBS_DIFF], tau[:, OBS_SWAY] = tau_d, tau_s
        tau[:, OBS_AR_R] = np.where(right, tau_ar_st, tau_ar_sw)
        tau[:, OBS_AP_R] = np.where(right, tau_ap_st, tau_ap_sw)
        tau[:, OBS_AR_L] = np.where(right, tau_ar_sw, tau_ar_st)
        tau[:, OBS_AP_L] = np.where(right, tau_ap_sw, tau_ap_st)
        # Bumpless hand-over of the differential, both ankle pitches and the swing ankle roll.
        blended = last + handover[:, None] * (tau - last)
        swing_roll = np.where(right, OBS_AR_L, OBS_AR_R)
        cols = np.arange(6)
        blend = handing[:, None] & (
            (cols == OBS_DIFF) | (cols == OBS_AP_L) | (cols == OBS_AP_R) | (cols == swing_roll[:, None])
        )
        return np.where(blend, blended, tau)

    # --- phase entries ----------------------------------------------------------------------------
    def _start_shift(self, rows: np.ndarray, O: np.ndarray) -> None:  # noqa: N803
        self._enter(rows, SHIFT)
        self.P_from[rows] = self.P_d[rows]
        o = O[rows]
        x_L = 0.5 * self.p.L * (_sin(o[:, OBS_AP_L]) - _sin(o[:, OBS_AP_R]))
        X = self.cfg.cop_x + np.where(self.k[rows] > 0, x_L, -x_L)
        self.X_from[rows] = self.X_d[rows] = self.X[rows] = X
        self.tau_cop_frontal[rows] = 0.0
        self.tau_cop_sagittal[rows] = 0.0
        self.hold_delta[rows] = o[:, OBS_DIFF]

    def _start_single(self, rows: np.ndarray, O: np.ndarray) -> None:  # noqa: N803
        o, k = O[rows], self.k[rows]
        right = k > 0
        a_st = np.where(right, o[:, OBS_AR_R], o[:, OBS_AR_L])
        ap_st = np.where(right, o[:, OBS_AP_R], o[:, OBS_AP_L])
        self._enter(rows, LIFT)
        self.t_ss[rows] = 0.0
        delta = o[:, OBS_DIFF]
        rho_u = k * (-a_st - o[:, OBS_SWAY])
        h_legs = self.p.L * (_cos(ap_st) - _cos(ap_st + 2.0 * k * delta))  # WalkingGait._swing_sole_height
        self.h0[rows] = h_legs + 2.0 * self.p.l_B * _sin(rho_u)
        self.psi0[rows] = _torso_pitch(o) + k * delta
        self.delta0[rows] = delta
        self.X_d[rows] = self.X[rows] = self.cfg.cop_x
        self.tau_cop_single[rows] = 0.0
        self.tau_cop_sagittal[rows] = 0.0
