"""Property tests of compute_curvature_bounds drawn from the mechanics.

The strategies (tests/properties/strategies.py) hit the hard places on purpose: contact ends
and point contacts at (1 +- eps) l*, the pole mu |y_o| = (1 +- eps) d_ro, one-sided
segments, zero friction as one case among many.

Tolerances near the pole. k = q / (1 + y_o q) with q = omega / v_x a well-conditioned
function of the inputs (a ratio of friction and lever arms), so a relative error rel in the
inputs gives a relative error rel * kappa in k with kappa = 1 + |y_o k| (the condition number
of q -> k), unbounded as 1 + y_o q -> 0 where k -> +-inf. :func:`_same_k` allows exactly that
and no more: where both values are moderate it is a plain relative comparison; an infinite
value only matches a finite k with |1/k| <= rel |y_o| (the turning centre within rel |y_o| of
the robot's, as far as rel resolves it).
"""

from __future__ import annotations

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog, nnls

from motioncone import (
    face_wrench_cone_rays,
    gamma_rectangle,
    paper_curvature_bounds,
    point_contact_curvature,
)
from tests.properties.strategies import (
    batch,
    bounds_of,
    configurations,
    examples,
    finite,
    half_span,
)

try:
    from tests.helpers import lp_curvature_bounds
except ImportError:  # the LP oracle lives in the reference module
    from motioncone.reference import lp_curvature_bounds

def _gamma(cfg):
    return float(gamma_rectangle(cfg["depth"], cfg["width"]))


def _same_k(a, b, y_o, rel, abs_=1e-12):
    """Curvatures a and b agree up to a relative input error rel (module docstring).

    NaN matches NaN only; an infinite value matches itself, or a finite one of the same sign
    within the pole's resolution |1/k| <= rel (|1/k_other| + |y_o|).
    """
    a, b = float(a), float(b)
    if np.isnan(a) or np.isnan(b):
        return bool(np.isnan(a) and np.isnan(b))
    if a == b:
        return True
    small, big = sorted((abs(a), abs(b)))
    if np.isfinite(big) and abs(a - b) <= rel * (1 + abs(y_o) * small) * big + abs_:
        return True
    if a * b <= 0:  # opposite turning senses (or one is 0): no pole between them
        return False
    ra, rb = 1.0 / a, 1.0 / b  # 1/inf == 0
    return abs(ra - rb) <= rel * (min(abs(ra), abs(rb)) + abs(y_o))


def _at_least(got, ref, y_o, rel=1e-12):
    """got >= ref up to rounding (infinite ref: got infinite too, or within the pole's
    resolution)."""
    got, ref = float(got), float(ref)
    return got >= ref or _same_k(got, ref, y_o, rel, abs_=rel * (1 + abs(ref)))


def _near_a_boundary(cfg, rel, abs_=1e-290):
    """Whether the configuration is within rel (relative) of a place where feasibility
    changes: a contact end at +-l* (the reach of the friction cone; within abs_ metres when
    l* = 0), the pole mu |y_o| = d_ro, or a contact end whose own pole y y_o = c is hit
    (c = l* d_ro / mu)."""
    mu, d_ro, y_o = cfg["mu"], cfg["d_ro"], cfg["y_o"]
    ell = half_span(mu, d_ro, cfg["depth"], cfg["width"])
    c = cfg["d_ro"] * cfg["depth"] / 2 + 1.0 / _gamma(cfg) ** 2
    near = abs(mu * abs(y_o) - d_ro) <= rel * d_ro
    for y in cfg["contact"]:
        # (the default abs_ is at the subnormals, where y / c loses its relative precision)
        near |= abs(abs(y) - ell) <= rel * ell + abs_
        near |= abs(y * y_o - c) <= rel * c
    return bool(near)


def _lp_turn_in_place(cfg, sign):
    """Whether the robot may turn in place, (v, omega) = (0, sign): LP feasibility of
    H W lambda = (-sign y_o, sign d_ro, sign), lambda >= 0, W the contact's edge wrenches."""
    rays = face_wrench_cone_rays(cfg["mu"], cfg["depth"], cfg["contact"])  # (4, 3)
    u = np.diag([1.0, 1.0, _gamma(cfg) ** 2]) @ rays.T
    t = sign * np.array([-cfg["y_o"], cfg["d_ro"], 1.0])
    res = linprog(np.zeros(4), A_eq=u, b_eq=t, bounds=[(0, None)] * 4, method="highs")
    return res.status == 0


def _in_motion_cone(cfg, v, omega, rtol=1e-9):
    """Whether the twist of (v, omega) is H W lambda for some lambda >= 0 (NNLS residual)."""
    rays = face_wrench_cone_rays(cfg["mu"], cfg["depth"], cfg["contact"])
    u = np.diag([1.0, 1.0, _gamma(cfg) ** 2]) @ rays.T
    t = np.array([v - omega * cfg["y_o"], omega * cfg["d_ro"], omega])
    return nnls(u, t)[1] <= rtol * np.linalg.norm(t)


@given(configurations())
@example(cfg={"mu": 0.47265625, "d_ro": 1.9375, "y_o": 4.099173553719008, "depth": 1.0,
              "width": 1.0, "contact": (0.27203803559673223, 0.27203803559673223)})  # a pole
@settings(max_examples=examples(300), deadline=None)
def test_inside_the_closed_form(cfg):
    b = bounds_of(cfg)
    assume(cfg["mu"] * abs(cfg["y_o"]) < cfg["d_ro"] and b.feasible)
    p_min, p_max = paper_curvature_bounds(cfg["mu"], cfg["d_ro"], cfg["y_o"])
    # both formulas cancel in 1 -+ mu y_o / d_ro: rounding grows with its reciprocal
    cond = 1.0 / (1.0 - cfg["mu"] * abs(cfg["y_o"]) / cfg["d_ro"])
    tol = 1e-12 * cond * (1 + abs(float(p_max)) + abs(float(p_min)))
    k_min, k_max = float(b.k_min), float(b.k_max)
    if cond * np.finfo(float).eps > 1e-3:  # 1 - mu y_o / d_ro within rounding of 0: the
        # closed form's bound on that side is the pole (-2e15 say, its rounding), where the
        # library's own rounding may fall on the far side and say -inf: the same bound
        if k_min == -np.inf and float(p_min) < 0:
            k_min = float(p_min)
        if k_max == np.inf and float(p_max) > 0:
            k_max = float(p_max)
    assert k_max <= float(p_max) + tol
    assert k_min >= float(p_min) - tol


@given(configurations())
@settings(max_examples=examples(200), deadline=None)
def test_agrees_with_linear_program(cfg):
    b = bounds_of(cfg)
    try:
        lo, hi = lp_curvature_bounds(cfg["mu"], cfg["d_ro"], cfg["y_o"], cfg["depth"],
                                     cfg["contact"], _gamma(cfg))
    except RuntimeError:  # HiGHS gives up (status unknown) on some near-point segments:
        # check instead by NNLS: each finite bound's twist is in the motion cone, or, for an
        # infeasible answer, no command direction is (unless next to a boundary)
        if b.feasible:
            for k in (float(b.k_min), float(b.k_max)):
                if np.isfinite(k):
                    assert _in_motion_cone(cfg, 1.0, k), k
        elif not _near_a_boundary(cfg, 1e-6, abs_=1e-6 * cfg["width"]):
            for a in np.linspace(-np.pi / 2, np.pi / 2, 181):
                assert not _in_motion_cone(cfg, np.cos(a), np.sin(a)), a
        return
    if not b.feasible:
        if not np.isnan(lo):
            # the LP finds a point within its tolerance: only next to a feasibility boundary
            # (a point contact at exactly l* is one: the LP and point_contact_curvature say
            # feasible, the cone cut rounds to empty), and only a single curvature
            assert _near_a_boundary(cfg, 1e-6, abs_=1e-6 * cfg["width"]), (lo, hi)
            assert _same_k(lo, hi, cfg["y_o"], rel=1e-6, abs_=1e-6), (lo, hi)
        return
    near = _near_a_boundary(cfg, 1e-6, abs_=1e-6 * cfg["width"])
    if np.isnan(lo) and near:
        # a cone slice thinner than the LP's tolerance: check the bounds' twists by NNLS
        for k in (float(b.k_min), float(b.k_max)):
            if np.isfinite(k):
                assert _in_motion_cone(cfg, 1.0, k), k
        return
    if np.isnan(lo):
        # the LP (v = 1) cannot see a lone turn in place, nor curvatures whose condition
        # number 1 + |y_o k| exceeds 1 / its tolerance (within its tolerance of a turn in
        # place): the bounds must be such, and the v = 0 LP must find that turn
        for k in (float(b.k_min), float(b.k_max)):
            assert np.isinf(k) or 1 + abs(cfg["y_o"] * k) >= 1e6, k
        turn = max(float(b.k_min), float(b.k_max), key=abs)
        assert _lp_turn_in_place(cfg, np.sign(turn)), turn
        return
    for got, want in ((lo, b.k_min), (hi, b.k_max)):
        if np.isinf(got) or np.isinf(want):
            # unbounded (LP status 3) is exact, but within the LP's tolerance of a turn in
            # place, where its finite answers reach 1 + |y_o k| >= 1e6
            assert got == want or (near and _same_k(got, want, cfg["y_o"], rel=1e-6)), (
                got, float(want))
        else:  # HiGHS' feasibility tolerance: 1e-6 relative, amplified near the pole
            assert _same_k(got, want, cfg["y_o"], rel=1e-6, abs_=1e-6), (got, float(want))


@given(configurations())
@settings(max_examples=examples(300), deadline=None)
def test_mirror_symmetry(cfg):
    b = bounds_of(cfg)
    y1, y2 = cfg["contact"]
    m = bounds_of(cfg, y_o=-cfg["y_o"], contact=(-y2, -y1))
    assert bool(b.feasible) == bool(m.feasible)
    if b.feasible:
        assert _same_k(m.k_max, -b.k_min, cfg["y_o"], rel=1e-9)
        assert _same_k(m.k_min, -b.k_max, cfg["y_o"], rel=1e-9)


@given(configurations(), st.floats(0.01, 100.0, **finite))
@settings(max_examples=examples(300), deadline=None)
def test_lengths_scale_curvature_inversely(cfg, s):
    b = bounds_of(cfg)
    y1, y2 = cfg["contact"]
    scaled = bounds_of(cfg, d_ro=s * cfg["d_ro"], y_o=s * cfg["y_o"], depth=s * cfg["depth"],
                     width=s * cfg["width"], contact=(s * y1, s * y2))
    # scaling rounds each length once: feasibility may flip only within rounding of a
    # boundary (the strategies' eps >= 1e-12 keep perturbed draws outside that band)
    if not _near_a_boundary(cfg, 1e-13):
        assert bool(b.feasible) == bool(scaled.feasible)
    if b.feasible and scaled.feasible:
        assert _same_k(scaled.k_max, b.k_max / s, s * cfg["y_o"], rel=1e-8)
        assert _same_k(scaled.k_min, b.k_min / s, s * cfg["y_o"], rel=1e-8)


@given(configurations(), st.floats(1.0, 3.0, **finite))
@settings(max_examples=examples(300), deadline=None)
def test_more_friction_never_shrinks_the_interval(cfg, factor):
    b = bounds_of(cfg)
    more = bounds_of(cfg, mu=max(cfg["mu"], 1e-3) * factor)
    if b.feasible:
        # (within rounding of a boundary either answer is right: a point contact at exactly
        # -l* with mu |y_o| / d_ro - 1 = 9e-17 is a lone turn in place, and with 2 mu it
        # needs reversing, as exact arithmetic says)
        assert more.feasible or _near_a_boundary(cfg, 1e-13)
        if not more.feasible:
            return
        assert _at_least(more.k_max, b.k_max, cfg["y_o"])
        assert _at_least(-more.k_min, -b.k_min, cfg["y_o"])


@given(configurations(), st.floats(0, 1, **finite), st.floats(0, 1, **finite))
@settings(max_examples=examples(300), deadline=None)
def test_longer_contact_never_shrinks_the_interval(cfg, grow_lo, grow_hi):
    b = bounds_of(cfg)
    y1, y2 = cfg["contact"]
    half = cfg["width"] / 2
    longer = bounds_of(cfg, contact=(y1 - grow_lo * (y1 + half), y2 + grow_hi * (half - y2)))
    if b.feasible:
        # (within rounding of a boundary either answer is right, as in the previous test)
        assert longer.feasible or _near_a_boundary(cfg, 1e-13)
        if not longer.feasible:
            return
        assert _at_least(longer.k_max, b.k_max, cfg["y_o"])
        assert _at_least(-longer.k_min, -b.k_min, cfg["y_o"])


@given(st.lists(configurations(), min_size=1, max_size=12))
@settings(max_examples=examples(60), deadline=None)
def test_batch_equals_loop(cfgs):
    many = bounds_of(batch(cfgs))
    for i, c in enumerate(cfgs):
        one = bounds_of(c)
        for field in ("k_min", "k_max"):
            # equal up to the last bits: NumPy's SIMD transcendentals (asinh in gamma) may
            # round differently for arrays than for scalars
            assert _same_k(getattr(one, field), getattr(many, field)[i], c["y_o"], rel=1e-14,
                           abs_=0.0)
        assert one.regime == many.regime[i] and one.feasible == many.feasible[i]


@given(configurations())
@settings(max_examples=examples(300), deadline=None)
def test_stable_twists_push_and_regime_is_consistent(cfg):
    b = bounds_of(cfg)
    y_o = cfg["y_o"]
    if not b.feasible:
        assert b.regime == "infeasible" and np.isnan(b.k_min) and np.isnan(b.k_max)
        assert not b.admits(1.0, 0.0) and not b.admits(0.0, 1.0) and not b.admits(0.0, -1.0)
        return
    k_min, k_max = float(b.k_min), float(b.k_max)
    assert k_min <= k_max
    assert (b.regime == "single_curvature") == (k_min == k_max)
    if k_min != k_max:
        assert (b.regime == "unbounded") == (np.isinf(k_min) or np.isinf(k_max))
    if k_min != k_max:  # a lone turn in place is the pole's (next test)
        _assert_admits_turns_in_place(b)
    for k in (k_min, k_max):
        if np.isfinite(k):
            # every admissible command moves the object centre forwards in O (the pusher only
            # pushes): v_x = v - omega y_o, rounded with error ~ |y_o k| ulps
            assert 1.0 - k * y_o >= -1e-12 * (1 + abs(k * y_o))
    # admits() at the bounds, where k is well conditioned (the pole: next test)
    _assert_admits_its_bounds(b, max_k=1e9)
    if b.regime == "closed_form" and max(abs(y_o * k_min), abs(y_o * k_max)) < 1e9:
        _assert_is_the_paper(b, cfg)  # (at the pole: next test)
    if cfg["contact"][0] > 1e-9 or cfg["contact"][1] < -1e-9:
        assert not b.admits(1.0, 0.0)


def _assert_is_the_paper(b, cfg):
    """The closed-form regime's bounds are the paper's k'', k' (to the conditioning)."""
    p_min, p_max = paper_curvature_bounds(cfg["mu"], cfg["d_ro"], cfg["y_o"])
    assert _same_k(b.k_min, p_min, cfg["y_o"], rel=1e-9), (float(b.k_min), float(p_min))
    assert _same_k(b.k_max, p_max, cfg["y_o"], rel=1e-9), (float(b.k_max), float(p_max))


def _assert_admits_turns_in_place(b):
    """A turn in place is admitted iff the bound on its side is infinite."""
    assert bool(b.admits(0.0, 1.0)) == (float(b.k_max) == np.inf)
    assert bool(b.admits(0.0, -1.0)) == (float(b.k_min) == -np.inf)


def _assert_admits_its_bounds(b, max_k=np.inf):
    """admits(1, k) at each finite bound |k| <= max_k, and not just outside it."""
    for k, outward in ((float(b.k_min), -1.0), (float(b.k_max), 1.0)):
        if np.isfinite(k) and abs(k) <= max_k:
            assert b.admits(1.0, k), k
            assert not b.admits(1.0, k + outward * 1e-9 * (1 + abs(k))), k


# Regressions found by the strategies' pole kind:
# mu |y_o| / d_ro - 1 = -5.9e-17 (half an ulp); a point contact at -l* exactly at the pole
# (a lone turn in place, k_min = k_max = +inf); mu |y_o| < d_ro by an ulp where the
# library's k_min was -4e14 and the paper's k'' = +inf
@example(cfg={"mu": 0.68186298417444, "d_ro": 1.0, "y_o": -1.4665702981527025, "depth": 1.0,
              "width": 1.0, "contact": (-0.5, 0.5)})
@example(cfg={"mu": 0.5, "d_ro": 1.0, "y_o": -2.0, "depth": 1.0, "width": 1.0,
              "contact": (-0.3231905605618975, -0.3231905605618975)})
@example(cfg={"mu": 0.10546875, "d_ro": 2.345642408619006, "y_o": 22.24016505949872,
              "depth": 1.0, "width": 1.0, "contact": (-0.5, 0.5)})
@given(configurations(y_o_kinds=["pole"]))
@settings(max_examples=examples(100), deadline=None)
def test_bounds_admits_and_paper_agree_at_the_pole(cfg):
    """Within ulps of the pole, bounds, admits() and the paper's closed form agree (they did
    not: a finite k_max = 6.1e15 with admits(1, k_max) False; k_min = k_max = +inf with
    admits(0, 1) False; paper k'' = +inf an ulp inside the pole where k_min = -4e14)."""
    b = bounds_of(cfg)
    if b.feasible:
        _assert_admits_its_bounds(b)
        _assert_admits_turns_in_place(b)
        if b.regime == "closed_form":
            _assert_is_the_paper(b, cfg)


@given(configurations(contact_kinds=["point", "point_at_reach", "centre", "face_edge"]))
@settings(max_examples=examples(200), deadline=None)
def test_point_contact_is_the_closed_form_up_to_its_reach(cfg):
    """Sec. III-C: one curvature while |y_c| <= l* and the robot need not reverse, none
    beyond l* (the closed form, from outside the cone code)."""
    y_c = cfg["contact"][0]
    b = bounds_of(cfg)
    ell = half_span(cfg["mu"], cfg["d_ro"], cfg["depth"], cfg["width"])
    k = float(point_contact_curvature(cfg["mu"], cfg["d_ro"], cfg["y_o"], cfg["depth"], y_c,
                                      _gamma(cfg)))
    if abs(y_c) > ell * (1 + 1e-13):
        assert not b.feasible and np.isnan(k)
    if _near_a_boundary(cfg, 1e-13):
        return  # within rounding of l* or of a turn in place: either answer is right
    assert bool(b.feasible) == (not np.isnan(k))
    if b.feasible:
        assert b.k_min == b.k_max
        assert _same_k(b.k_max, k, cfg["y_o"], rel=1e-12)


def _q(k, y_o):
    """q = omega / v_x of the curvature k = omega / v (v = v_x (1 + y_o q)): q = k / (1 - y_o k),
    and -1 / y_o for a turn in place. q is the cut of the object's motion cone, a
    well-conditioned function of the inputs even where k is not (module docstring)."""
    k = float(k)
    return -1.0 / y_o if np.isinf(k) else k / (1.0 - y_o * k)


@given(configurations(), st.floats(-12.0, -6.0, **finite).map(lambda e: 10.0**e))
@settings(max_examples=examples(150), deadline=None)
def test_degenerate_limits_are_continuous(cfg, eps):
    """mu -> 0 and a segment shrinking to a point approach the degenerate answers."""
    b0 = bounds_of(cfg, mu=0.0)
    be = bounds_of(cfg, mu=eps)
    if b0.feasible:
        assert be.feasible
        scale = 1 + abs(float(be.k_max)) + abs(float(be.k_min))
        assert abs(float(be.k_max) - float(b0.k_max)) <= 1e3 * eps * scale
        assert abs(float(be.k_min) - float(b0.k_min)) <= 1e3 * eps * scale
    elif be.feasible:
        # a contact off the centre line becomes feasible only once it is within reach
        y1, y2 = cfg["contact"]
        reach = half_span(eps, cfg["d_ro"], cfg["depth"], cfg["width"])
        assert min(abs(y1), abs(y2)) <= reach * (1 + 1e-9)
    y1, y2 = cfg["contact"]
    half, w = cfg["width"] / 2, eps * cfg["width"]
    yc = 0.5 * (y1 + y2)
    point = bounds_of(cfg, contact=(yc, yc))
    # a segment of length 2 w that contains yc, shifted inwards at the face's edges
    lo = min(max(yc - w, -half), half - 2 * w)
    tiny = bounds_of(cfg, contact=(lo, lo + 2 * w))
    assert lo <= yc <= lo + 2 * w
    if point.feasible:
        assert tiny.feasible
        if np.isfinite(point.k_max):  # (the point rounds apart from the segment's ends)
            assert _at_least(point.k_max, tiny.k_min, cfg["y_o"])
            assert _at_least(tiny.k_max, point.k_max, cfg["y_o"])
        else:  # a lone turn in place: the segment keeps it
            assert float(tiny.k_max) == float(point.k_max) or float(tiny.k_min) == float(
                point.k_min)
        # the segment's cut of the motion cone is 2 w / c wide in q (c = l* d_ro / mu); in k
        # it is amplified by (1 - y_o k)^2 without bound near a turn in place, so compare q
        y_o = cfg["y_o"]
        q_point = _q(point.k_max, y_o)
        tol = 1e4 * eps * (1 + abs(q_point))
        assert _q(tiny.k_max, y_o) - _q(tiny.k_min, y_o) <= tol
