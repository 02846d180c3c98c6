"""``biped-slope robustness``: success of each policy with each randomisation term alone, and all together.

    biped-slope robustness [--policies cop,residual,residual_rand,scratch,fast] [--full]
                           [--terms friction mass_scale ...]
                           [--slopes -5 0 5] [--seeds 2] [--seconds 12] [--out DIR] [--workers N]

The table (its rows, episodes and sizes) is :mod:`biped_slope_env.eval.robustness`; this job resolves
the policies, runs it and writes ``robustness.json`` and ``robustness.md``. ``biped-slope benchmark``
runs the same table as one of its sections.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from biped_slope_env.eval import options as opt
from biped_slope_env.eval import section_job, sections
from biped_slope_env.eval.robustness import FULL, QUICK, markdown, run_table

JOB = section_job.SectionJob("robustness", "Robustness to randomisation", QUICK, FULL, run_table, markdown)


def robustness(
    select: section_job.Policies = section_job.DEFAULT_CHOICE,
    full: bool = False,
    out: str | Path | None = None,
    terms: Sequence[str] | None = None,
    slopes: Sequence[float] | None = None,
    seeds: int | None = None,
    seconds: float | None = None,
    seed: int | None = None,
    success_distance: float | None = None,
    where: sections.Runs = sections.LOCAL,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``robustness`` job (:meth:`~biped_slope_env.eval.section_job.SectionJob.run_job`, options left None
    from :data:`~biped_slope_env.eval.robustness.QUICK` or ``FULL``); returns the JSON written: ``meta``
    and the ``robustness`` section.

    Args:
        select: the policies (:class:`~biped_slope_env.eval.section_job.PolicyChoice`)
        full: 5 slopes x 8 seeds x 20 s (default 3 x 2 x 12 s)
        out: folder for JSON and markdown (default: a fresh runs/robustness/<time>)
        terms: randomisation terms (default: every one)
        slopes: slopes along the walk [deg]
        seeds: seeds per slope and row
        seconds: episode length [s]
        seed: first seed (default 0)
        success_distance: distance [m] a successful episode covers (default: 0.6 m per 60 s, scaled
            with the episode length)
        where: where the episodes run (:class:`~biped_slope_env.eval.sections.Execution`)
        argv: the command line, for the record (default: this process's)
    """
    return JOB.run_job(locals())
