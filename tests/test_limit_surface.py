"""Ellipsoidal limit surfaces: gamma of rectangles, discs, polygons and point sets against
quadrature and sampling (symmetry, scaling, translation invariance, the weighted
centroid, batches), the twist-wrench round trip of the normality rule, bad input.
"""

import numpy as np
import pytest
from scipy import integrate

from motioncone import (
    EllipsoidalLimitSurface,
    gamma_disc,
    gamma_from_points,
    gamma_polygon,
    gamma_rectangle,
)


def _gamma_by_quadrature(depth, width):
    a, b = depth / 2, width / 2
    # one quadrant (the kink of |r| sits at its corner), times four
    quarter, _ = integrate.dblquad(lambda y, x: np.hypot(x, y), 0, a, 0, b, epsrel=1e-12)
    return depth * width / (4 * quarter)


@pytest.mark.parametrize("depth,width", [(0.32, 0.48), (1.0, 1.0), (0.05, 1.0), (2.0, 0.1)])
def test_rectangle_closed_form_matches_quadrature(depth, width):
    np.testing.assert_allclose(gamma_rectangle(depth, width), _gamma_by_quadrature(depth, width),
                               rtol=1e-9)


def test_rectangle_is_symmetric_and_scales():
    assert gamma_rectangle(0.3, 0.7) == pytest.approx(float(gamma_rectangle(0.7, 0.3)), rel=1e-14)
    np.testing.assert_allclose(gamma_rectangle(0.6, 1.4), gamma_rectangle(0.3, 0.7) / 2, rtol=1e-14)


def test_disc_matches_quadrature_and_polygon_limit():
    r = 0.4
    integral, _ = integrate.dblquad(lambda rho, phi: rho * rho, 0, 2 * np.pi, 0, r)
    assert float(gamma_disc(r)) == pytest.approx(np.pi * r**2 / integral, rel=1e-10)
    ang = np.linspace(0, 2 * np.pi, 2001)[:-1]
    poly = r * np.c_[np.cos(ang), np.sin(ang)]
    assert gamma_polygon(poly) == pytest.approx(float(gamma_disc(r)), rel=1e-5)


def test_polygon_equals_rectangle_and_is_translation_invariant():
    rect = np.array([(0, 0), (0.32, 0), (0.32, 0.48), (0, 0.48)]) + [5.0, -3.0]
    assert gamma_polygon(rect) == pytest.approx(float(gamma_rectangle(0.32, 0.48)), rel=1e-12)
    assert gamma_polygon(rect[::-1]) == pytest.approx(gamma_polygon(rect), rel=1e-14)


def test_notched_polygon_against_sampling():
    # non-convex: the 2 x 2 square with a notch to (1, 0.2); an independent midpoint grid,
    # masked by matplotlib's point-in-polygon test
    from matplotlib.path import Path

    notched = np.array([(0, 0), (2, 0), (1, 0.2), (2, 2), (0, 2)], float)
    n = 1500
    g = (np.arange(n) + 0.5) / n * 2
    pts = np.stack(np.meshgrid(g, g), -1).reshape(-1, 2)
    pts = pts[Path(notched).contains_points(pts)]
    assert gamma_polygon(notched) == pytest.approx(float(gamma_from_points(pts)), rel=1e-4)
    assert gamma_polygon(notched[::-1]) == pytest.approx(gamma_polygon(notched), rel=1e-13)


def test_polygon_triangle_against_sampling():
    tri = np.array([(0.0, 0.0), (0.5, 0.0), (0.1, 0.3)])
    # midpoint rule on a fine grid, masked to the triangle
    n = 2000
    x = (np.arange(n) + 0.5) / n * 0.5
    y = (np.arange(n) + 0.5) / n * 0.3
    pts = np.stack(np.meshgrid(x, y), -1).reshape(-1, 2)
    e = np.roll(tri, -1, axis=0) - tri
    side = [(pts[:, 1] - tri[k, 1]) * e[k, 0] - (pts[:, 0] - tri[k, 0]) * e[k, 1]
            for k in range(3)]
    pts = pts[np.all(np.array(side) >= 0, axis=0)]
    assert gamma_polygon(tri) == pytest.approx(float(gamma_from_points(pts)), rel=1e-3)


def test_points_grid_converges_to_rectangle():
    n = 400
    x = (np.arange(n) + 0.5) / n * 0.32 - 0.16
    y = (np.arange(n) + 0.5) / n * 0.48 - 0.24
    pts = np.stack(np.meshgrid(x, y), -1).reshape(-1, 2)
    assert float(gamma_from_points(pts)) == pytest.approx(float(gamma_rectangle(0.32, 0.48)),
                                                        rel=1e-4)


def test_points_use_weighted_centroid():
    # two loads, 1 and 3, one metre apart: the centre of friction is 0.75 m from the first
    g = gamma_from_points([(0.0, 0.0), (1.0, 0.0)], [1.0, 3.0])
    assert float(g) == pytest.approx(4.0 / (1 * 0.75 + 3 * 0.25))


def test_points_batch():
    pts = np.random.default_rng(0).normal(size=(3, 5, 10, 2))
    g = gamma_from_points(pts)
    assert g.shape == (3, 5)
    assert float(g[1, 2]) == pytest.approx(float(gamma_from_points(pts[1, 2])))


def test_limit_surface_normality_round_trip():
    ls = EllipsoidalLimitSurface(gamma=5.0, mu_g=0.4, normal_force=20.0)
    rng = np.random.default_rng(2)
    w = rng.normal(size=(50, 3))
    t = ls.twist_from_wrench(w)
    back = ls.wrench_from_twist(t)
    # back lies on the surface and is parallel to w
    h = ls.matrix
    np.testing.assert_allclose(np.einsum("ni,ij,nj->n", back, h, back), 1.0)
    np.testing.assert_allclose(np.cross(back, w), 0.0, atol=1e-12)
    assert np.all(np.einsum("ni,ni->n", back, w) > 0)
    assert float(ls.max_torque) == pytest.approx(0.4 * 20.0 / 5.0)


def test_bad_limit_surface_inputs():
    with pytest.raises(ValueError, match="gamma must be finite and > 0"):
        EllipsoidalLimitSurface(gamma=0.0)
    with pytest.raises(ValueError, match="vertices must describe a simple polygon"):
        gamma_polygon([(0, 0), (2, 0), (0, 2), (1, 2)])  # a lopsided bow tie
    with pytest.raises(ValueError, match="non-zero area"):
        gamma_polygon([(0, 0), (1, 1), (2, 2)])
    with pytest.raises(ValueError, match="weights must be"):
        gamma_from_points([(0, 0), (1, 0)], [-1.0, 1.0])
    with pytest.raises(ValueError, match="centre of friction"):
        gamma_from_points([(1.0, 1.0)])
    with pytest.raises(ValueError, match="width must be finite and > 0"):
        gamma_rectangle(0.3, -1.0)
