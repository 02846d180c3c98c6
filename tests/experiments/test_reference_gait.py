"""The reference-gait job: the shipped table is what the job records today, and bad arguments raise."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from biped_slope_env.control.reference import ReferenceGait
from biped_slope_env.envs.biped_slope_loco_v0 import REFERENCE_GAIT
from biped_slope_env.errors import UsageError
from biped_slope_env.experiments.reference_gait import reference_gait


def test_the_shipped_reference_is_the_job_s_record(tmp_path, capsys):
    shipped = ReferenceGait.load(REFERENCE_GAIT)
    m = shipped.meta
    if m["versions"]["mujoco"] != mujoco.__version__:
        pytest.skip(f"{REFERENCE_GAIT.name} was recorded on mujoco {m['versions']['mujoco']}")
    out = tmp_path / "ref.npz"
    ref = reference_gait(m["gait"], m["seconds"], shipped.table.shape[0], m["seed"], out, argv=["x"])
    assert np.array_equal(ref.table, shipped.table), "re-record it: biped-slope reference-gait --out ..."
    assert np.array_equal(ReferenceGait.load(out).table, shipped.table)
    assert "wrote" in capsys.readouterr().out
    # One stride: the hip differential swings each leg forward once, and the stride takes two steps of
    # the analytic gait (about 1.6 s each on flat ground).
    diff = shipped.table[:, 0]
    assert diff.max() > 0.05 and diff.min() < -0.05 and 2.5 < m["stride_s"] < 4.5


@pytest.mark.parametrize("kw", [{"gait": "cop"}, {"seconds": 5.0}, {"bins": 2}, {"seed": -1}])
def test_bad_arguments_raise(kw, tmp_path):
    with pytest.raises(UsageError, match=next(iter(kw))):
        reference_gait(**kw, out=tmp_path / "r.npz")
