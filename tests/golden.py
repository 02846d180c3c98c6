"""Golden reference files: arrays recorded once, plus the versions they were recorded with.

A golden trajectory is bit-exact only on the simulator and NumPy release that recorded it. Each file
stores those versions (key ``__versions__``); on any other release the tests that compare against it
are skipped with one line naming both sets of versions, instead of failing with array diffs. Re-record
with the module's own ``python tests/<module>.py`` after a deliberate change of release (pyproject.toml
bounds the releases to the tested range).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

VERSIONS_KEY = "__versions__"


def versions() -> dict[str, str]:
    """The releases a golden trajectory depends on, to the last bit."""
    import mujoco

    return {"mujoco": mujoco.__version__, "numpy": np.__version__}


def save(path: Path, arrays: dict[str, np.ndarray]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **arrays, **{VERSIONS_KEY: np.array(json.dumps(versions()))})


def load(path: Path, record_command: str) -> dict[str, np.ndarray]:
    """The arrays of ``path``; a pytest skip (one line, both versions) when recorded on other releases."""
    if not path.is_file():
        pytest.fail(f"missing {path}; record it with `{record_command}`")
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    recorded = json.loads(str(data.pop(VERSIONS_KEY))) if VERSIONS_KEY in data else {"mujoco": "unknown"}
    here = versions()
    if recorded != here:
        pytest.skip(
            f"{path.name} was recorded on {_fmt(recorded)}, this run has {_fmt(here)}: bit-identity "
            f"holds only on the recording releases (re-record with `{record_command}`)"
        )
    return data


def first_difference(got: np.ndarray, want: np.ndarray) -> str:
    """One line locating the first difference of two arrays (no array dump)."""
    if got.shape != want.shape:
        return f"shape {got.shape} != {want.shape}"
    equal_nan = want.dtype.kind == "f"
    same = (got == want) | ((np.isnan(got) & np.isnan(want)) if equal_nan else False)
    idx = np.argwhere(~np.asarray(same))
    if idx.size == 0:
        return "equal"
    first = tuple(int(i) for i in idx[0])
    return f"{len(idx)} of {got.size} elements differ; first at {first}: {got[first]!r} != {want[first]!r}"


def _fmt(v: dict[str, str]) -> str:
    return ", ".join(f"{k} {v[k]}" for k in sorted(v))
