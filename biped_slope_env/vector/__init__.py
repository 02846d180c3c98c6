"""The vector engine: N envs in one process, their physics stepped by a pool of threads, behind SB3's
``VecEnv`` (:class:`BipedSlopeVecEnv`) and Gymnasium's ``VectorEnv`` (:class:`ThreadedSyncVectorEnv`,
the ids' ``vector_entry_point``). The code is in :mod:`biped_slope_env.vector.engine`."""

from biped_slope_env.vector.engine import (
    BipedSlopeVecEnv,
    EnvThreads,
    ThreadedSyncVectorEnv,
    ThreadedVecEnv,
    make_vector_env,
    usable_cores,
)

__all__ = [
    "BipedSlopeVecEnv",
    "EnvThreads",
    "ThreadedSyncVectorEnv",
    "ThreadedVecEnv",
    "make_vector_env",
    "usable_cores",
]
