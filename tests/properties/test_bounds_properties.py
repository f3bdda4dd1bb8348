"""Property tests of compute_curvature_bounds drawn from the mechanics.

Strategies hit the degenerate cases on purpose: point contacts (at and off the
centre), zero friction, contacts that do not span the centre line, contacts ending
exactly at the closed form's reach l*, and far-offset objects.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from motioncone import (
    closed_form_half_span,
    compute_curvature_bounds,
    gamma_rectangle,
    paper_curvature_bounds,
)
from tests.helpers import lp_curvature_bounds

finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def configurations(draw):
    mu = draw(st.one_of(st.just(0.0), st.floats(1e-3, 2.0, **finite), st.just(np.tan(0.2094))))
    d_ro = draw(st.floats(0.05, 3.0, **finite))
    y_o = draw(st.one_of(st.just(0.0), st.floats(-1.0, 1.0, **finite)))
    depth = draw(st.floats(0.05, 1.0, **finite))
    width = draw(st.floats(0.05, 1.0, **finite))
    half = width / 2
    ell = float(closed_form_half_span(mu, d_ro, depth, gamma_rectangle(depth, width)))
    kind = draw(st.sampled_from(["free", "point", "centre", "one_sided", "full", "at_reach"]))
    if kind == "point":
        y = draw(st.floats(-half, half, **finite))
        contact = (y, y)
    elif kind == "centre":
        contact = (0.0, 0.0)
    elif kind == "one_sided":
        a = draw(st.floats(0.0, half, **finite))
        b = draw(st.floats(0.0, half, **finite))
        lo, hi = sorted((a, b))
        contact = (lo, hi) if draw(st.booleans()) else (-hi, -lo)
    elif kind == "full":
        contact = (-half, half)
    elif kind == "at_reach":
        r = min(ell, half)
        contact = (-r, r)
    else:
        a = draw(st.floats(-half, half, **finite))
        b = draw(st.floats(-half, half, **finite))
        contact = tuple(sorted((a, b)))
    return dict(mu=mu, d_ro=d_ro, y_o=y_o, depth=depth, width=width, contact=contact)


def _bounds(cfg, **over):
    c = {**cfg, **over}
    return compute_curvature_bounds(c["mu"], c["d_ro"], y_o=c["y_o"], depth=c["depth"],
                                    width=c["width"], contact=c["contact"])


def _close(a, b, rel=1e-9, abs_=1e-12):
    a, b = float(a), float(b)
    if np.isnan(a) or np.isnan(b):
        return np.isnan(a) and np.isnan(b)
    if np.isinf(a) or np.isinf(b):
        return a == b
    return abs(a - b) <= rel * max(abs(a), abs(b)) + abs_


def _not_smaller(big, small):
    """big's interval contains small's, up to rounding (infinite ends compared exactly)."""
    ok = True
    for end, sign in ((big.k_max, 1.0), (big.k_min, -1.0)):
        ref = float(small.k_max if sign > 0 else small.k_min)
        got = float(end)
        if np.isinf(ref):
            ok &= got == ref
        else:
            ok &= sign * (got - ref) >= -1e-12 * (1 + abs(ref))
    return ok


@given(configurations())
@settings(max_examples=300, deadline=None)
def test_inside_the_closed_form(cfg):
    b = _bounds(cfg)
    assume(cfg["mu"] * abs(cfg["y_o"]) < cfg["d_ro"] and b.feasible)
    p_min, p_max = paper_curvature_bounds(cfg["mu"], cfg["d_ro"], cfg["y_o"])
    # both formulas cancel in 1 -+ mu y_o / d_ro: rounding grows with its reciprocal
    cond = 1.0 / (1.0 - cfg["mu"] * abs(cfg["y_o"]) / cfg["d_ro"])
    tol = 1e-12 * cond * (1 + abs(float(p_max)) + abs(float(p_min)))
    assert float(b.k_max) <= float(p_max) + tol
    assert float(b.k_min) >= float(p_min) - tol


@given(configurations())
@settings(max_examples=200, deadline=None)
def test_agrees_with_linear_program(cfg):
    b = _bounds(cfg)
    g = float(gamma_rectangle(cfg["depth"], cfg["width"]))
    lo, hi = lp_curvature_bounds(
        cfg["mu"], cfg["d_ro"], cfg["y_o"], cfg["depth"], cfg["contact"], g
    )
    if not b.feasible:
        # the LP may still find a numerically marginal point within its tolerance
        assert np.isnan(lo) or abs(hi - lo) <= 1e-6 * (1 + abs(hi))
        return
    if np.isnan(lo):
        # the LP (v = 1) misses a lone turn in place, or a marginal single curvature
        assert np.isinf(b.k_max) or np.isinf(b.k_min) or b.k_min == b.k_max
        return
    for got, want in ((lo, b.k_min), (hi, b.k_max)):
        if np.isinf(want):
            assert np.isinf(got) or abs(got) > 1e6
        else:
            assert got == pytest.approx(float(want), rel=1e-6, abs=1e-6)  # HiGHS tolerance


@given(configurations())
@settings(max_examples=300, deadline=None)
def test_mirror_symmetry(cfg):
    b = _bounds(cfg)
    y1, y2 = cfg["contact"]
    m = _bounds(cfg, y_o=-cfg["y_o"], contact=(-y2, -y1))
    assert bool(b.feasible) == bool(m.feasible)
    if b.feasible:
        assert _close(m.k_max, -b.k_min) and _close(m.k_min, -b.k_max)


@given(configurations(), st.floats(0.01, 100.0, **finite))
@settings(max_examples=300, deadline=None)
def test_lengths_scale_curvature_inversely(cfg, s):
    b = _bounds(cfg)
    y1, y2 = cfg["contact"]
    scaled = _bounds(cfg, d_ro=s * cfg["d_ro"], y_o=s * cfg["y_o"], depth=s * cfg["depth"],
                     width=s * cfg["width"], contact=(s * y1, s * y2))
    assert bool(b.feasible) == bool(scaled.feasible) or abs(y2 - y1) < 1e-9 or y1 * y2 > -1e-12
    if b.feasible and scaled.feasible:
        assert _close(scaled.k_max, b.k_max / s, rel=1e-8) and _close(
            scaled.k_min, b.k_min / s, rel=1e-8)


@given(configurations(), st.floats(1.0, 3.0, **finite))
@settings(max_examples=300, deadline=None)
def test_more_friction_never_shrinks_the_interval(cfg, factor):
    b = _bounds(cfg)
    more = _bounds(cfg, mu=max(cfg["mu"], 1e-3) * factor)
    if b.feasible:
        assert more.feasible
        assert _not_smaller(more, b)


@given(configurations(), st.floats(0, 1, **finite), st.floats(0, 1, **finite))
@settings(max_examples=300, deadline=None)
def test_longer_contact_never_shrinks_the_interval(cfg, grow_lo, grow_hi):
    b = _bounds(cfg)
    y1, y2 = cfg["contact"]
    half = cfg["width"] / 2
    longer = _bounds(cfg, contact=(y1 - grow_lo * (y1 + half), y2 + grow_hi * (half - y2)))
    if b.feasible:
        assert longer.feasible
        assert _not_smaller(longer, b)


@given(st.lists(configurations(), min_size=1, max_size=12))
@settings(max_examples=60, deadline=None)
def test_batch_equals_loop(cfgs):
    arr = {k: np.array([c[k] for c in cfgs]) for k in cfgs[0]}
    batch = compute_curvature_bounds(arr["mu"], arr["d_ro"], y_o=arr["y_o"], depth=arr["depth"],
                                     width=arr["width"], contact=arr["contact"])
    for i, c in enumerate(cfgs):
        one = _bounds(c)
        for field in ("k_min", "k_max"):
            # equal up to the last bits: NumPy's SIMD transcendentals (asinh in gamma) may
            # round differently for arrays than for scalars
            assert _close(getattr(one, field), getattr(batch, field)[i], rel=1e-14, abs_=0.0)
        assert one.regime == batch.regime[i] and one.feasible == batch.feasible[i]


@given(configurations())
@settings(max_examples=300, deadline=None)
def test_stable_twists_push_and_regime_is_consistent(cfg):
    b = _bounds(cfg)
    if not b.feasible:
        assert b.regime == "infeasible" and np.isnan(b.k_min) and np.isnan(b.k_max)
        return
    assert float(b.k_min) <= float(b.k_max)
    # every admissible command moves the object centre forwards in O (the pusher only pushes)
    for k in (b.k_min, b.k_max):
        if np.isfinite(k):
            v_x = 1.0 - float(k) * cfg["y_o"]
            assert v_x >= -1e-9
    if b.regime == "closed_form":
        p_min, p_max = paper_curvature_bounds(cfg["mu"], cfg["d_ro"], cfg["y_o"])
        # both formulas cancel in 1 -+ mu y_o / d_ro (as in test_inside_the_closed_form)
        cond = 1.0 / (1.0 - cfg["mu"] * abs(cfg["y_o"]) / cfg["d_ro"])
        assert _close(b.k_min, p_min, rel=1e-9 * cond) and _close(b.k_max, p_max, rel=1e-9 * cond)
    if b.regime == "single_curvature":
        assert b.k_min == b.k_max
    if cfg["contact"][0] > 1e-9 or cfg["contact"][1] < -1e-9:
        assert not b.admits(1.0, 0.0)


@given(configurations(), st.floats(1e-12, 1e-6, **finite))
@settings(max_examples=150, deadline=None)
def test_degenerate_limits_are_continuous(cfg, eps):
    """mu -> 0 and a segment shrinking to a point approach the degenerate answers."""
    b0 = _bounds(cfg, mu=0.0)
    be = _bounds(cfg, mu=eps)
    if b0.feasible:
        assert be.feasible
        scale = 1 + abs(float(be.k_max)) + abs(float(be.k_min))
        assert abs(float(be.k_max) - float(b0.k_max)) <= 1e3 * eps * scale
        assert abs(float(be.k_min) - float(b0.k_min)) <= 1e3 * eps * scale
    y1, y2 = cfg["contact"]
    yc = 0.5 * (y1 + y2)
    point = _bounds(cfg, contact=(yc, yc))
    tiny = _bounds(cfg, contact=(yc - eps * cfg["width"], yc + eps * cfg["width"])) if (
        abs(yc) + eps * cfg["width"] <= cfg["width"] / 2) else point
    if point.feasible and np.isfinite(point.k_max):
        assert tiny.feasible
        tol = 1e4 * eps * (1 + abs(float(point.k_max)))
        assert float(tiny.k_min) <= float(point.k_max) <= float(tiny.k_max)
        assert float(tiny.k_max) - float(tiny.k_min) <= tol
