"""`biped-slope compare`: the committed benchmark's records re-made on this machine, bit for bit, and
the same bits with the CPU's vector units (AVX2/AVX-512 paths of NumPy, torch, OpenBLAS, MKL) switched off."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

from biped_slope_env.eval.compare import compare_records, episodes_of, run_comparison, select

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "docs" / "results" / "benchmark" / "benchmark.json"


@pytest.fixture(scope="module")
def reference():
    return json.loads(REFERENCE.read_text())


def test_every_committed_episode_is_re_made_from_the_json(reference):
    episodes = episodes_of(reference)
    assert len(episodes) == len(reference["episodes"]) + len(reference["hard"]["episodes"])
    for section, task, record in episodes:
        assert task[1:4] == (record["slope_deg"], record["cross_slope_deg"], record["seed"]), section
    chosen = select(episodes, 2)
    policies = set(reference["meta"]["policies"])
    assert len(chosen) == 2 * 2 * len(policies)  # 2 per policy in each of the two sections


def test_compare_records_names_what_moved_and_whether_the_outcome_changed():
    a = {"distance_m": 1.0, "success": True, "fell": False, "end_reason": "time_limit", "t": [1.0, 2.0]}
    assert compare_records(a, dict(a)) == {"identical": True, "moved": {}, "outcome_changed": False}
    b = {**a, "distance_m": 1.0 + 2**-40, "t": [1.0, 2.5]}
    c = compare_records(a, b)
    assert not c["identical"] and not c["outcome_changed"]
    assert c["moved"] == {"distance_m": 2**-40, "t": 0.5}
    c = compare_records(a, {**a, "success": False, "fell": True, "end_reason": "tilt"})
    assert c["outcome_changed"] and set(c["moved"]) == {"success", "fell", "end_reason"}
    nan = {"x": float("nan"), "y": None}
    assert compare_records(nan, dict(nan))["identical"]  # NaN and None match themselves


def test_the_committed_benchmark_reproduces_bit_for_bit_here(reference):
    # Two episodes of each policy from the grid and from the hard cells (first and last of each).
    result = run_comparison(reference, per_policy=2, workers=2)
    assert result["outcomes_changed"] == []
    assert result["identical"] == result["compared"], [r for r in result["episodes"] if not r["identical"]]


def _vector_units_off() -> dict[str, str]:
    """Environment variables that make NumPy, torch, OpenBLAS and MKL take their baseline x86-64 paths."""
    env = {"ATEN_CPU_CAPABILITY": "default", "MKL_CBWR": "COMPATIBLE", "OPENBLAS_CORETYPE": "Nehalem"}
    found = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    if found:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(found)
    return env


def test_records_do_not_depend_on_the_cpus_vector_units(tmp_path):
    env = {**os.environ, **_vector_units_off()}
    probe = "import numpy, torch; from numpy._core._multiarray_umath import __cpu_dispatch__ as d, "
    probe += (
        "__cpu_features__ as f; print(sum(map(bool, map(f.get, d))), torch.backends.cpu.get_cpu_capability())"
    )
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "DEFAULT"]  # the switches took effect: no dispatch target left
    cmd = [sys.executable, "-m", "biped_slope_env.cli", "compare", "--per-policy", "1", "--strict"]
    run = subprocess.run([*cmd, "--out", str(tmp_path)], env=env, cwd=ROOT, capture_output=True, text=True)
    result = json.loads((tmp_path / "compare.json").read_text())
    assert run.returncode == 0, (run.stderr[-2000:], result["summary"])
    assert result["identical"] == result["compared"] > 0
    assert np.all([r["identical"] for r in result["episodes"]])
