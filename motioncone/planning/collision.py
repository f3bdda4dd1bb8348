r"""Collision tests of the true shapes: rectangles against ellipses, polygons and walls (NumPy).

The robot's footprint and the box are oriented rectangles, given by their centres
``(..., 2)`` in W, headings ``(...)`` (radians, counter-clockwise from W's x axis) and
half sizes ``(..., 2)`` (half the extent along the rectangle's own x, then y, metres),
broadcast together: one call tests thousands of poses. Obstacles are ellipses (any object
with the attributes ``x, y, a, b, theta`` of
:class:`~motioncone.planning.EllipticalObstacle`) and convex polygons
(:class:`ConvexPolygon`); the workspace is the axis-aligned rectangle
``(x_min, x_max, y_min, y_max)``.

A rectangle is *clear* of an obstacle at clearance ``c >= 0`` when their interiors are
disjoint and their distance is at least ``c`` (so at ``c = 0`` a rectangle that only
touches is clear); it is *inside* the workspace at margin ``c`` when every corner is at
least ``c`` from every wall.

How exact each test is:

* **Polygons**: exact. The separating-axis test over the rectangle's two axes and the
  polygon's edge normals decides overlap; for convex polygons in the plane its largest gap
  is also the signed distance when they overlap (minus the penetration depth), and when
  they are apart the distance is the least of the corner-to-edge and vertex-to-rectangle
  distances.
* **Ellipses**: overlap is exact: the affine map
  :math:`z = \mathrm{diag}(1/a, 1/b) R(-\theta)(p - p_E)` takes the ellipse to the unit
  disc and the rectangle to a parallelogram, and they overlap when the origin is closer
  than 1 to it. The distance, when apart, is the least of (i) the gap along an edge
  normal :math:`n`, :math:`n \cdot (p_E - p_R) - h - \sqrt{n^T A n}`
  (:math:`A = R\,\mathrm{diag}(a^2, b^2) R^T`), where the ellipse's nearest point to that
  edge's line falls on the edge, and (ii) each corner's distance to the ellipse. A
  corner's distance comes from Eberly's equation
  :math:`(a y_0 / (t + a^2))^2 + (b y_1 / (t + b^2))^2 = 1` solved by Newton's method
  from a point left of the root (the function is convex and decreasing, so the iterates
  rise monotonically to it); each iterate gives a separating direction, hence a lower
  bound on the distance, and a point of the ellipse, hence an upper bound, and the
  iteration stops when they are :data:`ELLIPSE_DISTANCE_TOL` apart. The distance
  reported is the lower bound: never more than the true distance, and less by at most
  :data:`ELLIPSE_DISTANCE_TOL` (1e-9 m). The clearance test is therefore conservative
  with an excess of at most 1e-9 m.
* **Workspace**: exact (the corners against the walls moved in by ``c``).

Examples
--------
The paper's Husky (its body 0.985 m behind the bumper line 0.50 m ahead of the wheel
axis, 0.67 m wide) and its box at one robot pose, against an ellipse:

>>> import numpy as np
>>> from motioncone.planning import EllipticalObstacle
>>> pose = np.array([0.7707, 0.5233, -np.pi / 2])
>>> centre_R, half = np.array([0.0075, 0.0]), np.array([0.4925, 0.335])
>>> centre = centres_from_poses(pose, centre_R)
>>> ellipse = EllipticalObstacle(0.0, 0.0, 0.5, 0.15)
>>> bool(rectangles_clear_of_ellipses(centre, pose[2], half, [ellipse]))
False
>>> box = centres_from_poses(pose, [0.66, 0.0])
>>> rectangle_ellipse_distances(box, pose[2], [0.16, 0.24], [ellipse]).round(4).tolist()
[0.0307]
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array

__all__ = [
    "ELLIPSE_DISTANCE_TOL",
    "ConvexPolygon",
    "body_rectangle",
    "centres_from_poses",
    "rectangle_corners",
    "rectangle_ellipse_distances",
    "rectangle_polygon_distances",
    "rectangle_workspace_margins",
    "rectangles_clear_of_ellipses",
    "rectangles_clear_of_polygons",
    "rectangles_inside_workspace",
]

BoolArray = NDArray[np.bool_]
#: The next corner of each of a rectangle's four.
_NEXT = np.array([1, 2, 3, 0])
#: Metres: a corner's distance to an ellipse is reported no more than this below the true
#: distance (and never above it).
ELLIPSE_DISTANCE_TOL = 1e-9
#: Newton steps after which a corner's distance stops improving (its lower bound stays
#: valid: the test stays conservative). Measured: 12 reach 1e-9 m on ellipses 1000:1.
ELLIPSE_MAX_STEPS = 60
#: Relative rounding below which an edge's gap to an ellipse counts as touching.
ROUNDING = 1e-12
#: Turning, radians, by which a polygon's exterior angles may miss one full turn.
TURN_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class ConvexPolygon:
    """A convex polygon in W: vertices counter-clockwise, checked.

    Parameters
    ----------
    vertices : array_like, shape (m, 2)
        The corners in W, metres, counter-clockwise, m >= 3, finite, no two consecutive
        ones equal. Collinear vertices are allowed.

    Raises
    ------
    ValueError
        For vertices that are not finite, not of shape (m, 2) with m >= 3, repeat, turn
        clockwise or do not make a convex polygon.

    Examples
    --------
    >>> ConvexPolygon([[0, 0], [1, 0], [0, 1]]).offsets.round(4).tolist()
    [0.0, 0.7071, 0.0]
    >>> ConvexPolygon([[0, 0], [0, 1], [1, 0]])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: vertices must be counter-clockwise, got clockwise ones ...
    """

    vertices: FloatArray
    _normals: FloatArray = field(init=False, repr=False)
    _offsets: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        v = as_float_array("vertices", self.vertices, meaning="metres")
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ValueError(f"vertices must have shape (m, 2) with m >= 3, got shape "
                             f"{v.shape}: {self.vertices!r}")
        edges = np.roll(v, -1, axis=0) - v
        length = np.hypot(edges[:, 0], edges[:, 1])
        scale = max(float(np.abs(v).max()), 1.0)
        if np.any(length <= 1e-12 * scale):
            raise ValueError(f"vertices must not repeat (consecutive vertices "
                             f"{int(np.argmin(length))} and the next are equal): "
                             f"{v.tolist()}")
        nxt = np.roll(edges, -1, axis=0)
        cross = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
        turn = np.arctan2(cross, np.sum(edges * nxt, axis=1))
        x, y = v[:, 0], v[:, 1]
        area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        if abs(area) <= 1e-12 * scale * scale:
            raise ValueError(f"vertices must enclose an area, got vertices on one line: "
                             f"{v.tolist()}")
        if np.all(cross <= 1e-12 * length * np.roll(length, -1)):
            raise ValueError(f"vertices must be counter-clockwise, got clockwise ones "
                             f"(reverse their order): {v.tolist()}")
        if np.any(turn < -TURN_TOL) or abs(turn.sum() - 2 * np.pi) > 1e-6:
            raise ValueError(f"vertices must make a convex polygon counter-clockwise (every "
                             f"turn left, one turn in all), got {v.tolist()}")
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1) / length[:, None]
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        normals.setflags(write=False)
        offsets = np.sum(normals * v, axis=1)
        offsets.setflags(write=False)
        object.__setattr__(self, "_normals", normals)
        object.__setattr__(self, "_offsets", offsets)

    @property
    def normals(self) -> FloatArray:
        """Unit outward normals, (m, 2): row ``i`` of the edge from vertex ``i`` to ``i + 1``."""
        return self._normals

    @property
    def offsets(self) -> FloatArray:
        """``normals[i] @ vertices[i]``, (m,): the polygon is ``normals @ p <= offsets``."""
        return self._offsets

    def __repr__(self) -> str:
        return f"ConvexPolygon({self.vertices.tolist()!r})"


def _floats(name: str, value: ArrayLike, *, lower: float | None = None,
            meaning: str = "") -> FloatArray:
    """``as_float_array`` at a fraction of its cost when the values are good."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        a = None
    if (a is None or a.size == 0 or not np.isfinite(a).all()
            or (lower is not None and not (a >= lower).all())):
        return as_float_array(name, value, lower=lower, meaning=meaning)
    return a


class _Rects(NamedTuple):
    """Rectangles flattened to (n,) arrays, and the batch shape they came from."""

    shape: tuple[int, ...]
    cx: FloatArray
    cy: FloatArray
    cos: FloatArray
    sin: FloatArray
    hx: FloatArray
    hy: FloatArray

    def take(self, rows: NDArray[np.intp]) -> _Rects:
        return _Rects((len(rows),), *(a[rows] for a in self[1:]))


def _rects(centres: ArrayLike, headings: ArrayLike, half_sizes: ArrayLike) -> _Rects:
    c = _floats("centres", centres, meaning="metres in W")
    h = _floats("headings", headings, meaning="radians")
    s = _floats("half_sizes", half_sizes, lower=0.0, meaning="metres")
    for name, a, value in (("centres", c, centres), ("half_sizes", s, half_sizes)):
        if a.ndim == 0 or a.shape[-1] != 2:
            raise ValueError(f"{name} must have shape (..., 2), got shape {a.shape}: "
                             f"{value!r}")
    try:
        shape = tuple(np.broadcast_shapes(c.shape[:-1], h.shape, s.shape[:-1]))
    except ValueError:
        raise ValueError(f"centres (shape {c.shape}), headings (shape {h.shape}) and "
                         f"half_sizes (shape {s.shape}) do not broadcast to one batch "
                         f"(..., 2), (...), (..., 2)") from None
    n = int(np.prod(shape))
    cos, sin = np.cos(h), np.sin(h)
    cx, cy, hx, hy = c[..., 0], c[..., 1], s[..., 0], s[..., 1]
    out = [a if a.shape == shape else np.broadcast_to(a, shape)
           for a in (cx, cy, cos, sin, hx, hy)]
    return _Rects(shape, *(a.reshape(n) for a in out))


def _clearance(clearance: float) -> float:
    value = _floats("clearance", clearance, lower=0.0, meaning="metres")
    if value.ndim:
        raise ValueError(f"clearance must be one number of metres >= 0, got {clearance!r}")
    return float(value)


def _corners(r: _Rects) -> tuple[FloatArray, FloatArray]:
    """Corners x and y, (n, 4), counter-clockwise from the rear right one."""
    sx = np.array([-1.0, 1.0, 1.0, -1.0])
    sy = np.array([-1.0, -1.0, 1.0, 1.0])
    lx, ly = r.hx[:, None] * sx, r.hy[:, None] * sy
    c, s = r.cos[:, None], r.sin[:, None]
    return r.cx[:, None] + c * lx - s * ly, r.cy[:, None] + s * lx + c * ly


def rectangle_corners(centres: ArrayLike, headings: ArrayLike,
                      half_sizes: ArrayLike) -> FloatArray:
    """The corners of oriented rectangles, counter-clockwise from the rear right one.

    Parameters
    ----------
    centres : array_like, shape (..., 2)
        Centres in W, metres.
    headings : array_like, shape (...)
        Orientation of each rectangle's x axis in W, radians.
    half_sizes : array_like, shape (..., 2)
        Half extents along the rectangle's x and y, metres, >= 0.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 2)
        Corners in W: ``(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)`` in the rectangle's
        frame, in that order.

    Raises
    ------
    ValueError
        For values that are not finite, negative half sizes or shapes that do not
        broadcast.

    Examples
    --------
    >>> rectangle_corners([1.0, 0.0], np.pi / 2, [0.5, 0.25]).round(3).tolist()
    [[1.25, -0.5], [1.25, 0.5], [0.75, 0.5], [0.75, -0.5]]
    """
    r = _rects(centres, headings, half_sizes)
    x, y = _corners(r)
    return np.stack([x, y], axis=-1).reshape(*r.shape, 4, 2)


def centres_from_poses(poses: ArrayLike, offset: ArrayLike) -> FloatArray:
    """Where a point fixed in a moving frame is in W: ``p + R(theta) offset``.

    Parameters
    ----------
    poses : array_like, shape (..., 3)
        ``(x, y, theta)`` of the frame in W (e.g. the robot's poses): metres, radians.
    offset : array_like, shape (..., 2)
        The point in that frame (e.g. the footprint's centre in R, or ``(d_ro, y_o)``
        for the box's centre), metres.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        The points in W.

    Raises
    ------
    ValueError
        For values that are not finite or shapes that do not broadcast.

    Examples
    --------
    >>> centres_from_poses([1.0, 2.0, np.pi / 2], [0.5, 0.0]).round(3).tolist()
    [1.0, 2.5]
    """
    p = _floats("poses", poses, meaning="(x, y, theta) in W")
    o = _floats("offset", offset, meaning="metres")
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"poses must have shape (..., 3), got shape {p.shape}: {poses!r}")
    if o.ndim == 0 or o.shape[-1] != 2:
        raise ValueError(f"offset must have shape (..., 2), got shape {o.shape}: {offset!r}")
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    return np.stack([p[..., 0] + c * o[..., 0] - s * o[..., 1],
                     p[..., 1] + s * o[..., 0] + c * o[..., 1]], axis=-1)


def body_rectangle(body: Any, bumper_x: float) -> tuple[FloatArray, FloatArray]:
    """A rectangular robot body behind the bumper line as a centre in R and half sizes.

    Parameters
    ----------
    body : RobotBody
        A :class:`~motioncone.sim.RobotBody` of kind ``"rectangle"`` (any object with
        ``kind``, ``length``, ``width`` and ``offset``): ``length`` deep behind the bumper
        line, ``width`` across, its middle at ``y = offset`` in R.
    bumper_x : float
        x of the bumper line in R, metres (the pushed face's, ``d_ro - depth / 2``).

    Returns
    -------
    centre : numpy.ndarray, shape (2,)
        The rectangle's centre in R, metres.
    half_sizes : numpy.ndarray, shape (2,)
        ``(length / 2, width / 2)``, metres.

    Raises
    ------
    ValueError
        For a body that is not a rectangle or a ``bumper_x`` that is not finite.

    Examples
    --------
    >>> from motioncone.cases import HUSKY_BODY
    >>> centre, half = body_rectangle(HUSKY_BODY, 0.66 - 0.16)
    >>> centre.round(4).tolist(), half.round(4).tolist()
    ([0.0075, 0.0], [0.4925, 0.335])
    """
    if getattr(body, "kind", None) != "rectangle":
        raise ValueError(f"body must be a rectangle (RobotBody.rectangle), got {body!r}")
    x = as_float_array("bumper_x", bumper_x, meaning="metres in R")
    if x.ndim:
        raise ValueError(f"bumper_x must be one number of metres, got {bumper_x!r}")
    half = np.array([0.5 * float(body.length), 0.5 * float(body.width)])
    return np.array([float(x) - half[0], float(body.offset)]), half


# --- the workspace -------------------------------------------------------------------

def _workspace(workspace: ArrayLike) -> FloatArray:
    w = _floats("workspace", workspace, meaning="(x_min, x_max, y_min, y_max), metres")
    if w.shape != (4,) or not (w[0] < w[1] and w[2] < w[3]):
        raise ValueError(f"workspace must be (x_min, x_max, y_min, y_max) with x_min < "
                         f"x_max and y_min < y_max, got {workspace!r}")
    return w


def _margins(r: _Rects, w: FloatArray) -> FloatArray:
    ex = r.hx * np.abs(r.cos) + r.hy * np.abs(r.sin)
    ey = r.hx * np.abs(r.sin) + r.hy * np.abs(r.cos)
    return np.minimum(np.minimum(r.cx - ex - w[0], w[1] - r.cx - ex),
                      np.minimum(r.cy - ey - w[2], w[3] - r.cy - ey))


def rectangle_workspace_margins(centres: ArrayLike, headings: ArrayLike,
                                half_sizes: ArrayLike, workspace: ArrayLike) -> FloatArray:
    """How far each rectangle's nearest corner is inside the workspace's walls.

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    workspace : array_like, shape (4,)
        ``(x_min, x_max, y_min, y_max)`` in W, metres.

    Returns
    -------
    numpy.ndarray, shape (...)
        The least distance of a corner to a wall's line, metres: negative when a corner is
        outside. Exact.

    Raises
    ------
    ValueError
        For bad rectangles or a workspace that is not four finite increasing bounds.

    Examples
    --------
    >>> float(rectangle_workspace_margins([0.0, 0.0], np.pi / 4, [0.5, 0.5], [-1, 1, -1, 1]))
    0.2929
    """
    r = _rects(centres, headings, half_sizes)
    return _margins(r, _workspace(workspace)).reshape(r.shape)


def rectangles_inside_workspace(centres: ArrayLike, headings: ArrayLike,
                                half_sizes: ArrayLike, workspace: ArrayLike,
                                clearance: float = 0.0) -> BoolArray:
    """Whether each rectangle is inside the workspace, ``clearance`` from its walls.

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    workspace : array_like, shape (4,)
        ``(x_min, x_max, y_min, y_max)`` in W, metres.
    clearance : float, optional
        Metres >= 0 every corner keeps from every wall (default 0).

    Returns
    -------
    numpy.ndarray of bool, shape (...)
        True where every corner is inside the workspace shrunk by ``clearance``. Exact.

    Raises
    ------
    ValueError
        For bad rectangles, workspace or clearance.

    Examples
    --------
    >>> rectangles_inside_workspace([[0.0, 0.0], [0.8, 0.0]], 0.0, [0.3, 0.2],
    ...                             [-1, 1, -1, 1], clearance=0.05).tolist()
    [True, False]
    """
    r = _rects(centres, headings, half_sizes)
    c = _clearance(clearance)
    return np.asarray(_margins(r, _workspace(workspace)) >= c).reshape(r.shape)


# --- convex polygons -----------------------------------------------------------------

def _polygons(polygons: Sequence[Any]) -> list[ConvexPolygon]:
    if isinstance(polygons, ConvexPolygon) or np.ndim(polygons) == 2:
        raise ValueError("polygons must be a sequence of polygons, got one polygon: wrap "
                         "it in a list")
    out = []
    for i, p in enumerate(polygons):
        if isinstance(p, ConvexPolygon):
            out.append(p)
            continue
        try:
            out.append(ConvexPolygon(p))
        except ValueError as err:
            raise ValueError(f"polygons[{i}]: {err}") from None
    return out


class _Polygons(NamedTuple):
    """Polygons stacked, (k, M) each, so that one pass tests them all.

    Each is padded to M vertices by repeating its last vertex (zero-length edges) and its
    first edge's normal and offset (a repeated separating axis).
    """

    vx: FloatArray
    vy: FloatArray
    nx: FloatArray
    ny: FloatArray
    offsets: FloatArray
    centres: FloatArray  # (k, 2): the mean of the vertices
    radii: FloatArray  # (k,): the farthest vertex from it

    def take(self, ks: NDArray[np.intp]) -> _Polygons:
        return _Polygons(*(a[ks] for a in self))


@functools.lru_cache(maxsize=64)
def _stack(polygons: tuple[ConvexPolygon, ...]) -> _Polygons:
    m = max((len(p.vertices) for p in polygons), default=3)
    k = len(polygons)
    vx, vy, nx, ny, off = (np.empty((k, m)) for _ in range(5))
    centres, radii = np.empty((k, 2)), np.empty(k)
    for i, p in enumerate(polygons):
        v, n = p.vertices, p.normals
        last, first = np.arange(m).clip(max=len(v) - 1), np.r_[np.arange(len(v)),
                                                                np.zeros(m - len(v), int)]
        vx[i], vy[i] = v[last, 0], v[last, 1]
        nx[i], ny[i], off[i] = n[first, 0], n[first, 1], p.offsets[first]
        centres[i] = v.mean(axis=0)
        radii[i] = np.sqrt(((v - centres[i]) ** 2).sum(axis=1)).max()
    return _Polygons(vx, vy, nx, ny, off, centres, radii)


def _polygon_gaps(r: _Rects, poly: _Polygons) -> FloatArray:
    """The largest separating-axis gap of pairs, (p,): < 0 is minus the penetration depth."""
    vx, vy = poly.vx, poly.vy
    c, s = r.cos[:, None], r.sin[:, None]
    pu = vx * c + vy * s  # (p, M) along the rectangle's x
    pv = -vx * s + vy * c
    cu = r.cx * r.cos + r.cy * r.sin
    cv = -r.cx * r.sin + r.cy * r.cos
    gap_u = np.maximum(pu.min(axis=1) - cu - r.hx, cu - r.hx - pu.max(axis=1))
    gap_v = np.maximum(pv.min(axis=1) - cv - r.hy, cv - r.hy - pv.max(axis=1))
    nx, ny = poly.nx, poly.ny
    reach = r.hx[:, None] * np.abs(nx * c + ny * s) + r.hy[:, None] * np.abs(-nx * s + ny * c)
    gap_n = (r.cx[:, None] * nx + r.cy[:, None] * ny - reach - poly.offsets).max(axis=1)
    return np.asarray(np.maximum(np.maximum(gap_u, gap_v), gap_n))


def _gaps_to_one(r: _Rects, poly: _Polygons) -> FloatArray:
    """:func:`_polygon_gaps` of every rectangle to one polygon (``poly`` of one row).

    The same arithmetic, a vertex (and an edge normal) at a time: the least and largest
    of the columns taken pairwise instead of along an axis (quicker for many rectangles).
    """
    vx, vy, nx, ny, off = poly.vx[0], poly.vy[0], poly.nx[0], poly.ny[0], poly.offsets[0]
    c, s = r.cos, r.sin
    cu = r.cx * r.cos + r.cy * r.sin
    cv = -r.cx * r.sin + r.cy * r.cos
    pu_min = pu_max = vx[0] * c + vy[0] * s
    pv_min = pv_max = -vx[0] * s + vy[0] * c
    gap_n = (r.cx * nx[0] + r.cy * ny[0]
             - (r.hx * np.abs(nx[0] * c + ny[0] * s) + r.hy * np.abs(-nx[0] * s + ny[0] * c))
             - off[0])
    for j in range(1, vx.size):
        pu, pv = vx[j] * c + vy[j] * s, -vx[j] * s + vy[j] * c
        pu_min, pu_max = np.minimum(pu_min, pu), np.maximum(pu_max, pu)
        pv_min, pv_max = np.minimum(pv_min, pv), np.maximum(pv_max, pv)
        reach = r.hx * np.abs(nx[j] * c + ny[j] * s) + r.hy * np.abs(-nx[j] * s + ny[j] * c)
        gap_n = np.maximum(gap_n, r.cx * nx[j] + r.cy * ny[j] - reach - off[j])
    gap_u = np.maximum(pu_min - cu - r.hx, cu - r.hx - pu_max)
    gap_v = np.maximum(pv_min - cv - r.hy, cv - r.hy - pv_max)
    return np.asarray(np.maximum(np.maximum(gap_u, gap_v), gap_n))


#: From this many rectangles on, one polygon's gaps are found a vertex at a time.
ONE_POLYGON_COLUMNS = 128


def _point_segment_distances(px: FloatArray, py: FloatArray, ax: FloatArray, ay: FloatArray,
                             ex: FloatArray, ey: FloatArray) -> FloatArray:
    """Distances of points to segments ``a + t e``, t in [0, 1], broadcast."""
    dx, dy = px - ax, py - ay
    t = np.clip((dx * ex + dy * ey) / np.maximum(ex * ex + ey * ey, 1e-300), 0.0, 1.0)
    return np.asarray(np.hypot(dx - t * ex, dy - t * ey))


@functools.lru_cache(maxsize=16)
def _next_vertex(m: int) -> NDArray[np.intp]:
    """``1, 2, ..., m - 1, 0``: each vertex's next one round a polygon of ``m`` (read only)."""
    out = np.r_[1:m, 0]
    out.flags.writeable = False
    return out


def _polygon_distances_apart(r: _Rects, poly: _Polygons) -> FloatArray:
    """Exact distances of pairs apart, (p,)."""
    x, y = _corners(r)  # (p, 4)
    vx, vy = poly.vx, poly.vy  # (p, M)
    nxt = _next_vertex(vx.shape[1])
    ex, ey = vx[:, nxt] - vx, vy[:, nxt] - vy
    corner = _point_segment_distances(x[:, :, None], y[:, :, None], vx[:, None], vy[:, None],
                                      ex[:, None], ey[:, None]).min(axis=(1, 2))
    dx, dy = vx - r.cx[:, None], vy - r.cy[:, None]  # (p, M)
    c, s = r.cos[:, None], r.sin[:, None]
    lx = np.maximum(np.abs(dx * c + dy * s) - r.hx[:, None], 0.0)
    ly = np.maximum(np.abs(-dx * s + dy * c) - r.hy[:, None], 0.0)
    return np.asarray(np.minimum(corner, np.hypot(lx, ly).min(axis=1)))


def rectangle_polygon_distances(centres: ArrayLike, headings: ArrayLike,
                                half_sizes: ArrayLike,
                                polygons: Sequence[Any]) -> FloatArray:
    """The signed distance of each rectangle to each convex polygon (exact).

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    polygons : sequence of ConvexPolygon or of array_like (m, 2)
        The polygons (vertices counter-clockwise).

    Returns
    -------
    numpy.ndarray, shape (..., len(polygons))
        Metres: the distance when apart, 0 when touching, minus the penetration depth
        (the shortest translation that separates them) when they overlap.

    Raises
    ------
    ValueError
        For bad rectangles or a polygon that is not convex and counter-clockwise.

    Examples
    --------
    >>> square = [[1, -1], [3, -1], [3, 1], [1, 1]]
    >>> rectangle_polygon_distances([[0, 0], [1.5, 0]], 0.0, [0.5, 0.5],
    ...                             [square]).round(3).tolist()
    [[0.5], [-1.0]]
    """
    r = _rects(centres, headings, half_sizes)
    polys = _stack(tuple(_polygons(polygons)))
    n, k = r.cx.size, len(polys.radii)
    rows, ks = np.repeat(np.arange(n), k), np.tile(np.arange(k), n)
    sub, pairs = r.take(rows), polys.take(ks)
    gap = _polygon_gaps(sub, pairs)
    apart = np.flatnonzero(gap > 0.0)
    gap[apart] = _polygon_distances_apart(sub.take(apart), pairs.take(apart))
    return gap.reshape(*r.shape, k)


def rectangles_clear_of_polygons(centres: ArrayLike, headings: ArrayLike,
                                 half_sizes: ArrayLike, polygons: Sequence[Any],
                                 clearance: float = 0.0) -> BoolArray:
    """Whether each rectangle keeps ``clearance`` from every convex polygon (exact).

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    polygons : sequence of ConvexPolygon or of array_like (m, 2)
        The obstacles (vertices counter-clockwise).
    clearance : float, optional
        Metres >= 0 (default 0: touching is clear, overlapping is not).

    Returns
    -------
    numpy.ndarray of bool, shape (...)
        True where the rectangle's distance to every polygon is at least ``clearance``
        and it overlaps none.

    Raises
    ------
    ValueError
        For bad rectangles, polygons or clearance.

    Examples
    --------
    >>> square = [[1, -1], [3, -1], [3, 1], [1, 1]]
    >>> rectangles_clear_of_polygons([[0, 0], [0, 0]], [0.0, np.pi / 4], [0.5, 0.5],
    ...                              [square], clearance=0.4).tolist()
    [True, False]
    """
    r = _rects(centres, headings, half_sizes)
    c = _clearance(clearance)
    polys = _stack(tuple(_polygons(polygons)))
    ok = np.ones(r.cx.size, dtype=bool)
    # pairs whose bounding discs come within c
    reach = np.sqrt(r.hx * r.hx + r.hy * r.hy)[:, None] + (polys.radii + c)
    dx, dy = polys.centres[:, 0] - r.cx[:, None], polys.centres[:, 1] - r.cy[:, None]
    rows, ks = np.nonzero(dx * dx + dy * dy < reach * reach)
    sub, pairs = r.take(rows), polys.take(ks)
    gap = _polygon_gaps(sub, pairs)
    check = np.flatnonzero((gap >= 0.0) & (gap < c))  # apart, nearer than c?
    gap[check] = _polygon_distances_apart(sub.take(check), pairs.take(check))
    ok[rows[gap < c]] = False
    return ok.reshape(r.shape)


def clear_of_polygon_rows(cx: FloatArray, cy: FloatArray, cos: FloatArray, sin: FloatArray,
                          half: tuple[float, float], polygon: ConvexPolygon,
                          clearance: float) -> BoolArray:
    """:func:`rectangles_clear_of_polygons` of rectangles against one polygon (kernel).

    The rectangles are given as flat arrays ``(n,)`` of centres and of the cosine and
    sine of their headings, all of half sizes ``half``; nothing is checked. The same
    arithmetic as :func:`rectangles_clear_of_polygons` (the same verdicts), without its
    checks and copies: for the many small tests of one robot's footprint against one box.

    Examples
    --------
    >>> square = ConvexPolygon([[1, -1], [3, -1], [3, 1], [1, 1]])
    >>> h = np.array([0.0, np.pi / 4])
    >>> clear_of_polygon_rows(np.zeros(2), np.zeros(2), np.cos(h), np.sin(h), (0.5, 0.5),
    ...                       square, 0.4).tolist()
    [True, False]
    """
    poly = _stack((polygon,))
    ok = np.ones(cx.size, dtype=bool)
    hx, hy = float(half[0]), float(half[1])
    reach = np.sqrt(hx * hx + hy * hy) + (poly.radii[0] + clearance)
    dx, dy = poly.centres[0, 0] - cx, poly.centres[0, 1] - cy
    rows = np.flatnonzero(dx * dx + dy * dy < reach * reach)
    if rows.size == 0:
        return ok
    n = rows.size
    sub = _Rects((n,), cx[rows], cy[rows], cos[rows], sin[rows], np.full(n, hx),
                 np.full(n, hy))
    # the polygon's (1, M) rows broadcast over the pairs, or a vertex at a time
    gap = (_gaps_to_one if n >= ONE_POLYGON_COLUMNS else _polygon_gaps)(sub, poly)
    check = np.flatnonzero((gap >= 0.0) & (gap < clearance))  # apart, nearer than it?
    gap[check] = _polygon_distances_apart(sub.take(check), poly)
    ok[rows[gap < clearance]] = False
    return ok


# --- ellipses ------------------------------------------------------------------------

def _ellipses(obstacles: Sequence[Any]) -> FloatArray:
    """(k, 5) rows ``x, y, a, b, theta``, checked."""
    if hasattr(obstacles, "a"):
        raise ValueError("obstacles must be a sequence of ellipses, got one ellipse: wrap "
                         "it in a list")
    names = ("x", "y", "a", "b", "theta")
    try:
        rows = np.array([[float(getattr(o, n)) for n in names] for o in obstacles],
                        dtype=float).reshape(-1, 5)
        good = bool(np.isfinite(rows).all() and (rows[:, 2:4] > 0.0).all())
    except (AttributeError, TypeError, ValueError):
        good = False
    if good:
        return rows
    for i, o in enumerate(obstacles):  # say which one is bad
        if not all(hasattr(o, n) for n in names):
            raise ValueError(f"obstacles[{i}] must have x, y, a, b, theta (an "
                             f"EllipticalObstacle), got {o!r}")
        for n in names:
            size = n in ("a", "b")
            as_float_array(f"obstacles[{i}].{n}", getattr(o, n), lower=0.0 if size else None,
                           strict=size, meaning="metres" if n != "theta" else "radians")
    raise ValueError(f"obstacles must be ellipses with finite x, y, theta and a, b > 0, got "
                     f"{obstacles!r}")


# The ellipse kernels work on pairs: rectangle ``i`` (rows of ``r``) and ellipse ``i``
# (columns of ``e``, shape (5, p): x, y, a, b, theta).

def _ellipse_frame(r: _Rects, e: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Corners (p, 4) in the ellipse's own frame (centre at 0, axes along a and b)."""
    x, y = _corners(r)
    c, s = np.cos(e[4])[:, None], np.sin(e[4])[:, None]
    dx, dy = x - e[0][:, None], y - e[1][:, None]
    return dx * c + dy * s, -dx * s + dy * c


def _ellipse_overlaps(qx: FloatArray, qy: FloatArray, a: FloatArray,
                      b: FloatArray) -> BoolArray:
    """Whether parallelograms (corners (p, 4) in the ellipse's frame) overlap it (exact)."""
    zx, zy = qx / a[:, None], qy / b[:, None]  # the ellipse is the unit disc here
    ex, ey = zx[:, _NEXT] - zx, zy[:, _NEXT] - zy
    inside = np.all(ex * -zy - ey * -zx > 0.0, axis=1)
    near = _point_segment_distances(0.0 * zx, 0.0 * zy, zx, zy, ex, ey).min(axis=1) < 1.0
    return np.asarray(inside | near)


def point_ellipse_distances(qx: FloatArray, qy: FloatArray, a: FloatArray, b: FloatArray,
                             tol: float = ELLIPSE_DISTANCE_TOL,
                             decide: float | None = None) -> FloatArray:
    """Lower bounds, within ``tol`` of the truth, of the distance of outside points.

    With ``decide``, a point stops once its bounds are on one side of ``decide``: its
    lower bound then says on which (``>= decide`` or, being below the upper, ``<``).
    """
    shape = np.shape(qx)
    y0, y1 = np.abs(qx).ravel(), np.abs(qy).ravel()
    if len(shape) == 2:  # (p, k): each a and b for its row's k points
        a, b = np.repeat(a, shape[1]), np.repeat(b, shape[1])
    else:
        a = np.broadcast_to(a[:, None], shape).ravel()
        b = np.broadcast_to(b[:, None], shape).ravel()
    a2, b2 = a * a, b * b
    t = np.maximum(0.0, np.maximum(a * y0 - a2, b * y1 - b2))
    low = np.empty_like(y0)
    rows = np.arange(y0.size)  # where the points still iterating go in ``low``
    for _ in range(ELLIPSE_MAX_STEPS):
        ta, tb = t + a2, t + b2
        u0, u1 = y0 / ta, y1 / tb  # the normal at x(t)
        norm = np.sqrt(u0 * u0 + u1 * u1)
        u0, u1 = u0 / norm, u1 / norm
        lower = u0 * y0 + u1 * y1 - np.sqrt((a * u0) ** 2 + (b * u1) ** 2)
        x0, x1 = a2 * y0 / ta, b2 * y1 / tb
        scale = np.sqrt((x0 / a) ** 2 + (x1 / b) ** 2)  # x(t) onto the ellipse: an upper
        upper = np.hypot(y0 - x0 / scale, y1 - x1 / scale)  # bound
        low[rows] = lower
        going = upper - lower > tol
        if decide is not None:
            going &= (lower < decide) & (upper >= decide)
        if not going.any():
            break
        rows, t, y0, y1 = rows[going], t[going], y0[going], y1[going]
        a, b, a2, b2 = a[going], b[going], a2[going], b2[going]
        p, q = a * y0 / (t + a2), b * y1 / (t + b2)
        f = p * p + q * q - 1.0
        df = -2.0 * (p * p / (t + a2) + q * q / (t + b2))
        t = t - f / df
    return low.reshape(shape)


def _ellipse_distances(r: _Rects, e: FloatArray) -> tuple[BoolArray, FloatArray]:
    """Overlap (exact) and distance lower bounds (0 on overlap) to one ellipse, (n,)."""
    qx, qy = _ellipse_frame(r, e)
    overlap = _ellipse_overlaps(qx, qy, e[2], e[3])
    dist = np.zeros(r.cx.size)
    apart = np.flatnonzero(~overlap)
    dist[apart] = _ellipse_distances_apart(r.take(apart), e[:, apart], qx[apart], qy[apart])
    return overlap, dist


def _ellipse_distances_apart(r: _Rects, e: FloatArray, qx: FloatArray, qy: FloatArray,
                             decide: float | None = None) -> FloatArray:
    """Distance lower bounds of rectangles apart from the ellipse (corners ``qx, qy``).

    With ``decide``, only whether each is ``>= decide`` is exact (quicker).
    """
    gap, edge = _edge_terms(r, e)
    corner = point_ellipse_distances(qx, qy, e[2], e[3], decide=decide).min(axis=1)
    # every candidate is an upper bound but the corners' (lower, within tol): the least
    # is within tol below the distance; the gap is a lower bound as well
    return np.asarray(np.maximum(np.maximum(np.minimum(corner, edge), gap), 0.0))


def _axis_gaps(r: _Rects, e: FloatArray) -> FloatArray:
    """The separating gap along the rectangle's axes: a lower bound on the distance."""
    ce, se = np.cos(e[4]), np.sin(e[4])
    dx, dy = e[0] - r.cx, e[1] - r.cy
    ca, sa = r.cos * ce + r.sin * se, r.sin * ce - r.cos * se  # heading less theta
    support_u = np.sqrt((e[2] * ca) ** 2 + (e[3] * sa) ** 2)
    support_v = np.sqrt((e[2] * sa) ** 2 + (e[3] * ca) ** 2)
    gap_u = np.abs(r.cos * dx + r.sin * dy) - r.hx - support_u
    gap_v = np.abs(-r.sin * dx + r.cos * dy) - r.hy - support_v
    return np.asarray(np.maximum(gap_u, gap_v))


def _edge_terms(r: _Rects, e: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The rectangle's axes' gap to the ellipse and its edges' candidate distances.

    The first is the separating gap along the rectangle's axes (a lower bound on the
    distance); the second the least gap of an edge whose line's nearest ellipse point
    falls on the edge (the distance, when the nearest point of the rectangle is inside an
    edge; +inf if none).
    """
    ce, se = np.cos(e[4]), np.sin(e[4])
    dx, dy = e[0] - r.cx, e[1] - r.cy
    lower = np.full(r.cx.size, -np.inf)
    best = np.full(r.cx.size, np.inf)
    for nx, ny, h, h_side in ((r.cos, r.sin, r.hx, r.hy), (-r.sin, r.cos, r.hy, r.hx)):
        along = nx * dx + ny * dy
        sign = np.where(along >= 0.0, 1.0, -1.0)
        nx, ny = sign * nx, sign * ny  # the edge normal facing the ellipse
        na, nb = nx * ce + ny * se, -nx * se + ny * ce  # in the ellipse's frame
        support = np.hypot(e[2] * na, e[3] * nb)
        gap = np.abs(along) - h - support
        # the ellipse's point nearest that edge's line, relative to the rectangle's centre
        px = dx - (e[2] ** 2 * na * ce - e[3] ** 2 * nb * se) / support
        py = dy - (e[2] ** 2 * na * se + e[3] ** 2 * nb * ce) / support
        side = np.abs(-ny * px + nx * py)  # along the edge
        # a gap rounded below 0 (touching) still counts, as 0
        slack = ROUNDING * (np.abs(along) + h + support)
        valid = (gap >= -slack) & (side <= h_side * (1.0 + ROUNDING) + slack)
        best = np.where(valid, np.minimum(best, np.maximum(gap, 0.0)), best)
        lower = np.maximum(lower, gap)
    return lower, best


def rectangle_ellipse_distances(centres: ArrayLike, headings: ArrayLike,
                                half_sizes: ArrayLike, obstacles: Sequence[Any]) -> FloatArray:
    """The distance of each rectangle to each ellipse (0 where they overlap).

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    obstacles : sequence of EllipticalObstacle
        Ellipses: objects with ``x, y, a, b, theta`` (metres, radians; a, b > 0).

    Returns
    -------
    numpy.ndarray, shape (..., len(obstacles))
        Metres, >= 0: at most :data:`ELLIPSE_DISTANCE_TOL` below the true distance and
        never above it; 0 exactly where the interiors overlap (decided exactly).

    Raises
    ------
    ValueError
        For bad rectangles or an obstacle without finite x, y, theta and a, b > 0.

    Examples
    --------
    >>> from motioncone.planning import EllipticalObstacle
    >>> ring = [EllipticalObstacle(2.0, 0.0, 1.0, 0.5)]
    >>> rectangle_ellipse_distances([[0.0, 0.0], [2.0, 1.0]], 0.0, [0.5, 0.25],
    ...                             ring).round(6).tolist()
    [[0.5], [0.25]]
    """
    r = _rects(centres, headings, half_sizes)
    ells = _ellipses(obstacles)
    n, k = r.cx.size, len(ells)
    rows = np.repeat(np.arange(n), k)
    dist = _ellipse_distances(r.take(rows), ells[np.tile(np.arange(k), n)].T)[1]
    return dist.reshape(*r.shape, k)


def rectangles_clear_of_ellipses(centres: ArrayLike, headings: ArrayLike,
                                 half_sizes: ArrayLike, obstacles: Sequence[Any],
                                 clearance: float = 0.0) -> BoolArray:
    """Whether each rectangle keeps ``clearance`` from every ellipse.

    Overlap is decided exactly; the clearance is conservative by at most
    :data:`ELLIPSE_DISTANCE_TOL` (a rectangle whose distance is within 1e-9 m above
    ``clearance`` may be called not clear; one nearer never is called clear).

    Parameters
    ----------
    centres, headings, half_sizes : array_like
        The rectangles, as in :func:`rectangle_corners`.
    obstacles : sequence of EllipticalObstacle
        Ellipses: objects with ``x, y, a, b, theta`` (metres, radians; a, b > 0).
    clearance : float, optional
        Metres >= 0 (default 0: touching is clear, overlapping is not).

    Returns
    -------
    numpy.ndarray of bool, shape (...)
        True where the rectangle overlaps no ellipse and is at least ``clearance`` from
        each.

    Raises
    ------
    ValueError
        For bad rectangles, obstacles or clearance.

    Examples
    --------
    >>> from motioncone.planning import EllipticalObstacle
    >>> ring = [EllipticalObstacle(2.0, 0.0, 1.0, 0.5)]
    >>> rectangles_clear_of_ellipses([[0.0, 0.0], [0.0, 0.0]], [0.0, np.pi / 2],
    ...                              [0.5, 0.25], ring, clearance=0.6).tolist()
    [False, True]
    """
    r = _rects(centres, headings, half_sizes)
    return _clear_of_ellipses(r, _ellipses(obstacles), _clearance(clearance)).reshape(r.shape)


def ellipse_rows(obstacles: Sequence[Any]) -> FloatArray:
    """The ellipses as rows ``(k, 5)`` ``x, y, a, b, theta``, checked (kernel)."""
    return _ellipses(obstacles)


def clear_of_ellipse_rows(cx: FloatArray, cy: FloatArray, cos: FloatArray, sin: FloatArray,
                          hx: FloatArray, hy: FloatArray, ellipses: FloatArray,
                          clearance: float) -> BoolArray:
    """:func:`rectangles_clear_of_ellipses` of checked inputs (kernel).

    The rectangles as flat ``(n,)`` arrays: centres, the cosine and sine of their
    headings and half sizes; ``ellipses`` as :func:`ellipse_rows` gives them; the same
    test, without the checks and conversions of the inputs.
    """
    return _clear_of_ellipses(_Rects((cx.size,), cx, cy, cos, sin, hx, hy), ellipses,
                              clearance)


def _clear_of_ellipses(r: _Rects, ells: FloatArray, c: float) -> BoolArray:
    """Whether each rectangle of ``r`` keeps ``c`` from every ellipse row: ``(n,)``."""
    ok = np.ones(r.cx.size, dtype=bool)
    if not len(ells):
        return ok
    # pairs whose bounding discs come within c, then those the axes do not separate by c
    reach = np.sqrt(r.hx * r.hx + r.hy * r.hy)[:, None] + (ells[:, 2:4].max(axis=1) + c)
    dx, dy = ells[:, 0] - r.cx[:, None], ells[:, 1] - r.cy[:, None]
    rows, ks = np.nonzero(dx * dx + dy * dy < reach * reach)
    sub, e = r.take(rows), ells[ks].T
    keep = np.flatnonzero(_axis_gaps(sub, e) < c)
    if keep.size < rows.size:  # (every pair kept: no copies)
        rows, sub, e = rows[keep], sub.take(keep), e[:, keep]
    qx, qy = _ellipse_frame(sub, e)
    free = ~_ellipse_overlaps(qx, qy, e[2], e[3])
    if c > 0.0:
        if free.all():
            free = _apart_by(sub, e, qx, qy, c)
        else:
            near = np.flatnonzero(free)
            free[near] = _apart_by(sub.take(near), e[:, near], qx[near], qy[near], c)
    ok[rows[~free]] = False
    return ok


def _apart_by(r: _Rects, e: FloatArray, qx: FloatArray, qy: FloatArray, c: float) -> BoolArray:
    """Whether :func:`_ellipse_distances_apart` (``decide=c``) of each pair is ``>= c``.

    That distance is ``max(min(corner, edge), gap, 0)``: at least ``c > 0`` where the
    axes' gap is, else where both the edges' and the corners' distances are; the corners
    (Newton's iterations) are found only for the pairs that the first two leave open.
    """
    gap, edge = _edge_terms(r, e)
    out = gap >= c
    todo = np.flatnonzero(~out & (edge >= c))
    if todo.size:
        out[todo] = point_ellipse_distances(qx[todo], qy[todo], e[2, todo], e[3, todo],
                                            decide=c).min(axis=1) >= c
    return out
