"""Property tests of the exact limit surface and of the bounds under it.

Drawn from the mechanics, with the degenerate cases on purpose: the strategies of
``tests/properties/strategies.py`` (point contacts, mu = 0, one-sided segments, contact
ends at the closed form's reach, the pole), contacts that end on or within eps of the
centre line, and off-centre loads (point supports with unequal loads) placed by
:meth:`~motioncone.PushConfiguration.from_pressure`.

Tolerances. The search under an exact surface works in the command angle
``psi = atan(k)`` and locates each bound by bisection to 1e-15 rad
(``docs/limit_surfaces.md``); it treats a facet as satisfied within ``EXACT_SLACK``
(1e-12 of ``mu_g N``) only where the stable set has no interior (point contacts, mu = 0).
Comparisons of two computed bounds are therefore made in ``psi`` (:func:`_same_k`), where
an infinite bound is ``+-pi/2`` and a turn-in-place pole is no singularity, to
:data:`PSI_TOL`; a bound checked against the facets themselves is held to 1e-12 (and
the few ulps by which this file's recomputation of the facets may round otherwise).

The exact path costs a few ms per configuration, so most tests draw a small batch and
make one batched call.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from motioncone import (
    EllipsoidalLimitSurface,
    ExactLimitSurface,
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
)
from motioncone.exact_bounds import EXACT_SLACK
from motioncone.motion_cone import robot_twist
from motioncone.wrench_cone import face_facets
from tests.properties.strategies import EPS, batch, bounds_of, configurations, examples, finite

#: Agreement of two computed bounds, in psi = atan(k) (radians). The bisection resolves
#: 1e-15 rad; a thin stable set (point contact, mu = 0) is an argmax of a kinked margin,
#: resolved to about 1e-12 / |d margin / d psi|: 1e-9 rad leaves room for both.
PSI_TOL = 1e-9
#: A returned bound must stick: every facet of the wrench cone >= -STICK_TOL (relative to
#: mu_g N; the slack the search allows where the stable set has no interior).
STICK_TOL = 1e-12
#: What this file's recomputation of the facets (:func:`facet_margin`: ``face_facets``
#: and one ``einsum``, in another order than the search's own margin) may differ from
#: the search's by: a few ulps of the facets' terms, which are O(1) relative to mu_g N.
#: A bound the search put exactly at ``-STICK_TOL`` may read one ulp beyond it here.
RECOMPUTED = 16 * np.finfo(float).eps
#: How far outside a finite bound (relative) a curvature must slide.
OUTSIDE = 1e-6

SLOW = settings(deadline=None)


# --------------------------------------------------------------------------- strategies

@st.composite
def rectangle_configs(draw, **kinds):
    """A configuration of the strategies module, sometimes with a contact ending on or
    within eps of the centre line (y = 0 in O) and sometimes with mu = 0 exactly."""
    cfg = draw(configurations(**kinds))
    y1, y2 = cfg["contact"]
    half = cfg["width"] / 2
    kind = draw(st.sampled_from(["as drawn"] * 6 + ["end at centre", "end near centre",
                                                   "start at centre", "start near centre"]))
    eps = draw(st.sampled_from([0.0, 1.0, -1.0])) * draw(EPS) * half
    if kind in ("end at centre", "end near centre"):
        y2 = 0.0 if kind == "end at centre" else eps
        y1 = min(y1, y2)
    elif kind in ("start at centre", "start near centre"):
        y1 = 0.0 if kind == "start at centre" else eps
        y2 = max(y2, y1)
    cfg["contact"] = (y1, y2)
    return cfg


def exact_bounds(b, **over):
    """compute_curvature_bounds of a batch under the exact surface of the rectangle."""
    return bounds_of(b, "exact", **over)


#: Leg positions in units of the footprint's sides. Not on the pushed face itself (x =
#: -1/2): a single leg there puts the centre of friction on the face (depth 0 in O).
LEG_SITES = st.tuples(st.floats(-0.49, 0.5, **finite), st.floats(-0.5, 0.5, **finite))


@st.composite
def off_centre_pushes(draw):
    """A push of a box on 1-4 legs with unequal loads, placed by its footprint."""
    depth, width = draw(st.floats(0.1, 1.0, **finite)), draw(st.floats(0.1, 1.0, **finite))
    n = draw(st.integers(1, 4))
    sites = draw(st.lists(LEG_SITES, min_size=n, max_size=n))
    pts = [(x * depth, y * width) for x, y in sites]
    loads = draw(st.lists(st.floats(0.1, 5.0, **finite), min_size=n, max_size=n))
    pressure = PressureDistribution.point_supports(pts, loads, depth=depth, width=width)
    mu = draw(st.sampled_from([0.0, 0.05, 0.2, 0.5, 1.0]))
    mu = mu if draw(st.booleans()) else draw(st.floats(0.0, 1.5, **finite))
    d_centre = depth / 2 + draw(st.floats(0.01, 2.0, **finite))
    y_centre = draw(st.floats(-0.5, 0.5, **finite))
    half = width / 2
    cy = float(pressure.centre[1])  # the centre line of O, in the footprint frame
    kind = draw(st.sampled_from(["face", "free", "point", "point on centre line",
                                 "ends on centre line", "one-sided"]))
    if kind == "face":
        contact = (-half, half)
    elif kind == "free":
        contact = tuple(sorted(draw(st.floats(-half, half, **finite)) for _ in range(2)))
    elif kind == "point":
        y = draw(st.floats(-half, half, **finite))
        contact = (y, y)
    elif kind == "point on centre line":
        contact = (cy, cy)
    elif kind == "ends on centre line":
        other = draw(st.floats(-half, half, **finite))
        contact = tuple(sorted((cy, other)))
    else:
        lo, hi = sorted(draw(st.floats(0.0, half, **finite)) for _ in range(2))
        contact = (lo, hi) if draw(st.booleans()) else (-hi, -lo)
    push = PushConfiguration.from_pressure(pressure, mu, d_centre, y_centre, contact=contact)
    return push, dict(points=pts, loads=loads, depth=depth, width=width, d_centre=d_centre,
                      y_centre=y_centre, contact=contact)


# --------------------------------------------------------------------------- helpers

def _psi(k):
    return np.arctan(np.asarray(k, dtype=float))  # +-inf -> +-pi/2


def _same_k(a, b, tol=PSI_TOL):
    """Bounds agree: both NaN, or within tol in psi = atan(k)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    both_nan = np.isnan(a) & np.isnan(b)
    with np.errstate(invalid="ignore"):
        close = np.abs(_psi(a) - _psi(b)) <= tol
    return both_nan | close


def _at_least(got, ref, tol=PSI_TOL):
    """got >= ref up to tol in psi."""
    return _psi(got) >= _psi(ref) - tol


def facet_margin(mu, d_ro, y_o, depth, width, contact, surface, k):
    """Smallest wrench-cone facet value (relative to mu_g N) at the exact wrench of the
    robot command of curvature k, and f_x: the contact sticks iff it is >= 0.

    The contact-end rows (moments about the contact ends, N m) are divided by the half
    diagonal of the object's extent in O to newtons (not by the mean radius, which is 0
    for a single support at the centre of friction); it is at least the mean radius, by
    which the search scales them, so this is no stricter than the search's own slack.
    """
    t = robot_twist(np.cos(_psi(k)), np.sin(_psi(k)), d_ro, y_o)  # v = cos psi >= 0
    w = surface.wrench_from_twist(t) / (surface.mu_g * surface.normal_force)
    contact = np.asarray(contact, float)
    facets = face_facets(np.asarray(mu, float), 0.5 * np.asarray(depth, float),
                         contact[..., 0], contact[..., 1])
    g = np.einsum("...fi,...i->...f", facets, w)
    g[..., 2:] /= 0.5 * np.hypot(depth, width)
    return np.minimum(g.min(axis=-1), w[..., 0])


def _check_bounds_stick(mu, d_ro, y_o, depth, width, contact, surface, b):
    """(a) for one configuration: finite bounds stick, 1e-6 outside them slides."""
    if not b.feasible:
        return
    for k, outward in ((float(b.k_max), 1.0), (float(b.k_min), -1.0)):
        if not np.isfinite(k):
            continue
        at = facet_margin(mu, d_ro, y_o, depth, width, contact, surface, k)
        assert at >= -STICK_TOL - RECOMPUTED, (k, at)
        out = k + outward * OUTSIDE * max(abs(k), 1e-3 / d_ro)
        # at a large |k| that step turns the twist by ~ OUTSIDE / |k| only, below the
        # margin's rounding: step the twist's direction psi = atan(k) by OUTSIDE as well,
        # and take the farther of the two (none where that passes a turn in place)
        psi_out = float(_psi(k)) + outward * OUTSIDE
        if abs(psi_out) < 0.5 * np.pi:
            out = outward * max(outward * out, outward * float(np.tan(psi_out)))
        beyond = facet_margin(mu, d_ro, y_o, depth, width, contact, surface, out)
        assert beyond < 0, (k, out, beyond)


def _check_regime(b):
    """(g) regime consistency, elementwise."""
    k_lo, k_hi = np.atleast_1d(b.k_min), np.atleast_1d(b.k_max)
    regime, feas = np.atleast_1d(b.regime), np.atleast_1d(b.feasible)
    assert np.array_equal(regime == "infeasible", np.isnan(k_lo))
    assert np.array_equal(np.isnan(k_lo), np.isnan(k_hi))
    assert np.array_equal(np.isnan(k_lo), ~feas)
    f = feas
    assert (k_lo[f] <= k_hi[f]).all()
    assert np.array_equal(regime[f] == "single_curvature", k_lo[f] == k_hi[f])
    assert np.array_equal(regime[f] == "unbounded",
                          (np.isinf(k_lo[f]) | np.isinf(k_hi[f])) & (k_lo[f] != k_hi[f]))
    # (a lone turn in place, k_min == k_max == +-inf, is single_curvature, as under the
    # ellipsoid: the docstring's "single" and "unbounded" both describe it)
    lims = np.atleast_1d(b.k_min_limit), np.atleast_1d(b.k_max_limit)
    closed = (lims[0] == "friction_edge") & (lims[1] == "friction_edge")
    finite_pair = np.isfinite(k_lo) & np.isfinite(k_hi) & (k_lo != k_hi)
    assert np.array_equal((regime == "closed_form")[finite_pair], closed[finite_pair])


# --------------------------------------------------------------------------- (a) + (g)

@given(st.lists(rectangle_configs(), min_size=1, max_size=8))
@settings(SLOW, max_examples=examples(25))
@example([{"mu": 0.07297038400710502, "d_ro": 2.0, "y_o": -27.40837981344956,
           "depth": 0.15625, "width": 0.1875, "contact": (-0.005859375, 0.005859375)}])
def test_rectangle_bounds_stick_and_slide_just_outside(cfgs):
    """(a) Every finite bound sticks (all facets >= -1e-12 at its exact wrench), and a
    curvature 1e-6 relative outside it slides; (g) the regime says what the bounds are."""
    b = exact_bounds(batch(cfgs))
    _check_regime(b)
    for i, c in enumerate(cfgs):
        surface = ExactLimitSurface.uniform_rectangle(c["depth"], c["width"])
        one = type(b)(*(np.asarray(getattr(b, f.name))[i] for f in dataclasses.fields(b)
                        if not f.kw_only), limit_surface_model=b.limit_surface_model)
        _check_bounds_stick(c["mu"], c["d_ro"], c["y_o"], c["depth"], c["width"], c["contact"],
                            surface, one)


@given(off_centre_pushes())
@settings(SLOW, max_examples=examples(25))
# friction so small (1e-303) that the stable set's interior is below rounding: the search
# takes its slack, and k' = 2.4e-12 1/m reads -1e-12 - 2e-28 here (one ulp)
@example((PushConfiguration.from_pressure(
    PressureDistribution.point_supports([(0.14276181008464398, 0.0), (0.0, 0.0),
                                         (0.0, 0.054931640625)],
                                        [1.9, 0.6678948766822168, 0.1],
                                        depth=0.28552362016928795, width=0.703125),
    9.985279144598168e-304, 0.31268368508464395, 0.0,
    contact=(0.0, 0.0020589881972153555)), None))
def test_off_centre_load_bounds_stick_and_slide_just_outside(drawn):
    """(a) and (g) for loads whose centre of friction is off the box centre."""
    push, _ = drawn
    b = compute_curvature_bounds(push)
    _check_regime(b)
    _check_bounds_stick(float(push.mu), float(push.d_ro), float(push.y_o), float(push.depth),
                        float(push.width), push.contact, push.limit_surface, b)


@given(st.lists(rectangle_configs(), min_size=1, max_size=8))
@settings(SLOW, max_examples=examples(15))
def test_thin_stable_sets_are_one_curvature(cfgs):
    """(g) A point contact or mu = 0 pins the wrench to a plane: one curvature or none,
    as under the ellipsoid (the same regime for the same degenerate mechanics)."""
    for c in cfgs:
        if c["contact"][0] != c["contact"][1]:
            c["mu"] = 0.0  # a segment: make it thin by taking the friction away
    b = exact_bounds(batch(cfgs))
    regime = np.atleast_1d(b.regime)
    assert np.isin(regime, ["single_curvature", "infeasible"]).all(), regime


# --------------------------------------------------------------------------- (b) mirror

@given(st.lists(rectangle_configs(), min_size=1, max_size=8))
@settings(SLOW, max_examples=examples(15))
def test_mirror_symmetry(cfgs):
    """(b) y_o -> -y_o and contact -> (-y_2, -y_1) swaps and negates the bounds."""
    b = batch(cfgs)
    c = b["contact"]
    got = exact_bounds(b)
    mirrored = exact_bounds(b, y_o=-b["y_o"], contact=np.stack([-c[:, 1], -c[:, 0]], axis=-1))
    assert np.array_equal(got.feasible, mirrored.feasible)
    assert _same_k(mirrored.k_max, -got.k_min).all(), (mirrored.k_max, got.k_min)
    assert _same_k(mirrored.k_min, -got.k_max).all(), (mirrored.k_min, got.k_max)
    assert np.array_equal(got.regime, mirrored.regime)
    assert np.array_equal(got.k_min_limit, mirrored.k_max_limit)


# --------------------------------------------------------------------------- (c) monotone

@given(st.lists(rectangle_configs(), min_size=1, max_size=8), st.floats(1.0, 3.0, **finite))
@settings(SLOW, max_examples=examples(15))
def test_more_friction_never_shrinks_the_interval(cfgs, factor):
    """(c) The wrench cone grows with mu, so the stable interval does."""
    b = batch(cfgs)
    less = exact_bounds(b)
    more = exact_bounds(b, mu=np.maximum(b["mu"], 1e-3) * factor)
    f = np.asarray(less.feasible)
    assert np.asarray(more.feasible)[f].all()
    assert _at_least(more.k_max, less.k_max)[f].all(), (more.k_max, less.k_max)
    assert _at_least(-more.k_min, -less.k_min)[f].all(), (more.k_min, less.k_min)


@given(st.lists(rectangle_configs(), min_size=1, max_size=8),
       st.floats(0, 1, **finite), st.floats(0, 1, **finite))
@settings(SLOW, max_examples=examples(15))
def test_longer_contact_never_shrinks_the_interval(cfgs, grow_lo, grow_hi):
    """(c) A longer contact segment holds every wrench of a shorter one it contains."""
    b = batch(cfgs)
    y1, y2 = b["contact"][:, 0], b["contact"][:, 1]
    half = b["width"] / 2
    longer = np.stack([y1 - grow_lo * (y1 + half), y2 + grow_hi * (half - y2)], axis=-1)
    longer = np.clip(longer, -half[:, None], half[:, None])
    short = exact_bounds(b)
    long_ = exact_bounds(b, contact=longer)
    f = np.asarray(short.feasible)
    assert np.asarray(long_.feasible)[f].all()
    assert _at_least(long_.k_max, short.k_max)[f].all(), (long_.k_max, short.k_max)
    assert _at_least(-long_.k_min, -short.k_min)[f].all(), (long_.k_min, short.k_min)


# --------------------------------------------------------------------------- (d) scale

#: Scale factors of (d): 1e-3..1e3, and past LENGTH_RANGE both ways (computed in units of
#: d_ro).
SCALES = st.one_of(st.floats(1e-3, 1e3, **finite), st.sampled_from([1e-80, 1e80]))


@given(st.lists(rectangle_configs(), min_size=1, max_size=8), SCALES)
@settings(SLOW, max_examples=examples(15))
def test_lengths_scale_curvature_inversely(cfgs, s):
    """(d) Scaling every length by s scales every curvature by 1/s (also past
    LENGTH_RANGE, where the computation is done in units of d_ro)."""
    b = batch(cfgs)
    got = exact_bounds(b)
    scaled = exact_bounds(b, d_ro=s * b["d_ro"], y_o=s * b["y_o"], depth=s * b["depth"],
                          width=s * b["width"], contact=s * b["contact"])
    assert np.array_equal(got.feasible, scaled.feasible)
    with np.errstate(over="ignore"):
        assert _same_k(s * scaled.k_max, got.k_max).all(), (s * scaled.k_max, got.k_max)
        assert _same_k(s * scaled.k_min, got.k_min).all(), (s * scaled.k_min, got.k_min)


@given(off_centre_pushes(), st.floats(0.01, 100.0, **finite))
@settings(SLOW, max_examples=examples(10))
def test_off_centre_load_lengths_scale_curvature_inversely(drawn, s):
    """(d) for a load distribution: scale its supports, footprint, placement and contact."""
    push, how = drawn
    # a load concentrated at one point (legs that coincide) resists no torque about it: its
    # stable set changes discontinuously with an offset of an ulp (both answers are right)
    assume(push.limit_surface.mean_radius > 1e-9 * np.hypot(how["depth"], how["width"]))
    scaled_p = PressureDistribution.point_supports(
        s * np.asarray(how["points"]), how["loads"], depth=s * how["depth"],
        width=s * how["width"])
    scaled = PushConfiguration.from_pressure(scaled_p, push.mu, s * how["d_centre"],
                                             s * how["y_centre"],
                                             contact=s * np.asarray(how["contact"]))
    got, sb = compute_curvature_bounds(push), compute_curvature_bounds(scaled)
    assert bool(got.feasible) == bool(sb.feasible)
    assert _same_k(s * sb.k_max, got.k_max) and _same_k(s * sb.k_min, got.k_min)


# --------------------------------------------------------------------------- (e) ellipsoid

#: The error study of docs/limit_surfaces.md ("How wrong is the closed form?"): uniform
#: boxes, full-face contact, y_o = 0, theta_mu in 5..40 deg, d_ro from 5 cm behind the face
#: to 2 m. Where friction edges set both bounds the ellipsoid's bound is the paper's, so
#: there the table's "paper: least" bounds the ellipsoid's relative error from below and
#: "ellipsoid: worst" (its largest overestimate) from above. Per box (depth, width): the
#: documented interval of ellipsoid / exact - 1, in per cent, widened by the table's
#: rounding (0.005 %). The 0.48 x 0.32 box has no documented lower bound: its "least"
#: (-1.55 %, at 20 deg on the study's grid) is not the least over the study's domain,
#: which reaches -2.57 % at 26 deg, 0.29 m, between the grid's 20 deg and its 30 deg
#: (contact limited); that side (the ellipsoid is the conservative one) goes unchecked.
STUDY = {
    (0.32, 0.48): (0.00, 8.90),  # uniform 0.32 x 0.48: least +0.00 %, ellipsoid worst +8.90 %
    (0.48, 0.32): (None, -0.00),  # uniform 0.48 x 0.32: ellipsoid worst -0.00 %
    (0.2, 0.8): (0.01, 58.45),  # uniform 0.20 x 0.80: least +0.01 %, ellipsoid worst +58.45 %
}
ROUNDING = 0.005


@given(st.sampled_from(sorted(STUDY)),
       st.lists(st.tuples(st.floats(5.0, 40.0, **finite), st.floats(0.0, 1.0, **finite)),
                min_size=1, max_size=8),
       st.floats(1e-3, 1e3, **finite))
@settings(SLOW, max_examples=examples(15))
def test_exact_and_ellipsoid_agree_where_friction_edges_set_both(box, draws, s):
    """(e) Within the documented error study (any scale s: the mechanics is scale-free)."""
    depth, width = box
    theta = np.radians([t for t, _ in draws])
    d_ro = np.array([depth / 2 + 0.05 + u * (2.0 - depth / 2 - 0.05) for _, u in draws])
    mu = np.tan(theta)
    common = dict(depth=s * depth, width=s * width)
    exact = compute_curvature_bounds(mu, s * d_ro, limit_surface="exact", **common)
    ell = compute_curvature_bounds(mu, s * d_ro, **common,
                                   limit_surface=EllipsoidalLimitSurface.from_rectangle(
                                       s * depth, s * width))
    both = (np.asarray(exact.regime) == "closed_form") & (np.asarray(ell.regime) == "closed_form")
    assume(both.any())
    lo, hi = STUDY[box]
    for side in ("k_max", "k_min"):
        err = 100.0 * (np.asarray(getattr(ell, side)) / np.asarray(getattr(exact, side)) - 1.0)
        err = err[both]
        assert (err <= hi + ROUNDING).all(), (err, box)
        assert lo is None or (err >= lo - ROUNDING).all(), (err, box)


# --------------------------------------------------------------------------- (f) inverse

@st.composite
def twists(draw):
    """Twists whose rotation centre is anywhere: far (near-translations), on the support,
    at its corners and edges, at its centre (pure rotation), and pure translations."""
    depth = draw(st.floats(0.05, 1.0, **finite))
    # aspect ratios up to 10: beyond, see test_twist_from_wrench_of_a_thin_rectangle
    width = draw(st.floats(max(0.05, depth / 10), min(1.0, 10 * depth), **finite))
    a, b = depth / 2, width / 2
    kind = draw(st.sampled_from(["random", "centre on support", "corner", "edge",
                                 "translation", "pure rotation", "far"]))
    omega = draw(st.sampled_from([1.0, -1.0])) * draw(st.floats(0.1, 10.0, **finite))
    if kind == "random":
        t = [draw(st.floats(-1, 1, **finite)) for _ in range(2)] + [omega]
        assume(np.linalg.norm(t) > 1e-3)
        return depth, width, np.array(t)
    if kind == "translation":
        ang = draw(st.floats(-np.pi, np.pi, **finite))
        return depth, width, np.array([np.cos(ang), np.sin(ang), 0.0])
    if kind == "pure rotation":
        return depth, width, np.array([0.0, 0.0, omega])
    if kind == "centre on support":
        c = (draw(st.floats(-a, a, **finite)), draw(st.floats(-b, b, **finite)))
    elif kind == "corner":
        c = (draw(st.sampled_from([-a, a])), draw(st.sampled_from([-b, b])))
    elif kind == "edge":
        c = (draw(st.sampled_from([-a, a])), draw(st.floats(-b, b, **finite)))
    else:
        r = draw(st.floats(2.0, 1e4, **finite)) * (a + b)
        ang = draw(st.floats(-np.pi, np.pi, **finite))
        c = (r * np.cos(ang), r * np.sin(ang))
    # rotation omega about the centre c: v = omega z x (r - c) at r = 0
    return depth, width, np.array([omega * c[1], -omega * c[0], omega])


@given(st.lists(twists(), min_size=1, max_size=6))
@settings(SLOW, max_examples=examples(30))
# nearly a translation of a 10:1 rectangle across its long side: the surface nearly flat
# there, 4.8e-8 off when Newton stopped at |gradient| <= 1e-11
@example([(0.5, 0.05, np.array([0.0, -95.7, 1.0]))])
def test_twist_from_wrench_inverts_wrench_from_twist(drawn):
    """(f) The twist of the exact wrench of a twist is that twist (directions to 1e-8)."""
    for depth, width, t in drawn:
        ls = ExactLimitSurface.uniform_rectangle(depth, width)
        back = ls.twist_from_wrench(ls.wrench_from_twist(t))
        assert np.isfinite(back).all(), (depth, width, t, back)
        u, v = t / np.linalg.norm(t), back / np.linalg.norm(back)
        assert np.linalg.norm(u - v) <= 1e-8, (depth, width, t, back)


def test_twist_from_wrench_at_a_vertex_of_two_supports():
    """(f) Two nearly symmetric supports, a nearly pure torque: a vertex of the faceted
    surface, where the Hessian is near-singular and a Newton step from |gradient| 1e-11 is
    noise (it turned the twist so that its wrench was a pure force, 89.9 deg off). The
    twist returned must have the wrench asked for (its direction is not unique there)."""
    legs = PressureDistribution.point_supports(
        [(-0.04101781482004339, 0.2327667812694154), (0.04098298235291028, -0.2325691149311715)],
        [0.4997876089725101, 0.5002123910274899], depth=0.6, width=0.6)
    ls = ExactLimitSurface(legs)
    w = ls.wrench_from_twist([0.013802874487103491, 0.0024326113532772563, 0.3605200715291141])
    back = ls.wrench_from_twist(ls.twist_from_wrench(w))
    cos = w @ back / (np.linalg.norm(w) * np.linalg.norm(back))
    assert np.arccos(min(cos, 1.0)) <= 1e-6


def test_twist_from_wrench_of_a_thin_rectangle():
    """(f) beyond the aspect ratios the hypothesis test draws: a 0.96484375 x 0.05 rectangle
    rotating about (1.01484375, 0), where the surface is nearly flat (Newton stopped at
    |gradient| <= 1e-11 left the direction 1.41e-8 off; one step more takes it to 1e-13)."""
    ls = ExactLimitSurface.uniform_rectangle(0.96484375, 0.05)
    t = np.array([0.0, -1.01484375, 1.0])
    back = ls.twist_from_wrench(ls.wrench_from_twist(t))
    u, v = t / np.linalg.norm(t), back / np.linalg.norm(back)
    assert np.linalg.norm(u - v) <= 1e-8


def test_twist_from_wrench_of_point_supports():
    """(f) for a faceted surface: every wrench direction has a twist normal to it.

    The certificate is the gauge duality of convex sets: the normal ``t`` at the boundary
    point in the direction of ``w`` maximises ``w . t / h(t)`` over all twists, with the
    support function ``h(t) = w(t) . t`` (the dissipation); so no sampled twist may do
    better. Formerly NaN (Newton's Hessian is singular on a flat piece or at a kink).
    """
    two = PressureDistribution.point_supports([(-0.1, 0.0), (0.1, 0.0)], [1, 1], depth=0.32,
                                              width=0.48)
    ls = ExactLimitSurface(two)
    samples = np.random.default_rng(1).normal(size=(4000, 3)) * [1.0, 1.0, 10.0]

    def ratio(w, t):
        t = np.atleast_2d(t)
        return (t @ w) / np.einsum("ij,ij->i", ls.wrench_from_twist(t), t)

    leg = two.points_O[1]
    about_leg = np.array([leg[1], -leg[0], 1.0])  # rotation about the leg at (0.1, 0)
    for w in (np.array([0.1, 0.2, 0.05]), ls.wrench_from_twist(about_leg)):
        t = ls.twist_from_wrench(w)
        assert np.isfinite(t).all(), t
        assert ratio(w, t)[0] >= ratio(w, samples).max() * (1 - 1e-9)


@pytest.mark.parametrize("cfg, s", [
    (dict(mu=1.0, d_ro=3.0, y_o=-0.046875, depth=1.0, width=0.5, contact=(-0.125, -0.125)),
     119.0),
    (dict(mu=1.0, d_ro=0.5, y_o=-0.25, depth=0.25, width=1.0, contact=(-0.125, -0.125)),
     1e-3),
])
def test_point_contact_of_a_large_or_small_object(cfg, s):
    """(d) for point contacts of a large and a small object: regressions (f39e9c5 searches
    in psi = atan(k d_ro); before, both were 'infeasible' while the push at scale 1 sticks
    at one curvature)."""
    b = batch([cfg])
    ref = exact_bounds(b)
    scaled = exact_bounds(b, d_ro=s * b["d_ro"], y_o=s * b["y_o"], depth=s * b["depth"],
                          width=s * b["width"], contact=s * b["contact"])
    assert ref.regime[0] == "single_curvature"
    assert scaled.regime[0] == "single_curvature"
    assert _same_k(s * scaled.k_max, ref.k_max).all()


def test_stick_tolerance_is_the_searchs_slack():
    """The 1e-12 of (a) is the slack the search documents, not a number tuned here."""
    assert pytest.approx(EXACT_SLACK) == STICK_TOL
