"""Deprecated: ``BatchedSubprocVecEnv`` is superseded by :mod:`biped_slope_env.vector`.

``BatchedSubprocVecEnv`` ran several envs per worker process to pay the pipe exchange once per worker
and step. :class:`biped_slope_env.vector.ThreadedVecEnv` runs the envs in one process with the physics
in threads (``mujoco.mj_step`` releases the GIL), without pipes or pickling, and with the same
semantics (those of SB3's ``DummyVecEnv`` and ``SubprocVecEnv``: the same run on the same seeds). For one
release the old name builds a ``ThreadedVecEnv`` with a ``DeprecationWarning``; it will then be removed.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence

import gymnasium as gym

from biped_slope_env.vector import ThreadedVecEnv, split_blocks

__all__ = ["BatchedSubprocVecEnv", "split_envs"]


def split_envs(n_envs: int, n_workers: int) -> list[range]:
    """Contiguous blocks of env indices, one per worker, sizes differing by at most one."""
    if isinstance(n_envs, bool) or not isinstance(n_envs, int) or n_envs < 1:
        raise ValueError(f"need at least one env, got {n_envs!r}")
    if isinstance(n_workers, bool) or not isinstance(n_workers, int) or not 1 <= n_workers <= n_envs:
        raise ValueError(f"n_workers must be an integer in [1, n_envs = {n_envs}], got {n_workers!r}")
    return split_blocks(n_envs, n_workers)


def BatchedSubprocVecEnv(  # noqa: N802 (the retired class's name)
    env_fns: Sequence[Callable[[], gym.Env]], n_workers: int = 2, start_method: str | None = None
) -> ThreadedVecEnv:
    """Deprecated alias: ``ThreadedVecEnv(env_fns, n_threads=n_workers)`` (``start_method`` is ignored)."""
    warnings.warn(
        "BatchedSubprocVecEnv is deprecated and will be removed in the next release; use "
        "biped_slope_env.vector.ThreadedVecEnv (or BipedSlopeVecEnv), or vec_env: threaded in a config",
        DeprecationWarning,
        stacklevel=2,
    )
    env_fns = list(env_fns)
    split_envs(len(env_fns), n_workers)
    return ThreadedVecEnv(env_fns, n_threads=n_workers)
