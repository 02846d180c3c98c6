"""The reproduce job (Figs. 5 and 6): set-up, references, metrics, outputs, the CLI and the script."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from biped_slope_env.cli import main
from biped_slope_env.control.balance import CoPBalanceController
from biped_slope_env.experiments import reproduce as R
from biped_slope_env.model import constants as C

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(("slope", "cross"), [(0.0, 0.0), (2.0, 0.0), (0.0, -2.0)])
def test_reset_with_foot_offset_puts_both_feet_flat_on_the_floor(slope, cross):
    env = R.make_env()
    obs = R.reset_with_foot_offset(env, slope, cross, 0.04)
    d, Rs = env.data, env.slope_frame
    soles = [Rs.T @ d.site(n).xpos for n in (C.SOLE_L, C.SOLE_R)]
    assert soles[1][0] - soles[0][0] == pytest.approx(0.04, abs=1e-9)  # the right foot ahead
    for s in soles:
        assert s[2] == pytest.approx(0.0, abs=1e-9)  # on the floor
    for foot in (C.FOOT_L, C.FOOT_R):
        np.testing.assert_allclose(d.body(foot).xmat.reshape(3, 3), Rs, atol=1e-9)  # flat
    assert obs[C.OBS_ENCODER_POS][0] == pytest.approx(-math.asin(0.1))  # hip differential, right forward
    hold = CoPBalanceController(env.dt, t_start=math.inf)  # a joint hold only
    for _ in range(100):  # it stands and loads both feet
        obs, _, term, trunc, _ = env.step(hold.act(obs, 0.0))
    f = obs[C.OBS_LOAD_CELLS]
    assert not term and f[:4].sum() > 10 and f[4:].sum() > 10
    env.close()
    with pytest.raises(ValueError, match="offset"):
        R.reset_with_foot_offset(R.make_env(), 0.0, 0.0, 1.0)


def test_references():
    assert R.sway_reference(1.0) == 0.0 and R.sway_reference(2.0) == 0.0
    assert R.sway_reference(2.0 + 3.5) == pytest.approx(-0.02)  # left first
    assert R.sway_reference(2.0 + 10.5) == pytest.approx(0.02)
    assert R.sway_reference(16.0) == pytest.approx(0.0, abs=1e-12) and R.sway_reference(17.0) == 0.0
    assert R.shift_reference(2.0) == 0.0 and R.shift_reference(4.5) == pytest.approx(-0.01)
    assert R.shift_reference(9.0) == -0.02 and R.shift_reference(2.5, ramp=0.0) == -0.02


def test_step_metrics_on_a_known_response():
    t = np.arange(1, 1501) * 0.01
    tau = 1.0
    x = np.where(t >= 2.0, 1.0 - np.exp(-(t - 2.0) / tau), 0.0)  # first order, time constant 1 s
    tr = R.Trial("x", 0.0, 0.0, t, -0.02 * x, -0.02 * (t >= 2), np.zeros_like(t), np.zeros_like(t), 0.0, None)
    m = R.step_metrics(tr, -0.02)
    assert m["rise_time_s"] == pytest.approx(tau * math.log(9.0), abs=0.011)
    assert m["t50_s"] == pytest.approx(tau * math.log(2.0), abs=0.011)
    assert m["overshoot_pct"] == pytest.approx(0.0) and m["residual_pp_mm"] < 0.01


def test_fig6_small_run_writes_outputs(tmp_path):
    res = R.reproduce_fig6(tmp_path, K_p=(10.0,), ramp_seconds=1.0, seconds=6.0)
    assert len(res["rows"]) == 2  # with and without G
    for r in res["rows"]:
        assert r["fell"] is None and math.isfinite(r["t50_s"])
        assert r["analysis_stable_100Hz"] and r["analysis_max_K_cop"] > 75
    with_g, without = res["rows"]
    assert without["t50_s"] < with_g["t50_s"]  # the paper's first finding holds already here
    for name in ("fig6.png", "fig6.json", "fig6.md"):
        assert (tmp_path / name).stat().st_size > 100
    assert json.loads((tmp_path / "fig6.json").read_text())["figure"] == "fig6"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["reproduce", "fig6", "--gains", "lqr"], "fig5 only"),
        (["reproduce", "fig5", "--slopes", "45"], "30 degrees"),
        (["reproduce", "fig5", "--slopes", "nan"], "finite"),
    ],
)
def test_cli_rejects_bad_arguments(argv, message, capsys, tmp_path):
    assert main([*argv, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err


def test_agents_script_runs_the_cli(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "agents" / "reproduce.py"),
            "fig6",
            "--gains",
            "lqr",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "fig5 only" in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("gains", ["paper", "lqr"])
def test_fig5_default_run_meets_the_targets(gains, tmp_path):
    res = R.reproduce_fig5(tmp_path, gains=gains)
    target = 3.0 if gains == "paper" else 1.0
    assert all(r["rms_error_mm"] <= target and not r["fell"] for r in res["rows"])
    assert res["pairwise_rms_max_mm"] <= 3.0
    assert all(f["shown"] for f in res["findings"])
