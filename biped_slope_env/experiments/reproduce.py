"""``biped-slope reproduce {fig5,fig6}``: the paper's double-support CoP experiments in simulation.

Fig. 5 (Section 4.2): the right foot 4 cm ahead of the left, the desired CoP sways 4 cm laterally in
14 s, control from t = 2 s, gains K_d 0.0005, K_p 15, K_CoP 300, the same controller on every slope.
Fig. 6: upright start, the desired CoP moves from 0 to -0.02 m (towards the left foot) in 5 s from
t = 2 s, K_d 0.0005, K_CoP 75, K_p in {10, 7.5, 7, 6, 5.5}, with and without gravity compensation,
5 Hz low-pass on the load cells, flat ground.

Sign convention (the paper's, eq. (D.2)): the lateral CoP ``P`` and the sway ``phi`` are positive towards
the right foot, so "left" is negative; ``P = -info["cop"][1]`` of BipedSlope-v0 (whose y points left).

Readings of the paper's text where it leaves a choice (each a keyword argument):

- "sway 4 cm laterally in 14 s from left to right to left again": one period of a sine of 2 cm
  amplitude, first towards the left, ``P_d = -0.02 sin(2 pi (t - 2) / 14)`` for 2 <= t <= 16 s, then 0
  (a 4 s rest at the end gives ``phi`` at rest); it starts where the robot stands, without a jump;
- "moved from the center (0 m) to -0.02 m in 5 s at 2 s": a 5 s ramp from t = 2 s, then held.

No gain needed a change for the simulation's units: the paper's K_d (0.0005 N m s/rad) is negligible
next to the motors' back-EMF damping along ``phi`` (about 5 N m s/rad, from the MJCF), which is what
stabilises the loop (without it these gains are unstable: ``biped_slope_env.control.stability``).

``--gains lqr`` (Fig. 5 only) runs gains designed by :func:`~biped_slope_env.control.stability.lqr_gains`
on the 100 Hz sampled model (weights ``LQR_Q``, ``LQR_R``), with two additions that are not the
paper's: the stationary sway for ``P_d`` as ``phi_d`` (``CoPGains.sway_feedforward``) and a bumpless
switch from the hold to the law at t = 2 s (``CoPBalanceController(bumpless=True)``).

This module may touch the simulator (to place the feet for Fig. 5); the controller sees observations
only.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any, Literal

import numpy as np
import tyro

from biped_slope_env.control.balance import CoPBalanceController
from biped_slope_env.control.five_link import FiveLinkModel
from biped_slope_env.control.law import FIG5_GAINS, CoPGains
from biped_slope_env.control.stability import (
    closed_loop_matrix,
    is_stabilising,
    linearise,
    lqr_gains,
    stationary_state,
)
from biped_slope_env.envs import BipedSlopeEnv
from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import output_folder, write_files
from biped_slope_env.eval.runner import EpisodeHooks, run_episode
from biped_slope_env.model import constants as C
from biped_slope_env.policies.balance import BalancePolicy

T_START = 2.0  # [s] control starts (Section 4.2)
FIG6_K_P = (10.0, 7.5, 7.0, 6.0, 5.5)
FIG6_GAINS = CoPGains(K_d=0.0005, K_p=10.0, K_cop=75.0, lowpass_hz=5.0)
# LQR weights on [phi, dphi, tau_CoP] and on u = Delta tau_phi (Bryson's rule: about 3 mm s of integrated
# CoP error against about 3 N m of torque), designed for the 100 Hz sampled loop, with the stationary
# sway as feedforward (CoPGains.sway_feedforward).
LQR_Q = (0.0, 0.0, 1.0e5)
LQR_R = 0.1
TARGET_RMS_PAPER = 3e-3  # [m] Fig. 5 with the paper's gains, each slope, and between slopes
TARGET_RMS_LQR = 1e-3  # [m] Fig. 5 with the LQR gains
GAIN_SETS = ("paper", "lqr")


# --- references ---------------------------------------------------------------------------------
def sway_reference(t: float, t0: float = T_START, period: float = 14.0, amplitude: float = 0.02) -> float:
    """Fig. 5's desired CoP [m]: one sine period, left (negative) first, zero before ``t0`` and after."""
    if t < t0 or t > t0 + period:
        return 0.0
    return -amplitude * math.sin(2.0 * math.pi * (t - t0) / period)


def shift_reference(t: float, t0: float = T_START, ramp: float = 5.0, target: float = -0.02) -> float:
    """Fig. 6's desired CoP [m]: from 0 to ``target`` in ``ramp`` seconds from ``t0`` (a step if 0)."""
    if t < t0:
        return 0.0
    if ramp <= 0 or t >= t0 + ramp:
        return target
    return target * (t - t0) / ramp


# --- set-up ---------------------------------------------------------------------------------------
def make_env(timestep: float = 0.001, frame_skip: int = 10, drive: str = "voltage"):
    """A BipedSlope-v0 without time limit or initial velocity noise (the experiments start at rest)."""

    return BipedSlopeEnv(reset_noise_scale=0.0, timestep=timestep, frame_skip=frame_skip, drive=drive)


def reset_with_foot_offset(env, slope_deg: float, cross_slope_deg: float, offset: float, seed: int = 0):
    """Reset on the given floor with the right foot ``offset`` [m] ahead of the left, both flat.

    The env's reset stands the robot with legs vertical in the frontal plane; here the whole robot is
    posed in the slope frame as on flat ground, the hip structure parallel to the floor, the same hip
    sway as the env's reset, the hip differential at ``-asin(offset / 2L)`` (the right leg forward),
    the ankle pitches undoing it and the ankle rolls the sway, so both soles lie in one plane parallel
    to the hip structure; then that plane is put on the floor. Returns the observation.
    """
    env.reset(seed=seed, options={"slope_deg": slope_deg, "cross_slope_deg": cross_slope_deg})
    return place_feet(env, offset)


def place_feet(env, offset: float) -> np.ndarray:
    """Pose the robot just reset on its floor with the right foot ``offset`` [m] ahead of the left, both
    flat (:func:`reset_with_foot_offset`); returns the observation."""
    import mujoco

    model, data, ix = env.model, env.data, env.index.qpos
    L = -float(model.body(C.FOOT_L).pos[2])
    if not (math.isfinite(offset) and abs(offset) < 2 * L):
        raise UsageError(f"offset must be a finite distance below 2 L = {2 * L} m, got {offset!r}")
    delta = -math.asin(offset / (2.0 * L))  # tendon hip_differential = -hip_pitch_L = hip_pitch_R
    qpos = data.qpos.copy()
    sway = float(qpos[ix[C.HIP_ROLL_L]])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(env.slope_frame).ravel())
    qpos[0:3], qpos[3:7] = 0.0, quat
    qpos[ix[C.HIP_PITCH_L]], qpos[ix[C.HIP_PITCH_R]] = -delta, delta
    qpos[ix[C.ANKLE_PITCH_L]], qpos[ix[C.ANKLE_PITCH_R]] = delta, -delta
    for side in ("L", "R"):
        qpos[ix[f"hip_roll_{side}"]] = sway
        qpos[ix[f"ankle_roll_{side}"]] = -sway
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    qpos[0:3] = -0.5 * (data.site(C.SOLE_L).xpos + data.site(C.SOLE_R).xpos)
    env.set_state(qpos, np.zeros(model.nv))
    return data.sensordata[: C.OBS_SENSOR_DIM].copy()


# --- one trial ------------------------------------------------------------------------------------
@dataclass
class Trial:
    """Time series of one run, sampled at the control rate (after each step)."""

    label: str
    slope_deg: float
    cross_slope_deg: float
    t: np.ndarray
    P: np.ndarray  # measured lateral CoP [m] (the simulator's, slope frame), right positive
    P_d: np.ndarray
    phi: np.ndarray  # sway from the encoders, eq. (B.5) [rad]
    tau_phi: np.ndarray
    saturated: float  # fraction of control steps with a frontal actuator at its torque limit
    fell: str | None

    def after(self, t0: float = T_START) -> np.ndarray:
        return self.t >= t0


class TrialHooks(EpisodeHooks):
    """Fig. 5's and Fig. 6's traces of an episode, sampled after each control step: the lateral CoP and
    its reference, the sway (eq. (B.5)), the law's torque, the frontal actuators' saturation; the feet
    placed ``foot_offset`` apart at the reset (:func:`place_feet`), if given."""

    def __init__(self, env, controller, reference: Callable[[float], float], n: int, foot_offset=None):
        self.env, self.controller, self.reference, self.foot_offset = env, controller, reference, foot_offset
        self.t, self.P, self.P_d, self.phi, self.tau_phi = (np.full(n, np.nan) for _ in range(5))
        self.sat, self.fell = 0, None
        self.frontal = [1, 3, 5]
        self.limit = env.model.actuator_forcerange[self.frontal, 1] * (
            1.0 - 1e-9
        )  # the drives' current limit

    def on_reset(self, ep, obs, info):
        return None if self.foot_offset is None else place_feet(self.env, self.foot_offset)

    def on_step(self, ep, obs, action, reward, terminated, truncated, info):
        env, k = self.env, ep.t - 1
        self.sat += bool(np.any(np.abs(env.data.actuator_force[self.frontal]) >= self.limit))
        tk = (k + 1) * env.dt
        q = obs[C.OBS_ENCODER_POS]
        cop_y = -float(info["cop"][1]) if info["cop_valid"] else math.nan  # no load: no CoP (a gap)
        self.t[k], self.P[k], self.P_d[k] = tk, cop_y, self.reference(tk)
        self.phi[k] = -0.5 * (q[3] + q[5])  # eq. (B.5) with theta_LA = -roll_L, theta_RA = roll_R
        self.tau_phi[k] = self.controller.law.state.tau_phi
        if terminated or truncated:
            self.fell = info["termination_reason"] or info["truncation_reason"]


def run_trial(
    env,
    controller: CoPBalanceController,
    reference: Callable[[float], float],
    seconds: float,
    slope_deg: float,
    cross_slope_deg: float,
    seed: int,
    label: str,
    foot_offset: float | None = None,
) -> Trial:
    """Run ``controller`` for ``seconds`` from a reset on the given floor (with the feet ``foot_offset``
    apart if given): one episode of the runner (:func:`~biped_slope_env.eval.runner.run_episode`)."""
    n = int(round(seconds / env.dt))
    hooks = TrialHooks(env, controller, reference, n, foot_offset)
    policy = BalancePolicy(env, controller=controller, reference=reference)
    run_episode(env, policy, slope_deg, cross_slope_deg, seed, n, 0.0, hooks=hooks)
    return Trial(
        label=label,
        slope_deg=env.slope_deg,
        cross_slope_deg=env.cross_slope_deg,
        t=hooks.t,
        P=hooks.P,
        P_d=hooks.P_d,
        phi=hooks.phi,
        tau_phi=hooks.tau_phi,
        saturated=hooks.sat / max(n, 1),
        fell=hooks.fell,
    )


def _rms(x: np.ndarray) -> float:
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x**2))) if x.size else math.nan


def _grounds(slopes: Sequence[float], cross_slopes: Sequence[float]) -> list[tuple[float, float]]:
    """Each slope along the walking direction (no cross slope), then each cross slope (no slope)."""
    for name, vals in (("slopes", slopes), ("cross_slopes", cross_slopes)):
        for v in vals:
            if not (isinstance(v, int | float) and math.isfinite(v) and abs(v) <= 30.0):
                raise UsageError(f"{name} must be finite angles within +-30 degrees, got {v!r}")
    out: list[tuple[float, float]] = []
    for g in [(float(s), 0.0) for s in slopes] + [(0.0, float(c)) for c in cross_slopes]:
        if g not in out:
            out.append(g)
    if not out:
        raise UsageError("give at least one slope or cross slope")
    return out


def _ground_label(slope: float, cross: float) -> str:
    if slope == 0 and cross == 0:
        return "flat"
    return f"along {slope:+g} deg" if cross == 0 else f"across {cross:+g} deg"


def lqr_design(dt: float = 0.01):
    """The LQR gains of Fig. 5's ``--gains lqr`` (weights ``LQR_Q``, ``LQR_R``, sampled at ``dt``)."""
    base = replace(FIG5_GAINS, sway_feedforward=True)
    return lqr_gains(np.diag(LQR_Q), LQR_R, dt=dt, base=base)


# --- Fig. 5 -------------------------------------------------------------------------------------------
def reproduce_fig5(
    out: str | Path | None = None,
    slopes: Sequence[float] = (0.0, 2.0, -2.0),
    cross_slopes: Sequence[float] = (0.0, 2.0, -2.0),
    gains: str = "paper",
    foot_offset: float = 0.04,
    rest_seconds: float = 4.0,
    seed: int = 0,
    drive: str = "voltage",
) -> dict:
    """Fig. 5: CoP tracking of a 4 cm sway on each floor; writes PNG, JSON and markdown to ``out``.

    ``drive``: the env's drive model (``motor.Drive``), "voltage" (the default) or "current"."""
    if gains not in GAIN_SETS:
        raise UsageError(f"gains must be one of {GAIN_SETS}, got {gains!r}")
    if not (math.isfinite(rest_seconds) and rest_seconds >= 1.0):
        raise UsageError(
            f"rest_seconds must be >= 1 s (phi at rest is the mean of the last second), got {rest_seconds}"
        )
    grounds = _grounds(slopes, cross_slopes)
    env = make_env(drive=drive)
    design = None
    if gains == "paper":
        g = FIG5_GAINS
    else:
        design = lqr_design(env.dt)
        g = design.gains
    bumpless = gains == "lqr"
    seconds = T_START + 14.0 + rest_seconds
    trials = []
    for slope, cross in grounds:
        ctrl = CoPBalanceController(
            env.dt, gains=g, t_start=T_START, bumpless=bumpless, action_scale=env.drive.action_scale
        )
        label = _ground_label(slope, cross)
        trials.append(run_trial(env, ctrl, sway_reference, seconds, slope, cross, seed, label, foot_offset))
    env.close()

    model = FiveLinkModel()
    rows = []
    for tr in trials:
        m = tr.after()
        err = (tr.P - tr.P_d)[m]
        rest = tr.t >= tr.t[-1] - 1.0
        st = stationary_state(0.0, g, model=model, slope_deg=tr.slope_deg, cross_slope_deg=tr.cross_slope_deg)
        rows.append(
            dict(
                ground=tr.label,
                slope_deg=tr.slope_deg,
                cross_slope_deg=tr.cross_slope_deg,
                rms_error_mm=1e3 * _rms(err),
                max_error_mm=1e3 * float(np.nanmax(np.abs(err))),
                phi_start_deg=math.degrees(float(tr.phi[tr.t <= T_START][-1])),
                phi_rest_deg=math.degrees(float(np.nanmean(tr.phi[rest]))),
                phi_rest_analysis_deg=math.degrees(st.phi),
                saturated_fraction=tr.saturated,
                fell=tr.fell,
            )
        )
    ref = trials[0]
    for row, tr in zip(rows, trials, strict=True):
        m = ref.after() & tr.after()
        row["rms_vs_" + ref.label.replace(" ", "_") + "_mm"] = 1e3 * _rms((tr.P - ref.P)[m])
    pairwise = max(
        (1e3 * _rms((a.P - b.P)[a.after()]) for i, a in enumerate(trials) for b in trials[i + 1 :]),
        default=0.0,
    )
    rms_max = max(r["rms_error_mm"] for r in rows)
    target = (TARGET_RMS_PAPER if gains == "paper" else TARGET_RMS_LQR) * 1e3
    cross = [r for r in rows if r["cross_slope_deg"] != 0 or r["ground"] == "flat"]
    phi_span = (
        max(r["phi_rest_deg"] for r in cross) - min(r["phi_rest_deg"] for r in cross) if len(cross) > 1 else 0
    )
    phi_span_analysis = (
        max(r["phi_rest_analysis_deg"] for r in cross) - min(r["phi_rest_analysis_deg"] for r in cross)
        if len(cross) > 1
        else 0
    )
    findings = [
        dict(
            finding="similar CoP trajectories on every slope (Fig. 5(a)-(c))",
            measure=f"largest RMS difference between two floors' CoP trajectories: {pairwise:.2f} mm",
            shown=bool(pairwise <= TARGET_RMS_PAPER * 1e3 and not any(r["fell"] for r in rows)),
        ),
        dict(
            finding="the lateral posture adjusts itself to the slope (Fig. 5(d))",
            measure=(
                f"phi at rest spans {phi_span:.2f} deg over the cross slopes "
                f"(analysis {phi_span_analysis:.2f} deg); slopes along the walking direction need no frontal "
                "change: "
                + ", ".join(
                    f"{r['ground']} {r['phi_rest_deg']:+.2f} (analysis {r['phi_rest_analysis_deg']:+.2f})"
                    for r in rows
                    if r["cross_slope_deg"] == 0
                )
                + " deg"
            ),
            shown=bool(len(cross) > 1 and phi_span > 0.5 * phi_span_analysis > 0),
        ),
        dict(
            finding=f"RMS CoP error after t = 2 s <= {target:.0f} mm on every floor",
            measure=f"largest RMS error {rms_max:.2f} mm",
            shown=bool(rms_max <= target),
        ),
    ]
    result = dict(
        figure="fig5",
        gains=gains,
        gain_values=asdict(g),
        lqr=None
        if design is None
        else dict(
            Q_diag=list(LQR_Q),
            R=LQR_R,
            dt=design.dt,
            K=design.K.tolist(),
            eigenvalues_abs=np.abs(design.eigenvalues).tolist(),
        ),
        setup=dict(
            foot_offset_m=foot_offset,
            reference="P_d = -0.02 sin(2 pi (t - 2) / 14) for 2 <= t <= 16 s, else 0",
            t_start_s=T_START,
            seconds=seconds,
            lowpass_hz=g.lowpass_hz,
            bumpless_start=bumpless,
            seed=seed,
        ),
        rows=rows,
        pairwise_rms_max_mm=pairwise,
        findings=findings,
    )
    out = output_folder(out, "fig5")
    stem = f"fig5_{gains}"
    _plot_fig5(trials, rows, g, out / f"{stem}.png")
    write_files(result, _fig5_markdown(result, ref.label), out / f"{stem}.json", out / f"{stem}.md", indent=2)
    print(f"wrote {out / stem}.png, .json, .md")
    return result


def _fig5_markdown(res: dict, ref_label: str) -> str:
    g = res["gain_values"]
    head = (
        f"# Fig. 5 reproduction, {res['gains']} gains: K_p {g['K_p']:.4g}, K_d {g['K_d']:.4g}, "
        f"K_CoP {g['K_cop']:.4g}, gravity compensation {'on' if g['gravity_compensation'] else 'off'}, "
        f"sway feedforward {'on' if g['sway_feedforward'] else 'off'}\n\n"
        f"Right foot {100 * res['setup']['foot_offset_m']:.0f} cm ahead; {res['setup']['reference']}; "
        f"control from t = {res['setup']['t_start_s']:g} s. CoP and phi positive towards the right foot.\n\n"
    )
    key = "rms_vs_" + ref_label.replace(" ", "_") + "_mm"
    lines = [
        f"| floor | RMS error [mm] | max error [mm] | RMS vs {ref_label} [mm] | phi at t=2 s [deg] "
        "| phi at rest [deg] | analysis [deg] | saturated | fell |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in res["rows"]:
        lines.append(
            f"| {r['ground']} | {r['rms_error_mm']:.2f} | {r['max_error_mm']:.2f} | {r[key]:.2f} | "
            f"{r['phi_start_deg']:+.2f} | {r['phi_rest_deg']:+.2f} | {r['phi_rest_analysis_deg']:+.2f} | "
            f"{100 * r['saturated_fraction']:.0f} % | {r['fell'] or 'no'} |"
        )
    lines += ["", f"Largest RMS difference between two floors: {res['pairwise_rms_max_mm']:.2f} mm.", ""]
    lines += ["| finding | measured | shown |", "|---|---|---|"]
    lines += [
        f"| {f['finding']} | {f['measure']} | {'yes' if f['shown'] else 'no'} |" for f in res["findings"]
    ]
    return head + "\n".join(lines) + "\n"


def _plot_fig5(trials: list[Trial], rows: list[dict], g: CoPGains, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = [
        ("along the walking direction", [t for t in trials if t.cross_slope_deg == 0]),
        ("across the walking direction", [t for t in trials if t.cross_slope_deg != 0 or t.slope_deg == 0]),
    ]
    groups = [(name, ts) for name, ts in groups if ts]
    fig, axes = plt.subplots(2, len(groups), figsize=(6.0 * len(groups), 6.5), sharex=True, squeeze=False)
    for j, (name, ts) in enumerate(groups):
        ax = axes[0, j]
        ax.plot(ts[0].t, 1e3 * ts[0].P_d, "k--", lw=1.2, label="desired")
        for tr in ts:
            ax.plot(tr.t, 1e3 * tr.P, lw=1.0, label=tr.label)
        ax.set_ylabel("lateral CoP P [mm] (right +)")
        ax.set_title(f"CoP, slopes {name}")
        ax.legend(fontsize=8)
        ax = axes[1, j]
        for tr in ts:
            ax.plot(tr.t, np.degrees(tr.phi), lw=1.0, label=tr.label)
        ax.set_ylabel("sway phi [deg] (right +)")
        ax.set_xlabel("time [s]")
        ax.set_title("sway angle phi to the floor normal (Fig. 5(d))")
        ax.legend(fontsize=8)
        for a in axes[:, j]:
            a.axvline(T_START, color="0.7", lw=0.8)
            a.grid(alpha=0.3)
    fig.suptitle(
        f"Fig. 5 in simulation: K_p {g.K_p:.3g}, K_d {g.K_d:.3g}, K_CoP {g.K_cop:.3g}"
        + (", sway feedforward" if g.sway_feedforward else "")
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --- Fig. 6 -------------------------------------------------------------------------------------------
def step_metrics(tr: Trial, target: float, t0: float = T_START) -> dict:
    """Rise time (10 % to 90 % of the move), times to 50 % and 90 % from ``t0``, overshoot beyond
    ``target`` [%], and the residual oscillation (peak-to-peak of the CoP over the last 3 s) [mm]."""
    m = tr.after(t0) & np.isfinite(tr.P)
    t, x = tr.t[m], tr.P[m] / target  # 0 -> 1
    out = dict(
        rise_time_s=math.nan, t50_s=math.nan, t90_s=math.nan, overshoot_pct=math.nan, residual_pp_mm=math.nan
    )
    if x.size == 0:
        return out
    i10, i50, i90 = (np.flatnonzero(x >= f) for f in (0.1, 0.5, 0.9))
    if i50.size:
        out["t50_s"] = float(t[i50[0]] - t0)
    if i10.size and i90.size:
        out["rise_time_s"] = float(t[i90[0]] - t[i10[0]])
        out["t90_s"] = float(t[i90[0]] - t0)
    out["overshoot_pct"] = float(100.0 * max(0.0, np.nanmax(x) - 1.0))
    last = t >= t[-1] - 3.0
    out["residual_pp_mm"] = float(1e3 * (np.nanmax(tr.P[m][last]) - np.nanmin(tr.P[m][last])))
    return out


def reproduce_fig6(
    out: str | Path | None = None,
    slopes: Sequence[float] = (0.0,),
    cross_slopes: Sequence[float] = (0.0,),
    K_p: Sequence[float] = FIG6_K_P,
    ramp_seconds: float = 5.0,
    seconds: float = 16.0,
    target: float = -0.02,
    seed: int = 0,
    drive: str = "voltage",
) -> dict:
    """Fig. 6: the CoP's response to a 2 cm shift to the left, with and without gravity compensation."""
    if not K_p or not all(isinstance(k, int | float) and math.isfinite(k) and k >= 0 for k in K_p):
        raise UsageError(f"K_p must be a non-empty list of finite gains >= 0, got {K_p!r}")
    if not (math.isfinite(ramp_seconds) and ramp_seconds >= 0):
        raise UsageError(f"ramp_seconds must be >= 0, got {ramp_seconds}")
    if not (math.isfinite(seconds) and seconds >= T_START + ramp_seconds + 3.0):
        raise UsageError(
            f"seconds must be >= {T_START + ramp_seconds + 3.0} (2 s + ramp + 3 s), got {seconds}"
        )
    grounds = _grounds(slopes, cross_slopes)
    env = make_env(drive=drive)

    def ref(t: float) -> float:
        return shift_reference(t, T_START, ramp_seconds, target)

    trials: dict[tuple, Trial] = {}
    rows = []
    for slope, cross in grounds:
        for comp in (True, False):
            for kp in K_p:
                g = replace(FIG6_GAINS, K_p=float(kp), gravity_compensation=comp)
                ctrl = CoPBalanceController(
                    env.dt, gains=g, t_start=T_START, action_scale=env.drive.action_scale
                )
                tr = run_trial(env, ctrl, ref, seconds, slope, cross, seed, f"K_p {kp:g}")
                trials[(slope, cross, comp, kp)] = tr
                stable, ev = is_stabilising(g, dt=env.dt, P_d=target, slope_deg=slope, cross_slope_deg=cross)
                _, ev_c = is_stabilising(g, P_d=target, slope_deg=slope, cross_slope_deg=cross)
                slow = ev_c[np.argmax(ev_c.real)]
                kw = dict(P_d=target, slope_deg=slope, cross_slope_deg=cross)
                rows.append(
                    dict(
                        ground=_ground_label(slope, cross),
                        gravity_compensation=comp,
                        K_p=float(kp),
                        **step_metrics(tr, target),
                        fell=tr.fell,
                        saturated_fraction=tr.saturated,
                        analysis_stable_100Hz=stable,
                        analysis_max_abs_z=float(np.max(np.abs(ev))),
                        analysis_slowest_pole=[float(slow.real), float(abs(slow.imag))],
                        analysis_damping_ratio=float(-slow.real / abs(slow)) if abs(slow) > 0 else math.nan,
                        analysis_max_K_cop=max_stable_K_cop(g, dt=env.dt, **kw),
                    )
                )
    env.close()
    findings = _fig6_findings(rows, K_p)
    result = dict(
        figure="fig6",
        gain_values=asdict(FIG6_GAINS),
        K_p=list(map(float, K_p)),
        setup=dict(
            reference=f"P_d from 0 to {target} m in {ramp_seconds:g} s from t = {T_START:g} s, then held",
            seconds=seconds,
            seed=seed,
        ),
        rows=rows,
        findings=findings,
    )
    out = output_folder(out, "fig6")
    _plot_fig6(trials, grounds, K_p, out / "fig6.png")
    write_files(result, _fig6_markdown(result), out / "fig6.json", out / "fig6.md", indent=2)
    print(f"wrote {out / 'fig6'}.png, .json, .md")
    return result


def max_stable_K_cop(gains: CoPGains, dt: float | None = 0.01, hi: float = 1e4, **kwargs) -> float:
    """The largest ``K_CoP`` [N m/(m s)] up to which ``gains`` with that ``K_CoP`` stabilise the loop
    (the linearised loop of :mod:`biped_slope_env.control.stability`, sampled at ``dt``; keyword
    arguments ``P_d``, ``slope_deg``, ``cross_slope_deg``); 0 if none does."""
    st = stationary_state(kwargs.get("P_d", 0.0), gains, **{k: v for k, v in kwargs.items() if k != "P_d"})
    lin = linearise(st, gravity_compensation=gains.gravity_compensation)

    def stable(k: float) -> bool:
        ev = np.linalg.eigvals(closed_loop_matrix(lin, replace(gains, K_cop=float(k)), dt))
        return bool(np.all(np.abs(ev) < 1.0)) if dt is not None else bool(np.all(ev.real < 0.0))

    grid = np.geomspace(1.0, hi, 60)
    ok = [stable(k) for k in grid]
    if not ok[0]:
        return 0.0
    if all(ok):
        return float(hi)
    lo_k, hi_k = grid[ok.index(False) - 1], grid[ok.index(False)]
    for _ in range(30):
        mid = math.sqrt(lo_k * hi_k)
        lo_k, hi_k = (mid, hi_k) if stable(mid) else (lo_k, mid)
    return float(lo_k)


def _fig6_findings(rows: list[dict], K_p: Sequence[float]) -> list[dict]:
    by = {(r["ground"], r["gravity_compensation"], r["K_p"]): r for r in rows}
    out = []
    for ground in dict.fromkeys(r["ground"] for r in rows):
        faster, compared = [], 0
        for kp in K_p:
            w, wo = by[(ground, True, float(kp))], by[(ground, False, float(kp))]
            if not (w["fell"] or wo["fell"]) and math.isfinite(w["t50_s"]) and math.isfinite(wo["t50_s"]):
                compared += 1
                faster.append(wo["t50_s"] < w["t50_s"])
        out.append(
            dict(
                finding=f"faster response without gravity compensation at equal K_p ({ground})",
                measure=f"time to 50 % of the move shorter without G for {sum(faster)} of {compared} "
                "K_p values (t90 is blurred by the oscillation without G)",
                shown=bool(compared > 0 and all(faster)),
            )
        )
        ks = sorted(float(k) for k in K_p)
        t50 = [by[(ground, True, k)]["t50_s"] for k in ks]
        out.append(
            dict(
                finding=f"smaller K_p responds faster ({ground}, with G)",
                measure="t50 "
                + ", ".join(f"{t:.2f}" for t in t50)
                + " s for K_p "
                + ", ".join(f"{k:g}" for k in ks),
                shown=bool(all(a <= b for a, b in zip(t50, t50[1:], strict=False))),
            )
        )
        kmin, kmax = ks[0], ks[-1]
        wo_small, wo_large, w_small = (
            by[(ground, False, kmin)],
            by[(ground, False, kmax)],
            by[(ground, True, kmin)],
        )

        def swing(r: dict) -> float:
            return math.inf if r["fell"] else r["residual_pp_mm"]

        shown = swing(wo_small) > max(swing(wo_large), swing(w_small)) and (
            bool(wo_small["fell"])
            or wo_small["overshoot_pct"] > max(wo_large["overshoot_pct"], w_small["overshoot_pct"])
        )
        out.append(
            dict(
                finding=f"oscillation at small K_p without gravity compensation ({ground})",
                measure=(
                    f"without G, K_p {kmin:g}: overshoot {wo_small['overshoot_pct']:.0f} %, last-3-s swing "
                    f"{wo_small['residual_pp_mm']:.1f} mm{' (fell)' if wo_small['fell'] else ''}; "
                    f"K_p {kmax:g}: {wo_large['overshoot_pct']:.0f} %, {wo_large['residual_pp_mm']:.1f} mm; "
                    f"with G, K_p {kmin:g}: {w_small['overshoot_pct']:.0f} %, "
                    f"{w_small['residual_pp_mm']:.1f} mm"
                ),
                shown=bool(shown),
            )
        )
        margins = [
            (k, by[(ground, True, k)]["analysis_max_K_cop"], by[(ground, False, k)]["analysis_max_K_cop"])
            for k in ks
        ]
        out.append(
            dict(
                finding=f"with G a larger K_CoP can be set at equal K_p ({ground}, analysis)",
                measure="largest stable K_CoP with / without G: "
                + ", ".join(f"K_p {k:g}: {a:.0f} / {b:.0f}" for k, a, b in margins),
                shown=bool(all(a > b for _, a, b in margins)),
            )
        )
    return out


def _fig6_markdown(res: dict) -> str:
    g = res["gain_values"]
    head = (
        f"# Fig. 6 reproduction: K_d {g['K_d']:g}, K_CoP {g['K_cop']:g}, {g['lowpass_hz']:g} Hz low-pass on "
        f"the load cells\n\n{res['setup']['reference']} (left is negative). Rise time 10-90 % of the move; "
        "t50, t90 from the start of the move; analysis: the linearised loop sampled at 100 Hz with the "
        "filter (`biped_slope_env.control.stability`): stable or not, the slowest pole of the continuous "
        "loop and its damping ratio, and the largest K_CoP that keeps the sampled loop stable.\n\n"
    )
    lines = [
        "| floor | G comp. | K_p | rise time [s] | t50 [s] | t90 [s] | overshoot [%] | last-3-s swing [mm] "
        "| fell | analysis stable | slowest pole | damping ratio | largest stable K_CoP |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in res["rows"]:
        re_, im_ = r["analysis_slowest_pole"]
        lines.append(
            f"| {r['ground']} | {'with' if r['gravity_compensation'] else 'without'} | {r['K_p']:g} | "
            f"{r['rise_time_s']:.2f} | {r['t50_s']:.2f} | {r['t90_s']:.2f} | {r['overshoot_pct']:.0f} | "
            f"{r['residual_pp_mm']:.2f} | {r['fell'] or 'no'} | "
            f"{'yes' if r['analysis_stable_100Hz'] else 'no'} | "
            f"{re_:.3f} +- {im_:.3f}j | {r['analysis_damping_ratio']:.2f} | {r['analysis_max_K_cop']:.0f} |"
        )
    lines += ["", "| finding | measured | shown |", "|---|---|---|"]
    lines += [
        f"| {f['finding']} | {f['measure']} | {'yes' if f['shown'] else 'no'} |" for f in res["findings"]
    ]
    return head + "\n".join(lines) + "\n"


def _plot_fig6(trials: dict, grounds, K_p, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(grounds), 2, figsize=(11, 3.8 * len(grounds)), sharey=True, squeeze=False)
    for i, (slope, cross) in enumerate(grounds):
        for j, comp in enumerate((True, False)):
            ax = axes[i, j]
            first = trials[(slope, cross, comp, K_p[0])]
            ax.plot(first.t, 1e3 * first.P_d, "k--", lw=1.2, label="desired")
            for kp in K_p:
                tr = trials[(slope, cross, comp, kp)]
                ax.plot(
                    tr.t, 1e3 * tr.P, lw=1.0, label=f"K_p {kp:g}" + (f" (fell: {tr.fell})" if tr.fell else "")
                )
            ax.set_title(
                f"{'with' if comp else 'without'} gravity compensation, {_ground_label(slope, cross)}"
            )
            ax.set_xlabel("time [s]")
            ax.axvline(T_START, color="0.7", lw=0.8)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        axes[i, 0].set_ylabel("lateral CoP P [mm] (left -)")
    fig.suptitle("Fig. 6 in simulation: K_d 0.0005, K_CoP 75, 5 Hz low-pass on the load cells")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def reproduce(
    figure: tyro.conf.Positional[Literal["fig5", "fig6"]],
    out: str | Path | None = None,
    slopes: Sequence[float] | None = None,
    cross_slopes: Sequence[float] | None = None,
    gains: Literal["paper", "lqr"] = "paper",
    drive: opt.Drive = "voltage",
) -> dict:
    """The ``reproduce`` job: :func:`reproduce_fig5` or :func:`reproduce_fig6`; prints each finding.

    Args:
        figure: which figure
        out: output folder (default: a fresh runs/<figure>/<time>)
        slopes: slopes along the walk [deg] (default fig5: 0 2 -2, fig6: 0)
        cross_slopes: slopes across it [deg] (default fig5: 0 2 -2, fig6: 0)
        gains: fig5: the paper's gains, or LQR-designed gains with the sway feedforward
        drive: the drive model (model/motor.py): voltage-mode drivers with a current limit (default), or
            current-mode drivers (the paper's wording)

    Returns:
        The figure's result (the JSON written): rows, findings, set-up.

    Raises:
        UsageError: a bad argument (the message names what is allowed).
    """
    kwargs: dict[str, Any] = {"drive": drive}
    if slopes is not None:
        kwargs["slopes"] = slopes
    if cross_slopes is not None:
        kwargs["cross_slopes"] = cross_slopes
    if figure == "fig5":
        res = reproduce_fig5(out, gains=gains, **kwargs)
    elif figure == "fig6":
        if gains != "paper":
            raise UsageError("fig6 reproduces the paper's K_p sweep; --gains lqr applies to fig5 only")
        res = reproduce_fig6(out, **kwargs)
    else:
        raise UsageError(f"figure must be 'fig5' or 'fig6', got {figure!r}")
    for f in res["findings"]:
        print(f"[{'shown' if f['shown'] else 'not shown'}] {f['finding']}: {f['measure']}")
    return res
