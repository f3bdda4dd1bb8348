"""Stable-pushing curvature bounds of a differential-drive robot: the main entry point.

:func:`compute_curvature_bounds` takes the push (a :class:`~motioncone.PushConfiguration`,
or its keyword convenience) and returns the interval ``k_min <= k <= k_max`` of
curvatures ``k = omega/v`` for which the contact sticks, for arrays of configurations at
once. It picks the path: the ellipsoid's cut (:mod:`motioncone.ellipsoid_bounds`) where
the limit surface has a matrix, the root search (:mod:`motioncone.exact_bounds`)
otherwise, the scalar paths (:mod:`motioncone.scalar_bounds`) for one configuration,
and works in units of ``d_ro`` for lengths outside :data:`LENGTH_RANGE`. The result type
and its regimes are in :mod:`motioncone.bounds_result`.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray
from .bounds_result import LIMITS, REGIMES, CurvatureBounds, bounds_result, fit_shape, regime_code
from .ellipsoid_bounds import ellipsoid_bounds_chunked, pole_free
from .exact_bounds import exact_bounds, exact_columns
from .exact_limit_surface import ExactLimitSurface
from .limit_surface import EllipsoidalLimitSurface, LimitSurface
from .push import LimitSurfaceLike, PushConfiguration
from .scalar_bounds import ellipsoid_bounds_scalar, exact_bounds_scalar

__all__ = ["LIMITS", "REGIMES", "CurvatureBounds", "compute_curvature_bounds"]

#: Lengths (metres) whose magnitude lies outside ``[LENGTH_RANGE[0], LENGTH_RANGE[1]]``
#: are computed in units of ``d_ro`` (the mechanics is scale-free: ``k`` scales as
#: 1/length); inside it the formulas neither overflow nor underflow (they square and
#: cube lengths).
LENGTH_RANGE = (1e-60, 1e60)



def _exact_dispatch(
    shape: tuple[int, ...], push: PushConfiguration, surface: LimitSurface
) -> CurvatureBounds:
    """``exact_bounds``, or ``exact_bounds_scalar`` for one uniform-rectangle case.

    :func:`~motioncone.exact_bounds.exact_bounds` and
    :func:`~motioncone.scalar_bounds.exact_bounds_scalar`.

    The scalar path takes the surfaces whose wrench has the closed form of a uniform
    rectangle (:attr:`~motioncone.LimitSurface.rectangle_sides`): ``"exact"`` and a
    pressure flagged as a uniform rectangle.
    """
    sides = surface.rectangle_sides
    if shape == () and sides is not None:
        cols = exact_columns(push)
        cols += [0.5 * np.asarray(sides[0]), 0.5 * np.asarray(sides[1]), surface.mean_radius]
        if all(np.ndim(x) == 0 for x in cols):
            out = exact_bounds_scalar([float(x) for x in cols])
            if out is not None:
                k_min, k_max, feasible, lim_min, lim_max = out
                regime = regime_code(k_min, k_max, feasible, lim_min, lim_max)
                return CurvatureBounds(np.float64(k_min), np.float64(k_max),
                                       np.bool_(feasible), np.int8(regime), np.int8(lim_min),
                                       np.int8(lim_max), np.bool_(True), np.float64(np.nan))
    return exact_bounds(shape, push, surface)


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
        off = "; ".join(f"{n} ({_extremes(getattr(push, n))} m)"
                        if np.ndim(getattr(push, n)) else f"{n} = {_extremes(getattr(push, n))} m"
                        for n in names if outside([getattr(push, n)], []))
        raise ValueError(
            f"{off}: lengths outside {lo:g}..{hi:g} m cannot be used with a limit surface "
            "of a pressure distribution (it is not rescaled): describe the object in "
            "metres of ordinary size"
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


def _extremes(x: Any) -> str:
    """A length out of range for a message: the value, or an array's extremes beyond it."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        return repr(float(arr))
    lo, hi = LENGTH_RANGE
    parts = ([f"smallest {float(arr.min())!r}"] if arr.min() < lo else []) + (
        [f"largest {float(arr.max())!r}"] if arr.max() > hi else [])
    return ", ".join(parts)


def _scaled(b: CurvatureBounds, factor: Any, model: str) -> CurvatureBounds:
    """Bounds computed in units of ``d_ro``, back in 1/m, labelled with their model."""
    if factor is None:
        return b if b.limit_surface_model == model else replace(b, limit_surface_model=model)
    with np.errstate(over="ignore"):
        k_min, k_max = b.k_min * factor, b.k_max * factor
    half = b.closed_form_half_span / factor
    return replace(bounds_result(k_min, k_max, b.feasible, b.regime_code, b.k_min_limit_code,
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
        rounded inwards: the bound itself sticks. Under the ellipsoid its facets
        hold in exact arithmetic on the float inputs (a rigorous error bound); under
        an exact surface each keeps ``EXACT_STICK`` of its size, ten times the
        measured error of its float evaluation. Sets narrower than their rounding
        (point contacts, ``mu = 0``, an interval a few ulps wide) meet their
        facets within the rounding only, as does a bound beyond about
        ``1e10 / d_ro`` at the pole (``docs/limit_surfaces.md``).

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

    >>> from motioncone.cases import PAPER_MU, PAPER_PUSH
    >>> b = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> round(float(b.k_min), 5), round(float(b.k_max), 5), bool(b.feasible), str(b.regime)
    (-0.32206, 0.32206, True, 'closed_form')

    The same push as a :class:`~motioncone.PushConfiguration` (the paper's, with its bumper);
    a push with any geometry keyword is refused:

    >>> bool(compute_curvature_bounds(PAPER_PUSH).k_max == b.k_max)
    True
    >>> compute_curvature_bounds(PAPER_PUSH, y_o=0.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: pass either a PushConfiguration or the keyword form, not both: got a ...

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
        k_min, k_max, feasible, regime, lim_min, lim_max, half_span = ellipsoid_bounds_scalar(
            *cast(list[Any], scalars))
        checked = np.bool_(push.depth is not None)
        b = CurvatureBounds(k_min, k_max, feasible, regime, lim_min, lim_max, checked,
                            half_span, limit_surface_model=model)
        return _scaled(b, factor, model)
    k_min, k_max, feasible, regime, lim_min, lim_max, half_span = ellipsoid_bounds_chunked(
        inputs, shape, pole_free(push) if factor is None else False)
    b = bounds_result(k_min, k_max, feasible, regime, lim_min, lim_max,
                fit_shape(np.asarray(push.depth is not None), shape), half_span)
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
