"""Robust curvature bounds: stable for every value of uncertain parameters.

Friction is rarely known to better than +-20 % and the contact segment and the
object's offset drift while pushing. :func:`compute_robust_curvature_bounds`
returns the curvatures that stick for *every* friction coefficient, offset and
contact segment in given ranges: the intersection of the intervals
``[k_min(p), k_max(p)]`` over the parameter box, ``[max k_min, min k_max]``.

Why the corners suffice (ellipsoidal limit surface, see ``docs/limit_surfaces.md``):
the cut of the motion cone is ``q in [max(-mu/d, -y_2/c), min(mu/d, -y_1/c)]``
with ``q = omega/v_x`` and ``c > 0`` independent of ``mu``, ``y_o`` and the
contact; so ``q_max`` is non-decreasing in ``mu`` and non-increasing in ``y_1``,
``q_min`` non-increasing in ``mu`` and in ``y_2``. The curvature
``k = q / (1 + y_o q)`` increases with ``q`` and decreases with ``y_o``
(``dk/dy_o = -k^2 <= 0``; an end that would need the robot to reverse is the turn
in place, ``k = -sign(y_o) inf``, which keeps both monotone). Hence ``k_max`` is
smallest at ``(mu_min, y_1 max, y_o max)`` and ``k_min`` largest at
``(mu_min, y_2 min, y_o min)``: both are corners of the box, and an infeasible
configuration anywhere in the box makes the corner interval empty. Only segments
with ``y_1 <= y_2`` exist, so the box is first cut to them (``y_1 <= y_2 max``,
``y_2 >= y_1 min``), which leaves the set of segments unchanged; a corner of the
cut box with ``y_1 > y_2`` means the box holds point contacts at two places,
which share no curvature, and the other corners then give an empty interval.
Under a limit surface that is no ellipsoid (an exact surface) no such
monotonicity is proven: the corners are evaluated together with random interior
samples, and the result is marked ``proven=False`` (it can only be too
permissive if a worse point lies between the samples).
"""

from __future__ import annotations

import itertools
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array, scalar_or_array
from .bounds import LIMITS, CurvatureBounds, compute_curvature_bounds, regime_codes
from .push import LimitSurfaceLike, PushConfiguration, as_push, contact_from_bumper

__all__ = ["RobustCurvatureBounds", "compute_robust_curvature_bounds"]

#: The uncertain parameters, in the order of a point of the box.
PARAMETERS = ("mu", "y_o", "y_1", "y_2")


@dataclass(frozen=True)
class RobustCurvatureBounds(CurvatureBounds):
    """Curvature interval that sticks for every parameter value in a box.

    A :class:`~motioncone.CurvatureBounds` (same fields, ``regime``,
    ``k_min_limit``, ``k_max_limit`` and :meth:`~motioncone.CurvatureBounds.admits`)
    of one configuration box, so anything that consumes bounds takes robust ones.
    It subclasses rather than holds a ``CurvatureBounds``: holding one would need a
    forwarding property for every field and method.

    Parameters
    ----------
    k_min, k_max : numpy.float64
        The robust bounds (NaN both if no curvature sticks for every value).
    feasible : numpy.bool_
        Whether some curvature sticks for every value in the box.
    regime_code : numpy.int8
        Index into :data:`~motioncone.REGIMES`, from what sets each robust bound:
        ``"closed_form"`` when friction-cone edges set both (at the worst
        corners), ``"contact_limited"`` when a contact end sets one,
        ``"single_curvature"``, ``"unbounded"``, ``"infeasible"``.
    k_min_limit_code, k_max_limit_code : numpy.int8
        Index into :data:`~motioncone.LIMITS` of the constraint that sets each
        bound at the configuration that sets it.
    contact_checked : numpy.bool_
        Always True (the footprint is required).
    closed_form_half_span : numpy.float64
        NaN: a box has no single ``l*``.
    proven : bool
        True when the corners provably suffice (ellipsoidal model); False for a
        sampled result (exact limit surface).
    k_min_at, k_max_at : dict
        The parameter values (``mu``, ``y_o``, ``y_1``, ``y_2``) of the
        configuration that sets each bound (an infeasible one where no
        curvature sticks).
    evaluated : int
        How many configurations were evaluated.
    limit_surface_model : str
        The model of the evaluated bounds (keyword-only; see
        :class:`~motioncone.CurvatureBounds`).
    """

    proven: bool
    k_min_at: dict[str, float]
    k_max_at: dict[str, float]
    evaluated: int


def _range(name: str, value: ArrayLike, **bounds: Any) -> tuple[float, float]:
    """``(lo, hi)`` of a number or a pair, checked."""
    arr = as_float_array(name, value, **bounds)
    if arr.ndim == 0:
        return float(arr), float(arr)
    if arr.shape != (2,) or arr[0] > arr[1]:
        raise ValueError(f"{name} must be a number or a range (lo, hi) with lo <= hi, "
                         f"got {value!r}")
    return float(arr[0]), float(arr[1])


def _count(name: str, value: Any) -> int:
    """A non-negative integer (not a bool), or a ValueError naming it."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral) \
            or value < 0:
        raise ValueError(f"{name} must be an integer >= 0, got {value!r}")
    return int(value)


def _contact_ranges(
    contact_range: ArrayLike, half_width: float
) -> tuple[tuple[float, float], tuple[float, float]]:
    """``((y_1_lo, y_1_hi), (y_2_lo, y_2_hi))`` of a segment or of ranges of its ends."""
    c = as_float_array("contact_range", contact_range, meaning="metres in O")
    if c.shape == (2,):
        c = np.stack([[c[0], c[0]], [c[1], c[1]]])
    if c.shape != (2, 2):
        raise ValueError("contact_range must be (y_1, y_2) or ((y_1_lo, y_1_hi), (y_2_lo, "
                         f"y_2_hi)), got {contact_range!r}")
    for end, (lo, hi) in zip(("y_1", "y_2"), c.tolist(), strict=True):
        if lo > hi:
            raise ValueError(f"contact_range: the range of {end} must have lo <= hi, got "
                             f"({lo!r}, {hi!r})")
    if c[0, 0] > c[1, 1]:
        raise ValueError("contact_range holds no segment with y_1 <= y_2: y_1 >= "
                         f"{c[0, 0]!r} > y_2 max {c[1, 1]!r}")
    if np.any(np.abs(c) > half_width * (1.0 + 1e-12)):
        raise ValueError("contact_range must lie on the pushed face, -width/2 <= y <= width/2 "
                         f"= {half_width!r}, got {contact_range!r}")
    (y1_lo, y1_hi), (y2_lo, y2_hi) = c.tolist()
    # only segments with y_1 <= y_2 exist: cut the box to them (see the module docstring)
    return (y1_lo, min(y1_hi, y2_hi)), (max(y2_lo, y1_lo), y2_hi)


def _scalar(name: str, value: Any) -> float:
    arr = np.asarray(value)
    if arr.shape != ():
        raise ValueError(f"robust bounds take one configuration box: {name} must be a number, "
                         f"got shape {arr.shape}")
    return float(arr)


def _box(
    mu_range: Any, d_ro: Any, y_o_range: Any, depth: Any, width: Any, contact_range: Any,
    limit_surface: LimitSurfaceLike, bumper: Any,
) -> tuple[dict[str, tuple[float, float]], dict[str, Any]]:
    """The parameter box and the exact fields (d_ro, depth, width, surface, bumper)."""
    if isinstance(mu_range, PushConfiguration):
        if d_ro is not None or any(v is not None for v in (depth, width, limit_surface, bumper)):
            raise ValueError("with a PushConfiguration only y_o_range and contact_range may be "
                             "given (its other fields are the exact values)")
        push = mu_range
        if not push.has_geometry:
            raise ValueError("robust bounds need the object's footprint: the "
                             "PushConfiguration has no depth and width")
        if push.shape != ():
            raise ValueError("robust bounds take one configuration box: the PushConfiguration "
                             f"holds a batch of shape {push.shape}; give ranges instead")
        fields, _ = as_push(push)
        if y_o_range is None:
            y_o_range = push.y_o
        if contact_range is None and (push.bumper is None or np.ndim(y_o_range) == 0):
            contact_range = push.contact
        mu_range = push.mu
    else:
        mu_lo = _range("mu_range", mu_range, lower=0.0, meaning="friction coefficients")[0]
        for name, value in (("depth", depth), ("width", width)):
            if value is None:
                raise ValueError(f"robust bounds need the object's footprint: {name} must be "
                                 "given (metres, > 0), got None")
        fields, _ = as_push(mu_lo, d_ro, depth=depth, width=width, limit_surface=limit_surface)
        if bumper is not None:
            fields["bumper"] = as_float_array("bumper", bumper, meaning="(y_lo, y_hi) in R")
    exact: dict[str, Any] = {f: _scalar(f, fields[f]) for f in ("d_ro", "depth", "width")}
    exact["limit_surface"] = fields["limit_surface"]
    exact["bumper"] = fields["bumper"]
    box = {"mu": _range("mu_range", mu_range, lower=0.0, meaning="friction coefficients"),
           "y_o": _range("y_o_range", 0.0 if y_o_range is None else y_o_range,
                         meaning="y of the object centre in R, metres")}
    half = 0.5 * exact["width"]
    if contact_range is not None:
        box["y_1"], box["y_2"] = _contact_ranges(contact_range, half)
    elif exact["bumper"] is not None:  # every segment the bumper makes over the y_o range
        ends = [contact_from_bumper(exact["bumper"], y, exact["width"]).tolist()
                for y in box["y_o"]]
        box["y_1"] = (ends[1][0], ends[0][0])  # the segment moves right as y_o drops
        box["y_2"] = (ends[1][1], ends[0][1])
        exact["bumper"] = None  # the ends are no longer tied to one y_o
    else:
        box["y_1"], box["y_2"] = (-half, -half), (half, half)
    return box, exact


def _points(box: dict[str, tuple[float, float]], samples: int, seed: int) -> FloatArray:
    """The box's corners, then ``samples`` uniform interior points (those with ``y_1 <= y_2``)."""
    ranges = [box[p] for p in PARAMETERS]
    pts = np.unique(np.array(list(itertools.product(*ranges))), axis=0)
    if samples:
        lo, hi = np.array(ranges).T
        pts = np.vstack([pts, lo + np.random.default_rng(seed).random((samples, 4)) * (hi - lo)])
    return pts[pts[:, 2] <= pts[:, 3]]


def compute_robust_curvature_bounds(
    mu_range: ArrayLike | PushConfiguration,
    d_ro: ArrayLike | None = None,
    *,
    y_o_range: ArrayLike | None = None,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact_range: ArrayLike | None = None,
    limit_surface: LimitSurfaceLike = None,
    bumper: ArrayLike | None = None,
    samples: int = 256,
    seed: int = 0,
) -> RobustCurvatureBounds:
    """Curvatures that stick for every ``mu``, ``y_o`` and contact in given ranges.

    Two forms, as :func:`~motioncone.compute_curvature_bounds`: the keyword form
    ``(mu_range, d_ro, depth=..., width=..., ...)``, or a
    :class:`~motioncone.PushConfiguration` first, whose fields are the exact
    values; then only ``y_o_range`` and ``contact_range`` may be given, and each
    one that is given widens (replaces) that field. With a push that has a
    ``bumper`` and a ``y_o_range`` but no ``contact_range``, the contact is every
    segment the bumper makes over that range (as in the keyword form).

    Parameters
    ----------
    mu_range : float, (float, float) or PushConfiguration
        Friction coefficient, or its range ``(mu_lo, mu_hi)``, >= 0; or a
        scalar push description.
    d_ro : float, optional
        x of the object centre in R, metres, > 0 (keyword form: required).
    y_o_range : float or (float, float), optional
        y of the object centre in R, or its range (default: exactly 0, or the
        push's ``y_o``).
    depth, width : float
        Object footprint, metres, > 0 (keyword form: required).
    contact_range : array_like, optional
        ``(y_1, y_2)`` or, with uncertainty, ``((y_1_lo, y_1_hi), (y_2_lo,
        y_2_hi))`` in O; default: where ``bumper`` meets the face over the
        ``y_o`` range (ends taken independently, which is conservative), else
        the whole face (or the push's contact).
    limit_surface : optional
        As in :func:`~motioncone.compute_curvature_bounds`; a surface that is no
        ellipsoid (``"exact"``, an :class:`~motioncone.ExactLimitSurface`)
        switches to corners plus ``samples`` random interior points.
    bumper : array_like, shape (2,), optional
        The bumper's extent ``(y_lo, y_hi)`` in R; with a ``contact_range`` the
        range must lie where the bumper meets the face at every ``y_o``.
    samples : int, optional
        Interior samples when the surface is no ellipsoid (default 256; unused
        for the ellipsoid, whose corners suffice).
    seed : int, optional
        Seed of those samples (default 0).

    Returns
    -------
    RobustCurvatureBounds
        The robust interval, its regime and limits, and where it is attained.

    Raises
    ------
    ValueError
        For a bad range (``lo > hi``, wrong shape, off the face), a missing
        footprint, ``samples`` or ``seed`` that is not an integer >= 0, or any
        parameter that :func:`~motioncone.compute_curvature_bounds` rejects; the
        message names the parameter.

    Examples
    --------
    The Husky case with friction known to +-20 %:

    >>> mu = np.tan(np.radians(12.0))
    >>> r = compute_robust_curvature_bounds((0.8 * mu, 1.2 * mu), 0.66, depth=0.32, width=0.48)
    >>> round(float(r.k_max), 5), str(r.regime), r.proven, bool(r.admits(0.1, 0.02))
    (0.25764, 'closed_form', True, True)
    """
    n = _count("samples", samples)
    rng_seed = _count("seed", seed)
    box, exact = _box(mu_range, d_ro, y_o_range, depth, width, contact_range, limit_surface,
                      bumper)
    surface = exact["limit_surface"]
    proven = surface is None or surface.matrix is not None
    pts = _points(box, 0 if proven else n, rng_seed)
    b = compute_curvature_bounds(pts[:, 0], exact["d_ro"], y_o=pts[:, 1], depth=exact["depth"],
                                 width=exact["width"], contact=pts[:, 2:], limit_surface=surface,
                                 bumper=exact["bumper"])
    return _result(b, pts, proven)


def _result(b: CurvatureBounds, pts: FloatArray, proven: bool) -> RobustCurvatureBounds:
    """The robust interval of the evaluated configurations ``pts``."""
    def at(i: int) -> dict[str, float]:
        return {n: float(v) for n, v in zip(PARAMETERS, pts[i], strict=True)}

    feasible = np.asarray(b.feasible)
    if not feasible.all():
        i_min = i_max = int(np.argmin(feasible))
    else:
        i_min, i_max = int(np.argmax(b.k_min)), int(np.argmin(b.k_max))
    k_min, k_max = float(b.k_min[i_min]), float(b.k_max[i_max])
    ok = bool(feasible.all()) and k_min <= k_max
    lim_min = str(b.k_min_limit[i_min]) if ok else "none"
    lim_max = str(b.k_max_limit[i_max]) if ok else "none"
    if not ok:
        k_min = k_max = np.nan
    regime = regime_codes(np.array(LIMITS.index(lim_min), np.int8),
                          np.array(LIMITS.index(lim_max), np.int8), np.array(k_min),
                          np.array(k_max), np.array(ok))
    fields = dict(k_min=k_min, k_max=k_max, feasible=ok, regime_code=int(regime),
                  k_min_limit_code=LIMITS.index(lim_min), k_max_limit_code=LIMITS.index(lim_max),
                  contact_checked=True, closed_form_half_span=np.nan)
    codes = ("regime_code", "k_min_limit_code", "k_max_limit_code")
    return RobustCurvatureBounds(
        **{k: np.int8(v) if k in codes else scalar_or_array(np.asarray(v))
           for k, v in fields.items()},
        proven=proven, k_min_at=at(i_min), k_max_at=at(i_max), evaluated=len(pts),
        limit_surface_model=b.limit_surface_model)
