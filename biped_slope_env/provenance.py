"""What a training run, a saved model and every result record of how they were made: the command line as
typed and the releases the numbers depend on."""

from __future__ import annotations

import platform
import shlex
import sys
from collections.abc import Sequence

import gymnasium as gym
import mujoco
import numpy as np

import biped_slope_env


def command_line(argv: Sequence[str] | None = None) -> str:
    """The command as typed: ``biped-slope <job> ...`` or ``agents/<job>.py ...`` (from ``sys.argv``)."""
    argv = list(sys.argv if argv is None else argv)
    if argv and (argv[0].endswith(("biped_slope_env/cli.py", "-c")) or not argv[0].endswith(".py")):
        argv[0] = "biped-slope"
    return shlex.join(argv)


def versions() -> dict[str, str]:
    """The releases a result depends on, written into every result's and model's ``meta``."""
    import stable_baselines3
    import torch

    return {
        "biped_slope_env": biped_slope_env.__version__,
        "mujoco": mujoco.__version__,
        "gymnasium": gym.__version__,
        "numpy": np.__version__,
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "python": platform.python_version(),
    }


# What a saved model's actions depend on: the simulator, the env API and the learning stack (not the
# package's own release, whose changes to the env the goldens and `biped-slope compare` catch).
MODEL_DEPENDENCIES = ("mujoco", "gymnasium", "numpy", "stable_baselines3", "torch")


def version_notice(made: dict[str, str], what: str) -> str | None:
    """One line naming the releases ``what`` was made with that differ from this process's, or None."""
    now = versions()
    diff = [f"{k} {made[k]} (now {now[k]})" for k in MODEL_DEPENDENCIES if k in made and made[k] != now[k]]
    if not diff:
        return None
    return f"{what} was made with {', '.join(diff)}: its figures may not reproduce bit for bit"


def cpu() -> dict[str, str | list[str]]:
    """The processor a result was made on: its model name, architecture and the vector extensions NumPy
    found (the records do not depend on them: docs/architecture.md, "Results that do not depend on the
    CPU"; this says where a claim of identity was checked)."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    name = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            name = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), name)
    except OSError:
        pass
    return {
        "model": name,
        "machine": platform.machine(),
        "simd": [f for f in __cpu_dispatch__ if __cpu_features__.get(f)],
    }
