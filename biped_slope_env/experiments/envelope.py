"""``biped-slope envelope``: where the analytic gait stops succeeding, one axis at a time.

    biped-slope envelope [--axes uphill,downhill,...] [--episodes 10] [--seconds 20] [--halvings 5]
                         [--seed 0] [--out DIR] [--workers N] [--backend B] [--address ADDR]

The axes and the bisection for each one's 50 % success point are :mod:`biped_slope_env.eval.envelope`;
this job runs it for ``CoPWalkingPolicy`` and writes ``envelope.json`` (every point and episode, the
command) and ``envelope.md``.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend, check_run_args
from biped_slope_env.eval.envelope import markdown, run_envelope
from biped_slope_env.eval.metrics import default_success_distance
from biped_slope_env.eval.outputs import output_folder, write_files
from biped_slope_env.provenance import command_line, versions


def envelope(
    axes: str | None = None,
    episodes: int = 10,
    seconds: float = 20.0,
    halvings: int = 5,
    seed: int = 0,
    out: str | Path | None = None,
    workers: int = 2,
    backend: opt.Backend = "auto",
    address: str | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``envelope`` job: bisect each axis for the cop gait; write ``envelope.json`` and ``envelope.md``.

    Prints the table (and, on stderr, the files written).

    Args:
        axes: comma-separated axes (default: all; see ``eval.envelope.AXES``)
        episodes: episodes (seeds) per point, >= 10
        seconds: episode length [s]
        halvings: bisection steps after both ends
        seed: first seed
        out: folder for envelope.json and .md (default: a fresh runs/envelope/<time>)
        workers: parallel workers (default 2; episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        argv: the command line, for the record (default: this process's)

    Returns:
        The JSON written: ``meta``, ``axes`` (per-axis results), ``episodes``.

    Raises:
        UsageError: a bad option (the message names what is allowed).
    """
    if isinstance(axes, str):
        axes = axes.split(",")
    check_run_args(episodes, seconds, seed, workers)
    kind = check_backend(backend, workers, address)
    results, records = run_envelope(axes, "cop", episodes, seconds, halvings, seed, workers, backend, address)
    result = {
        "meta": {
            "command": command_line(argv),
            "policy": "cop",
            "episodes_per_point": episodes,
            "seconds": seconds,
            "halvings": halvings,
            "seed": seed,
            "success_distance_m": default_success_distance(seconds),
            "backend": kind,
            "workers": workers,
            "versions": versions(),
        },
        "axes": results,
        "episodes": records,
    }
    out = output_folder(out, "envelope")
    md = markdown(result)
    write_files(result, md, out / "envelope.json", out / "envelope.md")
    print(md)
    print(f"wrote {out / 'envelope.json'}, {out / 'envelope.md'}", file=sys.stderr)
    return result
