"""``biped-slope drives``: what the drives can do, by the data sheet and in the simulator.

    biped-slope drives [--out DIR] [--seconds 20]

For each drive model (``voltage``, the default, and ``current``; ``biped_slope_env.model.motor``) and
each axis: the stall torque G at 24 V, the back-EMF damping b, the peak torque (the current limit),
the speed up to which full command keeps the peak torque, ``(G - tau_peak) / b``, the no-load speed
``G / b``, and the top speed measured under full command with no load (``sim.drive.no_load_rig``:
the hip structure fixed in the air, no gravity, contacts or joint limits). Then the analytic gait
(``CoPWalkingPolicy``, and the fastest hand-tuned ``GaitConfig``, ``cop_fast``) walking on 0° and ±5°
on each drive: its speed, the peak speed of every axis, and the share of steps with a drive at its
current limit. Writes ``drives.json`` and ``drives.md``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from biped_slope_env.control.gait import GAITS
from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.outputs import output_folder, write_report
from biped_slope_env.eval.runner import NO_TIME_LIMIT, Episode, EpisodeHooks, run_episode
from biped_slope_env.model import constants as C
from biped_slope_env.model import motor
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions
from biped_slope_env.sim import drive as drive_sim

SLOPES = (-5.0, 0.0, 5.0)


def axes_table(mode: str) -> list[dict[str, Any]]:
    """Per actuator: the data sheet's figures of the drive and its measured no-load top speed."""
    d = motor.Drive(mode)
    rows = []
    for i, name in enumerate(C.ACTUATORS):
        rows.append(
            {
                "actuator": name,
                "stall_torque_nm": float(d.stall_torque[i]),
                "back_emf_damping_nms": float(d.back_emf_damping[i]),
                "peak_torque_nm": float(d.torque_limits[i]),
                "peak_torque_up_to_rad_s": float(
                    (d.stall_torque[i] - d.torque_limits[i]) / d.back_emf_damping[i]
                ),
                "no_load_speed_rad_s": float(d.no_load_speed()[i]),
                "measured_no_load_top_speed_rad_s": drive_sim.top_speed(d, i),
            }
        )
    return rows


class DriveLoad(EpisodeHooks):
    """The fastest each actuator turned, and the share of control steps with one at its force limit."""

    def __init__(self, model):
        self.peak = np.zeros(C.N_ACTUATORS)
        self.limit = model.actuator_forcerange[:, 1] * (1.0 - 1e-9)
        self.at_limit = 0

    def on_step(self, ep: Episode, obs, action, reward, terminated, truncated, info) -> None:
        data = ep.env.unwrapped.data
        self.peak = np.maximum(self.peak, np.abs(data.actuator_velocity))
        self.at_limit += bool(np.any(np.abs(data.actuator_force) >= self.limit))

    def on_end(self, ep: Episode, record: dict[str, Any]) -> None:
        self.hottest = float(np.max(ep.info["winding_temp_c"]))


def walk(mode: str, gait: str, slope: float, seconds: float) -> dict[str, Any]:
    """One episode of the analytic gait ``gait`` (a name of ``GAITS``) on ``slope`` with drive ``mode``."""
    env = gym.make("BipedSlope-v0", drive=mode, max_episode_steps=NO_TIME_LIMIT)
    load = DriveLoad(env.unwrapped.model)
    steps = int(round(seconds / env.unwrapped.dt))
    policy = make_policy("cop", env, gait=GAITS[gait])
    rec = run_episode(env, policy, slope, 0.0, 0, steps, 0.0, reset_options={"slope_deg": slope}, hooks=load)
    env.close()
    return {
        "drive": mode,
        "gait": gait,
        "slope_deg": slope,
        "end_reason": rec["end_reason"],
        "speed_mps": rec["distance_m"] / (rec["steps"] * env.unwrapped.dt),
        "peak_speed_rad_s": dict(zip(C.ACTUATORS, load.peak.tolist(), strict=True)),
        "at_current_limit_fraction": load.at_limit / rec["steps"],
        "hottest_winding_c": load.hottest,
    }


def drives(out: str | Path | None = None, seconds: float = 20.0, argv: opt.Argv = None) -> dict:
    """The report (module docstring); returns it and writes ``drives.json`` and ``drives.md`` to ``out``.

    Args:
        out: folder (default: a fresh runs/drives/<time>)
        seconds: length of each walk [s]
        argv: the command line, for the record (default: this process's)
    """
    if not (isinstance(seconds, int | float) and 1.0 <= seconds <= 600.0):
        raise UsageError(f"seconds must lie in [1, 600], got {seconds!r}")
    folder = output_folder(out, "drives")
    res = {
        "meta": {"seconds": seconds, "command": command_line(argv), "versions": versions()},
        "axes": {mode: axes_table(mode) for mode in motor.DRIVE_MODES},
        "walking": [walk(m, g, s, seconds) for m in motor.DRIVE_MODES for g in GAITS for s in SLOPES],
    }
    write_report(folder, "drives", res, markdown(res))
    return res


def markdown(res: dict[str, Any]) -> str:
    lines = [
        "# The drives: torque-speed envelope and top speeds",
        "",
        f"Command: `{res['meta']['command']}`",
        "",
        "Per axis, from the RE25 data sheet at 24 V (`biped_slope_env/model/motor.py`), and the top speed "
        "measured under full command with no load (hip structure fixed in the air, no gravity, contacts or "
        "joint limits; 3 s from rest). The voltage drive keeps its peak torque up to the knee speed and "
        "stops at the no-load speed; the current drive has no back-EMF damping but the same supply limit.",
        "",
    ]
    for mode, rows in res["axes"].items():
        lines += [
            f"**drive = {mode}**",
            "",
            "| axis | G at 24 V [N m] | b [N m s/rad] | peak [N m] | peak torque up to [rad/s] | "
            "no-load speed [rad/s] | measured top speed [rad/s] |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in rows:
            lines.append(
                f"| {r['actuator']} | {r['stall_torque_nm']:.2f} | {r['back_emf_damping_nms']:.3f} | "
                f"{r['peak_torque_nm']:.3f} | {r['peak_torque_up_to_rad_s']:.2f} | "
                f"{r['no_load_speed_rad_s']:.2f} | {r['measured_no_load_top_speed_rad_s']:.2f} |"
            )
        lines.append("")
    lines += [
        f"Walking ({res['meta']['seconds']:g} s, seed 0): the speed, the peak speed of the hip "
        "differential, the sway and the ankles, and the share of control steps with a drive at its current "
        "limit.",
        "",
        "| drive | gait | slope | end | speed [cm/s] | peak hip diff. / sway / ankle pitch / ankle roll "
        "[rad/s] | at current limit | hottest winding [°C] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for w in res["walking"]:
        p = w["peak_speed_rad_s"]
        ap = max(p["ankle_pitch_L"], p["ankle_pitch_R"])
        ar = max(p["ankle_roll_L"], p["ankle_roll_R"])
        lines.append(
            f"| {w['drive']} | {w['gait']} | {w['slope_deg']:+g}° | {w['end_reason']} | "
            f"{100 * w['speed_mps']:.2f} | {p['hip_differential']:.2f} / {p['hip_sway']:.2f} / {ap:.2f} / "
            f"{ar:.2f} | {100 * w['at_current_limit_fraction']:.0f} % | {w['hottest_winding_c']:.1f} |"
        )
    return "\n".join(lines) + "\n"
