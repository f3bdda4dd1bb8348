"""The bracketed root finders on functions whose roots are known in closed form.

The batched and the scalar kernels return brackets of the asked width around the root,
with the end that keeps ``f >= 0`` first, the same as each other; the yes/no bisection
returns the last point where its predicate holds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from motioncone.numerics import bisect_last_true, bracket_root, bracket_root_scalar


def test_batched_roots_of_cubics_and_a_kink():
    roots = np.array([-0.7, 0.1, 0.5, 1.2, 3.0])

    def f(x, i):  # decreasing through the root: a cubic, and |x - r| kinks for the last
        r = roots[i]
        return np.where(i == 4, -(x - r) * np.abs(x - r) * 10.0, -(x - r) ** 3 - (x - r))

    lo, hi = np.full(5, -2.0), np.full(5, 4.0)
    inner, outer = bracket_root(f, lo, hi, f(lo, np.arange(5)), f(hi, np.arange(5)), 1e-13)
    assert np.all(np.abs(outer - inner) <= 1e-13)
    assert np.all(f(inner, np.arange(5)) >= 0) and np.all(f(outer, np.arange(5)) < 0)
    np.testing.assert_allclose(inner, roots, atol=1e-13)


def test_scalar_kernel_takes_the_batched_steps():
    for r in (-0.3, 0.0, 0.77, 1.9):
        def g(x, r=r):
            return math.atan(r - x)

        a, b = bracket_root_scalar(g, -1.0, 2.5, g(-1.0), g(2.5), 1e-14)
        assert abs(a - r) <= 1e-14 and g(a) >= 0 > g(b)
        lo, hi = bracket_root(lambda x, i, r=r: np.arctan(r - x), np.array([-1.0]),
                              np.array([2.5]), np.array([g(-1.0)]), np.array([g(2.5)]), 1e-14)
        assert abs(float(lo[0]) - r) <= 1e-14


def test_a_bracket_given_from_the_right_is_kept_in_order():
    inner, outer = bracket_root(lambda x, i: x - 1.0, np.array([3.0]), np.array([0.0]),
                                np.array([2.0]), np.array([-1.0]), 1e-12)
    assert inner[0] >= 1.0 > outer[0] and inner[0] - 1.0 <= 1e-12


@pytest.mark.parametrize("edge", [0.0, 0.25, math.sqrt(2.0), 7.5])
def test_bisection_returns_the_last_true_point(edge):
    x = bisect_last_true(lambda t: t <= edge, 0.0, 10.0, 1e-10)
    assert x <= edge and edge - x <= 1e-10
