"""The planner's collision tests of rectangles against ellipses, convex polygons and walls.

The reference is shapely 2 (GEOS), an independent implementation: an ellipse is bracketed
between an inscribed and a circumscribed polygon of many vertices, so the true distance
lies between shapely's distances to the two; polygons and the workspace are exact in
shapely. Grazing cases are built with a known distance: a rectangle placed beyond the
tangent line of an ellipse point, at a given distance along its normal.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

shapely = pytest.importorskip("shapely", minversion="2.0")
from hypothesis import HealthCheck, assume, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from shapely.geometry import Point, Polygon  # noqa: E402
from shapely.geometry.polygon import orient  # noqa: E402

from motioncone.cases import HUSKY_BODY, PAPER_PUSH  # noqa: E402
from motioncone.planning import EllipticalObstacle  # noqa: E402
from motioncone.planning.collision import (  # noqa: E402
    ELLIPSE_DISTANCE_TOL,
    ConvexPolygon,
    body_rectangle,
    centres_from_poses,
    rectangle_corners,
    rectangle_ellipse_distances,
    rectangle_polygon_distances,
    rectangle_workspace_margins,
    rectangles_clear_of_ellipses,
    rectangles_clear_of_polygons,
    rectangles_inside_workspace,
)
from motioncone.sim import RobotBody  # noqa: E402

#: Vertices of the polygons that bracket an ellipse.
SIDES = 720
#: Metres: floating-point slack of a comparison with GEOS.
FP = 1e-9
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def ellipse_brackets(e: EllipticalObstacle) -> tuple[Polygon, Polygon]:
    """An inscribed and a circumscribed polygon of the ellipse (the unit disc's, mapped)."""
    t = np.linspace(0.0, 2 * np.pi, SIDES, endpoint=False)
    c, s = np.cos(e.theta), np.sin(e.theta)
    out = []
    for grow in (1.0, 1.0 / np.cos(np.pi / SIDES)):
        x, y = grow * e.a * np.cos(t), grow * e.b * np.sin(t)
        out.append(Polygon(np.c_[e.x + c * x - s * y, e.y + s * x + c * y]))
    return out[0], out[1]


def rectangles_as_polygons(centres, headings, half_sizes) -> np.ndarray:
    return shapely.polygons(rectangle_corners(centres, headings, half_sizes))


def reference_corners(centres, headings, half_sizes) -> np.ndarray:
    """Corners built by hand (rotation written out), not by the module under test."""
    centres, headings, half_sizes = np.broadcast_arrays(
        np.asarray(centres, float), np.asarray(headings, float)[..., None],
        np.asarray(half_sizes, float))
    out = []
    for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        lx, ly = sx * half_sizes[..., 0], sy * half_sizes[..., 1]
        c, s = np.cos(headings[..., 0]), np.sin(headings[..., 0])
        out.append(np.stack([centres[..., 0] + c * lx - s * ly,
                             centres[..., 1] + s * lx + c * ly], axis=-1))
    return np.stack(out, axis=-2)


# --- strategies ----------------------------------------------------------------------

coord = st.floats(-3.0, 3.0)
angle = st.floats(-np.pi, np.pi)
size = st.one_of(st.floats(0.0, 1.0), st.sampled_from([0.0, 1e-3, 0.005]))


@st.composite
def ellipses(draw) -> EllipticalObstacle:
    a = draw(st.floats(0.005, 2.0))
    ratio = draw(st.one_of(st.floats(0.05, 1.0), st.sampled_from([1e-3, 0.01, 1.0])))
    return EllipticalObstacle(draw(coord), draw(coord), a, max(a * ratio, 0.003),
                              draw(angle))


@st.composite
def rectangles(draw, n: int = 40) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-3.5, 3.5, (n, 2))
    headings = rng.uniform(-np.pi, np.pi, n)
    half = rng.uniform(0.0, 1.0, (n, 2)) * rng.choice([1.0, 0.01, 0.0], (n, 2),
                                                      p=[0.9, 0.07, 0.03])
    return centres, headings, half


@st.composite
def convex_polygons(draw) -> ConvexPolygon:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    k = draw(st.integers(3, 12))
    scale = draw(st.floats(0.01, 2.0))
    pts = rng.uniform(-1, 1, (k, 2)) * scale * np.array([1.0, draw(st.floats(0.01, 1.0))])
    hull = shapely.MultiPoint(pts + [draw(coord), draw(coord)]).convex_hull
    assume(isinstance(hull, Polygon) and hull.area > 1e-6)
    return ConvexPolygon(np.asarray(orient(hull, 1.0).exterior.coords)[:-1])


# --- geometry against shapely ----------------------------------------------------------

def test_corners_are_the_rotated_rectangle():
    got = rectangle_corners([[1.0, 2.0]], [0.3], [[0.5, 0.2]])
    assert got.shape == (1, 4, 2)
    np.testing.assert_allclose(got, reference_corners([[1.0, 2.0]], [0.3], [[0.5, 0.2]]),
                               atol=1e-15)
    # the third corner is (hx, hy) turned by 0.3 about the centre
    c, s = np.cos(0.3), np.sin(0.3)
    np.testing.assert_allclose(got[0, 2], [1.0 + 0.5 * c - 0.2 * s, 2.0 + 0.5 * s + 0.2 * c])


@SETTINGS
@given(rectangles(), ellipses())
def test_ellipse_overlap_and_distance_agree_with_shapely(rects, e):
    centres, headings, half = rects
    inner, outer = ellipse_brackets(e)
    polys = rectangles_as_polygons(centres, headings, half)
    dist = rectangle_ellipse_distances(centres, headings, half, [e])[:, 0]
    clear = rectangles_clear_of_ellipses(centres, headings, half, [e])
    # the true distance lies between those to the circumscribed and the inscribed polygon
    lo, hi = shapely.distance(polys, outer), shapely.distance(polys, inner)
    assert np.all(dist >= lo - FP), (dist - lo).min()
    assert np.all(dist <= hi + ELLIPSE_DISTANCE_TOL + FP), (dist - hi).max()
    # overlap: a rectangle that meets the inscribed polygon's interior overlaps; one apart
    # from the circumscribed polygon does not
    deep = shapely.area(shapely.intersection(polys, inner)) > 1e-12
    assert not np.any(clear & deep)
    assert np.all(clear[lo > FP])
    assert np.all(dist[~clear] == 0.0)  # 0 exactly where they overlap


@SETTINGS
@given(rectangles(), ellipses(), st.floats(0.0, 0.6))
def test_ellipse_clearance_agrees_with_shapely(rects, e, c):
    centres, headings, half = rects
    inner, outer = ellipse_brackets(e)
    polys = rectangles_as_polygons(centres, headings, half)
    clear = rectangles_clear_of_ellipses(centres, headings, half, [e], clearance=c)
    lo, hi = shapely.distance(polys, outer), shapely.distance(polys, inner)
    assert np.all(clear[lo >= c + ELLIPSE_DISTANCE_TOL])  # surely far enough: clear
    assert not np.any(clear[hi < c - FP])  # surely too near: not clear
    assert not np.any(clear & (shapely.area(shapely.intersection(polys, inner)) > 1e-12))


@SETTINGS
@given(rectangles(), convex_polygons(), st.floats(0.0, 0.6))
def test_polygon_distance_and_clearance_agree_with_shapely(rects, poly, c):
    centres, headings, half = rects
    polys = rectangles_as_polygons(centres, headings, half)
    obstacle = Polygon(poly.vertices)
    sd = rectangle_polygon_distances(centres, headings, half, [poly])[:, 0]
    ref = shapely.distance(polys, obstacle)
    apart = ref > 0.0
    np.testing.assert_allclose(sd[apart], ref[apart], atol=FP)
    overlap = shapely.area(shapely.intersection(polys, obstacle)) > 1e-12
    assert np.all(sd[overlap] < 0.0)
    clear = rectangles_clear_of_polygons(centres, headings, half, [poly], clearance=c)
    assert np.all(clear[ref >= c + FP]) and not np.any(clear[ref < c - FP])
    assert not np.any(clear[overlap])


@SETTINGS
@given(rectangles(), convex_polygons(), convex_polygons(), st.floats(0.0, 0.6))
def test_several_polygons_at_once_agree_with_shapely(rects, p, q, c):
    centres, headings, half = rects
    polys = rectangles_as_polygons(centres, headings, half)
    sd = rectangle_polygon_distances(centres, headings, half, [p, q])
    clear = rectangles_clear_of_polygons(centres, headings, half, [p, q], clearance=c)
    ref = np.stack([shapely.distance(polys, Polygon(o.vertices)) for o in (p, q)], axis=1)
    apart = ref > 0.0
    np.testing.assert_allclose(sd[apart], ref[apart], atol=FP)
    assert np.all(sd[~apart] <= FP)
    near = ref.min(axis=1)
    assert np.all(clear[near >= c + FP]) and not np.any(clear[near < c - FP])


def penetration_depth(a: np.ndarray, b: np.ndarray) -> float:
    """The shortest translation separating two convex polygons: from their Minkowski
    difference (shapely's convex hull of the vertex differences)."""
    hull = shapely.MultiPoint((a[:, None, :] - b[None, :, :]).reshape(-1, 2)).convex_hull
    return float(shapely.distance(hull.exterior, Point(0.0, 0.0)))


@SETTINGS
@given(rectangles(n=10), convex_polygons())
def test_polygon_signed_distance_is_minus_the_penetration_depth(rects, poly):
    centres, headings, half = rects
    # pull each rectangle onto the polygon so that most overlap
    centres = 0.5 * centres + poly.vertices.mean(axis=0)
    sd = rectangle_polygon_distances(centres, headings, half, [poly])[:, 0]
    corners = rectangle_corners(centres, headings, half)
    for k in np.flatnonzero(sd < 0.0):
        assert sd[k] == pytest.approx(-penetration_depth(corners[k], poly.vertices),
                                      abs=1e-9)


@SETTINGS
@given(rectangles(), st.floats(0.0, 0.5))
def test_workspace_agrees_with_shapely(rects, c):
    centres, headings, half = rects
    ws = (-3.0, 3.5, -2.5, 3.0)
    polys = rectangles_as_polygons(centres, headings, half)
    shrunk = shapely.box(ws[0] + c, ws[2] + c, ws[1] - c, ws[3] - c)
    ref = shapely.covers(shrunk, polys)
    got = rectangles_inside_workspace(centres, headings, half, ws, clearance=c)
    # only a corner within rounding of a wall may be decided either way
    margin = rectangle_workspace_margins(centres, headings, half, ws)
    sure = np.abs(margin - c) > FP
    assert np.array_equal(got[sure], ref[sure])
    inside = shapely.covers(shapely.box(ws[0], ws[2], ws[1], ws[3]), polys)
    box = shapely.box(ws[0], ws[2], ws[1], ws[3]).exterior
    np.testing.assert_allclose(margin[inside], shapely.distance(polys[inside], box), atol=FP)
    assert np.all(margin[~inside] < FP)


# --- cases with a known answer ---------------------------------------------------------

def placed_at_distance(e: EllipticalObstacle, phi: float, delta: float, alpha: float,
                       half: tuple[float, float], edge: bool):
    """A rectangle at distance ``delta`` from the ellipse's point at parameter ``phi``.

    The rectangle lies beyond the tangent line there, moved out by ``delta`` along the
    normal: its corner (``edge`` False, the rectangle turned ``alpha`` in [0, pi/2] from
    the normal) or the middle of an edge (``edge`` True) is the nearest point.
    """
    c, s = np.cos(e.theta), np.sin(e.theta)
    px, py = e.a * np.cos(phi), e.b * np.sin(phi)
    nx, ny = np.cos(phi) / e.a, np.sin(phi) / e.b
    norm = np.hypot(nx, ny)
    nx, ny = (c * nx - s * ny) / norm, (s * nx + c * ny) / norm
    p = np.array([e.x + c * px - s * py + delta * nx, e.y + s * px + c * py + delta * ny])
    heading = np.arctan2(ny, nx) - (0.0 if edge else alpha)
    u = np.array([np.cos(heading), np.sin(heading)])
    v = np.array([-u[1], u[0]])
    centre = p + half[0] * u + (0.0 if edge else half[1]) * v
    return centre, heading


@settings(max_examples=300, deadline=None)
@given(ellipses(), st.floats(0.0, 2 * np.pi), st.floats(0.0, 0.8),
       st.floats(0.0, np.pi / 2), st.floats(0.001, 0.6), st.floats(0.001, 0.6),
       st.booleans())
def test_grazing_rectangles_at_a_known_distance(e, phi, delta, alpha, hx, hy, edge):
    centre, heading = placed_at_distance(e, phi, delta, alpha, (hx, hy), edge)
    d = rectangle_ellipse_distances(centre, heading, [hx, hy], [e])[0]
    assert delta - ELLIPSE_DISTANCE_TOL - 1e-12 <= d <= delta + 1e-12
    step = 1e-7  # far above rounding, far below anything the planner tells apart
    if delta > step:
        assert rectangles_clear_of_ellipses(centre, heading, [hx, hy], [e],
                                            clearance=delta - step)
    assert not rectangles_clear_of_ellipses(centre, heading, [hx, hy], [e],
                                            clearance=delta + step)


@settings(max_examples=200, deadline=None)
@given(ellipses(), st.floats(0.0, 2 * np.pi), st.floats(1e-6, 0.05),
       st.floats(0.0, np.pi / 2), st.floats(0.06, 0.6), st.floats(0.06, 0.6))
def test_a_corner_just_inside_overlaps(e, phi, depth, alpha, hx, hy):
    depth = min(depth, 0.5 * e.b)
    centre, heading = placed_at_distance(e, phi, -depth, alpha, (hx, hy), False)
    assert not rectangles_clear_of_ellipses(centre, heading, [hx, hy], [e])
    assert rectangle_ellipse_distances(centre, heading, [hx, hy], [e])[0] == 0.0


def test_touching_is_clear_and_a_hair_closer_is_not():
    e = EllipticalObstacle(0.0, 0.0, 0.5, 0.15)
    # an edge lying on the ellipse's top tangent (y = 0.15): touching, clear at 0
    assert rectangles_clear_of_ellipses([0.0, 0.25], 0.0, [0.3, 0.1], [e])
    assert not rectangles_clear_of_ellipses([0.0, 0.25 - 1e-9], 0.0, [0.3, 0.1], [e])
    square = [[0.5, -0.1], [0.7, -0.1], [0.7, 0.1], [0.5, 0.1]]
    assert rectangles_clear_of_polygons([0.3, 0.0], 0.0, [0.2, 0.1], [square])
    assert not rectangles_clear_of_polygons([0.3 + 1e-9, 0.0], 0.0, [0.2, 0.1], [square])
    assert rectangle_polygon_distances([0.3, 0.0], 0.0, [0.2, 0.1], [square])[0] == 0.0


def test_one_inside_the_other_overlaps():
    e = EllipticalObstacle(1.0, -1.0, 0.8, 0.4, 0.7)
    small, big = [0.05, 0.02], [2.0, 2.0]
    for half in (small, big):  # the rectangle inside the ellipse; the ellipse inside it
        assert not rectangles_clear_of_ellipses([1.0, -1.0], 0.3, half, [e])
        assert rectangle_ellipse_distances([1.0, -1.0], 0.3, half, [e])[0] == 0.0
    poly = ConvexPolygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    for half, depth in ((small, 0.5 + 0.02), (big, 2.5)):
        sd = rectangle_polygon_distances([0.5, 0.5], 0.0, half, [poly])[0]
        assert sd == pytest.approx(-depth)  # the shortest way out of the square
        assert not rectangles_clear_of_polygons([0.5, 0.5], 0.0, half, [poly])


def test_thin_ellipse_beside_a_long_edge():
    # a needle 2 m long, 2 mm thick, 1 cm below a long rectangle: nearest inside the edge
    e = EllipticalObstacle(0.0, 0.0, 1.0, 0.001, 0.0)
    assert rectangle_ellipse_distances([0.0, 0.011 + 0.2], 0.0, [1.5, 0.2],
                                       [e])[0] == pytest.approx(0.01, abs=1e-12)
    # and beyond its tip: the tip is 0.05 from the rectangle's left edge
    d = rectangle_ellipse_distances([1.25, 0.0], 0.0, [0.2, 0.2], [e])[0]
    assert d == pytest.approx(0.05, abs=1e-12)
    assert rectangles_clear_of_ellipses([1.25, 0.0], 0.0, [0.2, 0.2], [e], clearance=0.05 - 1e-6)
    assert not rectangles_clear_of_ellipses([1.25, 0.0], 0.0, [0.2, 0.2], [e],
                                            clearance=0.05 + 1e-6)


def test_the_husky_beside_an_ellipse_collides_where_its_disc_seemed_clear():
    """The Husky's footprint (0.985 m behind the bumper line 0.50 m ahead of the wheel
    axis, 0.67 m wide) with the wheel axis at (0.7707, 0.5233) facing -y: its rear left
    corner is 43 mm inside the ellipse x^2/0.5^2 + y^2/0.15^2 <= 1; the robot's disc of
    radius 0.59 about the wheel axis reaches 31 mm into it."""
    e = EllipticalObstacle(0.0, 0.0, 0.5, 0.15, 0.0)
    pose = np.array([0.7707, 0.5233, -np.pi / 2])
    centre_R, half = body_rectangle(HUSKY_BODY, PAPER_PUSH.d_ro - PAPER_PUSH.depth / 2)
    np.testing.assert_allclose(centre_R, [0.0075, 0.0])
    np.testing.assert_allclose(half, [0.4925, 0.335])
    centre = centres_from_poses(pose, centre_R)
    assert not rectangles_clear_of_ellipses(centre, pose[2], half, [e])
    inner, outer = ellipse_brackets(e)
    body = Polygon(rectangle_corners(centre, pose[2], half))
    corner = Point(0.7707 - 0.335, 0.5233 - 0.50)
    assert inner.contains(corner) and inner.exterior.distance(corner) > 0.042
    assert body.intersection(inner).area > 1e-3
    # the disc: a point with the disc's radius as its clearance
    wheel_axis = pose[:2]
    d = rectangle_ellipse_distances(wheel_axis, 0.0, [0.0, 0.0], [e])[0]
    assert 0.59 - d == pytest.approx(0.59 - outer.exterior.distance(Point(*wheel_axis)),
                                     abs=1e-4)
    assert 0.59 - d > 0.031
    assert not rectangles_clear_of_ellipses(wheel_axis, 0.0, [0.0, 0.0], [e], clearance=0.59)
    # moved 5 cm in x and 5 cm in y, away from the ellipse, the footprint is clear
    assert rectangles_clear_of_ellipses(centre + [0.05, 0.05], pose[2], half, [e])


def test_rotation_sign_matters():
    # a long thin rectangle turned +30 degrees reaches the polygon above its right end;
    # turned -30 degrees it does not
    poly = ConvexPolygon([[0.8, 0.4], [1.0, 0.4], [1.0, 0.6], [0.8, 0.6]])
    e = EllipticalObstacle(0.9, 0.5, 0.1, 0.1)
    turn = np.radians(30.0)
    for h, expect in ((turn, False), (-turn, True)):
        assert rectangles_clear_of_polygons([0.0, 0.0], h, [1.1, 0.01], [poly]) == expect
        assert rectangles_clear_of_ellipses([0.0, 0.0], h, [1.1, 0.01], [e]) == expect


def test_clearance_is_the_distance_kept():
    e = EllipticalObstacle(2.0, 0.0, 1.0, 0.5)
    poly = ConvexPolygon([[1.0, -0.5], [3.0, -0.5], [3.0, 0.5], [1.0, 0.5]])
    for c, expect in ((0.49, True), (0.51, False)):  # both 0.5 from the rectangle
        assert rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [0.5, 0.25], [e], c) == expect
        assert rectangles_clear_of_polygons([0.0, 0.0], 0.0, [0.5, 0.25], [poly], c) == expect
        ws = (-1.0, 1.0, -1.0, 1.0)
        assert rectangles_inside_workspace([0.0, 0.0], 0.0, [0.5, 0.25], ws, c) == expect


# --- batches, shapes and bad input ---------------------------------------------------

@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_batches_equal_a_loop_over_single_rectangles(shape):
    rng = np.random.default_rng(7)
    centres = rng.uniform(-1, 1, (*shape, 2))
    headings = rng.uniform(-np.pi, np.pi, shape)
    half = np.array([0.4, 0.2])
    ells = [EllipticalObstacle(0.5, 0.0, 0.6, 0.2, 0.4), EllipticalObstacle(-1, 1, 0.3, 0.3)]
    polys = [ConvexPolygon([[0, -1], [1, -1], [0.5, -0.3]])]
    ws = (-1.5, 1.5, -1.2, 1.2)
    got = {
        "clear_e": rectangles_clear_of_ellipses(centres, headings, half, ells, 0.1),
        "dist_e": rectangle_ellipse_distances(centres, headings, half, ells),
        "clear_p": rectangles_clear_of_polygons(centres, headings, half, polys, 0.1),
        "dist_p": rectangle_polygon_distances(centres, headings, half, polys),
        "inside": rectangles_inside_workspace(centres, headings, half, ws, 0.1),
        "margin": rectangle_workspace_margins(centres, headings, half, ws),
        "corners": rectangle_corners(centres, headings, half),
    }
    for key in ("clear_e", "clear_p", "inside", "margin"):
        assert got[key].shape == shape
    assert got["dist_e"].shape == (*shape, 2) and got["dist_p"].shape == (*shape, 1)
    assert got["corners"].shape == (*shape, 4, 2)
    for idx in np.ndindex(shape):
        c, h = centres[idx], headings[idx]
        assert got["clear_e"][idx] == rectangles_clear_of_ellipses(c, h, half, ells, 0.1)
        assert np.array_equal(got["dist_e"][idx],
                              rectangle_ellipse_distances(c, h, half, ells))
        assert got["clear_p"][idx] == rectangles_clear_of_polygons(c, h, half, polys, 0.1)
        assert np.array_equal(got["dist_p"][idx],
                              rectangle_polygon_distances(c, h, half, polys))
        assert got["inside"][idx] == rectangles_inside_workspace(c, h, half, ws, 0.1)


def test_the_clear_tests_agree_with_the_distances():
    rng = np.random.default_rng(3)
    centres = rng.uniform(-2, 2, (2000, 2))
    headings = rng.uniform(-np.pi, np.pi, 2000)
    half = [0.4925, 0.335]
    ells = [EllipticalObstacle(0.0, 0.0, 0.5, 0.15), EllipticalObstacle(1, 1, 0.2, 0.6, 1.0)]
    polys = [ConvexPolygon([[-1.5, -1.5], [-0.5, -1.4], [-1.0, -0.6]])]
    d = rectangle_ellipse_distances(centres, headings, half, ells).min(axis=1)
    sd = rectangle_polygon_distances(centres, headings, half, polys)[:, 0]
    for c in (0.05, 0.3):
        assert np.array_equal(rectangles_clear_of_ellipses(centres, headings, half, ells, c),
                              d >= c)
    for c in (0.0, 0.05, 0.3):
        assert np.array_equal(rectangles_clear_of_polygons(centres, headings, half, polys, c),
                              sd >= c)
    # at clearance 0 the ellipse test says overlap exactly where the distance is 0
    clear = rectangles_clear_of_ellipses(centres, headings, half, ells)
    assert np.array_equal(clear, d > 0.0) and 100 < clear.sum() < 1990


def test_centres_from_poses_and_body_rectangle():
    np.testing.assert_allclose(centres_from_poses([[1.0, 2.0, np.pi / 2]], [0.5, 0.1]),
                               [[0.9, 2.5]], atol=1e-15)
    box = centres_from_poses([0.0, 0.0, np.pi], [PAPER_PUSH.d_ro, 0.0])
    np.testing.assert_allclose(box, [-0.66, 0.0], atol=1e-15)
    from motioncone.sim import RobotBody
    with pytest.raises(ValueError, match="body must be a rectangle"):
        body_rectangle(RobotBody.disc(0.3), 0.5)


@pytest.mark.parametrize("call, match", [
    (lambda: rectangles_clear_of_ellipses([np.nan, 0.0], 0.0, [0.1, 0.1], []), "centres"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0, 0.0], 0.0, [0.1, 0.1], []), "centres"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], np.inf, [0.1, 0.1], []), "headings"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [-0.1, 0.1], []), "half_sizes"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [0.1], []), "half_sizes"),
    (lambda: rectangles_clear_of_ellipses(np.zeros((3, 2)), np.zeros(2), [0.1, 0.1], []),
     "broadcast"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [0.1, 0.1], [], -0.1),
     "clearance"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [0.1, 0.1], [object()]),
     r"obstacles\[0\]"),
    (lambda: rectangles_clear_of_ellipses([0.0, 0.0], 0.0, [0.1, 0.1],
                                          EllipticalObstacle(0, 0, 1, 1)), "obstacles"),
    (lambda: rectangle_ellipse_distances([0.0, 0.0], 0.0, [0.1, 0.1], [
        SimpleNamespace(x=0.0, y=0.0, a=0.0, b=1.0, theta=0.0)]), r"obstacles\[0\]\.a"),
    (lambda: rectangle_ellipse_distances([0.0, 0.0], 0.0, [0.1, 0.1], [
        SimpleNamespace(x=0.0, y=np.nan, a=1.0, b=1.0, theta=0.0)]), r"obstacles\[0\]\.y"),
    (lambda: ConvexPolygon([[0, 0], [1, 0]]), "m >= 3"),
    (lambda: ConvexPolygon([[0, 0], [1, 0], [np.nan, 1]]), "vertices"),
    (lambda: ConvexPolygon([[0, 0], [0, 1], [1, 0]]), "got clockwise ones"),
    (lambda: ConvexPolygon([[0, 0], [2, 0], [1, 0.2], [1, 1]]), "convex"),
    (lambda: ConvexPolygon([[0, 0], [1, 0], [1, 0], [0, 1]]), "repeat"),
    (lambda: ConvexPolygon([[0, 0], [1, 0], [2, 0]]), "got vertices on one line"),
    (lambda: ConvexPolygon([[0, 0], [2, 2], [1, 1]]), "got vertices on one line"),
    (lambda: RobotBody.disc(-1.0), "radius must be finite and > 0"),
    (lambda: RobotBody.disc([0.2, 0.3]), "radius must be one number"),
    # a pentagram: every turn left, but two turns in all
    (lambda: ConvexPolygon([[np.cos(a), np.sin(a)] for a in np.arange(5) * 4 * np.pi / 5]),
     "convex"),
    (lambda: rectangles_clear_of_polygons([0.0, 0.0], 0.0, [0.1, 0.1],
                                          [[[0, 0], [0, 1], [1, 0]]]), r"polygons\[0\]"),
    (lambda: rectangles_inside_workspace([0.0, 0.0], 0.0, [0.1, 0.1], (1, -1, -1, 1)),
     "workspace"),
    (lambda: rectangles_inside_workspace([0.0, 0.0], 0.0, [0.1, 0.1], (1, -1, -1)),
     "workspace"),
    (lambda: centres_from_poses([0.0, 0.0], [0.1, 0.0]), "poses"),
])
def test_bad_input_names_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_nothing_to_hit_is_clear():
    assert rectangles_clear_of_ellipses(np.zeros((5, 2)), 0.0, [0.1, 0.1], []).all()
    assert rectangle_polygon_distances(np.zeros((5, 2)), 0.0, [0.1, 0.1], []).shape == (5, 0)


def test_the_benchmark_runs_and_the_module_is_never_wrong():
    import subprocess
    import sys
    from pathlib import Path

    bench = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_collision.py"
    args = ["--poses", "300", "--fcl-poses", "20", "--repeat", "1", "--calls", "5"]
    res = subprocess.run([sys.executable, str(bench), *args], capture_output=True, text=True,
                         timeout=600, cwd=bench.parents[1])
    assert res.returncode == 0, res.stderr
    ours = [line.split() for line in res.stdout.splitlines()
            if line.startswith("motioncone.planning.collision") and len(line.split()) == 5]
    assert len(ours) == 2 and all(row[-2:] == ["0", "0"] for row in ours), res.stdout
