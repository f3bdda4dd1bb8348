r"""Motion cones: object twists that keep the contact sticking, and the robot's.

The object's motion cone is the image of the contact wrench cone ``W`` under
the limit-surface normality map, ``V = {H w : w in W}``. A differential-drive
robot moving with ``(v, omega)`` gives the object, while the contact sticks,
the twist (in O)

.. math:: t = (v - \omega y_o,\; \omega d_{ro},\; \omega),

which lies on the *nonholonomic plane* ``v_y = d_ro * omega`` (normal
``(0, 1, -d_ro)``). Stable pushing is ``t in V``: the robot's motion cone is
``V`` cut by that plane, mapped to ``(v, omega)``.

Three routes are provided, and the tests hold them against each other:

* **V-route** (rays): edge wrenches -> ``H`` -> twist rays -> plane cut by
  double description (:func:`~motioncone.polyhedral_cone.intersect_cone_with_plane`)
  -> robot rays (:func:`robot_motion_cone_rays`) -> curvature interval
  (:func:`curvature_interval_from_robot_rays`). Any contact set, one
  configuration at a time.
* **H-route** (facets, batched): each facet ``n`` of ``W`` becomes, through
  ``H^{-1}`` and the plane's parametrisation ``t = v e_1 + omega b``, a
  half-plane ``alpha v + beta omega >= 0`` of robot commands
  (:func:`robot_half_planes`); their intersection with ``v >= 0`` is an
  interval of curvatures (:func:`curvature_interval_from_half_planes`).
* **closed-form cut** (batched, fastest): for a face contact under the ellipsoid
  the four half-planes, written in the plane coordinate ``q = omega / v_x``,
  intersect in ``max(-mu/d_ro, -y_2/c) <= q <= min(mu/d_ro, -y_1/c)``
  (:func:`face_motion_cone_cut`). This is what
  :func:`~motioncone.compute_curvature_bounds` uses.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array, broadcast_named
from .limit_surface import EllipsoidalLimitSurface
from .polyhedral_cone import (
    DEFAULT_TOL,
    PolyhedralCone,
    cone_from_rays,
    intersect_cone_with_plane,
)

__all__ = [
    "FaceMotionConeCut",
    "curvature_interval_from_half_planes",
    "curvature_interval_from_robot_rays",
    "nonholonomic_plane_normal",
    "object_motion_cone",
    "robot_command_from_twist",
    "robot_half_planes",
    "robot_motion_cone_rays",
    "face_motion_cone_cut",
    "twist_from_robot_command",
]


def _d_ro(d_ro: ArrayLike) -> FloatArray:
    return as_float_array(
        "d_ro", d_ro, lower=0.0, strict=True, meaning="x of the object centre in R, metres"
    )


def _y_o(y_o: ArrayLike) -> FloatArray:
    return as_float_array("y_o", y_o, meaning="y of the object centre in R, metres")


def twist_from_robot_command(
    v: ArrayLike, omega: ArrayLike, d_ro: ArrayLike, y_o: ArrayLike = 0.0
) -> FloatArray:
    """Object twist in O produced by a robot command while the contact sticks.

    Parameters
    ----------
    v, omega : array_like, shape (...)
        Robot forward speed (m/s) and yaw rate (rad/s) in R.
    d_ro, y_o : array_like, shape (...)
        Object centre in R, metres (``d_ro > 0``).

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(v - omega y_o, omega d_ro, omega)``.

    Examples
    --------
    >>> twist_from_robot_command(0.1, 0.2, 0.66, 0.05)
    array([0.09 , 0.132, 0.2  ])
    """
    v_ = as_float_array("v", v, meaning="m/s")
    w_ = as_float_array("omega", omega, meaning="rad/s")
    d, y = _d_ro(d_ro), _y_o(y_o)
    shape = broadcast_named(v=v_, omega=w_, d_ro=d, y_o=y)
    out = np.empty((*shape, 3))
    out[..., 0] = v_ - w_ * y
    out[..., 1] = w_ * d
    out[..., 2] = w_
    return out


def robot_command_from_twist(t_O: ArrayLike, y_o: ArrayLike = 0.0) -> FloatArray:
    """Robot command ``(v, omega)`` from an object twist on the nonholonomic plane.

    Parameters
    ----------
    t_O : array_like, shape (..., 3)
        Object twist in O, assumed to satisfy ``v_y = d_ro * omega``.
    y_o : array_like, shape (...)
        Object centre's y in R, metres.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``(v_x + y_o omega, omega)``.

    Examples
    --------
    >>> robot_command_from_twist([0.09, 0.132, 0.2], 0.05)
    array([0.1, 0.2])
    """
    t = as_float_array("t_O", t_O)
    if t.ndim == 0 or t.shape[-1] != 3:
        raise ValueError(f"t_O must have shape (..., 3), got shape {t.shape}")
    y = _y_o(y_o)
    broadcast_named(t_O=t[..., 0], y_o=y)
    v = t[..., 0] + y * t[..., 2]
    v, w = np.broadcast_arrays(v, t[..., 2])
    return np.stack([v, w], axis=-1)


def nonholonomic_plane_normal(d_ro: ArrayLike) -> FloatArray:
    """Normal ``(0, 1, -d_ro)`` of the plane of twists a differential drive allows.

    Parameters
    ----------
    d_ro : array_like, shape (...)
        x of the object centre in R, metres, > 0.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The (unnormalised) normal.

    Examples
    --------
    >>> nonholonomic_plane_normal(0.66)
    array([ 0.  ,  1.  , -0.66])
    """
    d = _d_ro(d_ro)
    return np.stack([np.zeros_like(d), np.ones_like(d), -d], axis=-1)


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
        Hull tolerance, default 1e-12.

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
        Plane-cut tolerance, default 1e-12.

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
    d = float(_d_ro(d_ro))
    y = float(_y_o(y_o))
    cut = intersect_cone_with_plane(object_cone, [0.0, 1.0, -d], tol=tol)
    gens = np.vstack([cut.rays, cut.lines, -cut.lines])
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
    r = as_float_array("rays_vw", rays_vw).reshape(-1, 2)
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
    d, y = _d_ro(d_ro), _y_o(y_o)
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


class FaceMotionConeCut(NamedTuple):
    """The motion cone of a face contact cut by the nonholonomic plane, in ``q = omega / v_x``.

    Attributes
    ----------
    q_lo, q_hi : numpy.ndarray
        The cut is ``{v_x > 0, q_lo <= omega / v_x <= q_hi}`` (empty if
        ``q_lo > q_hi``).
    lo_friction, hi_friction : numpy.ndarray of bool
        True where that end is set by a friction-edge facet (ties included),
        False where a contact-end facet sets it.
    half_span : numpy.ndarray
        The reach ``l* = mu (depth/2 + rho^2 / d_ro)`` of the friction edges.
    """

    q_lo: FloatArray
    q_hi: FloatArray
    lo_friction: np.ndarray
    hi_friction: np.ndarray
    half_span: FloatArray


def face_motion_cone_cut(
    mu: FloatArray,
    d_ro: FloatArray,
    depth: FloatArray,
    mean_radius: FloatArray,
    y_1: FloatArray,
    y_2: FloatArray,
) -> FaceMotionConeCut:
    r"""Cut of a face contact's motion cone by the nonholonomic plane (batched, exact).

    In the coordinates ``(v_x, omega)`` of the plane (``v_x = v - omega y_o``)
    the four facets of the wrench cone, mapped through ``H^{-1} ∝ diag(1, 1,
    \rho^2)`` (``\rho = 1/\gamma``), read

    .. math::

        \mu v_x \mp d_{ro}\,\omega \ge 0, \qquad
        -y_2 v_x \le c\,\omega \le -y_1 v_x, \qquad c = \rho^2 + d_{ro}\,\text{depth}/2,

    independent of ``y_o``; so the cut is the interval
    ``max(-mu/d_ro, -y_2/c) <= omega/v_x <= min(mu/d_ro, -y_1/c)`` of
    directions with ``v_x > 0``. Arguments must already be validated float
    arrays that broadcast together.

    Parameters
    ----------
    mu : numpy.ndarray
        Friction coefficient.
    d_ro : numpy.ndarray
        x of the object centre in R.
    depth : numpy.ndarray
        Object extent along the push.
    mean_radius : numpy.ndarray
        ``rho = 1/gamma`` of the ellipsoidal limit surface.
    y_1, y_2 : numpy.ndarray
        Contact segment.

    Returns
    -------
    FaceMotionConeCut
        The interval of ``q`` and what sets each end.

    Examples
    --------
    >>> cut = face_motion_cone_cut(*map(np.asarray, (0.2, 0.66, 0.32, 0.155, -0.24, 0.24)))
    >>> round(float(cut.q_hi), 5), bool(cut.hi_friction)
    (0.30303, True)
    """
    m = mu / d_ro
    c = mean_radius * mean_radius
    c += 0.5 * depth * d_ro
    neg_c = -c
    e_hi, e_lo = y_1 / neg_c, y_2 / neg_c
    neg_m = -m
    return FaceMotionConeCut(
        q_lo=np.maximum(neg_m, e_lo),
        q_hi=np.minimum(m, e_hi),
        lo_friction=neg_m >= e_lo,
        hi_friction=m <= e_hi,
        half_span=m * c,
    )
