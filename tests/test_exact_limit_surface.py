"""Exact limit surfaces: closed form against quadrature, physical invariants, bounds."""

import numpy as np
import pytest
from hypothesis import given, settings

from motioncone import (
    EllipsoidalLimitSurface,
    ExactLimitSurface,
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
    gamma_rectangle,
)
from motioncone.exact_limit_surface import rectangle_wrench_from_twist
from tests.properties.strategies import configurations, examples

RNG = np.random.default_rng(0)


def _sampled_rectangle(depth, width, n):
    """A uniform rectangle as plain midpoint samples (no closed-form flag)."""
    p = PressureDistribution.uniform_rectangle_of(depth, width, resolution=n)
    return PressureDistribution(p.points, p.weights, depth, width)


def _twists(n, scale=0.2):
    t = RNG.normal(size=(n, 3))
    t[:, 2] /= scale
    return t


def test_rectangle_closed_form_matches_quadrature_at_rate_h2():
    t = _twists(200)
    exact = rectangle_wrench_from_twist(t, 0.16, 0.24)
    errs = []
    for n in (50, 100, 200):
        q = ExactLimitSurface(_sampled_rectangle(0.32, 0.48, n)).wrench_from_twist(t)
        errs.append(np.abs(q - exact).max())
    assert errs[2] < 2e-4
    assert errs[0] / errs[1] > 2.5 and errs[1] / errs[2] > 2.5  # ~h^2 (with a log)


@pytest.mark.parametrize(
    "dist",
    [
        PressureDistribution.uniform_rectangle_of(0.32, 0.48),
        _sampled_rectangle(0.32, 0.48, 64),
        PressureDistribution.uniform_disc(0.25),
        PressureDistribution.uniform_polygon([(-0.2, -0.1), (0.2, -0.15), (0.1, 0.2), (-0.2, 0.1)]),
        PressureDistribution.point_supports([(-0.1, -0.2), (-0.1, 0.2), (0.15, -0.2), (0.15, 0.2)],
                                            [1, 1, 2, 2], depth=0.32, width=0.48),
        PressureDistribution.from_density(lambda x, y: 1 + 3 * (x > 0), 0.32, 0.48),
    ],
    ids=["rect", "rect-samples", "disc", "polygon", "legs", "density"],
)
def test_physical_invariants(dist):
    ls = ExactLimitSurface(dist, mu_g=0.5, normal_force=20.0)
    scale = 10.0
    # pure translation: the full friction force along the motion, no torque about the CoF
    w = ls.wrench_from_twist([[1.0, 0, 0], [0, -2.0, 0]])
    np.testing.assert_allclose(w, [[scale, 0, 0], [0, -scale, 0]], atol=1e-9 * scale)
    # pure rotation about the CoF: torque = mu_g N x mean radius = mu_g N / gamma (the
    # net force vanishes only for centrally symmetric supports)
    w = ls.wrench_from_twist([0, 0, 3.0])
    assert w[2] == pytest.approx(scale / ls.gamma, rel=1e-9)
    pts = dist.points_O
    mirrored = np.allclose(np.sort(pts, axis=0), np.sort(-pts, axis=0))
    if mirrored and np.allclose(np.sort(dist.weights), np.sort(dist.weights[::-1])):
        np.testing.assert_allclose(w[:2], 0.0, atol=1e-9 * scale)
    # homogeneity, oddness, and maximum power dissipation: w(t).t >= w(t').t
    t = _twists(300, dist.mean_radius)
    wt = ls.wrench_from_twist(t)
    np.testing.assert_allclose(ls.wrench_from_twist(2.5 * t), wt, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ls.wrench_from_twist(-t), -wt, rtol=1e-9, atol=1e-12)
    power = wt @ t.T  # power[i, j] = w(t_i) . t_j
    assert np.all(np.diag(power)[None, :] >= power - 1e-9 * np.abs(power).max())
    # inside the ball of radius mu_g N in force
    assert np.all(np.hypot(wt[:, 0], wt[:, 1]) <= scale * (1 + 1e-12))


def test_closed_form_and_gauss_branches_agree_across_the_switch():
    # rotation centres from inside the box to 1e9 box sizes away, crossing the switch at 4
    om = np.geomspace(1e-9, 1e2, 120)
    t = np.c_[np.full(120, 1.0), np.full(120, 0.3), om]
    w = rectangle_wrench_from_twist(t, 0.16, 0.24)
    fine = ExactLimitSurface(_sampled_rectangle(0.32, 0.48, 400)).wrench_from_twist(t)
    np.testing.assert_allclose(w, fine, atol=2e-5)  # the midpoint rule's own error
    # no jump where the method changes (|omega| * 4 * (a + b) == |v|)
    switch = np.hypot(1, 0.3) / (4 * 0.4)
    pair = rectangle_wrench_from_twist([[1, 0.3, switch * (1 - 1e-9)],
                                        [1, 0.3, switch * (1 + 1e-9)]], 0.16, 0.24)
    np.testing.assert_allclose(pair[0], pair[1], atol=1e-12)
    # the far-field torque tends to omega J / |v|, J = mean of (r . v_hat)^2 (first term
    # of the expansion of v_hat in omega)
    ux, uy = 1 / np.hypot(1, 0.3), 0.3 / np.hypot(1, 0.3)
    j = (ux**2 * 0.16**2 + uy**2 * 0.24**2) / 3
    # (the torque is what is left of terms of size ~ a + b that cancel: its rounding is
    # absolute, a few ulp of a + b = 0.4, which is 1e-6 of the torque at omega = 1e-9)
    ulp_scale = 8 * np.finfo(float).eps * (0.16 + 0.24)
    np.testing.assert_allclose(w[:50, 2], om[:50] * j / np.hypot(1, 0.3), rtol=1e-6,
                               atol=ulp_scale)


def test_exact_bounds_match_brute_force_and_are_intervals():
    for _ in range(12):
        mu = RNG.uniform(0.05, 1.0)
        d_ro, y_o = RNG.uniform(0.2, 1.5), RNG.uniform(-0.2, 0.2)
        depth, width = RNG.uniform(0.1, 0.6), RNG.uniform(0.1, 0.6)
        y1, y2 = np.sort(RNG.uniform(-0.5, 0.5, 2) * width)
        b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                     contact=(y1, y2), limit_surface="exact")
        psi = np.linspace(-np.pi / 2, np.pi / 2, 40001)
        v, om = np.cos(psi), np.sin(psi)
        t = np.c_[v - y_o * om, d_ro * om, om]
        w = rectangle_wrench_from_twist(t, depth / 2, width / 2)
        fx, fy, tau = w.T
        a = depth / 2
        ok = ((mu * fx - fy >= 0) & (mu * fx + fy >= 0) & (tau + a * fy + y1 * fx <= 0)
              & (tau + a * fy + y2 * fx >= 0))
        if not ok.any():
            assert not b.feasible
            continue
        assert b.feasible
        idx = np.flatnonzero(ok)
        assert np.all(np.diff(idx) == 1), "the stable commands form one interval"
        dpsi = psi[1] - psi[0]
        lo, hi = np.arctan(float(b.k_min)), np.arctan(float(b.k_max))
        assert psi[idx[0]] - dpsi <= lo <= psi[idx[0]] + 1e-12
        assert psi[idx[-1]] - 1e-12 <= hi <= psi[idx[-1]] + dpsi


def _sticks(k, mu, d_ro, y_o, depth, width, y1, y2):
    """Direct check of one curvature against the wrench cone, under the exact surface."""
    t = np.array([1.0 - y_o * k, d_ro * k, k])
    fx, fy, tau = rectangle_wrench_from_twist(t, depth / 2, width / 2)
    a = depth / 2
    return (mu * fx - fy >= 0 and mu * fx + fy >= 0 and tau + a * fy + y1 * fx <= 0
            and tau + a * fy + y2 * fx >= 0)


def test_exact_bounds_are_located_to_1e6_relative():
    for _ in range(30):
        mu, d_ro, y_o = RNG.uniform(0.05, 1.0), RNG.uniform(0.2, 1.5), RNG.uniform(-0.2, 0.2)
        depth, width = RNG.uniform(0.1, 0.6), RNG.uniform(0.1, 0.6)
        y1, y2 = np.sort(RNG.uniform(-0.5, 0.5, 2) * width)
        b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                     contact=(y1, y2), limit_surface="exact")
        if not b.feasible:
            continue
        args = (mu, d_ro, y_o, depth, width, y1, y2)
        for k, outward in ((float(b.k_max), 1.0), (float(b.k_min), -1.0)):
            if not np.isfinite(k):
                continue
            step = 1e-6 * max(abs(k), 1e-3)
            assert _sticks(k - outward * step, *args)
            assert not _sticks(k + outward * step, *args)


def test_flagged_rectangle_equals_the_exact_keyword_and_converges_from_samples():
    mu, cfg = 0.3, dict(d_ro=0.66, depth=0.32, width=0.48, contact=(-0.03, 0.2))
    kw = compute_curvature_bounds(mu, **cfg, limit_surface="exact")
    obj = compute_curvature_bounds(
        mu, **cfg, limit_surface=ExactLimitSurface(PressureDistribution.uniform_rectangle_of(0.32,
                                                                                           0.48)))
    assert float(kw.k_max) == float(obj.k_max) and float(kw.k_min) == float(obj.k_min)
    errs = []
    for n in (40, 80, 160):
        s = compute_curvature_bounds(mu, **cfg,
                                     limit_surface=ExactLimitSurface(_sampled_rectangle(0.32, 0.48,
                                                                                        n)))
        errs.append(max(abs(float(s.k_max) / float(kw.k_max) - 1),
                        abs(float(s.k_min) / float(kw.k_min) - 1)))
    assert errs[2] < 1e-3 and errs[2] < errs[0] / 3


def test_exact_bounds_are_scale_free_in_mu_g_and_weight():
    dist = PressureDistribution.uniform_disc(0.2)
    a = compute_curvature_bounds(0.3, 0.66, depth=0.4, width=0.4, contact=(-0.05, 0.18),
                                 limit_surface=ExactLimitSurface(dist))
    b = compute_curvature_bounds(0.3, 0.66, depth=0.4, width=0.4, contact=(-0.05, 0.18),
                                 limit_surface=ExactLimitSurface(dist, mu_g=0.2, normal_force=50))
    assert float(a.k_max) == pytest.approx(float(b.k_max), rel=1e-12)
    assert float(a.k_min) == pytest.approx(float(b.k_min), rel=1e-12)


def test_exact_point_contact_and_symmetry():
    e = compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, contact=(0.0, 0.0),
                                 limit_surface="exact")
    assert e.regime == "single_curvature" and abs(float(e.k_max)) < 1e-9
    l1 = compute_curvature_bounds(0.3, 0.66, y_o=0.05, depth=0.32, width=0.48,
                                  contact=(-0.1, 0.2), limit_surface="exact")
    l2 = compute_curvature_bounds(0.3, 0.66, y_o=-0.05, depth=0.32, width=0.48,
                                  contact=(-0.2, 0.1), limit_surface="exact")
    assert float(l1.k_max) == pytest.approx(-float(l2.k_min), rel=1e-9)
    assert float(l1.k_min) == pytest.approx(-float(l2.k_max), rel=1e-9)


def test_exact_batches():
    mu = np.array([0.1, 0.2, 0.4])
    b = compute_curvature_bounds(mu[:, None], np.array([0.5, 1.0]), depth=0.32, width=0.48,
                                 limit_surface="exact")
    assert b.shape == (3, 2)
    one = compute_curvature_bounds(0.2, 1.0, depth=0.32, width=0.48, limit_surface="exact")
    assert float(one.k_max) == pytest.approx(float(b.k_max[1, 1]), rel=1e-12)
    assert np.all(np.diff(b.k_max, axis=0) > 0)  # more friction, more curvature


def test_off_centre_load_conversion():
    legs = PressureDistribution.point_supports(
        [(-0.12, -0.2), (-0.12, 0.2), (0.12, -0.2), (0.12, 0.2)], [1, 1, 1, 3],
        depth=0.32, width=0.48)
    cx, cy = legs.centre
    assert cx > 0 and cy > 0
    push = PushConfiguration.from_pressure(legs, 0.3, 0.66, 0.01)
    assert push.d_ro == pytest.approx(0.66 + cx) and push.y_o == pytest.approx(0.01 + cy)
    assert push.depth == pytest.approx(0.32 + 2 * cx)
    np.testing.assert_allclose(push.contact, [-0.24 - cy, 0.24 - cy])
    b = compute_curvature_bounds(push)
    assert b.feasible
    # the same physics, written in O by hand: face at -(0.16 + cx), points about the CoF,
    # a footprint box of the O-frame extent centred on the CoF
    by_hand = ExactLimitSurface(PressureDistribution.point_supports(
        legs.points_O, legs.weights, depth=0.32 + 2 * cx, width=0.48 + 2 * cy))
    h = compute_curvature_bounds(0.3, 0.66 + cx, y_o=0.01 + cy, depth=0.32 + 2 * cx,
                                 width=0.48 + 2 * cy, contact=(-0.24 - cy, 0.24 - cy),
                                 limit_surface=by_hand)
    assert float(h.k_max) == pytest.approx(float(b.k_max), rel=1e-12)
    assert float(h.k_min) == pytest.approx(float(b.k_min), rel=1e-12)


def test_a_surface_that_does_not_fit_the_footprint_is_rejected():
    legs = ExactLimitSurface(PressureDistribution.point_supports(
        [(-0.12, -0.2), (-0.12, 0.2), (0.12, -0.2), (0.12, 0.2)], [1, 1, 1, 3],
        depth=0.32, width=0.48))
    with pytest.raises(ValueError, match=r"depth = 0.4.* m in O .*but depth = 0.32 was given"):
        compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, limit_surface=legs)
    big = ExactLimitSurface(PressureDistribution.uniform_rectangle_of(1.0, 1.0))
    with pytest.raises(ValueError, match="limit_surface belongs to an object with depth"):
        compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, limit_surface=big)


def test_ellipsoid_fits():
    ls = ExactLimitSurface(PressureDistribution.uniform_rectangle_of(0.32, 0.48))
    paper, fitted = ls.fit_ellipsoid()
    assert paper.gamma == pytest.approx(float(gamma_rectangle(0.32, 0.48)))
    assert fitted.rms_error <= paper.rms_error
    assert paper.max_error < 0.1 and fitted.rms_error < 0.05


def test_bad_inputs():
    with pytest.raises(ValueError, match="limit_surface must be None .*'exact'.*got 'exakt'"):
        compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48, limit_surface="exakt")
    with pytest.raises(ValueError, match="t_O must be a non-zero twist"):
        rectangle_wrench_from_twist([0, 0, 0], 0.1, 0.1)
    with pytest.raises(ValueError, match="resolution must be a positive integer"):
        PressureDistribution.uniform_disc(0.2, resolution=0)
    with pytest.raises(ValueError, match="pressure must be a PressureDistribution"):
        ExactLimitSurface("rectangle")
    with pytest.raises(ValueError, match="loads must not all be zero"):
        PressureDistribution.point_supports([(0, 0)], [0], depth=1, width=1)


def test_exact_bounds_of_a_sampled_surface_are_located_to_1e6_relative():
    legs = PressureDistribution.point_supports(
        [(-0.14, -0.22), (-0.14, 0.22), (0.14, -0.22), (0.14, 0.22)], [1, 2, 3, 1],
        depth=0.32, width=0.48)
    mu = 0.35
    push = PushConfiguration.from_pressure(legs, mu, 0.7, 0.03, contact=(-0.2, 0.05))
    b = compute_curvature_bounds(push)
    assert b.feasible and np.isfinite(b.k_min) and np.isfinite(b.k_max)
    surface = push.limit_surface
    d, y_o, a = float(push.d_ro), float(push.y_o), float(push.depth) / 2
    y1, y2 = push.contact.tolist()

    def sticks(k):
        t = np.array([1.0 - y_o * k, d * k, k])
        fx, fy, tau = surface.wrench_from_twist(t)
        return (mu * fx - fy >= 0 and mu * fx + fy >= 0 and tau + a * fy + y1 * fx <= 0
                and tau + a * fy + y2 * fx >= 0)

    for k, outward in ((float(b.k_max), 1.0), (float(b.k_min), -1.0)):
        step = 1e-6 * abs(k)
        assert sticks(k) and sticks(k - outward * step) and not sticks(k + outward * step)


# ------------------------------------------- one configuration: the scalar path vs the batch

#: Relative agreement of the scalar path's bounds with the batched path's.
SCALAR_RTOL = 1e-12
#: ... or agreement in psi = atan(k d_ro), for bounds near k = 0: both paths stop their
#: root searches within EXACT_PSI_TOL (1e-13) in psi, and their wrench sums are
#: accumulated in different orders (as the batched path's own are for different batch
#: sizes), so a facet value within ~1e-18 of zero can fall on either side and move the
#: final bracket by up to its width (measured: 1e-14 in psi at k = -0.0078 1/m).
SCALAR_PSI_TOL = 1e-12


@settings(max_examples=examples(400), deadline=None)
@given(configurations())
def test_exact_scalar_path_matches_batched(cfg):
    """One configuration (the plain-float path) gives the batched path's bounds and codes."""
    one = compute_curvature_bounds(**cfg, limit_surface="exact")
    batch = compute_curvature_bounds(**{**cfg, "mu": [cfg["mu"]]}, limit_surface="exact")
    assert one.regime == batch.regime[0]
    assert bool(one.feasible) == bool(batch.feasible[0])
    assert one.k_min_limit == batch.k_min_limit[0]
    assert one.k_max_limit == batch.k_max_limit[0]
    for s, b in ((one.k_min, batch.k_min[0]), (one.k_max, batch.k_max[0])):
        assert np.isnan(s) == np.isnan(b)
        if not np.isnan(b):
            d = cfg["d_ro"]
            assert (s == b or abs(s - b) <= SCALAR_RTOL * abs(b)
                    or abs(np.arctan(s * d) - np.arctan(b * d)) <= SCALAR_PSI_TOL), (s, b)


@pytest.mark.parametrize("mu", [1e-300, 1e-15, 1e-12, 1e-9, 1e-6])
def test_small_friction_bounds_stick_under_the_exact_surface(mu):
    """mu -> 0+: the bounds stay inside the (tiny) stable set."""
    from motioncone import face_wrench_cone_facets, twist_from_robot_command

    b = compute_curvature_bounds(mu, 0.66, y_o=0.05, depth=0.32, width=0.48,
                                 limit_surface="exact")
    surface = ExactLimitSurface.uniform_rectangle(0.32, 0.48)
    facets = face_wrench_cone_facets(mu, 0.32, (-0.24, 0.24))
    for k in (float(b.k_min), float(b.k_max)):
        w = surface.wrench_from_twist(twist_from_robot_command(1.0, k, 0.66, 0.05))
        assert (facets @ w).min() >= -1e-15
    assert abs(float(b.k_max)) <= 2 * mu / 0.66  # within the ellipsoid's order of size


def test_an_ellipsoid_built_for_another_footprint_is_rejected():
    with pytest.raises(ValueError, match="depth = 1.0 m in O .*but depth = 0.32"):
        compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48,
                                 limit_surface=EllipsoidalLimitSurface.from_rectangle(1, 1))


@pytest.mark.parametrize("surface", [
    ExactLimitSurface.uniform_rectangle(0.32, 0.48),
    ExactLimitSurface(PressureDistribution.uniform_disc(0.25)),
])
@pytest.mark.parametrize("twist", [(0.0, 2.6e-183, 0.0), (1e-300, 0.0, 3e-300),
                                   (3e-320, -1e-310, 0.0), (4e99, -1e99, 7e99)])
def test_a_twist_of_any_size_gives_the_wrench_of_its_direction(surface, twist):
    """The wrench is homogeneous of degree 0 in the twist: extreme sizes (whose squares
    under- or overflow) give the wrench of the same direction at size 1, finite."""
    t = np.array(twist)
    unit = t / np.abs(t).max()
    w = surface.wrench_from_twist(t)
    assert np.all(np.isfinite(w))
    assert w == pytest.approx(surface.wrench_from_twist(unit), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("samples", [-1, 0, 2, 2.5, True])
def test_fitting_an_ellipsoid_needs_a_whole_number_of_samples(samples):
    with pytest.raises(ValueError, match="samples must be a whole number of twists >= 3"):
        ExactLimitSurface(depth=0.32, width=0.48).fit_ellipsoid(samples=samples)
