"""``biped-slope hard``: cells just beyond the analytic gait's envelope, where policies can differ.

    biped-slope hard [--policies cop,residual,residual_rand,fast] [--full] [--out DIR] [--episodes N]
                     [--seconds S] [--seed K] [--command-speed V] [--workers N] [--backend B]
                     [--address ADDR]

The cells (points just past the analytic gait's 50 % success points, on the envelope's axes) and their
episodes are :mod:`biped_slope_env.eval.hard`; this job resolves the policies, runs every cell and
writes the files.

==========  ========  =======
size        episodes  seconds
==========  ========  =======
default     20        20
``--full``  30        60
==========  ========  =======

Writes ``hard.json`` (``meta``: cells, sizes, command, versions; ``episodes``; ``summary``),
``hard.md`` and ``hard.png`` (success per cell and policy). ``biped-slope benchmark`` runs the same
section (``--no-hard`` leaves it out).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from biped_slope_env.eval import options as opt
from biped_slope_env.eval import section_job, sections
from biped_slope_env.eval.hard import FULL, QUICK, markdown, run_section

DEFAULT_POLICIES = "cop,cop_fast,residual,residual_rand,fast"
CHOICE = section_job.PolicyChoice(policies=DEFAULT_POLICIES)


def plot(section: dict[str, Any], path: str | Path) -> None:
    """Grouped bars: success per cell and policy, Wilson 95 % error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = section["meta"]["cells"]
    policies = list(dict.fromkeys(r["policy"] for r in section["summary"]))
    by = {(r["cell"], r["policy"]): r for r in section["summary"]}
    fig, ax = plt.subplots(figsize=(max(6, 1.8 * len(cells)), 4))
    width = 0.8 / max(1, len(policies))
    for j, p in enumerate(policies):
        xs, ys, lo, hi = [], [], [], []
        for i, c in enumerate(cells):
            r = by.get((c["name"], p))
            if r is None:
                continue
            xs.append(i + (j - (len(policies) - 1) / 2) * width)
            ys.append(100 * r["success_rate"])
            lo.append(max(0.0, ys[-1] - 100 * r["success_ci"][0]))
            hi.append(max(0.0, 100 * r["success_ci"][1] - ys[-1]))
        ax.bar(xs, ys, width, yerr=[lo, hi], capsize=3, label=p)
    ax.axhline(50, color="grey", lw=0.8, ls="--")
    ax.set_xticks(range(len(cells)), [c["label"] for c in cells], rotation=15)
    ax.set_ylabel("success [%] (95 % Wilson interval)")
    ax.set_ylim(0, 105)
    ax.set_title("hard cells: just past the analytic gait's envelope")
    ax.legend(frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def layout(section: dict[str, Any], meta: dict[str, Any]) -> dict[str, Any]:
    """hard.json: the section's ``meta`` with the job's, its ``episodes`` and ``summary``."""
    return {
        "meta": {**section["meta"], **meta},
        "episodes": section["episodes"],
        "summary": section["summary"],
    }


JOB = section_job.SectionJob(
    "hard",
    "Hard cells",
    QUICK,
    FULL,
    run_section,
    markdown,
    meta_from_run=("backend", "workers"),
    layout=layout,
    figure=("hard.png", "success per hard cell", plot),
)


def hard(
    select: section_job.Policies = CHOICE,
    full: bool = False,
    out: str | Path | None = None,
    episodes: int | None = None,
    seconds: float | None = None,
    seed: int | None = None,
    cells: Sequence[str] | None = None,
    command_speed: float | None = None,
    where: sections.Runs = sections.LOCAL,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``hard`` job (:meth:`~biped_slope_env.eval.section_job.SectionJob.run_job`, options left None from
    :data:`~biped_slope_env.eval.hard.QUICK` or ``FULL``; :func:`plot` beside); returns the JSON written:
    ``meta``, ``episodes``, ``summary``.

    Args:
        select: the policies (:class:`~biped_slope_env.eval.section_job.PolicyChoice`; default
            :data:`DEFAULT_POLICIES`)
        full: 30 episodes x 60 s per cell (default 10 x 20 s)
        out: folder for hard.json, .md and .png (default: a fresh runs/hard/<time>)
        episodes: episodes (seeds) per cell, >= 10
        seconds: episode length [s]
        seed: first seed (default 0)
        cells: names of the cells to run (default: every one of ``eval.hard.CELLS``)
        command_speed: the commanded models' speed [m/s] (default: each one's top command); others have none
        where: where the episodes run (:class:`~biped_slope_env.eval.sections.Execution`)
        argv: the command line, for the record (default: this process's)
    """
    return JOB.run_job(locals())
