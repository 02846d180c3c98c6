"""What the evaluation sections (push recovery, robustness, hard cells, envelope) share: their options over
a size (:func:`options_over`), the records grouped per row and policy (:func:`groups`), the success
counts of a summary row (:func:`success_counts`), the markdown tables with one column per policy
(:func:`policy_columns`, :func:`table_head`, :func:`success_cell`), and where their episodes run
(:class:`Execution`, a job parameter whose fields are flat flags: :data:`Runs`). The job that runs one
section on its own is :mod:`biped_slope_env.eval.section_job`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Annotated, Any

import tyro

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.stats import wilson_ci


# --- the sections -------------------------------------------------------------------------------------
def options_over(
    what: str, size: Any, defaults: Mapping[str, Any], options: Mapping[str, Any] | None
) -> dict[str, Any]:
    """``options`` over the fields of the size ``size`` and ``defaults`` (in that key order); UsageError
    ("unknown ``what`` options") for a key that is neither."""
    o = {**asdict(size), **defaults, **(options or {})}
    unknown = sorted(set(o) - {*asdict(size), *defaults})
    if unknown:
        raise UsageError(f"unknown {what} options {unknown}")
    return o


def groups(
    records: Sequence[dict[str, Any]], key: str, rows: Sequence[Any], policies: Sequence[str]
) -> Iterator[tuple[Any, str, list[dict[str, Any]]]]:
    """(row, policy, its records) for every row (``record[key]``) and policy with records, rows outer."""
    for row in rows:
        for p in policies:
            rs = [r for r in records if r[key] == row and r["policy"] == p]
            if rs:
                yield row, p, rs


def success_counts(
    records: Sequence[dict[str, Any]],
    count: str = "episodes",
    interval: Callable[[int, int], tuple[float, float]] = wilson_ci,
) -> dict[str, Any]:
    """``{count: n, "successes", "success_rate", "success_ci", "falls"}`` of ``records`` (``interval``:
    the 95 % interval of k successes out of n)."""
    n, k = len(records), sum(r["success"] for r in records)
    return {
        count: n,
        "successes": k,
        "success_rate": k / n,
        "success_ci": list(interval(k, n)),
        "falls": sum(r["fell"] for r in records),
    }


def policy_columns(summary: Sequence[dict[str, Any]], key: str) -> tuple[list[str], dict[tuple, dict]]:
    """The policies of a summary (in their order) and its rows by ``(row[key], policy)``."""
    policies = list(dict.fromkeys(r["policy"] for r in summary))
    return policies, {(r[key], r["policy"]): r for r in summary}


def table_head(columns: Sequence[str], policies: Sequence[str]) -> list[str]:
    """A markdown table's header and rule: ``columns``, then one column per policy."""
    return [
        "| " + " | ".join(columns) + " | " + " | ".join(f"`{p}`" for p in policies) + " |",
        "|" + "---|" * len(columns) + "---|" * len(policies),
    ]


def success_cell(r: dict[str, Any] | None, count: str = "episodes") -> str:
    """A summary row as a table cell: success [%] [Wilson 95 %] (successes/episodes, falls); "-" for none."""
    if r is None:
        return "-"
    lo, hi = r["success_ci"]
    return (
        f"{100 * r['success_rate']:.0f} [{100 * lo:.0f}, {100 * hi:.0f}] "
        f"({r['successes']}/{r[count]}, {r['falls']} falls)"
    )


# --- where the episodes run ----------------------------------------------------------------------
@dataclass(frozen=True)
class Execution:
    """Where a job's episodes run.

    Args:
        workers: parallel workers (default 2; episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
    """

    workers: int = 2
    backend: opt.Backend = "auto"
    address: str | None = None

    def check(self) -> str:
        """The backend that will run (UsageError for a bad combination)."""
        return check_backend(self.backend, self.workers, self.address)

    def kwargs(self) -> dict[str, Any]:
        """``workers``, ``backend``, ``address`` as keywords (of ``run_tasks``, ``parallel_map``)."""
        return {"workers": self.workers, "backend": self.backend, "address": self.address}


# A job parameter whose fields are its flags, without a prefix (--workers ...), and its defaults.
Runs = Annotated[Execution, tyro.conf.arg(name="")]
LOCAL = Execution()
ONE_WORKER = Execution(workers=1)  # the sections' default
