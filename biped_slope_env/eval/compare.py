"""Re-run the episodes of a committed benchmark and compare the records, field by field.

A record is identical when every field has the same value (floats bit for bit, lists entry by entry;
None and NaN match themselves). Otherwise the comparison names the fields that moved and by how much,
and whether the episode's outcome (``success``, ``fell``, ``end_reason``) changed: the check a user
runs to see whether a fresh clone on their CPU, with the pinned releases, reproduces the committed
results.

The episodes are the benchmark's grid (``episodes``) and its hard cells (``hard.episodes``), re-made
from the JSON alone: the policy's spec (``meta.policies``), the cell, the seed and the sizes in its
``meta``. ``per_policy=k`` takes the first k of each policy in each section, spread over the cells.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.envelope import tasks_at
from biped_slope_env.eval.hard import CELLS
from biped_slope_env.eval.runner import Task, run_tasks

OUTCOME = ("success", "fell", "end_reason")
SECTIONS = ("grid", "hard")


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return type(a) is type(b) and a == b


def _deviation(a: Any, b: Any) -> float | None:
    """The largest |a - b| over the numbers of two equal-shaped values; None if they are not numbers."""
    if isinstance(a, int | float) and isinstance(b, int | float) and not isinstance(a, bool):
        return abs(float(a) - float(b)) if math.isfinite(a) and math.isfinite(b) else math.inf
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        devs = [_deviation(x, y) for x, y in zip(a, b, strict=True)]
        return None if None in devs else max(devs, default=0.0)
    return None


def _spread(records: Sequence[dict[str, Any]], k: int) -> list[int]:
    """Indices of k records spread evenly over ``records`` (all of them when k >= len)."""
    n = len(records)
    if k >= n:
        return list(range(n))
    return sorted({round(i * (n - 1) / max(1, k - 1)) for i in range(k)})


def episodes_of(
    reference: dict[str, Any], sections: Sequence[str] = SECTIONS
) -> list[tuple[str, tuple, dict]]:
    """[(section, run_tasks task, reference record)] of every episode of ``reference`` (benchmark.json)."""
    bad = [s for s in sections if s not in SECTIONS]
    if bad or not sections:
        raise UsageError(f"sections must name some of {list(SECTIONS)}, got {list(sections)}")
    meta = reference["meta"]
    specs = meta["policies"]
    out: list[tuple[str, Task, dict]] = []
    if "grid" in sections:
        for r in reference["episodes"]:
            out.append(("grid", Task(specs[r["policy"]], r["slope_deg"], r["cross_slope_deg"], r["seed"]), r))
    hard = reference.get("hard")
    if "hard" in sections and hard is not None:
        cells = {c.name: c for c in CELLS}
        hm = hard["meta"]
        tasks = {}
        for c in hm["cells"]:
            for label, spec in specs.items():
                for t in tasks_at(
                    spec, cells[c["name"]].axis, c["value"], hm["episodes_per_cell"], hm["seed"]
                ):
                    tasks[(c["name"], label, t.seed)] = t
        for r in hard["episodes"]:
            out.append(("hard", tasks[(r["cell"], r["policy"], r["seed"])], r))
    return out


def select(episodes: list[tuple[str, tuple, dict]], per_policy: int | None) -> list[tuple[str, tuple, dict]]:
    """The first ``per_policy`` episodes (spread over the cells) of each policy in each section."""
    if per_policy is None:
        return episodes
    groups: dict[tuple[str, str], list[tuple[str, tuple, dict]]] = {}
    for e in episodes:
        groups.setdefault((e[0], e[2]["policy"]), []).append(e)
    return [g[i] for g in groups.values() for i in _spread(g, per_policy)]


def compare_records(reference: dict[str, Any], fresh: dict[str, Any]) -> dict[str, Any]:
    """One record against its re-run: identical, the fields that moved (largest |deviation|), outcome."""
    moved = {}
    for k in reference.keys() | fresh.keys():
        a, b = reference.get(k), fresh.get(k)
        if not _same(a, b):
            moved[k] = _deviation(a, b)
    return {
        "identical": not moved,
        "moved": moved,
        "outcome_changed": any(not _same(reference.get(k), fresh.get(k)) for k in OUTCOME),
    }


def run_comparison(
    reference: dict[str, Any],
    sections: Sequence[str] = SECTIONS,
    per_policy: int | None = None,
    workers: int = 1,
    backend: str = "auto",
    address: str | None = None,
) -> dict[str, Any]:
    """Re-run the chosen episodes of ``reference`` and compare each with its record.

    Returns ``{"episodes": [...], "summary": [...], "identical", "compared", "outcomes_changed"}``: per
    episode its section, policy, cell, seed and :func:`compare_records`; per section and policy the
    identical count, the largest deviation of each field that moved, and the episodes whose outcome
    changed."""
    chosen = select(episodes_of(reference, sections), per_policy)
    if not chosen:
        raise UsageError("the reference has no episodes in the chosen sections")
    fresh: list[dict[str, Any]] = [{}] * len(chosen)
    for section in SECTIONS:
        idx = [i for i, e in enumerate(chosen) if e[0] == section]
        if not idx:
            continue
        meta = reference["meta"] if section == "grid" else reference["hard"]["meta"]
        seconds = meta["grid"]["seconds"] if section == "grid" else meta["seconds"]
        records = run_tasks(
            [chosen[i][1] for i in idx],
            seconds,
            meta["success_distance_m"],
            workers=workers,
            desc=f"compare {section}",
            backend=backend,
            address=address,
        )
        for i, r in zip(idx, records, strict=True):
            ref = chosen[i][2]
            # the labels the benchmark gives its records
            fresh[i] = {**r, "policy": ref["policy"], **({"cell": ref["cell"]} if "cell" in ref else {})}
    rows, summary = [], {}
    for (section, _, ref), new in zip(chosen, fresh, strict=True):
        c = compare_records(ref, new)
        row = {
            "section": section,
            "policy": ref["policy"],
            "cell": ref.get("cell", f"{ref['slope_deg']:g}/{ref['cross_slope_deg']:g}"),
            "seed": ref["seed"],
            **c,
            "reference": {k: ref.get(k) for k in OUTCOME + ("distance_m",)},
            "fresh": {k: new.get(k) for k in OUTCOME + ("distance_m",)},
        }
        rows.append(row)
        s = summary.setdefault(
            (section, ref["policy"]),
            {"section": section, "policy": ref["policy"], "compared": 0, "identical": 0, "max_deviation": {}},
        )
        s["compared"] += 1
        s["identical"] += c["identical"]
        for k, d in c["moved"].items():
            prev = s["max_deviation"].get(k, 0.0)
            s["max_deviation"][k] = None if d is None or prev is None else max(prev, d)
        s.setdefault("outcomes_changed", 0)
        s["outcomes_changed"] += c["outcome_changed"]
    return {
        "episodes": rows,
        "summary": list(summary.values()),
        "compared": len(rows),
        "identical": sum(r["identical"] for r in rows),
        "outcomes_changed": [r for r in rows if r["outcome_changed"]],
    }


def markdown(result: dict[str, Any]) -> str:
    """The comparison as a table per section and policy, then every episode whose outcome changed."""
    lines = [
        f"{result['identical']} of {result['compared']} records bit-identical; "
        f"{len(result['outcomes_changed'])} outcomes changed.\n",
        "| section | policy | compared | identical | outcomes changed | largest deviation per field |",
        "|---|---|---|---|---|---|",
    ]
    for s in result["summary"]:
        dev = ", ".join(
            f"{k} {'n/a' if d is None else f'{d:.3g}'}" for k, d in sorted(s["max_deviation"].items())
        )
        lines.append(
            f"| {s['section']} | {s['policy']} | {s['compared']} | {s['identical']} | "
            f"{s['outcomes_changed']} | {dev or '-'} |"
        )
    if result["outcomes_changed"]:
        lines += ["", "Outcomes changed:", ""]
        for r in result["outcomes_changed"]:
            where = f"{r['section']} {r['policy']} {r['cell']} seed {r['seed']}"
            lines.append(f"- {where}: {r['reference']} -> {r['fresh']}")
    return "\n".join(lines) + "\n"
