"""Where and how the jobs write.

Where: a job that writes a report folder takes ``--out`` (default a fresh ``runs/<job>/<YYYYmmdd-HHMMSS>/``
under the working directory, ignored by git), so that running a job never dirties a checkout; the
committed results under ``docs/results/`` change only when ``--out`` names them. The jobs whose result is
one table (``evaluate``, ``soak``, ``bench-speed``, ``model-report``) print it and take ``--json`` /
``--md`` for its files.

How: :func:`write_files`, every job's one writer of its JSON (the result, ``meta`` first: the command,
the versions) and markdown, each file written whole or not at all.
"""

from __future__ import annotations

import json
import os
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


def _write_whole(path: Path, text: str) -> None:
    """``text`` into ``path`` by a temporary file and a rename: a reader (or a crash) never meets half."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def write_files(
    result: Any = None,
    md: str | None = None,
    json_path: str | Path | None = None,
    md_path: str | Path | None = None,
    indent: int = 1,
) -> None:
    """The jobs' one writer: ``result`` as JSON into ``json_path`` and ``md`` into ``md_path`` (either
    None: not written), each file's folder created and each file written whole."""
    if json_path is not None:
        _write_whole(Path(json_path), json.dumps(result, indent=indent) + "\n")
    if md_path is not None and md is not None:
        _write_whole(Path(md_path), md)


def write_report(folder: Path, stem: str, result: Any, md: str) -> None:
    """``folder/stem.json`` (``result``) and ``folder/stem.md`` (``md``); prints ``md`` and the files."""
    write_files(result, md, folder / f"{stem}.json", folder / f"{stem}.md")
    print(md)
    print(f"wrote {folder}/{stem}.json, .md")
