"""Robust curvature bounds: stable for every value of uncertain parameters.

Friction is rarely known to better than +-20 % and the contact segment and the
object's offset drift while pushing. :func:`compute_robust_curvature_bounds`
returns the curvatures that stick for *every* friction coefficient, offset and
contact segment in given intervals: the intersection of the intervals
``[k_min(p), k_max(p)]`` over the parameter box, ``[max k_min, min k_max]``.

Why the corners suffice (ellipsoidal limit surface, see ``docs/limit_surfaces.md``):
the cut of the motion cone is ``q in [max(-mu/d, -y_2/c), min(mu/d, -y_1/c)]``
with ``q = omega/v_x`` and ``c > 0`` independent of ``mu``, ``y_o`` and the
contact; so ``q_max`` is non-decreasing in ``mu`` and non-increasing in ``y_1``,
``q_min`` non-increasing in ``mu`` and in ``y_2``. The curvature
``k = q / (1 + y_o q)`` increases with ``q`` and decreases with ``y_o``
(``dk/dy_o = -k^2 <= 0``). Hence ``k_max`` is smallest at
``(mu_min, y_1 max, y_o max)`` and ``k_min`` largest at
``(mu_min, y_2 min, y_o min)``: both are corners of the box, and an
infeasible configuration anywhere in the box makes the corner interval empty.
Under an exact limit surface no such monotonicity is proven: the corners are
evaluated together with random interior samples, and the result is marked
``proven=False`` (it can only be too permissive if a worse point lies between
the samples).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_float_array
from .bounds import compute_curvature_bounds
from .exact_limit_surface import ExactLimitSurface

__all__ = ["RobustCurvatureBounds", "compute_robust_curvature_bounds"]


@dataclass(frozen=True)
class RobustCurvatureBounds:
    """Curvature interval that sticks for every parameter value in a box.

    Parameters
    ----------
    k_min, k_max : float
        The robust bounds (NaN if no curvature sticks for all values).
    feasible : bool
        Whether some curvature sticks for every value.
    proven : bool
        True when the extreme values provably suffice (ellipsoidal model);
        False for a sampled result (exact limit surface).
    k_min_at, k_max_at : dict
        The parameter values (``mu``, ``y_o``, ``y_1``, ``y_2``) that set each
        bound.
    evaluated : int
        How many configurations were evaluated.
    """

    k_min: float
    k_max: float
    feasible: bool
    proven: bool
    k_min_at: dict[str, float]
    k_max_at: dict[str, float]
    evaluated: int


def _interval(name: str, value: ArrayLike, **bounds: Any) -> tuple[float, float]:
    arr = as_float_array(name, value, **bounds)
    if arr.ndim == 0:
        return float(arr), float(arr)
    if arr.shape != (2,) or arr[0] > arr[1]:
        raise ValueError(f"{name} must be a number or an interval (lo, hi) with lo <= hi, "
                         f"got {value!r}")
    return float(arr[0]), float(arr[1])


def compute_robust_curvature_bounds(
    mu: ArrayLike,
    d_ro: float,
    *,
    y_o: ArrayLike = 0.0,
    depth: float,
    width: float,
    contact: ArrayLike | None = None,
    limit_surface: Any = None,
    samples: int = 256,
    seed: int = 0,
) -> RobustCurvatureBounds:
    """Curvatures that stick for every ``mu``, ``y_o`` and contact in given intervals.

    Parameters
    ----------
    mu : float or (float, float)
        Friction coefficient, or its interval ``(mu_lo, mu_hi)``.
    d_ro : float
        x of the object centre in R, metres.
    y_o : float or (float, float), optional
        y of the object centre in R, or its interval (default 0).
    depth, width : float
        Object footprint, metres.
    contact : array_like, optional
        ``(y_1, y_2)`` or, with uncertainty, ``((y_1_lo, y_1_hi), (y_2_lo,
        y_2_hi))``; default: the whole face.
    limit_surface : optional
        As in :func:`~motioncone.compute_curvature_bounds`; an exact surface
        switches to corners plus ``samples`` random interior points.
    samples : int, optional
        Interior samples for the exact limit surface (default 256).
    seed : int, optional
        Seed of those samples.

    Returns
    -------
    RobustCurvatureBounds
        The robust interval and where it is attained.

    Raises
    ------
    ValueError
        For a bad interval (``lo > hi``, wrong shape) or any parameter that
        :func:`~motioncone.compute_curvature_bounds` rejects.

    Examples
    --------
    The Husky case with friction known to +-20 %:

    >>> mu = np.tan(np.radians(12.0))
    >>> r = compute_robust_curvature_bounds((0.8 * mu, 1.2 * mu), 0.66, depth=0.32, width=0.48)
    >>> round(r.k_max, 5), r.proven
    (0.25764, True)
    """
    mu_lo, mu_hi = _interval("mu", mu, lower=0.0)
    y_lo, y_hi = _interval("y_o", y_o)
    if contact is None:
        y1_lo = y1_hi = -0.5 * float(width)
        y2_lo = y2_hi = 0.5 * float(width)
    else:
        c = as_float_array("contact", contact)
        if c.shape == (2,):
            c = np.stack([[c[0], c[0]], [c[1], c[1]]])
        if c.shape != (2, 2) or c[0, 0] > c[0, 1] or c[1, 0] > c[1, 1]:
            raise ValueError("contact must be (y_1, y_2) or ((y_1_lo, y_1_hi), (y_2_lo, y_2_hi)) "
                             f"with lo <= hi, got {contact!r}")
        (y1_lo, y1_hi), (y2_lo, y2_hi) = c.tolist()
    corners = np.array(list(itertools.product((mu_lo, mu_hi), (y_lo, y_hi), (y1_lo, y1_hi),
                                              (y2_lo, y2_hi))))
    exact = isinstance(limit_surface, ExactLimitSurface) or (
        isinstance(limit_surface, str) and limit_surface == "exact"
    )
    pts = corners
    if exact:
        rng = np.random.default_rng(seed)
        lo = np.array([mu_lo, y_lo, y1_lo, y2_lo])
        hi = np.array([mu_hi, y_hi, y1_hi, y2_hi])
        pts = np.vstack([corners, lo + rng.random((int(samples), 4)) * (hi - lo)])
    # a segment needs y_1 <= y_2: drop samples where the intervals overlap the wrong way
    pts = pts[pts[:, 2] <= pts[:, 3]]
    b = compute_curvature_bounds(pts[:, 0], d_ro, y_o=pts[:, 1], depth=depth, width=width,
                                 contact=pts[:, 2:], limit_surface=limit_surface)
    names = ("mu", "y_o", "y_1", "y_2")

    def at(i: int) -> dict[str, float]:
        return {n: float(v) for n, v in zip(names, pts[i], strict=True)}

    if not np.all(b.feasible):
        bad = int(np.argmin(b.feasible))
        return RobustCurvatureBounds(np.nan, np.nan, False, not exact, at(bad), at(bad), len(pts))
    i_min, i_max = int(np.argmax(b.k_min)), int(np.argmin(b.k_max))
    k_min, k_max = float(b.k_min[i_min]), float(b.k_max[i_max])
    ok = k_min <= k_max
    return RobustCurvatureBounds(
        k_min if ok else np.nan, k_max if ok else np.nan, bool(ok), not exact,
        at(i_min), at(i_max), len(pts),
    )
