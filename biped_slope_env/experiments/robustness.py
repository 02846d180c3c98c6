"""``biped-slope robustness``: success of each policy with each randomisation term alone, and all together.

    biped-slope robustness [--policies cop,residual,residual_rand,scratch,fast] [--full]
                           [--terms friction mass_scale ...]
                           [--slopes -5 0 5] [--seeds 2] [--seconds 12] [--out DIR] [--workers N]

The table (its rows, episodes and sizes) is :mod:`biped_slope_env.eval.robustness`; this job resolves
the policies, runs it and writes ``robustness.json`` and ``robustness.md``. ``biped-slope benchmark``
runs the same table as one of its sections.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.eval.robustness import FULL, QUICK, markdown, run_table
from biped_slope_env.training.policies import available_policies
from biped_slope_env.training.provenance import command_line, versions


def robustness(
    policies: str | None = None,
    residual: str = "models/residual",
    scratch: str = "models/scratch",
    full: bool = False,
    out: str | Path | None = None,
    terms: Sequence[str] | None = None,
    slopes: Sequence[float] | None = None,
    seeds: int | None = None,
    seconds: float | None = None,
    seed: int | None = None,
    success_distance: float | None = None,
    workers: int = 2,
    backend: opt.Backend = "auto",
    address: str | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``robustness`` job: resolve the policies, run the table, write JSON and markdown.

    The options left None take the size's value (:data:`~biped_slope_env.eval.robustness.QUICK`, or
    :data:`~biped_slope_env.eval.robustness.FULL` with ``full``). Prints the table and the files written.

    Args:
        policies: comma-separated: cop, residual, residual_rand, scratch, fast, hold, zero, or model
            folders (default: cop,residual,residual_rand,scratch,fast; a model that is not there is left
            out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
        full: 5 slopes x 8 seeds x 20 s (default 3 x 2 x 12 s)
        out: folder for JSON and markdown (default: a fresh runs/robustness/<time>)
        terms: randomisation terms (default: every one)
        slopes: slopes along the walk [deg]
        seeds: seeds per slope and row
        seconds: episode length [s]
        seed: first seed (default 0)
        success_distance: distance [m] a successful episode covers (default: 0.6 m per 60 s, scaled
            with the episode length)
        workers: parallel workers (default 2; episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        argv: the command line, for the record (default: this process's)

    Returns:
        The JSON written: ``meta`` and the ``robustness`` section.

    Raises:
        UsageError: a bad option (the message names what is allowed).
    """
    kind = check_backend(backend, workers, address)
    given = {
        "terms": terms,
        "slopes": slopes,
        "seeds": seeds,
        "seconds": seconds,
        "seed": seed,
        "success_distance": success_distance,
    }
    opts = {**asdict(FULL if full else QUICK), **{k: v for k, v in given.items() if v is not None}}
    use, skipped = available_policies("robustness", policies, residual, scratch)
    section = run_table(use, opts, workers=workers, backend=backend, address=address)
    command = command_line(argv)
    result = {
        "meta": {
            "command": command,
            "full": full,
            "policies": dict(use),
            "skipped": skipped,
            "backend": kind,
            "versions": versions(),
        },
        "robustness": section,
    }
    out = output_folder(out, "robustness")
    (out / "robustness.json").write_text(json.dumps(result, indent=1) + "\n")
    skipped_md = "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())
    md = (
        f"# Robustness to randomisation{'' if full else ' (quick)'}\n\nCommand: `{command}`\n\n{skipped_md}\n"
    )
    (out / "robustness.md").write_text(md + markdown(section))
    print(markdown(section))
    print(f"wrote {out / 'robustness.json'}, {out / 'robustness.md'}")
    return result
