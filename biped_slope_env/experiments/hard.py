"""``biped-slope hard``: cells just beyond the analytic gait's envelope, where policies can differ.

    biped-slope hard [--policies cop,residual,residual_rand,fast] [--full] [--out DIR] [--episodes N]
                     [--seconds S] [--seed K] [--workers N] [--backend B] [--address ADDR]

The cells (points just past the analytic gait's 50 % success points, on the envelope's axes) and their
episodes are :mod:`biped_slope_env.eval.hard`; this job resolves the policies, runs every cell and
writes the files.

==========  ========  =======
size        episodes  seconds
==========  ========  =======
default     10        20
``--full``  30        60
==========  ========  =======

Writes ``hard.json`` (``meta``: cells, sizes, command, versions; ``episodes``; ``summary``),
``hard.md`` and ``hard.png`` (success per cell and policy). ``biped-slope benchmark`` runs the same
section (``--no-hard`` leaves it out).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.hard import FULL, QUICK, markdown, run_section
from biped_slope_env.eval.outputs import output_folder
from biped_slope_env.training.policies import available_policies
from biped_slope_env.training.provenance import command_line, versions

DEFAULT_POLICIES = "cop,cop_fast,residual,residual_rand,fast"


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


def hard(
    policies: str | None = None,
    residual: str = "models/residual",
    scratch: str = "models/scratch",
    full: bool = False,
    out: str | Path | None = None,
    episodes: int | None = None,
    seconds: float | None = None,
    seed: int | None = None,
    cells: Sequence[str] | None = None,
    workers: int = 2,
    backend: opt.Backend = "auto",
    address: str | None = None,
    argv: opt.Argv = None,
) -> dict[str, Any]:
    """The ``hard`` job: resolve the policies, run every cell, write JSON, markdown and PNG.

    The options left None take the size's value (:data:`~biped_slope_env.eval.hard.QUICK`, or
    :data:`~biped_slope_env.eval.hard.FULL` with ``full``). Prints the table and the files written.

    Args:
        policies: comma-separated: cop, residual, residual_rand, scratch, fast, hold, zero, or model
            folders (default: cop,residual,residual_rand,fast; a model that is not there is left out)
        residual: folder of the shipped residual model
        scratch: folder of the shipped from-scratch model
        full: 30 episodes x 60 s per cell (default 10 x 20 s)
        out: folder for hard.json, .md and .png (default: a fresh runs/hard/<time>)
        episodes: episodes (seeds) per cell, >= 10
        seconds: episode length [s]
        seed: first seed (default 0)
        cells: names of the cells to run (default: every one of ``eval.hard.CELLS``)
        workers: parallel workers (default 2; episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        argv: the command line, for the record (default: this process's)

    Returns:
        The JSON written: ``meta``, ``episodes``, ``summary``.

    Raises:
        UsageError: a bad option (the message names what is allowed).
    """
    kind = check_backend(backend, workers, address)
    given = {"episodes": episodes, "seconds": seconds, "seed": seed, "cells": cells}
    opts = {**asdict(FULL if full else QUICK), **{k: v for k, v in given.items() if v is not None}}
    use, skipped = available_policies(
        "hard", DEFAULT_POLICIES if policies is None else policies, residual, scratch
    )
    section = run_section(use, opts, workers=workers, backend=backend, address=address)
    command = command_line(argv)
    result = {
        "meta": {
            **section["meta"],
            "command": command,
            "full": full,
            "policies": dict(use),
            "skipped": skipped,
            "backend": kind,
            "workers": workers,
            "versions": versions(),
        },
        "episodes": section["episodes"],
        "summary": section["summary"],
    }
    out = output_folder(out, "hard")
    (out / "hard.json").write_text(json.dumps(result, indent=1) + "\n")
    plot(section, out / "hard.png")
    skipped_md = "".join(f"- `{k}` left out: {v}\n" for k, v in skipped.items())
    md = f"# Hard cells{'' if full else ' (quick)'}\n\nCommand: `{command}`\n\n{skipped_md}\n"
    md += "![success per hard cell](hard.png)\n\n"
    (out / "hard.md").write_text(md + markdown(section))
    print(markdown(section))
    print(f"wrote {out / 'hard.json'}, {out / 'hard.md'}, {out / 'hard.png'}")
    return result
