"""The per-step kernels take a column of N rows wherever they take a float, and give each row the bits of
the float call: what a batched step (the env's work as array code over N envs) relies on."""

import math

import numpy as np

from biped_slope_env.model import motor
from biped_slope_env.sim.accessors import cop_of_sums, cop_xy, dot3, load_sums, slope_rotation

N = 64


def _columns(a: np.ndarray) -> list[np.ndarray]:
    return [a[:, j] for j in range(a.shape[1])]


def test_the_cop_of_rows_is_the_cop_of_each_row_bit_for_bit():
    rng = np.random.default_rng(0)
    f = rng.uniform(0.0, 20.0, (N, 8))
    f[::7] = 0.0  # unloaded rows (in flight)
    f[3, :7] = 0.0  # one loaded cell
    p = rng.uniform(-0.3, 0.3, (N, 24))
    ankles = rng.uniform(-0.2, 0.2, (N, 6))
    r = np.array(
        [slope_rotation(math.radians(s), math.radians(c)).ravel() for s, c in rng.uniform(-20, 20, (N, 2))]
    )
    f_all, x, y, z = load_sums(_columns(f), _columns(p))
    loaded = f_all > 1e-9
    cx, cy = cop_of_sums(np.where(loaded, f_all, 1.0), x, y, z, _columns(ankles), _columns(r))
    for i in range(N):
        want = cop_xy(f[i].tolist(), tuple(p[i].tolist()), tuple(ankles[i].tolist()), r[i].tolist())
        if not loaded[i]:
            assert math.isnan(want[0]) and math.isnan(want[1])
        else:
            assert (cx[i], cy[i]) == want  # the same bits
    assert loaded.sum() == N - len(range(0, N, 7))


def test_heat_of_rows_is_heat_of_each_motor_bit_for_bit():
    rng = np.random.default_rng(1)
    thermal = motor.WindingThermalModel(6, 0.01)
    tw, th = rng.uniform(25.0, 120.0, (N, 6)), rng.uniform(25.0, 80.0, (N, 6))
    current = rng.uniform(-3.0, 3.0, (N, 6))
    rows_w, rows_h = thermal.advance(tw, th, current)
    for i in range(N):
        thermal.reset(tw[i].tolist(), th[i].tolist())
        assert thermal.step(current[i].tolist()) == rows_w[i].tolist()
        assert thermal.housing == rows_h[i].tolist()
    assert not np.array_equal(rows_w, tw)  # it did advance


def test_dot3_of_rows():
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(N, 3)), rng.normal(size=(N, 3))
    rows = dot3(_columns(a), _columns(b))
    assert rows.tolist() == [dot3(a[i].tolist(), b[i].tolist()) for i in range(N)]
