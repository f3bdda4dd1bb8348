"""The world a planner plans in: obstacles, a workspace, which discs are free (NumPy only).

Planners bound the robot and the box by discs (the robot's of ``robot_radius`` about its
wheel axis, the box's of ``object_radius`` about its centre). A disc is **free** when it
lies inside the workspace ``(x_min, x_max, y_min, y_max)`` and outside every
:class:`EllipticalObstacle` (the obstacle's ellipse grown by the disc's radius: a test
of the disc's centre against a larger ellipse, as in the NMPC's constraints). The
search (:func:`~motioncone.planning.plan_push_path`), the repositioning planner
(:func:`~motioncone.planning.plan_repositioning_push`) and the check of a plan run in
the simulator (:func:`~motioncone.planning.execute_plan`) all ask the functions here;
the last one allows a slack ``tol`` for rounding of the simulated poses.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array

__all__ = [
    "EllipticalObstacle",
    "Workspace",
    "as_obstacles",
    "as_workspace",
    "clear_of_obstacles",
    "discs_free",
    "discs_free_each",
    "inside_workspace",
]

#: A workspace: ``(x_min, x_max, y_min, y_max)`` in W, metres.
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


def as_obstacles(obstacles: Iterable[Any]) -> tuple[EllipticalObstacle, ...]:
    """Obstacles from :class:`EllipticalObstacle` or ``(x, y, a, b, theta)`` rows, checked.

    Examples
    --------
    >>> as_obstacles([(0.0, 1.0, 0.3, 0.2, 0.0)])[0].a
    0.3
    """
    out = []
    for o in obstacles:
        if isinstance(o, EllipticalObstacle):
            out.append(o)
            continue
        row = np.asarray(o, dtype=float).ravel()
        if row.shape != (5,):
            raise ValueError(f"obstacles must hold (x, y, a, b, theta) rows or "
                             f"EllipticalObstacle, got {o!r}")
        out.append(EllipticalObstacle(*map(float, row)))
    return tuple(out)


def inside_workspace(points: FloatArray, radius: float, workspace: Workspace | None,
                     tol: float = 0.0) -> bool:
    """Whether discs of ``radius`` at ``points`` ``(n, >=2)`` all lie inside ``workspace``.

    ``None`` is no workspace (always inside); ``tol`` (metres) is the slack allowed.

    Examples
    --------
    >>> inside_workspace(np.array([[2.5, 0.0]]), 0.59, (-3.0, 3.0, -3.0, 3.0))
    False
    """
    if workspace is None:
        return True
    x0, x1, y0, y1 = workspace
    x, y = points[:, 0], points[:, 1]
    return bool(x.min() >= x0 + radius - tol and x.max() <= x1 - radius + tol
                and y.min() >= y0 + radius - tol and y.max() <= y1 - radius + tol)


def clear_of_obstacles(points: FloatArray, radius: float,
                       obstacles: Sequence[EllipticalObstacle], tol: float = 0.0) -> bool:
    """Whether discs of ``radius`` at ``points`` ``(n, >=2)`` all miss every obstacle.

    ``tol`` is the slack allowed on the grown ellipse's level (1 on its boundary).

    Examples
    --------
    >>> clear_of_obstacles(np.array([[0.0, 0.0]]), 0.7, [EllipticalObstacle(1, 0, 0.4, 0.4)])
    False
    """
    return all(float(np.min(o.level(points[:, 0], points[:, 1], radius))) >= 1.0 - tol
               for o in obstacles)


def discs_free(points: FloatArray, radius: float, obstacles: Sequence[EllipticalObstacle],
               workspace: Workspace | None, tol: float = 0.0) -> bool:
    """Whether discs at ``points`` ``(n, >=2)`` are all inside ``workspace`` and clear.

    Examples
    --------
    >>> discs_free(np.array([[0.0, 0.0], [1.0, 0.0]]), 0.3, (), (-3.0, 3.0, -3.0, 3.0))
    True
    """
    return (inside_workspace(points, radius, workspace, tol)
            and clear_of_obstacles(points, radius, obstacles, tol))


def discs_free_each(points: FloatArray, radius: float,
                    obstacles: Sequence[EllipticalObstacle],
                    workspace: Workspace | None) -> BoolArray:
    """:func:`discs_free` of each point ``(..., >=2)`` on its own: booleans ``(...)``.

    Examples
    --------
    >>> discs_free_each(np.array([[0.0, 0.0], [2.9, 0.0]]), 0.3, (), (-3.0, 3.0, -3.0, 3.0))
    array([ True, False])
    """
    x, y = points[..., 0], points[..., 1]
    if workspace is None:
        ok = np.ones(np.shape(x), dtype=bool)
    else:
        x0, x1, y0, y1 = workspace
        ok = (x >= x0 + radius) & (x <= x1 - radius) & (y >= y0 + radius) & (y <= y1 - radius)
    for o in obstacles:
        ok &= o.level(x, y, radius) >= 1.0
    return ok
