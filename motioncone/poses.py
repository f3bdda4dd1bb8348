r"""Planar poses: composition, the pose of one frame seen from another, angle wrapping.

A pose is ``(x, y, theta)``: metres and radians, counter-clockwise positive, the last
axis of an array (every function broadcasts over the leading axes). ``compose(a, b)``
is the pose ``a * b`` of SE(2): ``b``, given in the frame of ``a``, expressed in the frame
``a`` is given in; ``relative_pose(a, c) = a^-1 * c`` is its inverse, ``c`` seen from
``a``. Frames and signs are those of ``docs/conventions.md``.

These are kernels (no validation): they take float arrays whose last axis has length 3.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import FloatArray

__all__ = ["QUARTER_TURN", "compose", "relative_pose", "wrap_angle"]

#: A quarter turn, radians (pi / 2): face ``k`` of a box is its frame turned by ``k`` of them.
QUARTER_TURN = 0.5 * np.pi


def wrap_angle(angle: Any) -> Any:
    """An angle wrapped into ``[-pi, pi)``, radians (a float stays a float).

    Parameters
    ----------
    angle : float or numpy.ndarray
        Radians.

    Returns
    -------
    float or numpy.ndarray
        ``angle + 2 pi n`` in ``[-pi, pi)``.

    Examples
    --------
    >>> round(wrap_angle(3 * np.pi / 2), 12), round(wrap_angle(-np.pi), 12)
    (-1.570796326796, -3.14159265359)
    """
    out = np.remainder(np.asarray(angle, dtype=float) + np.pi, 2.0 * np.pi) - np.pi
    return float(out) if np.ndim(out) == 0 and not isinstance(angle, np.ndarray) else out


def compose(a: FloatArray, b: FloatArray) -> FloatArray:
    """The pose ``a * b``: ``b`` (given in the frame of ``a``) in the frame ``a`` is given in.

    Parameters
    ----------
    a, b : numpy.ndarray, shape (..., 3)
        Poses ``(x, y, theta)``, broadcasting together.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The yaw is ``a``'s plus ``b``'s, not wrapped.

    Examples
    --------
    >>> compose(np.array([1.0, 0.0, np.pi / 2]), np.array([1.0, 0.0, 0.0])).round(12)
    array([1.        , 1.        , 1.57079633])
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    x = a[..., 0] + c * b[..., 0] - s * b[..., 1]
    y = a[..., 1] + s * b[..., 0] + c * b[..., 1]
    return np.stack(np.broadcast_arrays(x, y, a[..., 2] + b[..., 2]), axis=-1)


def relative_pose(a: FloatArray, c: FloatArray) -> FloatArray:
    """The pose ``a^-1 * c``: ``c`` seen from ``a``, its yaw wrapped into ``[-pi, pi)``.

    Parameters
    ----------
    a, c : numpy.ndarray, shape (..., 3)
        Poses in a common frame, broadcasting together.

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Examples
    --------
    >>> relative_pose(np.array([1.0, 1.0, np.pi / 2]), np.array([2.0, 2.0, np.pi])).round(6)
    array([ 1.      , -1.      ,  1.570796])
    """
    a = np.asarray(a, dtype=float)
    c = np.asarray(c, dtype=float)
    c_, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    dx, dy = c[..., 0] - a[..., 0], c[..., 1] - a[..., 1]
    yaw = wrap_angle(c[..., 2] - a[..., 2])
    return np.stack(np.broadcast_arrays(c_ * dx + s * dy, -s * dx + c_ * dy, yaw), axis=-1)
