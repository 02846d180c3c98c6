"""Ray as the engine for sharded benchmarks and training sweeps; the same call runs serially without it.

``ray`` is an optional extra (``pip install -e ".[ray]"``). :func:`parallel_map` runs a picklable function
over a list of argument tuples, in order, either in this process (``workers <= 1`` and no address) or as
Ray tasks on an embedded local Ray (``ray.init()`` on this machine) or on a cluster (``address`` or the
``RAY_ADDRESS`` environment variable). Results come back in input order, so a sharded run whose tasks
are each seeded gives the same numbers as the serial run.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

INSTALL_HINT = 'Ray is not installed: pip install -e ".[ray]" (or pip install "ray>=2.9")'


def require_ray():
    """Import ray, or raise an ImportError that says how to install it."""
    try:
        import ray
    except ImportError:
        raise ImportError(INSTALL_HINT) from None
    return ray


def wants_ray(workers: int, address: str | None) -> bool:
    """Whether a job with these options should run on Ray."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    return workers > 1 or bool(address or os.environ.get("RAY_ADDRESS"))


def init_ray(workers: int, address: str | None = None):
    """Connect to ``address`` (or RAY_ADDRESS), or start a local Ray with ``workers`` CPUs."""
    ray = require_ray()
    if ray.is_initialized():
        return ray
    address = address or os.environ.get("RAY_ADDRESS")
    # Workers import the package from the driver's environment; keep thread pools at one per worker.
    env = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    if address:
        ray.init(address=address, runtime_env={"env_vars": env}, log_to_driver=False)
    else:
        ray.init(
            num_cpus=workers,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": env},
        )
    return ray


def parallel_map(
    fn: Callable[..., Any],
    args: Sequence[tuple],
    workers: int = 1,
    address: str | None = None,
    num_cpus_per_task: float = 1.0,
    progress: Callable[[int], None] | None = None,
) -> list[Any]:
    """``[fn(*a) for a in args]``, serially or as Ray tasks; results in input order.

    ``progress(n_done)`` is called as results arrive (e.g. a tqdm update).
    """
    if not wants_ray(workers, address):
        out = []
        for a in args:
            out.append(fn(*a))
            if progress:
                progress(1)
        return out
    ray = init_ray(workers, address)
    remote = ray.remote(num_cpus=num_cpus_per_task)(fn)
    refs = [remote.remote(*a) for a in args]
    index = {r: i for i, r in enumerate(refs)}
    results: list[Any] = [None] * len(refs)
    pending = list(refs)
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        for r in done:
            results[index[r]] = ray.get(r)
            if progress:
                progress(1)
    return results
