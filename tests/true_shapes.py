"""An independent check of planned motions against the true shapes, with shapely 2 (GEOS).

The robot's footprint and the box are built as shapely polygons from their corners at each
sampled pose; an ellipse as the polygon of 512 sides circumscribing it (it contains the
ellipse, so "no overlap with the polygon" implies "no overlap with the ellipse"), a convex
polygon as itself, the workspace as its rectangle. Nothing here calls the planner's own
collision tests.
"""

from __future__ import annotations

import numpy as np
import shapely
from shapely.geometry import Polygon

SIDES = 512


def densified(poses, step=0.005, turn=0.005):
    """The poses with poses between neighbours (linear in x, y, theta): no step above
    ``step`` metres or ``turn`` radians."""
    d = np.diff(poses, axis=0)
    n = np.maximum(1, np.ceil(np.maximum(np.hypot(d[:, 0], d[:, 1]) / step,
                                         np.abs(d[:, 2]) / turn)).astype(int))
    out = [poses[i] + np.linspace(0, 1, k, endpoint=False)[:, None] * d[i]
           for i, k in enumerate(n)]
    return np.vstack([*out, poses[-1:]])


def ellipse_polygon(x, y, a, b, theta):
    """The polygon of SIDES sides circumscribing the ellipse."""
    t = 2 * np.pi * np.arange(SIDES) / SIDES
    grow = 1.0 / np.cos(np.pi / SIDES)
    ex, ey = grow * a * np.cos(t), grow * b * np.sin(t)
    c, s = np.cos(theta), np.sin(theta)
    return Polygon(np.stack([x + c * ex - s * ey, y + s * ex + c * ey], -1))


def obstacle_shape(o):
    if hasattr(o, "a"):
        return ellipse_polygon(o.x, o.y, o.a, o.b, o.theta)
    return Polygon(np.asarray(o.vertices, float))


def rectangles(poses, centre, half):
    """shapely polygons of the rectangles (centre, half in the pose's frame) at poses (n, 3)."""
    p = np.asarray(poses, float).reshape(-1, 3)
    c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
    cx = p[:, 0] + c * centre[0] - s * centre[1]
    cy = p[:, 1] + s * centre[0] + c * centre[1]
    sx = np.array([-1, 1, 1, -1]) * half[0]
    sy = np.array([-1, -1, 1, 1]) * half[1]
    x = cx[:, None] + c[:, None] * sx - s[:, None] * sy
    y = cy[:, None] + s[:, None] * sx + c[:, None] * sy
    return shapely.polygons(np.stack([x, y], -1))


def overlaps(poses, centre, half, obstacles, workspace, tol=1e-6):
    """Indices of the poses whose rectangle overlaps an obstacle (by more than tol) or
    leaves the workspace (by more than tol)."""
    rects = rectangles(poses, centre, half)
    bad = np.zeros(len(rects), dtype=bool)
    if workspace is not None:
        x0, x1, y0, y1 = workspace
        room = shapely.box(x0 - tol, y0 - tol, x1 + tol, y1 + tol)
        bad |= ~shapely.contains(room, rects)
    for o in obstacles:
        shape = obstacle_shape(o).buffer(-tol) if tol else obstacle_shape(o)
        bad |= shapely.intersects(rects, shape)
    return np.flatnonzero(bad)
