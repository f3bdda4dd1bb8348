r"""Contacts between the pusher and the object, and the contact Jacobian.

A contact is a point ``p`` on the object's boundary with an inward unit normal
``n`` (from the pusher into the object), both in the object frame O. The
contact Jacobian maps a contact-frame force ``(f_n, f_t)`` (normal and tangent
``t = rot90(n)`` components) to the wrench it applies on the object about the
origin of O,

.. math::

    w = \begin{pmatrix} f_x \\ f_y \\ \tau \end{pmatrix}
      = \begin{pmatrix} 1 & 0 \\ 0 & 1 \\ -p_y & p_x \end{pmatrix}
        \begin{pmatrix} n & t \end{pmatrix}
        \begin{pmatrix} f_n \\ f_t \end{pmatrix},
    \qquad \tau = p_x f_y - p_y f_x .

The bumper of a differential-drive robot touches the flat pushed face
``x = -depth/2`` along a segment ``y in [y_1, y_2]`` (line contact) or at one
point (``y_1 == y_2``, point contact). The line contact is equivalent to its
two end points (Lynch 1999): the wrenches of forces spread over the segment are
exactly the conic combinations of the end points' wrenches.

Note on the paper: its Jacobian writes the torque row as
``d_i cos + (W_o/2) sin``; with the torque convention above a force
``(cos, sin)`` at ``(-W_o/2, d_i)`` has torque ``-(W_o/2) sin - d_i cos``, the
opposite sign. Everything here is derived with the convention above.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array, broadcast_named, check_contact
from .friction_cone import friction_cone_edges

__all__ = [
    "contact_jacobian",
    "edge_wrenches",
    "face_contact_points",
    "force_wrench",
    "wrench_from_force",
]


def force_wrench(point_O: FloatArray, force_O: FloatArray) -> FloatArray:
    """Wrench ``(f_x, f_y, x f_y - y f_x)`` of forces at points: the batched kernel.

    The one home of the contact Jacobian's torque row. Read the other way, the row
    ``(d_x, d_y, p_x d_y - p_y d_x)`` of a direction ``d`` at ``p`` maps a twist
    to the velocity component ``d . v(p)`` of the body point ``p``. No validation:
    arrays of validated floats, shape ``(..., 2)`` each, broadcasting together.

    Parameters
    ----------
    point_O : numpy.ndarray, shape (..., 2)
        Points of application in O, metres.
    force_O : numpy.ndarray, shape (..., 2)
        Forces (or directions) in O.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The wrenches about the origin of O.

    Examples
    --------
    >>> force_wrench(np.array([-0.16, 0.1]), np.array([1.0, 0.0]))
    array([ 1. ,  0. , -0.1])
    """
    p = np.asarray(point_O)
    f = np.asarray(force_O)
    fx, fy = f[..., 0], f[..., 1]
    tau = p[..., 0] * fy - p[..., 1] * fx
    return np.stack(np.broadcast_arrays(fx, fy, tau), axis=-1)


def _unit_normal(normal_O: ArrayLike) -> FloatArray:
    n = as_float_array("normal_O", normal_O, meaning="inward contact normal in O")
    if n.ndim == 0 or n.shape[-1] != 2:
        raise ValueError(f"normal_O must have shape (..., 2), got shape {n.shape}")
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    if (norm == 0).any():
        raise ValueError("normal_O must be a non-zero vector, got (0.0, 0.0)")
    return n / norm


def _points(name: str, point_O: ArrayLike) -> FloatArray:
    p = as_float_array(name, point_O, meaning="contact point (x, y) in O, metres")
    if p.ndim == 0 or p.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got shape {p.shape}")
    return p


def contact_jacobian(point_O: ArrayLike, normal_O: ArrayLike = (1.0, 0.0)) -> FloatArray:
    """Jacobian from a contact-frame force to the object-frame wrench.

    Parameters
    ----------
    point_O : array_like, shape (..., 2)
        Contact point ``(x, y)`` in the object frame, metres.
    normal_O : array_like, shape (..., 2), optional
        Inward contact normal in O (normalised here). Default ``(1, 0)``, the
        pushed face ``x = -depth/2``.

    Returns
    -------
    numpy.ndarray, shape (..., 3, 2)
        ``J`` with ``w_O = J @ (f_n, f_t)``.

    Examples
    --------
    >>> contact_jacobian((-0.16, 0.1))
    array([[ 1.  ,  0.  ],
           [ 0.  ,  1.  ],
           [-0.1 , -0.16]])
    """
    p = _points("point_O", point_O)
    n = _unit_normal(normal_O)
    shape = broadcast_named(point_O=p[..., 0], normal_O=n[..., 0])
    p = np.broadcast_to(p, (*shape, 2))
    n = np.broadcast_to(n, (*shape, 2))
    t = np.stack([-n[..., 1], n[..., 0]], axis=-1)
    return np.stack([force_wrench(p, n), force_wrench(p, t)], axis=-1)


def wrench_from_force(f_O: ArrayLike, point_O: ArrayLike) -> FloatArray:
    """Wrench ``(f_x, f_y, tau)`` of an object-frame force applied at a point.

    Parameters
    ----------
    f_O : array_like, shape (..., 2)
        Force ``(f_x, f_y)`` in O applied by the pusher on the object, newtons.
    point_O : array_like, shape (..., 2)
        Point of application in O, metres.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``(f_x, f_y, x f_y - y f_x)``.

    Examples
    --------
    >>> wrench_from_force((1.0, 0.0), (-0.16, 0.1))
    array([ 1. ,  0. , -0.1])
    """
    f = _points("f_O", f_O)
    p = _points("point_O", point_O)
    broadcast_named(f_O=f[..., 0], point_O=p[..., 0])
    return force_wrench(p, f)


def face_contact_points(depth: ArrayLike, contact: ArrayLike) -> FloatArray:
    """End points of a contact segment on the pushed face ``x = -depth/2``.

    Parameters
    ----------
    depth : array_like, shape (...)
        Object extent along the push, metres, > 0.
    contact : array_like, shape (..., 2)
        ``(y_1, y_2)`` with ``y_1 <= y_2``.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2)
        ``[[x_c, y_1], [x_c, y_2]]`` with ``x_c = -depth/2``.

    Examples
    --------
    >>> face_contact_points(0.32, (-0.24, 0.24))
    array([[-0.16, -0.24],
           [-0.16,  0.24]])
    """
    d = as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
    y1, y2 = check_contact(contact, None)
    shape = broadcast_named(depth=d, contact=y1)
    x = np.broadcast_to(-0.5 * d, shape)
    y1, y2 = np.broadcast_to(y1, shape), np.broadcast_to(y2, shape)
    return np.stack([np.stack([x, y1], axis=-1), np.stack([x, y2], axis=-1)], axis=-2)


def edge_wrenches(
    mu: ArrayLike, point_O: ArrayLike, normal_O: ArrayLike = (1.0, 0.0)
) -> FloatArray:
    """Wrenches of the two unit edge forces of a contact's friction cone.

    Parameters
    ----------
    mu : array_like, shape (...)
        Friction coefficient at the contact, finite and >= 0.
    point_O : array_like, shape (..., 2)
        Contact point in O.
    normal_O : array_like, shape (..., 2), optional
        Inward normal in O, default ``(1, 0)``.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 3)
        Row 0: the edge towards +t (``+y`` on the pushed face), row 1: towards
        ``-t``.

    Examples
    --------
    >>> edge_wrenches(0.0, (-0.16, 0.1))
    array([[ 1. ,  0. , -0.1],
           [ 1. ,  0. , -0.1]])
    """
    edges = friction_cone_edges(mu)  # (..., 2, 2)
    jac = contact_jacobian(point_O, normal_O)  # (..., 3, 2)
    shape = broadcast_named(mu=edges[..., 0, 0], point_O=jac[..., 0, 0])
    edges = np.broadcast_to(edges, (*shape, 2, 2))
    jac = np.broadcast_to(jac, (*shape, 3, 2))
    return np.einsum("...ij,...kj->...ki", jac, edges)
