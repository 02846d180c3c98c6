"""Atomic checkpoints of a PPO run: model, VecNormalize statistics, step count and RNG state.

A checkpoint at step ``N`` is three files in ``<run>/checkpoints/``:

    ckpt_<N>.zip                  the SB3 model (policy, value function, optimiser state)
    ckpt_<N>_vecnormalize.pkl     the VecNormalize statistics
    ckpt_<N>.json                 step count, RNG states, curriculum level, wall time, SHA-256 of both

and the pointer ``latest.json`` (a copy of the newest ``ckpt_<N>.json``, for people and scripts).
Every file is written to a temporary file in the same folder, flushed to disk and moved into place with
``os.replace`` (atomic on POSIX), and the pointer is written last: a process killed at any moment leaves
either the previous checkpoint or the new one as the latest, never a partial file.
:func:`latest_checkpoint` picks the highest step whose files exist and match their hashes, so even a
damaged file only costs one checkpoint.
"""

from __future__ import annotations

import base64
import hashlib
import io
import json
import os
import pickle
import random
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

CKPT_DIR = "checkpoints"
LATEST = "latest.json"
_CKPT_RE = re.compile(r"ckpt_(\d+)\.json")


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically: temp file in the same folder, fsync, ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:  # make the rename itself durable
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass


def atomic_write_json(path: str | Path, obj: Any) -> None:
    atomic_write_bytes(path, (json.dumps(obj, indent=1) + "\n").encode())


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


# --- RNG state ----------------------------------------------------------------------------------------
def rng_state() -> dict[str, Any]:
    """The process's RNG states (Python, NumPy global, torch CPU) as JSON-serialisable values."""
    import torch

    py = random.getstate()
    npst = np.random.get_state()  # noqa: NPY002  (the global state SB3 seeds)
    return {
        "python": [py[0], list(py[1]), py[2]],
        "numpy": {
            "kind": npst[0],
            "keys": npst[1].tolist(),
            "pos": int(npst[2]),
            "has_gauss": int(npst[3]),
            "cached_gaussian": float(npst[4]),
        },
        "torch": base64.b64encode(torch.get_rng_state().numpy().tobytes()).decode(),
    }


def set_rng_state(state: dict[str, Any]) -> None:
    """Restore what :func:`rng_state` captured."""
    import torch

    py = state["python"]
    random.setstate((py[0], tuple(py[1]), py[2]))
    n = state["numpy"]
    np.random.set_state(  # noqa: NPY002
        (n["kind"], np.array(n["keys"], dtype=np.uint32), n["pos"], n["has_gauss"], n["cached_gaussian"])
    )
    t = np.frombuffer(base64.b64decode(state["torch"]), dtype=np.uint8).copy()
    torch.set_rng_state(torch.from_numpy(t))


# --- checkpoints -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Checkpoint:
    step: int
    model_path: Path
    vecnormalize_path: Path
    state: dict[str, Any]


def _names(step: int) -> tuple[str, str, str]:
    stem = f"ckpt_{step:012d}"
    return f"{stem}.zip", f"{stem}_vecnormalize.pkl", f"{stem}.json"


def save_checkpoint(
    run_dir: str | Path,
    model,
    vec_normalize,
    step: int,
    extra: dict[str, Any] | None = None,
    keep: int = 3,
) -> Checkpoint:
    """Write a complete checkpoint atomically, move the ``latest.json`` pointer, prune old ones."""
    folder = Path(run_dir) / CKPT_DIR
    folder.mkdir(parents=True, exist_ok=True)
    model_name, vn_name, state_name = _names(step)
    buf = io.BytesIO()
    model.save(buf)
    model_bytes = buf.getvalue()
    # VecNormalize.save pickles the object (its __getstate__ drops the wrapped envs); same bytes here.
    vn_bytes = pickle.dumps(vec_normalize)
    atomic_write_bytes(folder / model_name, model_bytes)
    atomic_write_bytes(folder / vn_name, vn_bytes)
    state = {
        "step": int(step),
        "model": model_name,
        "vecnormalize": vn_name,
        "model_sha256": sha256(model_bytes),
        "vecnormalize_sha256": sha256(vn_bytes),
        "rng": rng_state(),
        **(extra or {}),
    }
    atomic_write_json(folder / state_name, state)
    atomic_write_json(folder / LATEST, state)  # the pointer goes last
    _prune(folder, keep)
    return Checkpoint(step, folder / model_name, folder / vn_name, state)


def _prune(folder: Path, keep: int) -> None:
    steps = sorted(int(m.group(1)) for p in folder.iterdir() if (m := _CKPT_RE.fullmatch(p.name)))
    for step in steps[:-keep]:
        for name in reversed(_names(step)):  # the state file first: it marks the checkpoint complete
            (folder / name).unlink(missing_ok=True)
    for p in folder.glob(".*.tmp"):  # leftovers of a write that was killed
        p.unlink(missing_ok=True)


def _complete(folder: Path, state: dict[str, Any]) -> Checkpoint | None:
    try:
        model_path, vn_path = folder / state["model"], folder / state["vecnormalize"]
        if sha256(model_path.read_bytes()) != state["model_sha256"]:
            return None
        if sha256(vn_path.read_bytes()) != state["vecnormalize_sha256"]:
            return None
        return Checkpoint(int(state["step"]), model_path, vn_path, state)
    except (OSError, KeyError, TypeError, ValueError):
        return None


def latest_checkpoint(run_dir: str | Path) -> Checkpoint | None:
    """The newest complete checkpoint of a run (highest step whose files match their hashes), or None."""
    folder = Path(run_dir) / CKPT_DIR
    if not folder.is_dir():
        return None
    states: dict[int, dict[str, Any]] = {}
    for p in [folder / LATEST, *(p for p in folder.iterdir() if _CKPT_RE.fullmatch(p.name))]:
        try:
            state = json.loads(p.read_text())
            states.setdefault(int(state["step"]), state)
        except (OSError, ValueError, KeyError, TypeError):
            continue
    for step in sorted(states, reverse=True):
        ckpt = _complete(folder, states[step])
        if ckpt is not None:
            return ckpt
    return None
