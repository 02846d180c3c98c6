"""``biped-slope push-recovery``: the largest push each policy survives, at fixed gait phases, by bisection.

    biped-slope push-recovery [--policies cop,residual,residual_rand,scratch,fast] [--full] [--slopes -5 0 5]
                              [--phases double_support early_single late_single]
                              [--directions left right forward backward] [--max-impulse 3]
                              [--iterations 8] [--window 5] [--out DIR] [--workers N] [--backend B]

The protocol (when, how and how hard the push is, what surviving is) is
:mod:`biped_slope_env.eval.push`; this job resolves the policies, runs it and writes
``push_recovery.json`` and ``push_recovery.md``. ``biped-slope benchmark`` runs the same protocol as one
of its sections.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

import tyro

from biped_slope_env.eval import options as opt
from biped_slope_env.eval import section_job, sections
from biped_slope_env.eval.push import FULL, QUICK, markdown, run_protocol

Phase = Literal["double_support", "early_single", "late_single"]
Direction = Literal["left", "right", "forward", "backward"]
JOB = section_job.SectionJob(
    "push-recovery", "Push recovery", QUICK, FULL, run_protocol, markdown, meta_from_run=()
)


def push_recovery(
    select: section_job.Policies = section_job.DEFAULT_CHOICE,
    full: bool = False,
    out: str | Path | None = None,
    slopes: Sequence[float] | None = None,
    phases: Sequence[Phase] | None = None,
    directions: Sequence[Direction] | None = None,
    iterations: int | None = None,
    max_impulse: float | None = None,
    window_s: Annotated[float | None, tyro.conf.arg(name="window")] = None,
    seed: int | None = None,
    where: sections.Runs = sections.LOCAL,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``push-recovery`` job (:meth:`~biped_slope_env.eval.section_job.SectionJob.run_job`, options
    left None from :data:`~biped_slope_env.eval.push.QUICK` or ``FULL``); returns the JSON written:
    ``meta`` and the ``push_recovery`` section.

    Args:
        select: the policies (:class:`~biped_slope_env.eval.section_job.PolicyChoice`)
        full: slopes -5, 0, 5 and 8 halvings (default: flat, 5)
        out: folder for JSON and markdown (default: a fresh runs/push_recovery/<time>)
        slopes: slopes along the walk [deg]
        phases: gait phases to push at (default: all three)
        directions: push directions in the slope frame (default: all four)
        iterations: halvings of the bisection (5, full 8)
        max_impulse: top of the search [N s] (default 3)
        window_s: survive = no fall this long after [s] (5)
        seed: episode seed (default 0)
        where: where the episodes run (:class:`~biped_slope_env.eval.sections.Execution`)
        argv: the command line, for the record (default: this process's)
    """
    return JOB.run_job(locals())
