"""Benchmark: a smoke run on a tiny grid, the grid, missing models reported and left out."""

import json
import subprocess
import sys

import pytest

from biped_slope_env.experiments.benchmark import FULL, QUICK, grid_cells, resolve_policies


def test_grid_cells():
    assert grid_cells([-5.0, 0.0, 5.0], [-10.0, 10.0]) == [
        (-5.0, 0.0),
        (0.0, 0.0),
        (5.0, 0.0),
        (0.0, -10.0),
        (0.0, 10.0),
    ]
    # The shipped grids span +-15 degrees along the slope and cross slopes at slope 0.
    for grid in (FULL, QUICK):
        assert min(grid["slopes"]) == -15.0 and max(grid["slopes"]) == 15.0 and grid["cross_slopes"]
    assert len(FULL["slopes"]) == 13 and FULL["seeds"] >= 5


def test_missing_models_are_left_out_with_the_reason(tmp_path):
    use, skipped = resolve_policies(["hold", "residual", "scratch"], tmp_path / "a", tmp_path / "b")
    assert use == [("hold", "hold")]
    assert set(skipped) == {"residual", "scratch"}
    assert "configs/ppo_residual.yaml" in skipped["residual"] and str(tmp_path / "a") in skipped["residual"]
    with pytest.raises(ValueError, match="unknown policy"):
        resolve_policies(["hold", "best"], tmp_path, tmp_path)


def test_benchmark_smoke_run(tmp_path):
    out = tmp_path / "bench"
    args = ["benchmark", "--policies", "hold,zero,residual", "--residual", str(tmp_path / "none")]
    args += ["--slopes", "0", "5", "--cross-slopes", "5", "--seeds", "2", "--seconds", "0.3"]
    args += ["--out", str(out), "--workers", "1"]
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args],
        capture_output=True,
        text=True,
        timeout=180,
        cwd=tmp_path,
    )
    assert r.returncode == 0, r.stderr
    assert "leaving out 'residual'" in r.stderr
    data = json.loads((out / "benchmark.json").read_text())
    assert data["meta"]["grid"]["cells"] == [[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]]
    assert set(data["meta"]["policies"]) == {"hold", "zero"} and "residual" in data["meta"]["skipped"]
    assert len(data["episodes"]) == 2 * 3 * 2 and len(data["summary"]) == 2 * 3
    for row in data["summary"]:
        for key in (
            "success_rate",
            "success_ci",
            "falls",
            "distance_m",
            "mean_speed_mps",
            "cop_margin_min_m",
        ):
            assert key in row
        assert row["n"] == 2
    # The same seeds for every policy.
    seeds = {(e["policy"], e["slope_deg"], e["cross_slope_deg"]): [] for e in data["episodes"]}
    for e in data["episodes"]:
        seeds[(e["policy"], e["slope_deg"], e["cross_slope_deg"])].append(e["seed"])
    assert all(s == [0, 1] for s in seeds.values())
    assert {r["policy"] for r in data["overall"]} == {"hold", "zero"}
    md = (out / "benchmark.md").read_text()
    assert "## Success" in md and "`hold`" in md and "left out" in md
    png = (out / "success_vs_slope.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
