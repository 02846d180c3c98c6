"""The gait-search job on a shrunken grid: the screen, the finalists' check and the written result."""

from __future__ import annotations

import json

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.experiments import gait_search as gs


@pytest.fixture
def small(monkeypatch):
    monkeypatch.setattr(gs, "GRID", [(0.0, 0.0), (5.0, 0.0)])
    monkeypatch.setattr(gs, "GRID_SEEDS", 1)
    monkeypatch.setattr(gs, "SECONDS", 1.0)
    monkeypatch.setattr(gs, "THERMAL_SLOPES", (0.0,))
    monkeypatch.setattr(gs, "THERMAL_SECONDS", 1.0)


def test_search_screens_checks_and_writes(small, tmp_path):
    res = gs.gait_search(candidates_n=2, seeds=1, finalists=2, workers=1, out=tmp_path, argv=["gait-search"])
    rows = res["candidates"]
    assert [r["index"] for r in rows] == [0, 1, 2]  # the paper's gait first, then the candidates
    assert rows[0]["speed_ratio_geomean"] == pytest.approx(1.0)  # the paper's gait against itself
    for check in res["checks"]:
        assert check["passed"] == (
            check["grid_falls"] == 0 and check["thermal_falls"] == 0 and check["hottest_winding_c"] < 125.0
        )
        assert set(check["grid_cell_speeds_mps"]) == {"0/0", "5/0"}
    if res["winner"] is not None:
        assert res["winner"]["passed"] and res["winner"]["index"] == res["checks"][-1]["index"]
    on_disk = json.loads((tmp_path / "gait_search.json").read_text())
    assert on_disk["candidates"] == rows and (tmp_path / "gait_search.md").read_text().startswith("# ")


@pytest.mark.parametrize("kw", [{"candidates_n": 0}, {"seeds": True}, {"finalists": 1.5}, {"workers": 0}])
def test_bad_arguments_raise(kw, tmp_path):
    with pytest.raises(UsageError):
        gs.gait_search(out=tmp_path, **kw)
