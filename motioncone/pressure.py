"""Pressure distributions of an object on the floor, and the centre of friction.

A :class:`PressureDistribution` is described in the *footprint frame*: origin at
the geometric centre of the object's ``depth x width`` footprint, x along the
push, y across it (axes parallel to O). Its centre of friction (the pressure
centroid) is where the object frame O sits (``docs/conventions.md``);
:meth:`PressureDistribution.configuration` converts a geometric description of a
push (where the box centre is, which part of the face touches) into the
parameters of :func:`motioncone.compute_curvature_bounds` in O, so that the user
does not have to.

Every distribution is carried as weighted sample points (a quadrature rule):

* uniform rectangle: additionally flagged, so the exact limit surface uses its
  closed form (no quadrature error); the samples are a midpoint grid;
* uniform disc: polar midpoint rule with exact cell areas;
* uniform convex polygon: centroid rule on a uniform subdivision of a fan of
  triangles (exact areas);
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

from ._checks import FloatArray, as_float_array, check_contact
from .limit_surface import mean_radius_rectangle

__all__ = ["PressureDistribution"]


def _grid(n: int, lo: float, hi: float) -> FloatArray:
    return lo + (np.arange(n) + 0.5) * (hi - lo) / n


def _resolution(n: int) -> int:
    if not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"resolution must be a positive integer, got {n!r}")
    return int(n)


@dataclass(frozen=True)
class PressureDistribution:
    """Support pressure of an object, as weighted points in the footprint frame.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, 2)
        Sample points (metres) in the footprint frame.
    weights : numpy.ndarray, shape (n,)
        Non-negative weights summing to 1 (fractions of the weight ``N``).
    depth, width : float
        The footprint's bounding rectangle (the pushed face is ``x = -depth/2``).
    uniform_rectangle : bool
        True if this is a uniform pressure over the whole ``depth x width``
        rectangle (the exact limit surface then uses its closed form).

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
        for name in ("depth", "width"):
            as_float_array(name, getattr(self, name), lower=0.0, strict=True, meaning="metres")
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
        r_ = float(as_float_array("radius", radius, lower=0.0, strict=True, meaning="metres"))
        n = _resolution(resolution)
        pts, wts = [], []
        edges = np.linspace(0.0, r_, n + 1)
        for i in range(n):
            m = 4 * i + 4
            th = (np.arange(m) + 0.5) * 2 * np.pi / m
            rm = 0.5 * (edges[i] + edges[i + 1])
            pts.append(np.c_[rm * np.cos(th), rm * np.sin(th)])
            wts.append(np.full(m, (edges[i + 1] ** 2 - edges[i] ** 2) / m))
        return cls(np.vstack(pts), np.concatenate(wts), 2 * r_, 2 * r_)

    @classmethod
    def uniform_polygon(cls, vertices: ArrayLike, resolution: int = 48) -> PressureDistribution:
        """Uniform pressure over a convex polygon, given in the footprint frame.

        Parameters
        ----------
        vertices : array_like, shape (m, 2)
            Convex polygon (either orientation), metres, in the footprint frame
            (its bounding box defines ``depth`` and ``width``; the pushed face is
            the side at ``x = -depth/2``).
        resolution : int, optional
            Subdivisions per triangle side (default 48).

        Returns
        -------
        PressureDistribution
            Centroid rule on ``resolution^2`` sub-triangles of each fan triangle.
        """
        v = as_float_array("vertices", vertices, meaning="polygon vertices, metres")
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise ValueError(f"vertices must have shape (m, 2) with m >= 3, got shape {v.shape}")
        n = _resolution(resolution)
        # barycentric centroids of a uniform subdivision of the unit triangle
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        keep = i + j < n
        up = np.c_[(i[keep] + 1 / 3) / n, (j[keep] + 1 / 3) / n]
        keep2 = i + j < n - 1
        down = np.c_[(i[keep2] + 2 / 3) / n, (j[keep2] + 2 / 3) / n]
        bary = np.vstack([up, down])
        pts, wts = [], []
        for k in range(1, len(v) - 1):
            a, b, c = v[0], v[k], v[k + 1]
            area = 0.5 * abs((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0])
            pts.append(a + bary[:, :1] * (b - a) + bary[:, 1:] * (c - a))
            wts.append(np.full(len(bary), area / len(bary)))
        span = v.max(axis=0) - v.min(axis=0)
        return cls(np.vstack(pts), np.concatenate(wts), float(span[0]), float(span[1]))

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
        return cls(np.asarray(points, float), np.asarray(loads, float), depth, width)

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
        n = _resolution(resolution)
        x = _grid(n, -depth / 2, depth / 2)
        y = _grid(n, -width / 2, width / 2)
        xx, yy = np.meshgrid(x, y, indexing="ij")
        p = as_float_array("density", np.broadcast_to(density(xx, yy), xx.shape), lower=0.0)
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
        """The paper's ``gamma`` (footnote) of this distribution, 1/m."""
        return 1.0 / self.mean_radius

    def configuration(
        self,
        d_centre: float,
        y_centre: float = 0.0,
        contact: ArrayLike | None = None,
    ) -> dict[str, Any]:
        """Parameters in O for :func:`~motioncone.compute_curvature_bounds`.

        Parameters
        ----------
        d_centre, y_centre : float
            The footprint's geometric centre in the robot frame R, metres.
        contact : array_like, shape (2,), optional
            Contact segment on the face in the footprint frame (default: the
            whole face).

        Returns
        -------
        dict
            ``d_ro``, ``y_o`` (the centre of friction in R), ``depth`` (twice
            the distance from the centre of friction to the pushed face),
            ``width`` (twice the farthest face end from the centre line of O),
            ``contact`` (in O) and ``limit_surface`` (the exact limit surface
            of this distribution, in O).

        Examples
        --------
        >>> p = PressureDistribution.point_supports(
        ...     [(-0.1, 0.0), (0.1, 0.0)], [1, 3], depth=0.32, width=0.48)
        >>> cfg = p.configuration(0.66)
        >>> round(cfg["d_ro"], 3), round(cfg["depth"], 3), cfg["contact"].tolist()
        (0.71, 0.42, [-0.24, 0.24])
        """
        from .exact_limit_surface import ExactLimitSurface

        cx, cy = (float(c) for c in self.centre)
        if contact is None:
            y1, y2 = -self.width / 2, self.width / 2
        else:
            a, b = check_contact(contact, np.asarray(self.width))
            y1, y2 = float(a), float(b)
        return {
            "d_ro": float(d_centre) + cx,
            "y_o": float(y_centre) + cy,
            "depth": self.depth + 2.0 * cx,
            "width": self.width + 2.0 * abs(cy),
            "contact": np.array([y1 - cy, y2 - cy]),
            "limit_surface": ExactLimitSurface(self),
        }
