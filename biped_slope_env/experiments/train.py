"""``biped-slope train``: PPO (Stable-Baselines3) on BipedSlope-v0, or as a residual on BipedSlopeResidual-v0.

    biped-slope train --config configs/ppo_residual.yaml [key=value ...] [--resume RUN] [--export DIR]

The run folder (config, command lines, meta, checkpoints, TensorBoard logs, the final model) and what
``--resume`` restores are described in :mod:`biped_slope_env.training.run`.
"""

from __future__ import annotations

from pathlib import Path

import tyro

from biped_slope_env.eval import options as opt
from biped_slope_env.provenance import command_line
from biped_slope_env.training.run import export_model, train_ppo


def train(
    config: str | None = None,
    overrides: tyro.conf.Positional[tuple[str, ...]] = (),
    resume: str | None = None,
    runs_dir: str = "runs",
    run_name: str | None = None,
    export: str | None = None,
    argv: opt.Argv = None,
) -> Path:
    """Train (or resume) one PPO run; returns the run folder.

    Args:
        config: YAML config, e.g. configs/ppo_residual.yaml (not with ``resume``).
        overrides: dotted config overrides, ``key=value``.
        resume: run folder (or name under ``runs_dir``) to continue from its newest checkpoint.
        runs_dir: parent folder of the run folders.
        run_name: run folder name (default: env, config, seed, time).
        export: copy the final model here, with a README.
        argv: the command line to record (default: ``sys.argv``).
    """
    run_dir, meta = train_ppo(config, overrides, resume, runs_dir, run_name, command_line(argv))
    if export is not None:
        export_model(run_dir, export, meta)
    return run_dir
