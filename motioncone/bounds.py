"""Stable-pushing curvature bounds of a differential-drive robot: the main entry point.

:func:`compute_curvature_bounds` takes the pushing configuration (friction,
where the object sits, its footprint, the contact segment, its limit surface)
and returns the interval ``k_min <= k <= k_max`` of curvatures ``k = omega/v``
for which the contact sticks, for arrays of configurations at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import FloatArray, as_float_array, scalar_or_array
from .exact_limit_surface import ExactLimitSurface, rectangle_wrench_scalar
from .limit_surface import EllipsoidalLimitSurface, LimitSurface, mean_radius_of_half_sides
from .motion_cone import face_motion_cone_cut, robot_twist
from .numerics import bracket_root, bracket_root_scalar
from .push import LimitSurfaceLike, PushConfiguration
from .wrench_cone import face_facets

__all__ = ["LIMITS", "REGIMES", "CurvatureBounds", "compute_curvature_bounds"]

#: Values of :attr:`CurvatureBounds.regime`.
REGIMES = (
    "closed_form",
    "contact_limited",
    "single_curvature",
    "unbounded",
    "infeasible",
    "unchecked",
)

#: Values of :attr:`CurvatureBounds.k_min_limit` and ``k_max_limit``.
LIMITS = ("friction_edge", "contact_end", "none")

_REGIME_NAMES = np.array(REGIMES)
_LIMIT_NAMES = np.array(LIMITS)
_CLOSED, _CONTACT, _SINGLE, _UNBOUNDED, _INFEASIBLE, _UNCHECKED = range(6)
_FRICTION, _END, _NONE = range(3)

#: Lengths (metres) whose magnitude lies outside ``[LENGTH_RANGE[0], LENGTH_RANGE[1]]``
#: are computed in units of ``d_ro`` (the mechanics is scale-free: ``k`` scales as
#: 1/length); inside it the formulas neither overflow nor underflow (they square and
#: cube lengths).
LENGTH_RANGE = (1e-60, 1e60)


@dataclass(frozen=True)
class CurvatureBounds:
    """Curvature interval of stable pushing, for one or many configurations.

    Every field has the broadcast shape of the inputs (NumPy scalars for
    scalar inputs).

    Parameters
    ----------
    k_min, k_max : numpy.ndarray
        Bounds on ``k = omega / v`` in 1/m (the paper's ``k''`` and ``k'``).
        The stable commands are ``k_min v <= omega <= k_max v`` with ``v >= 0``.
        ``-inf`` / ``+inf``: unbounded on that side (the robot may turn as
        sharply as it likes, in place included). ``k_min == k_max``: exactly
        one curvature sticks. NaN (both): no motion sticks.
    feasible : numpy.ndarray of bool
        True iff some forward motion (or turn in place) keeps the contact stuck.
    regime_code : numpy.ndarray of int8
        Index into :data:`REGIMES`; the property ``regime`` gives the names:

        * ``"closed_form"`` -- both bounds are set by friction-cone edges: they
          equal the paper's ``k'`` and ``k''``;
        * ``"contact_limited"`` -- at least one bound is set by an end of the
          contact segment: the contact is too short for the closed form and the
          bounds lie strictly inside it;
        * ``"single_curvature"`` -- ``k_min == k_max`` (a point contact within
          reach of the friction cone);
        * ``"unbounded"`` -- one bound is infinite (``mu |y_o| >= d_ro``);
        * ``"infeasible"`` -- no motion sticks;
        * ``"unchecked"`` -- no geometry was given: the bounds come from the
          friction cone alone (the paper's closed form); the contact length and
          the limit surface were not checked.
    k_min_limit_code, k_max_limit_code : numpy.ndarray of int8
        Index into :data:`LIMITS` of the constraint that sets each bound; the
        properties ``k_min_limit`` and ``k_max_limit`` give the names
        (``"none"`` for an infinite or infeasible bound).
    contact_checked : numpy.ndarray of bool
        Whether the contact segment and limit surface entered the computation.
    closed_form_half_span : numpy.ndarray
        ``l*`` in metres: the paper's closed form is exact iff the contact
        covers ``[-l*, l*]`` (and ``mu |y_o| < d_ro``). NaN when unchecked.
    limit_surface_model : str
        Which model of the object's sliding produced the bounds (keyword-only):
        ``"ellipsoid"`` (the paper's, default), ``"exact"`` (an exact limit
        surface), ``"any_load"`` (every load distribution,
        :mod:`motioncone.loads`), or ``"none"`` (no geometry: the friction cone
        alone).
    """

    k_min: Any
    k_max: Any
    feasible: Any
    regime_code: Any
    k_min_limit_code: Any
    k_max_limit_code: Any
    contact_checked: Any
    closed_form_half_span: Any
    limit_surface_model: str = field(default="ellipsoid", kw_only=True)

    @property
    def regime(self) -> Any:
        """Regime name(s), from :data:`REGIMES` (see the class docstring)."""
        return scalar_or_array(_REGIME_NAMES[np.asarray(self.regime_code)])

    @property
    def k_min_limit(self) -> Any:
        """Constraint setting ``k_min``, from :data:`LIMITS`."""
        return scalar_or_array(_LIMIT_NAMES[np.asarray(self.k_min_limit_code)])

    @property
    def k_max_limit(self) -> Any:
        """Constraint setting ``k_max``, from :data:`LIMITS`."""
        return scalar_or_array(_LIMIT_NAMES[np.asarray(self.k_max_limit_code)])

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the configurations."""
        return tuple(np.shape(self.k_min))

    def shrunk(self, margin: float) -> tuple[FloatArray, FloatArray]:
        """The bounds moved inwards by ``margin``, a fraction of the interval's half-width.

        Parameters
        ----------
        margin : float
            In ``[0, 1)``: 0 keeps the bounds, 0.1 gives up a tenth of the
            half-width on each side. A side next to an infinite bound has no
            half-width: there the finite bound moves by ``margin |k|``.

        Returns
        -------
        k_min, k_max : numpy.ndarray
            The shrunk bounds (NaN where infeasible, infinite bounds kept).

        Raises
        ------
        ValueError
            For a margin outside ``[0, 1)``.

        Examples
        --------
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> [round(float(k), 4) for k in b.shrunk(0.1)]
        [-0.2727, 0.2727]
        """
        m = float(as_float_array("margin", margin, lower=0.0, meaning="a fraction in [0, 1)"))
        if m >= 1.0:
            raise ValueError(f"margin must be a fraction in [0, 1), got {margin!r}")
        lo, hi = np.asarray(self.k_min, dtype=float), np.asarray(self.k_max, dtype=float)
        finite = np.isfinite(lo) & np.isfinite(hi)
        with np.errstate(invalid="ignore"):
            half = np.where(finite, 0.5 * (hi - lo), 0.0)
            lo_s = np.where(finite, lo + m * half,
                            np.where(np.isfinite(lo), lo + m * np.abs(lo), lo))
            hi_s = np.where(finite, hi - m * half,
                            np.where(np.isfinite(hi), hi - m * np.abs(hi), hi))
        return lo_s, hi_s

    def project(
        self, v: ArrayLike, omega: ArrayLike, *, margin: float = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """The nearest stable commands at the same forward speed: clip the curvature.

        ``v' = max(v, 0)`` and ``omega' = clip(omega, k_min' v', k_max' v')`` with the
        bounds shrunk by ``margin`` (:meth:`shrunk`); at ``v' = 0`` a turn in place is
        kept only on a side whose bound is infinite (else ``omega' = 0``); where no
        motion sticks the command is ``(0, 0)``. For a planner whose solver holds the
        constraint active: the projected command is admitted (:meth:`admits`).

        Parameters
        ----------
        v, omega : array_like
            Commands (m/s, rad/s); broadcast with the bounds.
        margin : float, optional
            Fraction of the half-width given up on each side (default 0).

        Returns
        -------
        v, omega : numpy.ndarray
            The projected commands.

        Examples
        --------
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> [round(float(x), 4) for x in b.project(0.1, 0.05)]
        [0.1, 0.0303]
        """
        v_ = as_float_array("v", v, meaning="m/s")
        w_ = as_float_array("omega", omega, meaning="rad/s")
        lo, hi = self.shrunk(margin)
        feasible = np.asarray(self.feasible)
        # only turns in place stick where both bounds are the same infinity: keep the
        # command's turn on that side
        ccw_only, cw_only = np.isposinf(lo), np.isneginf(hi)
        v_out = np.where(ccw_only | cw_only, 0.0, np.maximum(v_, 0.0))
        w_ = np.where(ccw_only, np.maximum(w_, 0.0), np.where(cw_only, np.minimum(w_, 0.0), w_))
        with np.errstate(invalid="ignore"):
            w_hi = np.where(np.isinf(hi), np.inf, hi * v_out)  # +inf, or -inf with v' = 0
            w_lo = np.where(np.isinf(lo), -np.inf, lo * v_out)
            w_out = np.minimum(np.maximum(w_, w_lo), w_hi)
        at_rest = v_out == 0
        spin_ok = np.where(w_out > 0, np.isposinf(hi), np.where(w_out < 0, np.isneginf(lo), True))
        w_out = np.where(at_rest & ~spin_ok, 0.0, w_out)
        w_out = np.where(np.isfinite(w_out), w_out, 0.0)  # an empty side at rest: stand still
        v_out = np.where(feasible, v_out, 0.0)
        w_out = np.where(feasible, w_out, 0.0)
        v_out, w_out = np.broadcast_arrays(v_out, w_out)
        return np.array(v_out), np.array(w_out)

    def admits(self, v: ArrayLike, omega: ArrayLike, *, rtol: float = 1e-12) -> NDArray[np.bool_]:
        """Whether robot commands ``(v, omega)`` keep the contact stuck.

        Parameters
        ----------
        v, omega : array_like
            Forward speed (m/s) and yaw rate (rad/s); broadcast with the bounds.
        rtol : float, optional
            Relative slack on the inequalities, default 1e-12.

        Returns
        -------
        numpy.ndarray of bool
            ``v >= 0 and k_min v <= omega <= k_max v`` (with infinite bounds
            read as no bound); False wherever ``feasible`` is False.

        Examples
        --------
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> b.admits(0.1, [0.0, 0.02, 0.05]).tolist()
        [True, True, False]
        """
        v_ = as_float_array("v", v, meaning="m/s")
        w_ = as_float_array("omega", omega, meaning="rad/s")
        rtol_ = as_float_array("rtol", rtol, lower=0.0, upper=1.0, meaning="a relative slack")
        if rtol_.ndim != 0:
            raise ValueError(f"rtol must be a single number, got shape {rtol_.shape}")
        rtol = float(rtol_)
        k_lo, k_hi = np.asarray(self.k_min), np.asarray(self.k_max)
        tol = rtol * (np.abs(v_) + np.abs(w_))
        v_ = np.where((v_ < 0) & (v_ >= -tol), 0.0, v_)  # a hair backwards is at rest
        moving = v_ > 0
        with np.errstate(invalid="ignore", over="ignore"):
            # v > 0: k_min v <= omega <= k_max v (an infinite bound is no bound on its side,
            # and the other infinity admits nothing); never inf * 0
            lim_hi = np.where(np.isfinite(k_hi), k_hi * v_, np.where(k_hi > 0, np.inf, -np.inf))
            lim_lo = np.where(np.isfinite(k_lo), k_lo * v_, np.where(k_lo > 0, np.inf, -np.inf))
            slack_hi = rtol * (np.abs(w_) + np.abs(np.where(np.isfinite(lim_hi), lim_hi, 0.0)))
            slack_lo = rtol * (np.abs(w_) + np.abs(np.where(np.isfinite(lim_lo), lim_lo, 0.0)))
            forward = (w_ <= lim_hi + slack_hi) & (w_ >= lim_lo - slack_lo)
        # v == 0: a turn in place needs the infinite bound on its side; rest always sticks
        spin = np.where(w_ > 0, np.isposinf(k_hi), np.where(w_ < 0, np.isneginf(k_lo), True))
        ok = np.where(moving, forward, (v_ == 0) & spin) & np.asarray(self.feasible)
        return np.asarray(ok)


#: Regime set by the more restrictive of the two limits, indexed by that limit's code:
#: :data:`LIMITS` is ordered from the most to the least restrictive, so the worse of two
#: limits is the larger code -- both friction edges: the closed form; a contact end on
#: either side: contact limited; no limit on a side: unbounded.
_REGIME_OF_WORST_LIMIT = np.array([_CLOSED, _CONTACT, _UNBOUNDED], dtype=np.int8)


def regime_codes(
    lim_min: NDArray[np.int8], lim_max: NDArray[np.int8], k_min: FloatArray,
    k_max: FloatArray, feasible: NDArray[np.bool_],
) -> NDArray[np.int8]:
    """Regime code of each configuration, from what sets each bound: the kernel.

    The one home of the rule (the robust bounds use it too): infeasible where no motion
    sticks; a single curvature where ``k_min == k_max``; else unbounded where a side has
    no limit, contact limited where a contact end sets a side, the closed form where
    friction edges set both (:data:`_REGIME_OF_WORST_LIMIT`).

    Parameters
    ----------
    lim_min, lim_max : numpy.ndarray of int8
        Codes into :data:`LIMITS` of what sets each bound.
    k_min, k_max : numpy.ndarray
        The bounds.
    feasible : numpy.ndarray of bool
        Whether some motion sticks.

    Returns
    -------
    numpy.ndarray of int8
        Codes into :data:`REGIMES`.
    """
    worst = np.maximum(lim_min, lim_max)
    regime = np.array(np.take(_REGIME_OF_WORST_LIMIT, worst))  # fresh, also for 0-d input
    regime[k_min == k_max] = _SINGLE
    regime[~feasible] = _INFEASIBLE
    return regime


def _result(
    k_min: Any, k_max: Any, feasible: Any, regime: Any, lim_min: Any, lim_max: Any,
    checked: Any, half_span: Any,
) -> CurvatureBounds:
    """A CurvatureBounds with NumPy scalars for 0-d fields."""
    fields = (k_min, k_max, feasible, regime, lim_min, lim_max, checked, half_span)
    return CurvatureBounds(*(scalar_or_array(np.asarray(v)) for v in fields))


def _fit(x: Any, shape: tuple[int, ...]) -> Any:
    """``x`` broadcast to ``shape`` (itself when it already has it: broadcast_to is slow)."""
    return x if getattr(x, "shape", None) == shape else np.broadcast_to(x, shape)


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
    shapes = tuple(getattr(x, "shape", ()) for x in (k_min, k_max, half_span))
    shape = shapes[0] if shapes[0] == shapes[1] == shapes[2] else np.broadcast_shapes(*shapes)
    # fresh arrays (edited in place below); an interval narrower than the rounding of its
    # ends is one curvature (NaN, only where infeasible, is overwritten below)
    k_max = np.array(_fit(k_max, shape))
    k_min = np.minimum(_fit(k_min, shape), k_max)
    k_min += 0.0  # -0.0 (from 0 / -c) reads as 0.0
    k_max += 0.0
    feasible = np.array(_fit(feasible, shape))
    infeasible = ~feasible
    # _FRICTION == 0 and _END == 1: the limit code is "not set by a friction edge"
    lim_min = np.array(_fit(~lo_friction, shape), dtype=np.int8)
    lim_max = np.array(_fit(~hi_friction, shape), dtype=np.int8)
    if clip_lo is not None:
        lim_min[_fit(clip_lo, shape)] = _NONE
        lim_max[_fit(clip_hi, shape)] = _NONE
    if infeasible.any():
        k_min[infeasible] = np.nan
        k_max[infeasible] = np.nan
        lim_min[infeasible] = _NONE
        lim_max[infeasible] = _NONE
    if depth is not None:
        regime = regime_codes(lim_min, lim_max, k_min, k_max, feasible)
    else:
        regime = np.full(shape, _UNCHECKED, dtype=np.int8)
    return k_min, k_max, feasible, regime, lim_min, lim_max, half_span


def _bounds_scalar(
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
    lim_min = _NONE if h_lo <= 0 else (_FRICTION if lo_friction else _END)
    lim_max = _NONE if h_hi <= 0 else (_FRICTION if hi_friction else _END)
    k_min = min(k_min, k_max) + 0.0  # -0.0 reads as 0.0
    k_max += 0.0
    if not feasible:
        k_min = k_max = np.nan
        lim_min = lim_max = _NONE
        regime = _INFEASIBLE
    elif depth is None:
        regime = _UNCHECKED
    elif k_min == k_max:
        regime = _SINGLE
    elif _NONE in (lim_min, lim_max):
        regime = _UNBOUNDED
    else:
        regime = _CONTACT if _END in (lim_min, lim_max) else _CLOSED
    return (np.float64(k_min), np.float64(k_max), np.bool_(feasible), np.int8(regime),
            np.int8(lim_min), np.int8(lim_max), np.float64(half_span))


#: Configurations evaluated per chunk: temporaries stay in cache, and no array of the
#: full batch is allocated per intermediate step (allocation dominates elementwise work).
CHUNK = 1 << 14


def _pole_free(push: PushConfiguration) -> bool:
    """Whether ``max |y_o| max mu / min d_ro < 1 - POLE_BAND`` (from the validation's extremes).

    ``|q| <= mu / d_ro`` at both ends of the cut, so then ``1 + y_o q > POLE_BAND``
    everywhere and no end needs the exact fraction.
    """
    ext = push.extents
    if ext is None or not (ext["mu"] and ext["d_ro"] and ext["y_o"]):
        return False
    y_max = max(abs(ext["y_o"][0]), abs(ext["y_o"][1]))
    return y_max * ext["mu"][1] < (1.0 - POLE_BAND) * ext["d_ro"][0]


def _chunked(
    inputs: list[FloatArray | None], shape: tuple[int, ...], pole_free: bool = False
) -> tuple[NDArray[Any], ...]:
    """Evaluate :func:`_bounds_core` over chunks of the flattened broadcast batch."""
    size = int(np.prod(shape))
    if size <= CHUNK:
        *outs, half_span = _bounds_core(*inputs, pole_free=pole_free)  # type: ignore[arg-type, misc]
        return (*(_fit(o, shape) for o in outs), _fit(np.asarray(half_span), shape))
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


# --------------------------------------------------------------- the exact limit surface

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


def _exact_most_stable(margin: Any, thin: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
    """The command angle of largest facet margin: grid, then golden section where thin."""
    psi = np.linspace(-np.pi / 2, np.pi / 2, EXACT_GRID)[None, :]
    h_grid = margin(psi)[0]
    j = np.argmax(h_grid, axis=1)
    step = psi[0, 1] - psi[0, 0]
    lo = psi[0, 0] + np.maximum(j - 1, 0)[:, None] * step
    hi = psi[0, 0] + np.minimum(j + 1, EXACT_GRID - 1)[:, None] * step
    r = (np.sqrt(5) - 1) / 2
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1, f2 = margin(x1)[0], margin(x2)[0]
    needs = (h_grid.max(axis=1) <= EXACT_ROOM) | thin[:, 0]
    for _ in range(80 if needs.any() else 0):
        left = f1 > f2  # the maximum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - r * (hi - lo), lo + r * (hi - lo))
        fn = margin(xn)[0]
        x1, x2 = np.where(left, xn, x2), np.where(left, x1, xn)
        f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
        if np.all(hi - lo < 1e-14):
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
    step = psi[0, 1] - psi[0, 0]
    threshold = np.where(strict, 0.0, -EXACT_SLACK)
    h_grid = margin(psi)[0]
    offset = psi - best
    below = (offset < 0) & (h_grid < threshold)
    above = (offset > 0) & (h_grid < threshold)
    k_lo = np.where(below.any(axis=1), EXACT_GRID - 1 - np.argmax(below[:, ::-1], axis=1), -1)
    k_hi = np.where(above.any(axis=1), np.argmax(above, axis=1), -1)
    bounded = np.stack([k_lo >= 0, k_hi >= 0], axis=1)
    ends = np.array([[-np.pi / 2, np.pi / 2]])
    grid_pt = psi[0, 0] + np.maximum(np.stack([k_lo, k_hi], axis=1), 0) * step
    outer = np.where(bounded, grid_pt, ends)
    inner = np.repeat(best, 2, axis=1)
    for _ in range(46):  # from a grid step (0.05 rad) to below 1e-15 rad
        mid = 0.5 * (inner + outer)
        ok = margin(mid)[0] >= threshold
        inner = np.where(ok, mid, inner)
        outer = np.where(ok, outer, mid)
    which = margin(outer)[1]
    return np.where(bounded, inner, ends), bounded, which


def _angle_to_curvature(psi: FloatArray, toward: FloatArray, d: FloatArray) -> FloatArray:
    """``k = tan(psi) / d_ro``, +-inf at +-pi/2, rounded one step towards ``toward``."""
    k = np.tan(psi) / d
    k = np.where(psi >= np.pi / 2 - 1e-15, np.inf, k)
    k = np.where(psi <= -np.pi / 2 + 1e-15, -np.inf, k)
    inward = np.isfinite(k) & (k != toward)
    return np.where(inward, np.nextafter(k, toward), k)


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
    before it bracket the edge, which :func:`bracket_root` locates. Returns the edges in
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
    k_lo = _angle_to_curvature(edges[:, 0], toward, d[:, 0])
    k_hi = _angle_to_curvature(edges[:, 1], toward, d[:, 0])
    code = np.array([_FRICTION, _FRICTION, _END, _END, _FRICTION], dtype=np.int8)
    lims = np.where(bounded, code[which], _NONE).astype(np.int8)
    lims = np.where(thin, np.where(y1 == y2, _END, _FRICTION), lims)
    k_lo = np.where(thin[:, 0], k_hi, k_lo)
    lims = np.where(feasible[:, None], lims, _NONE)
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
    lims = np.full((m, 2), _NONE, dtype=np.int8)
    code = np.array([_FRICTION, _FRICTION, _END, _END, _FRICTION], dtype=np.int8)
    rows = np.flatnonzero(~thin & has_e)
    for attempt in range(2):  # from the ellipsoid's interval, then from the crossing
        if not rows.size:
            break
        edges, bounded, which, c, ok = _exact_fast(case, rows, lo_e, hi_e)
        r = rows[ok]
        psi_lo[r], psi_hi[r], toward[r] = edges[ok, 1], edges[ok, 0], c[ok]
        lims[r] = np.where(bounded[ok], code[which[ok]], _NONE)[:, ::-1]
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
        lims[r] = np.where(case.y1[r] == case.y2[r], _END, _FRICTION)[:, None]
    d = case.d
    k_lo = _angle_to_curvature(psi_lo, np.tan(toward) / d, d)
    k_hi = _angle_to_curvature(psi_hi, np.tan(toward) / d, d)
    lims[~feasible] = _NONE
    nan = np.full(m, np.nan)
    out = [np.where(feasible, k_lo, nan), np.where(feasible, k_hi, nan), feasible,
           lims[:, 0], lims[:, 1]]
    rest = np.flatnonzero(~done)
    if rest.size:
        for o, v in zip(out, _exact_scan([x[rest] for x in cfg], surface), strict=True):
            o[rest] = v
    return tuple(out)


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
    code = (_FRICTION, _FRICTION, _END, _END, _FRICTION)
    edges, lims = [0.0, 0.0], [_NONE, _NONE]
    for side, seq in ((1, [c, *hi_pts, end]), (0, [c, *lo_pts, -end])):
        h = [h_c, *(case.margin(x) for x in seq[1:])]
        j = next((i for i, v in enumerate(h) if v < 0), None)
        if j is None:  # unbounded: the turn in place
            edges[side] = seq[3]
            continue
        inner, outer = bracket_root_scalar(case.margin, seq[j - 1], seq[j], h[j - 1], h[j],
                                           EXACT_PSI_TOL)
        g = case.values(outer)
        edges[side], lims[side] = inner, code[g.index(min(g))]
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


def _exact_scalar(cfg: list[float]) -> tuple[Any, ...] | None:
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
        lims = [_END if case.y1 == case.y2 else _FRICTION] * 2
    else:
        fast = _exact_fast_scalar(case, lo_e, hi_e) if has_e else None
        if fast is None:
            return None
        (edges, lims), toward, feasible = fast, 0.5 * (lo_e + hi_e), True
    if not feasible:
        return math.nan, math.nan, False, _NONE, _NONE
    to = math.tan(toward) / case.d
    k_lo, k_hi = (_angle_to_curvature_scalar(x, to, case.d) for x in edges)
    return k_lo, k_hi, True, lims[0], lims[1]


def _angle_to_curvature_scalar(psi: float, toward: float, d: float) -> float:
    """:func:`_angle_to_curvature` of one angle, in floats."""
    if psi >= math.pi / 2 - 1e-15:
        return math.inf
    if psi <= -math.pi / 2 + 1e-15:
        return -math.inf
    k = math.tan(psi) / d
    return math.nextafter(k, toward) if k != toward else k


def _exact_columns(push: PushConfiguration) -> list[Any]:
    """``mu, d_ro, y_o, depth, y_1, y_2``: the columns of the exact search."""
    seg = push.contact
    return [push.mu, push.d_ro, push.y_o, push.depth, seg[..., 0], seg[..., 1]]


def _exact_bounds(
    shape: tuple[int, ...], push: PushConfiguration, surface: LimitSurface
) -> CurvatureBounds:
    """Bounds under a surface that is no ellipsoid, chunked over the flattened batch."""
    cols = _exact_columns(push)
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
    return _result(k_min, k_max, feasible, regime, lim_min, lim_max, np.ones(shape, dtype=bool),
                   np.full(shape, np.nan))


def _exact_dispatch(
    shape: tuple[int, ...], push: PushConfiguration, surface: LimitSurface
) -> CurvatureBounds:
    """:func:`_exact_bounds`, or :func:`_exact_scalar` for one uniform-rectangle case.

    The scalar path takes the surfaces whose wrench has the closed form of a uniform
    rectangle (:attr:`~motioncone.LimitSurface.rectangle_sides`): ``"exact"`` and a
    pressure flagged as a uniform rectangle.
    """
    sides = surface.rectangle_sides
    if shape == () and sides is not None:
        cols = _exact_columns(push)
        cols += [0.5 * np.asarray(sides[0]), 0.5 * np.asarray(sides[1]), surface.mean_radius]
        if all(np.ndim(x) == 0 for x in cols):
            out = _exact_scalar([float(x) for x in cols])
            if out is not None:
                k_min, k_max, feasible, lim_min, lim_max = out
                regime = _scalar_regime(k_min, k_max, feasible, lim_min, lim_max)
                return CurvatureBounds(np.float64(k_min), np.float64(k_max),
                                       np.bool_(feasible), np.int8(regime), np.int8(lim_min),
                                       np.int8(lim_max), np.bool_(True), np.float64(np.nan))
    return _exact_bounds(shape, push, surface)


def _scalar_regime(k_min: float, k_max: float, feasible: bool, lim_min: int,
                   lim_max: int) -> int:
    """:func:`regime_codes` of one configuration, in Python scalars."""
    if not feasible:
        return _INFEASIBLE
    if k_min == k_max:
        return _SINGLE
    return int(_REGIME_OF_WORST_LIMIT[max(lim_min, lim_max)])


def _rescaled(push: PushConfiguration) -> tuple[PushConfiguration, Any]:
    """The push in units of ``d_ro`` when a length is outside :data:`LENGTH_RANGE`.

    Returns the push to compute with and the factor ``1/d_ro`` that turns its
    curvatures back into 1/m (``None`` when no rescaling was needed).
    """
    # the positive lengths set the scale. Offsets need no check of their own here: the
    # contact lies on the face (so within the width), and y_o (<= 1e100 by validation)
    # only enters 1 + y_o q and its products with in-range quantities, which stay finite
    has_geometry = push.depth is not None
    names = ["d_ro"] + (["depth", "width"] if has_geometry else [])
    lo, hi = LENGTH_RANGE
    ext = push.extents
    if ext is not None and all(ext[n] for n in names):
        if all(lo <= ext[n][0] and ext[n][1] <= hi for n in names):
            return push, None  # the validation found the extremes: no pass over them

    def outside(sizes: list[Any], offsets: list[Any]) -> bool:
        for x in sizes:
            if (float(x) < lo or float(x) > hi) if x.ndim == 0 else (x.min() < lo or
                                                                    x.max() > hi):
                return True
        for x in offsets:
            if (abs(float(x)) > hi) if x.ndim == 0 else (x.max() > hi or x.min() < -hi):
                return True
        return False

    if not outside([getattr(push, n) for n in names], []):
        return push, None
    surface = push.limit_surface
    if surface is not None and (surface.pressure is not None or (
            surface.matrix is None and surface.rectangle_sides is None)):
        raise ValueError(
            f"lengths outside {LENGTH_RANGE} m cannot be used with a limit surface of a "
            "pressure distribution: describe the object in metres of ordinary size"
        )
    d = push.d_ro
    depth = width = contact = None
    if has_geometry:
        depth, width, contact = push.depth / d, push.width / d, push.contact / d[..., None]
        if surface is not None and surface.matrix is not None:
            surface = EllipsoidalLimitSurface(surface.gamma * d)
        elif surface is not None:
            surface = ExactLimitSurface.uniform_rectangle(depth, width)
    out = PushConfiguration._trusted(push.mu, np.ones_like(d), push.y_o / d, depth, width,
                                     contact, surface, push.bumper)
    if outside([out.depth, out.width] if has_geometry else [],
               [out.y_o] + ([out.contact] if has_geometry else [])):
        raise ValueError(
            "the lengths d_ro, y_o, depth, width and contact span more than "
            f"{LENGTH_RANGE[1] / LENGTH_RANGE[0]:.0e} in ratio: the result cannot be "
            "represented in floating point"
        )
    return out, 1.0 / d


def _scaled(b: CurvatureBounds, factor: Any, model: str) -> CurvatureBounds:
    """Bounds computed in units of ``d_ro``, back in 1/m, labelled with their model."""
    if factor is None:
        return b if b.limit_surface_model == model else replace(b, limit_surface_model=model)
    with np.errstate(over="ignore"):
        k_min, k_max = b.k_min * factor, b.k_max * factor
    half = b.closed_form_half_span / factor
    return replace(_result(k_min, k_max, b.feasible, b.regime_code, b.k_min_limit_code,
                           b.k_max_limit_code, b.contact_checked, half),
                   limit_surface_model=model)


def compute_curvature_bounds(
    mu: ArrayLike | PushConfiguration,
    d_ro: ArrayLike | None = None,
    *,
    y_o: ArrayLike | None = None,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact: ArrayLike | None = None,
    limit_surface: LimitSurfaceLike = None,
    bumper: ArrayLike | None = None,
) -> CurvatureBounds:
    """Curvature bounds ``k_min <= omega/v <= k_max`` of stable pushing.

    A differential-drive robot with a flat bumper pushes an object whose
    pushed face ``x = -depth/2`` (object frame) touches the bumper along
    ``contact``. The contact sticks iff the object twist the robot imposes lies
    in the object's motion cone (wrench cone of the contact mapped through the
    limit surface); this is evaluated exactly, for every contact segment
    including a point contact.

    Parameters
    ----------
    mu : array_like or PushConfiguration
        A :class:`~motioncone.PushConfiguration` (the one form of a push: then
        no other argument is given, not even ``y_o=0``); or, as a keyword
        convenience that builds one, the pusher-object Coulomb friction
        coefficient ``tan(theta_mu)``, finite, >= 0.
    d_ro : array_like
        x of the object centre in the robot frame, metres, > 0.
    y_o : array_like, optional
        y of the object centre in the robot frame, metres (default 0;
        positive = object to the robot's left).
    depth, width : array_like, optional
        Object extent along the push and across it (the pushed face), metres,
        > 0. Give both or neither. Without them the result is the paper's
        closed form, with ``regime == "unchecked"``.
    contact : array_like, shape (..., 2), optional
        Contact segment ``(y_1, y_2)`` on the face in the object frame,
        ``-width/2 <= y_1 <= y_2 <= width/2``; ``y_1 == y_2`` is a point
        contact. Default: where ``bumper`` meets the face, else the whole face.
    limit_surface : None, "ellipsoid", "exact" or LimitSurface
        The object's limit surface (:func:`~motioncone.push.resolve_limit_surface`);
        default: the paper's ellipsoid of a uniform pressure over the
        ``depth x width`` footprint (:func:`~motioncone.gamma_rectangle`).
        ``"exact"``: the exact limit surface of that uniform pressure (closed
        form); an :class:`~motioncone.ExactLimitSurface`: the exact surface of
        any pressure distribution, whose extent in O must match ``depth`` and
        ``width``. Under an exact surface ``closed_form_half_span`` is NaN and
        ``regime == "closed_form"`` means "set by the friction edges" (the
        values then differ from the paper's; see ``docs/limit_surfaces.md``).
    bumper : array_like, shape (..., 2), optional
        The bumper's extent ``(y_lo, y_hi)`` across the robot, in R: the
        default contact is where it meets the face
        (:func:`~motioncone.contact_from_bumper`).

    Returns
    -------
    CurvatureBounds
        Fields of the broadcast shape of all parameters. Every finite bound is
        rounded inwards: the bound itself sticks.

    Raises
    ------
    ValueError
        For a push given together with any other argument (the message names
        them), a non-finite or out-of-range parameter, a contact off the face or
        with ``y_1 > y_2``, only one of ``depth``/``width``, a limit surface
        that does not fit the footprint, lengths whose ratio floating point
        cannot represent, or shapes that do not broadcast. The message names
        the parameter and the value.

    Notes
    -----
    Each of the four facets of the contact wrench cone (two friction-cone
    edges, two contact ends), mapped through ``H^{-1}`` onto the nonholonomic
    plane, is a half-plane of robot commands. In the plane's coordinate
    ``q = omega / v_x`` they intersect in an interval that does not depend on
    ``y_o`` (:func:`~motioncone.motion_cone.face_motion_cone_cut`); the
    monotone map ``k = q / (1 + y_o q)`` (with ``v >= 0``) gives the bounds.
    The tests check this against the half-planes of
    :func:`~motioncone.reference.robot_half_planes`, a linear program and
    the ray-based construction (:mod:`motioncone.reference`). Under an exact
    surface the bounds are found by a search over the command angle
    ``atan(k)``. See ``docs/theory.md``.

    Examples
    --------
    The paper's Husky setup (theta_mu = 12 deg):

    >>> b = compute_curvature_bounds(np.tan(np.radians(12)), 0.66, depth=0.32, width=0.48)
    >>> round(float(b.k_min), 5), round(float(b.k_max), 5), bool(b.feasible), str(b.regime)
    (-0.32206, 0.32206, True, 'closed_form')

    A point contact at the centre of the face admits straight pushing only:

    >>> b = compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48, contact=(0.0, 0.0))
    >>> float(b.k_min), float(b.k_max), str(b.regime)
    (0.0, 0.0, 'single_curvature')

    Arrays broadcast:

    >>> compute_curvature_bounds([0.1, 0.2, 0.4], 0.66).k_max.round(4)
    array([0.1515, 0.303 , 0.6061])
    """
    push = _push_of(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=contact,
                    limit_surface=limit_surface, bumper=bumper)
    push, factor = _rescaled(push)
    shape = push.shape
    surface = push.limit_surface
    if surface is not None and surface.matrix is None:  # no ellipsoid: the root search
        sides = surface.rectangle_sides
        if sides is not None:
            shape = tuple(np.broadcast_shapes(shape, np.shape(sides[0]), np.shape(sides[1])))
        return _scaled(_exact_dispatch(shape, push, surface), factor, "exact")
    model = "none" if push.depth is None else "ellipsoid"
    seg = push.contact
    inputs: list[FloatArray | None] = [push.mu, push.d_ro, push.y_o, None, None, None, None,
                                       None]
    if push.depth is not None:
        rho = None if surface is None else 1.0 / np.asarray(surface.gamma)
        if rho is not None:
            shape = tuple(np.broadcast_shapes(shape, rho.shape))
        inputs[3:] = [push.depth, push.width, seg[..., 0], seg[..., 1], rho]
    if shape == () and all(x is None or x.ndim == 0 for x in inputs):
        scalars = [None if x is None else float(x) for x in inputs]
        k_min, k_max, feasible, regime, lim_min, lim_max, half_span = _bounds_scalar(
            *cast(list[Any], scalars))
        checked = np.bool_(push.depth is not None)
        b = CurvatureBounds(k_min, k_max, feasible, regime, lim_min, lim_max, checked,
                            half_span, limit_surface_model=model)
        return _scaled(b, factor, model)
    k_min, k_max, feasible, regime, lim_min, lim_max, half_span = _chunked(
        inputs, shape, _pole_free(push) if factor is None else False)
    b = _result(k_min, k_max, feasible, regime, lim_min, lim_max,
                _fit(np.asarray(push.depth is not None), shape), half_span)
    return _scaled(b, factor, model)


def _push_of(mu: Any, d_ro: Any, **geometry: Any) -> PushConfiguration:
    """The push of :func:`compute_curvature_bounds`'s two forms (one push, or keywords)."""
    if isinstance(mu, PushConfiguration):
        given = sorted(k for k, v in geometry.items() if v is not None)
        given = (["d_ro"] if d_ro is not None else []) + given
        if given:
            raise ValueError(
                "pass either a PushConfiguration or the keyword form, not both: got a "
                f"PushConfiguration and {', '.join(given)} (the push holds its geometry; "
                "change it with dataclasses.replace(push, ...))"
            )
        return mu
    if d_ro is None:
        raise ValueError("d_ro must be given (x of the object centre in R, metres, > 0), got None")
    y_o = geometry.pop("y_o")
    return PushConfiguration(mu, d_ro, 0.0 if y_o is None else y_o, **geometry)
