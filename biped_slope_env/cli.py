"""The ``biped-slope`` command line: one sub-command per job, each derived from its job's typed signature.

Every job is a function whose annotated parameters (defaults included) are its options and whose
docstring's ``Args:`` lines are their help (:mod:`tyro` builds the parser from them). Only the chosen
job's module is imported. A :class:`~biped_slope_env.errors.UsageError` (a bad argument, config or
model a user can fix) is printed as one line, with exit status 2.
"""

from __future__ import annotations

import functools
import importlib
import sys
from collections.abc import Sequence

import tyro

from biped_slope_env.errors import UsageError

# name -> (job "module:function" in biped_slope_env.experiments, one line of help); a module is imported
# only when its job runs.
JOBS: dict[str, tuple[str, str]] = {
    "demo": ("demo:run_demo", "run a few episodes on random slopes and print per-episode figures"),
    "render": ("render:render_still", "save a still frame of the robot standing on a slope (PNG)"),
    "model-report": ("model_report:model_report", "the model's measured figures (mass, size, load cells)"),
    "evaluate": ("evaluate:evaluate", "a policy on a grid of slopes: per-episode figures, summary with CIs"),
    "train": ("train:train", "train PPO (residual, gait or from scratch) from a YAML config"),
    "benchmark": ("benchmark:benchmark", "the analytic controllers against the learned policies on one grid"),
    "push-recovery": ("push_recovery:push_recovery", "the largest push each policy survives, per gait phase"),
    "robustness": ("robustness:robustness", "success with each randomisation term alone and all together"),
    "envelope": ("envelope:envelope", "the analytic gait's 50 % success point along each axis"),
    "drives": ("drives:drives", "the drives' torque-speed envelope, top speeds and walking on each drive"),
    "tracking": ("tracking:tracking", "how well a commanded-speed model tracks 1x, 2x and its top command"),
    "gait-search": ("gait_search:gait_search", "the fastest GaitConfig that never falls and stays cool"),
    "reference-gait": ("reference_gait:reference_gait", "the analytic gait's stride as a clock reference"),
    "hard": ("hard:hard", "every policy in the cells just past the analytic gait's envelope"),
    "compare": ("compare:compare", "re-run a committed benchmark's episodes: identical records, deviations"),
    "soak": ("soak:soak", "a long run with random resets: steps/s and memory over time (not CI)"),
    "sweep": ("sweep:sweep", "seeds x hyperparameters of a training config, as Ray tasks; one table"),
    "bench-speed": ("bench_speed:bench_speed", "the loops against raw mj_step and Walker2d-v5, workers, PPO"),
    "reproduce": ("reproduce:reproduce", "the paper's Fig. 5 (CoP sway on slopes) or Fig. 6 (gravity term)"),
    "video": ("video:record_video", "film a policy walking on a slope from the side (MP4 or GIF, headless)"),
}

# Old spellings of options, accepted for one release with a line on stderr: (job, old) -> new.
DEPRECATED: dict[tuple[str, str], str] = {}


def job_function(name: str):
    """The function of the job ``name`` (its module imported now)."""
    module, function = JOBS[name][0].split(":")
    return getattr(importlib.import_module(f"biped_slope_env.experiments.{module}"), function)


def parse(name: str, args: Sequence[str]) -> dict:
    """The keyword arguments the command line ``biped-slope name args...`` gives its job (not run)."""
    fn, given = job_function(name), []

    @functools.wraps(fn)
    def record(**kwargs):
        given.append(kwargs)

    tyro.cli(record, args=list(args), prog=f"biped-slope {name}")
    return given[0]


def usage() -> str:
    width = max(map(len, JOBS))
    lines = [f"  {name:<{width}}  {help_}" for name, (_, help_) in JOBS.items()]
    return (
        "usage: biped-slope JOB [OPTIONS]  (biped-slope JOB --help for its options)\n\njobs:\n"
        + "\n".join(lines)
    )


def _renamed(name: str, args: Sequence[str]) -> list[str]:
    out = []
    for a in args:
        flag, eq, value = a.partition("=")
        new = DEPRECATED.get((name, flag))
        if new is not None:
            print(f"biped-slope {name}: {flag} is deprecated, use {new}", file=sys.stderr)
            a = new + eq + value
        out.append(a)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(usage())
        return 0 if argv else 2
    name, args = argv[0], _renamed(argv[0], argv[1:])
    if name not in JOBS:
        print(f"biped-slope: error: unknown job {name!r}; the jobs are {list(JOBS)}", file=sys.stderr)
        return 2
    fn = job_function(name)
    try:
        result = tyro.cli(fn, args=args, prog=f"biped-slope {name}", description=JOBS[name][1])
    except UsageError as e:  # a bad argument, config or model file a user can fix: one line, exit 2
        print(f"biped-slope {name}: error: {e}", file=sys.stderr)
        return 2
    return result if isinstance(result, int) and not isinstance(result, bool) else 0


if __name__ == "__main__":
    sys.exit(main())
