"""Pressure distributions: footprint checks, polygons, single supports, zero twists, properties.

Every expected value comes from outside the code under test: closed forms, a midpoint
grid over the rectangles an L shape is made of, matplotlib's point-in-polygon test, or a
physical invariant of the limit surface (maximum dissipation, force and torque bounds).
"""

import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from matplotlib.path import Path

from motioncone import (
    EllipsoidalLimitSurface,
    ExactLimitSurface,
    PressureDistribution,
    gamma_from_points,
    gamma_polygon,
    gamma_rectangle,
)
from motioncone.exact_limit_surface import rectangle_wrench_from_twist
from motioncone.limit_surface import simple_polygon
from motioncone.pressure import _ear_clip

FAST = settings(max_examples=60, deadline=None)
finite = dict(allow_nan=False, allow_infinity=False)

# An L: the 0.4 m square centred at the origin without its top-right quarter.
ELL = np.array([(-0.2, -0.2), (0.2, -0.2), (0.2, 0.0), (0.0, 0.0), (0.0, 0.2), (-0.2, 0.2)])


def _ell_grid(n=1000):
    """Midpoint grid over the two rectangles of ELL: the bar y < 0 and the leg x < 0, y > 0."""
    h = 0.4 / n
    g = -0.2 + (np.arange(n) + 0.5) * h
    bar = np.stack(np.meshgrid(g, g[: n // 2], indexing="ij"), -1).reshape(-1, 2)
    leg = np.stack(np.meshgrid(g[: n // 2], g[n // 2:], indexing="ij"), -1).reshape(-1, 2)
    return np.vstack([bar, leg]), h * h


def _star(radii, phase=0.0):
    """A star-shaped polygon (simple, convex or not): radius r_k at equally spaced angles."""
    ang = phase + 2 * np.pi * np.arange(len(radii)) / len(radii)
    return np.c_[radii * np.cos(ang), radii * np.sin(ang)]


# ------------------------------------------------------------------------- footprint check


def test_points_outside_the_footprint_are_rejected_with_the_point_and_the_footprint():
    with pytest.raises(ValueError, match=r"points must lie in the footprint .*0\.2.*0\.15.*"
                                         r"got point 1 at \(0\.3, 0\.0\)"):
        PressureDistribution.point_supports([(0.1, 0.1), (0.3, 0.0)], [1, 1], depth=0.4,
                                            width=0.3)
    with pytest.raises(ValueError, match=r"points must lie in the footprint.*\(0\.0, -0\.16\)"):
        PressureDistribution.point_supports([(0.0, -0.16)], [1], depth=0.4, width=0.3)
    # on the boundary, and within the relative slack of 1e-12, is inside
    corner = PressureDistribution.point_supports([(0.2, -0.15), (-0.2 * (1 + 1e-13), 0.15)],
                                                 [1, 1], depth=0.4, width=0.3)
    assert corner.points.shape == (2, 2)
    with pytest.raises(ValueError, match="points must lie in the footprint"):
        PressureDistribution.point_supports([(0.2 * (1 + 1e-9), 0.0)], [1], depth=0.4, width=0.3)
    with pytest.raises(ValueError, match=r"depth must be a scalar, got shape \(2,\)"):
        PressureDistribution(np.zeros((1, 2)), np.ones(1), np.array([0.1, 0.2]), 0.3)


def test_every_constructor_keeps_its_samples_in_its_footprint():
    dists = [
        PressureDistribution.uniform_rectangle_of(0.32, 0.48, resolution=8),
        PressureDistribution.uniform_disc(0.25, resolution=8),
        PressureDistribution.uniform_polygon(ELL, resolution=4),
        # off-centre polygon: the footprint is the smallest centred box that holds it
        PressureDistribution.uniform_polygon([(-0.2, -0.1), (0.2, -0.15), (0.1, 0.2),
                                              (-0.2, 0.1)], resolution=4),
        PressureDistribution.from_density(lambda x, y: 1 + x, 0.32, 0.48, resolution=8),
    ]
    for d in dists:
        assert np.all(np.abs(d.points) <= np.array([d.depth, d.width]) / 2 * (1 + 1e-12))
    assert (dists[1].depth, dists[1].width) == (0.5, 0.5)
    assert (dists[3].depth, dists[3].width) == (0.4, 0.4)


# -------------------------------------------------------------------------------- polygons


def test_ell_polygon_against_a_midpoint_grid_over_its_two_rectangles():
    pts, cell = _ell_grid()
    c = pts.mean(axis=0)
    assert len(pts) * cell == pytest.approx(0.12, rel=1e-12)  # 0.16 - 0.04
    np.testing.assert_allclose(c, [-1 / 30, -1 / 30], atol=1e-12)
    gamma_grid = 1.0 / np.linalg.norm(pts - c, axis=1).mean()
    assert gamma_polygon(ELL) == pytest.approx(gamma_grid, rel=1e-6)
    p = PressureDistribution.uniform_polygon(ELL)
    np.testing.assert_allclose(p.centre, c, atol=1e-12)


def test_the_signed_edge_sum_is_exact_for_a_non_convex_polygon_about_any_origin():
    from motioncone.limit_surface import _polygon_integral

    pts, cell = _ell_grid()
    # inside, in the notch (outside the polygon), on a vertex, and far away
    for origin in [(-0.1, -0.1), (0.1, 0.1), (0.0, 0.0), (5.0, -3.0)]:
        expected = np.linalg.norm(pts - origin, axis=1).sum() * cell
        for v in (ELL, ELL[::-1]):
            area, integral = _polygon_integral(v - origin)
            sign = 1.0 if v is ELL else -1.0  # both carry the orientation's sign
            assert area == pytest.approx(sign * 0.12, rel=1e-12)
            assert integral == pytest.approx(sign * expected, rel=1e-6)


def test_ell_gamma_does_not_depend_on_the_starting_vertex_or_orientation():
    ref = gamma_polygon(ELL)
    for k in range(len(ELL)):
        v = np.roll(ELL, k, axis=0)
        assert gamma_polygon(v) == pytest.approx(ref, rel=1e-13)
        assert gamma_polygon(v[::-1]) == pytest.approx(ref, rel=1e-13)
        # the quadrature triangulates differently from each start: same limit
        for w in (v, v[::-1]):
            assert PressureDistribution.uniform_polygon(w, 24).gamma == pytest.approx(ref,
                                                                                    rel=5e-4)


def test_uniform_polygon_gamma_converges_to_gamma_polygon_at_rate_h2():
    ref = gamma_polygon(ELL)
    errs = [abs(PressureDistribution.uniform_polygon(ELL, n).gamma / ref - 1) for n in (12, 24, 48)]
    assert errs[2] < 1e-4
    assert errs[0] / errs[1] > 3.0 and errs[1] / errs[2] > 3.0


def test_collinear_and_repeated_vertices_change_nothing():
    sq = [(-0.16, -0.24), (0.0, -0.24), (0.16, -0.24), (0.16, 0.1), (0.16, 0.24),
          (0.16, 0.24), (-0.16, 0.24), (-0.16, -0.24)]  # collinear, repeated, closing copy
    assert gamma_polygon(sq) == pytest.approx(float(gamma_rectangle(0.32, 0.48)), rel=1e-12)
    p = PressureDistribution.uniform_polygon(sq, 16)
    assert (p.depth, p.width) == (0.32, 0.48)
    assert p.gamma == pytest.approx(float(gamma_rectangle(0.32, 0.48)), rel=2e-3)
    assert len(simple_polygon(sq)) == 4


@pytest.mark.parametrize("vertices, match", [
    ([(0, 0), (1, 1), (1, 0), (0, 1)], "non-zero area"),  # a symmetric bow tie: area 0
    ([(0, 0), (2, 0), (2, 2), (1, -1), (0, 2)], "simple polygon.*that meet"),  # crossing
    ([(0, 0), (2, 0), (2, 2), (1, 0), (0, 2)], "simple polygon.*that meet"),  # vertex on edge
    ([(0, 0), (2, 0), (1, 0), (1, 1)], "simple polygon.*doubles back"),  # a spike
    ([(0, 0), (3, 0), (3, 1), (1, 1), (1, 0), (2, 0), (2, 2), (0, 2)], "simple polygon"),
    ([(0, 0), (1, 1), (2, 2)], "non-zero area"),  # collinear
    ([(0.1, 0.1)] * 4, "non-zero area"),  # one point
    ([(0, 0), (1, 0)], r"shape \(n, 2\) with n >= 3"),
])
def test_bad_polygons_are_rejected_naming_vertices(vertices, match):
    with pytest.raises(ValueError, match="vertices must .*" + match):
        gamma_polygon(vertices)
    with pytest.raises(ValueError, match="vertices must"):
        PressureDistribution.uniform_polygon(vertices)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.2, 1.0, **finite), min_size=3, max_size=12),
       st.floats(0.0, 2 * np.pi, **finite), st.floats(0.02, 0.2, **finite))
def test_star_polygons_against_matplotlib_point_in_polygon(radii, phase, size):
    poly = size * _star(np.array(radii), phase)
    area = 0.5 * abs(np.sum(poly[:, 0] * np.roll(poly[:, 1], -1)
                            - np.roll(poly[:, 0], -1) * poly[:, 1]))
    assume(area > 1e-3 * size**2)
    tri = _ear_clip(simple_polygon(poly))
    assert tri.shape == (len(simple_polygon(poly)) - 2, 3, 2)
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    t_area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    assert np.all(t_area > 0) and t_area.sum() == pytest.approx(area, rel=1e-9)
    # every sample of the triangulation lies in the polygon (no triangle outside it)
    p = PressureDistribution.uniform_polygon(poly, 6)
    assert Path(poly).contains_points(p.points).all()
    # gamma against a masked midpoint grid (independent of the triangulation)
    n = 300
    g = (np.arange(n) + 0.5) / n * 2 - 1
    grid = size * np.stack(np.meshgrid(g, g), -1).reshape(-1, 2)
    grid = grid[Path(poly).contains_points(grid)]
    gg = 1.0 / np.linalg.norm(grid - grid.mean(axis=0), axis=1).mean()
    assert gamma_polygon(poly) == pytest.approx(gg, rel=1e-2)
    assert PressureDistribution.uniform_polygon(poly, 24).gamma == pytest.approx(
        gamma_polygon(poly), rel=2e-3)


# ------------------------------------------------------------------------- single support


@pytest.mark.parametrize("dist", [
    PressureDistribution.point_supports([(0.05, -0.1)], [1], depth=0.32, width=0.48),
    PressureDistribution.point_supports([(-0.1, 0.0), (0.05, -0.1), (0.1, 0.2)], [0, 2, 0],
                                        depth=0.32, width=0.48),
], ids=["one point", "loads on one point"])
def test_a_single_support_is_warning_free_and_gets_the_subgradient_answer(dist):
    ls = ExactLimitSurface(dist, mu_g=0.5, normal_force=20.0)  # mu_g N = 10
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert dist.mean_radius == 0.0 and dist.gamma == np.inf
        # translation: the full force along it, no torque about the support
        w = ls.wrench_from_twist([[3.0, 0.0, 0.0], [0.0, -1.0, 0.0], [1.0, 1.0, 0.0]])
        np.testing.assert_allclose(w, [[10, 0, 0], [0, -10, 0], [10 / 2**0.5, 10 / 2**0.5, 0]],
                                   atol=1e-12)
        # rotation about it: every force of the disc |f| <= 10 dissipates nothing; its
        # centre, 0, is the answer
        np.testing.assert_allclose(ls.wrench_from_twist([[0.0, 0.0, 2.0], [0, 0, -1]]), 0.0,
                                   atol=0.0)
        # rotation about another centre: the support slides along v(0) = (v_x, v_y)
        w = ls.wrench_from_twist([0.3, -0.4, 5.0])
        np.testing.assert_allclose(w, [6.0, -8.0, 0.0], atol=1e-12)


# ------------------------------------------------------------------------------ zero twist

ZERO_TWIST = r"t_O must be a non-zero twist, got \(0, 0, 0\)"


@pytest.mark.parametrize("dist", [
    PressureDistribution.uniform_rectangle_of(0.32, 0.48),
    PressureDistribution.uniform_disc(0.2, resolution=8),
    PressureDistribution.uniform_polygon(ELL, resolution=4),
    PressureDistribution.point_supports([(0.1, 0.1), (-0.1, 0.05)], [1, 2], depth=0.32,
                                        width=0.48),
    PressureDistribution.from_density(lambda x, y: 1 + x, 0.32, 0.48, resolution=8),
], ids=["rect", "disc", "polygon", "legs", "density"])
def test_a_zero_twist_is_rejected_by_every_limit_surface(dist):
    ls = ExactLimitSurface(dist)
    with pytest.raises(ValueError, match=ZERO_TWIST):
        ls.wrench_from_twist([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=ZERO_TWIST):
        ls.wrench_from_twist([[1.0, 0.0, 0.0], [0.0, -0.0, 0.0]])  # one zero row in a batch
    with pytest.raises(ValueError, match=ZERO_TWIST):
        EllipsoidalLimitSurface(dist.gamma).wrench_from_twist([0, 0, 0])


def test_rectangle_wrench_rejects_a_zero_twist():
    with pytest.raises(ValueError, match=ZERO_TWIST):
        rectangle_wrench_from_twist([[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]], 0.16, 0.24)


# ----------------------------------------------------------------------------- properties

# on a grid of 1e-3: zero, repeated and symmetric values are likely, subnormal ones impossible
coords = st.integers(-1000, 1000).map(lambda k: k / 1000)


@st.composite
def point_supports(draw, max_points=6):
    """Supports inside a random footprint, with degenerate cases: one point, repeated or
    collinear points, zero loads."""
    depth = draw(st.floats(0.05, 2.0, **finite))
    width = draw(st.floats(0.05, 2.0, **finite))
    n = draw(st.integers(1, max_points))
    pts = np.array([(draw(coords) * depth / 2, draw(coords) * width / 2) for _ in range(n)])
    if n > 1 and draw(st.booleans()):
        pts[-1] = pts[0]  # a repeated support
    if n > 2 and draw(st.booleans()):
        pts[:, 1] = pts[0, 1]  # all on one line
    loads = np.array(draw(st.lists(st.sampled_from([0.0, 0.5, 1.0, 3.0, 10.0]),
                                   min_size=n, max_size=n)))
    assume(loads.sum() > 0)
    return PressureDistribution.point_supports(pts, loads, depth=depth, width=width), loads


@st.composite
def distributions(draw):
    """Any distribution: point supports, or a coarse rule of each constructor."""
    kind = draw(st.sampled_from(["points", "points", "rect", "disc", "polygon", "density"]))
    d = draw(st.floats(0.05, 1.0, **finite))
    w = draw(st.floats(0.05, 1.0, **finite))
    if kind == "points":
        return draw(point_supports())[0]
    if kind == "rect":
        return PressureDistribution.uniform_rectangle_of(d, w)
    if kind == "disc":
        return PressureDistribution.uniform_disc(d, resolution=6)
    if kind == "polygon":
        return PressureDistribution.uniform_polygon(ELL * [d, w], resolution=4)
    a, b = draw(coords), draw(coords)
    return PressureDistribution.from_density(lambda x, y: np.exp(a * x / d + b * y / w), d, w,
                                             resolution=6)


@st.composite
def twists(draw, dist):
    """Any twist, with pure translations, pure rotations and rotations about a support."""
    kind = draw(st.sampled_from(["any", "translation", "rotation", "about a support"]))
    vx, vy = draw(coords), draw(coords)
    om = draw(coords) / max(dist.mean_radius, 1e-3)  # centres of rotation near the object
    if kind == "translation":
        om = 0.0
    elif kind == "rotation":
        vx = vy = 0.0
    elif kind == "about a support":  # v(r) = 0 at a sample point r
        r = dist.points_O[draw(st.integers(0, len(dist.points) - 1))]
        om = om or 1.0
        vx, vy = om * r[1], -om * r[0]
    t = np.array([vx, vy, om])
    assume(np.any(t != 0))
    return t


@FAST
@given(point_supports())
def test_weights_sum_to_one_and_the_centre_is_the_load_weighted_mean(case):
    dist, loads = case
    assert dist.weights.sum() == pytest.approx(1.0, rel=1e-14)
    np.testing.assert_allclose(dist.weights, loads / loads.sum(), rtol=1e-14)
    mean = sum(load * p for load, p in zip(loads, dist.points, strict=True)) / loads.sum()
    np.testing.assert_allclose(dist.centre, mean, atol=1e-14)


@FAST
@given(point_supports())
def test_mean_radius_is_at_most_the_max_radius(case):
    dist, _ = case
    r = np.linalg.norm(dist.points_O, axis=1)
    loaded = dist.weights > 0
    r_max = r[loaded].max()
    assert dist.mean_radius <= r_max * (1 + 1e-12) + 1e-300
    if r_max > 0:
        assert dist.gamma >= (1 - 1e-12) / r_max


@FAST
@given(point_supports(), st.tuples(coords, coords), st.floats(0.01, 100.0, **finite))
def test_gamma_from_points_is_translation_invariant_and_scales_as_one_over_length(case, d, s):
    dist, loads = case
    assume(np.ptp(dist.points[loads > 0], axis=0).max() > 0)  # else gamma = inf
    g = float(gamma_from_points(dist.points, loads))
    assert g == pytest.approx(dist.gamma, rel=1e-12)
    assert float(gamma_from_points(dist.points + d, loads)) == pytest.approx(g, rel=1e-9)
    assert float(gamma_from_points(s * dist.points, loads)) == pytest.approx(g / s, rel=1e-12)


@pytest.mark.parametrize("depth, width", [(0.32, 0.48), (1.0, 1.0), (0.05, 1.0)])
def test_uniform_rectangle_samples_converge_to_gamma_rectangle(depth, width):
    ref = float(gamma_rectangle(depth, width))
    errs = []
    for n in (16, 32, 64):
        p = PressureDistribution.uniform_rectangle_of(depth, width, resolution=n)
        errs.append(abs(float(gamma_from_points(p.points, p.weights)) / ref - 1))
    assert errs[2] < 1e-3
    assert errs[0] / errs[1] > 2.3 and errs[1] / errs[2] > 2.3  # ~h^2 (with a log)


@FAST
@given(st.data(), st.floats(0.1, 2.0, **finite), st.floats(0.1, 100.0, **finite))
def test_exact_surface_force_torque_bounds_and_maximum_dissipation(data, mu_g, weight):
    dist = data.draw(distributions())
    ls = ExactLimitSurface(dist, mu_g=mu_g, normal_force=weight)
    fmax = mu_g * weight
    t = np.stack([data.draw(twists(dist)) for _ in range(6)])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = ls.wrench_from_twist(t)
        # a pure translation: every point slides alike, the full force, no torque
        v = np.array([*data.draw(st.tuples(coords, coords)), 0.0])
        assume(np.hypot(v[0], v[1]) > 1e-6)
        wv = ls.wrench_from_twist(v)
    assert np.hypot(wv[0], wv[1]) == pytest.approx(fmax, rel=1e-12)
    np.testing.assert_allclose(wv[:2] * np.hypot(v[0], v[1]), fmax * v[:2],
                               atol=1e-12 * fmax * np.hypot(v[0], v[1]))
    assert abs(wv[2]) <= 1e-12 * fmax * max(dist.depth, dist.width)
    # any twist: |f| <= mu_g N and |tau| <= mu_g N sum w_i |r_i| (mean radius)
    slack = 1 + 1e-12
    assert np.all(np.hypot(w[:, 0], w[:, 1]) <= fmax * slack)
    assert np.all(np.abs(w[:, 2]) <= fmax * dist.mean_radius * slack)
    # maximum dissipation: w(t) . t >= w(t') . t for every other wrench on the surface
    power = w @ t.T  # power[i, j] = w(t_i) . t_j
    scale = fmax * np.linalg.norm(t * [1, 1, dist.mean_radius], axis=1)
    assert np.all(np.diag(power)[None, :] >= power - 1e-12 * scale[None, :])


def test_a_density_of_the_wrong_shape_is_named():
    with pytest.raises(ValueError, match=r"density\(x, y\) must give one value per point"):
        PressureDistribution.from_density(lambda x, y: np.ones(3), 0.32, 0.48)
    uniform = PressureDistribution.from_density(lambda x, y: 2.0, 0.32, 0.48, resolution=8)
    assert np.allclose(uniform.weights, uniform.weights[0])  # a scalar is every cell's
