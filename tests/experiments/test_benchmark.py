"""Benchmark: a smoke run on a tiny grid, the grid, missing models reported and left out, the push and
robustness sections, quick by default."""

import inspect
import json
import subprocess
import sys

import numpy as np
import pytest

from biped_slope_env.cli import parse
from biped_slope_env.errors import UsageError
from biped_slope_env.experiments.benchmark import FULL, QUICK, benchmark, grid_cells, resolve_policies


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
        assert min(grid.slopes) == -15.0 and max(grid.slopes) == 15.0 and grid.cross_slopes
    assert len(FULL.slopes) == 13 and FULL.seeds >= 5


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
    args += ["--out", str(out), "--workers", "1", "--no-push", "--no-robustness", "--no-hard"]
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
    for r in data["overall"]:  # the thermal load per policy, from the episodes
        eps = [e for e in data["episodes"] if e["policy"] == r["policy"]]
        assert r["winding_temp_max_c"] == max(e["winding_temp_max_c"] for e in eps) >= 25.0
        assert r["rms_torque_over_continuous_mean"] == pytest.approx(
            np.mean([e["rms_torque_over_continuous"] for e in eps])
        )
    md = (out / "benchmark.md").read_text()
    assert "## Success" in md and "`hold`" in md and "left out" in md and "hottest winding" in md
    png = (out / "success_vs_slope.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    assert data["push_recovery"] is None and data["robustness"] is None and not data["meta"]["full"]
    assert "## Push recovery" not in md


def defaults(fn) -> dict:
    return {k: p.default for k, p in inspect.signature(fn).parameters.items()}


def test_quick_is_the_default_and_full_excludes_it():
    args = {**defaults(benchmark), **parse("benchmark", [])}
    assert not args["full"] and args["push"] and args["robustness"] and args["hard"] and args["workers"] == 2
    assert parse("benchmark", ["--quick"])["quick"]
    assert not parse("benchmark", ["--no-push", "--no-hard"])["push"]
    with pytest.raises(UsageError, match="exclude each other"):
        benchmark(quick=True, full=True)


def test_benchmark_with_push_robustness_and_hard_sections(tmp_path):
    push = {"phases": ["double_support"], "directions": ["right"], "iterations": 1, "window_s": 0.5}
    robust = {"slopes": [0.0], "seeds": 1, "seconds": 0.2, "terms": ["load_cell_noise"]}
    hard = {"episodes": 10, "seconds": 0.2, "cells": ["uphill", "latency"]}
    res = benchmark(
        out=tmp_path,
        policies="cop,hold",
        hard_options=hard,
        slopes=[0.0],
        cross_slopes=[],
        seeds=1,
        seconds=0.2,
        workers=1,
        push_options=push,
        robustness_options=robust,
    )
    chain = [c for c in res["push_recovery"]["chains"] if c["policy"] == "hold"][0]
    assert chain["policy"] == "hold" and chain["phase"] == "double_support" and chain["direction"] == "right"
    assert chain["phase_source"] == "cop_clock" and chain["push_step"] > 200
    variants = list(dict.fromkeys(r["variant"] for r in res["robustness"]["summary"]))
    assert variants == ["none", "load_cell_noise", "default"]
    assert set(res["meta"]["wall_s"]) == {"grid", "push_recovery", "robustness", "hard"}
    assert [(r["cell"], r["policy"]) for r in res["hard"]["summary"]] == [
        ("uphill", "cop"),
        ("uphill", "hold"),
        ("latency", "cop"),
        ("latency", "hold"),
    ]
    # Bands: hold against cop on the same episodes (a paired test needs the same keys on both sides).
    bands = {(r["band"], r["policy"]): r for r in res["bands"]}
    assert bands[("hard", "hold")]["episodes"] == 20 and bands[("randomised", "hold")]["episodes"] == 2
    assert bands[("gentle", "cop")]["vs"] is None
    vs = bands[("hard", "hold")]["vs"]
    assert vs["reference"] == "cop" and vs["success"]["pairs"] == 20
    assert {r["policy"]: r["hard_episodes"] for r in res["overall"]} == {"cop": 20, "hold": 20}
    data = json.loads((tmp_path / "benchmark.json").read_text())
    assert data["push_recovery"]["summary"] == res["push_recovery"]["summary"]
    md = (tmp_path / "benchmark.md").read_text()
    assert "## Push recovery" in md and "### `hold`" in md and "## Robustness to randomisation" in md
    assert "| `load_cell_noise` |" in md
    assert "## Hard cells" in md and "exact McNemar p" in md


def test_bands_pool_success_and_pair_each_policy_with_cop():
    from biped_slope_env.experiments.benchmark import bands

    def rec(policy, slope, cross, seed, success, speed=0.03):
        return {
            "policy": policy,
            "slope_deg": slope,
            "cross_slope_deg": cross,
            "seed": seed,
            "success": success,
            "fell": not success,
            "mean_speed_mps": speed,
        }

    records = []
    for seed in range(10):
        records += [rec("cop", 0.0, 0.0, seed, True), rec("res", 0.0, 0.0, seed, True, 0.045)]
        records += [rec("cop", 15.0, 0.0, seed, seed < 2), rec("res", 15.0, 0.0, seed, seed < 9)]
    hard = {
        "episodes": [
            dict(rec(p, 0.0, 0.0, s, p == "res"), cell="c") for p in ("cop", "res") for s in range(4)
        ]
    }
    rows = {(r["band"], r["policy"]): r for r in bands(records, ["cop", "res"], hard, None)}
    assert rows[("gentle", "res")]["episodes"] == 10 and rows[("steep", "cop")]["successes"] == 2
    steep = rows[("steep", "res")]["vs"]
    assert (steep["success"]["a_only"], steep["success"]["b_only"]) == (7, 0)
    assert steep["success"]["p_value"] == pytest.approx(2 / 2**7)
    gentle = rows[("gentle", "res")]["vs"]["speed_ratio"]
    assert gentle["ratio"] == pytest.approx(1.5) and gentle["pairs"] == 10
    assert rows[("hard", "res")]["vs"]["success"]["a_only"] == 4
    assert ("randomised", "cop") not in rows and rows[("gentle", "cop")]["vs"] is None


def _record(policy, cell, seed, success, speed):
    return {
        "policy": policy,
        "slope_deg": cell[0],
        "cross_slope_deg": cell[1],
        "seed": seed,
        "success": success,
        "fell": not success,
        "mean_speed_mps": speed,
    }


def test_seed_section_scores_each_seed_and_aggregates_with_rliable(tmp_path):
    from scipy import stats

    from biped_slope_env.experiments.benchmark import seed_markdown, seed_section

    cells = [(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)]
    rng = np.random.default_rng(0)
    folders = [str(tmp_path / f"seed{k}") for k in range(3)]
    records = []
    for c in cells:
        for i in range(4):
            records.append(_record("cop", c, i, True, 0.03))
            for k, f in enumerate(folders):
                records.append(_record(f, c, i, bool(i or k), 0.03 * (2 + k) + 0.001 * rng.random()))
    sec = seed_section("fast", folders, records, cells, seed=0)
    ratio = np.array(sec["speed_ratio_by_cell"])
    assert ratio.shape == (3, 3) and np.allclose(ratio, [[2.0], [3.0], [4.0]], atol=0.05)
    assert [r["success_rate"] for r in sec["seeds"]] == [0.75, 1.0, 1.0]
    assert sec["cop_falls"] == 0 and sec["seeds"][0]["falls"] == 3
    iqm = sec["rliable"]["speed_ratio"]
    # rliable's IQM is the 25 % trimmed mean of every (seed, cell) score
    assert iqm["iqm"] == pytest.approx(stats.trim_mean(ratio.ravel(), 0.25))
    assert iqm["iqm_ci"][0] <= iqm["iqm"] <= iqm["iqm_ci"][1]
    assert sec["rliable"]["success"]["mean"] == pytest.approx(np.mean(sec["success_by_cell"]))
    md = seed_markdown(sec)
    assert "IQM" in md and md.count("| `") == 3
    # the intervals are reproducible from the seed
    assert seed_section("fast", folders, records, cells, seed=0)["rliable"] == sec["rliable"]
