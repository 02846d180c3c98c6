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

import json
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Annotated, Any, Literal

import tyro

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.push import FULL, QUICK, markdown, run_protocol
from biped_slope_env.training.policies import available_policies
from biped_slope_env.training.provenance import command_line, versions

Phase = Literal["double_support", "early_single", "late_single"]
Direction = Literal["left", "right", "forward", "backward"]


def push_recovery(
    policies: str | None = None,
    residual: str = "models/residual",
    scratch: str = "models/scratch",
    full: bool = False,
    out: str | Path | None = None,
    slopes: Sequence[float] | None = None,
    phases: Sequence[Phase] | None = None,
    directions: Sequence[Direction] | None = None,
    iterations: int | None = None,
    max_impulse: float | None = None,
    window_s: Annotated[float | None, tyro.conf.arg(name="window")] = None,
    seed: int | None = None,
    workers: int = 2,
    backend: opt.Backend = "auto",
    address: str | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``push-recovery`` job: resolve the policies, run the protocol, write JSON and markdown.

    The options left None take the size's value (:data:`~biped_slope_env.eval.push.QUICK`, or
    :data:`~biped_slope_env.eval.push.FULL` with ``full``). Prints the tables and the files written.

    Args:
        policies: comma-separated: cop, residual, residual_rand, scratch, fast, hold, zero, or model
            folders (default: cop,residual,residual_rand,scratch,fast; a model that is not there is left
            out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
        full: slopes -5, 0, 5 and 8 halvings (default: flat, 5)
        out: folder for JSON and markdown (default: a fresh runs/push_recovery/<time>)
        slopes: slopes along the walk [deg]
        phases: gait phases to push at (default: all three)
        directions: push directions in the slope frame (default: all four)
        iterations: halvings of the bisection (5, full 8)
        max_impulse: top of the search [N s] (default 3)
        window_s: survive = no fall this long after [s] (5)
        seed: episode seed (default 0)
        workers: parallel workers (default 2; episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        argv: the command line, for the record (default: this process's)

    Returns:
        The JSON written: ``meta`` and the ``push_recovery`` section.

    Raises:
        UsageError: a bad option (the message names what is allowed).
    """
    check_backend(backend, workers, address)
    given = {
        "slopes": slopes,
        "phases": phases,
        "directions": directions,
        "iterations": iterations,
        "max_impulse": max_impulse,
        "window_s": window_s,
        "seed": seed,
    }
    opts = {**asdict(FULL if full else QUICK), **{k: v for k, v in given.items() if v is not None}}
    use, skipped = available_policies("push-recovery", policies, residual, scratch)
    section = run_protocol(use, opts, workers=workers, backend=backend, address=address)
    command = command_line(argv)
    result = {
        "meta": {
            "command": command,
            "full": full,
            "policies": dict(use),
            "skipped": skipped,
            "versions": versions(),
        },
        "push_recovery": section,
    }
    out = output_folder(out, "push_recovery")
    (out / "push_recovery.json").write_text(json.dumps(result, indent=1) + "\n")
    skipped_md = "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())
    md = f"# Push recovery{'' if full else ' (quick)'}\n\nCommand: `{command}`\n\n{skipped_md}\n" + markdown(
        section
    )
    (out / "push_recovery.md").write_text(md)
    print(markdown(section))
    print(f"wrote {out / 'push_recovery.json'}, {out / 'push_recovery.md'}")
    return result
