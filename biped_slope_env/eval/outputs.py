"""Where the jobs write: a fresh run folder by default, so that running a job never dirties a checkout.

``runs/<job>/<YYYYmmdd-HHMMSS>/`` under the working directory (``runs/`` is ignored by git); the
committed results under ``docs/results/`` change only when a job's ``--out`` names them.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

RUNS_DIR = Path("runs")


def fresh_run_folder(job: str, runs_dir: str | Path = RUNS_DIR) -> Path:
    """A new, empty ``runs_dir/job/<timestamp>`` folder (a suffix keeps two runs in a second apart)."""
    base = Path(runs_dir) / job
    stamp = time.strftime("%Y%m%d-%H%M%S")
    path, n = base / stamp, 1
    while path.exists():
        path, n = base / f"{stamp}-{n}", n + 1
    path.mkdir(parents=True)
    return path


def output_folder(out: str | Path | None, job: str) -> Path:
    """``out`` when given (created if needed), else a fresh run folder of ``job``."""
    if out is None:
        return fresh_run_folder(job)
    path = Path(out)
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_report(folder: Path, stem: str, result: Any, md: str) -> None:
    """``folder/stem.json`` (``result``) and ``folder/stem.md`` (``md``); prints ``md`` and the files."""
    (folder / f"{stem}.json").write_text(json.dumps(result, indent=1) + "\n")
    (folder / f"{stem}.md").write_text(md)
    print(md)
    print(f"wrote {folder}/{stem}.json, .md")
