"""eval.stats.cell_speed_ratios: per cell, summed speeds over the reference's, where neither fell."""

import pytest

from biped_slope_env.eval.stats import cell_speed_ratios


def rec(slope, cross, v, fell=False):
    return {"slope_deg": slope, "cross_slope_deg": cross, "mean_speed_mps": v, "fell": fell}


def test_ratios_per_cell_leave_out_the_falls_of_either():
    pairs = [
        (rec(0, 0, 0.2), rec(0, 0, 0.03)),
        (rec(0, 0, 0.1), rec(0, 0, 0.02)),
        (rec(0, 0, 0.9, fell=True), rec(0, 0, 0.03)),  # the policy fell: left out
        (rec(5, 0, 0.2), rec(5, 0, 0.01, fell=True)),  # the reference fell: left out
        (rec(0, 10, 0.12), rec(0, 10, 0.03)),
    ]
    out = cell_speed_ratios(pairs)
    assert list(out) == [(0, 0), (0, 10)]  # (5, 0) has no pair without a fall
    assert out[(0, 0)] == pytest.approx(0.3 / 0.05) and out[(0, 10)] == pytest.approx(4.0)
