r"""Push plans with repositionings: push the box from several faces (NumPy and SciPy only).

A forward stable push on one face cannot turn the box tighter than that face's bounds
allow, so a goal inside its turning circle needs a loop, which may not fit in the
workspace. A **repositioning** breaks the loop: the robot backs off the box, drives round
it (a differential-drive robot out of contact: any curvature, turns in place) and pushes
again from another face, with that face's bounds.

**Faces.** Face ``k`` (0 to 3) is the face of :class:`~motioncone.sim.SimState`: O is
the box frame B turned by ``k pi / 2``, face 0 is B's ``-x`` face. Each face has its own
push description (:func:`face_pushes`: for a box whose centre of friction is its middle,
faces 1 and 3 see the box with depth and width swapped, and their ``d_ro`` is the bumper
line's distance plus half the depth seen from that face) and its own bounds
(:func:`~motioncone.planning.planning_bounds` of that push).

**Search.** A hybrid A* (as :func:`~motioncone.planning.plan_push_path`) over the box
pose and the face in contact: from an expanded node the moves are a ``step`` of pushing at
``k_max``, 0 or ``k_min`` of the face in contact, and (not right after another) a switch
to each other face, whose cost is the repositioning's length plus ``reposition_cost``.
Every expanded node tries an analytic shot (the shortest forward paths of
:mod:`~motioncone.planning.paths`) on its face to the goal. The cost of a plan is

.. math::

    J = \sum_{\text{pushes}} L_{robot} + \sum_{\text{repositionings}}
        (L_{robot} + c_{rep}),

the robot's distance in metres plus a fixed ``reposition_cost`` per repositioning (default
1 m: stopping, backing off and turning in place cost time that no distance shows). The
heuristic is the box's straight-line distance to the goal (within a factor
``sqrt(1 + (k d_ro)^2)``, about 1.022 for the paper's push, of a lower bound on the
robot's) or, for a goal pose, the box's heading error over the largest ``|k|`` of the
faces when that is more (the box turns only while pushed, at most ``|k|`` per metre),
refined
once a node has shot: the smaller of the shot's shortest candidate (obstacles ignored)
and the least cost of one more repositioning (the fixed cost, both back-offs and the arc
between the standoff points) plus that distance. A switch to another face enters the
open list at that least cost of its repositioning, with its shot's refined heuristic;
its way round the box is planned only when it is popped (or when its shot would finish
a cheaper plan), and it then goes back in at its true cost. For a goal pose the search
is ordered by ``g + 2 h`` until its first plan (found sooner, at most twice the optimum
under the heuristic), then by ``g + h`` while it looks for a cheaper one. Poses are
binned as the box's position on ``xy_resolution`` and its heading on ``heading_bins``,
per face; when every reachable cell has been expanded with no free shot there is no plan
at this resolution, and the search is run again with moves of half the ``step``
(``refine`` times: coarse to fine).

**Repositioning.** The robot reverses along its heading until it may turn in place
clear of the box: its turning disc (the footprint's farthest corner from the wheel axis)
off the box's corners by ``clearance`` (the ``standoff`` circle about the box's centre).
It then turns in place onto that circle, drives round it (either way, the shorter free
one), turns in place to face the new face and drives forward onto it. The robot's
footprint is tested as the rectangle it is at every pose of the way (sampled so that no
point of it moves more than the scene's pad between samples) against the walls, the
obstacles and the box; turning in place and the fallback grid use the turning disc, a
conservative test. When both ways round are blocked, a shortest path on a grid of
``transit_resolution`` (8-connected, Dijkstra, then shortened by line of sight) over the
cells where the turning disc is free outside the standoff circle is used instead, its
poses then tested as the others. Near a wall, where backing straight off leaves no room
to turn in place, the robot reverses on an arc after backing off or, failing that,
pivots: backs off a little, turns in place where the turn clears the wall and the box,
and drives straight on to room.

**Time.** A plan's estimated time drives the pushes at ``push_speed`` and each
repositioning's pieces at ``travel_speed`` or ``turn_rate``, whichever is slower per piece
(defaults the NMPC's limits, 0.5 m/s and 1 rad/s); accelerations are neglected.
"""

from __future__ import annotations

import functools
import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from .._checks import FloatArray, as_float_array, as_scalar
from ..outcome import Status
from ..poses import QUARTER_TURN, compose, wrap_angle
from ..push import PushConfiguration
from .collision import (
    ConvexPolygon,
    clear_of_polygon_rows,
    rectangle_corners,
)
from .limits import planning_bounds
from .paths import (
    PathSegment,
    PushPath,
    advance,
    object_from_robot,
    robot_goals,
    steering_limits,
)
from .search import (
    STATUSES,
    MoveGrid,
    Scene,
    ShotGoal,
    ShotTable,
    bounded_shot,
    coarse_passed,
    collision_spacing,
    end_status,
    free_groups,
    free_shortest,
    join_path,
    make_scene,
    move_grid,
    placed,
    positive,
    shot_tables,
    sweep_step,
)
from .world import GOAL_SYMMETRIES, Shapes, discs_free_each, footprint_of, goal_headings

__all__ = [
    "PushPhase",
    "PushPlan",
    "Repositioning",
    "face_pushes",
    "plan_repositioning_push",
    "repositioning_path",
]

#: The faces of the box, :class:`~motioncone.sim.SimState`'s convention.
FACES = (0, 1, 2, 3)
#: A move's cost must beat a cell's best by this much (metres) to reopen it.
COST_TOL = 1e-9
#: For a goal pose, the heuristic's weight in the search's order until a first plan is
#: found (then 1: the improvement phase orders by the plain ``g + h``).
FIRST_WEIGHT = 2.0
#: A piece of a repositioning shorter than this (metres, radians) is no motion.
MOTION_TOL = 1e-12


@dataclass(frozen=True)
class PushPhase:
    """One push: the robot against face ``face`` along a forward path.

    Parameters
    ----------
    face : int
        The face pushed, 0 to 3 (:class:`~motioncone.sim.SimState`'s convention).
    path : PushPath
        The robot's path, with the offset ``(d_ro, y_o)`` of that face's push.
    bounds : tuple of float
        ``(k_min, k_max)`` of that face, 1/m; every segment's curvature lies in them.

    Examples
    --------
    >>> p = PushPhase(0, PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, 1.0),),
    ...                           offset=(0.66, 0.0)), (-0.3, 0.3))
    >>> p.length, p.box_pose.tolist()
    (1.0, [1.66, 0.0, 0.0])
    """

    face: int
    path: PushPath
    bounds: tuple[float, float]

    @property
    def length(self) -> float:
        """The robot's path length, metres."""
        return self.path.length

    @property
    def box_pose(self) -> FloatArray:
        """The box frame B's final pose ``(x, y, theta)`` in W."""
        return box_from_robot(self.path.end, self.face, self.path.offset)


@dataclass(frozen=True)
class Repositioning:
    """The robot off the box: from contact on ``from_face`` to contact on ``to_face``.

    Parameters
    ----------
    from_face, to_face : int
        Faces, 0 to 3.
    poses : numpy.ndarray, shape (n, 3)
        The robot's poses in W, in order: between two neighbours the robot drives
        (forward or backward, or along an arc whose chord is that step) or turns in
        place (same position).
    box : numpy.ndarray, shape (3,)
        The box frame's pose in W (it does not move).

    Examples
    --------
    >>> r = Repositioning(0, 0, np.array([[0, 0, 0], [-1, 0, 0], [-1, 0, np.pi]]),
    ...                   np.array([0.66, 0.0, 0.0]))
    >>> r.length, round(r.rotation, 6), round(r.duration(0.5, 1.0), 6)
    (1.0, 3.141593, 5.141593)
    """

    from_face: int
    to_face: int
    poses: FloatArray = field(compare=False)
    box: FloatArray = field(compare=False)

    @property
    def length(self) -> float:
        """Distance the robot's centre drives, metres."""
        return float(np.hypot(*np.diff(self.poses[:, :2], axis=0).T).sum())

    @property
    def rotation(self) -> float:
        """Total turn of the robot, radians."""
        return float(np.abs(np.diff(self.poses[:, 2])).sum())

    def duration(self, speed: float, turn_rate: float) -> float:
        """Seconds at ``speed`` (m/s) and ``turn_rate`` (rad/s), the slower per piece."""
        d = np.diff(self.poses, axis=0)
        return float(np.maximum(np.hypot(d[:, 0], d[:, 1]) / speed,
                                np.abs(d[:, 2]) / turn_rate).sum())


@dataclass(frozen=True)
class PushPlan:
    """A plan of pushes and repositionings, or why there is none.

    Parameters
    ----------
    status : Status
        :attr:`~motioncone.outcome.Status.FOUND`; ``NO_PLAN`` (every reachable cell
        expanded, no plan at this resolution); ``EXPANSION_LIMIT`` (undecided);
        ``START_OUTSIDE_WORKSPACE`` (the robot's footprint or the box);
        ``START_IN_COLLISION``; ``GOAL_OUTSIDE_WORKSPACE`` (the box at the goal: at the
        goal's heading, or for a goal position at every heading);
        ``GOAL_IN_COLLISION`` (no free placement at the goal on any face);
        ``UNSTEERABLE`` (the start face's bounds leave no turn on one side: nothing
        planned; another face whose bounds leave none is not pushed, and ``NO_PLAN``
        and ``GOAL_IN_COLLISION`` speak of the faces that can steer).
    steps : tuple of PushPhase and Repositioning
        In order (empty without a plan).
    goal : tuple of float
        The box's goal, ``(x, y)`` or ``(x, y, theta)`` of B.
    cost : float
        The plan's cost (module docs), metres; inf without a plan.
    time : float
        Estimated duration at the planner's speeds, seconds; inf without a plan.
    expansions : int
        Nodes expanded.
    planning_time : float
        Wall time, seconds.
    goal_symmetry : None, "pi" or "half_pi", optional
        For a goal pose, the symmetry it was planned under (the box's heading modulo pi
        or pi / 2; default None: as given); None for a goal position.

    Examples
    --------
    >>> PushPlan(Status.NO_PLAN, (), (0.0, 0.0), np.inf, np.inf, 12, 0.01).success
    False
    """

    status: Status
    steps: tuple[PushPhase | Repositioning, ...]
    goal: tuple[float, ...]
    cost: float
    time: float
    expansions: int
    planning_time: float
    goal_symmetry: str | None = None

    def __post_init__(self) -> None:
        if self.goal_symmetry not in GOAL_SYMMETRIES:
            raise ValueError(f"goal_symmetry must be one of {GOAL_SYMMETRIES}, got "
                             f"{self.goal_symmetry!r}")
        if self.goal_symmetry is not None and len(self.goal) != 3:
            raise ValueError(f"goal_symmetry is for a goal pose (x, y, theta), got "
                             f"goal_symmetry={self.goal_symmetry!r} with goal {self.goal!r}")
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {[str(s) for s in STATUSES]}, got "
                             f"{self.status!r}")
        object.__setattr__(self, "status", Status(self.status))

    @property
    def success(self) -> bool:
        """Whether a plan was found."""
        return self.status.success

    @property
    def phases(self) -> tuple[PushPhase, ...]:
        """The pushes, in order."""
        return tuple(s for s in self.steps if isinstance(s, PushPhase))

    @property
    def repositionings(self) -> tuple[Repositioning, ...]:
        """The repositionings, in order."""
        return tuple(s for s in self.steps if isinstance(s, Repositioning))

    @property
    def push_distance(self) -> float:
        """The robot's distance while pushing, metres."""
        return float(sum(p.length for p in self.phases))

    @property
    def reposition_distance(self) -> float:
        """The robot's distance while repositioning, metres."""
        return float(sum(r.length for r in self.repositionings))

    @property
    def distance(self) -> float:
        """The robot's total distance, metres."""
        return self.push_distance + self.reposition_distance

    def box_poses(self, step: float) -> FloatArray:
        """The box frame's poses ``(n, 3)`` along the pushes, at most ``step`` apart.

        Parameters
        ----------
        step : float
            Largest distance between the robot's samples, metres, > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
        """
        parts = [box_from_robot(p.path.sample(step), p.face, p.path.offset)
                 for p in self.phases]
        return np.concatenate(parts) if parts else np.zeros((0, 3))


def box_from_robot(robot: FloatArray, face: int, offset: tuple[float, float]) -> FloatArray:
    """The box frame's poses ``(..., 3)`` of robot poses pushing ``face`` (kernel)."""
    obj = object_from_robot(np.asarray(robot, float), offset)
    if obj.shape == (3,):
        obj[2] -= face * QUARTER_TURN
        return obj
    return np.concatenate([obj[..., :2], obj[..., 2:] - face * QUARTER_TURN], axis=-1)


def robot_from_box(box: FloatArray, face: int, offset: tuple[float, float]) -> FloatArray:
    """The robot's pose ``(3,)`` in contact with ``face`` of a box at ``box`` (kernel)."""
    th = float(box[2]) + face * QUARTER_TURN
    return robot_goals(np.asarray(box[:2], float), np.array([th]), offset)[0]


def face_pushes(push: PushConfiguration) -> tuple[PushConfiguration, ...]:
    """The push of each face 0..3 of a box whose face-0 push is ``push``.

    The box's centre of friction is taken at its middle (a uniform footprint). Faces 0
    and 2 are pushed as ``push``; faces 1 and 3 see the box turned a quarter: depth and
    width swapped, ``d_ro`` the bumper line's distance ``d_ro - depth/2`` plus the new
    half depth, the same ``y_o``, ``mu`` and bumper (the contact where it meets the face).

    Parameters
    ----------
    push : PushConfiguration
        One push (shape ``()``) with its footprint and the default limit surface.

    Returns
    -------
    tuple of PushConfiguration
        Four pushes, indexed by face.

    Raises
    ------
    ValueError
        For a batch, a push without footprint or one with its own limit surface (its
        load need not be symmetric: give the four pushes yourself).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> p = face_pushes(PAPER_PUSH)[1]
    >>> float(p.d_ro), float(p.depth), float(p.width), p.contact.tolist()
    (0.74, 0.48, 0.32, [-0.16, 0.16])
    """
    if not isinstance(push, PushConfiguration):
        raise ValueError(f"push must be a PushConfiguration, got {type(push).__name__}")
    if push.shape != () or not push.has_geometry:
        raise ValueError(f"push must be one push with its footprint (depth, width), got "
                         f"shape {push.shape}")
    if push.limit_surface is not None:
        raise ValueError("push has its own limit surface: face_pushes assumes a uniform "
                         "box; give the four pushes (one per face) instead")
    depth, width = float(push.depth), float(push.width)
    line = float(push.d_ro) - 0.5 * depth
    side = PushConfiguration(push.mu, line + 0.5 * width, y_o=push.y_o, depth=width,
                             width=depth, bumper=push.bumper)
    return push, side, push, side


@dataclass(frozen=True)
class _Transit:
    """How repositionings are planned: the robot's footprint, the scene, the sampling.

    ``scene`` tests the robot alone (its ``box=False`` poses) against the obstacles and
    the walls; ``standoff`` is the distance from the box's centre at which the robot may
    turn in place without touching the box (its reach plus the box's half diagonal plus
    the clearance); ``reach`` the robot's footprint's farthest corner from its axis.
    """

    standoff: float
    reach: float
    scene: Scene
    step: float
    resolution: float
    box_half: tuple[float, float]

    @property
    def pad(self) -> float:
        """The clearance kept at the samples, metres."""
        return self.scene.pad


    def dense(self, poses: FloatArray) -> FloatArray:
        """``poses`` with poses between neighbours so that no point moves more than 2 pad.

        Between two neighbours a point of the footprint moves at most the step's length
        plus ``reach`` times its turn; the samples split that into pieces of at most
        1.8 pad (a tenth kept for the arc between two poses of a round being no chord).
        """
        d = np.diff(poses, axis=0)
        move = np.hypot(d[:, 0], d[:, 1]) + self.reach * np.abs(d[:, 2])
        n = np.maximum(1, np.ceil(move / (1.8 * max(self.pad, 1e-3))).astype(int))
        if (n == 1).all():
            return poses
        first = np.repeat(np.arange(d.shape[0]), n)
        t = (np.arange(first.size) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
        out = poses[first] + t[:, None] * d[first]
        return np.vstack([out, poses[-1:]])

    def dense_many(self, groups: Sequence[FloatArray]) -> tuple[FloatArray, NDArray[np.int_]]:
        """:meth:`dense` of each of ``groups`` ``(n_i, 3)`` in one step: stacked, and sizes.

        The same poses as :meth:`dense` of each (the same arithmetic per pair of
        neighbours), so that tests of them give each group's own verdicts.
        """
        poses = np.vstack(groups)
        ends = np.cumsum([g.shape[0] for g in groups]) - 1  # each group's last pose
        d = np.diff(poses, axis=0)
        move = np.hypot(d[:, 0], d[:, 1]) + self.reach * np.abs(d[:, 2])
        n = np.maximum(1, np.ceil(move / (1.8 * max(self.pad, 1e-3))).astype(int))
        n = np.append(n, 1)
        n[ends] = 1  # a group's last pose is itself
        d = np.vstack([d, np.zeros((1, 3))])
        d[ends] = 0.0
        first = np.repeat(np.arange(poses.shape[0]), n)
        t = (np.arange(first.size) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
        sizes = np.add.reduceat(n, np.r_[0, ends[:-1] + 1])
        return poses[first] + t[:, None] * d[first], sizes

    def free(self, poses: FloatArray, box: FloatArray | None = None) -> bool:
        """Whether the robot's footprint along ``poses`` is free (and clear of ``box``)."""
        return bool(self.free_each(self.dense(poses), box).all())

    def free_each(self, dense: FloatArray, box: FloatArray | None = None) -> NDArray[np.bool_]:
        """Whether the footprint at each pose ``(n, 3)`` is free (and clear of ``box``)."""
        ok = self.scene.free_each(dense, box=False)
        if box is None or not ok.any():
            return ok
        # an axis farther from the box's centre than reach + half diagonal + pad is clear
        near = ok & (np.hypot(dense[:, 0] - box[0], dense[:, 1] - box[1]) < (
            self.reach + float(np.hypot(*self.box_half)) + self.pad))
        if not near.any():
            return ok
        idx = np.flatnonzero(near)
        f = self.scene.footprint
        ox, oy = float(f.robot_centre[0]), float(f.robot_centre[1])
        th = dense[idx, 2]
        c, s = np.cos(th), np.sin(th)  # centres_from_poses' arithmetic
        x, y, t = box.tolist()
        ok[idx] = clear_of_polygon_rows(dense[idx, 0] + c * ox - s * oy,
                                        dense[idx, 1] + s * ox + c * oy, c, s, f.robot_half,
                                        _box_polygon(x, y, t, *self.box_half), float(self.pad))
        return ok

    @functools.cached_property
    def grid(self) -> tuple[Any, ...] | None:
        """The fallback route grid (:func:`_route_grid`), computed when first needed."""
        return _route_grid(self)


@functools.lru_cache(maxsize=64)
def _box_polygon(x: float, y: float, th: float, hx: float, hy: float) -> ConvexPolygon:
    """The box at ``(x, y, th)`` with half sizes ``(hx, hy)`` as a polygon, made once.

    A repositioning tests many poses against one box: its polygon (and the collision
    tests' stacking of it, cached by the polygon) is not made again for each test.
    """
    return ConvexPolygon(rectangle_corners(np.array([x, y]), th, (hx, hy)))


def _backoff(robot: FloatArray, centre: FloatArray, standoff: float) -> float:
    """Distance to reverse along the heading to be ``standoff`` from ``centre``."""
    w = robot[:2] - centre
    wu = float(w[0] * np.cos(robot[2]) + w[1] * np.sin(robot[2]))
    disc = wu * wu - float(w @ w) + standoff * standoff
    return max(0.0, wu + float(np.sqrt(disc))) if disc >= 0 else 0.0


def _straight(pose: FloatArray, s: float, step: float) -> FloatArray:
    """Poses ``(n, 3)`` driving ``s`` (negative: reversing) straight from ``pose``."""
    t = np.linspace(0.0, s, max(1, int(np.ceil(abs(s) / step))) + 1)
    return np.stack([pose[0] + t * np.cos(pose[2]), pose[1] + t * np.sin(pose[2]),
                     np.full_like(t, pose[2])], axis=-1)


def _turned(from_heading: float, to_heading: float) -> float:
    """``to_heading`` shifted by whole turns to within pi of ``from_heading``."""
    return from_heading + float(wrap_angle(to_heading - from_heading))


@functools.lru_cache(maxsize=256)
def _unit_steps(n: int) -> FloatArray:
    """``linspace(0, 1, n + 1)``, shared (read only)."""
    t = np.linspace(0.0, 1.0, n + 1)
    t.flags.writeable = False
    return t


def _round(a: FloatArray, b: FloatArray, centre: FloatArray, sense: int,
           step: float) -> FloatArray:
    """Poses ``(n, 3)`` from ``a`` to ``b`` round ``centre`` (``sense`` +1: CCW), tangent.

    The radius changes linearly with the angle swept (a spiral where ``a`` and ``b`` are
    not equally far from ``centre``), and each heading is the spiral's own tangent: at
    radius ``rho`` the way ahead makes ``atan2(rho sweep, r_b - r_a)`` with the radius (a
    quarter turn on a circle), so a differential drive can follow the poses exactly.
    """
    pa, pb = a - centre, b - centre
    phi_a, phi_b = np.arctan2(pa[1], pa[0]), np.arctan2(pb[1], pb[0])
    sweep = float(np.remainder(sense * (phi_b - phi_a), 2 * np.pi))
    ra, rb = float(np.hypot(*pa)), float(np.hypot(*pb))
    t = _unit_steps(max(1, int(np.ceil(sweep * max(ra, rb) / step))))
    phi, rho = phi_a + sense * sweep * t, ra + (rb - ra) * t
    heading = phi + np.arctan2(sense * rho * sweep, rb - ra)
    return np.stack([centre[0] + rho * np.cos(phi), centre[1] + rho * np.sin(phi), heading], -1)


def _onto(poses: FloatArray, start_heading: float, end_heading: float) -> FloatArray:
    """Turn in place from ``start_heading`` onto ``poses``, drive them, turn to the end."""
    out = poses + np.array([0.0, 0.0, _turned(start_heading, poses[0, 2]) - poses[0, 2]])
    first = np.array([[out[0, 0], out[0, 1], start_heading]])
    last = np.array([[out[-1, 0], out[-1, 1], _turned(out[-1, 2], end_heading)]])
    return np.vstack([first, out, last])


def _drive(points: FloatArray, start_heading: float, end_heading: float) -> FloatArray:
    """Poses along a polyline: turn in place onto each piece, drive it, turn at the end."""
    poses = [np.array([points[0, 0], points[0, 1], start_heading])]
    for p, q in zip(points[:-1], points[1:], strict=True):
        d = q - p
        if np.hypot(*d) <= MOTION_TOL:
            continue
        h = _turned(poses[-1][2], float(np.arctan2(d[1], d[0])))
        if abs(h - poses[-1][2]) > MOTION_TOL:
            poses.append(np.array([p[0], p[1], h]))
        poses.append(np.array([q[0], q[1], h]))
    last = poses[-1]
    poses.append(np.array([last[0], last[1], _turned(last[2], end_heading)]))
    return np.array(poses)


def _segment_free(a: FloatArray, b: FloatArray, tr: _Transit, centre: FloatArray) -> bool:
    """Whether the robot's turning disc can drive straight from ``a`` to ``b``.

    The disc of radius ``reach`` about the wheel axis holds the footprint at every
    heading (a conservative pre-test; the route's poses get the exact test after).
    """
    return bool(_segments_free(a, np.asarray(b, float)[None], tr, centre)[0])


def _segments_free(a: FloatArray, ends: FloatArray, tr: _Transit,
                   centre: FloatArray) -> NDArray[np.bool_]:
    """:func:`_segment_free` from ``a`` to each of ``ends`` ``(m, 2)``, in one test."""
    if ends.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    n = np.maximum(1, np.ceil(np.hypot(*(ends - a).T) / tr.step).astype(int)) + 1
    first = np.repeat(np.arange(ends.shape[0]), n)
    t = (np.arange(first.size) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n - 1, n)
    pts = a + t[:, None] * (ends[first] - a)
    ok = (discs_free_each(pts, tr.reach + tr.pad, tr.scene.obstacles, tr.scene.box)
          & (np.hypot(*(pts - centre).T) >= tr.standoff - 1e-9))
    return np.logical_and.reduceat(ok, np.cumsum(n) - n)


def _grid_route(a: FloatArray, b: FloatArray, centre: FloatArray,
                tr: _Transit) -> FloatArray | None:
    """A shortest grid route ``(n, 2)`` for the turning disc from ``a`` to ``b``, or None."""
    if tr.grid is None:
        return None
    gx, gy, disc_free, idx, edges = tr.grid
    h = tr.resolution
    free = (np.hypot(gx - centre[0], gy - centre[1]) >= tr.standoff) & disc_free
    flat = free.ravel()
    rows, cols, wts, pts, in_rows = edges
    keep = flat[rows] & flat[cols]
    ends = []
    for p in (a, b):  # each end joins its nearest free cell reachable in a straight line
        order = [i for i in np.argsort(np.hypot(*(pts - p).T))[:16] if flat[i]]
        ok = _segments_free(p, pts[order], tr, centre) if order else np.zeros(0, bool)
        if not ok.any():
            return None
        ends.append(int(order[int(np.argmax(ok))]))
    n = gx.size
    # the kept edges as the canonical CSR matrix (by row, then column): the edges are kept
    # in that order (in_rows), each row's count of them gives the row pointers
    kept = in_rows[keep[in_rows]]
    graph = csr_matrix((wts[kept] * h, cols[kept],
                        np.concatenate([[0], np.cumsum(np.bincount(rows[kept], minlength=n))])),
                       shape=(n, n))
    dist, pred = dijkstra(graph, directed=False, indices=ends[0], return_predecessors=True)
    if not np.isfinite(dist[ends[1]]):
        return None
    chain = [ends[1]]
    while chain[-1] != ends[0]:
        chain.append(int(pred[chain[-1]]))
    return _shortcut(np.vstack([a, pts[chain[::-1]], b]), tr, centre)


def _route_grid(tr: _Transit) -> tuple[Any, ...] | None:
    """The fallback grid of a transit: cells, where the turning disc is free, the edges.

    Computed once per scene (the box's standoff disc is taken out per route).
    """
    x0, x1, y0, y1 = tr.scene.box
    h = tr.resolution
    r = tr.reach + tr.pad
    xs, ys = np.arange(x0 + r, x1 - r + 1e-12, h), np.arange(y0 + r, y1 - r + 1e-12, h)
    if xs.size == 0 or ys.size == 0:
        return None
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    disc_free = discs_free_each(np.stack([gx, gy], -1), r, tr.scene.obstacles, None)
    idx = np.arange(gx.size).reshape(gx.shape)
    nx, ny = gx.shape
    rows, cols, wts = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        j0, j1 = max(0, -dj), ny - max(0, dj)
        a_sl = (slice(0, nx - di), slice(j0, j1))
        b_sl = (slice(di, nx), slice(j0 + dj, j1 + dj))
        ok = disc_free[a_sl] & disc_free[b_sl]
        rows.append(idx[a_sl][ok])
        cols.append(idx[b_sl][ok])
        wts.append(np.full(int(ok.sum()), float(np.hypot(di, dj))))
    rows_, cols_ = np.concatenate(rows), np.concatenate(cols)
    # the cells' points, and the edges by row, then column (each pair once)
    return gx, gy, disc_free, idx, (rows_, cols_, np.concatenate(wts),
                                    np.stack([gx.ravel(), gy.ravel()], -1),
                                    np.lexsort((cols_, rows_)))


def _shortcut(route: FloatArray, tr: _Transit, centre: FloatArray) -> FloatArray:
    """The route with every vertex dropped that a free straight line can skip."""
    out, i = [route[0]], 0
    while i < len(route) - 1:
        j = i + 1
        if i + 2 < len(route):
            ok = _segments_free(route[i], route[i + 2:], tr, centre)
            if ok.any():
                j = i + 2 + int(np.flatnonzero(ok)[-1])
        out.append(route[j])
        i = j
    return np.array(out)


#: The manoeuvres a repositioning may add after backing off (or before the approach):
#: reverse arcs of this radius (metres) turning either way by these angles (radians).
MANOEUVRE_RADIUS = 1.0
MANOEUVRE_TURNS = (np.pi / 6, np.pi / 3, np.pi / 2)


def _leave(robot: FloatArray, c: FloatArray, tr: _Transit,
           box: FloatArray) -> FloatArray | None:
    """The robot's poses leaving contact to where it may turn in place, or None.

    First straight back along its heading to the standoff circle; where its turning disc
    there is not free (a wall or an obstacle behind or beside it), a reverse arc of
    :data:`MANOEUVRE_RADIUS` turning either way after it (the shortest free one): a
    reverse-then-turn manoeuvre. Read backwards, the same poses are an approach.
    """
    return _leaves([robot], c, tr, box)[0]


def _leaves(robots: list[FloatArray], c: FloatArray, tr: _Transit,
            box: FloatArray) -> list[FloatArray | None]:
    """:func:`_leave` of each robot pose off one box, the first tests of all at once.

    The straight backs' collision tests, then the turning discs at their ends, in one
    test each (each pose's verdict is its own); the manoeuvres and pivots one by one.
    """
    backs, free, turns = _backs(robots, c, tr)
    return [_off(r, b, ok, turn, c, tr, box)
            for r, b, ok, turn in zip(robots, backs, free, turns, strict=True)]


def _backs(robots: list[FloatArray], c: FloatArray, tr: _Transit
           ) -> tuple[list[FloatArray], list[bool], list[bool]]:
    """The straight backs of :func:`_leaves`, whether each is free and leaves room to turn."""
    backs = [_straight(r, -_backoff(r, c, tr.standoff), tr.step) for r in robots]
    dense, sizes = tr.dense_many(backs)
    free = np.logical_and.reduceat(tr.free_each(dense), np.cumsum(sizes) - sizes)
    ends = np.array([b[-1] for b in backs])
    turns = ((np.hypot(ends[:, 0] - c[0], ends[:, 1] - c[1]) >= tr.standoff - 1e-9)
             & discs_free_each(ends[:, :2], tr.reach + tr.pad, tr.scene.obstacles,
                               tr.scene.box))
    return backs, free.tolist(), turns.tolist()


def _off(robot: FloatArray, back: FloatArray, free: bool, turn: bool, c: FloatArray,
         tr: _Transit, box: FloatArray) -> FloatArray | None:
    """:func:`_leave` of a robot pose given its straight back's tests (:func:`_backs`)."""
    if not free:
        return _pivot(robot, c, tr, box)
    return back if turn else _manoeuvre(robot, back, c, tr, box)


def _manoeuvre(robot: FloatArray, back: FloatArray, c: FloatArray, tr: _Transit,
               box: FloatArray) -> FloatArray | None:
    """After a free straight back with no room to turn: a reverse arc, else a pivot.

    The arcs are tried in order (each turn, left then right); the first whose end leaves
    room to turn and whose poses are free is taken. All arcs are made in one step, their
    ends' turning discs tested at once, then the poses of those with room (each pose's
    verdict is its own: the same arc as trying them one by one).
    """
    ks, ss = [], []
    for turn in MANOEUVRE_TURNS:
        for side in (1.0, -1.0):
            ss.append(np.linspace(0.0, -turn * MANOEUVRE_RADIUS,
                                  max(2, int(np.ceil(turn * MANOEUVRE_RADIUS / tr.step)) + 1)))
            ks.append(np.full(ss[-1].size, side / MANOEUVRE_RADIUS))
    if not ss:  # no manoeuvre turns: straight to the pivots
        return _pivot(robot, c, tr, box)
    sizes = np.array([a.size for a in ss])
    arcs = np.split(advance(back[-1], np.concatenate(ks), np.concatenate(ss)),
                    np.cumsum(sizes)[:-1])
    ends = np.array([a[-1] for a in arcs])
    room = np.flatnonzero((np.hypot(ends[:, 0] - c[0], ends[:, 1] - c[1]) >= tr.standoff - 1e-9)
                          & discs_free_each(ends[:, :2], tr.reach + tr.pad,
                                            tr.scene.obstacles, tr.scene.box))
    if room.size:
        dense, counts = tr.dense_many([arcs[n] for n in room])
        free = np.logical_and.reduceat(tr.free_each(dense, box), np.cumsum(counts) - counts)
        if free.any():
            return np.vstack([back, arcs[int(room[int(np.argmax(free))])][1:]])
    return _pivot(robot, c, tr, box)


#: Pivots, where neither straight back nor a manoeuvre arc leaves room to turn in place:
#: the robot backs off to a point of its line (every ``PIVOT_SPACING`` metres up to
#: ``PIVOT_REACH``), turns in place there onto one of ``PIVOT_HEADINGS`` headings (either
#: way) and drives straight on, at most ``PIVOT_DRIVE`` metres, to where it may turn freely.
PIVOT_SPACING = 0.02
PIVOT_REACH = 0.4
PIVOT_HEADINGS = 16
PIVOT_DRIVE = 2.0


def _pivot(robot: FloatArray, c: FloatArray, tr: _Transit,
           box: FloatArray) -> FloatArray | None:
    """Back off a little, turn in place, drive straight to room: poses, or None (kernel).

    The candidates are tried least turn first; every pose after the back-off is tested
    exactly against the obstacles, the walls and the box. Read backwards, an approach.
    """
    line = _straight(robot, -PIVOT_REACH, PIVOT_SPACING)[1:]
    ok = tr.scene.free_each(line, box=False)
    line = line[: int(np.argmin(ok)) if not ok.all() else ok.size]
    if line.shape[0] == 0:
        return None
    m = line.shape[0]
    steps = wrap_angle(2 * np.pi * np.arange(1, PIVOT_HEADINGS) / PIVOT_HEADINGS)
    turns = np.concatenate([steps, steps - np.sign(steps) * 2 * np.pi])
    # how far each point of the line may turn either way: one sweep each, tested at once
    widest = float(np.abs(turns).max())
    fine = 1.8 * max(tr.pad, 1e-3) / tr.reach
    angles = np.linspace(0.0, widest, max(1, int(np.ceil(widest / fine))) + 1)
    # a point turning either way first at the least turn's angle: where that pose is not
    # free, the turn is blocked before the least turn (its first block there or sooner)
    least = int(np.searchsorted(angles + 1e-12, float(np.abs(turns).min())))
    probe = np.concatenate([line[:, :2], line[:, 2:3] + angles[least]], -1)
    probe = np.vstack([probe, np.concatenate([line[:, :2], line[:, 2:3] - angles[least]], -1)])
    alive = tr.free_each(probe, box).reshape(2, m).any(axis=0)
    if not alive.any():
        return None  # no point of the line may turn far enough
    first_bad = np.full((m, 2), least)
    first_bad[alive] = _first_blocked(line[alive], angles, tr, box)
    room_turn = np.where(first_bad > 0, angles[np.maximum(first_bad - 1, 0)], -1.0)
    order = np.lexsort((np.tile(np.arange(m), turns.size), np.repeat(np.abs(turns), m)))
    t_of, k_of = np.divmod(order, m)
    turn_ok = np.abs(turns[t_of]) <= room_turn[k_of, (turns[t_of] < 0).astype(int)] + 1e-12
    t_of, k_of = t_of[turn_ok], k_of[turn_ok]
    if t_of.size == 0:
        return None  # no point of the line may turn far enough
    q = line[k_of]
    h = q[:, 2] + turns[t_of]
    lengths = np.arange(tr.step, PIVOT_DRIVE + 1e-9, tr.step)
    room = q[:, None, :2] + lengths[None, :, None] * np.stack([np.cos(h), np.sin(h)], -1)[
        :, None, :]
    free = (np.hypot(room[..., 0] - c[0], room[..., 1] - c[1]) >= tr.standoff - 1e-9) & \
        discs_free_each(room, tr.reach + tr.pad, tr.scene.obstacles, tr.scene.box)
    has = free.any(axis=1)
    ends = room[np.arange(h.size), np.argmax(free, axis=1)]
    cand = np.flatnonzero(has)
    for chunk in np.array_split(cand, max(1, int(np.ceil(cand.size / 24)))):
        if chunk.size == 0:
            continue
        ways, sizes = tr.dense_many(list(np.stack(
            [np.stack([q[chunk, 0], q[chunk, 1], h[chunk]], -1),
             np.stack([ends[chunk, 0], ends[chunk, 1], h[chunk]], -1)], 1)))
        ok_ways = np.logical_and.reduceat(tr.free_each(ways, box), np.cumsum(sizes) - sizes)
        if ok_ways.any():
            i = int(chunk[int(np.argmax(ok_ways))])
            back = _straight(robot, -float(np.hypot(*(q[i, :2] - robot[:2]))), tr.step)
            return np.vstack([back, [[q[i, 0], q[i, 1], h[i]],
                                     [ends[i, 0], ends[i, 1], h[i]]]])
    return None


#: Angles of the first block of a pivot's turn tested at once (the next ones double).
PIVOT_BLOCK = 32


def _first_blocked(line: FloatArray, angles: FloatArray, tr: _Transit,
                   box: FloatArray) -> NDArray[np.int_]:
    """Where each pose of ``line`` ``(m, 3)`` turning in place first collides: ``(m, 2)``.

    The index in ``angles`` of the first heading (the pose's plus, then minus, each angle)
    at which the footprint is not free, ``angles.size`` if none: each turn is tested in
    blocks of growing size, and no further once it has collided.
    """
    size = angles.size
    first = np.full(2 * line.shape[0], size)
    base = np.repeat(line, 2, axis=0)  # row 2i: point i turning left, 2i + 1: right
    left = np.tile([True, False], line.shape[0])
    start, block = 0, PIVOT_BLOCK
    while start < size:
        rows = np.flatnonzero(first == size)
        if rows.size == 0:
            break
        ang = angles[start: start + block]
        b = base[rows]
        heads = np.where(left[rows, None], b[:, 2:3] + ang, b[:, 2:3] - ang)
        poses = np.concatenate([np.repeat(b[:, None, :2], ang.size, axis=1),
                                heads[..., None]], -1)
        ok = tr.free_each(poses.reshape(-1, 3), box).reshape(rows.size, ang.size)
        hit = ~ok.all(axis=1)
        first[rows[hit]] = start + np.argmin(ok[hit], axis=1)
        start, block = start + ang.size, 2 * block
    return first.reshape(-1, 2)


def _turn_free(pose: FloatArray, c: FloatArray, tr: _Transit) -> bool:
    """Whether the robot may turn in place at ``pose``: its turning disc free, off the box."""
    return bool(np.hypot(*(pose[:2] - c)) >= tr.standoff - 1e-9
                and discs_free_each(pose[None, :2], tr.reach + tr.pad, tr.scene.obstacles,
                                    tr.scene.box).all())


def _transit(box: FloatArray, robot_from: FloatArray, robot_to: FloatArray,
             tr: _Transit, back: FloatArray | None | bool = None) -> FloatArray | None:
    """The robot's poses of a repositioning (module docs), or None if none is free.

    ``back``: :func:`_leave` of ``robot_from`` when already known (False: known to be
    None).
    """
    c = np.asarray(box[:2], float)
    left = _leave(robot_from, c, tr, box) if back is None else back
    if isinstance(left, bool) or left is None:
        return None
    return _round_way(box, robot_to, tr, left)


def _round_way(box: FloatArray, robot_to: FloatArray, tr: _Transit,
               back: FloatArray, ahead: FloatArray | None | bool = None
               ) -> FloatArray | None:
    """Off the box along ``back``, round it (or by the grid route), onto ``robot_to``.

    ``ahead``: :func:`_leave` of ``robot_to`` when already known (False: known to be None).
    """
    c = np.asarray(box[:2], float)
    if ahead is None:
        ahead = _leave(robot_to, c, tr, box)
    if isinstance(ahead, bool) or ahead is None:
        return None
    ahead = ahead[::-1]
    a, b = back[-1, :2], ahead[0, :2]
    best: FloatArray | None = None
    routes = [_onto(_round(a, b, c, sense, tr.step), float(back[-1, 2]), float(ahead[0, 2]))
              for sense in (1, -1)]
    # the shorter free way round (the first on a tie): the shorter tested first, the other
    # only if it is not free (it mostly is)
    lengths = [_length(route[:, :2]) for route in routes]
    for n in ((0, 1) if lengths[0] <= lengths[1] else (1, 0)):
        if tr.free(routes[n], box):
            best = routes[n]
            break
    if best is not None:
        middle = best
    else:
        grid = _grid_route(a, b, c, tr)
        if grid is None:
            return None
        middle = _drive(grid, float(back[-1, 2]), float(ahead[0, 2]))
        if not tr.free(middle, box):
            return None
    shift = middle[-1, 2] - ahead[0, 2]
    return np.vstack([back, middle[1:], ahead[1:] + np.array([0.0, 0.0, shift])])


def _length(points: FloatArray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


@dataclass(frozen=True)
class _Face:
    """One face's push: its offset, bounds, free poses, moves and goal placements."""

    face: int
    offset: tuple[float, float]
    k_range: tuple[float, float]
    scene: Scene
    grid: MoveGrid
    goal: ShotGoal


@dataclass(frozen=True)
class _Problem:
    """The faces, how to reposition, the binning and the costs."""

    faces: dict[int, _Face]
    transit: _Transit
    resolution: float
    bins: int
    reposition_cost: float
    weight: float
    goal_xy: FloatArray
    switch_cost: dict[int, float]  # the least a repositioning off each face costs
    pair_cost: dict[tuple[int, int], float]  # the same from one face to another
    #: A goal pose's box headings (one, or those its symmetry stands for); None: a position.
    goal_headings: FloatArray | None = None
    #: The largest ``|k|`` of any face, 1/m: the box turns at most this per metre pushed.
    k_turn: float = np.inf

    def cell(self, robot: FloatArray, face: int) -> tuple[int, int, int, int]:
        """The cell of a node: the box's position and heading, and the face."""
        return self._cell(*self._box(robot, face), face)

    def heuristic(self, robot: FloatArray, face: int) -> float:
        """The box's straight-line distance to its goal or its turn still needed, weighted.

        For a goal pose, the box's heading error (the least over the headings the goal
        stands for) divided by :attr:`k_turn`: the box turns with the robot, at most
        ``k_turn`` per metre pushed, and not at all while the robot repositions.
        """
        return self._heuristic(*self._box(robot, face))

    def cell_and_heuristic(self, robot: FloatArray, face: int
                           ) -> tuple[tuple[int, int, int, int], float]:
        """:meth:`cell` and :meth:`heuristic` of a node, the box's pose found once."""
        box = self._box(robot, face)
        return self._cell(*box, face), self._heuristic(*box)

    def _box(self, robot: FloatArray, face: int) -> tuple[float, float, float]:
        """The box's pose ``(x, y, theta)`` pushed on ``face`` from ``robot``.

        :func:`box_from_robot`'s arithmetic on floats (the same operations, in order).
        """
        px, py, th = robot.tolist()
        d, yo = self.faces[face].offset
        c1, s1 = math.cos(th), math.sin(th)
        return px + c1 * d - s1 * yo, py + s1 * d + c1 * yo, th - face * QUARTER_TURN

    def _cell(self, x: float, y: float, th: float, face: int) -> tuple[int, int, int, int]:
        turn = 2 * math.pi
        return (math.floor(x / self.resolution), math.floor(y / self.resolution),
                math.floor(th % turn / turn * self.bins) % self.bins, face)

    def _heuristic(self, x: float, y: float, th: float) -> float:
        h = float(np.hypot(x - self.goal_xy[0], y - self.goal_xy[1]))
        if self.goal_headings is not None:
            err = np.abs(np.remainder(self.goal_headings - th + np.pi, 2 * np.pi) - np.pi)
            h = max(h, float(err.min()) / self.k_turn)
        return self.weight * h


_Move = PathSegment | Repositioning | None
_Node = tuple[FloatArray, int, int, "_Move | _Pending"]


def _steps(nodes: list[_Node], i: int, tail: PushPath,
           prob: _Problem) -> tuple[PushPhase | Repositioning, ...]:
    """The plan's steps from the start to node ``i`` and then ``tail``."""
    chain: list[_Node] = []
    while i >= 0:
        chain.append(nodes[i])
        i = nodes[i][2]
    chain.reverse()
    steps: list[PushPhase | Repositioning] = []
    start, face = chain[0][0], chain[0][1]
    segs: list[PathSegment] = []

    def close(end_tail: PushPath) -> None:
        f = prob.faces[face]
        path = join_path(start, segs, end_tail, f.offset)
        if path.length > 0:
            steps.append(PushPhase(face, path, f.k_range))

    for pose, f, _, move in chain[1:]:
        if isinstance(move, Repositioning):
            close(PushPath(tuple(start), (), prob.faces[face].offset))
            steps.append(move)
            start, face, segs = pose, f, []
        elif isinstance(move, PathSegment):
            segs.append(move)
    close(tail)
    return tuple(steps)


def _switch_costs(faces: dict[int, _Face], tr: _Transit, fixed: float
                  ) -> tuple[dict[int, float], dict[tuple[int, int], float]]:
    """Lower bounds on the cost of repositioning off each face, and per pair of faces.

    ``fixed`` plus the two back-offs plus the shortest way between the two standoff
    points outside the standoff disc: the arc when both lie on the circle, else the chord
    (the cost of the repositioning round the box where nothing is in the way). Per face,
    the least over the other faces (inf: no other face).
    """
    box = np.zeros(3)
    ends = {}
    for k, f in faces.items():
        robot = robot_from_box(box, k, f.offset)
        back = _backoff(robot, box[:2], tr.standoff)
        ends[k] = (back, robot[:2] - back * np.array([np.cos(robot[2]), np.sin(robot[2])]))
    out, pairs = {}, {}
    for k in faces:
        best = np.inf
        for j in faces:
            if j == k:
                continue
            (ba, a), (bb, b) = ends[k], ends[j]
            on_circle = max(abs(np.hypot(*a) - tr.standoff), abs(np.hypot(*b) - tr.standoff))
            sweep = abs(float(wrap_angle(np.arctan2(b[1], b[0]) - np.arctan2(a[1], a[0]))))
            way = tr.standoff * sweep if on_circle < 1e-9 else float(np.hypot(*(b - a)))
            pairs[k, j] = fixed + ba + bb + way
            best = min(best, ba + bb + way)
        out[k] = fixed + best
    return out, pairs


@dataclass(frozen=True)
class _Pending:
    """A switch not yet planned: the repositioning is found when its node is first popped.

    ``robot`` is the robot's pose in contact on ``from_face`` of the box at ``box``;
    ``g`` the cost of the plan up to there.
    """

    from_face: int
    to_face: int
    box: FloatArray = field(compare=False)
    robot: FloatArray = field(compare=False)
    g: float


def _children(pose: FloatArray, face: int, move: _Move, prob: _Problem, budget: float,
              g: float = 0.0, arcs: FloatArray | None = None
              ) -> list[tuple[tuple[FloatArray, int, _Move | _Pending, float], FloatArray]]:
    """The children of a node, each with the poses that must be free for it to be one.

    Pushes on its face (the move's checked poses), then switches to the others (the
    robot's pose on the other face). Switches are not tried when ``reposition_cost``
    plus the heuristic reaches ``budget`` (what a child may cost and still lead to a
    cheaper plan). A switch is a :class:`_Pending` child costed at its repositioning's
    lower bound (``pair_cost``): its way round the box is planned only if the search
    reaches it (:func:`_resolve`). ``arcs``: the moves' checked poses from ``pose``
    (:meth:`~motioncone.planning.search.MoveGrid.after_all`) when already made.
    """
    f = prob.faces[face]
    if arcs is None:
        arcs = f.grid.after_all(pose)
    out: list[tuple[tuple[FloatArray, int, _Move | _Pending, float], FloatArray]] = [
        ((arc[-1], face, seg, f.grid.step), arc) for seg, arc in zip(f.grid.moves, arcs,
                                                                     strict=True)]
    # no switch right after a repositioning (two in a row are one), nor when none can pay
    if isinstance(move, Repositioning) or (
            prob.switch_cost[face] + prob.heuristic(pose, face) >= budget):
        return out
    box = box_from_robot(pose, face, f.offset)
    others = [j for j in prob.faces if j != face]
    # robot_from_box of each other face, at once (the same arithmetic per face)
    th = np.array([float(box[2]) + j * QUARTER_TURN for j in others])
    d = np.array([prob.faces[j].offset[0] for j in others])
    yo = np.array([prob.faces[j].offset[1] for j in others])
    c, s = np.cos(th), np.sin(th)
    targets = np.stack([box[0] - c * d + s * yo, box[1] - s * d - c * yo, th], axis=-1)
    for j, target in zip(others, targets, strict=True):
        out.append(((target, j, _Pending(face, j, box, pose, g), prob.pair_cost[face, j]),
                    target[None]))
    return out


def _resolve(pending: _Pending, prob: _Problem,
             leaves: dict[tuple[float, ...], FloatArray | bool]) -> Repositioning | None:
    """The repositioning of a pending switch, or None when the robot cannot get round.

    ``leaves`` caches :func:`_leave` per contact (the robot's and the box's pose; False:
    none): the way off a node's face is shared by its switches, the way onto a face by
    the switches to it from the other faces.
    """
    target = robot_from_box(pending.box, pending.to_face, prob.faces[pending.to_face].offset)
    boxed = pending.box.tolist()
    keys = [(*r.tolist(), *boxed) for r in (pending.robot, target)]
    if any(leaves.get(k) is False for k in keys):
        return None  # no way off this contact, or none onto that one
    todo = [n for n in (0, 1) if keys[n] not in leaves and keys[n] not in keys[:n]]
    if todo:  # the straight backs off this contact and onto that one, tested together
        robots = [(pending.robot, target)[n] for n in todo]
        c = pending.box[:2]
        backs, free, turns = _backs(robots, c, prob.transit)
        # then the way onto the new face first (the one that most often fails): where
        # there is none, the way off is not needed
        for at in reversed(range(len(todo))):
            left = _off(robots[at], backs[at], free[at], turns[at], c, prob.transit,
                        pending.box)
            leaves[keys[todo[at]]] = False if left is None else left
            if left is None:
                return None
    back = leaves[keys[0]]
    if isinstance(back, bool):
        return None
    way = _round_way(pending.box, target, prob.transit, back, leaves[keys[1]])
    return None if way is None else Repositioning(pending.from_face, pending.to_face, way,
                                                  pending.box)


def _try_shot(nodes: list[_Node], i: int, g: float, prob: _Problem, steps: Any,
              cost: float, table: ShotTable | None = None) -> tuple[Any, float, float]:
    """The plan through node ``i`` and its shot, if it beats ``cost``; its heuristic.

    A plan from the node either pushes on to the goal on this face (no shorter than the
    shot's shortest candidate, free or not) or repositions again (no cheaper than the
    face's least repositioning, :func:`_switch_costs`, plus the box's distance): the
    heuristic is the smaller of the two.
    """
    pose, face = nodes[i][0], nodes[i][1]
    f = prob.faces[face]
    tail, shortest = bounded_shot(pose, f.goal, f.scene, cost - g - COST_TOL, table)
    plain = prob.heuristic(pose, face)
    refined = max(plain, min(prob.weight * shortest, prob.switch_cost[face] + plain))
    if tail is not None and g + tail.length < cost - COST_TOL:
        return _steps(nodes, i, tail, prob), g + tail.length, refined
    return steps, cost, refined


def _child_tables(kids: list[Any], prob: _Problem, cost: float) -> list[ShotTable | None]:
    """The shots of the children ``((child, face, ...), cell, g, h)``, batched.

    One batch per number of free goal headings (one batch when every face has as many),
    so an expansion costs one call instead of one shot per child. Candidates that cannot
    beat ``cost`` (the best plan's) from a child are not checked for collisions.
    """
    out: list[ShotTable | None] = [None] * len(kids)
    groups: dict[int, list[int]] = {}
    for n, ((_, j, _, _), *_) in enumerate(kids):
        size = prob.faces[j].goal.headings.size
        if size:
            groups.setdefault(size, []).append(n)
    for members in groups.values():
        poses = np.array([kids[n][0][0] for n in members])
        faces = [prob.faces[kids[n][0][1]] for n in members]
        goals = [f.goal for f in faces]
        tables = coarse_passed(poses, shot_tables(poses, goals), goals, [f.scene for f in faces],
                               [cost - kids[n][2] - COST_TOL for n in members])
        for n, t in zip(members, tables, strict=True):
            out[n] = t
    return out


def _exact_first(start: FloatArray, face: int, prob: _Problem) -> tuple[Any, float]:
    """The exact shortest forward push on the start face when it is free, as a plan.

    For a goal pose, the shortest free one to any of the headings it stands for.
    """
    f = prob.faces[face]
    goal = f.goal.goal
    targets = ([np.array([goal[0], goal[1], th]) for th in f.goal.headings]
               if goal.shape == (3,) else [goal])
    paths = [p for p in (free_shortest(start, t, f.k_range, f.scene, f.goal.collision_step)
                         for t in targets) if p is not None]
    if not paths:
        return (), np.inf
    path = min(paths, key=lambda p: p.length)
    return (PushPhase(face, path, f.k_range),), path.length


#: Stands for the repositioning of a pending switch not yet planned (:func:`_prepare`).
_UNPLANNED = Repositioning(0, 0, np.zeros((1, 3)), np.zeros(3))
#: Nodes whose children are prepared together (:func:`_prepare`): the one expanded and
#: up to this many minus one of those likely to be expanded next ...
PREPARE_BATCH = 12
#: ... one more every this many expansions, from one (a short search wastes none).
PREPARE_RAMP = 2


def _prepare(batch: list[tuple[FloatArray, int, Any, float, bool]], prob: _Problem,
             cost: float, closed: set[Any], best: dict[Any, float]) -> list[list[Any]]:
    """Every child of each node ``(pose, face, move, g)``, tested and shot, in one go.

    For several nodes at once, before the search's bookkeeping filters the children: per
    node, a list of ``(kid, free, table)``, ``kid`` being ``(child, cell, g, h)`` (the
    child as :func:`_children` gives it, its cell, its cost and its heuristic), ``free``
    whether the poses it needs are free and ``table`` its shot's
    (:func:`_child_tables`) if so. Each child's collision test and shot table depend on
    its pose alone, and a table made within the budget of ``cost`` serves any later one
    (:func:`coarse_passed`; a candidate it has not checked is checked by the shot), so
    :func:`_open_kids` then gives what testing and shooting at the node's expansion would.
    A child that the search's state already rules out (a closed cell; for a node whose
    cost ``g`` is final, a cheaper way to its cell or the best plan's cost) is neither
    tested nor shot: cells only close, and the bests and the plan's cost only fall. It
    is given as not free (``free`` False: not to be queued).
    """
    kids: list[Any] = []
    tests: list[Any] = []
    owners: list[int] = []
    out: list[list[Any]] = [[] for _ in batch]
    arcs: list[Any] = [None] * len(batch)
    by_face: dict[int, list[int]] = {}
    for n, b in enumerate(batch):
        by_face.setdefault(b[1], []).append(n)
    for face, members in by_face.items():  # every node's moves on a face, at once
        poses = np.array([batch[n][0] for n in members])
        made = compose(poses[:, None, None, :], prob.faces[face].grid.stacked[None])
        for n, a in zip(members, made, strict=True):
            arcs[n] = a
    for n, (pose, face, move, g, final) in enumerate(batch):
        for k, test in _children(pose, face, move, prob, cost - g, g, arcs[n]):
            cell, h = prob.cell_and_heuristic(k[0], k[1])
            g_new = g + k[3]
            kid = (k, cell, g_new, h)
            if cell in closed or (final and (g_new >= best.get(cell, np.inf) - COST_TOL
                                             or g_new + h >= cost - COST_TOL)):
                out[n].append((kid, False, None))
                continue
            kids.append(kid)
            tests.append((prob.faces[k[1]].scene, test, True))
            owners.append(n)
    if not kids:
        return out
    free = [bool(ok.all()) for ok in free_groups(tests)]
    ready = [kid for kid, ok in zip(kids, free, strict=True) if ok]
    tables = iter(_child_tables(ready, prob, cost))
    for kid, ok, n in zip(kids, free, owners, strict=True):
        out[n].append((kid, ok, next(tables) if ok else None))
    return out


def _open_kids(prepared: list[Any], pose: FloatArray, face: int, move: Any, prob: _Problem,
               cost: float, g: float, closed: set[Any], best: dict[Any, float]
               ) -> tuple[list[Any], list[ShotTable | None]]:
    """The free children of a node worth queueing, ``(child, cell, g, h)``, and their shots.

    From :func:`_prepare`'s: those that neither a closed cell, nor a cheaper way to their
    cell, nor the best plan's cost rules out (switches only where :func:`_children` would
    still make them at this cost).
    """
    switches = not (isinstance(move, Repositioning)
                    or prob.switch_cost[face] + prob.heuristic(pose, face) >= cost - g)
    kids, tables = [], []
    for (k, cell, _, h), ok, table in prepared:
        if not ok or (isinstance(k[2], _Pending) and not switches):
            continue
        g_new = g + k[3]
        if not (cell in closed or g_new >= best.get(cell, np.inf) - COST_TOL
                or g_new + h >= cost - COST_TOL):
            kids.append((k, cell, g_new, h))
            tables.append(table)
    return kids, tables


def _switch_shot(child: FloatArray, j: int, prob: _Problem, budget: float,
                 table: ShotTable | None, h: float) -> tuple[Any, float]:
    """A pending switch's shot on face ``j`` within ``budget``, and its refined heuristic."""
    fj = prob.faces[j]
    tail, shortest = bounded_shot(child, fj.goal, fj.scene, budget, table)
    return tail, max(h, min(prob.weight * shortest, prob.switch_cost[j] + h))


def _by_plain_f(heap: list[Any]) -> list[Any]:
    """The open list ordered by the plain ``f`` (its second entry) from now on."""
    heap = [(e[1], *e[1:]) for e in heap]
    heapq.heapify(heap)
    return heap


def _search(start: FloatArray, start_face: int, prob: _Problem,
            limits: tuple[int, int],
            leaves: dict[tuple[float, ...], FloatArray | bool] | None = None,
            first: tuple[Any, float] | None = None
            ) -> tuple[Status, tuple[Any, ...], float, int]:
    """The hybrid A* over box poses and faces: status, steps, cost and expansions.

    A switch enters the open list at its repositioning's lower bound and is planned when
    first popped (:func:`_resolve`); it then goes back in at its true cost, shot, or is
    dropped. Only planned nodes are expanded or count as a cell's best. A switch's shot
    is tried once, when it is made: a shot that missed then misses again within any
    budget no larger (the same candidates or fewer, the same tests), so the switch goes
    back in with that shot's heuristic. A node's children are made, tested and shot with
    those of the next few nodes of the open list (:func:`_prepare`): the same children
    and shots, in fewer and larger batches. ``leaves``: :func:`_resolve`'s cache, and
    ``first``: :func:`_exact_first`, when known: shared by the searches of one scene (the
    ways off and onto a contact and the exact first push do not depend on the step).
    """
    max_expansions, improve = limits
    nodes: list[_Node] = [(start, start_face, -1, None)]
    steps, cost = _exact_first(start, start_face, prob) if first is None else first
    best = {prob.cell(start, start_face): 0.0}
    closed: set[tuple[int, int, int, int]] = set()
    inflate = FIRST_WEIGHT if prob.goal_headings is not None else 1.0
    h0 = prob.heuristic(start, start_face)
    heap = [(h0 if steps else inflate * h0, h0, 0.0, 0)]
    expansions, found_at = 0, (0 if steps else -1)
    shot: set[int] = set()
    tables: dict[int, ShotTable] = {}  # the shots of nodes not yet shot, computed in batches
    # pending switches whose shot missed: the budget it was tried within, its heuristic
    missed: dict[int, tuple[float, float]] = {}
    prepared: dict[int, list[Any]] = {}  # children made before their node's expansion
    leaves = {} if leaves is None else leaves

    def settle(i: int, cell: tuple[int, int, int, int], table: ShotTable | None = None
               ) -> None:  # plan node i's pending repositioning; shoot, queue if it pays
        nonlocal steps, cost, found_at
        pose, face, parent, move = nodes[i]
        assert isinstance(move, _Pending)
        tried, stored = missed.pop(i, None), tables.pop(i, None)
        rep = _resolve(move, prob, leaves)
        if rep is None:
            return
        g = move.g + rep.length + prob.reposition_cost
        if g >= best.get(cell, np.inf) - COST_TOL or g >= cost - COST_TOL:
            return
        best[cell] = g
        nodes[i] = (pose, face, parent, rep)
        shot.add(i)
        if tried is not None and cost - g - COST_TOL <= tried[0]:
            h = tried[1]  # its shot missed within a budget at least this one
        else:
            steps, cost, h = _try_shot(nodes, i, g, prob, steps, cost,
                                       table if table is not None else stored)
            found_at = expansions if found_at < 0 and steps else found_at
        queue(g + h, g, i)

    def queue(f: float, g: float, i: int) -> None:  # by f once a plan is known, else inflated
        heapq.heappush(heap, (f if steps else g + inflate * (f - g), f, g, i))

    def incumbent() -> float:  # the best plan's cost now
        return cost

    relaxed = bool(steps)
    while heap:
        if steps and not relaxed:  # the first plan: on by the plain f, to improve it
            heap, relaxed = _by_plain_f(heap), True
        _, f_val, g, i = heapq.heappop(heap)
        if steps and (f_val >= cost - COST_TOL or expansions - found_at >= improve):
            break
        pose, face, parent, move = nodes[i]
        cell = prob.cell(pose, face)
        if cell in closed or (isinstance(move, _Pending)
                              and g >= best.get(cell, np.inf) - COST_TOL):
            continue
        if isinstance(move, _Pending):  # plan the repositioning now
            settle(i, cell)
            continue
        if i not in shot:
            shot.add(i)
            steps, cost, h = _try_shot(nodes, i, g, prob, steps, cost, tables.pop(i, None))
            found_at = expansions if found_at < 0 and steps else found_at
            if g + h > f_val + COST_TOL:  # the refined heuristic puts it back in line
                queue(g + h, g, i)
                continue
        closed.add(cell)
        if expansions >= max_expansions:
            return (Status.FOUND if steps else Status.EXPANSION_LIMIT), steps, cost, expansions
        expansions += 1
        if i not in prepared:  # this node's children and those of the next few, at once
            _prepare_batch(i, g, heap, nodes, prepared, prob, cost, closed, best, expansions)
        kids, kid_tables = _open_kids(prepared.pop(i), pose, face, move, prob, cost, g, closed,
                                      best)
        _queue_children(kids, kid_tables, i, nodes, prob, best, tables, missed, incumbent,
                        settle, queue)
    return (Status.FOUND if steps else Status.NO_PLAN), steps, cost, expansions


def _prepare_batch(i: int, g: float, heap: list[Any], nodes: list[_Node],
                   prepared: dict[int, list[Any]], prob: _Problem, cost: float,
                   closed: set[tuple[int, int, int, int]],
                   best: dict[tuple[int, int, int, int], float], expansions: int) -> None:
    """Make node ``i``'s children and those of the next few open nodes, into ``prepared``.

    The batch grows with the search (:data:`PREPARE_BATCH`, :data:`PREPARE_RAMP`); nodes
    already prepared or in a closed cell are left out. A pending switch is expanded, if at
    all, after its repositioning: its children hold no switches.
    """
    batch = [(i, g)]
    for e in heap[: 2 * PREPARE_BATCH]:
        n = e[3]
        if len(batch) >= min(PREPARE_BATCH, 1 + expansions // PREPARE_RAMP):
            break
        if n != i and n not in prepared and prob.cell(nodes[n][0], nodes[n][1]) not in closed:
            batch.append((n, e[2]))
    made = _prepare([(nodes[n][0], nodes[n][1], _UNPLANNED if (
        pending := isinstance(nodes[n][3], _Pending)) else nodes[n][3], g_n,
        not pending) for n, g_n in batch], prob, cost, closed, best)
    prepared.update((n, ready) for (n, _), ready in zip(batch, made, strict=True))


def _queue_children(kids: list[Any], kid_tables: list[Any], i: int, nodes: list[_Node],
                    prob: _Problem, best: dict[tuple[int, int, int, int], float],
                    tables: dict[int, ShotTable], missed: dict[int, tuple[float, float]],
                    cost: Callable[[], float], settle: Callable[..., None],
                    queue: Callable[[float, float, int], None]) -> None:
    """Node ``i``'s opened children into the search.

    A switch is shot now and planned if that pays (``settle``), else queued with its
    missed shot; a push child is queued unless a sibling reached its cell first.
    ``cost()``: the incumbent's cost now (a switch settled on the way may lower it).
    """
    for ((child, j, m, _), cc, g_new, h), table in zip(kids, kid_tables, strict=True):
        if isinstance(m, _Pending):  # its shot now; its repositioning if that pays
            budget = cost() - g_new - COST_TOL
            tail, h = _switch_shot(child, j, prob, budget, table, h)
            if g_new + h >= cost() - COST_TOL:
                continue
            nodes.append((child, j, i, m))
            if tail is not None:
                settle(len(nodes) - 1, cc, table)
            else:
                missed[len(nodes) - 1] = budget, h
                if table is not None:
                    tables[len(nodes) - 1] = table
                queue(g_new + h, g_new, len(nodes) - 1)
            continue
        if g_new >= best.get(cc, np.inf) - COST_TOL or g_new + h >= cost() - COST_TOL:
            continue  # a sibling reached the cell first
        best[cc] = g_new
        nodes.append((child, j, i, m))
        if table is not None:
            tables[len(nodes) - 1] = table
        queue(g_new + h, g_new, len(nodes) - 1)


def _pushes(push: Any) -> tuple[PushConfiguration, ...]:
    """Four pushes, one per face: :func:`face_pushes` of one push, or four given."""
    if isinstance(push, PushConfiguration):
        return face_pushes(push)
    pushes = tuple(push) if isinstance(push, Sequence) else ()
    if len(pushes) != 4 or not all(isinstance(p, PushConfiguration) and p.shape == ()
                                   for p in pushes):
        raise ValueError(f"push must be a PushConfiguration or four of them (one per face), "
                         f"got {push!r}")
    return pushes


def _face_bounds(pushes: tuple[PushConfiguration, ...],
                 bounds: Any) -> list[tuple[float, float] | None]:
    """``(k_min, k_max)`` per face: :func:`planning_bounds` of its push, or given.

    None for a face whose bounds leave no turn on one side (:func:`steering_limits`).
    """
    if bounds is None:
        return [steering_limits(planning_bounds(p)) for p in pushes]
    given = list(bounds) if isinstance(bounds, Sequence) else []
    if len(given) != 4:
        raise ValueError(f"bounds must be four (k_min, k_max) pairs or CurvatureBounds "
                         f"(one per face), got {bounds!r}")
    return [steering_limits(b) for b in given]


def _faces(faces: Any, start_face: Any, steer: list[tuple[float, float] | None]
           ) -> tuple[tuple[int, ...], int, bool]:
    """The faces that may be pushed, the one in contact at the start, whether it cannot steer.

    A face whose bounds leave no turn on one side (``steer`` None) is not pushed; on the
    start face that is the answer (``unsteerable``), once the options are checked.
    """
    if isinstance(faces, (str, bytes)) or not isinstance(faces, (Sequence, np.ndarray)):
        raise ValueError(f"faces must be a sequence of integers 0 to 3, got {faces!r}")
    fs = tuple(faces)
    if not fs or any(not isinstance(f, (int, np.integer)) or isinstance(f, bool)
                     or f not in FACES for f in fs):
        raise ValueError(f"faces must be integers 0 to 3, got {faces!r}")
    if (not isinstance(start_face, (int, np.integer)) or isinstance(start_face, bool)
            or start_face not in fs):
        raise ValueError(f"start_face must be one of faces {fs}, got {start_face!r}")
    f0, unsteerable = int(start_face), steer[int(start_face)] is None
    return (tuple(sorted({int(f) for f in fs if unsteerable or steer[int(f)] is not None})),
            f0, unsteerable)


def _shot_goal(goal: FloatArray, face: int, k_range: tuple[float, float], headings: int,
               candidates: int, collision_step: float, scene: Scene,
               goal_symmetry: str | None) -> ShotGoal:
    """The robot's free final headings on ``face`` for the box's goal.

    A goal pose stands for one box heading or, under ``goal_symmetry``, two or four.
    """
    if goal.shape == (3,):
        heads = goal_headings(float(goal[2]), goal_symmetry) + face * QUARTER_TURN
    else:
        heads = np.linspace(-np.pi, np.pi, headings, endpoint=False)
    rg = robot_goals(goal[:2], heads, scene.offset)
    free = scene.free_each(rg)
    return placed(ShotGoal(goal, k_range, heads[free], candidates, collision_step), scene)


def plan_repositioning_push(
    push: PushConfiguration | Sequence[PushConfiguration], start: ArrayLike, goal: ArrayLike,
    *, workspace: ArrayLike, obstacles: Sequence[Any] = (),
    faces: Sequence[int] = FACES, start_face: int = 0, bounds: Any = None,
    robot: Any = None, goal_symmetry: str | None = None, clearance: float = 0.05,
    reposition_cost: float = 1.0, push_speed: float = 0.5, travel_speed: float = 0.5,
    turn_rate: float = 1.0, step: float = 0.4, xy_resolution: float = 0.2,
    heading_bins: int = 48, shot_headings: int = 36, shot_candidates: int = 4,
    heuristic_weight: float = 1.0, collision_step: float | None = None,
    transit_resolution: float = 0.1, max_expansions: int = 20_000,
    improve_expansions: int = 100, refine: int = 1,
) -> PushPlan:
    """Pushes and repositionings that bring the box to its goal (module docs).

    Parameters
    ----------
    push : PushConfiguration or sequence of four
        Face 0's push (the others by :func:`face_pushes`) or one push per face.
    start : array_like, shape (3,)
        The robot's start pose ``(x, y, theta)`` in W, the box on its bumper on
        ``start_face``.
    goal : array_like, shape (2,) or (3,)
        The box's goal position (heading free) or the pose of its frame B, in W.
    workspace : array_like, shape (4,)
        ``(x_min, x_max, y_min, y_max)``: the robot's footprint and the box stay inside,
        metres.
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        Obstacles the robot's footprint and the box avoid (true shapes), pushing and
        repositioning.
    faces : sequence of int, optional
        The faces that may be pushed (default all four; ``(0,)``: forward pushes only).
        Of these, one whose bounds leave no turn on one side
        (:func:`~motioncone.planning.paths.steering_limits`) is not pushed.
    start_face : int, optional
        The face on the bumper at the start (default 0).
    bounds : sequence of four, optional
        ``(k_min, k_max)`` or :class:`~motioncone.CurvatureBounds` per face (default
        :func:`~motioncone.planning.planning_bounds` of each face's push).
    robot : optional
        The robot's footprint in R (:func:`~motioncone.planning.world.footprint_of`: a
        ``Robot``, ``(x, y, half_x, half_y)`` or a rectangular ``RobotBody``; default the
        Husky's body behind the bumper line). The box is each face's push's ``depth x
        width``. Both are tested as the rectangles they are (module docs).
    goal_symmetry : None, "pi" or "half_pi", optional
        For a goal pose: the box's heading as given (None, the default), modulo pi (a box
        whose opposite faces are alike) or modulo pi / 2 (a square box).
    clearance : float, optional
        Gap between the robot's turning disc and the box's corners while the robot drives
        round the box, metres.
    reposition_cost : float, optional
        Fixed cost of a repositioning, metres (default 1), >= 0.
    push_speed, travel_speed, turn_rate : float, optional
        Speeds of the time estimate: m/s pushing, m/s and rad/s repositioning.
    step, xy_resolution, heading_bins, shot_headings, shot_candidates, heuristic_weight
        As in :func:`~motioncone.planning.plan_push_path`.
    collision_step : float, optional
        Spacing of the collision checks, metres; default None: as in
        :func:`~motioncone.planning.plan_push_path` (the tests conservative by at most
        :data:`~motioncone.planning.search.SWEEP_EXCESS`, 1 cm).
    transit_resolution : float, optional
        Cell of the repositioning's fallback grid, metres (default 0.1).
    max_expansions : int, optional
        Give up (status ``EXPANSION_LIMIT``) after this many expansions (default 20000).
    improve_expansions : int, optional
        After the first plan, expand at most this many more nodes looking for a cheaper
        one (default 100; the search stops earlier when no open node can beat it under
        the heuristic). On the paper's scene 100 found the same plans as 300 or 1000
        (``benchmarks/bench_paths.py``).
    refine : int, optional
        Coarse to fine: when the search proves that no plan exists with moves of
        ``step``, it searches again with moves of ``step / 2``, then ``step / 4``, up to
        this many times (default 1; 0: ``step`` only). ``NO_PLAN`` is then proven at the
        finest step tried; ``expansions`` counts every search.

    Returns
    -------
    PushPlan

    Raises
    ------
    ValueError
        Naming the parameter that is malformed.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
    >>> plan = plan_repositioning_push(PAPER_PUSH, (-2, 1, 0), (0, 0),
    ...                                workspace=PAPER_WORKSPACE)
    >>> str(plan.status), [p.face for p in plan.phases], len(plan.repositionings)
    ('found', [0, 3], 1)
    """
    t0 = time.perf_counter()
    s = as_float_array("start", start, meaning="robot pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="box goal (x, y[, theta])")
    if s.shape != (3,):
        raise ValueError(f"start must have shape (3,), got shape {s.shape}")
    if g.shape not in ((2,), (3,)):
        raise ValueError(f"goal must have shape (2,) or (3,), got shape {g.shape}")
    pushes = _pushes(push)
    steer = _face_bounds(pushes, bounds)
    fs, f0, unsteerable = _faces(faces, start_face, steer)
    ks = [(-1.0, 1.0) if b is None else b for b in steer]
    prints = [footprint_of(p, robot) for p in pushes]
    k_abs = max((max(-b[0], b[1]) for b in steer if b is not None), default=1.0)
    h_step, pad = sweep_step(max(prints, key=lambda f: f.box_reach), k_abs,
                             collision_spacing(collision_step))
    num = {n: positive(n, v) for n, v in (
        ("step", step), ("xy_resolution", xy_resolution), ("collision_step", h_step),
        ("transit_resolution", transit_resolution), ("push_speed", push_speed),
        ("travel_speed", travel_speed), ("turn_rate", turn_rate))}
    ints = {n: int(positive(n, v, True)) for n, v in (
        ("heading_bins", heading_bins), ("shot_headings", shot_headings),
        ("shot_candidates", shot_candidates), ("max_expansions", max_expansions))}
    extra = {n: as_scalar(n, v, lower=0.0) for n, v in (
        ("clearance", clearance), ("reposition_cost", reposition_cost),
        ("heuristic_weight", heuristic_weight), ("improve_expansions", improve_expansions),
        ("refine", refine))}
    if extra["refine"] != int(extra["refine"]):
        raise ValueError(f"refine must be a whole number of finer searches >= 0, got "
                         f"{refine!r}")
    table, shared = {}, {}
    for k in fs:
        off = (float(pushes[k].d_ro), float(pushes[k].y_o))
        key = (off, ks[k], k if g.shape == (3,) else None)  # faces that shoot alike share
        if key not in shared:
            scene = make_scene(obstacles, workspace, prints[k], pad)
            shared[key] = scene, _shot_goal(g, k, ks[k], ints["shot_headings"],
                                            ints["shot_candidates"], num["collision_step"],
                                            scene, goal_symmetry)
        table[k] = _Face(k, off, ks[k], shared[key][0],
                         move_grid(num["step"], num["xy_resolution"], ints["heading_bins"],
                                   ks[k], num["collision_step"]), shared[key][1])
    tr = _transit_of(table[f0].scene, prints[0], extra["clearance"], num["transit_resolution"])
    prob = _Problem(table, tr, num["xy_resolution"], ints["heading_bins"],
                    extra["reposition_cost"], extra["heuristic_weight"], g[:2],
                    *_switch_costs(table, tr, extra["reposition_cost"]),
                    goal_headings(float(g[2]), goal_symmetry) if g.shape == (3,) else None,
                    max(max(-ks[k][0], ks[k][1]) for k in fs))
    status = Status.UNSTEERABLE if unsteerable else end_status(
        s, g if g.shape == (2,) else np.array([g[0], g[1], g[2] + f0 * QUARTER_TURN]),
        table[f0].scene)
    if status is not None:
        steps, cost, n = (), np.inf, 0
    elif not any(f.goal.headings.size for f in table.values()):
        status, steps, cost, n = Status.GOAL_IN_COLLISION, (), np.inf, 0
    else:
        leaves: dict[tuple[float, ...], FloatArray | bool] = {}
        first = _exact_first(s, f0, prob)
        status, steps, cost, n = _search(s, f0, prob, (ints["max_expansions"],
                                                       int(extra["improve_expansions"])),
                                         leaves, first)
        for k in range(int(extra["refine"])):  # no plan at this step: the next finer one
            if status != Status.NO_PLAN:
                break
            fine = {j: replace(f, grid=move_grid(num["step"] / 2 ** (k + 1),
                                                  num["xy_resolution"], ints["heading_bins"],
                                                  f.k_range, num["collision_step"]))
                    for j, f in table.items()}
            status, steps, cost, m = _search(s, f0, replace(prob, faces=fine),
                                             (ints["max_expansions"],
                                              int(extra["improve_expansions"])), leaves,
                                             first)
            n += m
    est = (sum(p.length for p in steps if isinstance(p, PushPhase)) / num["push_speed"]
           + sum(r.duration(num["travel_speed"], num["turn_rate"]) for p in steps
                 if isinstance(r := p, Repositioning))) if steps else np.inf
    return PushPlan(status, steps, tuple(float(v) for v in g), float(cost), float(est), n,
                    time.perf_counter() - t0, goal_symmetry if g.shape == (3,) else None)


def repositioning_path(
    push: PushConfiguration | Sequence[PushConfiguration], box: ArrayLike, from_face: int,
    to_face: int, *, workspace: ArrayLike,
    obstacles: Sequence[Any] = (), robot: Any = None, clearance: float = 0.05,
    transit_resolution: float = 0.1,
) -> Repositioning | None:
    """The robot's way from contact on one face of a still box to contact on another.

    Back off, round the box on the standoff circle or, when both ways are blocked, a
    grid route; approach (module docs).

    Parameters
    ----------
    push : PushConfiguration or sequence of four
        As in :func:`plan_repositioning_push`: each face's ``d_ro`` and ``y_o`` place the
        robot at that face, and the push's ``depth x width`` is the box its footprint
        keeps clear of (a push without a footprint is refused).
    box : array_like, shape (3,)
        The box frame's pose in W.
    from_face, to_face : int
        Faces, 0 to 3.
    workspace, obstacles, robot, clearance, transit_resolution
        As in :func:`plan_repositioning_push`.

    Returns
    -------
    Repositioning or None
        None when the robot cannot get there at this resolution (or cannot stand at
        either end).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
    >>> r = repositioning_path(PAPER_PUSH, (0, 0, 0), 0, 2, workspace=PAPER_WORKSPACE)
    >>> round(r.length, 3), round(float(r.poses[-1, 2] % (2 * np.pi)), 6)
    (3.514, 3.141593)
    """
    b = as_float_array("box", box, meaning="box pose (x, y, theta)")
    if b.shape != (3,):
        raise ValueError(f"box must have shape (3,), got shape {b.shape}")
    for name, face in (("from_face", from_face), ("to_face", to_face)):
        if (isinstance(face, bool) or not isinstance(face, (int, np.integer))
                or face not in FACES):
            raise ValueError(f"{name} must be an integer 0 to 3, got {face!r}")
    pushes = _pushes(push)
    prints = [footprint_of(p, robot) for p in pushes]
    _, pad = sweep_step(prints[0], 0.0, None)
    scene = make_scene(obstacles, workspace, prints[0], pad)
    tr = _transit_of(scene, prints[0], as_scalar("clearance", clearance, lower=0.0),
                     positive("transit_resolution", transit_resolution))
    ends = [robot_from_box(b, f, prints[f].box_centre) for f in (from_face, to_face)]
    if not all(scene.free_each(e[None], pad=0.0, box=False).all() for e in ends):
        return None
    poses = _transit(b, ends[0], ends[1], tr)
    return None if poses is None else Repositioning(int(from_face), int(to_face), poses, b)


def _transit_of(scene: Scene, face0: Shapes, clearance: float,
                resolution: float) -> _Transit:
    """How to reposition in ``scene`` round the box of face 0's footprint."""
    reach = scene.footprint.robot_reach
    return _Transit(reach + face0.box_radius + clearance, reach, scene, 0.05, resolution,
                    face0.box_half)
