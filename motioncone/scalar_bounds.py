"""The scalar paths of the curvature bounds: one configuration in Python floats.

The same kernels and the same floating-point operations in the same order as the
batched paths (:mod:`motioncone.ellipsoid_bounds`, :mod:`motioncone.exact_bounds`;
``tests/properties`` checks batch == loop; for the exact surface the batched kernel
takes fewer quadrature points far from the box, agreeing to about 1e-13), without
NumPy's per-call overhead on 0-d arrays: :func:`ellipsoid_bounds_scalar` for the ellipsoid and
:func:`exact_bounds_scalar` for the exact surface of a uniform rectangle (whose wrench
has a closed form on floats, :func:`~motioncone.exact_limit_surface.rectangle_wrench_scalar`).
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from .bounds_result import (
    FACET_LIMIT,
    LIMIT_END,
    LIMIT_FRICTION,
    LIMIT_NONE,
    REGIME_INFEASIBLE,
    REGIME_UNCHECKED,
    regime_code,
)
from .ellipsoid_bounds import CAREFUL_RTOL, POLE_BAND, nudge_bound_scalar, rho_error
from .exact_bounds import (
    EXACT_BRACKET,
    EXACT_MIN_SPAN,
    EXACT_PIN_TOL,
    EXACT_PSI_TOL,
    EXACT_ROOM,
    EXACT_SLACK,
    EXACT_STICK,
)
from .exact_limit_surface import rectangle_wrench_scalar
from .limit_surface import mean_radius_of_half_sides
from .motion_cone import curvature_of_command_angle_scalar, face_motion_cone_cut
from .numerics import bracket_root_scalar

__all__ = ["ellipsoid_bounds_scalar", "exact_bounds_scalar"]

_EPS = float(np.finfo(float).eps)
_TINY = 4.0 * float(np.finfo(float).tiny)

def ellipsoid_bounds_scalar(
    mu: float, d: float, y: float, depth: float | None, width: float | None,
    y1: float | None, y2: float | None, rho: float | None,
) -> tuple[Any, ...]:
    """:func:`_bounds_core` for one configuration, in Python floats (the scalar fast path).

    The same kernels and the same floating-point operations in the same order as the
    batched path (``tests/properties`` checks batch == loop), without NumPy's per-call
    overhead on 0-d arrays.
    """
    if depth is None:
        q_hi = mu / d
        q_lo = -q_hi
        num_lo, den_lo, num_hi, den_hi = -mu, d, mu, d
        lo_friction = hi_friction = True
        half_span, feasible = np.nan, True
    else:
        if rho is None:
            rho = float(mean_radius_of_half_sides(np.float64(0.5 * depth),
                                                  np.float64(0.5 * cast(float, width))))
        cut = face_motion_cone_cut(mu, d, depth, rho, cast(float, y1), cast(float, y2))
        q_lo, q_hi = float(cut.q_lo), float(cut.q_hi)
        lo_friction, hi_friction = bool(cut.lo_friction), bool(cut.hi_friction)
        half_span, c = float(cut.half_span), float(cut.end_scale)
        feasible = q_lo <= q_hi
        num_lo, den_lo = (-mu, d) if lo_friction else (-cast(float, y2), c)
        num_hi, den_hi = (mu, d) if hi_friction else (-cast(float, y1), c)
    if y == 0:
        h_lo = h_hi = 1.0
        k_min, k_max = q_lo, q_hi
    else:
        h_lo, h_hi = y * q_lo + 1.0, y * q_hi + 1.0
        k_min = q_lo / h_lo if h_lo else np.inf
        k_max = q_hi / h_hi if h_hi else np.inf
        if abs(h_lo) < POLE_BAND:
            h_lo = den_lo + y * num_lo
            k_min = num_lo / h_lo if h_lo else np.inf
        if abs(h_hi) < POLE_BAND:
            h_hi = den_hi + y * num_hi
            k_max = num_hi / h_hi if h_hi else np.inf
    turn = -np.inf if y > 0 else np.inf
    if h_lo <= 0:
        k_min = turn
    if h_hi <= 0:
        k_max = turn
    feasible = feasible and max(h_lo, h_hi) >= 0
    lim_min = LIMIT_NONE if h_lo <= 0 else (LIMIT_FRICTION if lo_friction else LIMIT_END)
    lim_max = LIMIT_NONE if h_hi <= 0 else (LIMIT_FRICTION if hi_friction else LIMIT_END)
    k_min = min(k_min, k_max) + 0.0  # -0.0 reads as 0.0
    k_max += 0.0
    if depth is not None and feasible and (math.isfinite(k_min) or math.isfinite(k_max)):
        careful = _careful(mu, d, y, cast(float, y1), cast(float, y2), c, q_lo, q_hi)
        k_min, k_max = _nudge_inwards_scalar(k_min, k_max, mu, d, y, depth, cast(float, y1),
                                             cast(float, y2), cast(float, rho),
                                             cast(float, width),
                                             None if careful else (lo_friction, hi_friction))
    if not feasible:
        k_min = k_max = np.nan
        lim_min = lim_max = LIMIT_NONE
        regime = REGIME_INFEASIBLE
    elif depth is None:
        regime = REGIME_UNCHECKED
    else:
        regime = regime_code(k_min, k_max, feasible, lim_min, lim_max)
    return (np.float64(k_min), np.float64(k_max), np.bool_(feasible), np.int8(regime),
            np.int8(lim_min), np.int8(lim_max), np.float64(half_span))


def _careful(mu: float, d: float, y: float, y1: float, y2: float, c: float, q_lo: float,
             q_hi: float) -> bool:
    """:func:`~motioncone.ellipsoid_bounds._binding`'s ``careful`` of one configuration."""
    m = mu / d
    e_lo, e_hi = y2 / c, y1 / c
    scale = abs(q_lo) + abs(q_hi)
    return bool(q_hi - q_lo <= CAREFUL_RTOL * scale
                or abs(m - e_lo) <= CAREFUL_RTOL * (m + abs(e_lo))
                or abs(m + e_hi) <= CAREFUL_RTOL * (m + abs(e_hi))
                or not scale > 0 or abs(y) * max(abs(q_lo), abs(q_hi)) >= 0.5)


def _nudge_inwards_scalar(k_min: float, k_max: float, mu: float, d: float, y: float,
                          depth: float, y1: float, y2: float, rho: float, width: float,
                          binding: tuple[bool, bool] | None) -> tuple[float, float]:
    """:func:`~motioncone.ellipsoid_bounds.nudge_inwards` of one configuration, on floats.

    ``binding``: ``(lo_friction, hi_friction)`` away from careful configurations (the
    one-step move of :func:`~motioncone.ellipsoid_bounds._nudge_binding`), ``None`` at
    a careful one (the rounds over all five facets).
    """
    if not k_min < k_max:
        return k_min, k_max
    rho_err = float(rho_error(rho, 0.5 * depth, 0.5 * width))
    a = 0.5 * depth
    c = rho * rho
    c += a * d
    c_err = 2.0 * rho * rho_err + 4.0 * _EPS * c
    facets = [(mu, -d, 0.0), (mu, d, 0.0), (-y1, -c, c_err), (y2, c, c_err), (1.0, 0.0, 0.0)]
    out = []
    for k, sign, i in ((k_min, 1.0, 0), (k_max, -1.0, 1)):
        if not math.isfinite(k):
            out.append(k)
        elif binding is None or not abs(k) >= 1e-280:
            out.append(nudge_bound_scalar(k, sign, facets, y))
        else:
            end = 0.0 if binding[i] else (3.0 * c_err) / c
            out.append(k + sign * (abs(k) * (end + 7.0 * _EPS)))
    lo, hi = out
    return (k_min, k_max) if lo > hi else (lo, hi)


class _ExactScalar:
    """One configuration under the uniform-rectangle exact surface, in Python floats.

    The scalar counterpart of :class:`_ExactCase` (the same facets, divided by ``rho``).
    """

    def __init__(self, mu: float, d: float, y: float, dep: float, y1: float, y2: float,
                 a: float, b: float, rho: float) -> None:
        self.mu, self.d, self.y, self.dep, self.y1, self.y2 = mu, d, y, dep, y1, y2
        self.a, self.b = a, b
        self.rho = rho if rho > 0 else 0.5 * dep
        h = 0.5 * dep
        self.facets = ((mu, -1.0, 0.0), (mu, 1.0, 0.0),
                       (-y1 / self.rho, -h / self.rho, -1.0 / self.rho),
                       (y2 / self.rho, h / self.rho, 1.0 / self.rho))

    def values(self, psi: float) -> list[float]:
        """The four facet values and ``f_x`` at the command angle ``psi``."""
        om = math.sin(psi) / self.d
        w = rectangle_wrench_scalar(math.cos(psi) - om * self.y, om * self.d, om, self.a, self.b)
        return [f[0] * w[0] + f[1] * w[1] + f[2] * w[2] for f in self.facets] + [w[0]]

    def margin(self, psi: float) -> float:
        """Smallest facet value: >= 0 iff the contact sticks at ``psi``."""
        return min(self.values(psi))

    def margin_at_k(self, k: float) -> float:
        """:meth:`~motioncone.exact_bounds._ExactCase.margin_at_k` of one command."""
        w = rectangle_wrench_scalar(1.0 - k * self.y, k * self.d, k, self.a, self.b)
        moment = 4.0 * self.rho * (abs(w[0]) + abs(w[1]))
        return min([f[0] * w[0] + f[1] * w[1] + f[2] * w[2] - EXACT_STICK * (
            abs(f[0] * w[0]) + abs(f[1] * w[1]) + abs(f[2] * w[2]) + abs(f[2]) * moment)
            for f in self.facets] + [(1.0 - EXACT_STICK) * w[0]])

    def guess(self) -> tuple[float, float, bool, float]:
        """:func:`_ellipsoid_guess` without the facets: ``psi`` of k_min, k_max, end."""
        cut = face_motion_cone_cut(self.mu, self.d, self.dep, self.rho, self.y1, self.y2)
        q_lo, q_hi = float(cut.q_lo), float(cut.q_hi)
        half = math.pi / 2

        def psi(q: float) -> float:
            return min(max(math.atan2(q * self.d, 1.0 + self.y * q), -half), half)

        return psi(q_lo), psi(q_hi), q_lo <= q_hi, psi(-self.y1 / float(cut.end_scale))


def _exact_fast_scalar(case: _ExactScalar, lo_e: float,
                       hi_e: float) -> tuple[list[float], list[int]] | None:
    """:func:`_exact_fast` of one configuration: edges (k_min's, k_max's) and codes.

    ``None`` where the middle is not stable with room (the batched fallback decides).
    """
    c = 0.5 * (lo_e + hi_e)
    half = max(0.5 * (hi_e - lo_e), EXACT_MIN_SPAN)
    end = math.pi / 2
    hi_pts = [min(max(hi_e + s * EXACT_BRACKET * half, c), end) for s in (-1.0, 1.0)]
    lo_pts = [min(max(lo_e - s * EXACT_BRACKET * half, -end), c) for s in (-1.0, 1.0)]
    h_c = case.margin(c)
    if not h_c > EXACT_ROOM:
        return None
    edges, lims = [0.0, 0.0], [LIMIT_NONE, LIMIT_NONE]
    for side, seq in ((1, [c, *hi_pts, end]), (0, [c, *lo_pts, -end])):
        h = [h_c, *(case.margin(x) for x in seq[1:])]
        j = next((i for i, v in enumerate(h) if v < 0), None)
        if j is None:  # unbounded: the turn in place
            edges[side] = seq[3]
            continue
        inner, outer = bracket_root_scalar(case.margin, seq[j - 1], seq[j], h[j - 1], h[j],
                                           EXACT_PSI_TOL)
        g = case.values(outer)
        edges[side], lims[side] = inner, FACET_LIMIT[g.index(min(g))]
    return edges, lims


def _exact_thin_scalar(case: _ExactScalar, psi_end: float) -> tuple[float, bool] | None:
    """:func:`_exact_thin` of one configuration: the angle and whether it sticks."""
    psi = 0.0  # mu == 0: a pure push
    if case.mu != 0:
        end = math.pi / 2
        step = EXACT_BRACKET * max(abs(psi_end), 10 * EXACT_MIN_SPAN)
        pts = [-end, min(max(psi_end - step, -end), end), min(max(psi_end + step, -end), end),
               end]
        g = [case.values(x)[3] for x in pts]
        change = [math.copysign(1, g[i]) != math.copysign(1, g[i + 1]) for i in range(3)]
        j = next((i for i in (1, 0, 2) if change[i]), None)
        if j is None:
            return None
        orient = 1.0 if g[j] >= 0 else -1.0

        def pinned(x: float) -> float:
            return orient * case.values(x)[3]

        ends = bracket_root_scalar(pinned, pts[j], pts[j + 1], abs(g[j]), -abs(g[j + 1]),
                                    EXACT_PIN_TOL)
        psi = ends[0] if abs(pinned(ends[0])) <= abs(pinned(ends[1])) else ends[1]
    g = case.values(psi)
    if case.y1 == case.y2:
        g[2] = g[3] = -abs(g[3])
    if case.mu == 0:
        g[0] = g[1] = -abs(g[1])
    return psi, min(g) >= -EXACT_SLACK


def exact_bounds_scalar(cfg: list[float]) -> tuple[Any, ...] | None:
    """Bounds of one configuration under the uniform-rectangle surface, in floats.

    The steps of :func:`_exact_chunk` for the rows it settles without the fallback
    search: ``(k_min, k_max, feasible, lim_min, lim_max)``, or ``None`` where the
    fallback is needed (the batched path then decides).
    """
    case = _ExactScalar(*cfg)
    lo_e, hi_e, has_e, psi_end = case.guess()
    if case.y1 == case.y2 or case.mu == 0:
        thin = _exact_thin_scalar(case, psi_end)
        if thin is None:
            return None
        psi, feasible = thin
        edges, toward = [psi, psi], psi
        lims = [LIMIT_END if case.y1 == case.y2 else LIMIT_FRICTION] * 2
    else:
        fast = _exact_fast_scalar(case, lo_e, hi_e) if has_e else None
        if fast is None:
            return None
        (edges, lims), toward, feasible = fast, 0.5 * (lo_e + hi_e), True
    if not feasible:
        return math.nan, math.nan, False, LIMIT_NONE, LIMIT_NONE
    to = math.tan(toward) / case.d
    k_lo, k_hi = (curvature_of_command_angle_scalar(x, to, case.d) for x in edges)
    if not (case.y1 == case.y2 or case.mu == 0) and k_lo < k_hi and not all(
            not math.isfinite(k) or case.margin_at_k(k) >= 0 for k in (k_lo, k_hi)):
        # a bound to move inwards: the step is sized by the margins, in whose last bits
        # the scalar and the batched wrench sums differ, so the batched path moves it
        return None
    return k_lo, k_hi, True, lims[0], lims[1]
