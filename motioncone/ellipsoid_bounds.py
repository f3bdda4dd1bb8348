"""The curvature bounds under an ellipsoidal limit surface: the cut of the motion cone.

Each facet of the contact's wrench cone, mapped through the ellipsoid onto the
nonholonomic plane, is a half-plane of commands; in ``q = omega / v_x`` they cut an
interval (:func:`~motioncone.motion_cone.face_motion_cone_cut`), which the monotone map
``k = q / (1 + y_o q)`` turns into the bounds. :func:`ellipsoid_bounds_chunked` is the
batched path (chunks of :data:`CHUNK` configurations); one configuration takes the
scalar path of :mod:`motioncone.scalar_bounds`.
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from ._checks import FloatArray
from .bounds_result import LIMIT_NONE, REGIME_UNCHECKED, fit_shape, regime_codes
from .limit_surface import mean_radius_of_half_sides
from .motion_cone import face_motion_cone_cut
from .push import PushConfiguration

__all__ = ["CHUNK", "POLE_BAND", "ellipsoid_bounds_chunked", "pole_free"]

#: ``|1 + y_o q|`` below which an end of the cut is re-evaluated as an exact fraction
#: (near the pole the two roundings of ``1 + y_o (num / den)`` could put it on the wrong
#: side; ``den + y_o num`` has one).
POLE_BAND = 1e-6


def _curvature_from_q(
    q_lo: FloatArray, q_hi: FloatArray, y: FloatArray, feasible: Any, ends: Any,
    pole_free: bool = False,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], Any, Any]:
    """Map the interval ``[q_lo, q_hi]`` of ``q = omega / v_x`` to curvatures ``k``.

    ``v = v_x h(q)`` with ``h = 1 + y_o q``, so ``k = q / h``. Near the pole (``|h| <
    POLE_BAND``) an end ``q = num / den`` (``den > 0``; ``ends(mask)`` gives them) is
    recomputed as ``k = num / (den + y_o num)``: the pole is decided by one rounded sum
    (``d_ro + mu y_o`` at a friction edge), so ``k``, the regime and
    :meth:`CurvatureBounds.admits` agree to the last bit. Only the part of the interval
    with ``h >= 0`` keeps ``v >= 0`` (non-empty iff that holds at an end; ``k`` increases
    with ``q`` there); an end beyond is clipped to the turn in place, ``k = -sign(y_o)
    inf``. Returns the clipped ends as masks, or ``None`` twice. ``pole_free``: the caller
    knows ``|y_o| mu / d_ro < 1 - POLE_BAND`` everywhere (``|q| <= mu / d_ro``), so no end
    is near the pole or beyond it.
    """
    if not y.any():  # y_o == 0 everywhere: k == q
        return q_lo, q_hi, feasible, None, None
    h_lo = y * q_lo
    h_lo += 1.0
    h_hi = y * q_hi
    h_hi += 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        k_lo = q_lo / h_lo
        k_hi = q_hi / h_hi
    if pole_free or (h_lo.min() > POLE_BAND and h_hi.min() > POLE_BAND):  # the common case
        return k_lo, k_hi, feasible, None, None
    near_lo, near_hi = np.abs(h_lo) < POLE_BAND, np.abs(h_hi) < POLE_BAND
    for near, h, k, side in ((near_lo, h_lo, k_lo, 0), (near_hi, h_hi, k_hi, 1)):
        if near.any():  # rare
            num, den = ends(near, side)
            y_near = np.broadcast_to(y, near.shape)[near]
            exact = den + y_near * num
            with np.errstate(divide="ignore", invalid="ignore"):
                k[near] = num / exact
            h[near] = exact
    clip_lo, clip_hi = h_lo <= 0, h_hi <= 0
    if not (clip_lo.any() or clip_hi.any()):
        return k_lo, k_hi, feasible, None, None
    # rare: part of the interval would need the robot to reverse
    feasible = feasible & (np.maximum(h_lo, h_hi) >= 0)
    turn = np.where(y > 0, -np.inf, np.inf)  # y_o == 0 never clips
    k_lo = np.where(clip_lo, turn, k_lo)
    k_hi = np.where(clip_hi, turn, k_hi)
    return k_lo, k_hi, feasible, clip_lo, clip_hi


_EPS = float(np.finfo(float).eps)
#: Absolute rounding of a product or sum below the normal range (subnormal results).
_TINY = 4.0 * float(np.finfo(float).tiny)
#: Rounds of the inward nudge at most (one is the rule, a second rare).
NUDGE_ROUNDS = 4
#: A bound moves by this multiple of its shortfall (and one ulp) per round.
NUDGE_OVERSHOOT = 1.0625


def rho_error(rho: Any, a: Any, b: Any) -> Any:
    """A bound on ``|rho - rho*|``: ``rho*`` the mean radius in exact arithmetic.

    ``rho*`` is ``1/gamma`` of the ellipsoid given (``rho`` is its rounding, within an
    ulp), and where ``rho`` agrees with the uniform rectangle of half-sides ``a, b`` to
    1e-12, also the rectangle's own mean radius: the float formula of
    :func:`~motioncone.limit_surface.mean_radius_of_half_sides` loses up to ``b / a``
    ulps in ``log((a + d) / b)`` of a thin rectangle, so it is measured against the form
    with ``asinh`` (positive terms, each within a few ulps: 8 ulps of the result cover it).
    """
    acc = (a * a * a * np.arcsinh(b / a) + b * b * b * np.arcsinh(a / b)
           + 2.0 * a * b * np.sqrt(a * a + b * b)) / (6.0 * a * b)
    dev = abs(rho - acc)
    return 2.0 * _EPS * rho + (dev + 8.0 * _EPS * acc) * (dev <= 1e-12 * acc)


def _split(x: Any) -> tuple[Any, Any]:
    """Veltkamp's split: ``x = hi + lo`` exactly, each of 26 significant bits."""
    t = 134217729.0 * x  # 2^27 + 1
    hi = t - (t - x)
    return hi, x - hi


def _exact_product(x: Any, y: Any) -> tuple[Any, Any]:
    """Dekker's product: ``x y = p + e`` exactly (no fma; ``|x y| < 1e300``)."""
    p = x * y
    xh, xl = _split(x)
    yh, yl = _split(y)
    e = ((xh * yh - p) + xh * yl + xl * yh) + xl * yl
    return p, e


def facet_shortfall(k: Any, facets: list[tuple[Any, Any, Any]], y: Any) -> Any:
    """How far ``k`` must move inwards so that every facet holds in exact arithmetic.

    At the command ``(v, omega) = (1, k)`` each facet of the ellipsoid's cut is linear in
    ``k``: ``g(k) = alpha + k s``, ``s = beta - alpha y_o`` (``alpha v_x + beta omega``
    with ``v_x = 1 - k y_o``). A facet that holds by far (by 1e-8 of its terms' size,
    far above any rounding) needs nothing more; the others (:func:`_facet_shortfall`)
    are evaluated with Dekker's exact product of ``alpha y_o``, so that ``s`` errs by a
    few ulps of ``s`` itself plus ``beta``'s own (``beta_err``, from the mean radius), and
    ``g`` by at most ``3 eps (|alpha| + |k s|) + |k| err(s)`` and an absolute
    :data:`_TINY` for subnormal results, counted twice. A facet holds in exact
    arithmetic where its float value exceeds that bound; the shortfall is the deficit
    over the slope ``|s|`` (0 where every facet holds, inf where a failing facet has no
    slope). ``k``, ``y`` and the facets' arrays are 1-d of one length (or scalars).
    """
    need = np.zeros(np.shape(k))
    with np.errstate(invalid="ignore", over="ignore"):
        for alpha, beta, beta_err in facets:
            size = abs(alpha) + abs(k) * (abs(beta) + abs(alpha * y))
            holds = alpha + k * (beta - alpha * y) >= 1e-8 * size + 4.0 * (
                abs(k) * beta_err + _TINY)
            sel = np.flatnonzero(~holds)
            if sel.size:
                def take(x: Any, sel: Any = sel) -> Any:
                    return x[sel] if np.ndim(x) else x
                short = _facet_shortfall(take(k), take(alpha), take(beta), take(beta_err),
                                         take(y))
                need[sel] = np.maximum(need[sel], short)
    return need


def _facet_shortfall(k: Any, alpha: Any, beta: Any, beta_err: Any, y: Any) -> Any:
    """:func:`facet_shortfall` of one facet ``alpha v_x + beta omega``."""
    p, e = _exact_product(alpha, y)
    s_hi = beta - p
    s_lo = -e
    slope = s_hi + s_lo
    g = alpha + k * s_hi + k * s_lo
    err_s = 2.0 * _EPS * np.abs(s_hi) + beta_err + _EPS * np.abs(e)
    bound = 2.0 * (3.0 * _EPS * (np.abs(alpha) + np.abs(k * slope)) + np.abs(k) * err_s
               + _TINY)
    with np.errstate(divide="ignore", invalid="ignore"):
        short = np.where(g >= bound, 0.0, (bound - g) / np.abs(slope))
    return np.where(np.isnan(short), np.inf, short)


def nudge_inwards(
    k_min: Any, k_max: Any, mu: Any, d: Any, y: Any, depth: Any, y1: Any, y2: Any,
    rho: Any, rho_err: Any, binding: tuple[Any, Any, Any] | None = None,
) -> tuple[Any, Any]:
    """The ellipsoid's finite bounds moved inwards until every facet holds exactly.

    The facets at the command ``(1, k)``: the two friction edges ``mu v_x -+ d_ro
    omega``, the two contact ends ``-(y_1 v_x + c omega)``, ``y_2 v_x + c omega`` (``c =
    rho^2 + d_ro depth / 2``, error from ``rho_err``) and ``f_x = v_x``
    (:func:`facet_shortfall`). Each round moves a bound by :data:`NUDGE_OVERSHOOT` times
    its shortfall and one ulp. A bound is left as it was where the nudge would cross the
    other bound (an interval narrower than the rounding: a single curvature, or a set
    pinned by an equality such as a point contact's two contact ends) or did not succeed
    in :data:`NUDGE_ROUNDS` rounds; infinite and NaN bounds are left alone. Only the
    bounds that need it are evaluated past the first, cheap test.

    ``binding``: ``(lo_friction, hi_friction, careful)`` of the cut. Away from
    ``careful`` configurations (a narrow interval, two facets of one side that nearly
    coincide, or an end near the pole) every other facet holds at a bound by about the
    interval's width, far beyond any rounding, and the one that sets it is met by a
    single inward step of an a-priori size (:func:`_nudge_binding`), no facet evaluated;
    the careful bounds take the rounds over all five facets (on floats where a chunk
    has at most :data:`SCALAR_ROWS` of them).
    """
    shape = np.shape(k_min)
    lo, hi = np.array(k_min, dtype=float), np.array(k_max, dtype=float)
    room = lo < hi
    a = 0.5 * depth
    c = rho * rho
    c += a * d
    c_err = 2.0 * rho * rho_err + 4.0 * _EPS * c
    careful: Any = True
    if binding is not None:
        careful = binding[2]
        end = (3.0 * c_err) / c
        for k_arr, sign, fr in ((lo, 1.0, binding[0]), (hi, -1.0, binding[1])):
            which = np.isfinite(k_arr) & room & ~careful
            if not np.any(which):
                continue

            def facet(at: Any, sign: float = sign, fr: Any = fr) -> list[Any]:
                """``(alpha, beta, beta_err, y_o)`` of the binding facet at rows ``at``."""
                f, m, d_, c_, ce = (np.broadcast_to(x, shape)[at] for x in (fr, mu, d, c, c_err))
                yy = np.broadcast_to(y, shape)[at]
                ends = np.broadcast_to(y2 if sign > 0 else -y1, shape)[at]
                return [np.where(f, m, ends), sign * np.where(f, d_, c_),
                        np.where(f, 0.0, ce), yy]

            _nudge_binding(k_arr, which, sign, np.where(fr, 0.0, end), facet)
    for k_arr, sign in ((lo, 1.0), (hi, -1.0)):
        idx = np.flatnonzero(np.isfinite(k_arr) & room & careful)
        if not idx.size:
            continue
        at = np.unravel_index(idx, shape)

        def pick(x: Any, at: Any = at, idx: Any = idx) -> Any:
            if np.ndim(x) == 0:
                return x
            if len(shape) == 1 and np.shape(x) == shape:
                return x[idx]
            return np.broadcast_to(x, shape)[at]

        mu_, d_, y_, c_, ce_, y1_, y2_ = (pick(x) for x in (mu, d, y, c, c_err, y1, y2))
        k = k_arr[at]
        if idx.size <= SCALAR_ROWS:  # a few rows: the same rounds on floats, no NumPy calls
            cols = [np.broadcast_to(x, idx.shape).tolist()
                    for x in (k, mu_, d_, y_, c_, ce_, y1_, y2_)]
            k_arr[at] = [nudge_bound_scalar(k0, sign, [(m, -dd, 0.0), (m, dd, 0.0),
                                                        (-a1, -cc, ce), (a2, cc, ce),
                                                        (1.0, 0.0, 0.0)], yy)
                         for k0, m, dd, yy, cc, ce, a1, a2 in zip(*cols, strict=True)]
            continue
        start = k.copy()
        live = np.arange(idx.size)
        for r in range(NUDGE_ROUNDS + 1):
            facets = [(_at(mu_, live), -_at(d_, live), 0.0), (_at(mu_, live), _at(d_, live), 0.0),
                      (-_at(y1_, live), -_at(c_, live), _at(ce_, live)),
                      (_at(y2_, live), _at(c_, live), _at(ce_, live)), (1.0, 0.0, 0.0)]
            need = facet_shortfall(k[live], facets, _at(y_, live))
            fail = need > 0
            live, need = live[fail], need[fail]
            if not live.size or r == NUDGE_ROUNDS:
                break
            with np.errstate(invalid="ignore", over="ignore"):
                k[live] = np.nextafter(k[live] + sign * NUDGE_OVERSHOOT * need, sign * np.inf)
        k[live] = start[live]  # did not succeed: as it was
        k_arr[at] = k
    crossed = np.isfinite(lo) & np.isfinite(hi) & (lo > hi)
    if crossed.any():
        lo[crossed], hi[crossed] = np.asarray(k_min)[crossed], np.asarray(k_max)[crossed]
    return lo, hi


def _nudge_binding(k_arr: Any, which: Any, sign: float, end: Any, facet: Any) -> None:
    """:func:`nudge_inwards` of the bounds ``which`` on their one binding facet, in place.

    Such a bound is ``k = q / (1 + y_o q)`` of a cut's end ``q = num / den`` with ``|y_o
    q| < 1/2`` (else it is ``careful``). Each of those three roundings errs by half an
    ulp, and ``den`` (``c`` at a contact end) by ``c_rel`` of itself, so ``k`` is within
    ``(3 eps + 2 c_rel) |k|`` of the exact facet's root to first order (``|1 + y_o q| >
    1/2`` magnifies ``q``'s error at most twice): a move inwards by ``(7 eps + 3 c_rel)
    |k|`` (``end``: ``3 c_rel`` at a contact end, 0 at a friction edge) puts it inside
    with room for its own rounding (half an ulp) and the second-order terms, no facet
    evaluated. A bound below ``1e-280`` in magnitude (where relative rounding does not
    hold, 0 included) takes the rounds of :func:`_facet_shortfall` instead, checked with
    Dekker's exact product on ``facet(rows) = (alpha, beta, beta_err, y_o)``.
    """
    with np.errstate(invalid="ignore", over="ignore"):
        ak = np.abs(k_arr)
        step = which & (ak >= 1e-280)
        ak *= (end + 7.0 * _EPS) * sign
        np.add(k_arr, ak, out=k_arr, where=step)
    rest = which & ~step
    if not rest.any():
        return
    idx = np.flatnonzero(rest)
    at = np.unravel_index(idx, np.shape(k_arr))
    k = k_arr[at]
    _nudge_rounds(k, sign, facet(at))
    k_arr[at] = k


def _nudge_rounds(k: Any, sign: float, cols: list[Any]) -> None:
    """Rounds of :func:`_facet_shortfall` on one facet until it holds, ``k`` in place."""
    start = k.copy()
    live = None
    for r in range(NUDGE_ROUNDS + 1):
        a_, b_, e_, y_ = cols if live is None else (x[live] for x in cols)
        with np.errstate(invalid="ignore", over="ignore"):
            need = _facet_shortfall(k if live is None else k[live], a_, b_, e_, y_)
        fail = need > 0
        live = np.flatnonzero(fail) if live is None else live[fail]
        need = need[fail]
        if not live.size or r == NUDGE_ROUNDS:
            break
        with np.errstate(invalid="ignore", over="ignore"):
            k[live] = np.nextafter(k[live] + sign * NUDGE_OVERSHOOT * need, sign * np.inf)
    k[live] = start[live]


def _at(x: Any, i: Any) -> Any:
    """``x[i]`` of an array, ``x`` of a scalar."""
    return x[i] if np.ndim(x) else x


def _shortfall_scalar(k: float, facets: list[tuple[float, float, float]], y: float) -> float:
    """:func:`facet_shortfall` of one bound, on floats."""
    need = 0.0
    for alpha, beta, beta_err in facets:
        # a facet that holds by far needs no exact product: then the precise test of the
        # batched kernel passes too (its error bounds are below 1e-13 of this scale)
        size = abs(alpha) + abs(k) * (abs(beta) + abs(alpha * y))
        if alpha + k * (beta - alpha * y) >= 1e-8 * size + 4.0 * (abs(k) * beta_err + _TINY):
            continue
        t = 134217729.0 * alpha
        ah = t - (t - alpha)
        t = 134217729.0 * y
        yh = t - (t - y)
        p = alpha * y
        e = ((ah * yh - p) + ah * (y - yh) + (alpha - ah) * yh) + (alpha - ah) * (y - yh)
        s_hi, s_lo = beta - p, -e
        slope = s_hi + s_lo
        g = alpha + k * s_hi + k * s_lo
        err_s = 2.0 * _EPS * abs(s_hi) + beta_err + _EPS * abs(e)
        bound = 2.0 * (3.0 * _EPS * (abs(alpha) + abs(k * slope)) + abs(k) * err_s + _TINY)
        if not g >= bound:
            short = (bound - g) / abs(slope) if slope != 0 else math.inf
            need = max(need, math.inf if math.isnan(short) else short)
    return need


def nudge_bound_scalar(k: float, sign: float, facets: list[tuple[float, float, float]],
                       y: float) -> float:
    """One finite bound moved inwards (``sign`` +1 for ``k_min``) until every facet holds.

    The rounds of :func:`nudge_inwards` over all five
    facets, on floats: ``k`` as it was where :data:`NUDGE_ROUNDS` do not succeed.
    """
    start = k
    for _ in range(NUDGE_ROUNDS):
        need = _shortfall_scalar(k, facets, y)
        if not need > 0:
            return k
        k = math.nextafter(k + sign * NUDGE_OVERSHOOT * need, sign * math.inf)
    return k if _shortfall_scalar(k, facets, y) <= 0 else start


#: Careful bounds (of one side, in one chunk) up to this many take the rounds on floats.
SCALAR_ROWS = 64


#: Relative distance of two facets' ends of the cut (or of its width) below which a
#: bound's other facets are evaluated too (:func:`nudge_inwards`).
CAREFUL_RTOL = 1e-6


def _binding(mu: Any, d: Any, y: Any, y1: Any, y2: Any, c: Any, q_lo: Any, q_hi: Any,
             lo_friction: Any, hi_friction: Any, shape: tuple[int, ...]) -> tuple[Any, ...]:
    """What sets each end of the cut, and where another facet is within CAREFUL_RTOL.

    Also careful near the pole (``|y_o q| >= 1/2`` at an end): ``k = q / (1 + y_o q)``
    there magnifies a distance in ``q`` without bound, so a facet far from the end in
    ``q`` need not be far at the bound.
    """
    m = mu / d
    e_lo, e_hi = y2 / c, y1 / c  # the contact ends' q, negated
    scale = np.abs(q_lo) + np.abs(q_hi)
    careful = ((q_hi - q_lo <= CAREFUL_RTOL * scale)
               | (np.abs(m - e_lo) <= CAREFUL_RTOL * (m + np.abs(e_lo)))
               | (np.abs(m + e_hi) <= CAREFUL_RTOL * (m + np.abs(e_hi)))
               | ~(scale > 0) | (np.abs(y) * np.maximum(np.abs(q_lo), np.abs(q_hi)) >= 0.5))
    return (fit_shape(lo_friction, shape), fit_shape(hi_friction, shape),
            fit_shape(careful, shape))


def _bounds_core(
    mu: FloatArray, d: FloatArray, y: FloatArray, depth: FloatArray | None,
    width: FloatArray | None, y1: FloatArray | None, y2: FloatArray | None,
    rho: FloatArray | None, pole_free: bool = False,
) -> tuple[Any, ...]:
    """Bounds and codes under the ellipsoid for validated, broadcastable arrays (one chunk)."""
    if depth is None:  # friction edges only: the paper's closed form
        q_hi = mu / d
        q_lo = -q_hi
        lo_friction: Any = np.True_
        hi_friction: Any = np.True_
        half_span: Any = np.nan
        feasible: Any = np.True_
        c: Any = None
    else:
        if rho is None:
            rho = mean_radius_of_half_sides(0.5 * depth, 0.5 * cast(FloatArray, width))
        y1_, y2_ = cast(FloatArray, y1), cast(FloatArray, y2)
        cut = face_motion_cone_cut(mu, d, depth, rho, y1_, y2_)
        q_lo, q_hi, lo_friction, hi_friction, half_span, c = cut
        feasible = q_lo <= q_hi

    def ends(mask: NDArray[np.bool_], side: int) -> tuple[FloatArray, FloatArray]:
        """The ends ``num / den`` under ``mask``: ``+-mu / d_ro`` or ``-y / c``."""
        friction = np.broadcast_to(lo_friction if side == 0 else hi_friction, mask.shape)[mask]
        pick = (lambda x: np.broadcast_to(x, mask.shape)[mask])  # noqa: E731
        sign = -1.0 if side == 0 else 1.0
        if c is None:
            return sign * pick(mu), pick(d)
        end = pick(y2_ if side == 0 else y1_)
        return (np.where(friction, sign * pick(mu), -end),
                np.where(friction, pick(d), pick(c)))

    k_min, k_max, feasible, clip_lo, clip_hi = _curvature_from_q(q_lo, q_hi, y, feasible, ends,
                                                                 pole_free)
    # y_o's shape too: where y_o is 0 everywhere k is q, which need not carry its shape
    shapes = tuple(getattr(x, "shape", ()) for x in (k_min, k_max, half_span, y))
    shape = (shapes[0] if shapes[0] == shapes[1] == shapes[2] == shapes[3]
             else np.broadcast_shapes(*shapes))
    # fresh arrays (edited in place below); an interval narrower than the rounding of its
    # ends is one curvature (NaN, only where infeasible, is overwritten below)
    k_max = np.array(fit_shape(k_max, shape))
    k_min = np.minimum(fit_shape(k_min, shape), k_max)
    k_min += 0.0  # -0.0 (from 0 / -c) reads as 0.0
    k_max += 0.0
    if depth is not None:  # every finite bound inside every facet, in exact arithmetic
        width_ = cast(FloatArray, width)
        k_min, k_max = nudge_inwards(k_min, k_max, mu, d, y, depth, y1_, y2_, rho,
                                     rho_error(rho, 0.5 * depth, 0.5 * width_),
                                     _binding(mu, d, y, y1_, y2_, c, q_lo, q_hi, lo_friction,
                                              hi_friction, shape))
    feasible = np.array(fit_shape(feasible, shape))
    infeasible = ~feasible
    # LIMIT_FRICTION == 0 and LIMIT_END == 1: the limit code is "not set by a friction edge"
    lim_min = np.array(fit_shape(~lo_friction, shape), dtype=np.int8)
    lim_max = np.array(fit_shape(~hi_friction, shape), dtype=np.int8)
    if clip_lo is not None:
        lim_min[fit_shape(clip_lo, shape)] = LIMIT_NONE
        lim_max[fit_shape(clip_hi, shape)] = LIMIT_NONE
    if infeasible.any():
        k_min[infeasible] = np.nan
        k_max[infeasible] = np.nan
        lim_min[infeasible] = LIMIT_NONE
        lim_max[infeasible] = LIMIT_NONE
    if depth is not None:
        regime = regime_codes(lim_min, lim_max, k_min, k_max, feasible)
    else:
        regime = np.full(shape, REGIME_UNCHECKED, dtype=np.int8)
    return k_min, k_max, feasible, regime, lim_min, lim_max, half_span


#: Configurations evaluated per chunk: temporaries stay in cache, and no array of the
#: full batch is allocated per intermediate step (allocation dominates elementwise work).
CHUNK = 1 << 14


def pole_free(push: PushConfiguration) -> bool:
    """Whether ``max |y_o| max mu / min d_ro < 1 - POLE_BAND`` (from the validation's extremes).

    ``|q| <= mu / d_ro`` at both ends of the cut, so then ``1 + y_o q > POLE_BAND``
    everywhere and no end needs the exact fraction.
    """
    ext = push.extents
    if ext is None or not (ext["mu"] and ext["d_ro"] and ext["y_o"]):
        return False
    y_max = max(abs(ext["y_o"][0]), abs(ext["y_o"][1]))
    return y_max * ext["mu"][1] < (1.0 - POLE_BAND) * ext["d_ro"][0]


def ellipsoid_bounds_chunked(
    inputs: list[FloatArray | None], shape: tuple[int, ...], pole_free: bool = False
) -> tuple[NDArray[Any], ...]:
    """Evaluate :func:`_bounds_core` over chunks of the flattened broadcast batch."""
    size = int(np.prod(shape))
    if size <= CHUNK:
        *outs, half_span = _bounds_core(*inputs, pole_free=pole_free)  # type: ignore[arg-type, misc]
        return (*(fit_shape(o, shape) for o in outs), fit_shape(np.asarray(half_span), shape))
    flat = [
        None if x is None else (x.reshape(()) if x.size == 1 else np.broadcast_to(x, shape).ravel())
        for x in inputs
    ]
    dtypes = (np.float64, np.float64, np.bool_, np.int8, np.int8, np.int8, np.float64)
    result = tuple(np.empty(size, dtype=t) for t in dtypes)
    for start in range(0, size, CHUNK):
        sl = slice(start, start + CHUNK)
        part = [None if x is None else (x if x.ndim == 0 else x[sl]) for x in flat]
        core = _bounds_core(*part, pole_free=pole_free)  # type: ignore[arg-type, misc]
        for out, value in zip(result, core, strict=True):
            out[sl] = value
    return tuple(r.reshape(shape) for r in result)
