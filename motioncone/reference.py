r"""Independent routes to the curvature bounds, used to cross-check the core.

:func:`motioncone.compute_curvature_bounds` evaluates the cut of the motion cone
in closed form (:func:`motioncone.motion_cone.face_motion_cone_cut`). The routes
here get the same interval by other means, so that the tests (and a sceptical
user) can hold them against each other:

* **V-route** (rays): edge wrenches -> ``H`` -> twist rays
  (:func:`object_motion_cone`) -> plane cut by double description
  (:func:`~motioncone.polyhedral_cone.intersect_cone_with_plane`) -> robot rays
  (:func:`robot_motion_cone_rays`) -> curvature interval
  (:func:`curvature_interval_from_robot_rays`). Any contact set, one configuration
  at a time.
* **H-route** (facets, batched): each facet ``n`` of ``W`` becomes, through
  ``H^{-1}`` and the plane's parametrisation ``t = v e_1 + omega b``, a half-plane
  ``alpha v + beta omega >= 0`` of robot commands (:func:`robot_half_planes`);
  their intersection with ``v >= 0`` is an interval of curvatures
  (:func:`curvature_interval_from_half_planes`).
* **LP** (:func:`lp_curvature_bounds`): the largest and smallest ``omega`` with
  ``v = 1`` such that the twist is ``H`` times a conic combination of the edge
  wrenches, by :func:`scipy.optimize.linprog`; built from the friction cone and
  the contact Jacobian, not from facets.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_d_ro, as_float_array, as_y_o, broadcast_named
from .limit_surface import EllipsoidalLimitSurface, ellipsoid_matrix
from .motion_cone import robot_command_from_twist
from .polyhedral_cone import (
    DEFAULT_TOL,
    PolyhedralCone,
    cone_from_rays,
    intersect_cone_with_plane,
)
from .wrench_cone import face_wrench_cone_rays

__all__ = [
    "curvature_interval_from_half_planes",
    "curvature_interval_from_robot_rays",
    "lp_curvature_bounds",
    "object_motion_cone",
    "robot_half_planes",
    "robot_motion_cone_rays",
]


def object_motion_cone(
    wrench_cone: PolyhedralCone,
    limit_surface: EllipsoidalLimitSurface,
    *,
    tol: float = DEFAULT_TOL,
) -> PolyhedralCone:
    """Object motion cone ``H W`` from a wrench cone (one configuration).

    Parameters
    ----------
    wrench_cone : PolyhedralCone
        Contact wrench cone ``W`` (e.g. from
        :func:`~motioncone.wrench_cone.wrench_cone_from_contacts`).
    limit_surface : EllipsoidalLimitSurface
        With a scalar ``gamma``.
    tol : float, optional
        Hull tolerance (:data:`~motioncone.polyhedral_cone.DEFAULT_TOL`).

    Returns
    -------
    PolyhedralCone
        Cone of object twists in O for which the contact sticks.

    Examples
    --------
    >>> from motioncone.wrench_cone import wrench_cone_from_contacts
    >>> w = wrench_cone_from_contacts(0.2, [(-0.16, -0.2), (-0.16, 0.2)])
    >>> v = object_motion_cone(w, EllipsoidalLimitSurface(6.9))
    >>> v.dim, len(v.rays)
    (3, 4)
    """
    h = limit_surface.matrix
    if h.shape != (3, 3):
        raise ValueError(
            "limit_surface must have a scalar gamma for a single cone, "
            f"got gamma of shape {np.shape(limit_surface.gamma)}"
        )
    gens = np.vstack([wrench_cone.rays, wrench_cone.lines, -wrench_cone.lines])
    return cone_from_rays(gens @ h.T, tol=tol)


def robot_motion_cone_rays(
    object_cone: PolyhedralCone,
    d_ro: float,
    y_o: float = 0.0,
    *,
    tol: float = DEFAULT_TOL,
) -> FloatArray:
    """Generators of the robot's motion cone in ``(v, omega)`` (V-route).

    Parameters
    ----------
    object_cone : PolyhedralCone
        Object motion cone in O.
    d_ro, y_o : float
        Object centre in R, metres.
    tol : float, optional
        Plane-cut tolerance (:data:`~motioncone.polyhedral_cone.DEFAULT_TOL`).

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        Generators (0, 1 or 2 rays; lines appear as two opposite rays) of the
        stable robot commands, before the ``v >= 0`` restriction.

    Examples
    --------
    A cone containing every twist with ``v_x >= 0``:

    >>> half = cone_from_rays([[1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    >>> robot_motion_cone_rays(half, 0.5).shape
    (3, 2)
    """
    d = float(as_d_ro(d_ro))
    y = float(as_y_o(y_o))
    cut = intersect_cone_with_plane(object_cone, [0.0, 1.0, -d], tol=tol)
    gens = np.vstack([cut.rays, cut.lines, -cut.lines])
    if len(gens) == 0:  # the cut is the origin alone
        return np.zeros((0, 2))
    vw = robot_command_from_twist(gens, y).reshape(-1, 2)
    norms = np.linalg.norm(vw, axis=1)
    return vw[norms > 0] / norms[norms > 0, None]


def curvature_interval_from_robot_rays(rays_vw: ArrayLike) -> tuple[float, float]:
    """Range of ``k = omega / v`` over a 2-D cone of commands, with ``v >= 0``.

    Parameters
    ----------
    rays_vw : array_like, shape (m, 2)
        Generators ``(v, omega)`` of a cone (any number, any directions).

    Returns
    -------
    k_min, k_max : float
        The interval of curvatures of non-zero commands in the cone with
        ``v >= 0``; ``v == 0`` commands count as ``k = +-inf``. ``(nan, nan)``
        if the cone has no such command.

    Examples
    --------
    >>> curvature_interval_from_robot_rays([[1.0, -0.3], [1.0, 0.3]])
    (-0.3, 0.3)
    >>> curvature_interval_from_robot_rays([[-1.0, 0.1], [1.0, 0.3]])
    (0.3, inf)
    """
    r = as_float_array("rays_vw", rays_vw, allow_empty=True).reshape(-1, 2)
    r = r[np.linalg.norm(r, axis=1) > 0]
    if len(r) == 0:
        return (np.nan, np.nan)
    ang = np.sort(np.arctan2(r[:, 1], r[:, 0]))
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    g = int(np.argmax(gaps))
    if gaps[g] < np.pi - 1e-12:  # the rays positively span the plane
        lo, hi = -np.pi / 2, np.pi / 2
    else:
        lo = ang[(g + 1) % len(ang)]
        hi = lo + 2 * np.pi - gaps[g]
        for shift in (0.0, 2 * np.pi, -2 * np.pi):
            a, b = max(lo + shift, -np.pi / 2), min(hi + shift, np.pi / 2)
            if a <= b + 1e-15:
                lo, hi = a, b
                break
        else:
            return (np.nan, np.nan)

    def k_of(phi: float) -> float:
        if phi >= np.pi / 2 - 1e-15:
            return np.inf
        if phi <= -np.pi / 2 + 1e-15:
            return -np.inf
        return float(np.tan(phi))

    return (k_of(lo), k_of(hi))


def robot_half_planes(
    wrench_facets: ArrayLike,
    gamma: ArrayLike,
    d_ro: ArrayLike,
    y_o: ArrayLike = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Half-planes ``alpha v + beta omega >= 0`` of stable robot commands (H-route).

    A robot command ``(v, omega)`` gives the twist ``t = v e_1 + omega b`` with
    ``b = (-y_o, d_ro, 1)``; the balancing wrench is ``H^{-1} t`` (up to a
    positive factor), and it must satisfy every facet ``n . w >= 0`` of the
    wrench cone: ``alpha = n . H^{-1} e_1``, ``beta = n . H^{-1} b`` with
    ``H^{-1} ∝ diag(1, 1, 1/gamma^2)``.

    Parameters
    ----------
    wrench_facets : array_like, shape (..., F, 3)
        Inward facet normals of the wrench cone in O.
    gamma : array_like, shape (...)
        Limit-surface ``gamma``, 1/m.
    d_ro, y_o : array_like, shape (...)
        Object centre in R.

    Returns
    -------
    alpha, beta : numpy.ndarray, shape (..., F)
        Coefficients of the half-planes.

    Examples
    --------
    >>> from motioncone.wrench_cone import face_wrench_cone_facets
    >>> f = face_wrench_cone_facets(0.2, 0.32, (-0.24, 0.24))
    >>> alpha, beta = robot_half_planes(f, 6.9, 0.66)
    >>> (-alpha / beta).round(4)  # curvature limit of each facet
    array([ 0.303 , -0.303 ,  1.8957, -1.8957])
    """
    n = as_float_array("wrench_facets", wrench_facets)
    if n.ndim < 2 or n.shape[-1] != 3:
        raise ValueError(f"wrench_facets must have shape (..., F, 3), got shape {n.shape}")
    g = as_float_array("gamma", gamma, lower=0.0, strict=True, meaning="1/m")
    d, y = as_d_ro(d_ro), as_y_o(y_o)
    broadcast_named(wrench_facets=n[..., 0, 0], gamma=g, d_ro=d, y_o=y)
    inv_g2 = (1.0 / g**2)[..., None]
    alpha = n[..., 0] + np.zeros_like(inv_g2)
    beta = -y[..., None] * n[..., 0] + d[..., None] * n[..., 1] + inv_g2 * n[..., 2]
    alpha, beta = np.broadcast_arrays(alpha, beta)
    return alpha, beta


def curvature_interval_from_half_planes(
    alpha: ArrayLike, beta: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Interval of ``k = omega / v`` (``v > 0``) satisfying ``alpha + beta k >= 0``.

    Each row is one half-plane ``alpha v + beta omega >= 0``; the last axis
    runs over the rows. A row with ``beta > 0`` bounds ``k`` from below by
    ``-alpha/beta``, one with ``beta < 0`` from above; a row with ``beta == 0``
    either holds for every ``k`` (``alpha >= 0``) or for none.

    Parameters
    ----------
    alpha, beta : array_like, shape (..., F)
        Half-plane coefficients.

    Returns
    -------
    k_min, k_max : numpy.ndarray, shape (...)
        Tightest bounds (``-inf`` / ``+inf`` when no row bounds that side).
        Where no ``k`` is admissible, ``k_min > k_max`` or a row with
        ``beta == 0 > alpha`` exists; the caller decides (see ``feasible``).
    arg_min, arg_max : numpy.ndarray of int, shape (...)
        Index of the row that sets each bound (``-1`` when unbounded).

    Examples
    --------
    >>> curvature_interval_from_half_planes([1.0, 1.0], [-2.0, 4.0])[:2]
    (array(-0.25), array(0.5))
    """
    a = as_float_array("alpha", alpha)
    b = as_float_array("beta", beta)
    a, b = np.broadcast_arrays(a, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        limit = -a / b
    upper = np.where(b < 0, limit, np.inf)
    lower = np.where(b > 0, limit, -np.inf)
    arg_max = np.argmin(upper, axis=-1)
    arg_min = np.argmax(lower, axis=-1)
    k_max = np.take_along_axis(upper, arg_max[..., None], axis=-1)[..., 0]
    k_min = np.take_along_axis(lower, arg_min[..., None], axis=-1)[..., 0]
    arg_max = np.where(np.isinf(k_max), -1, arg_max)
    arg_min = np.where(np.isinf(k_min), -1, arg_min)
    blocked = np.any((b == 0) & (a < 0), axis=-1)
    k_min = np.where(blocked, np.inf, k_min)
    k_max = np.where(blocked, -np.inf, k_max)
    return k_min, k_max, arg_min, arg_max


def lp_curvature_bounds(
    mu: float, d_ro: float, y_o: float, depth: float, contact: ArrayLike, gamma: float
) -> tuple[float, float]:
    """Smallest and largest ``k = omega / v`` by linear programming (one configuration).

    Variables ``(lambda_1..4, omega)`` with ``v = 1`` (Charnes-Cooper): the twist
    ``(1 - omega y_o, omega d_ro, omega)`` must equal ``H @ sum_j lambda_j w_j``,
    ``lambda >= 0``, with ``w_j`` the edge wrenches of the contact
    (:func:`~motioncone.face_wrench_cone_rays`: friction cone and contact
    Jacobian, not facets).

    Parameters
    ----------
    mu, d_ro, y_o, depth : float
        As in :func:`motioncone.compute_curvature_bounds`.
    contact : array_like, shape (2,)
        Contact segment ``(y_1, y_2)``.
    gamma : float
        Limit-surface ``gamma``, 1/m.

    Returns
    -------
    k_min, k_max : float
        ``-inf`` / ``+inf`` where unbounded, ``(nan, nan)`` where no ``v > 0``
        command sticks (a turn in place is reported through the infinite bound).

    Raises
    ------
    RuntimeError
        If the LP solver fails for another reason than infeasibility or an
        unbounded objective.

    Examples
    --------
    >>> k = lp_curvature_bounds(0.2, 0.66, 0.0, 0.32, (-0.24, 0.24), 6.4559)
    >>> [round(float(x), 4) for x in k]
    [-0.303, 0.303]
    """
    from scipy.optimize import linprog

    rays = face_wrench_cone_rays(mu, depth, contact)  # (4, 3)
    u = ellipsoid_matrix(np.asarray(float(gamma))) @ rays.T  # (3, 4) twist rays
    b = np.array([-float(y_o), float(d_ro), 1.0])
    a_eq = np.hstack([u, -b[:, None]])
    bounds = [(0, None)] * 4 + [(None, None)]
    out = []
    for sign in (+1.0, -1.0):  # minimise sign * omega
        res = linprog(c=[0, 0, 0, 0, sign], A_eq=a_eq, b_eq=[1.0, 0.0, 0.0], bounds=bounds,
                      method="highs")
        if res.status == 2:
            return (np.nan, np.nan)
        if res.status == 3:
            out.append(-sign * np.inf)
        elif res.status == 0:
            out.append(float(res.x[-1]))
        else:
            raise RuntimeError(f"linprog failed: {res.message}")
    return out[0], out[1]
