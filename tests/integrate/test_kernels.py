"""The small compiled helpers of integrate/kernels.py against numpy."""
import numpy as np
import pytest

from jkrdem.integrate.kernels import column_bounds


@pytest.mark.parametrize("n", [1, 2, 3, 17, 2000])
def test_column_bounds_equal_numpy_min_and_max(n):
    rng = np.random.default_rng(n)
    x = rng.normal(size=(n, 3)) * [1.0, 1e-3, 1e3]
    x[n // 2] = [-0.0, 0.0, np.inf] if n > 2 else x[n // 2]
    lo, hi = column_bounds(x)
    assert np.array_equal(lo, x.min(axis=0)) and np.array_equal(hi, x.max(axis=0))


def test_column_bounds_of_a_monotone_column():
    x = np.column_stack([np.arange(5.0), -np.arange(5.0), np.full(5, 2.0)])
    lo, hi = column_bounds(x)
    assert lo.tolist() == [0.0, -4.0, 2.0] and hi.tolist() == [4.0, 0.0, 2.0]
