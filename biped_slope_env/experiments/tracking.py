"""Command tracking of a model trained at a commanded speed (``BipedSlopeGait-v0`` with a
``command_speed_range``): at each command, on each slope, the mean speed against the command.

The commands are multiples of the analytic gait's speed on flat ground, measured in the same run
(``cop``, the same seconds and seeds): 1x, 2x by default, and the model's top command (the top of its
training range, what ``evaluate`` runs it at). An episode's speed is its distance along the slope over
its duration (the 0.5-s standing start included); a cell tracks when its mean speed lies within
``tolerance`` (15 %) of the command and no episode fell.

    biped-slope tracking --policy models/fast --out docs/results/tracking
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_angles, check_model_path, check_run_args
from biped_slope_env.eval.outputs import output_folder, write_report
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.policies.registry import make_policy
from biped_slope_env.provenance import command_line, versions

DEFAULT_SLOPES = (-10.0, -5.0, 0.0, 5.0, 10.0)
DEFAULT_MULTIPLES = (1.0, 2.0)
TOLERANCE = 0.15


def tracking(
    policy: str,
    slopes: Sequence[float] = DEFAULT_SLOPES,
    multiples: Sequence[float] = DEFAULT_MULTIPLES,
    episodes: int = 3,
    seconds: float = 30.0,
    seed: int = 0,
    workers: int = 2,
    tolerance: float = TOLERANCE,
    out: str | Path | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The report (module docstring); returns it and writes ``tracking.json`` and ``tracking.md``.

    Args:
        policy: folder of a model trained with a command_speed_range
        slopes: slopes along the walk [deg]
        multiples: commands as multiples of cop's speed
        episodes: episodes per command and slope
        seconds: length of each episode [s]
        seed: first seed
        workers: local worker processes
        tolerance: largest relative error of the tracked speed that counts as tracking
        out: folder (default: a fresh runs/tracking/<time>)
        argv: the command line, for the record (default: this process's)
    """
    check_model_path(policy)
    slopes = check_angles("slopes", slopes)
    check_run_args(episodes, seconds, seed, workers)
    if not multiples or any(not (isinstance(m, int | float) and 0 < m <= 10) for m in multiples):
        raise UsageError(f"multiples must be numbers in (0, 10], got {list(multiples)!r}")
    if not (isinstance(tolerance, int | float) and 0 < tolerance < 1):
        raise UsageError(f"tolerance must lie in (0, 1), got {tolerance!r}")
    trained = make_policy(policy).env_kwargs.get("command_speed_range")  # loaded by the check
    if trained is None:
        raise UsageError(f"{policy!r} was not trained at a commanded speed (no command_speed_range)")
    folder = output_folder(out, "tracking")
    flat = [Task("cop", 0.0, 0.0, seed + i) for i in range(episodes)]
    cop = run_tasks(flat, seconds, 0.0, workers=workers, desc="cop, 0°")
    base = float(np.mean([r["mean_speed_mps"] for r in cop]))
    commands = [("top", float(trained[1]))] + [(f"{m:g}x", m * base) for m in multiples]
    commands = sorted(commands, key=lambda c: c[1])
    tasks = [
        Task(policy, s, 0.0, seed + i, {"command_speed_mps": v})
        for _, v in commands
        for s in slopes
        for i in range(episodes)
    ]
    records = run_tasks(tasks, seconds, 0.0, workers=workers, desc=f"tracking {policy}")
    cells = []
    k = 0
    for name, v in commands:
        for s in slopes:
            recs = records[k : k + episodes]
            k += episodes
            speed = float(np.mean([r["mean_speed_mps"] for r in recs]))
            falls = sum(r["fell"] for r in recs)
            cells.append(
                {
                    "command": name,
                    "command_mps": v,
                    "slope_deg": s,
                    "mean_speed_mps": speed,
                    "ratio": speed / v,
                    "falls": falls,
                    "tracks": abs(speed / v - 1.0) <= tolerance and falls == 0,
                }
            )
    res = {
        "meta": {
            "policy": policy,
            "trained_command_range_mps": list(trained),
            "cop_flat_speed_mps": base,
            "episodes_per_cell": episodes,
            "seconds": seconds,
            "seed": seed,
            "tolerance": tolerance,
            "command": command_line(argv),
            "versions": versions(),
        },
        "cells": cells,
        "episodes": records,
    }
    write_report(folder, "tracking", res, markdown(res))
    return res


def markdown(res: dict[str, Any]) -> str:
    m = res["meta"]
    slopes = sorted({c["slope_deg"] for c in res["cells"]})
    lines = [
        f"# Command tracking of `{m['policy']}`",
        "",
        f"Command: `{m['command']}`",
        "",
        f"{m['episodes_per_cell']} episodes of {m['seconds']:g} s per cell (seeds {m['seed']}..). "
        "The analytic "
        f"gait (`cop`) walks {100 * m['cop_flat_speed_mps']:.2f} cm/s on flat ground here; the commands are "
        f"multiples of it and the model's top command. Each cell: mean speed [cm/s] / speed over command "
        f"(falls); **bold** where within {100 * m['tolerance']:.0f} % and no fall.",
        "",
        "| command | " + " | ".join(f"{s:+g}°" for s in slopes) + " | cells tracked |",
        "|---|" + "---|" * (len(slopes) + 1),
    ]
    for name in dict.fromkeys(c["command"] for c in res["cells"]):
        row = [c for c in res["cells"] if c["command"] == name]
        v = row[0]["command_mps"]
        parts = []
        for c in row:
            txt = f"{100 * c['mean_speed_mps']:.2f} / {c['ratio']:.2f}" + (
                f" ({c['falls']})" if c["falls"] else ""
            )
            parts.append(f"**{txt}**" if c["tracks"] else txt)
        tracked = sum(c["tracks"] for c in row)
        lines.append(f"| {name} ({100 * v:.2f} cm/s) | " + " | ".join(parts) + f" | {tracked}/{len(row)} |")
    return "\n".join(lines) + "\n"
