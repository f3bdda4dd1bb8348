"""Robust bounds: bad input, the interval against dense sampling, the degenerate box."""

import itertools

import numpy as np
import pytest

from motioncone import (
    LIMITS,
    REGIMES,
    CurvatureBounds,
    PressureDistribution,
    PushConfiguration,
    RobustCurvatureBounds,
    compute_curvature_bounds,
    compute_robust_curvature_bounds,
)
from motioncone.cases import PAPER_MU

MU = PAPER_MU
BOX = dict(depth=0.32, width=0.48)


PUSH = PushConfiguration(0.2, 0.66, **BOX)


def _robust(mu_range, d_ro, **kw):
    """The robust bounds of the box ``mu_range`` x the ranges in ``kw``, about a nominal push."""
    geometry = {k: kw.pop(k) for k in ("depth", "width", "limit_surface", "bumper") if k in kw}
    nominal = float(np.min(mu_range))
    return compute_robust_curvature_bounds(PushConfiguration(nominal, d_ro, **geometry),
                                           mu_range=mu_range, **kw)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mu_range=(0.3, 0.1)),
         r"mu_range must be a number or a range \(lo, hi\) with lo <= hi"),
        (dict(mu_range=-0.1), r"mu_range must be finite and >= 0"),
        (dict(mu_range=(0.1, 0.2, 0.3)), r"mu_range must be a number or a range"),
        (dict(y_o_range=(0.1, -0.1)), r"y_o_range must be .* lo <= hi"),
        (dict(y_o_range=np.nan), r"y_o_range must be finite"),
        (dict(contact_range=((0.1, 0.0), (0.1, 0.2))),
         r"contact_range: the range of y_1 must have lo <= hi"),
        (dict(contact_range=((-0.1, 0.0), (0.2, 0.1))),
         r"contact_range: the range of y_2 must have lo <= hi"),
        (dict(contact_range=((0.1, 0.2), (-0.2, 0.0))),
         r"contact_range holds no segment with y_1 <= y_2"),
        (dict(contact_range=((-0.3, 0.0), (0.1, 0.2))),
         r"contact_range must lie on the pushed face"),
        (dict(contact_range=(0.1, 0.2, 0.3)), r"contact_range must be \(y_1, y_2\)"),
        (dict(samples=-1), r"samples must be an integer >= 0, got -1"),
        (dict(samples=2.5), r"samples must be an integer >= 0, got 2.5"),
        (dict(samples=True), r"samples must be an integer >= 0, got True"),
        (dict(seed=-3), r"seed must be an integer >= 0"),
    ],
)
def test_bad_input_is_a_value_error_naming_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        compute_robust_curvature_bounds(PUSH, **kwargs)


def test_bad_input_with_a_configuration():
    with pytest.raises(TypeError):  # the geometry belongs to the push
        compute_robust_curvature_bounds(PUSH, depth=0.32)
    with pytest.raises(TypeError):
        compute_robust_curvature_bounds(PUSH, 0.66)
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        compute_robust_curvature_bounds((0.1, 0.2))
    with pytest.raises(ValueError, match="footprint"):
        compute_robust_curvature_bounds(PushConfiguration(0.2, 0.66))
    with pytest.raises(ValueError, match="one configuration box"):
        compute_robust_curvature_bounds(PushConfiguration([0.1, 0.2, 0.3], 0.66, **BOX))
    with pytest.raises(ValueError, match="bumper .* does not reach the pushed face"):
        _robust(0.2, 0.66, **BOX, bumper=(0.5, 0.6))


def _grid(ranges, n):
    """Every combination of ``n`` evenly spaced values per range (the ends included)."""
    axes = [np.linspace(lo, hi, n if hi > lo else 1) for lo, hi in ranges]
    return np.array(list(itertools.product(*axes)))


BOXES = [  # (mu, y_o, y_1, y_2) ranges, d_ro
    (((0.8 * MU, 1.2 * MU), (-0.05, 0.08), (-0.24, -0.01), (0.02, 0.24)), 0.66),
    (((0.1, 0.6), (0.0, 0.0), (-0.24, -0.24), (0.24, 0.24)), 0.66),  # the ends limit high mu only
    (((0.3, 0.9), (-0.9, 0.7), (-0.05, 0.0), (0.1, 0.24)), 0.5),  # mu |y_o| crosses d_ro
    (((0.0, 0.3), (-0.2, 0.2), (-0.1, 0.05), (0.0, 0.2)), 0.66),  # point contacts in the box
    (((0.2, 0.5), (0.1, 0.3), (0.02, 0.02), (0.02, 0.02)), 0.66),  # one point contact
    (((0.0, 0.0), (-0.1, 0.1), (-0.24, -0.1), (0.1, 0.24)), 0.66),  # no friction
    (((0.5, 2.0), (-1.0, -0.4), (-0.2, 0.1), (0.15, 0.24)), 0.8),  # some need reversing
    (((0.8, 1.0), (0.7, 0.8), (-0.24, -0.24), (0.24, 0.24)), 0.5),  # unbounded k_min
    (((1.5, 2.0), (-1.0, -0.8), (-0.24, -0.2), (0.2, 0.24)), 0.5),  # unbounded k_max
    (((0.6, 0.9), (0.2, 0.4), (-0.24, -0.2), (0.2, 0.24)), 0.5),  # asymmetric, closed form
]


@pytest.mark.parametrize("ranges, d_ro", BOXES)
def test_robust_interval_against_dense_sampling_of_the_box(ranges, d_ro):
    """Checked against the bounds of a dense grid and random points, without the corner proof."""
    r = _robust(ranges[0], d_ro, y_o_range=ranges[1], **BOX,
                                        contact_range=(ranges[2], ranges[3]))
    rng = np.random.default_rng(7)
    lo, hi = np.array(ranges).T
    pts = np.vstack([_grid(ranges, 9), lo + rng.random((20000, 4)) * (hi - lo)])
    pts = pts[pts[:, 2] <= pts[:, 3]]
    b = compute_curvature_bounds(pts[:, 0], d_ro, y_o=pts[:, 1], **BOX, contact=pts[:, 2:])
    all_feasible = bool(np.all(b.feasible))
    want_min, want_max = (np.max(b.k_min), np.min(b.k_max)) if all_feasible else (np.nan, np.nan)
    want_feasible = all_feasible and want_min <= want_max
    assert bool(r.feasible) == want_feasible
    if not want_feasible:
        assert np.isnan(r.k_min) and np.isnan(r.k_max) and r.regime == "infeasible"
        return
    # inside every sampled interval, and as large as the grid allows (the grid holds the corners)
    assert np.all(b.k_min <= r.k_min) and np.all(b.k_max >= r.k_max)
    assert r.k_min == want_min and r.k_max == want_max
    assert r.proven and r.evaluated <= 16


@pytest.mark.parametrize(
    "mu, d_ro, y_o, contact",
    [(MU, 0.66, 0.0, None), (0.6, 0.66, 0.05, (-0.1, 0.2)), (0.2, 0.66, 0.0, (0.0, 0.0)),
     (0.2, 0.66, 0.0, (0.2, 0.2)), (0.9, 0.5, -0.7, (-0.2, 0.1)), (0.0, 0.66, 0.1, None)],
)
def test_a_box_shrunk_to_a_point_is_compute_curvature_bounds(mu, d_ro, y_o, contact):
    r = _robust(mu, d_ro, y_o_range=y_o, **BOX, contact_range=contact)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, **BOX, contact=contact)
    np.testing.assert_array_equal([r.k_min, r.k_max], [b.k_min, b.k_max])
    assert (r.feasible, r.regime, r.k_min_limit, r.k_max_limit) == (
        b.feasible, b.regime, b.k_min_limit, b.k_max_limit)
    assert r.evaluated == 1


@pytest.mark.parametrize("ranges, d_ro", BOXES)
def test_regime_and_admits_are_consistent(ranges, d_ro):
    r = _robust(ranges[0], d_ro, y_o_range=ranges[1], **BOX,
                                        contact_range=(ranges[2], ranges[3]))
    assert isinstance(r, CurvatureBounds) and isinstance(r, RobustCurvatureBounds)
    assert r.regime in REGIMES and r.k_min_limit in LIMITS and r.k_max_limit in LIMITS
    ks = np.array([-5.0, -1.0, -0.3, -0.1, 0.0, 0.1, 0.3, 1.0, 5.0])
    admitted = r.admits(1.0, ks)
    if not r.feasible:
        assert r.regime == "infeasible" and not admitted.any()
        assert not r.admits(0.0, [1.0, -1.0]).any()
        return
    np.testing.assert_array_equal(admitted, (ks >= r.k_min) & (ks <= r.k_max))
    finite = [k for k in (r.k_min, r.k_max) if np.isfinite(k)]
    assert r.admits(1.0, finite).all()
    assert r.admits(0.0, 1.0) == (r.k_max == np.inf) and r.admits(0.0, -1.0) == (r.k_min == -np.inf)
    if r.regime == "unbounded":
        assert np.isinf([r.k_min, r.k_max]).any() and "none" in (r.k_min_limit, r.k_max_limit)
    elif r.regime == "single_curvature":
        assert r.k_min == r.k_max
    else:
        assert np.isfinite([r.k_min, r.k_max]).all() and r.k_min < r.k_max
        uses_end = "contact_end" in (r.k_min_limit, r.k_max_limit)
        assert (r.regime == "contact_limited") == uses_end


def test_where_the_bounds_are_attained():
    r = _robust((0.8 * MU, 1.2 * MU), 0.66, y_o_range=(-0.05, 0.08), **BOX,
                contact_range=((-0.24, -0.01), (0.02, 0.24)))
    for at, k in ((r.k_max_at, r.k_max), (r.k_min_at, r.k_min)):
        one = compute_curvature_bounds(at["mu"], 0.66, y_o=at["y_o"], **BOX,
                                       contact=(at["y_1"], at["y_2"]))
        assert k in (one.k_min, one.k_max)
    assert r.k_max_at["mu"] == 0.8 * MU and r.k_max_at["y_o"] == 0.08


def test_a_configuration_gives_exact_values_and_the_ranges_widen_them():
    push = PushConfiguration(0.3, 0.66, 0.02, 0.32, 0.48, (-0.1, 0.2))
    exact = compute_robust_curvature_bounds(push)
    one = compute_curvature_bounds(push)
    assert (exact.k_min, exact.k_max, exact.regime) == (one.k_min, one.k_max, one.regime)
    wide = compute_robust_curvature_bounds(push, y_o_range=(0.0, 0.05),
                                           contact_range=((-0.1, -0.05), (0.15, 0.2)))
    same = _robust(0.3, 0.66, y_o_range=(0.0, 0.05), **BOX,
                   contact_range=((-0.1, -0.05), (0.15, 0.2)))
    assert (wide.k_min, wide.k_max) == (same.k_min, same.k_max)
    assert exact.k_min <= wide.k_min <= wide.k_max <= exact.k_max


def test_a_bumper_makes_the_contact_over_the_y_o_range():
    push = PushConfiguration.from_bumper(0.4, 0.66, **BOX, bumper_width=0.3, bumper_offset=0.05)
    r = compute_robust_curvature_bounds(push, y_o_range=(-0.03, 0.03))
    ys = np.linspace(-0.03, 0.03, 61)
    b = compute_curvature_bounds(0.4, 0.66, y_o=ys, **BOX, bumper=push.bumper)
    assert np.all(b.k_min <= r.k_min) and np.all(b.k_max >= r.k_max)  # conservative
    kw = _robust(0.4, 0.66, y_o_range=(-0.03, 0.03), **BOX, bumper=push.bumper)
    assert (kw.k_min, kw.k_max) == (r.k_min, r.k_max)
    with pytest.raises(ValueError, match="where the bumper"):  # the contact must be reachable
        _robust(0.4, 0.66, y_o_range=(-0.03, 0.03), **BOX, bumper=(-0.1, 0.2),
                contact_range=(-0.12, 0.1))


def test_exact_surface_is_sampled_and_contained_in_every_sample():
    dist = PressureDistribution.point_supports([(-0.1, 0.0), (0.1, 0.05)], [1, 3], **BOX)
    push = PushConfiguration.from_pressure(dist, 0.3, 0.66)
    r = compute_robust_curvature_bounds(push, y_o_range=(push.y_o - 0.02, push.y_o + 0.02),
                                        samples=16, seed=3)
    assert not r.proven and r.feasible and r.evaluated > 4
    ys = np.linspace(push.y_o - 0.02, push.y_o + 0.02, 5)
    b = compute_curvature_bounds(0.3, push.d_ro, y_o=ys, depth=push.depth, width=push.width,
                                 contact=push.contact, limit_surface=push.limit_surface)
    assert np.all(b.k_min <= r.k_min) and np.all(b.k_max >= r.k_max)
    again = compute_robust_curvature_bounds(push, y_o_range=(push.y_o - 0.02, push.y_o + 0.02),
                                            samples=16, seed=3)
    assert (again.k_min, again.k_max) == (r.k_min, r.k_max)  # the seed fixes the samples
