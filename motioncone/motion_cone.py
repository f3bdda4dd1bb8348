r"""Motion cones: object twists that keep the contact sticking, and the robot's.

The object's motion cone is the image of the contact wrench cone ``W`` under
the limit-surface normality map, ``V = {H w : w in W}``. A differential-drive
robot moving with ``(v, omega)`` gives the object, while the contact sticks,
the twist (in O)

.. math:: t = (v - \omega y_o,\; \omega d_{ro},\; \omega),

which lies on the *nonholonomic plane* ``v_y = d_ro * omega`` (normal
``(0, 1, -d_ro)``). Stable pushing is ``t in V``: the robot's motion cone is
``V`` cut by that plane, mapped to ``(v, omega)``.

This module holds the plane, the map between robot commands and object twists
(the batched kernels :func:`robot_twist` and :func:`twist_curvature`), and the
fast exact cut of a face contact's motion cone (:func:`face_motion_cone_cut`,
what :func:`~motioncone.compute_curvature_bounds` uses): for a face contact under
the ellipsoid the four facet half-planes, written in the plane coordinate
``q = omega / v_x``, intersect in ``max(-mu/d_ro, -y_2/c) <= q <= min(mu/d_ro,
-y_1/c)``. The independent routes that cross-check it (rays and hulls, facet
half-planes, a linear program) are in :mod:`motioncone.reference`.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_d_ro, as_float_array, as_y_o, broadcast_named

__all__ = [
    "FaceMotionConeCut",
    "curvature_of_command_angle",
    "curvature_of_command_angle_scalar",
    "nonholonomic_plane_normal",
    "robot_command_from_twist",
    "twist_from_robot_command",
]


def robot_twist(v: Any, omega: Any, d_ro: Any, y_o: Any) -> FloatArray:
    """Object twist in O of a robot command while the contact sticks: the batched kernel.

    ``(v - omega y_o, omega d_ro, omega)``, the one home of this formula
    (:func:`twist_from_robot_command` validates and calls it). No validation:
    validated float arrays (or floats) that broadcast together.

    Parameters
    ----------
    v, omega : numpy.ndarray
        Robot command in R (m/s, rad/s).
    d_ro, y_o : numpy.ndarray
        Object centre in R, metres.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The twist.

    Examples
    --------
    >>> robot_twist(0.1, 0.2, 0.66, 0.05)
    array([0.09 , 0.132, 0.2  ])
    """
    vx = v - omega * y_o
    vy = omega * d_ro
    return np.stack(np.broadcast_arrays(vx, vy, omega), axis=-1).astype(float, copy=False)


def twist_curvature(t_O: Any, y_o: Any) -> FloatArray:
    """Robot curvature ``k = omega / v`` of an object twist on the nonholonomic plane.

    ``v = v_x + y_o omega`` (the inverse of :func:`robot_twist`), so
    ``k = omega / (v_x + y_o omega)``: the batched kernel; ``+-inf`` for a turn in
    place. No validation.

    Parameters
    ----------
    t_O : numpy.ndarray, shape (..., 3)
        Object twists in O.
    y_o : numpy.ndarray
        Object centre's y in R, metres.

    Returns
    -------
    numpy.ndarray
        Curvatures, 1/m.

    Examples
    --------
    >>> float(twist_curvature(np.array([0.09, 0.132, 0.2]), 0.05))
    2.0
    """
    t = np.asarray(t_O, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return t[..., 2] / (t[..., 0] + y_o * t[..., 2])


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
    d, y = as_d_ro(d_ro), as_y_o(y_o)
    broadcast_named(v=v_, omega=w_, d_ro=d, y_o=y)
    return robot_twist(v_, w_, d, y)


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
    y = as_y_o(y_o)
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
    d = as_d_ro(d_ro)
    return np.stack([np.zeros_like(d), np.ones_like(d), -d], axis=-1)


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
    end_scale : numpy.ndarray
        ``c = rho^2 + d_ro depth/2``: a contact end ``y`` bounds ``q`` at ``-y/c``.
    """

    q_lo: FloatArray
    q_hi: FloatArray
    lo_friction: np.ndarray
    hi_friction: np.ndarray
    half_span: FloatArray
    end_scale: FloatArray


def face_motion_cone_cut(
    mu: Any,
    d_ro: Any,
    depth: Any,
    mean_radius: Any,
    y_1: Any,
    y_2: Any,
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
    directions with ``v_x > 0``. A batched kernel: arguments must already be
    validated floats or float arrays that broadcast together.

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
        half_span=m * c,  # == closed_form.reach(...), fewer operations (tested equal)
        end_scale=c,
    )


#: Distance in ``psi`` (radians) from ``+-pi/2`` within which a command angle is the turn in
#: place (``k = +-inf``).
TURN_IN_PLACE_BAND = 1e-15


def curvature_of_command_angle(psi: FloatArray, toward: FloatArray, d: FloatArray) -> FloatArray:
    """The curvature of command angles ``psi = atan(k d_ro)``, rounded inwards: the one home.

    ``k = tan(psi) / d_ro``; ``+-inf`` within :data:`TURN_IN_PLACE_BAND` of ``+-pi/2``;
    every finite ``k`` moved one ulp towards ``toward`` (a bound rounded into the stable
    set). The searches over the command angle (the exact-surface and the unknown-load
    bounds) return their edges through it; :func:`curvature_of_command_angle_scalar` is
    the same on floats.

    Parameters
    ----------
    psi, toward, d : numpy.ndarray
        Angles (radians, in ``[-pi/2, pi/2]``), the curvature to round towards (1/m)
        and ``d_ro`` (metres, > 0); they broadcast. No validation.

    Returns
    -------
    numpy.ndarray
        The curvatures, 1/m.

    Examples
    --------
    >>> k = curvature_of_command_angle(np.array([0.0, 0.2, np.pi / 2]), 0.0, 0.66)
    >>> k[1] < np.tan(0.2) / 0.66, k[2]
    (np.True_, np.float64(inf))
    """
    k = np.tan(psi) / d
    k = np.where(psi >= np.pi / 2 - TURN_IN_PLACE_BAND, np.inf, k)
    k = np.where(psi <= -np.pi / 2 + TURN_IN_PLACE_BAND, -np.inf, k)
    inward = np.isfinite(k) & (k != toward)
    return np.where(inward, np.nextafter(k, toward), k)


def curvature_of_command_angle_scalar(psi: float, toward: float, d: float) -> float:
    """:func:`curvature_of_command_angle` of one angle, in Python floats."""
    if psi >= math.pi / 2 - TURN_IN_PLACE_BAND:
        return math.inf
    if psi <= -math.pi / 2 + TURN_IN_PLACE_BAND:
        return -math.inf
    k = math.tan(psi) / d
    return math.nextafter(k, toward) if k != toward else k
