"""Push-recovery protocol: the phase trigger on hand-made streams, one real bisection, the protocol's
bookkeeping (a policy that falls unpushed, a policy pushed on the cop gait's clock), the CLI."""

import json
import math
import subprocess
import sys

import pytest

from biped_slope_env.control.gait import LAND, LIFT, SHIFT, START, SWING
from biped_slope_env.errors import UsageError
from biped_slope_env.eval.push import (
    PHASES,
    PhaseSpec,
    PhaseTrigger,
    baseline_task,
    chain_task,
    check_options,
    markdown,
    run_protocol,
    stance_of,
    stride_fraction,
)


def _frac(x):
    return math.sin(2 * math.pi * x), math.cos(2 * math.pi * x)


def test_stride_fraction_and_stance():
    for x in (0.0, 0.1, 0.49, 0.5, 0.75, 0.999):
        assert stride_fraction(*_frac(x)) == pytest.approx(x, abs=1e-9)
    assert stance_of(0.0) == "right" and stance_of(0.3) == "right"
    # The exact half (the start of a shift to the left foot) is the left stance despite sin(pi) > 0.
    assert stance_of(stride_fraction(*_frac(0.5))) == "left" and stance_of(0.8) == "left"


def _stream(pattern):
    """Expand [(phase id, stride fraction, steps), ...] into one (id, fraction) per control step."""
    return [(p, f) for p, f, n in pattern for _ in range(n)]


def test_trigger_waits_for_the_warmup_the_stance_and_the_delay():
    dt = 0.01
    # A first stride from standing (right stance), then the left stance from step 210 on.
    stream = _stream(
        [(START, 0.0, 50), (SHIFT, 0.1, 80), (LIFT, 0.27, 20), (SWING, 0.33, 25), (LAND, 0.42, 35)]
        + [(SHIFT, 0.6, 86), (LIFT, 0.77, 21), (SWING, 0.83, 25), (LAND, 0.92, 5), (SHIFT, 0.1, 50)]
    )
    trig = {p: PhaseTrigger(PHASES[p], dt) for p in PHASES}
    for i, (p, f) in enumerate(stream):
        for t in trig.values():
            t.update(i, p, f)
    assert trig["double_support"].step == 210 + 40  # 0.4 s into the left-stance SHIFT at step 210
    assert trig["early_single"].step == 210 + 86 + 21  # the first step of that SWING
    assert trig["late_single"].step == 210 + 86 + 21 + 25  # the first step of LAND
    # A delay longer than the phase: no trigger in that occurrence (LAND lasted 5 steps).
    late = PhaseTrigger(PhaseSpec(LAND, 0.1, "x"), dt)
    assert not any(late.update(i, p, f) for i, (p, f) in enumerate(stream)) and late.step is None
    # Before the warm-up nothing fires, even in the right phase with the right stance.
    early = PhaseTrigger(PhaseSpec(SHIFT, 0.0, "x"), dt, warmup_s=100.0, stance="right")
    assert not any(early.update(i, p, f) for i, (p, f) in enumerate(stream))
    # The right stance at warm-up 0: the first shift of all.
    first = PhaseTrigger(PhaseSpec(SHIFT, 0.0, "x"), dt, warmup_s=0.0, stance="right")
    fired = [i for i, (p, f) in enumerate(stream) if first.update(i, p, f)]
    assert fired == [50]


def test_one_bisection_on_the_walking_gait():
    base = baseline_task("cop", 0.0, 0, ["double_support"], 8.0)
    step = base["push_steps"]["double_support"]
    assert base["source"] == "policy" and base["end_step"] is None and step >= 200
    r = chain_task("cop", 0.0, 0, "double_support", "forward", step, 3.0, 2, 2.0)
    # 3 N s (0.73 m/s) topples it; the halvings bracket the limit; every trial is recorded.
    trials = r["trials"]
    assert trials[0] == {**trials[0], "impulse_ns": 3.0, "survived": False}
    assert [t["impulse_ns"] for t in trials] == [3.0, 1.5, 2.25 if trials[1]["survived"] else 0.75]
    assert r["status"] == "bracketed" and r["fell_ns"] - r["survived_ns"] == pytest.approx(0.75)
    assert all(t["survived"] == (t["impulse_ns"] <= r["survived_ns"]) for t in trials)
    assert not trials[0]["survived"] and trials[0]["end_reason"] in ("tilt", "height", "contact")
    assert r["survived_dv_mps"] == pytest.approx(r["survived_ns"] / 4.12)


def test_protocol_bookkeeping(tmp_path):
    """zero falls before any push; hold has no gait phase and is pushed on the cop gait's clock."""
    opts = {"slopes": [0.0], "phases": ["early_single"], "directions": ["left"], "iterations": 1}
    opts |= {"window_s": 1.0, "max_impulse": 0.5}
    sec = run_protocol([("zero", "zero"), ("hold", "hold")], opts)
    assert sec["meta"]["phase_source"] == {"zero": "cop_clock", "hold": "cop_clock"}
    (fell,) = sec["not_run"]
    assert fell["policy"] == "zero" and fell["status"] == "falls_unpushed"
    (hold,) = sec["chains"]
    cop_step = baseline_task("cop", 0.0, 0, ["early_single"], 8.0)["push_steps"]["early_single"]
    assert hold["push_step"] == cop_step and hold["phase_source"] == "cop_clock"
    assert hold["status"] in ("bracketed", "survives_max") and len(hold["trials"]) in (1, 2)
    rows = {(r["policy"], r["axis"]): r for r in sec["summary"]}
    assert rows[("zero", "lateral")]["worst_ns"] is None and rows[("zero", "lateral")]["falls_unpushed"] == 1
    assert rows[("hold", "lateral")]["worst_ns"] == hold["survived_ns"]
    md = markdown(sec)
    assert "falls unpushed" in md and "`hold`" in md and "cop_clock" in md
    json.dumps(sec)  # plain JSON


@pytest.mark.parametrize(
    "opts, match",
    [
        ({"phases": ["mid_air"]}, "push phases"),
        ({"directions": []}, "push directions"),
        ({"iterations": 0}, "iterations"),
        ({"max_impulse": 9.0}, "max_impulse"),
        ({"window_s": -1}, "window_s"),
        ({"slopes": [40.0]}, "push slopes"),
        ({"seed": -2}, "seed"),
        ({"impulse": 1}, "unknown push-recovery options"),
    ],
)
def test_bad_options_name_the_option(opts, match):
    with pytest.raises(UsageError, match=match):
        check_options(opts)


def test_cli_push_recovery(tmp_path):
    args = ["push-recovery", "--policies", "hold,residual", "--residual", str(tmp_path / "none")]
    args += ["--phases", "double_support", "--directions", "backward", "--iterations", "1", "--window", "0.5"]
    args += ["--max-impulse", "0.2", "--out", str(tmp_path / "out"), "--workers", "1"]
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", *args], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stderr
    assert "leaving out 'residual'" in r.stderr
    data = json.loads((tmp_path / "out" / "push_recovery.json").read_text())
    (chain,) = data["push_recovery"]["chains"]
    assert chain["direction"] == "backward" and chain["axis"] == "fore_aft" and chain["policy"] == "hold"
    assert "# Push recovery (quick)" in (tmp_path / "out" / "push_recovery.md").read_text()
    r = subprocess.run(
        [sys.executable, "-m", "biped_slope_env.cli", "push-recovery", "--iterations", "0"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert r.returncode == 2 and "iterations" in r.stderr
