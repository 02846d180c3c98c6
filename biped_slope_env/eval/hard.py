"""The hard cells: points just beyond the analytic gait's envelope, where policies can differ.

Each cell (:data:`CELLS`) is one point of an envelope axis (:mod:`biped_slope_env.eval.envelope`,
whose ``episode_setup`` builds its episodes), chosen just past the 50 % success point that
``biped-slope envelope`` measured for ``CoPWalkingPolicy`` (``docs/results/envelope.md``): there the
analytic gait succeeds in fewer than half of the episodes, and a policy that adds something can show
it. Every policy runs the same seeds in every cell. Success, as everywhere: no fall and a mean speed
>= 1 cm/s.

==========  ========  =======
size        episodes  seconds
==========  ========  =======
``QUICK``   20        20
``FULL``    30        60
==========  ========  =======

:func:`run_section` returns ``meta`` (cells, sizes), ``episodes`` (every record, with its ``cell``) and
``summary``, a list of ``{"cell", "policy", "episodes", "successes", "falls", "speed_mps"}``
(``speed_mps`` the mean speed of the successful episodes, null where none succeeded; also the success
rate and its Wilson 95 % interval). The jobs ``biped-slope hard`` (:mod:`biped_slope_env.experiments.hard`)
and ``biped-slope benchmark`` run it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import sections
from biped_slope_env.eval.checks import check_command_speed, check_run_args
from biped_slope_env.eval.envelope import AXES, tasks_at
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.stats import wilson_ci
from biped_slope_env.policies.registry import trained_env


@dataclass(frozen=True)
class Cell:
    """One hard cell: ``value`` on the envelope axis ``axis``; ``p50`` the gait's measured 50 % point."""

    name: str
    axis: str
    value: float
    p50: float

    def label(self) -> str:
        a = AXES[self.axis]
        return f"{self.axis} {self.value:g} {a.unit}"


# The first points past the 50 % success points in docs/results/envelope.md (its seeds 0..9 and 20 s
# episodes: with the default seeds the quick run repeats the envelope's episodes there, where the gait
# succeeded in fewer than half).
CELLS = (
    Cell("uphill", "uphill", 23.75, 23.6),
    Cell("crest", "kink_up_down", 50.625, 49.1),
    Cell("friction_uphill", "friction_uphill", 0.2359375, 0.249),
    Cell("cross_slope", "cross_slope", 17.5, 17.4),
    Cell("push_lateral", "push_lateral", 1.7, 1.63),
    Cell("push_fore_aft", "push_fore_aft", 1.55, 1.4),
    Cell("latency", "action_latency", 3.0, 2.38),
    Cell("mass", "mass_scale", 1.75, 1.72),
)


@dataclass(frozen=True)
class Size:
    """Episodes (seeds) per cell and their length [s]."""

    episodes: int
    seconds: float


QUICK = Size(episodes=20, seconds=20.0)
FULL = Size(episodes=30, seconds=60.0)


def run_section(
    use: Sequence[tuple[str, str]],
    options: dict[str, Any] | None = None,
    where: sections.Execution = sections.ONE_WORKER,
) -> dict[str, Any]:
    """Run every cell for ``use`` = [(label, spec)]; the JSON section (meta, episodes, summary).

    ``options``: ``episodes``, ``seconds``, ``seed``, ``cells`` (names, default all) over :data:`QUICK`,
    and ``command_speed`` [m/s]: the command of the models trained at a commanded speed (default: the
    top of each one's training range); the other policies have none and run as without it.
    """
    o = sections.options_over("hard", QUICK, {"seed": 0, "cells": None, "command_speed": None}, options)
    check_run_args(o["episodes"], o["seconds"], o["seed"], where.workers)
    if o["episodes"] < 10:
        raise UsageError(f"episodes must be >= 10 per cell, got {o['episodes']}")
    names = [c.name for c in CELLS] if o["cells"] is None else list(o["cells"])
    cells = {c.name: c for c in CELLS}
    bad = [n for n in names if n not in cells]
    if bad or not names:
        raise UsageError(f"cells must name some of {list(cells)}, got {names}")
    seconds = float(o["seconds"])
    command = None if o["command_speed"] is None else check_command_speed(o["command_speed"])
    commanded = {spec for _, spec in use if command is not None and commanded_model(spec)}
    tasks, keys = [], []
    for n in names:
        c = cells[n]
        for label, spec in use:
            t = tasks_at(spec, c.axis, c.value, o["episodes"], o["seed"])
            if spec in commanded:
                t = [
                    Task(*task[:4], {**(task.env_kwargs or {}), "command_speed_mps": command}, task.options)
                    for task in t
                ]
            tasks += t
            keys += [(n, label)] * len(t)
    records = run_tasks(
        tasks,
        seconds,
        default_success_distance(seconds),
        desc="hard",
        **where.kwargs(),
    )
    for (cell, label), r in zip(keys, records, strict=True):
        r["policy"], r["cell"] = label, cell
    # Recorded only where given (None: each commanded model at the top of its range, as before).
    labels = sorted(label for label, spec in use if spec in commanded)
    given = {} if command is None else {"command_speed_mps": command, "commanded": labels}
    return {
        "meta": {
            **given,
            "episodes_per_cell": o["episodes"],
            "seconds": seconds,
            "seed": o["seed"],
            "success_distance_m": default_success_distance(seconds),
            "cells": [
                {**cells[n].__dict__, "label": cells[n].label(), "meaning": AXES[cells[n].axis].meaning}
                for n in names
            ],
        },
        "episodes": records,
        "summary": summarize(records, [label for label, _ in use], names),
    }


def commanded_model(spec: str) -> bool:
    """Whether ``spec`` is a saved model trained at a commanded speed (its env kwargs have a
    ``command_speed_range``)."""
    trained = trained_env(spec)
    return trained is not None and trained[1].get("command_speed_range") is not None


def summarize(
    records: Sequence[dict[str, Any]], policies: Sequence[str], cells: Sequence[str]
) -> list[dict[str, Any]]:
    """One row per (cell, policy): episodes, successes, falls, mean speed of the successes."""
    out = []
    for cell, p, rs in sections.groups(records, "cell", cells, policies):
        k = sum(r["success"] for r in rs)
        speeds = [r["mean_speed_mps"] for r in rs if r["success"]]
        out.append(
            {
                "cell": cell,
                "policy": p,
                "episodes": len(rs),
                "successes": k,
                "falls": sum(r["fell"] for r in rs),
                "speed_mps": float(np.mean(speeds)) if speeds else None,
                "success_rate": k / len(rs),
                "success_ci": list(wilson_ci(k, len(rs))),
            }
        )
    return out


def speed_cell(r: dict[str, Any] | None) -> str:
    """A summary row as a table cell: :func:`~biped_slope_env.eval.sections.success_cell`, mean speed."""
    if r is None:
        return "-"
    v = "-" if r["speed_mps"] is None else f"{r['speed_mps'] * 100:.2f} cm/s"
    return f"{sections.success_cell(r)}, {v}"


def markdown(section: dict[str, Any]) -> str:
    """Success per cell (rows) and policy (columns): rate [Wilson 95 %] (k/n, falls), speed."""
    m = section["meta"]
    policies, by = sections.policy_columns(section["summary"], "cell")
    lines = [
        f"Cells just past the analytic gait's 50 % success points (`docs/results/envelope.md`); "
        f"{m['episodes_per_cell']} episodes of {m['seconds']:g} s per cell and policy (seeds "
        f"{m['seed']}..{m['seed'] + m['episodes_per_cell'] - 1}, the same for every policy); success = no "
        f"fall and >= {m['success_distance_m']:g} m. Success [%] [Wilson 95 %] (successes/episodes, "
        "falls); speed: mean over the successful episodes [cm/s]."
        + (
            f" Commanded {m['command_speed_mps']:g} m/s: {', '.join(m['commanded'])}.\n"
            if "commanded" in m
            else "\n"
        ),
        *sections.table_head(["cell", "gait's 50 % point"], policies),
    ]
    for c in m["cells"]:
        row = [speed_cell(by.get((c["name"], p))) for p in policies]
        unit = AXES[c["axis"]].unit
        lines.append(f"| {c['label']} | {c['p50']:g} {unit} | " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"
