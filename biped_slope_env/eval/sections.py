"""What the evaluation sections (push recovery, robustness, hard cells, envelope) and their jobs share.

For the sections (:mod:`~biped_slope_env.eval.push`, :mod:`~biped_slope_env.eval.robustness`,
:mod:`~biped_slope_env.eval.hard`, :mod:`~biped_slope_env.eval.envelope`): their options over a size
(:func:`options_over`), the records grouped per row and policy (:func:`groups`), the success counts of a
summary row (:func:`success_counts`) and the markdown tables with one column per policy
(:func:`policy_columns`, :func:`table_head`, :func:`success_cell`).

For the jobs that run one section on its own (``biped-slope push-recovery``, ``robustness``, ``hard``):
the policy selection (:class:`PolicyChoice`) and where the episodes run (:class:`Execution`), both
parameters whose fields are the jobs' flat flags (``--policies``, ``--workers`` ...; :data:`Policies`,
:data:`Runs`), and the job's body (:meth:`SectionJob.run_job`): resolve the policies, run the
section, write ``<job>.json`` and ``<job>.md``.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Any

import tyro

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.report import command_line, versions
from biped_slope_env.eval.stats import wilson_ci
from biped_slope_env.training.policies import DEFAULT_POLICIES, available_policies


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


# --- the jobs -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PolicyChoice:
    """The policies a job runs.

    Args:
        policies: comma-separated: cop, cop_fast, residual, residual_rand, scratch, fast, hold, zero, or
            model folders (a model that is not there is left out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
    """

    policies: str = DEFAULT_POLICIES
    residual: str = "models/residual"
    scratch: str = "models/scratch"

    def available(self, job: str) -> tuple[list[tuple[str, str]], dict[str, str]]:
        """([(label, spec)] of the policies there are, {label: why left out}); says on stderr which are
        left out, and why."""
        return available_policies(job, self.policies, self.residual, self.scratch)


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


# Parameters of a job whose fields are its flags, without a prefix (--policies, --workers ...), and
# their defaults.
Policies = Annotated[PolicyChoice, tyro.conf.arg(name="")]
Runs = Annotated[Execution, tyro.conf.arg(name="")]
DEFAULT_CHOICE = PolicyChoice()
LOCAL = Execution()
ONE_WORKER = Execution(workers=1)  # the sections' default


def left_out_lines(skipped: Mapping[str, str]) -> str:
    """Markdown lines naming the policies left out, and why."""
    return "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())


JOB_ARGS = ("select", "where", "full", "out", "argv")  # a section job's arguments that are not options


@dataclass(frozen=True)
class SectionJob:
    """A job that runs one section and writes ``<job>.json`` and ``<job>.md`` (:meth:`run_job`).

    Args:
        job: its command (``push-recovery``; the files and the run folder are named with ``_``)
        title: the markdown's heading (`` (quick)`` added without ``full``)
        quick_size: the section's default size (a dataclass: its fields are the options)
        full_size: the size with ``full``
        run: the section, ``run(use, options, where)`` -> its JSON section
        markdown: the section's text, ``markdown(section)`` (printed, and the markdown's body)
        meta_from_run: which of ``"backend"`` (the one that ran) and ``"workers"`` ``meta`` records
        layout: the JSON, ``layout(section, meta)`` (default: ``{"meta": meta, <job>: section}``)
        figure: (file, caption, ``plot(section, path)``): a figure written beside them and shown at
            the markdown's top
    """

    job: str
    title: str
    quick_size: Any
    full_size: Any
    run: Callable[[Sequence[tuple[str, str]], dict[str, Any], Execution], dict[str, Any]]
    markdown: Callable[[dict[str, Any]], str]
    meta_from_run: tuple[str, ...] = ("backend",)
    layout: Callable[[dict[str, Any], dict[str, Any]], dict[str, Any]] | None = None
    figure: tuple[str, str, Callable[[dict[str, Any], Path], None]] | None = None

    def run_job(self, args: Mapping[str, Any]) -> dict[str, Any]:
        """Resolve the policies, run the section, write the files; returns the JSON written.

        ``args``: the job's arguments by name (its ``locals()`` on entry): :data:`JOB_ARGS` (``select``: a
        :class:`PolicyChoice`, ``where``: an :class:`Execution`, ``full``, ``out``: the folder or None,
        ``argv``) and the section's options, which take the size's value where None. ``meta`` records the
        command, ``full``, the policies run and left out, :attr:`meta_from_run` and the versions. Prints
        the section's text and the files written.

        Raises:
            UsageError: a bad option (the message names what is allowed).
        """
        select, where, full, out, argv = (args[k] for k in JOB_ARGS)
        given = {k: v for k, v in args.items() if k not in JOB_ARGS}
        kind = where.check()
        size = self.full_size if full else self.quick_size
        options = {**asdict(size), **{k: v for k, v in given.items() if v is not None}}
        use, skipped = select.available(self.job)
        section = self.run(use, options, where)
        command = command_line(argv)
        from_run = {"backend": kind, "workers": where.workers}
        meta = {
            "command": command,
            "full": full,
            "policies": dict(use),
            "skipped": skipped,
            **{k: from_run[k] for k in self.meta_from_run},
            "versions": versions(),
        }
        name = self.job.replace("-", "_")
        result = {"meta": meta, name: section} if self.layout is None else self.layout(section, meta)
        folder = output_folder(out, name)
        paths = [folder / f"{name}.json", folder / f"{name}.md"]
        paths[0].write_text(json.dumps(result, indent=1) + "\n")
        head = f"# {self.title}{'' if full else ' (quick)'}\n\nCommand: `{command}`\n\n"
        head += f"{left_out_lines(skipped)}\n"
        if self.figure is not None:
            file, caption, plot = self.figure
            paths.append(folder / file)
            plot(section, paths[-1])
            head += f"![{caption}]({file})\n\n"
        text = self.markdown(section)
        paths[1].write_text(head + text)
        print(text)
        print("wrote " + ", ".join(map(str, paths)))
        return result
