"""Pressure distributions of an object on the floor, and the centre of friction.

A :class:`PressureDistribution` is described in the *footprint frame*: origin at
the geometric centre of the object's ``depth x width`` footprint, x along the
push, y across it (axes parallel to O). Its centre of friction (the pressure
centroid) is where the object frame O sits (``docs/conventions.md``);
:meth:`motioncone.PushConfiguration.from_pressure` converts a geometric description of a
push (where the box centre is, which part of the face touches) into the
parameters of :func:`motioncone.compute_curvature_bounds` in O, so that the user
does not have to.

Every distribution is carried as weighted sample points (a quadrature rule):

* uniform rectangle: additionally flagged, so the exact limit surface uses its
  closed form (no quadrature error); the samples are a midpoint grid;
* uniform disc: polar midpoint rule with exact cell areas;
* uniform simple polygon (convex or not): centroid rule on a uniform
  subdivision of each triangle of an ear-clipping triangulation (exact areas);
* point supports (legs, casters): the points and their loads, exactly;
* a density function on the rectangular footprint: midpoint rule;
* any weighted sample points.

The midpoint-type rules integrate smooth integrands with error ``O(h^2)`` for a
cell size ``h``; the limit-surface integrand ``p(r) v(r)/|v(r)|`` is singular at
the instantaneous centre of rotation, which adds ``O(h^2 log(1/h))`` where the
centre lies on the support (measured in ``tests/test_exact_limit_surface.py``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import MAGNITUDE_RANGE, FloatArray, as_float_array
from .limit_surface import POLYGON_RTOL, mean_radius_rectangle, simple_polygon

__all__ = ["PressureDistribution"]


def _grid(n: int, lo: float, hi: float) -> FloatArray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


FOOTPRINT_RTOL = 1e-12
"""Relative slack of the footprint check: a point may lie ``1e-12 * depth/2`` past a side."""


#: The largest ``resolution`` of a constructor: a rule of ``resolution^2`` samples (or
#: about ``2 resolution^2`` for a disc) beyond it does not fit in memory usefully, and
#: the quadrature error (O(h^2)) is already far below any physical uncertainty.
MAX_RESOLUTION = 2048


def _resolution(n: int) -> int:
    if (not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1
            or n > MAX_RESOLUTION):
        raise ValueError(
            f"resolution must be a positive integer <= {MAX_RESOLUTION}, got {n!r}"
        )
    return int(n)


def _side(name: str, value: Any) -> float:
    """A footprint side: one positive finite number of metres."""
    arr = as_float_array(name, value, lower=0.0, strict=True, meaning="metres")
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a single number of metres, got shape {arr.shape}")
    return float(arr)


@dataclass(frozen=True)
class PressureDistribution:
    """Support pressure of an object, as weighted points in the footprint frame.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, 2)
        Sample points (metres) in the footprint frame, inside the footprint:
        ``|x| <= depth/2`` and ``|y| <= width/2`` (with a relative slack of
        :data:`FOOTPRINT_RTOL`).
    weights : numpy.ndarray, shape (n,)
        Non-negative weights, not all zero; stored normalised to sum to 1
        (fractions of the weight ``N``).
    depth, width : float
        The footprint's bounding rectangle, centred at the origin (the pushed
        face is ``x = -depth/2``).
    uniform_rectangle : bool
        True if this is a uniform pressure over the whole ``depth x width``
        rectangle (the exact limit surface then uses its closed form).

    Raises
    ------
    ValueError
        If ``points`` is not of shape (n, 2) with n >= 1 or a point lies outside
        the footprint, ``weights`` has the wrong shape, a negative value or a
        zero total, or ``depth`` or ``width`` is not a positive scalar. The
        message names the parameter and the value.

    Examples
    --------
    >>> legs = PressureDistribution.point_supports(
    ...     [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3],
    ...     depth=0.32, width=0.48)
    >>> legs.centre.round(3).tolist()
    [0.05, 0.0]
    """

    points: FloatArray
    weights: FloatArray
    depth: float
    width: float
    uniform_rectangle: bool = False

    def __post_init__(self) -> None:
        p = as_float_array("points", self.points, meaning="sample points, metres")
        if p.ndim != 2 or p.shape[1] != 2 or len(p) == 0:
            raise ValueError(f"points must have shape (n, 2) with n >= 1, got shape {p.shape}")
        w = as_float_array("weights", self.weights, lower=0.0, meaning="non-negative loads")
        if w.shape != (len(p),):
            raise ValueError(f"weights must have shape ({len(p)},), got shape {w.shape}")
        total = w.sum()
        if total <= 0:
            raise ValueError("weights must not all be zero, got a total weight of 0.0")
        half = np.empty(2)
        for k, name in enumerate(("depth", "width")):
            side = as_float_array(name, getattr(self, name), lower=0.0, strict=True,
                                  meaning="metres")
            if side.ndim != 0:
                raise ValueError(f"{name} must be a scalar, got shape {side.shape}")
            half[k] = 0.5 * float(side)
        outside = (np.abs(p) > half * (1.0 + FOOTPRINT_RTOL)).any(axis=1)
        if outside.any():
            i = int(np.argmax(outside))
            a, b = float(half[0]), float(half[1])
            raise ValueError(
                f"points must lie in the footprint |x| <= depth/2 = {a!r}, |y| <= width/2 = "
                f"{b!r} (the depth x width = {2 * a!r} x {2 * b!r} m rectangle centred at the "
                f"origin of the footprint frame), got point {i} at "
                f"({float(p[i, 0])!r}, {float(p[i, 1])!r})"
            )
        object.__setattr__(self, "points", p)
        object.__setattr__(self, "weights", w / total)

    # -- constructors ---------------------------------------------------------------
    @classmethod
    def uniform_rectangle_of(
        cls, depth: float, width: float, resolution: int = 64
    ) -> PressureDistribution:
        """Uniform pressure over the ``depth x width`` footprint.

        Parameters
        ----------
        depth, width : float
            Footprint sides, metres.
        resolution : int, optional
            Cells per side of the midpoint grid carried as samples (default 64);
            the exact limit surface does not use it (closed form).

        Returns
        -------
        PressureDistribution
            With ``uniform_rectangle=True``.
        """
        depth, width = _side("depth", depth), _side("width", width)
        n = _resolution(resolution)
        x = _grid(n, -depth / 2, depth / 2)
        y = _grid(n, -width / 2, width / 2)
        pts = np.stack(np.meshgrid(x, y, indexing="ij"), -1).reshape(-1, 2)
        return cls(pts, np.ones(len(pts)), depth, width, uniform_rectangle=True)

    @classmethod
    def uniform_disc(cls, radius: float, resolution: int = 64) -> PressureDistribution:
        """Uniform pressure over a disc (a round object; its footprint box is 2R x 2R).

        Parameters
        ----------
        radius : float
            Disc radius, metres.
        resolution : int, optional
            Rings; each ring has ``4 * ring_index + 4`` cells (default 64).

        Returns
        -------
        PressureDistribution
            Polar midpoint rule with exact cell areas.
        """
        r_ = _side("radius", radius)
        if 2.0 * r_ > MAGNITUDE_RANGE[1]:  # its footprint box, 2R, is a side too
            raise ValueError(f"radius must be at most {0.5 * MAGNITUDE_RANGE[1]:g} m (the "
                             f"footprint's side 2 radius at most {MAGNITUDE_RANGE[1]:g}), "
                             f"got {r_!r}")
        n = _resolution(resolution)
        pts, wts = [], []
        edges = np.linspace(0.0, r_, n + 1)
        unit = edges / r_  # the cell areas over r^2 (the weights are normalised anyway)
        for i in range(n):
            m = 4 * i + 4
            th = (np.arange(m) + 0.5) * 2 * np.pi / m
            rm = 0.5 * (edges[i] + edges[i + 1])
            pts.append(np.c_[rm * np.cos(th), rm * np.sin(th)])
            wts.append(np.full(m, (unit[i + 1] ** 2 - unit[i] ** 2) / m))
        return cls(np.vstack(pts), np.concatenate(wts), 2 * r_, 2 * r_)

    @classmethod
    def uniform_polygon(cls, vertices: ArrayLike, resolution: int = 48) -> PressureDistribution:
        """Uniform pressure over a simple polygon (convex or not), in the footprint frame.

        The polygon is triangulated by ear clipping (which respects a
        non-convex boundary) and each triangle carries the centroid rule of a
        uniform subdivision: the samples integrate linear functions exactly, so
        the centre of friction is the polygon's centroid to rounding, and
        ``gamma`` converges to :func:`~motioncone.gamma_polygon` as ``O(h^2)``.

        Parameters
        ----------
        vertices : array_like, shape (m, 2)
            A simple polygon in order (either orientation), metres, in the
            footprint frame. Repeated and collinear consecutive vertices are
            allowed. The footprint is the smallest rectangle centred at the
            origin that holds the polygon: ``depth = 2 max|x|``, ``width = 2
            max|y|`` (so for the pushed face ``x = -depth/2`` to touch the
            polygon, centre its bounding box on the origin, as for a box).
        resolution : int, optional
            Subdivisions per triangle side (default 48).

        Returns
        -------
        PressureDistribution
            Centroid rule on ``resolution^2`` sub-triangles of each of the
            ``m - 2`` triangles (fewer if collinear vertices were dropped).

        Raises
        ------
        ValueError
            If ``vertices`` is not of shape (m, 2) with m >= 3, has zero area or
            is self-intersecting (see :func:`~motioncone.gamma_polygon`), or
            ``resolution`` is not a positive integer.

        Examples
        --------
        An L-shaped footprint: the 0.4 m square without its top-right quarter
        (area 0.04 m^2, centroid (0.1, 0.1)), so its centroid is
        ``-0.04 * 0.1 / 0.12 = -1/30`` m in x and in y:

        >>> ell = [(-0.2, -0.2), (0.2, -0.2), (0.2, 0.0), (0.0, 0.0), (0.0, 0.2), (-0.2, 0.2)]
        >>> p = PressureDistribution.uniform_polygon(ell)
        >>> p.centre.round(12).tolist(), p.depth, p.width
        ([-0.033333333333, -0.033333333333], 0.4, 0.4)
        """
        v = simple_polygon(vertices)
        n = _resolution(resolution)
        tri = _ear_clip(v)  # (k, 3, 2), counter-clockwise
        # barycentric centroids of a uniform subdivision of the unit triangle
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        keep = i + j < n
        up = np.c_[(i[keep] + 1 / 3) / n, (j[keep] + 1 / 3) / n]
        keep2 = i + j < n - 1
        down = np.c_[(i[keep2] + 2 / 3) / n, (j[keep2] + 2 / 3) / n]
        bary = np.vstack([up, down])  # n^2 cells of equal area
        a = tri[:, None, 0]
        ab, ac = (tri[:, 1] - tri[:, 0])[:, None], (tri[:, 2] - tri[:, 0])[:, None]
        pts = a + bary[None, :, :1] * ab + bary[None, :, 1:] * ac
        area = 0.5 * (ab[:, 0, 0] * ac[:, 0, 1] - ab[:, 0, 1] * ac[:, 0, 0])
        wts = np.repeat(area / len(bary), len(bary))
        half = np.abs(v).max(axis=0)
        return cls(pts.reshape(-1, 2), wts, float(2 * half[0]), float(2 * half[1]))

    @classmethod
    def point_supports(
        cls, points: ArrayLike, loads: ArrayLike, *, depth: float, width: float
    ) -> PressureDistribution:
        """Discrete supports (legs, casters) with loads.

        Parameters
        ----------
        points : array_like, shape (n, 2)
            Support positions in the footprint frame, metres.
        loads : array_like, shape (n,)
            Non-negative loads (any unit: normalised).
        depth, width : float
            The footprint's bounding rectangle.

        Returns
        -------
        PressureDistribution
            Exactly the supports.
        """
        pts = as_float_array("points", points, meaning="support positions, metres")
        w = as_float_array("loads", loads, lower=0.0, meaning="non-negative loads")
        if w.shape != pts.shape[:1] or pts.ndim != 2:
            raise ValueError(
                f"loads must have one value per support point: points of shape {pts.shape}, "
                f"loads of shape {w.shape}"
            )
        if not w.sum() > 0:
            raise ValueError(f"loads must not all be zero (nothing would press on the floor), "
                             f"got {w.tolist()}")
        return cls(pts, w, _side("depth", depth), _side("width", width))

    @classmethod
    def from_density(
        cls,
        density: Callable[[FloatArray, FloatArray], ArrayLike],
        depth: float,
        width: float,
        resolution: int = 64,
    ) -> PressureDistribution:
        """A pressure density ``p(x, y) >= 0`` over the rectangular footprint.

        Parameters
        ----------
        density : callable
            ``density(x, y)`` on arrays, in the footprint frame; any scale.
        depth, width : float
            Footprint sides, metres.
        resolution : int, optional
            Midpoint cells per side (default 64).

        Returns
        -------
        PressureDistribution
            Midpoint rule.
        """
        if not callable(density):
            raise ValueError(f"density must be a callable density(x, y), got {density!r}")
        depth, width = _side("depth", depth), _side("width", width)
        n = _resolution(resolution)
        x = _grid(n, -depth / 2, depth / 2)
        y = _grid(n, -width / 2, width / 2)
        xx, yy = np.meshgrid(x, y, indexing="ij")
        # any scale: normalised by the largest value before the magnitude checks
        value = np.asarray(density(xx, yy))
        try:
            value = np.broadcast_to(value, xx.shape)
        except ValueError:
            raise ValueError(f"density(x, y) must give one value per point (shape "
                             f"{xx.shape} for this grid, or a scalar), got shape "
                             f"{value.shape}") from None
        p = as_float_array("density", value, lower=0.0, finite=False)
        if not np.isfinite(p).all():
            raise ValueError("density must be finite on the footprint, got "
                             f"{p[~np.isfinite(p)].flat[0]!r}")
        if p.any():
            p = p / p.max()
        if not p.any():
            raise ValueError("density must be positive somewhere on the footprint, got zero "
                             f"at every one of the {p.size} cells")
        return cls(np.c_[xx.ravel(), yy.ravel()], p.ravel(), depth, width)

    # -- derived quantities -------------------------------------------------------
    @property
    def centre(self) -> FloatArray:
        """Centre of friction (pressure centroid) in the footprint frame."""
        if self.uniform_rectangle:
            return np.zeros(2)
        return np.asarray(self.weights @ self.points)

    @property
    def points_O(self) -> FloatArray:
        """Sample points in the object frame O (centred at the centre of friction)."""
        return self.points - self.centre

    @property
    def mean_radius(self) -> float:
        """Mean distance of the support from the centre of friction, ``1 / gamma``."""
        if self.uniform_rectangle:
            return float(mean_radius_rectangle(self.depth, self.width))
        return float(self.weights @ np.linalg.norm(self.points_O, axis=1))

    @property
    def gamma(self) -> float:
        """The paper's ``gamma`` (footnote) of this distribution, 1/m.

        ``inf`` for a load concentrated at the centre of friction (a single
        support point): its mean radius is 0, it resists no torque about it.
        """
        rho = self.mean_radius
        return 1.0 / rho if rho > 0 else float("inf")



def _ear_clip(v: FloatArray) -> FloatArray:
    """Triangles ``(m - 2, 3, 2)`` of a simple counter-clockwise polygon, by ear clipping.

    ``v`` comes from :func:`motioncone.limit_surface.simple_polygon` (simple, no
    repeated or collinear consecutive vertices). A vertex is an ear if it turns left
    and no other remaining vertex lies in or on its triangle; the diagonal that cuts
    the ear off then lies inside the polygon, and every simple polygon with more than
    three vertices has an ear (Meisters' two-ears theorem). A vertex left straight by
    a cut (its triangle would be flat) is dropped without a triangle. ``O(m^3)`` at
    worst, for the few dozen vertices of a footprint.
    """
    size = float(np.ptp(v, axis=0).max())
    tol = POLYGON_RTOL * size
    idx = list(range(len(v)))
    out: list[FloatArray] = []
    k = 0
    while len(idx) > 3:
        m = len(idx)
        for step in range(m):
            k_ = (k + step) % m
            a, b, c = v[idx[k_ - 1]], v[idx[k_]], v[idx[(k_ + 1) % m]]
            ab, bc = b - a, c - b
            turn = ab[0] * bc[1] - ab[1] * bc[0]
            if abs(turn) <= tol * np.hypot(*ab) and ab @ bc > 0:  # straight: drop it
                break
            if turn <= 0:  # reflex
                continue
            others = v[[idx[(k_ + d) % m] for d in range(2, m - 1)]]
            inside = np.ones(len(others), dtype=bool)
            for p, q in ((a, b), (b, c), (c, a)):
                e, s_ = q - p, others - p
                inside &= e[0] * s_[:, 1] - e[1] * s_[:, 0] >= -tol * np.hypot(*e)
            if not inside.any():
                out.append(np.stack([a, b, c]))
                break
        else:  # pragma: no cover - a simple polygon always has an ear
            raise ValueError(
                "vertices could not be triangulated (no ear found): the polygon is too "
                "close to self-intersecting"
            )
        del idx[k_]
        k = k_ % len(idx)
    out.append(v[idx])
    return np.stack(out)
