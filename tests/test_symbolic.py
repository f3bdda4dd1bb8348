"""Drift tests: the sympy derivation and the numeric code must agree."""

import functools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from motioncone import (
    closed_form_half_span,
    compute_curvature_bounds,
    gamma_rectangle,
    point_contact_curvature,
)
from motioncone.symbolic import (
    SYMBOLS,
    derive_curvature_bounds,
    numeric_piecewise_bounds,
    paper_formulas,
)

S = SYMBOLS


@functools.lru_cache
def line():
    return derive_curvature_bounds("line")


@functools.lru_cache
def point():
    return derive_curvature_bounds("point")


def test_derived_bounds_equal_the_paper_formulas():
    k_min, k_max = paper_formulas()
    assert sp.simplify(line().k_max - k_max) == 0
    assert sp.simplify(line().k_min - k_min) == 0


def test_mu_g_and_weight_cancel():
    for expr in (line().k_max, line().k_min, point().k_max, *line().contact_end_k):
        assert not ({S["mu_g"], S["N"]} & expr.free_symbols)


def test_edges_are_on_the_plane_and_match_the_paper_up_to_scale():
    n = sp.Matrix([0, 1, -S["d_ro"]])
    th, d = S["theta_mu"], S["d_ro"]
    paper_v1 = sp.Matrix([-d * sp.cos(th), -d * sp.sin(th), -sp.sin(th)])
    paper_v2 = sp.Matrix([-d * sp.cos(th), d * sp.sin(th), sp.sin(th)])
    for edge, paper in ((line().v_prime, paper_v1), (line().v_double_prime, paper_v2)):
        assert sp.simplify(edge.dot(n)) == 0
        assert sp.simplify(edge.cross(paper)) == sp.zeros(3, 1)


def test_half_span_matches_numeric_and_is_free_of_y_o():
    hs = line().half_span
    assert S["y_o"] not in hs.free_symbols
    assert sp.simplify(hs - point().half_span) == 0
    f = sp.lambdify((S["theta_mu"], S["d_ro"], S["depth"], S["gamma"]), hs)
    rng = np.random.default_rng(0)
    mu, d, dep, g = rng.uniform(0, 1, 50), rng.uniform(0.1, 2, 50), rng.uniform(0.1, 1, 50), \
        rng.uniform(1, 20, 50)
    np.testing.assert_allclose(f(np.arctan(mu), d, dep, g), closed_form_half_span(mu, d, dep, g),
                               rtol=1e-12)


finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def line_configs(draw, regime):
    mu = draw(st.floats(0.01, 1.5, **finite))
    d_ro = draw(st.floats(0.1, 2.0, **finite))
    depth = draw(st.floats(0.05, 1.0, **finite))
    width = draw(st.floats(0.05, 1.0, **finite))
    y_o = draw(st.floats(-0.95, 0.95, **finite)) * d_ro / mu  # the robot never reverses
    g = float(gamma_rectangle(depth, width))
    ell = float(closed_form_half_span(mu, d_ro, depth, g))
    half = width / 2
    u = draw(st.floats(0, 1, **finite))
    v = draw(st.floats(0, 1, **finite))
    if regime == "closed_form" and ell < half:
        # a contact that reaches l* on both sides
        contact = (-half + u * (half - ell), ell + v * (half - ell))
    else:
        contact = tuple(sorted((-half + 2 * half * u, -half + 2 * half * v)))
    return dict(mu=mu, d_ro=d_ro, y_o=y_o, depth=depth, width=width, contact=contact)


def _numeric(cfg):
    return compute_curvature_bounds(cfg["mu"], cfg["d_ro"], y_o=cfg["y_o"], depth=cfg["depth"],
                                    width=cfg["width"], contact=cfg["contact"])


def _symbolic(cfg):
    g = float(gamma_rectangle(cfg["depth"], cfg["width"]))
    return numeric_piecewise_bounds(line(), cfg["mu"], cfg["d_ro"], cfg["y_o"], cfg["depth"], g,
                                    *cfg["contact"])


@pytest.mark.parametrize("regime", ["closed_form", "any"])
@given(data=st.data())
@settings(max_examples=150, deadline=None)
def test_piecewise_symbolic_equals_numeric(regime, data):
    cfg = data.draw(line_configs(regime))
    b = _numeric(cfg)
    lo, hi = _symbolic(cfg)
    assert bool(b.feasible) == bool(np.isfinite(lo)), (cfg, b, lo, hi)
    if b.feasible:
        assert float(lo) == pytest.approx(float(b.k_min), rel=1e-10, abs=1e-13)
        assert float(hi) == pytest.approx(float(b.k_max), rel=1e-10, abs=1e-13)


def test_every_regime_is_reached_by_the_drift_samples():
    rng = np.random.default_rng(4)
    n = 3000
    mu, d_ro = rng.uniform(0.01, 1.5, n), rng.uniform(0.1, 2, n)
    depth, width = rng.uniform(0.05, 1, n), rng.uniform(0.05, 1, n)
    y_o = rng.uniform(-0.95, 0.95, n) * d_ro / mu
    c = np.sort(rng.uniform(-0.5, 0.5, (n, 2)) * width[:, None], axis=1)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=c)
    lo, hi = numeric_piecewise_bounds(line(), mu, d_ro, y_o, depth, gamma_rectangle(depth, width),
                                      c[:, 0], c[:, 1])
    for regime in ("closed_form", "contact_limited", "infeasible"):
        mask = b.regime == regime
        assert mask.sum() > 50, regime
    f = b.feasible
    np.testing.assert_array_equal(f, np.isfinite(lo))
    np.testing.assert_allclose(lo[f], b.k_min[f], rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(hi[f], b.k_max[f], rtol=1e-10, atol=1e-13)


def test_point_contact_symbolic_equals_numeric():
    p = point()
    k = p.lambdify(p.k_max)
    ok = p.lambdify(p.validity)
    rng = np.random.default_rng(9)
    n = 2000
    mu, d_ro, y_o = rng.uniform(0.01, 1, n), rng.uniform(0.1, 2, n), rng.uniform(-1, 1, n)
    depth, width = rng.uniform(0.05, 1, n), rng.uniform(0.05, 1, n)
    y_c = rng.uniform(-0.5, 0.5, n) * width
    g = gamma_rectangle(depth, width)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                 contact=np.c_[y_c, y_c])
    valid = np.asarray(ok(np.arctan(mu), d_ro, y_o, depth, g, y_c), dtype=bool)
    assert 100 < valid.sum() < n - 100
    np.testing.assert_array_equal(valid, b.feasible)
    ks = k(np.arctan(mu), d_ro, y_o, depth, g, y_c)
    np.testing.assert_allclose(ks[valid], b.k_max[valid], rtol=1e-10)
    np.testing.assert_allclose(ks[valid], point_contact_curvature(mu, d_ro, y_o, depth, y_c, g)
                               [valid], rtol=1e-12)


def test_bad_contact_kind():
    with pytest.raises(ValueError, match="contact must be 'line' or 'point', got 'edge'"):
        derive_curvature_bounds("edge")
