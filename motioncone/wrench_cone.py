r"""Contact wrench cone: the generalized friction cone of all sticking contacts.

The wrenches that a set of sticking contacts can apply on the object form the
conic hull of the edge wrenches of their friction cones (the paper's Eq. GFC).
For the bumper's contact segment ``[y_1, y_2]`` on the pushed face
``x = -a`` (``a = depth/2``) there are four edge wrenches, and the cone has a
closed-form H-description, valid for every segment including a point contact
and for zero friction:

.. math::

    \mu f_x - f_y \ge 0, \quad \mu f_x + f_y \ge 0
    \quad \text{(friction-cone edges)},

    -(\tau + a f_y + y_1 f_x) \ge 0, \quad \tau + a f_y + y_2 f_x \ge 0
    \quad \text{(contact ends)}.

``tau + a f_y + y f_x`` is the moment of the wrench about the face point
``(-a, y)``: the two contact-end facets say that the line of action crosses
the face inside ``[y_1, y_2]``. For a point contact they become one equality;
for ``mu == 0`` the friction facets become ``f_y == 0``; both are kept as two
opposite inequalities, never dropped.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array, broadcast_named, check_contact
from .contact import edge_wrenches, face_contact_points
from .polyhedral_cone import DEFAULT_TOL, PolyhedralCone, cone_from_rays

__all__ = [
    "FACE_FACET_NAMES",
    "face_wrench_cone_facets",
    "face_wrench_cone_rays",
    "face_facets",
    "wrench_cone_from_contacts",
]

#: Names of the rows of :func:`face_wrench_cone_facets`, in order.
FACE_FACET_NAMES = ("friction_left", "friction_right", "contact_end_1", "contact_end_2")


def face_facets(
    mu: FloatArray, half_depth: FloatArray, y_1: FloatArray, y_2: FloatArray
) -> FloatArray:
    """The four inward facet normals of a face contact's wrench cone: the batched kernel.

    The one home of these facets (:func:`face_wrench_cone_facets` validates and calls
    it). No validation: validated float arrays that broadcast together.

    Parameters
    ----------
    mu : numpy.ndarray
        Friction coefficient.
    half_depth : numpy.ndarray
        ``a = depth/2``: the face is ``x = -a``.
    y_1, y_2 : numpy.ndarray
        Contact segment ends.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 3)
        Rows ``(mu, -1, 0)``, ``(mu, 1, 0)``, ``-(y_1, a, 1)``, ``(y_2, a, 1)``, in
        the order of :data:`FACE_FACET_NAMES`.

    Examples
    --------
    >>> face_facets(np.array(0.5), np.array(0.16), np.array(-0.24), np.array(0.24))[2]
    array([ 0.24, -0.16, -1.  ])
    """
    mu_, a, y1, y2 = np.broadcast_arrays(mu, half_depth, y_1, y_2)
    out = np.empty((*mu_.shape, 4, 3))
    out[..., 0, 0] = mu_
    out[..., 0, 1] = -1.0
    out[..., 1, 0] = mu_
    out[..., 1, 1] = 1.0
    out[..., :2, 2] = 0.0
    out[..., 2, 0] = -y1
    out[..., 2, 1] = -a
    out[..., 2, 2] = -1.0
    out[..., 3, 0] = y2
    out[..., 3, 1] = a
    out[..., 3, 2] = 1.0
    return out


def _face_args(
    mu: ArrayLike, depth: ArrayLike, contact: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    a = 0.5 * as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
    y1, y2 = check_contact(contact, None)
    shape = broadcast_named(mu=mu_, depth=a, contact=y1)
    return tuple(np.broadcast_to(x, shape) for x in (mu_, a, y1, y2))  # type: ignore[return-value]


def face_wrench_cone_facets(mu: ArrayLike, depth: ArrayLike, contact: ArrayLike) -> FloatArray:
    """Inward facet normals of the wrench cone of a contact segment.

    Parameters
    ----------
    mu : array_like, shape (...)
        Pusher-object friction coefficient, finite and >= 0.
    depth : array_like, shape (...)
        Object extent along the push (the face is ``x = -depth/2``), > 0.
    contact : array_like, shape (..., 2)
        Contact segment ``(y_1, y_2)`` in O.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 3)
        Rows in the order of :data:`FACE_FACET_NAMES`: ``(mu, -1, 0)``,
        ``(mu, 1, 0)``, ``-(y_1, a, 1)``, ``(y_2, a, 1)``. A wrench ``w`` can
        be applied by the sticking contact iff ``facets @ w >= 0`` (and
        ``f_x >= 0``, implied unless ``mu == 0`` and ``y_1 == y_2``).

    Examples
    --------
    >>> face_wrench_cone_facets(0.5, 0.32, (-0.24, 0.24))
    array([[ 0.5 , -1.  ,  0.  ],
           [ 0.5 ,  1.  ,  0.  ],
           [ 0.24, -0.16, -1.  ],
           [ 0.24,  0.16,  1.  ]])
    """
    return face_facets(*_face_args(mu, depth, contact))


def face_wrench_cone_rays(mu: ArrayLike, depth: ArrayLike, contact: ArrayLike) -> FloatArray:
    """Edge wrenches (generators) of the wrench cone of a contact segment.

    Built from first principles: friction-cone edges at both contact ends,
    mapped by the contact Jacobian.

    Parameters
    ----------
    mu : array_like, shape (...)
        Pusher-object friction coefficient, finite and >= 0.
    depth : array_like, shape (...)
        Object extent along the push, > 0.
    contact : array_like, shape (..., 2)
        Contact segment ``(y_1, y_2)`` in O.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 3)
        Rows: end 1 left edge, end 1 right edge, end 2 left, end 2 right
        (the paper's ``w_1^L, w_1^R, w_2^L, w_2^R``), unit force magnitude.

    Examples
    --------
    >>> face_wrench_cone_rays(0.0, 0.32, (-0.1, 0.1))[..., 2]
    array([ 0.1,  0.1, -0.1, -0.1])
    """
    mu_, a, y1, y2 = _face_args(mu, depth, contact)
    pts = face_contact_points(2.0 * a, np.stack([y1, y2], axis=-1))  # (..., 2, 2)
    w = edge_wrenches(mu_[..., None], pts)  # (..., 2 ends, 2 edges, 3)
    return w.reshape(*w.shape[:-3], 4, 3)


def wrench_cone_from_contacts(
    mu: ArrayLike,
    points_O: ArrayLike,
    normals_O: ArrayLike = (1.0, 0.0),
    *,
    tol: float = DEFAULT_TOL,
) -> PolyhedralCone:
    """Wrench cone of an arbitrary set of sticking point contacts.

    Parameters
    ----------
    mu : float or array_like, shape (n,)
        Friction coefficient of each contact, finite and >= 0.
    points_O : array_like, shape (n, 2)
        Contact points in O.
    normals_O : array_like, shape (n, 2) or (2,), optional
        Inward normals in O, default ``(1, 0)`` for all.
    tol : float, optional
        Geometric tolerance of the hull (:data:`~motioncone.polyhedral_cone.DEFAULT_TOL`).

    Returns
    -------
    PolyhedralCone
        The conic hull of all edge wrenches, in both descriptions.

    Examples
    --------
    A point contact gives a planar fan (one equality kept):

    >>> c = wrench_cone_from_contacts(0.3, [(-0.16, 0.05)])
    >>> c.dim
    2
    """
    pts = as_float_array("points_O", points_O, meaning="contact points in O")
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) == 0:
        raise ValueError(f"points_O must have shape (n, 2) with n >= 1, got shape {pts.shape}")
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    if mu_.ndim == 0:
        mu_ = np.full(len(pts), float(mu_))
    w = edge_wrenches(mu_, pts, normals_O)
    return cone_from_rays(w.reshape(-1, 3), tol=tol)
