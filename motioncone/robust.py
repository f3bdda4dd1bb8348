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
from .bounds import compute_curvature_bounds
from .bounds_result import LIMITS, CurvatureBounds, regime_codes
from .push import PushConfiguration, contact_from_bumper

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


def _box(
    push: PushConfiguration, mu_range: Any, y_o_range: Any, contact_range: Any
) -> tuple[dict[str, tuple[float, float]], Any]:
    """The parameter box, and the bumper that still ties the contact to ``y_o`` (or None)."""
    if not isinstance(push, PushConfiguration):
        raise ValueError("push must be a PushConfiguration (the nominal push; ranges widen "
                         f"its mu, y_o and contact), got {type(push).__name__}")
    if not push.has_geometry:
        raise ValueError("robust bounds need the object's footprint: the "
                         "PushConfiguration has no depth and width")
    if push.shape != ():
        raise ValueError("robust bounds take one configuration box: the PushConfiguration "
                         f"holds a batch of shape {push.shape}; give ranges instead")
    bumper = push.bumper
    if y_o_range is None:
        y_o_range = push.y_o
    if contact_range is None and (bumper is None or np.ndim(y_o_range) == 0):
        contact_range = push.contact
    box = {"mu": _range("mu_range", push.mu if mu_range is None else mu_range, lower=0.0,
                        meaning="friction coefficients"),
           "y_o": _range("y_o_range", y_o_range, meaning="y of the object centre in R, metres")}
    width = float(push.width)
    if contact_range is not None:
        box["y_1"], box["y_2"] = _contact_ranges(contact_range, 0.5 * width)
    else:  # every segment the bumper makes over the y_o range
        ends = [contact_from_bumper(bumper, y, width).tolist() for y in box["y_o"]]
        box["y_1"] = (ends[1][0], ends[0][0])  # the segment moves right as y_o drops
        box["y_2"] = (ends[1][1], ends[0][1])
        bumper = None  # the ends are no longer tied to one y_o
    return box, bumper


def _points(box: dict[str, tuple[float, float]], samples: int, seed: int) -> FloatArray:
    """The box's corners, then ``samples`` uniform interior points (those with ``y_1 <= y_2``)."""
    ranges = [box[p] for p in PARAMETERS]
    pts = np.unique(np.array(list(itertools.product(*ranges))), axis=0)
    if samples:
        lo, hi = np.array(ranges).T
        pts = np.vstack([pts, lo + np.random.default_rng(seed).random((samples, 4)) * (hi - lo)])
    return pts[pts[:, 2] <= pts[:, 3]]


def compute_robust_curvature_bounds(
    push: PushConfiguration,
    *,
    mu_range: ArrayLike | None = None,
    y_o_range: ArrayLike | None = None,
    contact_range: ArrayLike | None = None,
    samples: int = 256,
    seed: int = 0,
) -> RobustCurvatureBounds:
    """Curvatures that stick for every ``mu``, ``y_o`` and contact in given ranges.

    The push holds the exact values (``d_ro``, the footprint, the limit surface,
    the bumper) and the nominal ``mu``, ``y_o`` and contact; each range that is
    given widens (replaces) that field. With a push that has a ``bumper`` and a
    ``y_o_range`` but no ``contact_range``, the contact is every segment the
    bumper makes over that range (ends taken independently, which is
    conservative).

    Parameters
    ----------
    push : PushConfiguration
        One configuration (no batch) with its footprint.
    mu_range : float or (float, float), optional
        Friction coefficient, or its range ``(mu_lo, mu_hi)``, >= 0 (default:
        the push's ``mu``).
    y_o_range : float or (float, float), optional
        y of the object centre in R, or its range (default: the push's ``y_o``).
    contact_range : array_like, optional
        ``(y_1, y_2)`` or, with uncertainty, ``((y_1_lo, y_1_hi), (y_2_lo,
        y_2_hi))`` in O; default: the push's contact, or where its bumper meets
        the face over the ``y_o`` range. With a bumper the range must lie where
        the bumper meets the face at every ``y_o``.
    samples : int, optional
        Interior samples when the surface is no ellipsoid (``matrix is None``:
        ``"exact"``, an :class:`~motioncone.ExactLimitSurface`; default 256;
        unused for the ellipsoid, whose corners suffice).
    seed : int, optional
        Seed of those samples (default 0).

    Returns
    -------
    RobustCurvatureBounds
        The robust interval, its regime and limits, and where it is attained.

    Raises
    ------
    ValueError
        For a push that is no single :class:`~motioncone.PushConfiguration` with a
        footprint, a bad range (``lo > hi``, wrong shape, off the face),
        ``samples`` or ``seed`` that is not an integer >= 0, or any configuration
        of the box that :class:`~motioncone.PushConfiguration` rejects; the
        message names the parameter.

    Notes
    -----
    Only the push form exists: the ranges are keywords beside the nominal push,
    so the push is validated once by :class:`~motioncone.PushConfiguration` and no
    second keyword form repeats its fields and checks.

    Examples
    --------
    The paper's Husky case with friction known to +-20 %:

    >>> from motioncone.cases import PAPER_MU, PAPER_PUSH
    >>> r = compute_robust_curvature_bounds(PAPER_PUSH, mu_range=(0.8 * PAPER_MU, 1.2 * PAPER_MU))
    >>> round(float(r.k_max), 5), str(r.regime), r.proven, bool(r.admits(0.1, 0.02))
    (0.25764, 'closed_form', True, True)
    """
    n = _count("samples", samples)
    rng_seed = _count("seed", seed)
    box, bumper = _box(push, mu_range, y_o_range, contact_range)
    surface = push.limit_surface
    proven = surface is None or surface.matrix is not None
    pts = _points(box, 0 if proven else n, rng_seed)
    corners = PushConfiguration(pts[:, 0], push.d_ro, pts[:, 1], push.depth, push.width,
                                pts[:, 2:], surface, bumper)
    return _result(compute_curvature_bounds(corners), pts, proven)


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
