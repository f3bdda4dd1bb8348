"""The NMPC's model of a convex polygon obstacle: its least-area enclosing ellipse.

Checked against closed forms (a square's is its circumscribed circle, a rectangle's the
affine image of it, a triangle's the Steiner circumellipse of area 4 pi / (3 sqrt 3)
times the triangle's), against containment of every vertex, and against another
enclosing ellipse (the circle through the farthest vertex from the centroid, never
smaller than the least one; the ellipse found is within a small fraction of the least).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from motioncone.planning.mpc import enclosing_ellipse
from motioncone.planning.world import PolygonalObstacle


def _inside(e, pts):
    c, s = math.cos(e.theta), math.sin(e.theta)
    d = np.asarray(pts, float) - (e.x, e.y)
    u, v = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    return (u / e.a) ** 2 + (v / e.b) ** 2


def test_a_square_is_held_by_its_circumscribed_circle():
    e = enclosing_ellipse(PolygonalObstacle([[1, 1], [3, 1], [3, 3], [1, 3]]))
    assert (e.x, e.y) == pytest.approx((2.0, 2.0), abs=1e-9)
    assert (e.a, e.b) == pytest.approx((math.sqrt(2), math.sqrt(2)), rel=1e-9)


def test_a_turned_rectangle_is_held_by_the_square_circles_affine_image():
    t = 0.4
    c, s = math.cos(t), math.sin(t)
    corners = [(x * c - y * s + 0.5, x * s + y * c - 1.0)
               for x, y in ((-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5))]
    e = enclosing_ellipse(PolygonalObstacle(corners))
    assert (e.x, e.y) == pytest.approx((0.5, -1.0), abs=1e-9)
    assert sorted((e.a, e.b)) == pytest.approx([0.5 * math.sqrt(2), 2 * math.sqrt(2)],
                                               rel=1e-9)
    long_axis = e.theta if e.a > e.b else e.theta + math.pi / 2
    assert math.sin(long_axis - t) == pytest.approx(0.0, abs=1e-9)


def test_a_triangle_is_held_by_its_steiner_circumellipse():
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]])
    e = enclosing_ellipse(PolygonalObstacle(tri))
    assert (e.x, e.y) == pytest.approx(tuple(tri.mean(axis=0)), abs=1e-9)  # the centroid
    area = 0.5 * 1.0 * 0.8
    assert math.pi * e.a * e.b / area == pytest.approx(4 * math.pi / (3 * math.sqrt(3)),
                                                       rel=1e-9)


@given(st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=3, max_size=12,
                unique=True))
@example([(0.0, 0.0), (0.0, 1e-12), (1.0, 0.0), (1.0, 1.0)])  # two vertices 1e-12 apart
def test_every_vertex_is_inside_and_no_larger_than_a_circle_that_holds_them(points):
    from scipy.spatial import ConvexHull, QhullError

    pts = np.array(points)
    try:
        hull = ConvexHull(pts)
    except QhullError:  # collinear or coincident: no polygon
        return
    if hull.volume < 1e-3:
        return
    poly = pts[hull.vertices]  # counter-clockwise
    edges = np.hypot(*(np.roll(poly, -1, axis=0) - poly).T)
    if edges.min() <= 1e-9:  # vertices a polygon refuses as repeated (its own test)
        return
    e = enclosing_ellipse(PolygonalObstacle(poly))
    assert _inside(e, poly).max() <= 1.0 + 1e-9
    r = np.hypot(*(poly - poly.mean(axis=0)).T).max()
    assert math.pi * e.a * e.b <= math.pi * r * r * (1 + 1e-3)  # near least, at most
    assert math.pi * e.a * e.b >= hull.volume * (1 - 1e-9)  # it holds the polygon


@pytest.mark.parametrize("bad", [object(), PolygonalObstacle([[0, 0], [1, 0], [0, 1]])])
def test_bad_input_is_refused_with_the_parameter_named(bad):
    if isinstance(bad, PolygonalObstacle):
        with pytest.raises(ValueError, match="tolerance"):
            enclosing_ellipse(bad, tolerance=0.0)
    else:
        with pytest.raises(ValueError, match="polygon"):
            enclosing_ellipse(bad)
