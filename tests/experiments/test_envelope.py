"""The envelope: the statistics it uses, each axis's episode set-up, and the bisection."""

import math

import numpy as np
import pytest
from scipy import stats as st

from biped_slope_env import BipedSlopeEnv
from biped_slope_env.errors import UsageError
from biped_slope_env.eval import envelope as ev
from biped_slope_env.eval.stats import paired_speed_ratio, paired_success_test, wilson_ci, wilson_interval


# --- statistics -----------------------------------------------------------------------------------
@pytest.mark.parametrize("k, n", [(0, 10), (3, 10), (10, 10), (17, 40)])
def test_wilson_ci_is_the_wilson_score_interval(k, n):
    np.testing.assert_allclose(wilson_ci(k, n), wilson_interval(k, n), atol=1e-12)
    assert all(math.isnan(x) for x in wilson_ci(0, 0))


def test_paired_success_test_is_the_exact_mcnemar_test():
    a = [True] * 12 + [False] * 3 + [True] * 5
    b = [False] * 12 + [True] * 3 + [True] * 5
    r = paired_success_test(a, b)
    assert (r["a_only"], r["b_only"], r["pairs"]) == (12, 3, 20)
    # Two-sided binomial p of 12 of 15 discordant pairs at 1/2, summed by hand.
    tail = sum(math.comb(15, i) for i in range(12, 16)) / 2**15
    assert r["p_value"] == pytest.approx(2 * tail)
    assert r["rate_difference"] == pytest.approx((17 - 8) / 20)
    assert paired_success_test([True, False], [True, False])["p_value"] == 1.0  # no discordant pair
    with pytest.raises(ValueError, match="same length"):
        paired_success_test([True], [True, False])


def test_paired_speed_ratio_and_its_bootstrap_interval():
    rng = np.random.default_rng(1)
    b = rng.uniform(0.02, 0.04, 30)
    a = 1.5 * b * rng.uniform(0.9, 1.1, 30)
    r = paired_speed_ratio(a, b)
    assert r["ratio"] == pytest.approx(a.mean() / b.mean())
    lo, hi = r["ci"]
    assert lo < r["ratio"] < hi and 1.3 < lo and hi < 1.7
    # The interval is scipy's paired percentile bootstrap of the same statistic.
    ref = st.bootstrap(
        (a, b),
        lambda x, y, axis=-1: x.mean(axis=axis) / y.mean(axis=axis),
        paired=True,
        vectorized=True,
        n_resamples=2000,
        method="percentile",
        rng=np.random.default_rng(0),
    )
    assert (lo, hi) == pytest.approx((ref.confidence_interval.low, ref.confidence_interval.high))
    assert paired_speed_ratio([], [])["ratio"] is None
    assert paired_speed_ratio([0.1], [0.05]) == {"pairs": 1, "ratio": 2.0, "ci": [None, None]}


# --- axes -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("axis", list(ev.AXES))
def test_every_axis_sets_up_an_episode_the_env_accepts(axis):
    a = ev.AXES[axis]
    value = (a.good + a.bad) / 2
    slope, cross, kwargs, options = ev.episode_setup(axis, value, seed=1)
    env = BipedSlopeEnv(**(kwargs or {}))
    _, info = env.reset(seed=1, options=options or {"slope_deg": slope, "cross_slope_deg": cross})
    drawn = info["randomization"]
    if axis == "uphill":
        assert info["slope_deg"] == value
    elif axis == "downhill":
        assert info["slope_deg"] == -value
    elif axis == "cross_slope":
        assert info["cross_slope_deg"] == -value  # odd seed: the other side
    elif axis.startswith("kink"):
        (l0, g0), (_, g1) = info["profile"]
        assert l0 == ev.KINK_AT_M and g1 - g0 == pytest.approx(value if axis == "kink_down_up" else -value)
    elif axis.startswith("friction"):
        assert drawn["friction"] == value
        assert info["slope_deg"] == pytest.approx(0.0 if axis == "friction" else ev.FRICTION_SLOPE_DEG)
    elif axis.startswith("push"):
        j = np.array(drawn["push_impulse"])
        assert np.linalg.norm(j) == pytest.approx(value)
        assert abs(j[1 if axis == "push_lateral" else 0]) == pytest.approx(value)
        assert ev.PUSH_TIME_S[0] <= drawn["push_time"] <= ev.PUSH_TIME_S[1]
    elif axis == "action_latency":
        assert drawn["action_latency"] == round(value)
    elif axis == "mass_scale":
        assert drawn["mass_scale"] == [value] * 5
    elif axis == "com_offset":
        assert np.abs(drawn["com_offset"]).max() <= value


def test_bisection_brackets_a_known_threshold(monkeypatch):
    """With success = (value below a threshold), the bracket closes on the threshold."""
    thresholds = {"uphill": 21.3, "friction": 0.31, "action_latency": 3.0, "push_lateral": 99.0}

    def fake_run_tasks(tasks, seconds, success_distance, **kw):
        out = []
        for _spec, slope, _cross, _seed, kwargs, _options in tasks:
            rand = (kwargs or {}).get("randomization") or {}
            if "friction" in rand:
                ok = rand["friction"][0] > thresholds["friction"]
            elif "action_latency" in rand:
                ok = rand["action_latency"][0] < thresholds["action_latency"]
            elif "push_impulse" in rand:
                ok = True
            else:
                ok = slope < thresholds["uphill"]
            out.append({"success": ok, "fell": not ok, "mean_speed_mps": 0.03})
        return out

    monkeypatch.setattr(ev, "run_tasks", fake_run_tasks)
    res, records = ev.run_envelope(["uphill", "friction", "action_latency", "push_lateral"], halvings=6)
    by = {r["axis"]: r for r in res}
    up = by["uphill"]
    assert up["where"] == "inside"
    assert up["last_pass"]["value"] < 21.3 < up["first_fail"]["value"]
    assert up["first_fail"]["value"] - up["last_pass"]["value"] == pytest.approx(20 / 2**6)
    fr = by["friction"]
    assert fr["first_fail"]["value"] < 0.31 < fr["last_pass"]["value"]
    lat = by["action_latency"]
    assert (lat["last_pass"]["value"], lat["first_fail"]["value"]) == (2.0, 3.0)
    assert by["push_lateral"]["where"].startswith("beyond") and by["push_lateral"]["p50"] is None
    assert all(p["episodes"] == 10 for r in res for p in r["points"])
    assert up["last_pass"]["success_ci"] == list(wilson_ci(10, 10))
    assert {r["axis"] for r in records} == set(by)


def test_envelope_bad_arguments():
    with pytest.raises(UsageError, match="axes must name"):
        ev.run_envelope(["sideways"])
    with pytest.raises(UsageError, match=">= 10"):
        ev.run_envelope(["uphill"], episodes=5)


def test_outcomes_to_cross_is_the_fewest_changed_episodes_that_reverse_the_conclusion():
    from scipy import stats

    from biped_slope_env.eval.stats import outcomes_to_cross

    def p(a, b):
        return stats.binomtest(a, a + b, 0.5).pvalue

    # Significant (p = 0.037): one more pair that only the second policy wins ends it.
    assert p(34, 18) < 0.05 and p(34, 19) >= 0.05 and outcomes_to_cross(34, 18) == 1
    # Not significant (p = 0.093): two more wins of the first policy make it so, one does not.
    assert outcomes_to_cross(16, 7) == 2 and p(17, 7) >= 0.05 and p(18, 7) < 0.05
    assert outcomes_to_cross(71, 10) is None  # more than 20 changes: a conclusion with margin
    assert outcomes_to_cross(0, 0) is not None  # no discordant pair: a few wins make one
