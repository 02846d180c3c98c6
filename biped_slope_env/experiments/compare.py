"""``biped-slope compare``: does a fresh run reproduce the committed benchmark on this machine?

    biped-slope compare [--reference docs/results/benchmark] [--sections grid hard] [--per-policy K]
                        [--strict] [--out DIR] [--workers N] [--backend B] [--address ADDR]

Re-runs the episodes of a committed ``benchmark.json`` (its grid and its hard cells, from the JSON
alone) and compares each record with the committed one (:mod:`biped_slope_env.eval.compare`): how many
are bit-identical, the largest deviation of every field that moved, and every episode whose outcome
(success, fall, end reason) changed. ``--per-policy K`` re-runs K episodes of each policy per section,
spread over the cells (CI runs ``--per-policy 2``).

Writes ``compare.json`` and ``compare.md``. Exit status 1 when an outcome changed (with ``--strict``:
when any record is not bit-identical), 0 otherwise, 2 on a bad option.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from biped_slope_env.errors import UsageError
from biped_slope_env.eval import options as opt
from biped_slope_env.eval.checks import check_backend
from biped_slope_env.eval.compare import SECTIONS, markdown, run_comparison
from biped_slope_env.eval.outputs import output_folder, write_report
from biped_slope_env.provenance import command_line, cpu, versions


def compare(
    reference: str = "docs/results/benchmark",
    sections: Sequence[str] = SECTIONS,
    per_policy: int | None = None,
    strict: bool = False,
    out: str | None = None,
    workers: int = 2,
    backend: opt.Backend = "auto",
    address: str | None = None,
    argv: opt.Argv = None,
) -> int:
    """Re-run a committed benchmark's episodes and compare the records; the exit status.

    Args:
        reference: the folder of the committed benchmark (its benchmark.json), or the JSON itself
        sections: which episodes: grid, hard (default both)
        per_policy: re-run only this many episodes of each policy per section (default: all)
        strict: exit 1 when any record differs, not only when an outcome changed
        out: folder for compare.json and compare.md (default: a fresh runs/compare/<time>)
        workers: parallel workers (episodes are independent)
        backend: where the episodes run: auto = local processes, or Ray when an address is given
        address: Ray cluster address (default: RAY_ADDRESS; none: this machine)
        argv: the command line, for the record (default: this process's)
    """
    path = Path(reference)
    path = path / "benchmark.json" if path.is_dir() else path
    if not path.is_file():
        raise UsageError(f"no benchmark.json at {str(path)!r}: give the folder of a committed benchmark")
    if per_policy is not None and (isinstance(per_policy, bool) or per_policy < 1):
        raise UsageError(f"per_policy must be an integer >= 1, got {per_policy!r}")
    check_backend(backend, workers, address)
    ref = json.loads(path.read_text())
    result = run_comparison(ref, sections, per_policy, workers, backend, address)
    made, now = ref["meta"].get("versions", {}), versions()
    differ = {
        k: (made.get(k), now.get(k)) for k in now if k != "biped_slope_env" and made.get(k) != now.get(k)
    }
    result["meta"] = {
        "command": command_line(argv),
        "reference": str(path),
        "sections": list(sections),
        "per_policy": per_policy,
        "versions": now,
        "cpu": cpu(),
        "reference_versions": made,
        "reference_cpu": ref["meta"].get("cpu"),
    }
    made_on = ref["meta"]["cpu"]["model"] if "cpu" in ref["meta"] else "a CPU it does not record"
    here = result["meta"]["cpu"]["model"]
    note = f"Reference: `{path}` (made with {made}, on {made_on}); this run on {here}.\n\n" + (
        f"**Versions differ from the reference's:** {differ}.\n\n" if differ else ""
    )
    folder = output_folder(out, "compare")
    write_report(
        folder, "compare", result, f"# Comparison with the committed benchmark\n\n{note}{markdown(result)}"
    )
    if result["outcomes_changed"] or (strict and result["identical"] < result["compared"]):
        return 1
    return 0
