"""Stable-pushing curvature bounds of a differential-drive robot: the main entry point.

:func:`compute_curvature_bounds` takes the pushing configuration (friction,
where the object sits, its footprint, the contact segment, its limit surface)
and returns the interval ``k_min <= k <= k_max`` of curvatures ``k = omega/v``
for which the contact sticks, for arrays of configurations at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import FloatArray, as_float_array, broadcast_named, check_contact, scalar_or_array
from .exact_limit_surface import ExactLimitSurface, exact_curvature_bounds
from .limit_surface import EllipsoidalLimitSurface, _mean_radius_half_sides
from .motion_cone import face_motion_cone_cut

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
    """

    k_min: Any
    k_max: Any
    feasible: Any
    regime_code: Any
    k_min_limit_code: Any
    k_max_limit_code: Any
    contact_checked: Any
    closed_form_half_span: Any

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
        k_lo, k_hi = np.asarray(self.k_min), np.asarray(self.k_max)
        tol = rtol * (np.abs(v_) + np.abs(w_))
        with np.errstate(invalid="ignore"):
            hi = np.where(np.isposinf(k_hi), True, w_ <= k_hi * v_ + tol)
            lo = np.where(np.isneginf(k_lo), True, w_ >= k_lo * v_ - tol)
        ok = (v_ >= -tol) & hi & lo & np.asarray(self.feasible)
        # v == 0 needs the matching infinite bound (or omega == 0)
        spin = (np.abs(v_) <= tol) & (np.abs(w_) > tol)
        ok &= ~spin | np.where(w_ > 0, np.isposinf(k_hi), np.isneginf(k_lo))
        return np.asarray(ok)


def _regime_codes(
    lim_min: NDArray[np.int8], lim_max: NDArray[np.int8], k_min: FloatArray,
    k_max: FloatArray, infeasible: NDArray[np.bool_] | None, clipped: bool = True,
) -> NDArray[np.int8]:
    """Regime code from the limit codes (_FRICTION 0, _END 1, _NONE 2) of both bounds."""
    regime = np.array(lim_min | lim_max, dtype=np.int8)  # 0: both are friction edges
    if clipped:
        regime[regime > _CONTACT] = _UNBOUNDED  # a "none" limit on a feasible bound
    regime[k_min == k_max] = _SINGLE
    if infeasible is not None:
        regime[infeasible] = _INFEASIBLE
    return regime


def _result(
    k_min: Any, k_max: Any, feasible: Any, regime: Any, lim_min: Any, lim_max: Any,
    checked: Any, half_span: Any,
) -> CurvatureBounds:
    """A CurvatureBounds with NumPy scalars for 0-d fields."""
    fields = (k_min, k_max, feasible, regime, lim_min, lim_max, checked, half_span)
    return CurvatureBounds(*(scalar_or_array(np.asarray(v)) for v in fields))


def _limit_surface_gamma(limit_surface: object) -> FloatArray:
    if isinstance(limit_surface, EllipsoidalLimitSurface):
        return np.asarray(limit_surface.gamma)
    raise ValueError(
        "limit_surface must be None (uniform pressure on the depth x width footprint), "
        "'exact', an EllipsoidalLimitSurface or an ExactLimitSurface, "
        f"got {limit_surface!r}"
    )


def _is_exact(limit_surface: object) -> bool:
    if isinstance(limit_surface, str):
        if limit_surface != "exact":
            _limit_surface_gamma(limit_surface)  # raises with the list of choices
        return True
    return isinstance(limit_surface, ExactLimitSurface)


#: Configurations per chunk on the exact-limit-surface path (each is evaluated at
#: a few hundred command angles).
EXACT_CHUNK = 512


def _exact_bounds(
    shape: tuple[int, ...], mu: FloatArray, d: FloatArray, y: FloatArray, depth: FloatArray,
    width: FloatArray, y1: FloatArray, y2: FloatArray, limit_surface: Any,
) -> CurvatureBounds:
    """Bounds under the exact limit surface, chunked over the flattened batch."""
    flat = [np.broadcast_to(x, shape).ravel() for x in (mu, d, y, depth, width, y1, y2)]
    size = int(np.prod(shape))
    ls = None if isinstance(limit_surface, str) else limit_surface
    out = [np.empty(size), np.empty(size), np.empty(size, bool), np.empty(size, np.int8),
           np.empty(size, np.int8)]
    for start in range(0, size, EXACT_CHUNK):
        sl = slice(start, start + EXACT_CHUNK)
        m, dd, yy, dep, wid, a, b = (x[sl] for x in flat)
        res = exact_curvature_bounds(m, dd, yy, dep, a, b, ls, wid)
        for o, r in zip(out, res, strict=True):
            o[sl] = r
    k_min, k_max, feasible, lim_min, lim_max = (o.reshape(shape) for o in out)
    regime = _regime_codes(lim_min, lim_max, k_min, k_max, ~feasible)
    return _result(k_min, k_max, feasible, regime, lim_min, lim_max, np.ones(shape, dtype=bool),
                   np.full(shape, np.nan))


def _fit(x: Any, shape: tuple[int, ...]) -> Any:
    """``x`` broadcast to ``shape`` (itself when it already has it: broadcast_to is slow)."""
    return x if getattr(x, "shape", None) == shape else np.broadcast_to(x, shape)


def _curvature_from_q(
    q_lo: FloatArray, q_hi: FloatArray, y: FloatArray
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_], Any, Any]:
    """Map an interval of ``q = omega / v_x`` (v_x > 0) to curvatures ``k = omega / v``.

    ``v = v_x h(q)`` with ``h(q) = 1 + y_o q``: only the part of ``[q_lo, q_hi]`` where
    ``h >= 0`` keeps ``v >= 0`` (non-empty iff ``h`` is >= 0 at an end), and
    ``k = q / h(q)`` increases with ``q`` there. An end with ``h <= 0`` is clipped to
    the root ``q* = -1/y_o`` of ``h``: a turn in place, ``k = -sign(y_o) inf``.
    Returns the clipped ends as masks, or ``None`` twice when nothing is clipped.
    """
    if not y.any():  # y_o == 0 everywhere: k == q
        return q_lo, q_hi, q_lo <= q_hi, None, None
    h_lo = y * q_lo
    h_lo += 1.0
    h_hi = y * q_hi
    h_hi += 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        k_lo = q_lo / h_lo
        k_hi = q_hi / h_hi
    clip_lo, clip_hi = h_lo <= 0, h_hi <= 0
    feasible = q_lo <= q_hi
    if not (clip_lo.any() or clip_hi.any()):
        return k_lo, k_hi, feasible, None, None
    # rare: part of the interval would need the robot to reverse
    feasible &= np.maximum(h_lo, h_hi) >= 0
    with np.errstate(invalid="ignore"):  # y_o == 0 never clips
        turn = -np.sign(y) * np.inf
    k_lo = np.where(clip_lo, turn, k_lo)
    k_hi = np.where(clip_hi, turn, k_hi)
    return k_lo, k_hi, feasible, clip_lo, clip_hi


def _bounds_core(
    mu: FloatArray,
    d: FloatArray,
    y: FloatArray,
    depth: FloatArray | None,
    width: FloatArray | None,
    y1: FloatArray | None,
    y2: FloatArray | None,
    rho: FloatArray | None,
) -> tuple[Any, ...]:
    """Bounds and codes for validated, mutually broadcastable arrays (one chunk)."""
    if depth is None:  # friction edges only: the paper's closed form
        q_hi = mu / d
        q_lo = -q_hi
        lo_friction: Any = np.True_
        hi_friction: Any = np.True_
        half_span: Any = np.nan
    else:
        if rho is None:
            rho = _mean_radius_half_sides(0.5 * depth, 0.5 * cast(FloatArray, width))
        q_lo, q_hi, lo_friction, hi_friction, half_span = face_motion_cone_cut(
            mu, d, depth, rho, cast(FloatArray, y1), cast(FloatArray, y2)
        )
    k_min, k_max, feasible, clip_lo, clip_hi = _curvature_from_q(q_lo, q_hi, y)
    shapes = tuple(getattr(x, "shape", ()) for x in (k_min, k_max, half_span))
    shape = shapes[0] if shapes[0] == shapes[1] == shapes[2] else np.broadcast_shapes(*shapes)
    k_min = np.array(_fit(k_min, shape))  # fresh arrays: edited in place below
    k_max = np.array(_fit(k_max, shape))
    k_min += 0.0  # -0.0 (from 0 / -c) reads as 0.0
    k_max += 0.0
    infeasible = _fit(~feasible, shape)
    any_infeasible = bool(infeasible.any())
    if any_infeasible:
        k_min[infeasible] = np.nan
        k_max[infeasible] = np.nan
    # limit codes: _FRICTION == 0, _END == 1, _NONE == 2
    lim_min = np.array(_fit(~lo_friction, shape), dtype=np.int8)
    lim_max = np.array(_fit(~hi_friction, shape), dtype=np.int8)
    if clip_lo is not None:
        lim_min[_fit(clip_lo, shape)] = _NONE
        lim_max[_fit(clip_hi, shape)] = _NONE
    if any_infeasible:
        lim_min[infeasible] = _NONE
        lim_max[infeasible] = _NONE
    mask = infeasible if any_infeasible else None
    if depth is not None:
        regime = _regime_codes(lim_min, lim_max, k_min, k_max, mask, clip_lo is not None)
    else:
        regime = np.full(shape, _UNCHECKED, dtype=np.int8)
        if mask is not None:  # pragma: no cover - the friction edges alone always admit k
            regime[mask] = _INFEASIBLE
    return k_min, k_max, ~infeasible, regime, lim_min, lim_max, half_span


#: Configurations evaluated per chunk: temporaries stay in cache, and no array of the
#: full batch is allocated per intermediate step (allocation dominates elementwise work).
CHUNK = 1 << 14


def _chunked(
    inputs: list[FloatArray | None], shape: tuple[int, ...]
) -> tuple[NDArray[Any], ...]:
    """Evaluate :func:`_bounds_core` over chunks of the flattened broadcast batch."""
    size = int(np.prod(shape))
    if size <= CHUNK:
        *outs, half_span = _bounds_core(*inputs)  # type: ignore[arg-type]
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
        for out, value in zip(result, _bounds_core(*part), strict=True):  # type: ignore[arg-type]
            out[sl] = value
    return tuple(r.reshape(shape) for r in result)


def compute_curvature_bounds(
    mu: ArrayLike,
    d_ro: ArrayLike,
    *,
    y_o: ArrayLike = 0.0,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact: ArrayLike | None = None,
    limit_surface: EllipsoidalLimitSurface | ExactLimitSurface | str | None = None,
) -> CurvatureBounds:
    """Curvature bounds ``k_min <= omega/v <= k_max`` of stable pushing.

    A differential-drive robot with a flat bumper pushes an object whose
    pushed face ``x = -depth/2`` (object frame) touches the bumper along
    ``contact``. The contact sticks iff the object twist the robot imposes lies
    in the object's motion cone (wrench cone of the contact mapped through the
    ellipsoidal limit surface); this is evaluated exactly, for every contact
    segment including a point contact, through the cone's facets.

    Parameters
    ----------
    mu : array_like
        Pusher-object Coulomb friction coefficient ``tan(theta_mu)``, finite,
        >= 0.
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
        contact. Default: the whole face.
    limit_surface : EllipsoidalLimitSurface, ExactLimitSurface or "exact", optional
        The object's limit surface; default: the ellipsoid of a uniform
        pressure over the ``depth x width`` footprint
        (:func:`~motioncone.gamma_rectangle`). ``"exact"``: the exact limit
        surface of that uniform pressure (closed form); an
        :class:`~motioncone.ExactLimitSurface`: the exact surface of any
        pressure distribution (one for all configurations). Under an exact
        surface ``closed_form_half_span`` is NaN and ``regime ==
        "closed_form"`` means "set by the friction edges" (the values then
        differ from the paper's; see ``docs/limit_surfaces.md``).

    Returns
    -------
    CurvatureBounds
        Fields of the broadcast shape of all parameters.

    Raises
    ------
    ValueError
        For a non-finite or out-of-range parameter, a contact off the face or
        with ``y_1 > y_2``, only one of ``depth``/``width``, or shapes that do
        not broadcast. The message names the parameter and the value.

    Notes
    -----
    Each of the four facets of the contact wrench cone (two friction-cone
    edges, two contact ends), mapped through ``H^{-1}`` onto the nonholonomic
    plane, is a half-plane of robot commands. In the plane's coordinate
    ``q = omega / v_x`` they intersect in an interval that does not depend on
    ``y_o`` (:func:`~motioncone.motion_cone.face_motion_cone_cut`); the
    monotone map ``k = q / (1 + y_o q)`` (with ``v >= 0``) gives the bounds.
    The tests check this against the half-planes of
    :func:`~motioncone.motion_cone.robot_half_planes`, a linear program and
    the ray-based construction. See ``docs/theory.md``.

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
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    d = as_float_array(
        "d_ro", d_ro, lower=0.0, strict=True, meaning="x of the object centre in R, metres"
    )
    y = as_float_array("y_o", y_o, meaning="y of the object centre in R, metres")
    if (depth is None) != (width is None):
        given, missing = ("depth", "width") if width is None else ("width", "depth")
        raise ValueError(f"depth and width must be given together: got {given} but not {missing}")
    # The cut of the motion cone by the nonholonomic plane is an interval of q = omega / v_x
    # that does not depend on y_o (motion_cone.face_motion_cone_cut); y_o enters only the map
    # from q to k = omega / v.
    if depth is None:
        for name, value in (("contact", contact), ("limit_surface", limit_surface)):
            if value is not None:
                raise ValueError(
                    f"{name} needs the object geometry: pass depth and width too, got "
                    f"{name}={value!r} without them"
                )
        shape = broadcast_named(mu=mu_, d_ro=d, y_o=y)
        inputs: list[FloatArray | None] = [mu_, d, y, None, None, None, None, None]
    else:
        dep = as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
        wid = as_float_array("width", cast(ArrayLike, width), lower=0.0, strict=True,
                             meaning="metres")
        broadcast_named(depth=dep, width=wid)
        if contact is None:
            y1, y2 = -0.5 * wid, 0.5 * wid
        else:
            y1, y2 = check_contact(contact, wid)
        named = dict(mu=mu_, d_ro=d, y_o=y, depth=dep, width=wid, contact=y1)
        if _is_exact(limit_surface):
            shape = broadcast_named(**named)
            return _exact_bounds(shape, mu_, d, y, dep, wid, y1, y2, limit_surface)
        rho = None if limit_surface is None else 1.0 / _limit_surface_gamma(limit_surface)
        shape = broadcast_named(**named, **({} if rho is None else {"limit_surface": rho}))
        inputs = [mu_, d, y, dep, wid, y1, y2, rho]
    k_min, k_max, feasible, regime, lim_min, lim_max, half_span = _chunked(inputs, shape)
    return _result(k_min, k_max, feasible, regime, lim_min, lim_max,
                   _fit(np.asarray(depth is not None), shape), half_span)
