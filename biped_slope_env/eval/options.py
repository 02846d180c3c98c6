"""Option types the jobs share: the annotations from which the command line derives each flag.

A job's signature is its command line (:mod:`biped_slope_env.cli`); these aliases give a parameter its
flag name where it differs from the parameter's (``json_path`` -> ``--json``), its choices, or keep it
off the command line (``argv``, the command recorded beside a result).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Literal

import tyro

JsonPath = Annotated[str | None, tyro.conf.arg(name="json")]
MdPath = Annotated[str | None, tyro.conf.arg(name="md")]
Argv = tyro.conf.Suppress[Sequence[str] | None]  # the command line, for the record (default: sys.argv)
Backend = Literal["auto", "serial", "process", "ray"]
Drive = Literal["voltage", "current"]
SlopeDeg = Annotated[float, tyro.conf.arg(name="slope")]  # [deg], along the walk
CrossSlopeDeg = Annotated[float, tyro.conf.arg(name="cross-slope")]  # [deg], across it
Hidden = tyro.conf.Suppress  # a parameter for callers in code, not on the command line
