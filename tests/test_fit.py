"""playground fit's search against a known minimum, and compare's block size."""

import numpy as np
import pytest

from playground.compare import block_means
from playground.fit import nelder_mead


def test_nelder_mead_finds_a_quadratic_minimum_inside_its_box():
    centre = np.array([0.3, 0.7, 0.2])
    weights = np.array([1.0, 4.0, 0.5])
    f = lambda x: float(np.sum(weights * (x - centre) ** 2))  # noqa: E731
    x, fx = nelder_mead(f, [0.45, 0.55, 0.5], [0, 0, 0], [1, 1, 1], trials=200)
    # Measured: within 5e-9 of the minimum; with the worst point reflected back onto itself
    # (centre - (centre - worst), the nearest wrong code) 0.30 off, f = 0.068.
    np.testing.assert_allclose(x, centre, atol=0.01)
    assert fx < 1e-4


def test_nelder_mead_stays_in_its_box():
    f = lambda x: float(np.sum((x - 2.0) ** 2))  # noqa: E731  (the minimum outside, at 2)
    x, _ = nelder_mead(f, [0.5, 0.5], [0, 0], [1, 1], trials=80)
    np.testing.assert_allclose(x, [1.0, 1.0], atol=0.01)  # the box's nearest corner


def test_block_means_of_another_block_size_against_loops():
    a = np.random.default_rng(3).uniform(size=(20, 28))
    got = block_means(a, 8)
    want = np.array([[a[8 * i:8 * i + 8, 8 * j:8 * j + 8].mean() for j in range(3)] for i in range(2)])
    np.testing.assert_allclose(got, want, rtol=1e-12)
    assert got.shape == (2, 3)  # the partial tiles at the edges are dropped
