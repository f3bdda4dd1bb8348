"""compute_curvature_bounds, each result against an independent source.

The paper's Husky case to five significant figures and by the LP; point, one-sided and
frictionless contacts; the closed form exact where valid and strictly inside otherwise,
its reach independent of y_o; far offsets unbounded on one side; invariance to the limit
surface's scale; batches equal to loops; ``admits`` and the projection of commands.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motioncone import (
    CurvatureBounds,
    EllipsoidalLimitSurface,
    PushConfiguration,
    closed_form_half_span,
    compute_curvature_bounds,
    gamma_rectangle,
    paper_curvature_bounds,
    point_contact_curvature,
)
from tests.helpers import HUSKY, lp_curvature_bounds
from tests.properties.strategies import configurations, examples

G = float(gamma_rectangle(HUSKY["depth"], HUSKY["width"]))


def test_paper_husky_case_to_five_significant_figures(husky):
    b = compute_curvature_bounds(**husky)
    # the paper's printed closed form with theta_mu = 12 deg: tan(12 deg) / 0.66
    expected = np.sin(np.radians(12)) / (0.66 * np.cos(np.radians(12)))
    assert f"{float(b.k_max):.5g}" == "0.32206" == f"{expected:.5g}"
    assert f"{float(b.k_min):.5g}" == "-0.32206"
    assert b.feasible and b.regime == "closed_form"
    assert b.k_max_limit == "friction_edge" and b.k_min_limit == "friction_edge"
    assert b.contact_checked


def test_husky_case_without_geometry_is_the_unchecked_closed_form(husky):
    b = compute_curvature_bounds(husky["mu"], husky["d_ro"])
    assert float(b.k_max) == pytest.approx(0.3220553965, rel=1e-9)
    assert b.regime == "unchecked" and not b.contact_checked
    assert np.isnan(b.closed_form_half_span)


def test_lp_agrees_on_the_husky_case(husky):
    k_min, k_max = lp_curvature_bounds(husky["mu"], 0.66, 0.0, 0.32, (-0.24, 0.24), G)
    b = compute_curvature_bounds(**husky)
    assert float(b.k_min) == pytest.approx(k_min, rel=1e-9)
    assert float(b.k_max) == pytest.approx(k_max, rel=1e-9)


@pytest.mark.parametrize("mu", [0.0, 0.05, 0.2125, 1.0, 5.0])
@pytest.mark.parametrize("y_o", [0.0, 0.1, -0.3])
def test_point_contact_at_face_centre_pushes_straight_only(mu, y_o):
    b = compute_curvature_bounds(mu, 0.66, y_o=y_o, depth=0.32, width=0.48, contact=(0.0, 0.0))
    assert b.feasible and float(b.k_min) == 0.0 == float(b.k_max)
    assert b.regime == "single_curvature"
    assert b.admits(0.1, 0.0) and not b.admits(0.1, 1e-6) and not b.admits(0.1, -1e-6)
    lp = lp_curvature_bounds(mu, 0.66, y_o, 0.32, (0.0, 0.0), G)
    np.testing.assert_allclose(lp, (0.0, 0.0), atol=1e-9)


@pytest.mark.parametrize("mu", [0.1, 0.2125, 0.6])
@pytest.mark.parametrize("d_ro", [0.2, 0.66, 1.5])
def test_point_contact_off_centre_single_curvature_then_none(mu, d_ro):
    """Sec. III-C made precise: at most one curvature, none beyond l* (from the LP)."""
    depth, width = 0.32, 0.48
    ell = float(closed_form_half_span(mu, d_ro, depth, G))
    for frac in (0.3, 0.999):
        for y_c in (frac * ell, -frac * ell):
            assert abs(y_c) <= width / 2  # every case fits the face: none is skipped
            b = compute_curvature_bounds(mu, d_ro, depth=depth, width=width, contact=(y_c, y_c))
            lp = lp_curvature_bounds(mu, d_ro, 0.0, depth, (y_c, y_c), G)
            assert b.feasible and b.k_min == b.k_max and b.regime == "single_curvature"
            assert float(b.k_max) == pytest.approx(lp[0], rel=1e-7, abs=1e-12)
            assert float(b.k_max) == pytest.approx(lp[1], rel=1e-7, abs=1e-12)
            assert np.sign(float(b.k_max)) == -np.sign(y_c)  # pushed left of centre -> turn right
    y_far = 1.001 * ell
    assert y_far <= width / 2
    b = compute_curvature_bounds(mu, d_ro, depth=depth, width=width, contact=(y_far, y_far))
    assert not b.feasible and b.regime == "infeasible"
    assert np.isnan(b.k_min) and np.isnan(b.k_max)
    assert np.all(np.isnan(lp_curvature_bounds(mu, d_ro, 0.0, depth, (y_far, y_far), G)))


def test_point_contact_helper_matches_bounds():
    for y_c in np.linspace(-0.05, 0.05, 11):
        k = point_contact_curvature(0.2, 0.66, 0.05, 0.32, y_c, G)
        b = compute_curvature_bounds(0.2, 0.66, y_o=0.05, depth=0.32, width=0.48,
                                     contact=(y_c, y_c))
        if b.feasible:
            assert float(k) == pytest.approx(float(b.k_max), rel=1e-12, abs=1e-15)
        else:
            assert np.isnan(k)


@pytest.mark.parametrize("contact", [(0.01, 0.24), (0.1, 0.2), (-0.24, -0.001)])
def test_one_sided_contact_forbids_straight_pushing(contact):
    b = compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, contact=contact)
    assert not b.admits(1.0, 0.0)
    if b.feasible:
        assert (b.k_max < 0) if contact[0] > 0 else (b.k_min > 0)
    # the LP cannot fix omega = 0 either
    lo, hi = lp_curvature_bounds(0.3, 0.66, 0.0, 0.32, contact, G)
    assert np.isnan(lo) or not (lo <= 0.0 <= hi)


def test_zero_friction_admits_straight_pushing_iff_the_contact_spans_the_centre():
    b = compute_curvature_bounds(0.0, 0.66, depth=0.32, width=0.48)
    assert b.feasible and float(b.k_min) == 0.0 == float(b.k_max)
    b = compute_curvature_bounds(0.0, 0.66, depth=0.32, width=0.48, contact=(0.01, 0.2))
    assert not b.feasible and b.regime == "infeasible"


def test_closed_form_exact_where_valid_and_strictly_inside_otherwise():
    rng = np.random.default_rng(7)
    n = 4000
    mu = rng.uniform(0.01, 1.0, n)
    d_ro = rng.uniform(0.2, 2.0, n)
    y_o = rng.uniform(-0.3, 0.3, n)
    depth = rng.uniform(0.1, 0.6, n)
    width = rng.uniform(0.1, 0.8, n)
    y1 = rng.uniform(-0.5, 0.5, n) * width
    y2 = y1 + rng.uniform(0, 1, n) * (width / 2 - y1)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                 contact=np.c_[y1, y2])
    g = gamma_rectangle(depth, width)
    ell = closed_form_half_span(mu, d_ro, depth, g)
    paper_min, paper_max = paper_curvature_bounds(mu, d_ro, y_o)
    meaningful = mu * np.abs(y_o) < d_ro  # where the paper's formulas describe an interval
    valid = (y1 <= -ell) & (y2 >= ell) & meaningful
    assert 300 < valid.sum() < n - 300  # both regimes are exercised
    np.testing.assert_allclose(b.k_max[valid], paper_max[valid], rtol=1e-9)
    np.testing.assert_allclose(b.k_min[valid], paper_min[valid], rtol=1e-9)
    assert np.all(b.regime[valid] == "closed_form")
    short = ~valid & b.feasible & meaningful
    assert short.sum() > 300
    assert np.all((b.k_max[short] < paper_max[short]) | (b.k_min[short] > paper_min[short]))
    f = b.feasible & meaningful
    slack = 1e-12 * np.abs(paper_max[f])
    assert np.all(b.k_max[f] <= paper_max[f] + slack)
    assert np.all(b.k_min[f] >= paper_min[f] - slack)
    assert np.all(np.isin(b.regime[short], ["contact_limited", "single_curvature"]))
    assert np.all(b.regime[short & (y2 > y1)] == "contact_limited")


def test_reach_of_the_closed_form_is_independent_of_y_o():
    # a contact ending just inside/outside l* switches the regime for every y_o
    mu, d_ro, depth, width = 0.3, 0.66, 0.32, 0.48
    ell = float(closed_form_half_span(mu, d_ro, depth, G))
    for y_o in (-0.5, 0.0, 0.4):
        ok = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                      contact=(-0.2, ell * (1 + 1e-9)))
        short = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                         contact=(-0.2, ell * (1 - 1e-6)))
        assert ok.regime == "closed_form" and short.regime == "contact_limited"


def test_far_offset_object_is_unbounded_on_one_side():
    # mu |y_o| > d_ro: the paper's k'' > k' (an empty interval); the truth is unbounded
    mu, d_ro, y_o = 0.5, 0.3, 1.0
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o)
    p_min, p_max = paper_curvature_bounds(mu, d_ro, y_o)
    assert p_min > p_max
    assert np.isneginf(b.k_min) and float(b.k_max) == pytest.approx(float(p_max))
    bg = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=0.32, width=0.48)
    lp = lp_curvature_bounds(mu, d_ro, y_o, 0.32, (-0.24, 0.24), G)
    assert np.isneginf(lp[0]) and float(bg.k_max) == pytest.approx(lp[1], rel=1e-9)
    assert bg.regime == "unbounded" and np.isneginf(bg.k_min)
    assert bg.admits(0.0, -1.0) and not bg.admits(0.0, 1.0)


def test_limit_surface_object_and_scale_invariance(husky):
    g = gamma_rectangle(0.32, 0.48)
    b1 = compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, contact=(-0.02, 0.2))
    for mu_g, n in ((0.2, 1.0), (0.9, 250.0)):
        ls = EllipsoidalLimitSurface(g, mu_g=mu_g, normal_force=n)
        b2 = compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, contact=(-0.02, 0.2),
                                      limit_surface=ls)
        assert float(b2.k_max) == float(b1.k_max) and float(b2.k_min) == float(b1.k_min)
    # a larger gamma (pressure concentrated at the centre) changes the contact-end bound
    ls = EllipsoidalLimitSurface(3 * g)
    b3 = compute_curvature_bounds(0.3, 0.66, depth=0.32, width=0.48, contact=(-0.02, 0.2),
                                  limit_surface=ls)
    assert float(b3.k_max) != float(b1.k_max)


def test_broadcast_shapes_and_batch_equals_loop():
    rng = np.random.default_rng(3)
    mu = rng.uniform(0, 1, (3, 1, 2))
    d_ro = rng.uniform(0.2, 1.5, (1, 4, 1))
    y_o = rng.uniform(-0.2, 0.2, (4, 2))
    contact = np.stack([rng.uniform(-0.24, 0, (3, 4, 2)), rng.uniform(0, 0.24, (3, 4, 2))], -1)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=0.32, width=0.48, contact=contact)
    assert b.shape == (3, 4, 2)
    for field in ("k_min", "k_max", "feasible", "regime", "k_min_limit", "k_max_limit",
                  "contact_checked", "closed_form_half_span"):
        assert np.shape(getattr(b, field)) == (3, 4, 2), field
    for idx in np.ndindex(3, 4, 2):
        i, j, k = idx
        one = compute_curvature_bounds(mu[i, 0, k], d_ro[0, j, 0], y_o=y_o[j, k], depth=0.32,
                                       width=0.48, contact=contact[idx])
        assert np.shape(one.k_max) == ()
        assert float(one.k_max) == b.k_max[idx] and float(one.k_min) == b.k_min[idx]
        assert one.regime == b.regime[idx]
    b1 = compute_curvature_bounds([0.2], 0.66, depth=0.32, width=0.48)
    assert b1.shape == (1,)


def test_admits():
    b = compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48)
    k = float(b.k_max)
    v = np.array([0.1, 0.1, 0.1, 0.0, -0.1])
    w = np.array([0.0, 0.99 * k * 0.1, 1.01 * k * 0.1, 0.0, 0.0])
    assert b.admits(v, w).tolist() == [True, True, False, True, False]


@given(configurations(), st.floats(-1.0, 1.0), st.floats(-5.0, 5.0), st.sampled_from([0.0, 0.1]))
@settings(max_examples=examples(300), deadline=None)
def test_projected_commands_stick_and_stable_ones_are_kept(cfg, v, omega, margin):
    b = compute_curvature_bounds(cfg["mu"], cfg["d_ro"], y_o=cfg["y_o"], depth=cfg["depth"],
                                 width=cfg["width"], contact=cfg["contact"])
    pv, pw = b.project(v, omega, margin=margin)
    assert np.isfinite(pv) and np.isfinite(pw) and pv >= 0
    assert bool(b.admits(pv, pw)) or (pv == 0 and pw == 0)
    assert b.project(pv, pw, margin=margin) == (pv, pw) or margin > 0  # idempotent
    if margin == 0 and b.admits(v, omega) and v > 0:
        assert (pv, pw) == (v, omega)
    if not b.feasible:
        assert (pv, pw) == (0.0, 0.0)


def test_projection_keeps_turns_in_place_where_only_they_stick():
    # k_min = k_max = +inf: the one stable motion is a counter-clockwise turn in place
    b = CurvatureBounds(np.inf, np.inf, np.True_, np.int8(2), np.int8(2), np.int8(2), np.True_,
                        np.nan)
    v, w = b.project([0.1, 0.0, 0.1], [0.05, 0.3, -0.2])
    assert v.tolist() == [0.0, 0.0, 0.0] and w.tolist() == [0.05, 0.3, 0.0]
    assert b.admits(v, w).all()


@pytest.mark.parametrize(("pair", "want"), [
    ((-0.2, 0.5), (0.15 - 0.9 * 0.35, 0.15 + 0.9 * 0.35)),  # a fraction of the half-width
    ((0.3, np.inf), (0.3 + 0.1 * 0.3, np.inf)),  # beside an infinite bound: m |k|
    ((-np.inf, -0.4), (-np.inf, -0.4 - 0.1 * 0.4)),
    ((0.0, np.inf), (0.0, np.inf)),  # k = 0 beside an infinite bound: no margin
])
def test_shrunk_gives_up_the_margin_inwards(pair, want):
    b = CurvatureBounds(*pair, np.True_, np.int8(0), np.int8(0), np.int8(0), np.True_, np.nan)
    assert tuple(float(k) for k in b.shrunk(0.1)) == pytest.approx(want, rel=1e-12)


def test_admits_names_the_shapes_that_do_not_broadcast():
    b = compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48)
    with pytest.raises(ValueError, match=r"v with shape \(2,\), omega with shape \(3,\)"):
        b.admits(v=[0.1, 0.2], omega=[0.0, 0.0, 0.0])
    assert b.admits(v=[0.1, 0.2], omega=0.0).tolist() == [True, True]


@pytest.mark.parametrize("surface", [None, "exact"])
@pytest.mark.parametrize("y_o", [np.array([0.0]), np.zeros((2, 1)), np.array([0.0, 0.05])])
def test_a_batch_in_y_o_alone_has_its_shape_also_where_y_o_is_zero(surface, y_o):
    """y_o = 0 takes a shortcut (k = q): the bounds keep y_o's batch shape all the same."""
    push = PushConfiguration(0.2, 0.66, y_o, 0.32, 0.48, None, surface)
    b = compute_curvature_bounds(push)
    assert np.shape(b.k_min) == np.shape(b.k_max) == np.shape(b.regime) == y_o.shape
    for idx in np.ndindex(y_o.shape):  # each entry is the scalar push's
        one = compute_curvature_bounds(PushConfiguration(0.2, 0.66, float(y_o[idx]), 0.32,
                                                         0.48, None, surface))
        assert (float(b.k_min[idx]), float(b.k_max[idx])) == pytest.approx(
            (float(one.k_min), float(one.k_max)), rel=1e-12)  # the scalar path's sums
