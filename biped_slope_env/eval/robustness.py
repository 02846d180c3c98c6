"""The robustness table: success of each policy with each randomisation term alone, and all together.

Rows (:func:`rows`): ``none`` (the nominal env, for reference), each term of
:data:`biped_slope_env.sim.randomization.DEFAULT_RANGES` alone at its default range (what
``Randomization.single(term)`` builds), and ``default`` (every term on at once). Every row runs every
policy on the same episodes: slopes along the walk (cross slope 0) x seeds ``seed .. seed+seeds-1``;
the seed draws the initial state and the randomisation, so every policy meets the same draws. The
episode runner, the success criterion (no fall, the full episode, at least 1 cm/s on average along the
slope) and the records are those of ``biped-slope evaluate``; each record carries what was drawn
(``randomization``) and the env's flag ``friction_insufficient``.

==========  =========================  =====  ========
size        slopes [deg]               seeds  seconds
==========  =========================  =====  ========
``QUICK``   -5, 0, 5                   2      12
``FULL``    -5, -2.5, 0, 2.5, 5        8      20
==========  =========================  =====  ========

The episodes are long enough for the random push of the ``push_impulse`` and ``default`` rows
(``push_time`` in 2..10 s) to happen and be recovered from (at least 2 s after it). Success rates come
with Wilson 95 % intervals. The jobs ``biped-slope robustness``
(:mod:`biped_slope_env.experiments.robustness`) and ``biped-slope benchmark`` run it.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.checks import check_angles, check_run_args
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.report import jsonable
from biped_slope_env.eval.runner import Task, run_tasks
from biped_slope_env.eval.sections import (
    ONE_WORKER,
    Execution,
    groups,
    options_over,
    policy_columns,
    success_cell,
    success_counts,
    table_head,
)
from biped_slope_env.eval.stats import wilson_interval
from biped_slope_env.sim.randomization import DEFAULT_RANGES, Randomization


@dataclass(frozen=True)
class Size:
    """The table's size: slopes [deg], seeds per slope and row, episode length [s]."""

    slopes: tuple[float, ...]
    seeds: int
    seconds: float


QUICK = Size(slopes=(-5.0, 0.0, 5.0), seeds=2, seconds=12.0)
FULL = Size(slopes=(-5.0, -2.5, 0.0, 2.5, 5.0), seeds=8, seconds=20.0)
NOMINAL, ALL = "none", "default"


def rows(terms: Sequence[str] | None = None) -> list[str]:
    """Row labels: "none", the terms (all of DEFAULT_RANGES by default, in its order), "default"."""
    if terms is None:
        terms = list(DEFAULT_RANGES)
    bad = [t for t in terms if t not in DEFAULT_RANGES and t not in (NOMINAL, ALL)]
    if bad:
        raise UsageError(f"unknown randomization terms {bad}; allowed: {[NOMINAL, *DEFAULT_RANGES, ALL]}")
    body = [t for t in terms if t in DEFAULT_RANGES]
    return [NOMINAL, *dict.fromkeys(body), ALL]


def env_kwargs_of(row: str) -> dict[str, Any] | None:
    """The env kwargs of a row: None (nominal), {"randomization": {term: default range}}, or "default"."""
    if row == NOMINAL:
        return None
    if row == ALL:
        return {"randomization": "default"}
    single = Randomization.single(row)  # validates the term; the dict below is the same setting
    value = jsonable(getattr(single, row))
    return {"randomization": {row: value}}


def run_table(
    use: Sequence[tuple[str, str]],
    options: dict[str, Any] | None = None,
    where: Execution = ONE_WORKER,
) -> dict[str, Any]:
    """Run the table for ``use`` = [(label, spec)]; returns the JSON section (meta, summary, episodes).

    ``options``: ``slopes``, ``seeds``, ``seconds``, ``seed``, ``terms``, ``success_distance`` (defaults
    :data:`QUICK`, seed 0, every term, 1 cm/s x seconds).
    """
    o = options_over("robustness", QUICK, {"seed": 0, "terms": None, "success_distance": None}, options)
    o["slopes"] = check_angles("robustness slopes", o["slopes"])
    check_run_args(o["seeds"], o["seconds"], o["seed"], where.workers, episodes_name="robustness seeds")
    o["seconds"] = float(o["seconds"])
    if o["success_distance"] is None:
        o["success_distance"] = default_success_distance(o["seconds"])
    labels = rows(o["terms"])
    tasks, keys = [], []
    for row in labels:
        kw = env_kwargs_of(row)
        for label, spec in use:
            for s in o["slopes"]:
                for i in range(o["seeds"]):
                    tasks.append(Task(spec, s, 0.0, o["seed"] + i, kw))
                    keys.append((label, row))
    records = run_tasks(
        tasks,
        o["seconds"],
        o["success_distance"],
        desc="robustness",
        **where.kwargs(),
    )
    for (label, row), r in zip(keys, records, strict=True):
        r["policy"], r["variant"] = label, row
    policies = [label for label, _ in use]
    return {
        "meta": {
            **{k: v for k, v in o.items() if k != "terms"},
            "rows": labels,
            "ranges": {t: jsonable(DEFAULT_RANGES[t]) for t in labels if t in DEFAULT_RANGES},
            "cross_slope_deg": 0.0,
        },
        "summary": summarize(records, policies, labels),
        "episodes": records,
    }


def summarize(
    records: Sequence[dict[str, Any]], policies: Sequence[str], labels: Sequence[str]
) -> list[dict[str, Any]]:
    """One row per (variant, policy): success with its Wilson 95 % interval, falls, distance."""
    return [
        {
            "variant": row,
            "policy": p,
            **success_counts(rs, "n", wilson_interval),
            "friction_insufficient": sum(bool(r.get("friction_insufficient")) for r in rs),
            "mean_distance_m": float(np.mean([r["distance_m"] for r in rs])),
            "end_reasons": {
                e: sum(r["end_reason"] == e for r in rs) for e in sorted({r["end_reason"] for r in rs})
            },
        }
        for row, p, rs in groups(records, "variant", labels, policies)
    ]


def markdown(section: dict[str, Any]) -> str:
    """The table: one row per variant, one column per policy: success % [Wilson 95 %] (k/n), falls."""
    m = section["meta"]
    policies, by = policy_columns(section["summary"], "variant")
    slopes = ", ".join(f"{s:g}" for s in m["slopes"])
    lines = [
        f"Success [%] with its Wilson 95 % interval (successes/episodes, falls) with each randomisation "
        f"term alone at its default range, and all of them (`default`); `none` is the nominal env. "
        f"Slopes {slopes} deg (cross slope 0) x seeds {m['seed']}..{m['seed'] + m['seeds'] - 1}, "
        f"{m['seconds']:g} s episodes; success = no fall and >= {m['success_distance']:g} m along the "
        "slope. The same seeds, hence the same draws, for every policy.\n",
        *table_head(["randomisation", "range"], policies),
    ]
    for row in m["rows"]:
        rng = m["ranges"].get(row)
        rng_s = "nominal" if row == NOMINAL else "all terms" if row == ALL else f"`{json.dumps(rng)}`"
        cells = [success_cell(by.get((row, p)), "n") for p in policies]
        lines.append(f"| `{row}` | {rng_s} | " + " | ".join(cells) + " |")
    insufficient = sum(r["friction_insufficient"] for r in section["summary"])
    if insufficient:
        lines.append(
            f"\n{insufficient} episodes drew a friction too low for their slope (flagged in the JSON)."
        )
    return "\n".join(lines) + "\n"
