"""The golden-file mechanism: versions stored, a mismatch reported as one-line skip, not an array dump."""

from __future__ import annotations

import json

import golden
import numpy as np
import pytest


def test_roundtrip_on_the_recording_releases(tmp_path):
    path = tmp_path / "ref.npz"
    golden.save(path, {"a/obs": np.arange(3.0)})
    data = golden.load(path, "python record.py")
    assert set(data) == {"a/obs"}
    np.testing.assert_array_equal(data["a/obs"], np.arange(3.0))


def test_other_releases_skip_naming_both_sets_of_versions(tmp_path):
    path = tmp_path / "ref.npz"
    np.savez(path, x=np.zeros(2), **{golden.VERSIONS_KEY: json.dumps({"mujoco": "0.0.1", "numpy": "1.0"})})
    with pytest.raises(pytest.skip.Exception) as e:
        golden.load(path, "python record.py")
    msg = str(e.value)
    assert "mujoco 0.0.1" in msg and "numpy 1.0" in msg
    here = golden.versions()
    assert f"mujoco {here['mujoco']}" in msg and f"numpy {here['numpy']}" in msg
    assert "python record.py" in msg and "\n" not in msg


def test_first_difference_is_one_line():
    a, b = np.zeros((50, 4)), np.zeros((50, 4))
    b[7, 2] = 1e-9
    line = golden.first_difference(a, b)
    assert "1 of 200" in line and "(7, 2)" in line and "\n" not in line
    assert golden.first_difference(a, a) == "equal"
    assert "shape" in golden.first_difference(a, b[:3])
    nan = np.array([np.nan, 1.0])
    assert golden.first_difference(nan, nan.copy()) == "equal"
