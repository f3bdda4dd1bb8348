"""The world a planner plans in: obstacles, a workspace, which poses are free (NumPy only).

Obstacles are ellipses (:class:`EllipticalObstacle`) and convex polygons
(:class:`PolygonalObstacle`); the workspace is the rectangle ``(x_min, x_max, y_min,
y_max)``. The planners test the true shapes (:mod:`~motioncone.planning.collision`): the
robot's footprint and the box are the rectangles they are at the pose's heading
(:class:`Shapes`, :func:`poses_free`). A pose is **free** when both rectangles lie
inside the workspace and overlap no obstacle.

The disc tests (:func:`discs_free`, :func:`inside_workspace`,
:func:`clear_of_obstacles`) are exact as well: a disc is clear of an ellipse when its
centre's distance to the ellipse is at least its radius (the true ellipse-plus-disc set,
not the ellipse with its semi-axes grown by the radius, which is smaller). A disc that
contains a footprint at every heading (:attr:`Shapes.robot_reach` about the wheel
axis) is what a turn in place sweeps.

Headings of goal poses: :func:`heading_error` measures a box's heading against a goal
heading modulo the box's symmetry (``goal_symmetry``: ``None``, ``"pi"`` or
``"half_pi"``); a goal pose is reached when that error is at most
:data:`GOAL_HEADING_TOL`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array
from ..poses import wrap_angle
from .collision import (
    ConvexPolygon,
    point_ellipse_distances,
    rectangles_clear_of_ellipses,
    rectangles_clear_of_polygons,
    rectangles_inside_workspace,
)

__all__ = [
    "GOAL_HEADING_TOL",
    "GOAL_SYMMETRIES",
    "DiscCover",
    "EllipticalObstacle",
    "Shapes",
    "PolygonalObstacle",
    "as_obstacles",
    "as_workspace",
    "clear_of_obstacles",
    "cover_rectangle",
    "discs_free",
    "discs_free_each",
    "footprint_of",
    "goal_headings",
    "heading_error",
    "inside_workspace",
    "poses_free",
]

#: Radians: a goal pose is reached when the box's heading is this close to the goal's
#: (modulo the goal's symmetry): 5 degrees.
GOAL_HEADING_TOL = float(np.radians(5.0))
#: The symmetries a goal heading may be taken modulo: None (as given), "pi" (a box whose
#: opposite faces are alike), "half_pi" (a square box).
GOAL_SYMMETRIES = (None, "pi", "half_pi")

# A workspace: ``(x_min, x_max, y_min, y_max)`` in W, metres (a type alias).
Workspace = tuple[float, float, float, float]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class EllipticalObstacle:
    """An obstacle in W: an ellipse at ``(x, y)`` with semi-axes ``(a, b)``, turned by ``theta``.

    Parameters
    ----------
    x, y : float
        Centre in W, metres.
    a, b : float
        Semi-axes along the ellipse's own x and y, metres, > 0.
    theta : float, optional
        Orientation of the ellipse's x axis in W, radians (default 0).

    Examples
    --------
    >>> bool(EllipticalObstacle(0.0, 1.0, 0.3, 0.2).contains(0.0, 1.1))
    True
    """

    x: float
    y: float
    a: float
    b: float
    theta: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "a", "b", "theta"):
            strict = name in ("a", "b")
            value = as_float_array(name, getattr(self, name), lower=0.0 if strict else None,
                                   strict=strict, meaning="metres" if name != "theta" else
                                   "radians")
            if value.ndim:
                raise ValueError(f"{name} must be one number, got {getattr(self, name)!r}")
            object.__setattr__(self, name, float(value))

    def level(self, px: Any, py: Any, radius: float = 0.0) -> Any:
        """``d^T R diag(1/(a+r)^2, 1/(b+r)^2) R^T d``: >= 1 outside the grown ellipse.

        Works on floats, NumPy arrays and CasADi expressions alike.
        """
        c, s = np.cos(self.theta), np.sin(self.theta)
        dx, dy = px - self.x, py - self.y
        ex, ey = c * dx + s * dy, -s * dx + c * dy
        return (ex / (self.a + radius)) ** 2 + (ey / (self.b + radius)) ** 2

    def contains(self, px: ArrayLike, py: ArrayLike, radius: float = 0.0) -> Any:
        """Whether points (or discs of ``radius``) overlap the ellipse."""
        return np.asarray(self.level(np.asarray(px, float), np.asarray(py, float), radius)) < 1

    def disc_axes(self, radius: float) -> tuple[float, float, float]:
        r"""Semi-axes ``(A, B)`` of an ellipse holding every disc of ``radius`` that overlaps.

        The centres of the discs of radius ``r`` that overlap the ellipse make up the
        ellipse plus the disc (its Minkowski sum), whose support function is
        :math:`h(u) = S(u) + r` with :math:`S(u) = \sqrt{a^2 u_x^2 + b^2 u_y^2}` in the
        ellipse's frame. For any :math:`\mu > 0`,
        :math:`(S + r)^2 \le (1 + \mu) S^2 + (1 + 1/\mu) r^2` (as
        :math:`2 r S \le \mu S^2 + r^2/\mu`), so the ellipse of semi-axes
        :math:`A^2 = (1 + \mu) a^2 + (1 + 1/\mu) r^2` and
        :math:`B^2 = (1 + \mu) b^2 + (1 + 1/\mu) r^2` contains the sum: a disc whose
        centre is outside it (``(e_x/A)^2 + (e_y/B)^2 >= 1``) does not overlap the
        ellipse. ``mu`` is chosen to make the ellipse's largest excess over the sum (the
        Hausdorff distance, the largest gap of the support functions, reached on one
        of the axes because the gap is convex in ``S``) the smallest: that excess is the
        third value returned. It is 0 for a circle (``A = B = a + r``, exact) and for
        ``r = 0``; unlike the ellipse grown to semi-axes ``(a + r, b + r)``
        (:meth:`level`), which lies *inside* the sum off the axes.

        Parameters
        ----------
        radius : float
            The discs' radius, metres, >= 0.

        Returns
        -------
        tuple of float
            ``(A, B, excess)``, metres.

        Examples
        --------
        >>> [round(v, 6) for v in EllipticalObstacle(0, 0, 0.3, 0.3).disc_axes(0.2)]
        [0.5, 0.5, 0.0]
        >>> A, B, excess = EllipticalObstacle(0, 0, 0.3, 0.2).disc_axes(0.59)
        >>> bool(A > 0.89 and B > 0.79), round(excess, 4)
        (True, 0.0035)
        """
        r = float(as_float_array("radius", radius, lower=0.0, meaning="metres"))
        lo, hi = sorted((self.a, self.b))
        if r == 0.0 or hi - lo <= 1e-15 * hi:
            return self.a + r, self.b + r, 0.0

        def gaps(mu: float) -> tuple[float, float]:
            big = np.sqrt((1 + mu) * np.array([hi, lo]) ** 2 + (1 + 1 / mu) * r * r)
            return float(big[0] - hi - r), float(big[1] - lo - r)

        m0, m1 = r / hi, r / lo  # tangent on the long axis (gap there 0), on the short one
        for _ in range(100):  # the long axis's gap grows with mu, the short one's shrinks
            mid = 0.5 * (m0 + m1)
            g_hi, g_lo = gaps(mid)
            m0, m1 = (mid, m1) if g_hi < g_lo else (m0, mid)
        mu = 0.5 * (m0 + m1)
        A, B = (float(np.sqrt((1 + mu) * v * v + (1 + 1 / mu) * r * r))
                for v in (self.a, self.b))
        return A, B, max(gaps(mu))

    def disc_level(self, px: Any, py: Any, radius: float) -> Any:
        """``(e_x/A)^2 + (e_y/B)^2`` of :meth:`disc_axes`: >= 1 only where the disc is clear.

        Conservative by at most the third value of :meth:`disc_axes` (metres); works on
        floats, NumPy arrays and CasADi expressions alike.

        Examples
        --------
        >>> e = EllipticalObstacle(0.0, 0.0, 0.3, 0.2)
        >>> bool(e.disc_level(0.89 * np.cos(1.0), 0.79 * np.sin(1.0), 0.59) < 1)
        True
        """
        A, B, _ = self.disc_axes(radius)
        c, s = np.cos(self.theta), np.sin(self.theta)
        dx, dy = px - self.x, py - self.y
        ex, ey = c * dx + s * dy, -s * dx + c * dy
        return (ex / A) ** 2 + (ey / B) ** 2


#: The most discs along one side :func:`cover_rectangle` places.
MAX_COVER_SIDE = 64


@dataclass(frozen=True)
class DiscCover:
    """Discs covering a rectangle: every point of it is in some disc.

    Parameters
    ----------
    centres : numpy.ndarray, shape (n, 2)
        The discs' centres, in the rectangle's frame (metres).
    radius : float
        Their common radius, metres.
    excess : float
        The farthest any point of a disc lies from the rectangle, metres.
    """

    centres: FloatArray
    radius: float
    excess: float


def cover_rectangle(centre: ArrayLike, half: ArrayLike, excess: float) -> DiscCover:
    r"""The fewest grid discs covering a rectangle with at most ``excess`` outside it.

    The rectangle is cut into ``n_x x n_y`` equal cells of half sizes
    ``(h_x, h_y) = (half_x / n_x, half_y / n_y)``, each covered by its circumscribed disc
    (radius :math:`\rho = \sqrt{h_x^2 + h_y^2}`, centred on the cell): every point of the
    rectangle is in its cell's disc. A point of a cell's disc lies at most
    :math:`\rho - \min(h_x, h_y)` from its cell (the farthest points are on the cell's
    axes: off them at most one coordinate can pass the cell), so from the rectangle; an
    outer cell's disc reaches that far across the rectangle's side. The grid with the
    fewest cells whose excess is at most ``excess`` is returned (ties: the smaller
    excess).

    Parameters
    ----------
    centre : array_like, shape (2,)
        The rectangle's centre, metres.
    half : array_like, shape (2,)
        Its half sizes along its x and y, metres, > 0.
    excess : float
        The largest distance, metres, > 0, a point of a disc may lie from the rectangle.

    Returns
    -------
    DiscCover

    Raises
    ------
    ValueError
        For a bad centre, half sizes or excess, or an excess no grid of at most
        :data:`MAX_COVER_SIDE` discs a side meets.

    Examples
    --------
    >>> c = cover_rectangle((0.8, 0.0), (0.3, 0.5), 0.08)
    >>> len(c.centres), round(c.radius, 4), round(c.excess, 4)
    (6, 0.2242, 0.0742)
    """
    c = as_float_array("centre", centre, meaning="metres")
    h = as_float_array("half", half, lower=0.0, strict=True, meaning="half sizes, metres")
    if c.shape != (2,) or h.shape != (2,):
        raise ValueError(f"centre and half must have shape (2,), got {c.shape} and "
                         f"{h.shape}")
    tol = float(as_float_array("excess", excess, lower=0.0, strict=True, meaning="metres"))
    n = np.arange(1, MAX_COVER_SIDE + 1)
    hx, hy = h[0] / n[:, None], h[1] / n[None, :]
    gap = np.hypot(hx, hy) - np.minimum(hx, hy)
    count = (n[:, None] * n[None, :]).astype(float)
    ok = gap <= tol
    if not ok.any():
        raise ValueError(f"excess must be at least {float(gap.min()):.3g} m for a "
                         f"{2 * h[0]:g} x {2 * h[1]:g} m rectangle (at most "
                         f"{MAX_COVER_SIDE} discs a side), got {excess!r}")
    key = np.where(ok, count + gap / (gap.max() + 1.0), np.inf)
    i, j = np.unravel_index(int(np.argmin(key)), key.shape)
    nx, ny = int(n[i]), int(n[j])
    gx = c[0] + h[0] * ((2 * np.arange(nx) + 1) / nx - 1)
    gy = c[1] + h[1] * ((2 * np.arange(ny) + 1) / ny - 1)
    centres = np.stack(np.meshgrid(gx, gy, indexing="ij"), axis=-1).reshape(-1, 2)
    return DiscCover(centres, float(np.hypot(hx[i, 0], hy[0, j])), float(gap[i, j]))


def as_workspace(workspace: ArrayLike) -> Workspace:
    """A workspace ``(x_min, x_max, y_min, y_max)``, checked.

    Raises
    ------
    ValueError
        Unless it is four finite numbers with ``x_min < x_max`` and ``y_min < y_max``.

    Examples
    --------
    >>> as_workspace([-3, 3, -3, 3])
    (-3.0, 3.0, -3.0, 3.0)
    """
    box = as_float_array("workspace", workspace, meaning="(x_min, x_max, y_min, y_max), m")
    if box.shape != (4,) or not (box[0] < box[1] and box[2] < box[3]):
        raise ValueError(f"workspace must be (x_min, x_max, y_min, y_max) with x_min < x_max "
                         f"and y_min < y_max, got {workspace!r}")
    x0, x1, y0, y1 = (float(v) for v in box)
    return x0, x1, y0, y1


class PolygonalObstacle(ConvexPolygon):
    """An obstacle in W: a convex polygon, vertices counter-clockwise (metres).

    The collision tests of :mod:`~motioncone.planning.collision` treat it exactly.

    Parameters
    ----------
    vertices : array_like, shape (m, 2)
        The corners in W, counter-clockwise, m >= 3, convex.

    Examples
    --------
    >>> square = PolygonalObstacle([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> square.contains([0.5, 2.0], [0.5, 0.5]).tolist()
    [True, False]
    """

    def contains(self, px: ArrayLike, py: ArrayLike) -> BoolArray:
        """Whether points are inside the polygon (its boundary included)."""
        x, y = np.asarray(px, float), np.asarray(py, float)
        n, o = self.normals, self.offsets
        return np.all(x[..., None] * n[:, 0] + y[..., None] * n[:, 1] <= o, axis=-1)

    def __repr__(self) -> str:
        return f"PolygonalObstacle({self.vertices.tolist()!r})"


#: What an obstacle may be.
Obstacle = EllipticalObstacle | PolygonalObstacle


def as_obstacles(obstacles: Iterable[Any]) -> tuple[Obstacle, ...]:
    """Obstacles from :class:`EllipticalObstacle`, :class:`PolygonalObstacle` or rows, checked.

    A row of five numbers is an ellipse ``(x, y, a, b, theta)``; an ``(m, 2)`` array
    (m >= 3) is a convex polygon's vertices.

    Examples
    --------
    >>> as_obstacles([(0.0, 1.0, 0.3, 0.2, 0.0)])[0].a
    0.3
    >>> type(as_obstacles([[[0, 0], [1, 0], [0, 1]]])[0]).__name__
    'PolygonalObstacle'
    """
    kinds = ("(x, y, a, b, theta) rows, (m, 2) polygon vertices, EllipticalObstacle or "
             "PolygonalObstacle")
    if isinstance(obstacles, (EllipticalObstacle, ConvexPolygon, str)) or not hasattr(
            obstacles, "__iter__"):
        raise ValueError(f"obstacles must be a sequence of {kinds}, got {obstacles!r}")
    out: list[Obstacle] = []
    for o in obstacles:
        if isinstance(o, (EllipticalObstacle, PolygonalObstacle)):
            out.append(o)
            continue
        if isinstance(o, ConvexPolygon):
            out.append(PolygonalObstacle(o.vertices))
            continue
        try:
            row = as_float_array("obstacles", o, meaning=kinds)
        except ValueError as err:
            raise ValueError(f"obstacles must hold {kinds}: {err}") from None
        if row.ndim == 2 and row.shape[1] == 2:
            try:
                out.append(PolygonalObstacle(row))
            except ValueError as err:
                raise ValueError(f"obstacles must hold convex polygons: {err}") from None
            continue
        row = row.ravel()
        if row.shape != (5,):
            raise ValueError(f"obstacles must hold (x, y, a, b, theta) rows, (m, 2) polygon "
                             f"vertices, EllipticalObstacle or PolygonalObstacle, got {o!r}")
        try:
            out.append(EllipticalObstacle(*map(float, row)))
        except ValueError as err:
            raise ValueError(f"obstacles must hold valid ellipses: {err}") from None
    return tuple(out)


def split_obstacles(obstacles: Iterable[Any]) -> tuple[tuple[EllipticalObstacle, ...],
                                                       tuple[PolygonalObstacle, ...]]:
    """The ellipses and the polygons of a checked sequence of obstacles."""
    obs = as_obstacles(obstacles)
    return (tuple(o for o in obs if isinstance(o, EllipticalObstacle)),
            tuple(o for o in obs if isinstance(o, PolygonalObstacle)))


def inside_workspace(points: FloatArray, radius: float, workspace: Workspace | None,
                     tol: float = 0.0) -> bool:
    """Whether discs of ``radius`` at ``points`` ``(n, >=2)`` all lie inside ``workspace``.

    ``None`` is no workspace (always inside); ``tol`` (metres) is the slack allowed.

    Examples
    --------
    >>> inside_workspace(np.array([[2.5, 0.0]]), 0.6, (-3.0, 3.0, -3.0, 3.0))
    False
    """
    if workspace is None:
        return True
    x0, x1, y0, y1 = workspace
    x, y = points[:, 0], points[:, 1]
    return bool(x.min() >= x0 + radius - tol and x.max() <= x1 - radius + tol
                and y.min() >= y0 + radius - tol and y.max() <= y1 - radius + tol)


def _disc_clear(x: FloatArray, y: FloatArray, radius: float, o: Any,
                tol: float = 0.0) -> BoolArray:
    """Whether discs at ``(x, y)`` keep ``radius - tol`` from an obstacle (exact)."""
    need = radius - tol
    if isinstance(o, PolygonalObstacle):
        inside = o.contains(x, y)
        if need <= 0.0:
            return np.asarray(~inside if need == 0.0 else np.ones(np.shape(x), bool))
        v = o.vertices
        e = np.roll(v, -1, axis=0) - v
        dx, dy = x[..., None] - v[:, 0], y[..., None] - v[:, 1]
        t = np.clip((dx * e[:, 0] + dy * e[:, 1]) / (e * e).sum(axis=1), 0.0, 1.0)
        d = np.hypot(dx - t * e[:, 0], dy - t * e[:, 1]).min(axis=-1)
        return np.asarray(~inside & (d >= need))
    c, s = np.cos(o.theta), np.sin(o.theta)
    dx, dy = x - o.x, y - o.y
    ex, ey = c * dx + s * dy, -s * dx + c * dy
    inside = (ex / o.a) ** 2 + (ey / o.b) ** 2 < 1.0
    ok = ~inside
    if need <= 0.0:
        return np.asarray(ok if need == 0.0 else np.ones(np.shape(x), bool))
    # only discs whose centre is within the grown bounding box need the distance
    near = ok & (np.abs(ex) < o.a + need) & (np.abs(ey) < o.b + need)
    if near.any():
        idx = np.flatnonzero(near)
        qx, qy = ex.ravel()[idx][:, None], ey.ravel()[idx][:, None]
        n = idx.size
        d = point_ellipse_distances(qx, qy, np.full(n, o.a), np.full(n, o.b),
                                     decide=need)[:, 0]
        flat = ok.ravel().copy()
        flat[idx] = d >= need
        ok = flat.reshape(np.shape(x))
    return np.asarray(ok)


def clear_of_obstacles(points: FloatArray, radius: float, obstacles: Sequence[Any],
                       tol: float = 0.0) -> bool:
    """Whether discs of ``radius`` at ``points`` ``(n, >=2)`` all miss every obstacle.

    Exact: a disc misses an ellipse or a polygon when its centre is outside it and at
    least ``radius`` from it; ``tol`` (metres) is the slack allowed.

    Examples
    --------
    >>> clear_of_obstacles(np.array([[0.0, 0.0]]), 0.7, [EllipticalObstacle(1, 0, 0.4, 0.4)])
    False
    """
    pts = np.asarray(points, float)
    return all(bool(_disc_clear(pts[:, 0], pts[:, 1], radius, o, tol).all())
               for o in as_obstacles(obstacles))


def discs_free(points: FloatArray, radius: float, obstacles: Sequence[Any],
               workspace: Workspace | None, tol: float = 0.0) -> bool:
    """Whether discs at ``points`` ``(n, >=2)`` are all inside ``workspace`` and clear (exact).

    Examples
    --------
    >>> discs_free(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.3, (), (-3.0, 3.0, -3.0, 3.0))
    True
    >>> discs_free(np.array([[0.7707, 0.5233]]), 0.59, [EllipticalObstacle(0, 0, 0.5, 0.15)],
    ...            None)
    False
    """
    return (inside_workspace(points, radius, workspace, tol)
            and clear_of_obstacles(points, radius, obstacles, tol))


def discs_free_each(points: FloatArray, radius: float, obstacles: Sequence[Any],
                    workspace: Workspace | None) -> BoolArray:
    """:func:`discs_free` of each point ``(..., >=2)`` on its own: booleans ``(...)``.

    Examples
    --------
    >>> discs_free_each(np.array([[0.0, 0.0], [2.9, 0.0]]), 0.3, (), (-3.0, 3.0, -3.0, 3.0))
    array([ True, False])
    """
    x, y = np.asarray(points[..., 0], float), np.asarray(points[..., 1], float)
    if workspace is None:
        ok = np.ones(np.shape(x), dtype=bool)
    else:
        x0, x1, y0, y1 = workspace
        ok = (x >= x0 + radius) & (x <= x1 - radius) & (y >= y0 + radius) & (y <= y1 - radius)
    for o in as_obstacles(obstacles):
        ok &= _disc_clear(x, y, radius, o)
    return ok


@dataclass(frozen=True)
class Shapes:
    """The shapes a planner tests: the robot's footprint and the box, rectangles in R.

    Parameters
    ----------
    robot_centre, robot_half : tuple of float
        The robot's footprint: centre ``(x, y)`` in R (the wheel axis is R's origin) and
        half sizes along R's x and y, metres.
    box_centre, box_half : tuple of float
        The box on the bumper: its centre ``(d_ro, y_o)`` in R and half sizes along R's x
        and y (half the depth and half the width seen from the pushed face), metres.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> f = footprint_of(PAPER_PUSH)
    >>> np.round(f.robot_centre, 4).tolist(), f.robot_half, round(f.robot_reach, 4)
    ([0.0075, 0.0], (0.4925, 0.335), 0.6019)
    """

    robot_centre: tuple[float, float]
    robot_half: tuple[float, float]
    box_centre: tuple[float, float]
    box_half: tuple[float, float]

    @property
    def robot_reach(self) -> float:
        """The farthest corner of the robot's footprint from its wheel axis, metres."""
        (cx, cy), (hx, hy) = self.robot_centre, self.robot_half
        return float(np.hypot(abs(cx) + hx, abs(cy) + hy))

    @property
    def box_reach(self) -> float:
        """The farthest corner of the box from the wheel axis, metres."""
        (cx, cy), (hx, hy) = self.box_centre, self.box_half
        return float(np.hypot(abs(cx) + hx, abs(cy) + hy))

    @property
    def box_radius(self) -> float:
        """Half the box's diagonal: its corners' distance from its centre, metres."""
        return float(np.hypot(*self.box_half))


def footprint_of(push: Any, robot: Any = None) -> Shapes:
    """The :class:`Shapes` of a push and a robot: the footprint and the box in R.

    Parameters
    ----------
    push : PushConfiguration
        One push with its footprint (``depth``, ``width``): the box, centred at
        ``(d_ro, y_o)`` in R; its face on the bumper line ``d_ro - depth / 2``.
    robot : optional
        The robot's footprint in R: an object with a ``footprint`` attribute (a
        ``Robot``), or four numbers ``(x, y, half_x, half_y)`` (its centre and half
        sizes in R), or a :class:`~motioncone.sim.RobotBody` rectangle (behind the bumper
        line). Default: the Husky's body (:data:`~motioncone.cases.HUSKY_BODY`, 0.985 m
        behind the bumper line, 0.67 m wide).

    Raises
    ------
    ValueError
        For a push without its footprint or a robot footprint that is not four finite
        numbers with half sizes > 0.
    """
    from ..cases import HUSKY_BODY
    from .collision import body_rectangle

    if getattr(push, "depth", None) is None or getattr(push, "width", None) is None:
        raise ValueError(f"push must have its footprint (depth and width) for the "
                         f"collision tests, got {push!r}")
    depth, width = float(push.depth), float(push.width)
    d_ro, y_o = float(push.d_ro), float(push.y_o)
    if robot is None:
        robot = HUSKY_BODY
    if getattr(robot, "kind", None) == "rectangle":
        centre, half = body_rectangle(robot, d_ro - 0.5 * depth)
        values = np.concatenate([centre, half])
    else:
        given = getattr(robot, "footprint", robot)
        try:
            values = np.concatenate([np.ravel(np.asarray(v, float)) for v in given]) \
                if isinstance(given, (tuple, list)) else np.ravel(np.asarray(given, float))
        except (TypeError, ValueError):
            values = np.array([])
    if values.shape != (4,) or not np.isfinite(values).all() or not (values[2:] > 0).all():
        raise ValueError(f"robot must give its footprint as (x, y, half_x, half_y) in R, "
                         f"metres, half sizes > 0, got {robot!r}")
    return Shapes((float(values[0]), float(values[1])), (float(values[2]),
                                                            float(values[3])),
                     (d_ro, y_o), (0.5 * depth, 0.5 * width))


def poses_free(poses: ArrayLike, footprint: Shapes, obstacles: Sequence[Any],
               workspace: Workspace | None, clearance: float = 0.0,
               box: bool = True) -> BoolArray:
    """Whether the robot's footprint (and the box) at each robot pose is free: ``(...)``.

    Exact: each rectangle at the pose's heading inside the workspace and ``clearance``
    (metres) from every ellipse (conservative by at most 1e-9 m) and polygon.

    Parameters
    ----------
    poses : array_like, shape (..., 3)
        Robot poses ``(x, y, theta)`` in W.
    footprint : Shapes
        The rectangles in R.
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle
        The obstacles.
    workspace : tuple or None
        ``(x_min, x_max, y_min, y_max)``; None: no walls.
    clearance : float, optional
        Metres >= 0 each rectangle keeps from obstacles and walls (default 0).
    box : bool, optional
        Test the box too (default True).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> f = footprint_of(PAPER_PUSH)
    >>> e = [EllipticalObstacle(0, 0, 0.5, 0.15)]
    >>> poses_free([[0.7707, 0.5233, -np.pi / 2], [0.0, 1.5, 0.0]], f, e, None).tolist()
    [False, True]
    """
    from .collision import centres_from_poses

    p = np.asarray(poses, float)
    ells, polys = split_obstacles(obstacles)
    ok = np.ones(p.shape[:-1], dtype=bool)
    bodies = [(footprint.robot_centre, footprint.robot_half)]
    if box:
        bodies.append((footprint.box_centre, footprint.box_half))
    for centre_R, half in bodies:
        centres = centres_from_poses(p, centre_R)
        if workspace is not None:
            ok &= rectangles_inside_workspace(centres, p[..., 2], half, workspace, clearance)
        if ells:
            ok &= rectangles_clear_of_ellipses(centres, p[..., 2], half, ells, clearance)
        if polys:
            ok &= rectangles_clear_of_polygons(centres, p[..., 2], half, polys, clearance)
    return ok


def _symmetry(goal_symmetry: Any) -> int:
    """How many headings a goal heading stands for: 1, 2 or 4, checked."""
    if goal_symmetry not in GOAL_SYMMETRIES:
        raise ValueError(f"goal_symmetry must be None, 'pi' or 'half_pi', got "
                         f"{goal_symmetry!r}")
    return {None: 1, "pi": 2, "half_pi": 4}[goal_symmetry]


def goal_headings(theta: float, goal_symmetry: str | None = None) -> FloatArray:
    """The box headings a goal heading stands for under ``goal_symmetry``.

    Examples
    --------
    Each in ``[-pi, pi)``, the given one first.

    >>> goal_headings(0.5, "pi").round(4).tolist()
    [0.5, -2.6416]
    """
    n = _symmetry(goal_symmetry)
    return np.asarray(wrap_angle(float(theta) + 2.0 * np.pi / n * np.arange(n)), dtype=float)


def heading_error(theta: ArrayLike, goal_theta: float,
                  goal_symmetry: str | None = None) -> FloatArray:
    """``|theta - goal_theta|`` wrapped, modulo the symmetry: radians in ``[0, pi]``.

    Parameters
    ----------
    theta : array_like
        The box's headings, radians.
    goal_theta : float
        The goal heading, radians.
    goal_symmetry : None, "pi" or "half_pi"
        None: the heading as given; ``"pi"``: modulo pi (a box whose opposite faces are
        alike); ``"half_pi"``: modulo pi / 2 (a square box).

    Examples
    --------
    >>> float(heading_error(np.pi - 0.1, 0.0, "pi")).__round__(4)
    0.1
    >>> float(heading_error(np.pi - 0.1, 0.0)).__round__(4)
    3.0416
    """
    n = _symmetry(goal_symmetry)
    d = np.asarray(theta, float) - float(goal_theta)
    return np.abs(wrap_angle(n * d)) / n
