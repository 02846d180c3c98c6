"""Sharded jobs: the same call runs serially, in local processes, or as Ray tasks (local or a cluster).

``ray`` is an optional extra (``pip install -e ".[ray]"``). :func:`parallel_map` runs a picklable function
over a list of argument tuples and returns the results in input order, on one of four backends:

=========  ==========================================================================================
serial     in this process, one after the other
process    a ``ProcessPoolExecutor`` of ``workers`` spawned processes on this machine (starts in about
           a second, no Ray needed)
ray        Ray tasks: on an embedded local Ray (``ray.init()`` on this machine, ``workers`` tasks at a
           time) or, with ``address`` or the ``RAY_ADDRESS`` environment variable, on a cluster
auto       ``ray`` when an address is given (argument or ``RAY_ADDRESS``), else ``process`` for
           ``workers > 1``, else ``serial``: what ``evaluate`` and ``benchmark`` use by default
=========  ==========================================================================================

Every task is seeded by its own arguments, so the results do not depend on the backend or the number
of workers (``tests/eval/test_distributed.py`` checks it). On a cluster every node needs the package
installed (the same version) and the paths the tasks write to (a sweep's ``out``) on a shared
filesystem; ``workers`` then bounds nothing: Ray schedules the tasks on the cluster's CPUs.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from biped_slope_env.validation import check_int

INSTALL_HINT = 'Ray is not installed: pip install -e ".[ray]" (or pip install "ray>=2.9")'
BACKENDS = ("auto", "serial", "process", "ray")


def require_ray():
    """Import ray, or raise an ImportError that says how to install it."""
    try:
        import ray
    except ImportError:
        raise ImportError(INSTALL_HINT) from None
    return ray


def _check_workers(workers: Any) -> int:
    check_int("workers", workers, 1)
    return workers


def ray_address(address: str | None = None) -> str | None:
    """The Ray cluster to use: ``address``, else the ``RAY_ADDRESS`` environment variable, else None."""
    return address or os.environ.get("RAY_ADDRESS") or None


def wants_ray(workers: int, address: str | None) -> bool:
    """Whether a job that runs on Ray whenever it runs in parallel (a sweep) should use Ray."""
    return _check_workers(workers) > 1 or ray_address(address) is not None


def resolve_backend(backend: str, workers: int, address: str | None = None) -> str:
    """The backend that ``parallel_map`` will use: "serial", "process" or "ray" (see the module doc).

    ValueError for an unknown backend, bad ``workers``, or an explicit ``address`` with a backend that
    cannot use it; ImportError (with the install line) for "ray" without Ray installed.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {list(BACKENDS)}, got {backend!r}")
    _check_workers(workers)
    if address is not None and not isinstance(address, str):
        raise ValueError(f"address must be a string such as 'ray://host:10001' or 'auto', got {address!r}")
    if address and backend in ("serial", "process"):
        raise ValueError(f"an address ({address!r}) needs the ray backend, not {backend!r}")
    if backend == "auto":
        backend = "ray" if ray_address(address) else "process" if workers > 1 else "serial"
    if backend == "ray":
        require_ray()
    return backend


def init_ray(workers: int, address: str | None = None, num_cpus: float | None = None):
    """Connect to ``address`` (or RAY_ADDRESS), or start a local Ray with ``num_cpus`` (default ``workers``)
    logical CPUs. A Ray already initialised in this process is used as it is."""
    ray = require_ray()
    _check_workers(workers)
    if ray.is_initialized():
        return ray
    address = ray_address(address)
    # Workers import the package from the driver's environment; keep thread pools at one per worker.
    env = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    if address:
        ray.init(address=address, runtime_env={"env_vars": env}, log_to_driver=False)
    else:
        ray.init(
            num_cpus=max(1, math.ceil(num_cpus if num_cpus is not None else workers)),
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": env},
        )
    return ray


def _serial(fn, args, progress):
    out = []
    for a in args:
        out.append(fn(*a))
        if progress:
            progress(1)
    return out


def _process(fn, args, workers, progress):
    results: list[Any] = [None] * len(args)
    with ProcessPoolExecutor(max_workers=min(workers, len(args)), mp_context=mp.get_context("spawn")) as ex:
        futures = {ex.submit(fn, *a): i for i, a in enumerate(args)}
        for fut in as_completed(futures):
            results[futures[fut]] = fut.result()
            if progress:
                progress(1)
    return results


def _ray(fn, args, workers, address, num_cpus_per_task, progress):
    # Locally, ``workers`` tasks run at once: the embedded Ray gets workers * num_cpus_per_task CPUs.
    ray = init_ray(workers, address, num_cpus=workers * num_cpus_per_task)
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


def parallel_map(
    fn: Callable[..., Any],
    args: Sequence[tuple],
    workers: int = 1,
    address: str | None = None,
    num_cpus_per_task: float = 1.0,
    progress: Callable[[int], None] | None = None,
    backend: str | None = None,
) -> list[Any]:
    """``[fn(*a) for a in args]`` on a backend (module doc); results in input order.

    ``backend=None`` keeps the rule of :func:`wants_ray`: Ray for ``workers > 1`` or an address, else
    serial. ``progress(n_done)`` is called as results arrive (e.g. a tqdm update). An exception in a
    task is raised here.
    """
    if not (isinstance(num_cpus_per_task, int | float) and num_cpus_per_task > 0):
        raise ValueError(f"num_cpus_per_task must be a number > 0, got {num_cpus_per_task!r}")
    if backend is None:
        kind = "ray" if wants_ray(workers, address) else "serial"
        if kind == "ray":
            require_ray()
    else:
        kind = resolve_backend(backend, workers, address)
    args = list(args)
    if kind == "serial" or (kind == "process" and len(args) <= 1):
        return _serial(fn, args, progress)
    if kind == "process":
        return _process(fn, args, workers, progress)
    return _ray(fn, args, workers, address, num_cpus_per_task, progress)
