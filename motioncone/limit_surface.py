r"""Ellipsoidal limit surface of an object sliding on the floor.

Under quasi-static sliding the pusher wrench ``w`` that balances floor friction
lies on the limit surface; the ellipsoidal model (Lee & Cutkosky 1991) is

.. math::

    w^\top H w = 1, \qquad
    H = \operatorname{diag}\!\left(\frac{1}{(\mu_g N)^2},
        \frac{1}{(\mu_g N)^2}, \frac{\gamma^2}{(\mu_g N)^2}\right),

and the object twist is normal to it, ``t ∝ H w`` (normality). ``gamma`` has
units 1/m: for a uniform pressure over a support patch ``S``,
``gamma = area(S) / ∫_S |r| dA`` with ``r`` measured from the centre of
friction, i.e. the reciprocal of the mean distance of the patch from it.
``mu_g`` and ``N`` scale ``H`` and never change a motion cone or a curvature
bound; only ``gamma`` does.

Closed forms of ``gamma`` are given for a uniform rectangle, disc and convex
polygon, and a weighted sum for sampled pressure distributions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array, broadcast_named

__all__ = [
    "EllipsoidalLimitSurface",
    "gamma_disc",
    "gamma_from_points",
    "gamma_polygon",
    "gamma_rectangle",
    "mean_radius_rectangle",
]


def _positive(name: str, value: ArrayLike) -> FloatArray:
    return as_float_array(name, value, lower=0.0, strict=True, meaning="metres")


def mean_radius_rectangle(depth: ArrayLike, width: ArrayLike) -> FloatArray:
    r"""Mean distance from the centre of a ``depth x width`` rectangle, ``1 / gamma``.

    With half-sides ``a = depth/2``, ``b = width/2`` and ``d = sqrt(a^2+b^2)``,

    .. math::

        \bar r = \frac{2abd + a^3 \ln\frac{b+d}{a} + b^3 \ln\frac{a+d}{b}}{6ab}
                = \frac{2abd + a^3\,\operatorname{asinh}(b/a)
                  + b^3\,\operatorname{asinh}(a/b)}{6ab} .

    Parameters
    ----------
    depth, width : array_like
        Side lengths in metres, > 0, broadcasting together.

    Returns
    -------
    numpy.ndarray
        Mean radius in metres, broadcast shape.

    Examples
    --------
    >>> bool(np.isclose(mean_radius_rectangle(1.0, 1.0), (np.sqrt(2) + np.arcsinh(1)) / 6))
    True
    """
    a = 0.5 * _positive("depth", depth)
    b = 0.5 * _positive("width", width)
    broadcast_named(depth=a, width=b)
    return _mean_radius_half_sides(a, b)


def _mean_radius_half_sides(a: FloatArray, b: FloatArray) -> FloatArray:
    """Mean radius from validated half-sides (the batched hot path: few temporaries)."""
    a2, b2 = a * a, b * b
    d = np.sqrt(a2 + b2)
    ab = a * b
    out = np.log((b + d) / a)
    out *= a2 * a
    t = np.log((a + d) / b)
    t *= b2 * b
    out += t
    out += 2.0 * ab * d
    out /= 6.0 * ab
    return out


def gamma_rectangle(depth: ArrayLike, width: ArrayLike) -> FloatArray:
    """``gamma`` of a uniform pressure over a ``depth x width`` rectangle.

    ``gamma = 1 / mean_radius_rectangle(depth, width)``.

    Parameters
    ----------
    depth, width : array_like
        Side lengths in metres, > 0, broadcasting together.

    Returns
    -------
    numpy.ndarray
        ``gamma`` in 1/m, broadcast shape.

    Examples
    --------
    A unit square: the mean distance from its centre is
    ``(sqrt(2) + asinh(1)) / 6``.

    >>> float(gamma_rectangle(1.0, 1.0) * (np.sqrt(2) + np.arcsinh(1)) / 6)
    1.0
    """
    return 1.0 / mean_radius_rectangle(depth, width)


def gamma_disc(radius: ArrayLike) -> FloatArray:
    """``gamma`` of a uniform pressure over a disc: ``3 / (2 R)``.

    Parameters
    ----------
    radius : array_like
        Disc radius in metres, > 0.

    Returns
    -------
    numpy.ndarray
        ``gamma`` in 1/m.

    Examples
    --------
    >>> float(gamma_disc(0.5))
    3.0
    """
    return 1.5 / _positive("radius", radius)


def _polygon_integral(vertices: FloatArray) -> tuple[float, float]:
    """Area and ``∫|r| dA`` of a simple polygon about the origin (signed sums)."""
    p = vertices
    q = np.roll(vertices, -1, axis=0)
    edge = q - p
    length = np.linalg.norm(edge, axis=1)
    keep = length > 0
    p, q, edge, length = p[keep], q[keep], edge[keep], length[keep]
    u = edge / length[:, None]
    h = p[:, 0] * u[:, 1] - p[:, 1] * u[:, 0]  # signed distance of the origin's foot
    tp = np.einsum("ij,ij->i", p, u)
    tq = np.einsum("ij,ij->i", q, u)
    ah = np.abs(h)

    def prim(t: FloatArray) -> FloatArray:
        r = np.hypot(t, ah)
        with np.errstate(divide="ignore", invalid="ignore"):
            term = np.where(ah > 0, ah**3 * np.arcsinh(t / np.where(ah > 0, ah, 1.0)), 0.0)
        return (t * r * ah + term) / 6.0

    integral = float(np.sum(np.sign(h) * (prim(tq) - prim(tp))))
    area = 0.5 * float(np.sum(p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]))
    return area, integral


def _polygon_centroid(vertices: FloatArray) -> FloatArray:
    p = vertices
    q = np.roll(vertices, -1, axis=0)
    cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    area = 0.5 * cross.sum()
    return ((p + q) * cross[:, None]).sum(axis=0) / (6.0 * area)


def gamma_polygon(vertices: ArrayLike) -> float:
    """``gamma`` of a uniform pressure over a convex polygon.

    The centre of friction is the polygon's centroid; ``∫|r| dA`` is summed
    exactly over the triangles (centroid, edge), each in closed form.

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Polygon vertices in order (either orientation), metres.

    Returns
    -------
    float
        ``gamma`` in 1/m.

    Raises
    ------
    ValueError
        If fewer than 3 vertices are given, the polygon has zero area, or it is
        not convex.

    Examples
    --------
    >>> sq = [(0, 0), (0.32, 0), (0.32, 0.48), (0, 0.48)]
    >>> bool(np.isclose(gamma_polygon(sq), gamma_rectangle(0.32, 0.48)))
    True
    """
    v = as_float_array("vertices", vertices, meaning="polygon vertices, metres")
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must have shape (n, 2) with n >= 3, got shape {v.shape}")
    q = np.roll(v, -1, axis=0)
    cross = v[:, 0] * q[:, 1] - q[:, 0] * v[:, 1]
    if abs(cross.sum()) <= 1e-15 * max(np.abs(v).max(), 1.0) ** 2:
        raise ValueError("vertices must enclose a non-zero area, got a degenerate polygon")
    if cross.sum() < 0:
        v = v[::-1]
    e1 = np.roll(v, -1, axis=0) - v
    e2 = np.roll(e1, -1, axis=0)
    turn = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    if (turn < -1e-12 * np.abs(e1).max() ** 2).any():
        raise ValueError("vertices must describe a convex polygon, got a non-convex one")
    centred = v - _polygon_centroid(v)
    area, integral = _polygon_integral(centred)
    return area / integral


def gamma_from_points(points: ArrayLike, weights: ArrayLike | None = None) -> FloatArray:
    """``gamma`` of a pressure distribution given by weighted sample points.

    ``gamma = sum(w) / sum(w |r - c|)`` with ``c`` the weighted centroid (the
    centre of friction). Use equal weights on a fine grid for a density, or the
    loads of legs or casters for point supports.

    Parameters
    ----------
    points : array_like, shape (..., n, 2)
        Sample points (metres).
    weights : array_like, shape (..., n), optional
        Non-negative weights (pressure times area, or loads); default equal.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``gamma`` in 1/m.

    Raises
    ------
    ValueError
        If weights are negative or all zero, or every point sits at the centre
        of friction (``gamma`` would be infinite).

    Examples
    --------
    Four equal legs at the corners of a 0.4 x 0.3 m base are all 0.25 m from
    the centre:

    >>> legs = [(0.2, 0.15), (-0.2, 0.15), (-0.2, -0.15), (0.2, -0.15)]
    >>> float(gamma_from_points(legs))
    4.0
    """
    p = as_float_array("points", points, meaning="sample points, metres")
    if p.ndim < 2 or p.shape[-1] != 2:
        raise ValueError(f"points must have shape (..., n, 2), got shape {p.shape}")
    if weights is None:
        w = np.ones(p.shape[:-1])
    else:
        w = as_float_array("weights", weights, lower=0.0, meaning="non-negative loads")
        broadcast_named(points=p[..., 0], weights=w)
        w = np.broadcast_to(w, p.shape[:-1])
    total = w.sum(axis=-1)
    if (total <= 0).any():
        raise ValueError("weights must not all be zero, got a total weight of 0.0")
    centre = np.einsum("...n,...nk->...k", w, p) / total[..., None]
    mean_r = np.einsum("...n,...n->...", w, np.linalg.norm(p - centre[..., None, :], axis=-1))
    if (mean_r <= 0).any():
        raise ValueError("points must not all sit at the centre of friction (gamma = inf)")
    return total / mean_r


@dataclass(frozen=True)
class EllipsoidalLimitSurface:
    """The ellipsoidal limit surface ``w^T H w = 1``.

    Parameters
    ----------
    gamma : array_like
        Reciprocal mean radius of the support pressure, 1/m, > 0. Any shape;
        it broadcasts with the other parameters of a computation.
    mu_g : float, optional
        Object-floor friction coefficient (scales ``H``; default 1).
    normal_force : float, optional
        Object weight ``N`` in newtons (scales ``H``; default 1).

    Examples
    --------
    >>> ls = EllipsoidalLimitSurface.from_rectangle(0.32, 0.48)
    >>> round(float(ls.gamma), 4)
    6.4559
    >>> w = np.array([1.0, 0.0, 0.05])
    >>> t = ls.twist_from_wrench(w)
    >>> bool(np.allclose(ls.wrench_from_twist(t) / ls.wrench_from_twist(t)[0], w))
    True
    """

    gamma: FloatArray
    mu_g: float = 1.0
    normal_force: float = 1.0

    def __post_init__(self) -> None:
        g = as_float_array("gamma", self.gamma, lower=0.0, strict=True, meaning="1/m")
        object.__setattr__(self, "gamma", g)
        mg = as_float_array("mu_g", self.mu_g, lower=0.0, strict=True)
        nf = as_float_array("normal_force", self.normal_force, lower=0.0, strict=True)
        object.__setattr__(self, "mu_g", mg)
        object.__setattr__(self, "normal_force", nf)

    @classmethod
    def from_rectangle(
        cls, depth: ArrayLike, width: ArrayLike, mu_g: float = 1.0, normal_force: float = 1.0
    ) -> EllipsoidalLimitSurface:
        """Uniform pressure on a ``depth x width`` footprint (:func:`gamma_rectangle`).

        Parameters
        ----------
        depth, width : array_like
            Footprint sides, metres.
        mu_g, normal_force : float, optional
            Floor friction and weight (scale only).

        Returns
        -------
        EllipsoidalLimitSurface
            The limit surface.
        """
        return cls(gamma_rectangle(depth, width), mu_g, normal_force)

    @property
    def force_scale(self) -> FloatArray:
        """``mu_g * N``: the largest friction force, newtons."""
        return np.asarray(self.mu_g * self.normal_force)

    @property
    def max_torque(self) -> FloatArray:
        """``mu_g N / gamma``: the largest friction torque, N m."""
        return self.force_scale / self.gamma

    @property
    def matrix(self) -> FloatArray:
        """``H``, shape ``(..., 3, 3)``."""
        fs2 = np.asarray(self.force_scale) ** 2
        g, fs2 = np.broadcast_arrays(self.gamma, fs2)
        h = np.zeros((*g.shape, 3, 3))
        h[..., 0, 0] = 1.0 / fs2
        h[..., 1, 1] = 1.0 / fs2
        h[..., 2, 2] = g**2 / fs2
        return h

    def twist_from_wrench(self, w_O: ArrayLike) -> FloatArray:
        """Twist direction ``H w`` for a pusher wrench (normality), unnormalised.

        Parameters
        ----------
        w_O : array_like, shape (..., 3)
            Wrench ``(f_x, f_y, tau)`` in O.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            ``H w``; its positive multiples are the object's possible twists.
        """
        w = _vec3("w_O", w_O)
        return np.einsum("...ij,...j->...i", self.matrix, w)

    def wrench_from_twist(self, t_O: ArrayLike) -> FloatArray:
        """The wrench on the limit surface whose normal is along ``t``.

        Parameters
        ----------
        t_O : array_like, shape (..., 3)
            Non-zero twist ``(v_x, v_y, omega)`` in O.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            ``w = H^{-1} t / sqrt(t^T H^{-1} t)``, so ``w^T H w = 1``.
        """
        t = _vec3("t_O", t_O)
        hinv = np.linalg.inv(self.matrix)
        w = np.einsum("...ij,...j->...i", hinv, t)
        norm2 = np.einsum("...i,...i->...", w, t)
        if (norm2 <= 0).any():
            raise ValueError("t_O must be a non-zero twist, got (0, 0, 0)")
        return w / np.sqrt(norm2)[..., None]


def _vec3(name: str, value: ArrayLike) -> FloatArray:
    arr = as_float_array(name, value)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got shape {arr.shape}")
    return arr
