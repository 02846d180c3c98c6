"""Robustness table: its rows are the single terms of Randomization.single, every policy meets the same
draws, the counts and Wilson intervals, the CLI."""

import json
import subprocess
import sys

import pytest

from biped_slope_env.errors import UsageError
from biped_slope_env.eval.robustness import env_kwargs_of, markdown, rows, run_table
from biped_slope_env.eval.stats import wilson_interval
from biped_slope_env.sim.randomization import DEFAULT_RANGES, Randomization


def test_rows_are_nominal_each_term_alone_and_all():
    assert rows() == ["none", *DEFAULT_RANGES, "default"]
    assert rows(["friction", "obs_delay", "friction"]) == ["none", "friction", "obs_delay", "default"]
    with pytest.raises(UsageError, match=r"unknown randomization terms \['gravity'\]"):
        rows(["gravity"])
    assert env_kwargs_of("none") is None and env_kwargs_of("default") == {"randomization": "default"}
    for term in DEFAULT_RANGES:
        (value,) = env_kwargs_of(term).values()
        assert Randomization.from_any(value) == Randomization.single(term)
        json.dumps(value)


def test_table_on_two_policies_with_common_draws():
    use = [("hold", "hold"), ("zero", "zero")]
    opts = {"slopes": [0.0, 3.0], "seeds": 2, "seconds": 0.3, "terms": ["friction"], "success_distance": -1.0}
    sec = run_table(use, opts)
    eps = sec["episodes"]
    assert len(eps) == 3 * 2 * 2 * 2  # rows x policies x slopes x seeds
    assert sec["meta"]["rows"] == ["none", "friction", "default"]
    assert sec["meta"]["ranges"] == {"friction": list(DEFAULT_RANGES["friction"])}
    by = {(e["variant"], e["policy"], e["slope_deg"], e["seed"]): e for e in eps}
    for s in (0.0, 3.0):
        for seed in (0, 1):
            assert by[("none", "hold", s, seed)]["randomization"] is None
            f = by[("friction", "hold", s, seed)]["randomization"]
            assert f == by[("friction", "zero", s, seed)]["randomization"]  # the same draw for both
            assert f["mass_scale"] == [1.0] * 5  # only friction is on in that row
            assert by[("default", "hold", s, seed)]["randomization"]["mass_scale"] != [1.0] * 5
    draws = [by[("friction", "hold", 0.0, seed)]["randomization"]["friction"] for seed in (0, 1)]
    assert draws[0] != draws[1]
    for r in sec["summary"]:
        rs = [e for e in eps if e["variant"] == r["variant"] and e["policy"] == r["policy"]]
        k = sum(e["success"] for e in rs)
        assert r["n"] == 4 and r["successes"] == k
        assert r["success_ci"] == pytest.approx(list(wilson_interval(k, 4)))
        assert r["falls"] == sum(e["fell"] for e in rs)
    md = markdown(sec)
    assert "| `friction` | `[0.5, 1.2]` |" in md and "`hold`" in md and "`zero`" in md
    assert md.count("\n| `") == 3


def test_bad_options():
    with pytest.raises(UsageError, match="seeds"):
        run_table([("hold", "hold")], {"seeds": 0})
    with pytest.raises(UsageError, match="unknown robustness options"):
        run_table([("hold", "hold")], {"episodes": 3})
    with pytest.raises(UsageError, match="robustness slopes"):
        run_table([("hold", "hold")], {"slopes": [float("nan")]})


def test_cli_robustness(tmp_path):
    args = ["robustness", "--policies", "hold", "--terms", "encoder_noise", "--slopes", "0", "--seeds", "1"]
    args += ["--seconds", "0.2", "--out", str(tmp_path), "--workers", "1"]
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stderr
    data = json.loads((tmp_path / "robustness.json").read_text())
    assert [s["variant"] for s in data["robustness"]["summary"]] == ["none", "encoder_noise", "default"]
    assert "Robustness to randomisation (quick)" in (tmp_path / "robustness.md").read_text()
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args[:3], "--terms", "wind"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and "unknown randomization terms ['wind']" in r.stderr
