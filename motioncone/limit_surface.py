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

Closed forms of ``gamma`` are given for a uniform rectangle, a disc and any simple
polygon (convex or not), and a weighted sum for sampled pressure distributions.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol, cast, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from ._checks import MAGNITUDE_RANGE, FloatArray, as_float_array, broadcast_named

__all__ = [
    "EllipsoidalLimitSurface",
    "LimitSurface",
    "gamma_disc",
    "gamma_from_points",
    "gamma_polygon",
    "gamma_rectangle",
    "mean_radius_rectangle",
]


@runtime_checkable
class LimitSurface(Protocol):
    """What a limit surface answers; the ellipsoid and the exact surface implement it.

    A new limit-surface model plugs in by providing these members (see
    ``docs/architecture.md``); no module asks a surface's type.
    :func:`motioncone.push.resolve_limit_surface` is the one place that turns a
    user's choice into such an object. The curvature bounds
    (:func:`~motioncone.compute_curvature_bounds`) take the ellipsoid's closed form
    where :attr:`matrix` is not ``None`` (with ``rho = 1 / gamma``), and otherwise the
    root search over the command angle, which evaluates :meth:`unit_wrench`.

    Attributes
    ----------
    gamma : array_like
        The ellipsoid's ``gamma`` (1/m), or the paper's ``gamma`` of the same
        pressure for a surface that is no ellipsoid.
    matrix : numpy.ndarray or None
        ``H`` of ``w^T H w = 1`` where the surface is an ellipsoid, else ``None``.
    footprint : tuple or None
        ``(depth, width)`` of the footprint the surface belongs to, or ``None``
        where it is not tied to one (an ellipsoid given by ``gamma``).
    extent_O : tuple or None
        ``(depth, width)`` in O that a push with this surface must have (twice
        the distance from the centre of friction to the pushed face, twice the
        farthest face end from O's centre line), or ``None`` where the surface
        is not tied to a footprint. A push is checked against it.
    centre : numpy.ndarray
        The centre of friction in the footprint frame: the origin of O.
    pressure : PressureDistribution or None
        The load distribution the surface comes from, where it is known. A
        surface with one is in metres: the bounds do not rescale it.
    mean_radius : array_like
        Mean distance of the support from the centre of friction, metres
        (``1 / gamma``): the length that turns contact-end torques into forces
        in the bounds' root search.
    rectangle_sides : tuple or None
        ``(depth, width)`` when the surface is the closed-form exact surface of
        a uniform pressure on that rectangle (arrays that broadcast with a push):
        the bounds then pass each configuration's half-sides to
        :meth:`unit_wrench` and take a scalar path for one configuration
        (:func:`~motioncone.exact_limit_surface.rectangle_wrench_scalar`).
        ``None`` for any other surface.
    """

    @property
    def gamma(self) -> Any:
        """``gamma`` in 1/m."""

    @property
    def matrix(self) -> FloatArray | None:
        """``H``, or ``None``."""

    @property
    def footprint(self) -> tuple[Any, Any] | None:
        """``(depth, width)`` or ``None``."""

    @property
    def extent_O(self) -> tuple[Any, Any] | None:
        """``(depth, width)`` in O a push with this surface must have, or ``None``."""

    @property
    def centre(self) -> FloatArray:
        """Centre of friction in the footprint frame."""

    @property
    def pressure(self) -> Any:
        """The :class:`~motioncone.PressureDistribution` the surface comes from, or ``None``."""

    @property
    def mean_radius(self) -> Any:
        """Mean distance of the support from the centre of friction, metres."""

    @property
    def rectangle_sides(self) -> tuple[Any, Any] | None:
        """``(depth, width)`` of the uniform rectangle of a closed-form surface, or ``None``."""

    def wrench_from_twist(self, t_O: ArrayLike) -> FloatArray:
        """The wrench on the surface whose normal is the twist ``t_O``."""

    def twist_from_wrench(self, w_O: ArrayLike) -> FloatArray:
        """The twist normal to the surface at the wrench direction ``w_O``."""

    def unit_wrench(self, t_O: FloatArray,
                    half_sides: tuple[Any, Any] | None = None) -> FloatArray:
        """:meth:`wrench_from_twist` with ``mu_g N = 1``, batched, without checks.

        ``t_O`` (..., 3) holds non-zero twists; ``half_sides`` are the rectangle's
        half-sides shaped to broadcast with ``t_O[..., 0]`` (only passed when
        :attr:`rectangle_sides` is not ``None``).
        """


def ellipsoid_matrix(gamma: Any, force_scale: Any = 1.0) -> FloatArray:
    """``H = diag(1, 1, gamma^2) / force_scale^2``: the batched kernel (no validation).

    The one home of the ellipsoid's matrix.

    Parameters
    ----------
    gamma : numpy.ndarray
        ``gamma``, 1/m.
    force_scale : numpy.ndarray, optional
        ``mu_g N`` (default 1).

    Returns
    -------
    numpy.ndarray, shape (..., 3, 3)
        ``H``.

    Examples
    --------
    >>> ellipsoid_matrix(2.0).diagonal().tolist()
    [1.0, 1.0, 4.0]
    """
    g, fs2 = np.broadcast_arrays(np.asarray(gamma, dtype=float), np.square(force_scale))
    h = np.zeros((*g.shape, 3, 3))
    h[..., 0, 0] = 1.0 / fs2
    h[..., 1, 1] = 1.0 / fs2
    h[..., 2, 2] = g * g / fs2
    return h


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
    return mean_radius_of_half_sides(a, b)


def mean_radius_of_half_sides(a: FloatArray, b: FloatArray) -> FloatArray:
    """Mean radius of a rectangle from its half-sides: the batched kernel (no validation).

    The one home of the formula of :func:`mean_radius_rectangle`, written with few
    temporaries for the batched hot path.

    Parameters
    ----------
    a, b : numpy.ndarray
        Half-depth and half-width, metres, > 0.

    Returns
    -------
    numpy.ndarray
        The mean distance from the centre, metres.

    Examples
    --------
    >>> round(float(mean_radius_of_half_sides(np.array(0.5), np.array(0.5))), 6)
    0.382598
    """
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
    r"""Signed area and ``∫|r| dA`` of a simple polygon about the origin.

    Edge ``p -> q`` (unit direction ``u``) contributes the signed integral over the
    triangle (origin, ``p``, ``q``): with ``h = p x u`` the signed distance of the
    edge's line from the origin and ``t`` the arc length along it from the origin's
    foot, the triangle's ``∫|r| dA`` is ``F(t_q) - F(t_p)``,

    .. math::

        F(t) = \frac{|h|\, t \sqrt{t^2 + h^2} + |h|^3 \operatorname{asinh}(t / |h|)}{6},

    signed by ``sign(h)``, the sign of the triangle's area. The signed triangles of
    all edges add up to the integral of ``|r|`` times the winding number of the
    boundary about ``r``, which is ``+1`` (counter-clockwise) or ``-1`` (clockwise)
    inside a simple polygon and 0 outside it: the sum is exact for every simple
    polygon, convex or not, wherever the origin lies. Both results carry the sign of
    the orientation.
    """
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
    """Centroid of a simple polygon of non-zero area (shoelace sums; either orientation)."""
    p = vertices
    q = np.roll(vertices, -1, axis=0)
    cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    area = 0.5 * cross.sum()
    return ((p + q) * cross[:, None]).sum(axis=0) / (6.0 * area)


POLYGON_RTOL = 1e-12  # repeated, collinear or touching: within this fraction of the size


def simple_polygon(vertices: ArrayLike) -> FloatArray:
    """Validate a simple polygon; return it counter-clockwise, without redundant vertices.

    Repeated consecutive vertices (a closing copy of the first among them) and
    vertices on the straight segment between their neighbours are dropped: they
    change neither the region nor any integral over it. Lengths are compared with
    ``POLYGON_RTOL`` times the polygon's size (the larger side of its bounding box).

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Vertices in order, either orientation, metres.

    Returns
    -------
    numpy.ndarray, shape (m, 2)
        The polygon, counter-clockwise, no two consecutive edges collinear.

    Raises
    ------
    ValueError
        Naming ``vertices``: a wrong shape or a non-finite value, a zero area, or
        a boundary that meets itself (crossing, touching or doubling back).
    """
    v = as_float_array("vertices", vertices, meaning="polygon vertices, metres")
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must have shape (n, 2) with n >= 3, got shape {v.shape}")
    size = float(np.ptp(v, axis=0).max())
    tol = POLYGON_RTOL * size
    v = v[np.linalg.norm(v - np.roll(v, 1, axis=0), axis=1) > tol]
    q = np.roll(v, -1, axis=0)
    area = 0.5 * float(np.sum(v[:, 0] * q[:, 1] - q[:, 0] * v[:, 1]))
    if abs(area) <= tol * size:
        raise ValueError(
            f"vertices must enclose a non-zero area, got a polygon of signed area {area:.3g} "
            "m^2 (vertices on one line, or a self-intersecting boundary whose loops cancel)"
        )
    if area < 0:
        v = v[::-1]
    e_in = v - np.roll(v, 1, axis=0)
    e_out = np.roll(v, -1, axis=0) - v
    turn = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    straight = np.abs(turn) <= POLYGON_RTOL * np.linalg.norm(e_in, axis=1) * np.linalg.norm(
        e_out, axis=1
    )
    back = straight & (np.einsum("ij,ij->i", e_in, e_out) < 0)
    if back.any():
        raise ValueError(
            "vertices must describe a simple polygon, got a boundary that doubles back on "
            f"itself at vertex {_xy(v[np.argmax(back)])}"
        )
    v = v[~straight]
    _check_edges_do_not_meet(v, tol)
    return v


def _check_edges_do_not_meet(v: FloatArray, tol: float) -> None:
    """Raise unless no two non-adjacent edges of the closed polygon ``v`` meet.

    Pairs whose bounding boxes (grown by ``tol``) overlap are tested with the signs of
    the four orientations, each 0 within ``tol`` of the line.
    """
    m = len(v)
    a, b = v, np.roll(v, -1, axis=0)  # edge i runs from a[i] to b[i]
    lo, hi = np.minimum(a, b) - tol, np.maximum(a, b) + tol
    ii, jj = [], []
    block = max(1, 2**18 // m)
    for start in range(0, m, block):
        i = np.arange(start, min(start + block, m))[:, None]
        j = np.arange(m)[None, :]
        near = (lo[i, 0] <= hi[j, 0]) & (lo[j, 0] <= hi[i, 0])
        near &= (lo[i, 1] <= hi[j, 1]) & (lo[j, 1] <= hi[i, 1])
        near &= (j >= i + 2) & ~((i == 0) & (j == m - 1))  # neither equal nor adjacent
        r, c = np.nonzero(near)
        ii.append(r + start)
        jj.append(c)
    i, j = np.concatenate(ii), np.concatenate(jj)
    if len(i) == 0:
        return
    length = np.linalg.norm(b - a, axis=1)

    def side(e: np.ndarray, r: FloatArray) -> FloatArray:
        """Side of edge ``e``'s line on which ``r`` lies: +-1, or 0 within ``tol`` of it."""
        d, s = b[e] - a[e], r - a[e]
        c = d[:, 0] * s[:, 1] - d[:, 1] * s[:, 0]
        return np.where(np.abs(c) <= tol * length[e], 0.0, np.sign(c))

    s1, s2, s3, s4 = side(j, a[i]), side(j, b[i]), side(i, a[j]), side(i, b[j])
    meet = (s1 * s2 <= 0) & (s3 * s4 <= 0)
    # four zeros: both on one line, where the boxes overlapping means the edges do
    if meet.any():
        k = int(np.argmax(meet))
        raise ValueError(
            "vertices must describe a simple polygon (a boundary that does not meet "
            f"itself), got edges {_xy(a[i[k]])} -> {_xy(b[i[k]])} and "
            f"{_xy(a[j[k]])} -> {_xy(b[j[k]])} that meet"
        )


def _xy(p: FloatArray) -> str:
    """A point as ``(x, y)`` with Python floats' shortest round-trip digits."""
    return f"({float(p[0])!r}, {float(p[1])!r})"


def gamma_polygon(vertices: ArrayLike) -> float:
    """``gamma`` of a uniform pressure over a simple polygon, convex or not.

    The centre of friction is the polygon's centroid; ``∫|r| dA`` about it is the
    sum over the edges of the signed integrals over the triangles (centroid, edge),
    each in closed form. The signed triangles cancel outside the polygon, so the sum
    is exact for any simple polygon (an L-shaped or notched footprint as well as a
    convex one), even where the centroid lies outside it.

    Parameters
    ----------
    vertices : array_like, shape (n, 2)
        Vertices of a simple polygon in order (either orientation, any starting
        vertex), metres. Repeated and collinear consecutive vertices are allowed
        (within ``1e-12`` of the polygon's size).

    Returns
    -------
    float
        ``gamma`` in 1/m.

    Raises
    ------
    ValueError
        If ``vertices`` is not of shape (n, 2) with n >= 3, the polygon has zero
        area, or its boundary crosses, touches or doubles back on itself (a
        self-intersecting polygon). The message names ``vertices``.

    Examples
    --------
    >>> sq = [(0, 0), (0.32, 0), (0.32, 0.48), (0, 0.48)]
    >>> bool(np.isclose(gamma_polygon(sq), gamma_rectangle(0.32, 0.48)))
    True

    An L-shaped footprint, from any vertex, in either orientation:

    >>> ell = np.array([(0, 0), (0.4, 0), (0.4, 0.2), (0.2, 0.2), (0.2, 0.4), (0, 0.4)])
    >>> round(gamma_polygon(ell), 4), round(gamma_polygon(np.roll(ell, 3, axis=0)[::-1]), 4)
    (6.9063, 6.9063)
    """
    v = simple_polygon(vertices)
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
        if w.ndim > p.ndim - 1:
            raise ValueError(
                f"weights must have shape (..., n) matching points of shape {p.shape}, got "
                f"shape {w.shape}"
            )
        broadcast_named(points=p[..., 0], weights=w)
        w = np.broadcast_to(w, p.shape[:-1])
    total = w.sum(axis=-1)
    if (total <= 0).any():
        raise ValueError("weights must not all be zero, got a total weight of 0.0")
    centre = np.einsum("...n,...nk->...k", w, p) / total[..., None]
    mean_r = np.einsum("...n,...n->...", w, np.linalg.norm(p - centre[..., None, :], axis=-1))
    with np.errstate(over="ignore", divide="ignore"):
        gamma = total / mean_r
    if not np.isfinite(gamma).all():  # (all but a subnormal weight) at the centre too
        raise ValueError("points must not all sit at the centre of friction (gamma = inf)")
    return gamma


def _representable(g: FloatArray, mg: FloatArray, nf: FloatArray) -> bool:
    """Whether ``mu_g N`` and ``gamma / (mu_g N)`` lie in the library's ``MAGNITUDE_RANGE``.

    As every scalar it takes: then ``H``'s entries lie within the range's square, and a
    wrench of a twist of ordinary size stays representable.
    """
    lo, hi = MAGNITUDE_RANGE
    if g.ndim == mg.ndim == nf.ndim == 0:  # on floats: the common case, quick
        fs = float(mg) * float(nf)
        return lo <= fs <= hi and lo <= float(g) / fs <= hi
    with np.errstate(all="ignore"):
        scale = np.asarray(mg * nf)
        ratio = np.asarray(g / scale)
    return bool(((lo <= scale) & (scale <= hi)).all() and ((lo <= ratio) & (ratio <= hi)).all())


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
    footprint : tuple, optional
        ``(depth, width)`` of the footprint the ellipsoid was built for
        (:meth:`from_rectangle` sets it; then the resolver checks it against the
        object's); ``None``: an ellipsoid given by ``gamma`` alone, not tied to a
        footprint.

    Raises
    ------
    ValueError
        For a ``gamma``, ``mu_g`` or ``normal_force`` that is not finite and > 0, or a
        force scale ``mu_g N`` or ``gamma / (mu_g N)`` outside 1e-100..1e100 (the range
        of every scalar the library takes: ``H`` would not be representable).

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
    footprint: Any = None

    def __post_init__(self) -> None:
        g = as_float_array("gamma", self.gamma, lower=0.0, strict=True, meaning="1/m")
        object.__setattr__(self, "gamma", g)
        mg = as_float_array("mu_g", self.mu_g, lower=0.0, strict=True)
        nf = as_float_array("normal_force", self.normal_force, lower=0.0, strict=True)
        if not _representable(g, mg, nf):
            raise ValueError(f"mu_g * normal_force (= {np.asarray(mg * nf).tolist()} N) and "
                             f"gamma / (mu_g * normal_force) (gamma = {g.tolist()} 1/m) must "
                             f"lie within {MAGNITUDE_RANGE[0]:g}..{MAGNITUDE_RANGE[1]:g}: give "
                             f"forces in newtons and lengths "
                             f"in metres of ordinary size")
        object.__setattr__(self, "mu_g", mg)
        object.__setattr__(self, "normal_force", nf)

    @property
    def pressure(self) -> None:
        """The load distribution it comes from: ``None`` (an ellipsoid is given by gamma)."""
        return None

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
        footprint = (as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres"),
                     as_float_array("width", width, lower=0.0, strict=True, meaning="metres"))
        return cls(gamma_rectangle(depth, width), mu_g, normal_force, footprint)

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
        """``H``, shape ``(..., 3, 3)`` (:func:`ellipsoid_matrix`)."""
        return ellipsoid_matrix(self.gamma, self.force_scale)

    @property
    def centre(self) -> FloatArray:
        """The origin of O is the centre of friction: ``(0, 0)``."""
        return np.zeros(2)

    @property
    def extent_O(self) -> tuple[Any, Any] | None:
        """``(depth, width)`` in O: the footprint it was built for, or ``None``."""
        return cast(tuple[Any, Any] | None, self.footprint)

    @property
    def mean_radius(self) -> FloatArray:
        """``1 / gamma``, metres."""
        return 1.0 / self.gamma

    @property
    def rectangle_sides(self) -> None:
        """``None``: an ellipsoid is no closed-form exact surface."""
        return None

    def unit_wrench(self, t_O: FloatArray,
                    half_sides: tuple[Any, Any] | None = None) -> FloatArray:
        """The wrench of twists ``t_O`` (..., 3) on the ellipsoid with ``mu_g N = 1``.

        ``w = H_1^{-1} t / sqrt(t^T H_1^{-1} t)`` with ``H_1 = diag(1, 1, gamma^2)``;
        ``half_sides`` is not used (an ellipsoid has no rectangle).
        """
        g2 = np.asarray(self.gamma, dtype=float) ** 2
        w = np.stack(np.broadcast_arrays(t_O[..., 0], t_O[..., 1], t_O[..., 2] / g2), axis=-1)
        norm2 = np.einsum("...i,...i->...", w, t_O)
        return w / np.sqrt(norm2)[..., None]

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
