"""control.reference: stride phases from a phase-id record, the phase table and its interpolation."""

from __future__ import annotations

import numpy as np
import pytest

from biped_slope_env.control.reference import ReferenceGait, phase_table, step_starts, stride_phase


def _record():
    # START 3 steps, then four steps of SHIFT/LIFT/SWING/LAND with lengths 10, 20, 10, 20 control steps
    ids = [0, 0, 0]
    left = [True] * 3
    for n, lft in zip((10, 20, 10, 20), (True, False, True, False), strict=True):
        part = [1] * (n // 2) + [2] * (n // 4) + [3] * (n - n // 2 - n // 4 - 1) + [4]
        ids += part
        left += [lft] * n
    ids += [1, 1]  # the fifth step starts: the fourth is complete
    left += [True, True]
    return np.array(ids), np.array(left)


def test_steps_start_where_the_gait_enters_shift():
    ids, _ = _record()
    assert step_starts(ids).tolist() == [3, 13, 33, 43, 63]


def test_each_step_is_stretched_onto_its_half_stride():
    ids, left = _record()
    ph = stride_phase(ids, left, skip_steps=1)
    assert np.all(np.isnan(ph[:13])) and np.all(np.isnan(ph[63:]))  # start, first step, unfinished
    np.testing.assert_allclose(ph[13:33], 0.5 + 0.5 * np.arange(20) / 20)  # right swing: [0.5, 1)
    np.testing.assert_allclose(ph[33:43], 0.5 * np.arange(10) / 10)  # left swing: [0, 0.5)
    with pytest.raises(ValueError, match="one length"):
        stride_phase(ids, left[:-1])


def test_phase_table_averages_each_bin_and_needs_every_bin():
    phase = np.array([0.05, 0.1, 0.3, 0.6, 0.9, np.nan])
    q = np.array([[1.0], [3.0], [5.0], [7.0], [9.0], [100.0]])
    np.testing.assert_allclose(phase_table(phase, q, 2), [[3.0], [8.0]])  # NaN phase left out
    with pytest.raises(ValueError, match=r"bins \[1\]"):
        phase_table(phase[:3], q[:3], 2)


def test_offsets_interpolate_periodically_between_bin_centres(tmp_path):
    ref = ReferenceGait(np.array([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0], [6.0, 7.0]]), {"gait": "x"})
    np.testing.assert_allclose(ref.offsets(0.125), [0.0, 1.0])  # bin 0's centre
    np.testing.assert_allclose(ref.offsets(0.25), [1.0, 2.0])  # halfway to bin 1
    np.testing.assert_allclose(ref.offsets(0.0), [3.0, 4.0])  # between the last bin and the first
    np.testing.assert_allclose(ref.offsets(1.125), ref.offsets(0.125))
    ref.save(tmp_path / "r.npz")
    back = ReferenceGait.load(tmp_path / "r.npz")
    assert np.array_equal(back.table, ref.table) and back.meta == {"gait": "x"}
    with pytest.raises(ValueError, match="finite"):
        ReferenceGait(np.array([[np.nan, 0.0], [0.0, 0.0]]))
