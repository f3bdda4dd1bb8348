r"""Coulomb friction cone at a contact between the pusher and the object.

The contact frame has its normal along the object's +x axis (from the pusher
into the object, see ``docs/conventions.md``) and its tangent along +y. With
friction coefficient :math:`\mu = \tan\theta_\mu` a contact force
:math:`f = (f_n, f_t)` sticks iff

.. math:: |f_t| \le \mu f_n ,

a planar cone of half-angle :math:`\theta_\mu = \arctan\mu`. It is given
here both by its two unit edge forces (rays) and by its two inward facet
normals.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array

__all__ = ["friction_half_angle", "friction_cone_edges", "friction_cone_facets"]


def friction_half_angle(mu: ArrayLike) -> FloatArray:
    """Half-angle of the friction cone, ``theta_mu = arctan(mu)``.

    Parameters
    ----------
    mu : array_like
        Coulomb friction coefficient(s), finite and >= 0, any shape.

    Returns
    -------
    numpy.ndarray
        Half-angle in radians, same shape as ``mu``.

    Examples
    --------
    >>> from motioncone.cases import PAPER_MU
    >>> float(np.degrees(friction_half_angle(PAPER_MU)))
    12.0
    """
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    return np.arctan(mu_)


def friction_cone_edges(mu: ArrayLike) -> FloatArray:
    """Unit edge forces of the friction cone, in the contact frame.

    Parameters
    ----------
    mu : array_like, shape (...)
        Coulomb friction coefficient(s), finite and >= 0.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2)
        ``edges[..., 0, :] = (cos, +sin)`` (the edge towards +y, the paper's
        "L") and ``edges[..., 1, :] = (cos, -sin)`` (towards -y, "R"), as
        (normal, tangent) components. For ``mu == 0`` both edges coincide with
        the normal: the cone degenerates to a ray.

    Examples
    --------
    >>> friction_cone_edges(1.0).round(4)
    array([[ 0.7071,  0.7071],
           [ 0.7071, -0.7071]])
    """
    theta = friction_half_angle(mu)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, s], axis=-1), np.stack([c, -s], axis=-1)], axis=-2)


def friction_cone_facets(mu: ArrayLike) -> FloatArray:
    """Inward facet normals of the friction cone, in the contact frame.

    A force ``f`` lies in the cone iff ``facets @ f >= 0`` row by row.

    Parameters
    ----------
    mu : array_like, shape (...)
        Coulomb friction coefficient(s), finite and >= 0.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2)
        Rows ``(mu, -1)`` (``f_t <= mu f_n``) and ``(mu, 1)``
        (``f_t >= -mu f_n``). For ``mu == 0`` they are opposite: the equality
        ``f_t = 0`` is kept as two inequalities, never dropped. Together with
        these, ``f_n >= 0`` is implied when ``mu > 0``; for ``mu == 0`` add it.

    Examples
    --------
    >>> friction_cone_facets(0.5)
    array([[ 0.5, -1. ],
           [ 0.5,  1. ]])
    """
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    one = np.ones_like(mu_)
    return np.stack([np.stack([mu_, -one], axis=-1), np.stack([mu_, one], axis=-1)], axis=-2)
