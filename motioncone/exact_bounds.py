"""The curvature bounds under a limit surface that is no ellipsoid: the root search.

The contact sticks at a command angle ``psi = atan(k d_ro)`` iff the smallest facet value
of the contact's wrench cone at the surface's wrench (the protocol's ``unit_wrench``)
is >= 0. Each bound is the edge of that set: bracketed from the ellipsoid's
bounds of the same ``rho`` and located by :func:`~motioncone.numerics.bracket_root`
(:func:`_exact_fast`), a root of the pinned facet where the set is thin
(:func:`_exact_thin`), and a scan with golden section and bisection for the rest
(:func:`_exact_scan`). :func:`exact_bounds` evaluates a batch in chunks of
:data:`EXACT_CHUNK`; one configuration of a uniform rectangle takes the scalar path of
:mod:`motioncone.scalar_bounds`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._checks import FloatArray
from .bounds_result import (
    FACET_LIMIT,
    LIMIT_END,
    LIMIT_FRICTION,
    LIMIT_NONE,
    CurvatureBounds,
    bounds_result,
    regime_codes,
)
from .limit_surface import LimitSurface, mean_radius_of_half_sides
from .motion_cone import curvature_of_command_angle, face_motion_cone_cut, robot_twist
from .numerics import bracket_root
from .push import PushConfiguration
from .wrench_cone import face_facets

#: :data:`~motioncone.bounds_result.FACET_LIMIT` as an array to index with facet numbers.
_FACET_CODES = np.array(FACET_LIMIT, dtype=np.int8)

__all__ = ["EXACT_BRACKET", "EXACT_CHUNK", "EXACT_GRID", "EXACT_MIN_SPAN", "EXACT_PIN_TOL",
           "EXACT_PSI_TOL", "EXACT_ROOM", "EXACT_SLACK", "EXACT_STICK", "exact_bounds",
           "exact_columns"]

#: Command angles ``psi = atan(k d_ro)`` of the scan of the fallback search (used where
#: the ellipsoid gives no bracket: see :func:`_exact_chunk`).
EXACT_GRID = 65
#: Slack, relative to the force scale ``mu_g N``, within which a wrench-cone facet counts
#: as satisfied when the stable set has no interior (point contacts, ``mu == 0``).
EXACT_SLACK = 1e-12
#: Facet margin of the most stable command (in units of ``mu_g N``) above which the
#: fast bracketed search is trusted and the golden-section refinement is skipped: a
#: stable set with this much room is not thin.
EXACT_ROOM = 1e3 * EXACT_SLACK
#: Configurations per chunk on the exact-limit-surface path (each is evaluated at about
#: twenty command angles, a few hundred where the fallback search runs).
EXACT_CHUNK = 4096
#: Width, in ``psi = atan(k d_ro)`` (radians), of the final bracket of each bound; the
#: bound returned is the bracket's stable end (and one ulp inwards).
EXACT_PSI_TOL = 1e-13
#: The same for the one curvature of a thin stable set (a root of the pinned facet, which
#: must vanish there to within :data:`EXACT_SLACK`: a bracket this narrow leaves it about
#: 1e-15 times its slope in ``psi``).
EXACT_PIN_TOL = 1e-15
#: The search for an exact bound starts from the ellipsoid's, this fraction of the
#: ellipsoid's half-interval (in ``psi``) inside and outside it: the two surfaces' bounds
#: differ by about 10 % (``docs/limit_surfaces.md``); a miss only widens the bracket.
EXACT_BRACKET = 0.15
#: Smallest half-interval, in ``psi`` (radians), that :data:`EXACT_BRACKET` scales (the
#: ellipsoid's interval may be a single curvature where the exact one is not).
EXACT_MIN_SPAN = 0.02


def _exact_margin(
    w: FloatArray, mu: FloatArray, a: FloatArray, y1: FloatArray, y2: FloatArray,
    rho: FloatArray, pinned: NDArray[np.bool_],
) -> tuple[FloatArray, NDArray[np.intp]]:
    """Smallest wrench-cone facet value of wrenches ``w`` and which facet it is.

    The facets are :func:`~motioncone.wrench_cone.face_facets` (the contact-end rows
    scaled by ``1/rho`` to newtons) and ``f_x >= 0``. Where the cone is pinned to a
    plane (a point contact's ends, ``mu == 0``'s friction edges) the pair is the
    equality ``-|n . w|``.
    """
    facets = face_facets(mu, a, y1, y2)  # (M, 1, 4, 3) against w (M, G, 3)
    g = np.einsum("...fi,...i->...f", facets, w)
    g[..., 2:] /= rho[..., None]  # N m -> N (rho > 0: see _exact_chunk)
    point, frictionless = pinned
    g[..., 2] = np.where(point, -np.abs(g[..., 3]), g[..., 2])
    g[..., 3] = np.where(point, g[..., 2], g[..., 3])
    g[..., 0] = np.where(frictionless, -np.abs(g[..., 1]), g[..., 0])
    g[..., 1] = np.where(frictionless, g[..., 0], g[..., 1])
    g = np.concatenate([g, w[..., :1]], axis=-1)
    return g.min(axis=-1), g.argmin(axis=-1)


#: Fraction of its terms' size ``sum_i |n_i w_i|`` that every facet value ``n . w`` keeps
#: at a finite bound of a stable set with an interior, evaluated in floating point: ten
#: times the largest error of the uniform rectangle's facet values against a 60-digit
#: reference of its closed form (1.0e-14 of ``mu_g N``, ``benchmarks/inward_rounding.py``),
#: so that the bound sticks in exact arithmetic too; it moves a bound by about 1e-13 of
#: its size.
EXACT_STICK = 1e-13
#: The allowance, relative to the size of a facet's own terms ``sum_i |n_i w_i|``, that a
#: bound keeps where :data:`EXACT_STICK` does not fit in the stable set (tiny friction, a
#: set narrower than about 1e-12 rad): a hundred times the rounding of the facet's sum,
#: so that a bound bisected to its last ulps is not left on the sliding side of a facet
#: it crosses there. It does not cover a torque's absolute error: no float certificate
#: fits such a set.
EXACT_STICK_FINE = 1e-14
#: Rounds of the check-and-step that moves a bound inside :data:`EXACT_STICK`.
EXACT_STICK_ROUNDS = 12
#: Factor by which each failed step grows at least (a slope below the margin's rounding,
#: near the pole, gives no usable step: the bound then moves geometrically).
EXACT_STICK_GROWTH = 8.0
#: First geometric step, relative to ``max(|k|, 1/d_ro)`` (a few ulps).
EXACT_STICK_GEO = 1e-15
#: Rise of the probed margin, relative to ``|g|``, above which its slope is used.
STICK_USABLE = 0.25
#: Relative step of the finite difference that measures a facet's slope in ``k``.
EXACT_STICK_DK = 1e-9
#: Halvings of the edge bisection at most: from a grid step (0.05 rad) to 1e-31 rad.
EXACT_EDGE_STEPS = 100
#: Steps of the golden section at most: from two grid steps (0.1 rad) to 1e-27 rad.
EXACT_GOLDEN_STEPS = 130


def _golden_tol(lo: FloatArray, hi: FloatArray) -> FloatArray:
    """Width at which a golden-section bracket has converged: four ulps of its ends."""
    return np.maximum(4.0 * np.spacing(np.maximum(np.abs(lo), np.abs(hi))), 1e-300)


def _exact_most_stable(margin: Any, thin: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
    """The command angle of largest facet margin: grid, then golden section where thin."""
    psi = np.linspace(-np.pi / 2, np.pi / 2, EXACT_GRID)[None, :]
    h_grid = margin(psi)[0]
    j = np.argmax(h_grid, axis=1)
    # the grid's own points, not psi_0 + i step (which is off by up to 4e-15 rad: a stable
    # set narrower than that, tiny mu about psi = 0, would fall outside the bracket)
    lo = psi[0, np.maximum(j - 1, 0)][:, None]
    hi = psi[0, np.minimum(j + 1, EXACT_GRID - 1)][:, None]
    r = (np.sqrt(5) - 1) / 2
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1, f2 = margin(x1)[0], margin(x2)[0]
    needs = ((h_grid.max(axis=1) <= EXACT_ROOM) | thin[:, 0])[:, None]
    # each row until its own bracket is a few ulps wide (a stable set narrower than an
    # absolute tolerance, mu -> 0+ about psi = 0, is found); a row that does not need
    # the refinement, or has converged, is left as it is, so no row depends on the others
    live = needs & (hi - lo > _golden_tol(lo, hi))
    for _ in range(EXACT_GOLDEN_STEPS if live.any() else 0):
        left = f1 > f2  # the maximum lies in [lo, x2]
        hi = np.where(live & left, x2, hi)
        lo = np.where(live & ~left, x1, lo)
        xn = np.where(left, hi - r * (hi - lo), lo + r * (hi - lo))
        fn = margin(xn)[0]
        x1, x2 = np.where(live, np.where(left, xn, x2), x1), np.where(
            live, np.where(left, x1, xn), x2)
        f1, f2 = np.where(live, np.where(left, fn, f2), f1), np.where(
            live, np.where(left, f1, fn), f2)
        live &= hi - lo > _golden_tol(lo, hi)
        if not live.any():
            break
    best = 0.5 * (lo + hi)
    h_best = margin(best)[0]
    grid_better = h_grid.max(axis=1, keepdims=True) >= h_best
    best = np.where(grid_better, psi[0, j][:, None], best)
    return best, np.maximum(h_best, h_grid.max(axis=1, keepdims=True))


def _exact_edges(
    margin: Any, best: FloatArray, strict: NDArray[np.bool_]
) -> tuple[FloatArray, NDArray[np.bool_], NDArray[np.intp]]:
    """Bisect from the most stable angle to the edges of stability, both sides at once.

    The returned edge angles are on the stable side: the facet margin there is >= 0
    (>= ``-EXACT_SLACK`` where ``strict`` is False), so the bounds are rounded inwards.
    """
    psi = np.linspace(-np.pi / 2, np.pi / 2, EXACT_GRID)[None, :]
    threshold = np.where(strict, 0.0, -EXACT_SLACK)
    h_grid = margin(psi)[0]
    offset = psi - best
    below = (offset < 0) & (h_grid < threshold)
    above = (offset > 0) & (h_grid < threshold)
    k_lo = np.where(below.any(axis=1), EXACT_GRID - 1 - np.argmax(below[:, ::-1], axis=1), -1)
    k_hi = np.where(above.any(axis=1), np.argmax(above, axis=1), -1)
    bounded = np.stack([k_lo >= 0, k_hi >= 0], axis=1)
    ends = np.array([[-np.pi / 2, np.pi / 2]])
    # the outer end is the grid point found unstable, exactly: psi_0 + i step differs from
    # it by up to 4e-15 rad, which puts it on the other side of the most stable angle of a
    # stable set narrower than that (tiny mu with a contact end on the centre line), and
    # the bisection then finds the opposite edge
    grid_pt = psi[0, np.maximum(np.stack([k_lo, k_hi], axis=1), 0)]
    outer = np.where(bounded, grid_pt, ends)
    inner = np.repeat(best, 2, axis=1)
    for step_no in range(EXACT_EDGE_STEPS):  # from a grid step (0.05 rad) to an ulp
        mid = 0.5 * (inner + outer)
        ok = margin(mid)[0] >= threshold
        inner = np.where(ok, mid, inner)
        outer = np.where(ok, outer, mid)
        # 46 halvings reach 1e-15 rad; an edge near psi = 0 (a stable set of tiny mu)
        # needs more to be resolved to its own ulps (once there, a halving changes nothing)
        if step_no >= 45 and np.all(np.abs(outer - inner) <= _golden_tol(inner, outer)):
            break
    which = margin(outer)[1]
    return np.where(bounded, inner, ends), bounded, which


class _ExactCase:
    """Flattened configurations of one chunk and the exact surface: the facet margin.

    ``facets`` are :func:`~motioncone.wrench_cone.face_facets` with the contact-end rows
    divided by ``rho`` (N m -> N), so every facet value is relative to ``mu_g N``.
    """

    def __init__(self, cols: list[FloatArray], surface: LimitSurface) -> None:
        mu, d, y, dep, y1, y2, *sides = cols
        self.mu, self.d, self.y, self.dep, self.y1, self.y2 = mu, d, y, dep, y1, y2
        self.surface = surface
        self.sides = (sides[0], sides[1]) if sides else None
        rho = np.broadcast_to(np.asarray(surface.mean_radius if self.sides is None else
                                         mean_radius_of_half_sides(*self.sides)), d.shape)
        # a load concentrated at the centre of friction has mean radius 0: the half-depth
        # then turns the contact-end rows into newtons
        self.rho = np.where(rho > 0, rho, 0.5 * dep)
        facets = face_facets(mu, 0.5 * dep, y1, y2)
        facets[:, 2:] /= self.rho[:, None, None]
        self.facets = facets

    def values(self, psi: FloatArray, rows: NDArray[np.intp]) -> FloatArray:
        """Facet values (k, 5) -- the four facets and ``f_x`` -- at angles ``psi`` (k,)."""
        d = self.d[rows]
        t = robot_twist(np.cos(psi), np.sin(psi) / d, d, self.y[rows])
        sides = None if self.sides is None else (self.sides[0][rows], self.sides[1][rows])
        w = self.surface.unit_wrench(t, sides)
        g = np.einsum("kfi,ki->kf", self.facets[rows], w)
        return np.concatenate([g, w[:, :1]], axis=1)

    def margin(self, psi: FloatArray, rows: NDArray[np.intp]) -> FloatArray:
        """Smallest facet value: >= 0 iff the contact sticks at ``psi``."""
        return self.values(psi, rows).min(axis=1)

    def margin_at_k(self, k: FloatArray, rows: NDArray[np.intp],
                    fine: bool = False) -> FloatArray:
        """Smallest stick margin at the command ``(v, omega) = (1, k)`` (k finite).

        Each facet value less :data:`EXACT_STICK` times the size of its terms
        ``sum_i |n_i w_i| + |n_tau| 4 rho (|f_x| + |f_y|)`` (the last for a torque's
        absolute error; ``f_x`` less that share of itself): >= 0 where the bound keeps
        its rounding's allowance. ``fine``: :data:`EXACT_STICK_FINE` of
        ``sum_i |n_i w_i|`` instead (a set too narrow for that allowance).
        """
        d = self.d[rows]
        t = robot_twist(np.ones_like(k), k, d, self.y[rows])
        sides = None if self.sides is None else (self.sides[0][rows], self.sides[1][rows])
        w = self.surface.unit_wrench(t, sides)
        f = self.facets[rows]
        g = np.einsum("kfi,ki->kf", f, w)
        size = np.einsum("kfi,ki->kf", np.abs(f), np.abs(w))
        if fine:
            g -= EXACT_STICK_FINE * size
            return np.minimum(g.min(axis=1), (1.0 - EXACT_STICK_FINE) * w[:, 0])
        # a torque carries an absolute error of about eps L |f| (L = 4 rho, the object's
        # size: sums of moments of both signs), also where it is itself near 0
        size += np.abs(f[..., 2]) * (4.0 * self.rho[rows] * np.abs(w[:, :2]).sum(axis=1))[:, None]
        g -= EXACT_STICK * size
        return np.minimum(g.min(axis=1), (1.0 - EXACT_STICK) * w[:, 0])


def stick_step(g: Any, g_probe: Any, dk: Any, k: Any, d: Any, last: Any) -> Any:
    """The step inwards that lifts a stick margin ``g`` to 0.

    The stick margin: facet values less their share of :data:`EXACT_STICK`. Where the
    margin ``g_probe`` a step ``dk`` further in has risen by a resolvable amount
    (:data:`STICK_USABLE` of ``|g|``; the probe asks for eight times ``|g|``), the step
    of that slope with a sixteenth to spare, and at least
    twice the ``last`` one; elsewhere (a slope lost in the rounding, near the pole) a
    geometric step independent of the rounding, ``EXACT_STICK_GEO max(|k|, 1/d_ro)``
    growing :data:`EXACT_STICK_GROWTH`-fold per round.
    """
    g, dk = np.asarray(g, dtype=float), np.asarray(dk, dtype=float)
    rise = g_probe - g
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        usable = rise > STICK_USABLE * np.abs(g)
        step = np.where(usable, -1.0625 * g * dk / np.where(usable, rise, 1.0), 0.0)
        geo = np.maximum(EXACT_STICK_GEO * np.maximum(np.abs(k), 1.0 / d),
                         EXACT_STICK_GROWTH * last)
        return np.where(usable, np.maximum(step, 2.0 * last), geo)


def stick_probe(k: Any, g: Any, d: Any) -> Any:
    """Step of the finite difference at a bound ``k`` with stick margin ``g < 0``.

    :data:`EXACT_STICK_DK` of ``max(|k|, 1/d_ro)``, or less where the margin is small
    (eight times the step its own size asks for, ``|g|`` in ``psi = atan(k d_ro)``, so
    ``|g| (1 + (k d_ro)^2) / d_ro`` in ``k``: the probe stays on the same facet of a
    narrow set).
    """
    kd = k * d
    return np.minimum(EXACT_STICK_DK * np.maximum(np.abs(k), 1.0 / d),
                      np.maximum(8.0 * np.abs(g) * (1.0 + kd * kd) / d, 1e-300))


def _stick_side(case: _ExactCase, k: FloatArray, sign: float, rows: NDArray[np.intp],
                fine: bool) -> tuple[FloatArray, NDArray[np.intp]]:
    """One side of :func:`_stick_inwards` (``sign`` +1 for ``k_min``).

    Returns the bounds ``k`` with those of ``rows`` moved, and the rows that did not get
    there.
    """
    k = k.copy()
    live = rows[np.isfinite(k[rows])]
    last = np.zeros(k.shape)
    for _ in range(EXACT_STICK_ROUNDS + 1):
        if not live.size:
            break
        g = case.margin_at_k(k[live], live, fine)
        fail = ~(g >= 0)
        live, g = live[fail], g[fail]
        if not live.size or _ == EXACT_STICK_ROUNDS:
            break
        dk = stick_probe(k[live], g, case.d[live])
        probe = case.margin_at_k(k[live] + sign * dk, live, fine)
        last[live] = stick_step(g, probe, dk, k[live], case.d[live], last[live])
        k[live] = np.nextafter(k[live] + sign * last[live], sign * np.inf)
    return k, live


def _stick_inwards(case: _ExactCase, k_lo: FloatArray, k_hi: FloatArray,
                   rows: NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
    """Finite bounds of ``rows`` moved inwards until every facet keeps EXACT_STICK.

    A check-and-step in ``k``: where a facet at ``(1, k)`` keeps less than
    :data:`EXACT_STICK` of its terms' size (:meth:`_ExactCase.margin_at_k`), the bound
    moves by :func:`stick_step` (and an ulp), at most :data:`EXACT_STICK_ROUNDS` times.
    A bound that does not get there, or a pair that would cross (a set narrower than
    the step), is moved the same way to keep :data:`EXACT_STICK_FINE` instead; where
    that fails too, or the pair would cross again, it is left as it was.
    """
    (lo, lo_fail), (hi, hi_fail) = (_stick_side(case, k, sign, rows, False)
                                    for k, sign in ((k_lo, 1.0), (k_hi, -1.0)))
    crossed_rows = np.flatnonzero(lo > hi)
    redo = [np.union1d(lo_fail, crossed_rows), np.union1d(hi_fail, crossed_rows)]
    for k, start, sign, again in ((lo, k_lo, 1.0, redo[0]), (hi, k_hi, -1.0, redo[1])):
        if again.size:
            fine, fail = _stick_side(case, start, sign, again, True)
            k[again] = fine[again]
            k[fail] = start[fail]
    crossed = lo > hi
    lo[crossed], hi[crossed] = k_lo[crossed], k_hi[crossed]
    return lo, hi


def _ellipsoid_guess(case: _ExactCase) -> tuple[Any, ...]:
    """The ellipsoid's bounds in ``psi``, whether it has any, its point-contact angle.

    The ellipsoid of the same ``rho``; the point-contact angle is that of its
    contact-end plane ``q = -y_1 / c``. Last, the facet that sets each of its bounds
    (indices into the rows of :func:`~motioncone.wrench_cone.face_facets`: a friction
    edge or a contact end), as (k_max's, k_min's).
    """
    cut = face_motion_cone_cut(case.mu, case.d, case.dep, case.rho, case.y1, case.y2)

    def psi(q: FloatArray) -> FloatArray:  # k d_ro = q d_ro / (1 + y_o q), v >= 0
        return np.clip(np.arctan2(q * case.d, 1.0 + case.y * q), -np.pi / 2, np.pi / 2)

    facets = np.stack([np.where(cut.hi_friction, 0, 2), np.where(cut.lo_friction, 1, 3)])
    return (psi(cut.q_lo), psi(cut.q_hi), cut.q_lo <= cut.q_hi, psi(-case.y1 / cut.end_scale),
            facets)


def _exact_crossing(case: _ExactCase, rows: NDArray[np.intp], lo_e: FloatArray,
                    hi_e: FloatArray, facets: NDArray[np.intp]) -> tuple[Any, ...]:
    """The most stable angle where the ellipsoid has no interval: two facets crossing.

    The facet that bounds ``k_max`` falls with ``psi``, the one that bounds ``k_min``
    rises; the smaller of the two is largest where they are equal, a root of their
    difference, bracketed around the ellipsoid's two angles. Returns that angle, the
    margin there, and whether it is trustworthy: a bracket was found and one of the two
    facets is the smallest there (else the scan decides).
    """
    lo, hi = np.minimum(lo_e[rows], hi_e[rows]), np.maximum(lo_e[rows], hi_e[rows])
    step = np.maximum(EXACT_BRACKET * (hi - lo), EXACT_MIN_SPAN)
    end = np.pi / 2
    pts = np.stack([np.full_like(lo, -end), np.clip(lo - step, -end, end),
                    np.clip(hi + step, -end, end), np.full_like(lo, end)], axis=1)
    f_hi, f_lo = facets[0][rows], facets[1][rows]

    def diff(x: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
        g = case.values(x, rows[idx])
        i = np.arange(len(idx))
        return g[i, f_hi[idx]] - g[i, f_lo[idx]]

    n = rows.size
    d = diff(pts.ravel(), np.repeat(np.arange(n), 4)).reshape(-1, 4)
    change = (d[:, :-1] >= 0) & (d[:, 1:] < 0)
    j = np.array([1, 0, 2])[np.argmax(change[:, [1, 0, 2]], axis=1)]
    i = np.arange(n)
    best, _ = bracket_root(diff, pts[i, j], pts[i, j + 1], d[i, j], d[i, j + 1], EXACT_PSI_TOL)
    g = case.values(best, rows)
    lowest = np.argmin(g, axis=1)
    trusted = change.any(axis=1) & ((lowest == f_hi) | (lowest == f_lo))
    return best, g.min(axis=1), trusted


def _exact_fast(case: _ExactCase, rows: NDArray[np.intp], lo_e: FloatArray,
                hi_e: FloatArray) -> tuple[Any, ...]:
    """Bounds of configurations ``rows`` (with an interior), from the ellipsoid's bounds.

    The margin at the middle ``c`` of the ellipsoid's interval, and on each side at its
    bound -+ :data:`EXACT_BRACKET` of its half-width and at the turn in place, in one
    evaluation; the first unstable one of ``c``, inside, outside, the end and the point
    before it bracket the edge, which :func:`~motioncone.numerics.bracket_root` locates.
    Returns the edges in
    ``psi``, whether each side is bounded, the facet that bounds it, ``c``, and which
    rows had a stable middle (the others need the fallback search).
    """
    lo_e, hi_e = lo_e[rows], hi_e[rows]
    c = 0.5 * (lo_e + hi_e)
    half = np.maximum(0.5 * (hi_e - lo_e), EXACT_MIN_SPAN)
    end = np.pi / 2
    hi_pts = [np.clip(hi_e + s * EXACT_BRACKET * half, c, end) for s in (-1.0, 1.0)]
    lo_pts = [np.clip(lo_e - s * EXACT_BRACKET * half, -end, c) for s in (-1.0, 1.0)]
    pts = np.stack([c, *hi_pts, np.full_like(c, end), *lo_pts, np.full_like(c, -end)], axis=1)
    h = case.margin(pts.ravel(), np.repeat(rows, 7)).reshape(-1, 7)
    ok = h[:, 0] > EXACT_ROOM  # a stable middle with room: else the fallback
    seq = np.stack([pts[:, [0, 1, 2, 3]], pts[:, [0, 4, 5, 6]]], axis=1)  # (k, side, 4)
    h_seq = np.stack([h[:, [0, 1, 2, 3]], h[:, [0, 4, 5, 6]]], axis=1)
    unstable = h_seq < 0
    bounded = unstable.any(axis=2)
    j = np.where(bounded, np.argmax(unstable, axis=2), 3)
    take = np.take_along_axis
    outer = take(seq, j[..., None], axis=2)[..., 0]
    inner = take(seq, np.maximum(j - 1, 0)[..., None], axis=2)[..., 0]
    f_out = take(h_seq, j[..., None], axis=2)[..., 0]
    f_in = take(h_seq, np.maximum(j - 1, 0)[..., None], axis=2)[..., 0]
    run = bounded & ok[:, None]
    side_rows = np.broadcast_to(rows[:, None], run.shape)[run]
    edges = outer.copy()  # an unbounded side: the turn in place
    which = np.zeros(run.shape, dtype=np.intp)
    if side_rows.size:
        root_in, root_out = bracket_root(lambda x, i: case.margin(x, side_rows[i]),
                                          inner[run], outer[run], f_in[run], f_out[run],
                                          EXACT_PSI_TOL)
        edges[run] = root_in
        which[run] = np.argmin(case.values(root_out, side_rows), axis=1)
    return edges, bounded, which, c, ok


def _exact_thin(case: _ExactCase, rows: NDArray[np.intp],
                psi_end: FloatArray) -> tuple[FloatArray, NDArray[np.bool_], NDArray[np.bool_]]:
    """The one curvature of point contacts and ``mu == 0`` (rows), pinned by an equality.

    ``mu == 0``: ``f_y = 0``, which a pure push (``psi = 0``) meets exactly. A point
    contact: the root of its contact-end facet, bracketed around the ellipsoid's angle
    ``psi_end`` (or towards the turns in place). Returns the angle, whether the other
    facets hold there within :data:`EXACT_SLACK`, and which rows found a bracket.
    """
    psi = np.zeros(rows.size)
    found = np.ones(rows.size, dtype=bool)
    point = np.flatnonzero(case.mu[rows] != 0)  # mu == 0 rows keep psi = 0
    if point.size:
        pr = rows[point]
        p = psi_end[pr]
        step = EXACT_BRACKET * np.maximum(np.abs(p), 10 * EXACT_MIN_SPAN)
        pts = np.stack([np.full_like(p, -np.pi / 2), np.clip(p - step, -np.pi / 2, np.pi / 2),
                        np.clip(p + step, -np.pi / 2, np.pi / 2), np.full_like(p, np.pi / 2)],
                       axis=1)
        g = case.values(pts.ravel(), np.repeat(pr, 4))[:, 3].reshape(-1, 4)
        change = np.signbit(g[:, :-1]) != np.signbit(g[:, 1:])
        pair = np.argmax(change[:, [1, 0, 2]], axis=1)  # around p first
        j = np.array([1, 0, 2])[pair]
        found[point] = change.any(axis=1)
        i = np.arange(p.size)
        orient = np.where(g[i, j] >= 0, 1.0, -1.0)  # the pinned facet, positive at pts[j]

        def pinned(x: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
            return orient[idx] * case.values(x, pr[idx])[:, 3]

        ends = bracket_root(pinned, pts[i, j], pts[i, j + 1], np.abs(g[i, j]),
                             -np.abs(g[i, j + 1]), EXACT_PIN_TOL)
        g_ends = [np.abs(pinned(x, i)) for x in ends]
        root_in = np.where(g_ends[0] <= g_ends[1], ends[0], ends[1])
        psi[point] = root_in
    g = case.values(psi, rows)
    pin_end, pin_fric = case.y1[rows] == case.y2[rows], case.mu[rows] == 0
    g[:, 2] = np.where(pin_end, -np.abs(g[:, 3]), g[:, 2])
    g[:, 3] = np.where(pin_end, g[:, 2], g[:, 3])
    g[:, 0] = np.where(pin_fric, -np.abs(g[:, 1]), g[:, 0])
    g[:, 1] = np.where(pin_fric, g[:, 0], g[:, 1])
    return psi, g.min(axis=1) >= -EXACT_SLACK, found


def _exact_scan(
    cfg: list[FloatArray], surface: LimitSurface
) -> tuple[NDArray[Any], ...]:
    """The fallback search: a scan of :data:`EXACT_GRID` angles, golden section, bisection.

    Bounds and limit codes of flattened configurations, for those the ellipsoid gives no
    bracket (it has no interval, or the exact surface is unstable at its middle).
    """
    mu, d, y, dep, y1, y2, *sides = (np.asarray(x, float)[:, None] for x in cfg)
    a = 0.5 * dep
    half_sides = (sides[0], sides[1]) if sides else None
    rho = np.broadcast_to(np.asarray(surface.mean_radius if half_sides is None else
                                     mean_radius_of_half_sides(*half_sides)), a.shape)
    # the length that turns the contact-end rows (N m) into newtons; a load concentrated
    # at the centre of friction has mean radius 0, and then the half-depth serves
    rho = np.where(rho > 0, rho, a)
    pinned = np.stack([y1 == y2, mu == 0])  # (2, M, 1)

    def margin(psi: FloatArray) -> tuple[FloatArray, NDArray[np.intp]]:
        # psi = atan(k d_ro): the search is uniform in the dimensionless curvature, so it
        # resolves the same bounds at every length scale
        t = robot_twist(np.cos(psi), np.sin(psi) / d, d, y)
        w = surface.unit_wrench(t, half_sides and (half_sides[0], half_sides[1]))
        return _exact_margin(w, mu, a, y1, y2, rho, pinned)

    thin = (y1 == y2) | (mu == 0)
    best, h_best = _exact_most_stable(margin, thin)
    feasible = h_best[:, 0] >= -EXACT_SLACK
    # strict (a bound's facets >= 0, no slack) wherever the most stable command has a
    # positive margin: only pinned sets (point contacts, mu == 0) need EXACT_SLACK, and a
    # slack on a tiny but open set (mu -> 0+) would put the bounds outside it
    edges, bounded, which = _exact_edges(margin, best, ~thin & (h_best > 0))
    edges = np.where(thin, best, edges)  # an equality pins one curvature
    toward = np.tan(best[:, 0]) / d[:, 0]
    k_lo = curvature_of_command_angle(edges[:, 0], toward, d[:, 0])
    k_hi = curvature_of_command_angle(edges[:, 1], toward, d[:, 0])
    lims = np.where(bounded, _FACET_CODES[which], LIMIT_NONE).astype(np.int8)
    lims = np.where(thin, np.where(y1 == y2, LIMIT_END, LIMIT_FRICTION), lims)
    k_lo = np.where(thin[:, 0], k_hi, k_lo)
    lims = np.where(feasible[:, None], lims, LIMIT_NONE)
    nan = np.full_like(k_lo, np.nan)
    return (np.where(feasible, k_lo, nan), np.where(feasible, k_hi, nan), feasible,
            lims[:, 0], lims[:, 1])


def _exact_chunk(
    cfg: list[FloatArray], surface: LimitSurface
) -> tuple[NDArray[Any], ...]:
    """Bounds and limit codes of flattened configurations under an exact surface.

    Root finding from the ellipsoid's bounds (:func:`_exact_fast`), a root of the pinned
    facet where the stable set is thin (:func:`_exact_thin`), and the scan
    (:func:`_exact_scan`) for the rows neither brackets.
    """
    cols = [np.asarray(x, float) for x in cfg]
    case = _ExactCase(cols, surface)
    m = case.d.size
    lo_e, hi_e, has_e, psi_end, facets = _ellipsoid_guess(case)
    thin = (case.y1 == case.y2) | (case.mu == 0)
    psi_lo, psi_hi, toward = np.full(m, np.nan), np.full(m, np.nan), np.zeros(m)
    feasible, done = np.zeros(m, dtype=bool), np.zeros(m, dtype=bool)
    lims = np.full((m, 2), LIMIT_NONE, dtype=np.int8)
    rows = np.flatnonzero(~thin & has_e)
    for attempt in range(2):  # from the ellipsoid's interval, then from the crossing
        if not rows.size:
            break
        edges, bounded, which, c, ok = _exact_fast(case, rows, lo_e, hi_e)
        r = rows[ok]
        psi_lo[r], psi_hi[r], toward[r] = edges[ok, 1], edges[ok, 0], c[ok]
        lims[r] = np.where(bounded[ok], _FACET_CODES[which[ok]], LIMIT_NONE)[:, ::-1]
        feasible[r] = done[r] = True
        rows = np.flatnonzero(~thin & ~done) if attempt == 0 else rows[:0]
        if rows.size:
            best, h_best, trusted = _exact_crossing(case, rows, lo_e, hi_e, facets)
            done[rows[trusted & (h_best < -EXACT_SLACK)]] = True  # infeasible
            rows = rows[trusted & (h_best > EXACT_ROOM)]
            lo_e, hi_e = lo_e.copy(), hi_e.copy()
            lo_e[rows] = hi_e[rows] = best[trusted & (h_best > EXACT_ROOM)]
    rows = np.flatnonzero(thin)
    if rows.size:
        psi, stick, found = _exact_thin(case, rows, psi_end)
        r = rows[found]
        psi_lo[r] = psi_hi[r] = toward[r] = psi[found]
        feasible[r], done[r] = stick[found], True
        lims[r] = np.where(case.y1[r] == case.y2[r], LIMIT_END, LIMIT_FRICTION)[:, None]
    d = case.d
    k_lo = curvature_of_command_angle(psi_lo, np.tan(toward) / d, d)
    k_hi = curvature_of_command_angle(psi_hi, np.tan(toward) / d, d)
    lims[~feasible] = LIMIT_NONE
    nan = np.full(m, np.nan)
    out = [np.where(feasible, k_lo, nan), np.where(feasible, k_hi, nan), feasible,
           lims[:, 0], lims[:, 1]]
    rest = np.flatnonzero(~done)
    if rest.size:
        for o, v in zip(out, _exact_scan([x[rest] for x in cfg], surface), strict=True):
            o[rest] = v
    # sets with an interior: every finite bound keeps EXACT_STICK (pinned sets, a point
    # contact or mu == 0, hold their equality within EXACT_SLACK only)
    open_rows = np.flatnonzero(~thin & out[2] & (out[0] < out[1]))
    if open_rows.size:
        out[0], out[1] = _stick_inwards(case, out[0], out[1], open_rows)
    return tuple(out)


def exact_columns(push: PushConfiguration) -> list[Any]:
    """``mu, d_ro, y_o, depth, y_1, y_2``: the columns of the exact search."""
    seg = push.contact
    return [push.mu, push.d_ro, push.y_o, push.depth, seg[..., 0], seg[..., 1]]


def exact_bounds(
    shape: tuple[int, ...], push: PushConfiguration, surface: LimitSurface
) -> CurvatureBounds:
    """Bounds under a surface that is no ellipsoid, chunked over the flattened batch."""
    cols = exact_columns(push)
    sides = surface.rectangle_sides
    if sides is not None:  # a batch of uniform rectangles: their own sizes
        cols += [0.5 * sides[0], 0.5 * sides[1]]
    flat = [np.broadcast_to(x, shape).ravel() for x in cols]
    size = int(np.prod(shape))
    out = [np.empty(size), np.empty(size), np.empty(size, bool), np.empty(size, np.int8),
           np.empty(size, np.int8)]
    for start in range(0, size, EXACT_CHUNK):
        sl = slice(start, start + EXACT_CHUNK)
        for o, r in zip(out, _exact_chunk([x[sl] for x in flat], surface), strict=True):
            o[sl] = r
    k_min, k_max, feasible, lim_min, lim_max = (o.reshape(shape) for o in out)
    regime = regime_codes(lim_min, lim_max, k_min, k_max, feasible)
    return bounds_result(k_min, k_max, feasible, regime, lim_min, lim_max,
                         np.ones(shape, dtype=bool),
                   np.full(shape, np.nan))
