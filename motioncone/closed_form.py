r"""The paper's closed-form curvature bounds and the exact condition for them.

With friction angle :math:`\theta_\mu = \arctan\mu` and the object centre at
``(d_ro, y_o)`` in R, the paper gives

.. math::

    k' = \frac{\sin\theta_\mu}{y_o\sin\theta_\mu + d_{ro}\cos\theta_\mu},
    \qquad
    k'' = \frac{\sin\theta_\mu}{y_o\sin\theta_\mu - d_{ro}\cos\theta_\mu}.

They come from the two friction-edge facets of the wrench cone alone; they are
the true bounds (under the ellipsoidal limit surface) iff the other two facets,
the contact ends, are inactive and the robot need not reverse. Working that out
(see ``docs/theory.md``) gives the condition

.. math::

    y_1 \le -\ell^*, \qquad y_2 \ge \ell^*, \qquad \mu |y_o| < d_{ro},
    \qquad \ell^* = \mu\left(\frac{\text{depth}}{2}
        + \frac{1}{\gamma^2 d_{ro}}\right):

the contact must reach ``l*`` to both sides of the centre line. ``l*`` does not
depend on ``y_o``. A point contact at ``y_c`` admits exactly one curvature if
``|y_c| <= l*`` and none otherwise (:func:`point_contact_curvature`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_d_ro, as_float_array, as_y_o, broadcast_named, check_contact

__all__ = [
    "closed_form_half_span",
    "closed_form_is_valid",
    "paper_curvature_bounds",
    "point_contact_curvature",
]


def reach(mu: Any, d_ro: Any, half_depth: Any, mean_radius: Any) -> FloatArray:
    """``l* = mu (a + rho^2 / d_ro)``: the batched kernel (no validation).

    The one home of the closed form's reach (:func:`closed_form_half_span` validates
    and calls it; :func:`~motioncone.motion_cone.face_motion_cone_cut` returns it).

    Parameters
    ----------
    mu, d_ro : numpy.ndarray
        Friction coefficient and x of the object centre in R.
    half_depth : numpy.ndarray
        ``a = depth / 2``.
    mean_radius : numpy.ndarray
        ``rho = 1 / gamma``.

    Returns
    -------
    numpy.ndarray
        ``l*`` in metres.

    Examples
    --------
    >>> round(float(reach(0.2, 0.66, 0.16, 1 / 6.9)), 5)
    0.03836
    """
    return mu * (half_depth + mean_radius * mean_radius / d_ro)


def _common(mu: ArrayLike, d_ro: ArrayLike) -> tuple[FloatArray, FloatArray]:
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    d = as_d_ro(d_ro)
    return mu_, d


def paper_curvature_bounds(
    mu: ArrayLike, d_ro: ArrayLike, y_o: ArrayLike = 0.0
) -> tuple[FloatArray, FloatArray]:
    """The paper's ``(k'', k')``, as printed (divided through by ``cos theta_mu``).

    Parameters
    ----------
    mu : array_like
        Pusher-object friction coefficient ``tan(theta_mu)``.
    d_ro, y_o : array_like
        Object centre in R, metres.

    Returns
    -------
    k_min, k_max : numpy.ndarray
        ``k''`` and ``k'`` in 1/m, broadcast shape. Meaningful only where
        ``mu |y_o| < d_ro``: beyond, the printed formulas give ``k'' > k'``
        and the true interval is unbounded on one side (see
        :func:`motioncone.compute_curvature_bounds`).

    Examples
    --------
    >>> from motioncone.cases import PAPER_MU
    >>> k_min, k_max = paper_curvature_bounds(PAPER_MU, 0.66)
    >>> round(float(k_min), 5), round(float(k_max), 5)
    (-0.32206, 0.32206)
    """
    mu_, d = _common(mu, d_ro)
    y = as_y_o(y_o)
    broadcast_named(mu=mu_, d_ro=d, y_o=y)
    # sin / (y sin -+ d cos) divided through by cos: mu / (mu y -+ d). One rounded
    # product mu y decides the sign of both denominators, so the pole falls exactly
    # where mu |y_o| == d_ro in floating point (no trigonometric rounding).
    mu_y = mu_ * y
    with np.errstate(divide="ignore", invalid="ignore"):
        return mu_ / (mu_y - d), mu_ / (mu_y + d)


def closed_form_half_span(
    mu: ArrayLike, d_ro: ArrayLike, depth: ArrayLike, gamma: ArrayLike
) -> FloatArray:
    """``l* = mu (depth/2 + 1/(gamma^2 d_ro))``: how far the contact must reach.

    Parameters
    ----------
    mu : array_like
        Pusher-object friction coefficient.
    d_ro : array_like
        x of the object centre in R, metres.
    depth : array_like
        Object extent along the push, metres.
    gamma : array_like
        Limit-surface ``gamma``, 1/m.

    Returns
    -------
    numpy.ndarray
        ``l*`` in metres.

    Examples
    --------
    >>> round(float(closed_form_half_span(0.2, 0.66, 0.32, 6.9)), 5)
    0.03836
    """
    mu_, d = _common(mu, d_ro)
    a = 0.5 * as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
    g = as_float_array("gamma", gamma, lower=0.0, strict=True, meaning="1/m")
    broadcast_named(mu=mu_, d_ro=d, depth=a, gamma=g)
    return reach(mu_, d, a, 1.0 / g)


def closed_form_is_valid(
    mu: ArrayLike,
    d_ro: ArrayLike,
    y_o: ArrayLike,
    depth: ArrayLike,
    contact: ArrayLike,
    gamma: ArrayLike,
) -> np.ndarray:
    """Whether the paper's ``k', k''`` are the exact bounds for a configuration.

    Parameters
    ----------
    mu, d_ro, y_o, depth : array_like
        As in :func:`motioncone.compute_curvature_bounds`.
    contact : array_like, shape (..., 2)
        Contact segment ``(y_1, y_2)``.
    gamma : array_like
        Limit-surface ``gamma``, 1/m.

    Returns
    -------
    numpy.ndarray of bool
        ``y_1 <= -l* and y_2 >= l* and mu |y_o| < d_ro``.

    Examples
    --------
    >>> bool(closed_form_is_valid(0.2, 0.66, 0.0, 0.32, (-0.24, 0.24), 6.9))
    True
    >>> bool(closed_form_is_valid(0.2, 0.66, 0.0, 0.32, (-0.02, 0.24), 6.9))
    False
    """
    ell = closed_form_half_span(mu, d_ro, depth, gamma)
    y1, y2 = check_contact(contact, None)
    mu_, d = _common(mu, d_ro)
    y = as_y_o(y_o)
    broadcast_named(half_span=ell, contact=y1, y_o=y)
    return (y1 <= -ell) & (y2 >= ell) & (mu_ * np.abs(y) < d)


def point_contact_curvature(
    mu: ArrayLike,
    d_ro: ArrayLike,
    y_o: ArrayLike,
    depth: ArrayLike,
    y_c: ArrayLike,
    gamma: ArrayLike,
) -> FloatArray:
    r"""The single curvature a point contact at ``y_c`` admits, or NaN for none.

    A point contact's wrenches all have their line of action through the
    contact point; under the ellipsoidal limit surface that fixes

    .. math:: k = \frac{-y_c}{1/\gamma^2 + d_{ro}\,\text{depth}/2 - y_c y_o},

    admissible iff ``|y_c| <= l*`` (:func:`closed_form_half_span`) and the
    robot does not reverse (denominator >= 0; where it is 0 the one motion is
    a turn in place, ``k = +-inf``). At the face centre ``k = 0``: straight
    pushing only.

    Parameters
    ----------
    mu, d_ro, y_o, depth : array_like
        As in :func:`motioncone.compute_curvature_bounds`.
    y_c : array_like
        Contact point's y on the pushed face, metres.
    gamma : array_like
        Limit-surface ``gamma``, 1/m.

    Returns
    -------
    numpy.ndarray
        Curvature in 1/m, NaN where no motion sticks.

    Examples
    --------
    >>> float(point_contact_curvature(0.2, 0.66, 0.0, 0.32, 0.0, 6.9))
    0.0
    >>> bool(np.isnan(point_contact_curvature(0.2, 0.66, 0.0, 0.32, 0.1, 6.9)))
    True
    """
    ell = closed_form_half_span(mu, d_ro, depth, gamma)
    mu_, d = _common(mu, d_ro)
    y = as_y_o(y_o)
    yc = as_float_array("y_c", y_c, meaning="contact point on the face, metres")
    a = 0.5 * np.asarray(depth, dtype=float)
    g = np.asarray(gamma, dtype=float)
    broadcast_named(half_span=ell, y_o=y, y_c=yc)
    den = 1.0 / g**2 + d * a - yc * y
    with np.errstate(divide="ignore", invalid="ignore"):
        k = -yc / den
    ok = (np.abs(yc) <= ell) & (den >= 0)
    return np.where(ok, k, np.nan)
