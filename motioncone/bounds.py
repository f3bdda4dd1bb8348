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
from .closed_form import closed_form_half_span
from .limit_surface import EllipsoidalLimitSurface, gamma_rectangle
from .motion_cone import curvature_interval_from_half_planes, robot_half_planes
from .wrench_cone import face_wrench_cone_facets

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

# facet rows of face_wrench_cone_facets -> which constraint they are
_FACET_LIMIT = np.array(["friction_edge", "friction_edge", "contact_end", "contact_end", "none"])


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
    regime : numpy.ndarray of str
        One of :data:`REGIMES`:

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
    k_min_limit, k_max_limit : numpy.ndarray of str
        The constraint that sets each bound, one of :data:`LIMITS`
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
    regime: Any
    k_min_limit: Any
    k_max_limit: Any
    contact_checked: Any
    closed_form_half_span: Any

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


def _limit_surface_gamma(
    limit_surface: object, depth: FloatArray, width: FloatArray
) -> FloatArray:
    if limit_surface is None:
        return gamma_rectangle(depth, width)
    if isinstance(limit_surface, EllipsoidalLimitSurface):
        return np.asarray(limit_surface.gamma)
    raise ValueError(
        "limit_surface must be None (uniform pressure on the depth x width footprint) or an "
        f"EllipsoidalLimitSurface, got {limit_surface!r}"
    )


def _labels(arg: NDArray[np.intp]) -> NDArray[np.str_]:
    return _FACET_LIMIT[arg]  # index -1 -> "none"


def compute_curvature_bounds(
    mu: ArrayLike,
    d_ro: ArrayLike,
    *,
    y_o: ArrayLike = 0.0,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact: ArrayLike | None = None,
    limit_surface: EllipsoidalLimitSurface | None = None,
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
    limit_surface : EllipsoidalLimitSurface, optional
        The object's limit surface; default: uniform pressure over the
        ``depth x width`` footprint (:func:`~motioncone.gamma_rectangle`).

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
    Each of the four facets ``n`` of the contact wrench cone (two friction-cone
    edges, two contact ends) turns into a half-plane
    ``alpha v + beta omega >= 0`` of robot commands
    (:func:`~motioncone.motion_cone.robot_half_planes`); the bounds are the
    tightest of them. See ``docs/theory.md``.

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

    if depth is None:
        for name, value in (("contact", contact), ("limit_surface", limit_surface)):
            if value is not None:
                raise ValueError(
                    f"{name} needs the object geometry: pass depth and width too, got "
                    f"{name}={value!r} without them"
                )
        shape = broadcast_named(mu=mu_, d_ro=d, y_o=y)
        # friction-edge facets only: alpha = mu, beta = -mu y_o -+ d_ro
        alpha = np.stack(np.broadcast_arrays(mu_, mu_), axis=-1)
        beta = np.stack(np.broadcast_arrays(-mu_ * y - d, -mu_ * y + d), axis=-1)
        k_min, k_max, arg_min, arg_max = curvature_interval_from_half_planes(alpha, beta)
        checked = np.zeros(shape, dtype=bool)
        half_span = np.full(shape, np.nan)
    else:
        dep = as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
        wid = as_float_array("width", cast(ArrayLike, width), lower=0.0, strict=True,
                             meaning="metres")
        broadcast_named(depth=dep, width=wid)
        if contact is None:
            y1, y2 = -0.5 * wid, 0.5 * wid
        else:
            y1, y2 = check_contact(contact, wid)
        gamma = _limit_surface_gamma(limit_surface, dep, wid)
        shape = broadcast_named(
            mu=mu_, d_ro=d, y_o=y, depth=dep, width=wid, contact=y1, gamma=gamma
        )
        facets = face_wrench_cone_facets(mu_, dep, np.stack(np.broadcast_arrays(y1, y2), -1))
        alpha, beta = robot_half_planes(facets, gamma, d, y)
        k_min, k_max, arg_min, arg_max = curvature_interval_from_half_planes(alpha, beta)
        checked = np.ones(shape, dtype=bool)
        half_span = np.broadcast_to(closed_form_half_span(mu_, d, dep, gamma), shape)

    k_min = np.broadcast_to(k_min, shape)
    k_max = np.broadcast_to(k_max, shape)
    feasible = k_min <= k_max
    k_min = np.where(feasible, k_min, np.nan)
    k_max = np.where(feasible, k_max, np.nan)
    lim_min = np.where(feasible, _labels(np.broadcast_to(arg_min, shape)), "none")
    lim_max = np.where(feasible, _labels(np.broadcast_to(arg_max, shape)), "none")

    regime = np.where(
        (lim_min == "friction_edge") & (lim_max == "friction_edge"),
        "closed_form",
        "contact_limited",
    ).astype("<U16")
    regime = np.where(np.isinf(k_min) | np.isinf(k_max), "unbounded", regime)
    regime = np.where(k_min == k_max, "single_curvature", regime)
    regime = np.where(checked, regime, "unchecked")
    regime = np.where(feasible, regime, "infeasible")

    fields: dict[str, Any] = dict(
        k_min=k_min,
        k_max=k_max,
        feasible=feasible,
        regime=regime,
        k_min_limit=lim_min,
        k_max_limit=lim_max,
        contact_checked=checked,
        closed_form_half_span=half_span,
    )
    return CurvatureBounds(**{k: scalar_or_array(np.asarray(v)) for k, v in fields.items()})
