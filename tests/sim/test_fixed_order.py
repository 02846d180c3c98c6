"""sim.fixed_order: results that do not depend on how the values are laid out or batched."""

import math

import numpy as np
import pytest

from biped_slope_env.sim import fixed_order


@pytest.mark.parametrize("n", [1, 2, 3, 7, 8, 16, 17, 64, 1000])
@pytest.mark.parametrize("where", [0, -1])
def test_the_minimum_of_signed_zeros_is_plus_zero_in_every_layout(n, where):
    values = np.linspace(0.01, 0.5, n)
    values[where] = -0.0
    values[(where + 1) % n] = 0.0 if n > 1 else values[(where + 1) % n]
    for layout in (values, values[::-1], list(values), np.ascontiguousarray(values[::-1])):
        m = fixed_order.minimum(layout)
        assert m == 0.0 and math.copysign(1.0, m) == 1.0


def test_the_minimum_is_the_least_value_otherwise():
    rng = np.random.default_rng(0)
    values = rng.normal(size=101)
    assert fixed_order.minimum(values) == values.min()
    assert fixed_order.minimum([-3e-9, 1.0]) == -3e-9


def test_the_mean_and_matmul_agree_with_numpy_to_rounding():
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(5, 7)), rng.normal(size=(7, 3))
    assert np.allclose(fixed_order.matmul(a, b), a @ b, rtol=1e-13, atol=1e-13)
    assert math.isclose(fixed_order.mean(list(a.ravel())), float(np.mean(a)), rel_tol=1e-13)
    with pytest.raises(ValueError, match="matmul needs"):
        fixed_order.matmul(a, a)
