r"""Stable-pushing paths around obstacles: a hybrid A* over forward arcs (NumPy only).

The search state is the robot's pose ``(x, y, theta)``; a move drives the robot ``step``
metres forward at one of the three curvatures ``k_max``, ``0`` and ``k_min`` (so every
path holds the sticking constraint ``k_min <= omega / v <= k_max`` with ``v >= 0``); its
cost is the robot's path length. Poses are binned on a grid of ``xy_resolution`` metres
and ``heading_bins`` headings, and a cell is expanded once (the hybrid A* of Dolgov,
Thrun, Montemerlo and Diebel, 2008). A pose is free when the robot's footprint (the
rectangle behind its bumper line, at the robot's heading) and the object (its ``depth x
width`` rectangle, centred at ``p_o = p_r + R(theta) (d_ro, y_o)``) lie inside the
rectangular workspace and clear of every
:class:`~motioncone.planning.EllipticalObstacle` and
:class:`~motioncone.planning.world.PolygonalObstacle`, tested as the shapes they are
(:mod:`~motioncone.planning.collision`); moves and paths are checked every
``collision_step`` metres, with a clearance that covers the motion between the samples
(conservative by at most :data:`SWEEP_EXCESS`).

The goal is reached only by an *analytic shot*: from an expanded pose, the shortest
obstacle-free paths of :mod:`~motioncone.planning.paths` to the object's goal (for a goal
position, the best word at each of ``shot_headings`` final headings, local minima first)
are checked, and the first free one ends the search, so the object ends exactly on its
goal. The first shot is from the start: without obstacles in the way the answer is the
analytic shortest path. When every reachable cell has been expanded without a free shot
the result says that no path exists at this resolution.
"""

from __future__ import annotations

import functools
import heapq
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array
from ..bounds import CurvatureBounds
from ..outcome import Status
from ..poses import compose
from ..push import PushConfiguration
from .collision import (
    clear_of_ellipse_rows,
    ellipse_rows,
    rectangle_corners,
    rectangles_clear_of_polygons,
)
from .limits import one_push, planning_bounds
from .paths import (
    POSE_WORDS,
    PathSegment,
    PushPath,
    SampleRuns,
    advance,
    goal_centres,
    object_from_robot,
    offset_push_path,
    pose_word_lengths,
    robot_goals,
    sample_paths,
    steering_limits,
)
from .world import (
    EllipticalObstacle,
    PolygonalObstacle,
    Shapes,
    as_workspace,
    footprint_of,
    goal_headings,
    split_obstacles,
)

__all__ = ["PathSearchResult", "plan_push_path"]

#: What :attr:`PathSearchResult.status` may say.
STATUSES = (Status.FOUND, Status.NO_PLAN, Status.EXPANSION_LIMIT, Status.START_IN_COLLISION,
            Status.GOAL_IN_COLLISION, Status.START_OUTSIDE_WORKSPACE,
            Status.GOAL_OUTSIDE_WORKSPACE, Status.UNSTEERABLE)
#: A move's cost must beat a cell's best by this much (metres) to reopen it.
COST_TOL = 1e-9
BoolArray = NDArray[np.bool_]
#: Spacing (metres) of the quick collision pass over an analytic shot before the full one.
COARSE_STEP = 0.3


@dataclass(frozen=True)
class PathSearchResult:
    """What :func:`plan_push_path` found, or why it found nothing.

    Parameters
    ----------
    status : Status
        :attr:`~motioncone.outcome.Status.FOUND`; ``NO_PLAN`` (every reachable cell
        expanded, no free shot: no path at this resolution); ``EXPANSION_LIMIT``
        (undecided: the search stopped at ``max_expansions``); ``START_OUTSIDE_WORKSPACE``
        (the robot's footprint or the object at the start); ``START_IN_COLLISION``;
        ``GOAL_OUTSIDE_WORKSPACE`` (the object at the goal: at the goal's heading, or
        for a goal position at every heading);
        ``GOAL_IN_COLLISION`` (no free placement of the robot and object at the goal;
        for a goal position, at none of the ``shot_headings`` final headings);
        ``UNSTEERABLE`` (the bounds leave no turn on one side: nothing searched).
    path : PushPath or None
        The collision-free path when found.
    expansions : int
        Poses expanded.
    planning_time : float
        Wall time, seconds.

    Examples
    --------
    >>> r = PathSearchResult(Status.EXPANSION_LIMIT, None, 10, 0.1)
    >>> r.success, str(r.status)
    (False, 'expansion_limit')
    """

    status: Status
    path: PushPath | None
    expansions: int
    planning_time: float

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {[str(s) for s in STATUSES]}, got "
                             f"{self.status!r}")
        object.__setattr__(self, "status", Status(self.status))

    @property
    def success(self) -> bool:
        """Whether a path was found."""
        return self.status.success


@dataclass(frozen=True)
class Scene:
    """Obstacles, workspace and the robot's and box's rectangles: which robot poses are free.

    ``pad`` (metres) is the clearance every rectangle keeps from obstacles and walls at
    the sampled poses: at least the farthest any point of either rectangle moves between
    two neighbouring samples (half their spacing times ``1 + |k| reach``), so the motion
    between samples is free too.
    """

    obstacles: tuple[Any, ...]
    box: tuple[float, float, float, float]
    footprint: Shapes
    pad: float = 0.0
    ellipses: tuple[EllipticalObstacle, ...] = field(default=(), compare=False)
    polygons: tuple[PolygonalObstacle, ...] = field(default=(), compare=False)

    @property
    def offset(self) -> tuple[float, float]:
        """The box's centre in R, ``(d_ro, y_o)``."""
        return self.footprint.box_centre

    def free(self, poses: FloatArray) -> bool:
        """Whether every robot pose ``(n, 3)`` is free (robot and box)."""
        return bool(self.free_each(poses).all())

    def free_each(self, poses: FloatArray, pad: float | None = None,
                  box: bool = True) -> BoolArray:
        """Whether each robot pose ``(..., 3)`` is free: booleans ``(...)``.

        ``pad`` overrides the scene's clearance; ``box=False`` tests the robot alone. The
        walls are tested exactly here; a rectangle whose bounding disc keeps ``pad`` from
        an obstacle's bounding disc is clear of it (a conservative pre-test), the others
        go to the exact tests of :mod:`~motioncone.planning.collision`.
        """
        return free_groups([(self, poses, box)], pad)[0]

    @functools.cached_property
    def bodies(self) -> tuple[tuple[float, float, float, float, float], ...]:
        """The robot's footprint, then the box: centre in R, half sizes, half diagonal."""
        f = self.footprint
        return tuple((float(o[0]), float(o[1]), float(h[0]), float(h[1]),
                      float(np.hypot(h[0], h[1])))
                     for o, h in ((f.robot_centre, f.robot_half), (f.box_centre, f.box_half)))

    @functools.cached_property
    def ellipse_table(self) -> FloatArray:
        """The ellipses as :func:`~motioncone.planning.collision.ellipse_rows`."""
        return ellipse_rows(self.ellipses)

    @functools.cached_property
    def obstacle_discs(self) -> tuple[tuple[float, float, float], ...]:
        """Each obstacle's bounding disc: centre and radius."""
        out = [(o.x, o.y, max(o.a, o.b)) for o in self.ellipses]
        for q in self.polygons:
            centre = q.vertices.mean(axis=0)
            out.append((float(centre[0]), float(centre[1]),
                        float(np.hypot(*(q.vertices - centre).T).max())))
        return tuple(out)

    def paths_free(self, poses: FloatArray, sizes: NDArray[np.int_]) -> BoolArray:
        """Whether each of several sampled paths is free, poses ``(n, 3)`` in runs of ``sizes``."""
        return np.logical_and.reduceat(self.free_each(poses), np.cumsum(sizes) - sizes)


def free_groups(parts: Sequence[tuple[Scene, FloatArray, bool]],
                pad: float | None = None) -> list[BoolArray]:
    """:meth:`Scene.free_each` of several ``(scene, poses (..., 3), box)``, tested at once.

    Scenes that share the workspace, the obstacles and the clearance (they may differ in
    footprint, as a box's faces do) go to one test of all their rectangles; each result
    is the one :meth:`Scene.free_each` gives (kernel).
    """
    if not parts:
        return []
    first = parts[0][0]
    if any((s.box, s.pad, s.obstacles) != (first.box, first.pad, first.obstacles)
           for s, _, _ in parts[1:]):
        return [free_groups([part], pad)[0] for part in parts]
    shapes, arrays, chunks = [], [], []
    for scene, poses, box in parts:
        p = np.asarray(poses, float)
        shapes.append(p.shape[:-1])
        p = p.reshape(-1, 3)
        for body in scene.bodies[: 2 if box else 1]:
            arrays.append(p)
            chunks.append(body)
    rows = np.concatenate(arrays) if len(arrays) > 1 else arrays[0]
    free = _clear_rows(first, rows, chunks, [a.shape[0] for a in arrays],
                       first.pad if pad is None else pad)
    out, at = [], 0
    for (_, _, box), shape in zip(parts, shapes, strict=True):
        size = math.prod(shape)
        ok = free[at: at + size]
        if box:
            ok = ok & free[at + size: at + 2 * size]
        out.append(ok.reshape(shape))
        at += 2 * size if box else size
    return out


def _clear_rows(scene: Scene, p: FloatArray, chunks: Sequence[tuple[float, ...]],
                sizes: list[int], c: float) -> BoolArray:
    """Whether each rectangle row is free (walls, obstacles): ``(R,)``.

    Rows ``p`` ``(R, 3)`` are robot poses, each with the rectangle of its chunk
    (:attr:`Scene.bodies`: centre in R, half sizes, half diagonal), ``sizes`` rows each.
    """
    th = p[:, 2]
    cos, sin = np.cos(th), np.sin(th)
    if len(chunks) == 1:
        ox, oy, hx, hy = chunks[0][:4]
    else:
        ox, oy, hx, hy = np.repeat(np.array(chunks)[:, :4].T, sizes, axis=1)
    x0, x1, y0, y1 = scene.box
    cx = p[:, 0] + cos * ox - sin * oy
    cy = p[:, 1] + sin * ox + cos * oy
    ac, as_ = np.abs(cos), np.abs(sin)
    ex, ey = hx * ac + hy * as_, hx * as_ + hy * ac
    ok = ((cx - ex >= x0 + c) & (cx + ex <= x1 - c) & (cy - ey >= y0 + c)
          & (cy + ey <= y1 - c))
    if not (scene.ellipses or scene.polygons) or not ok.any():
        return ok
    bounds = scene.obstacle_discs
    limits = [[(body[4] + c + orad) ** 2 for body in chunks] for _, _, orad in bounds]
    near = np.zeros(th.size, dtype=bool)
    for (ocx, ocy, _), limit in zip(bounds, limits, strict=True):
        near |= (cx - ocx) ** 2 + (cy - ocy) ** 2 < (
            limit[0] if len(chunks) == 1 else np.repeat(limit, sizes))
    idx = np.flatnonzero(ok & near)
    if not idx.size:
        return ok
    half_x, half_y = (np.broadcast_to(np.asarray(h, float), th.shape)[idx] for h in (hx, hy))
    free = np.ones(idx.size, dtype=bool)
    if scene.ellipses:
        free &= clear_of_ellipse_rows(cx[idx], cy[idx], cos[idx], sin[idx], half_x, half_y,
                                      scene.ellipse_table, c)
    if scene.polygons:
        free &= rectangles_clear_of_polygons(np.stack([cx[idx], cy[idx]], axis=-1), th[idx],
                                             np.stack([half_x, half_y], axis=-1),
                                             scene.polygons, c)
    ok[idx[~free]] = False
    return ok


@dataclass(frozen=True)
class ShotGoal:
    """The object's goal, the bounds and how shots are tried."""

    goal: FloatArray
    k_range: tuple[float, float]
    headings: FloatArray  # final headings tried (goal position), or the goal's own
    candidates: int
    collision_step: float
    #: The robot's placements at the goal for ``headings`` and their turning circles'
    #: centres (:func:`~motioncone.planning.paths.goal_centres`), computed once per scene
    #: by :func:`placed`; None: computed at every shot.
    placements: tuple[FloatArray, FloatArray] | None = field(default=None, compare=False,
                                                             repr=False)


def _placements(goal: ShotGoal, scene: Scene) -> tuple[FloatArray, FloatArray]:
    """The robot's placements at the goal and their turning circles' centres."""
    rg = robot_goals(goal.goal[:2], goal.headings, scene.offset)
    return rg, goal_centres(rg, *goal.k_range)


def placed(goal: ShotGoal, scene: Scene) -> ShotGoal:
    """``goal`` with its robot placements for ``scene``'s offset computed once (kernel)."""
    return replace(goal, placements=_placements(goal, scene))


def analytic_shot(pose: FloatArray, goal: ShotGoal, scene: Scene,
                  budget: float = np.inf) -> PushPath | None:
    """The first free analytic path from ``pose`` to the goal under ``budget`` m (kernel)."""
    return bounded_shot(pose, goal, scene, budget)[0]


@dataclass(frozen=True)
class ShotTable:
    """One shot's candidates before any collision check: what :func:`shot_tables` gives.

    ``lengths`` ``(W, M, 3)`` of every word to each of the goal's ``M`` placements,
    ``best_word`` and ``best`` (its length, inf if none) per placement, ``order``: the
    placements in the order they are tried, ``shortest``: the least of ``best``.
    """

    lengths: FloatArray
    best_word: FloatArray
    best: FloatArray
    order: FloatArray
    shortest: float
    #: The coarse collision pass of the first candidates, by placement (:func:`coarse_passed`).
    coarse: dict[int, bool] | None = None

    def candidates(self, tried: list[int], k_range: tuple[float, float]
                   ) -> tuple[list[tuple[tuple[int, ...], list[float]]],
                              list[list[tuple[float, float]]]]:
        """The best word and lengths to each placement in ``tried``, and its pieces."""
        k = {1: k_range[1], 0: 0.0, -1: k_range[0]}
        words = self.best_word[tried].tolist()
        chosen = [(POSE_WORDS[w], n) for w, n in zip(words, self.lengths[words, tried].tolist(),
                                                     strict=True)]
        return chosen, [[(k[s], n) for s, n in zip(word, ns, strict=True) if n > 0]
                        for word, ns in chosen]


def coarse_passed(poses: FloatArray, tables: list[ShotTable], goals: Sequence[ShotGoal],
                  scenes: Sequence[Scene],
                  budgets: Sequence[float] | None = None) -> list[ShotTable]:
    """The tables with the coarse collision pass of their first candidates done (kernel).

    Pose ``i`` shoots with ``tables[i]`` to ``goals[i]`` in ``scenes[i]``; one sampling and
    one check for all (scenes that differ only in footprint are tested together).
    ``budgets[i]``: the most pose ``i``'s shot will ever be allowed, so that candidates
    no shorter are not checked (a later budget only drops candidates; a shot that tries
    one not checked here checks it itself). The candidates are those
    :meth:`ShotTable.candidates` gives, their pieces taken from the tables' arrays.
    """
    groups: dict[int, list[int]] = {}
    for i, s in enumerate(scenes):
        groups.setdefault(id(s), []).append(i)
    out = list(tables)
    if not tables:
        return out
    order: NDArray[np.intp] = np.stack([t.order for t in tables]).astype(np.intp, copy=False)
    best = np.stack([t.best for t in tables])
    best_word: NDArray[np.intp] = np.stack([t.best_word for t in tables]).astype(np.intp,
                                                                                 copy=False)
    lengths = np.stack([t.lengths for t in tables], axis=1)  # (W, N, M, 3)
    limit = np.full(len(tables), np.inf) if budgets is None else np.asarray(budgets, float)
    rows_all, ms_all, parts, steps = [], [], [], []
    count = 0
    for members in groups.values():
        idx = np.array(members)
        first = order[idx, : goals[members[0]].candidates]  # (n, C), all one scene's
        short = np.take_along_axis(best[idx], first, axis=1) < limit[idx, None]
        rows, cols = np.nonzero(short)  # by member, then candidate: the tables' order
        if rows.size:
            rows_all.append(idx[rows])
            ms_all.append(first[rows, cols])
            steps.append(max(goals[members[0]].collision_step, COARSE_STEP))
            parts.append((scenes[members[0]], count, count + rows.size))
            count += rows.size
    if not count:
        return out
    who, ms = np.concatenate(rows_all), np.concatenate(ms_all)
    words = best_word[who, ms]
    ns = lengths[words, who, ms]  # (K, 3)
    sign = _WORD_SIGNS[words]
    k_min = np.array([goals[i].k_range[0] for i in range(len(goals))])[who, None]
    k_max = np.array([goals[i].k_range[1] for i in range(len(goals))])[who, None]
    ks = np.where(sign == 1, k_max, np.where(sign == -1, k_min, 0.0))
    keep = ns > 0
    ok = _coarse_free_pieces(np.asarray(poses, float)[who], ks[keep], ns[keep],
                             keep.sum(axis=1), steps, parts)
    found: dict[int, dict[int, bool]] = {i: {} for i in range(len(tables))}
    for i, m, v in zip(who.tolist(), ms.tolist(), ok, strict=True):
        found[i][m] = v
    for scene, _, _ in parts:
        for i in groups[id(scene)]:
            t = tables[i]
            out[i] = ShotTable(t.lengths, t.best_word, t.best, t.order, t.shortest, found[i])
    return out


#: Each word's turns: +1 (``k_max``), 0 (straight), -1 (``k_min``), :data:`POSE_WORDS`'.
_WORD_SIGNS = np.array(POSE_WORDS, dtype=int)


#: The coarse pass tests each path's first this many samples, then the next four times
#: as many, and so on, each round only on the paths not yet found blocked (most that
#: collide do so within their first few samples).
COARSE_FIRST = 8


def _coarse_free(starts: list[tuple[float, float, float]],
                 pieces: list[list[tuple[float, float]]],
                 steps: list[float], parts: list[tuple[Scene, int, int]]) -> list[bool]:
    """Whether each path (``pieces[a:b]`` in ``part``'s scene, sampled ``step``) is free.

    Free when every sample is (the samples of :func:`sample_paths`), tested in rounds of
    growing length along the paths, a path no further once one of its samples is not
    free: the answer of testing them all, with less testing. ``parts`` are contiguous
    and in order; one sampling and one test per round for all when the steps agree.
    """
    lens = np.array([len(p) for p in pieces], dtype=int)
    flat = [piece for p in pieces for piece in p]
    return _coarse_free_pieces(np.array(starts, float).reshape(-1, 3),
                               np.array([k for k, _ in flat], float),
                               np.array([n for _, n in flat], float), lens, steps, parts)


def _coarse_free_pieces(starts: FloatArray, ks: FloatArray, ns: FloatArray,
                        lens: NDArray[np.int_], steps: list[float],
                        parts: list[tuple[Scene, int, int]]) -> list[bool]:
    """:func:`_coarse_free` of the paths as :meth:`SampleRuns.of_pieces` takes them."""
    if any(step != steps[0] for step in steps):
        out: list[bool] = []
        at = np.concatenate([[0], np.cumsum(lens)])
        for (scene, a, b), step in zip(parts, steps, strict=True):
            out += _coarse_free_pieces(starts[a:b], ks[at[a]: at[b]], ns[at[a]: at[b]],
                                       lens[a:b], [step], [(scene, 0, b - a)])
        return out
    runs = SampleRuns.of_pieces(starts, ks, ns, lens, steps[0])
    owner = np.concatenate([np.full(b - a, n) for n, (_, a, b) in enumerate(parts)])
    alive = np.ones(lens.size, dtype=bool)
    lo, width = 0, COARSE_FIRST
    while True:
        ids = np.flatnonzero(alive & (runs.sizes > lo))
        if ids.size == 0:
            break
        poses, take = runs.part(ids, lo, lo + width)
        cut = np.cumsum(take)
        at = np.concatenate([[0], cut])
        edges = np.searchsorted(owner[ids], np.arange(len(parts) + 1))
        tests = [(scene, poses[at[i0]: at[i1]], True) for (scene, _, _), i0, i1 in
                 zip(parts, edges[:-1], edges[1:], strict=True) if i1 > i0]
        free = np.concatenate(free_groups(tests))
        alive[ids[~np.logical_and.reduceat(free, cut - take)]] = False
        lo, width = lo + width, 4 * width
    return alive.tolist()


def shot_tables(poses: FloatArray, goals: Sequence[ShotGoal]) -> list[ShotTable]:
    """The :class:`ShotTable` of a shot from each robot pose ``(N, 3)`` to its goal (kernel).

    All at once: the goals may differ (bounds, placements) but must have their
    placements (:func:`placed`) and as many free headings, at least one.
    """
    first = goals[0].placements
    if first is None or any(g.placements is None for g in goals):
        raise ValueError("shot_tables needs goals with their placements (see placed)")
    k_min: Any
    k_max: Any
    if all(g is goals[0] for g in goals):
        rg, centres = first[0][None], first[1][:, None]
        k_min, k_max = goals[0].k_range
    else:
        places = [g.placements for g in goals if g.placements is not None]
        rg = np.stack([p[0] for p in places])
        centres = np.stack([p[1] for p in places], axis=1)
        k_min, k_max = (np.array([g.k_range[i] for g in goals])[:, None] for i in (0, 1))
    _, lengths = pose_word_lengths(poses[:, None, :], rg, k_min, k_max, centres=centres)
    # (W, N, M), NaN where a word does not exist: the three pieces added in order, as
    # NumPy's sum over that axis does (quicker than reducing an axis of three)
    total = (lengths[..., 0] + lengths[..., 1]) + lengths[..., 2]
    total[np.isnan(total)] = np.inf
    best_word = np.argmin(total, axis=0)
    best = total.min(axis=0)  # the best word's (no NaN left)
    if rg.shape[1] > 2:  # local minima over the final heading first, then the rest
        is_min = ((best <= np.concatenate((best[:, -1:], best[:, :-1]), axis=1))
                  & (best <= np.concatenate((best[:, 1:], best[:, :1]), axis=1)))
        order = np.lexsort((best, ~is_min), axis=-1)
    else:
        order = np.argsort(best, axis=-1)
    shortest = best.min(axis=-1).tolist()
    return [ShotTable(lengths[:, i], best_word[i], best[i], order[i], shortest[i])
            for i in range(poses.shape[0])]


def bounded_shot(pose: FloatArray, goal: ShotGoal, scene: Scene, budget: float = np.inf,
                 table: ShotTable | None = None) -> tuple[PushPath | None, float]:
    """:func:`analytic_shot` and the shortest candidate's length, free or not (kernel).

    That length (inf without a candidate) is the shortest forward path to any of the
    goal's free placements ignoring the obstacles, to the sampling of the final heading.
    ``table`` is the pose's :func:`shot_tables` entry when already computed.
    """
    if goal.headings.size == 0:
        return None, np.inf
    if table is None:
        ready = goal if goal.placements is not None else placed(goal, scene)
        table = shot_tables(np.asarray(pose, float)[None], [ready])[0]
    t = table
    tried = [m for m in t.order[: goal.candidates].tolist() if t.best[m] < budget]
    if not tried:
        return None, t.shortest
    chosen, pieces = t.candidates(tried, goal.k_range)
    start = (float(pose[0]), float(pose[1]), float(pose[2]))
    if t.coarse is not None and all(m in t.coarse for m in tried):
        coarse = [t.coarse[m] for m in tried]
    else:  # a coarse pass first, all candidates at once: most that collide do so by far
        coarse = _coarse_free([start] * len(pieces), pieces,
                              [max(goal.collision_step, COARSE_STEP)],
                              [(scene, 0, len(pieces))])
    for (word, ns), p, ok in zip(chosen, pieces, coarse, strict=True):
        if ok and scene.free(sample_paths(start, [p], goal.collision_step)[0]):
            k = {1: goal.k_range[1], 0: 0.0, -1: goal.k_range[0]}
            segs = tuple(PathSegment("LSR"[1 - s], k[s], n)
                         for s, n in zip(word, ns, strict=True) if n > 0)
            return PushPath(start, segs, scene.offset), t.shortest
    return None, t.shortest


def join_path(start: FloatArray, moves: list[PathSegment], tail: PushPath,
          offset: tuple[float, float]) -> PushPath:
    """The search's moves then the shot, neighbouring pieces of one kind merged."""
    merged: list[PathSegment] = []
    for seg in [*moves, *tail.segments]:
        if merged and merged[-1].kind == seg.kind:
            merged[-1] = PathSegment(seg.kind, seg.curvature, merged[-1].length + seg.length)
        else:
            merged.append(seg)
    return PushPath((float(start[0]), float(start[1]), float(start[2])), tuple(merged),
                    offset)


@dataclass(frozen=True)
class MoveGrid:
    """Moves and the binning of poses."""

    step: float
    resolution: float
    bins: int
    moves: tuple[PathSegment, ...]
    local: tuple[FloatArray, ...]  # each move's checked poses from (0, 0, 0)

    def after(self, pose: FloatArray, m: int) -> FloatArray:
        """The checked poses ``(n, 3)`` of move ``m`` from ``pose``."""
        return compose(pose, self.local[m])

    @functools.cached_property
    def stacked(self) -> FloatArray:
        """Every move's checked poses from ``(0, 0, 0)``, ``(moves, n, 3)``."""
        return np.stack(self.local)

    def after_all(self, pose: FloatArray) -> FloatArray:
        """The checked poses ``(moves, n, 3)`` of every move from ``pose`` (as :meth:`after`)."""
        return compose(pose, self.stacked)

    def cell(self, pose: FloatArray) -> tuple[int, int, int]:
        """The cell of a pose."""
        th = int(np.floor(np.mod(pose[2], 2 * np.pi) / (2 * np.pi) * self.bins)) % self.bins
        return (int(np.floor(pose[0] / self.resolution)),
                int(np.floor(pose[1] / self.resolution)), th)


def _moves(nodes: list[tuple[FloatArray, int, PathSegment | None]], i: int) -> list[PathSegment]:
    """The moves from the start to node ``i``."""
    moves: list[PathSegment] = []
    while (last := nodes[i][2]) is not None:
        moves.append(last)
        i = nodes[i][1]
    return moves[::-1]


def _search(start: FloatArray, goal: ShotGoal, scene: Scene, grid: MoveGrid,
            limits: tuple[int, int, float, int]) -> tuple[Status, PushPath | None, int]:
    """The hybrid A* loop: status, path and expansions.

    After the first free shot the search goes on for at most ``improve`` expansions, while
    some open pose could still lead to a shorter path, and keeps the shortest.
    """
    max_expansions, shot_every, weight, improve = limits
    nodes: list[tuple[FloatArray, int, PathSegment | None]] = [(start, -1, None)]
    best = {grid.cell(start): 0.0}
    closed: set[tuple[int, int, int]] = set()
    heap = [(0.0, 0.0, 0)]
    expansions, found_at, path, cost = 0, -1, None, np.inf
    while heap:
        f, g, i = heapq.heappop(heap)
        if path is not None and (f >= cost - COST_TOL or expansions - found_at >= improve):
            break
        pose = nodes[i][0]
        cell = grid.cell(pose)
        if cell in closed:
            continue
        closed.add(cell)
        if expansions % shot_every == 0:
            tail = analytic_shot(pose, goal, scene)
            if tail is not None and g + tail.length < cost - COST_TOL:
                path, cost = join_path(start, _moves(nodes, i), tail, scene.offset), g + tail.length
                found_at = expansions if found_at < 0 else found_at
        if expansions >= max_expansions:
            return ((Status.FOUND, path, expansions) if path
                    else (Status.EXPANSION_LIMIT, None, expansions))
        expansions += 1
        for m, move in enumerate(grid.moves):
            poses = grid.after(pose, m)
            child, c = poses[-1], grid.cell(poses[-1])
            g_new = g + grid.step
            if c in closed or g_new >= best.get(c, np.inf) - COST_TOL or not scene.free(poses):
                continue
            best[c] = g_new
            nodes.append((child, i, move))
            h = np.hypot(*(object_from_robot(child, scene.offset)[:2] - goal.goal[:2]))
            heapq.heappush(heap, (g_new + weight * h, g_new, len(nodes) - 1))
    return (Status.FOUND, path, expansions) if path else (Status.NO_PLAN, None, expansions)


def make_scene(obstacles: Sequence[Any], workspace: ArrayLike, footprint: Shapes,
               pad: float = 0.0) -> Scene:
    """The checked scene."""
    ells, polys = split_obstacles(obstacles)
    return Scene((*ells, *polys), as_workspace(workspace), footprint, float(pad), ells, polys)


#: Metres: the most the planners' sampled collision tests may be conservative by (the
#: clearance kept at the samples, which covers the motion between them).
SWEEP_EXCESS = 0.01


def sweep_step(footprint: Shapes, k_abs: float, collision_step: float | None
               ) -> tuple[float, float]:
    """The spacing of the samples along a motion and the clearance that covers it.

    Between two samples ``h`` apart along the wheel axis's path at curvature up to
    ``k_abs``, a point of a rectangle at distance ``rho`` from the axis moves at most
    ``h (1 + k_abs rho)``; the pose between them nearest a sample is within half that.
    ``collision_step`` None: the spacing for which that is :data:`SWEEP_EXCESS`.
    """
    reach = max(footprint.robot_reach, footprint.box_reach)
    gain = 1.0 + k_abs * reach
    if collision_step is None:
        return 2.0 * SWEEP_EXCESS / gain, SWEEP_EXCESS
    return collision_step, 0.5 * collision_step * gain


#: The finest spacing of the collision checks, metres: finer samples cost memory and time
#: (a path of metres at 1e-9 m is billions of poses) for nothing.
MIN_COLLISION_STEP = 1e-4


def collision_spacing(value: float | None) -> float | None:
    """``collision_step`` checked: None, or one number >= :data:`MIN_COLLISION_STEP`."""
    if value is None:
        return None
    h = positive("collision_step", value)
    if h < MIN_COLLISION_STEP:
        raise ValueError(f"collision_step must be >= MIN_COLLISION_STEP = "
                         f"{MIN_COLLISION_STEP} m, got {value!r}")
    return h


def positive(name: str, value: float, integer: bool = False) -> float:
    """One number > 0 (an integer >= 1 if ``integer``), checked."""
    v = as_float_array(name, value, lower=0.0, strict=True)
    if v.ndim or (integer and (float(v) != int(v) or v < 1)):
        raise ValueError(f"{name} must be one {'integer >= 1' if integer else 'number > 0'}"
                         f", got {value!r}")
    return float(v)


def plan_push_path(
    push: PushConfiguration, start: ArrayLike, goal: ArrayLike, *, workspace: ArrayLike,
    bounds: CurvatureBounds | ArrayLike | None = None,
    obstacles: Sequence[Any] = (), robot: Any = None, goal_symmetry: str | None = None,
    step: float = 0.4, xy_resolution: float = 0.2,
    heading_bins: int = 48, shot_headings: int = 36, shot_candidates: int = 4,
    shot_every: int = 1, heuristic_weight: float = 1.0, collision_step: float | None = None,
    max_expansions: int = 50_000, improve_expansions: int = 300,
) -> PathSearchResult:
    """A collision-free forward stable-pushing path to the object's goal (hybrid A*).

    Parameters
    ----------
    push : PushConfiguration
        One push: its ``d_ro`` and ``y_o`` place the object on the robot, and, unless
        ``bounds`` is given, :func:`~motioncone.planning.planning_bounds` of it bound the
        curvature.
    start : array_like, shape (3,)
        The robot's start pose ``(x, y, theta)`` in W.
    goal : array_like, shape (2,) or (3,)
        The object's goal position (heading free) or pose ``(x, y, theta)`` in W (the
        plan ends on it exactly: heading error 0, within the
        :data:`~motioncone.planning.world.GOAL_HEADING_TOL` that ``execute_plan`` and
        ``run_push`` hold a delivery to).
    workspace : array_like, shape (4,)
        ``(x_min, x_max, y_min, y_max)``: the robot's footprint and the box stay inside,
        metres.
    bounds : CurvatureBounds or array_like, shape (2,), optional
        ``(k_min, k_max)`` to hold instead, ``k_min < 0 < k_max``. An unbounded side is
        held at a finite turn inside it (:func:`~motioncone.planning.paths.steering_limits`).
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        Obstacles the robot's footprint and the box avoid (true shapes).
    robot : optional
        The robot's footprint in R (:func:`~motioncone.planning.world.footprint_of`: a
        ``Robot``, ``(x, y, half_x, half_y)`` or a rectangular ``RobotBody``); default the
        Husky's body behind the bumper line. The box is the push's ``depth x width``.
    goal_symmetry : None, "pi" or "half_pi", optional
        For a goal pose: the box's heading as given (None, the default), modulo pi (a box
        whose opposite faces are alike) or modulo pi / 2 (a square box).
    step : float, optional
        Length of one move, metres (default 0.4).
    xy_resolution : float, optional
        Cell size of the pose grid, metres (default 0.2).
    heading_bins : int, optional
        Heading cells (default 48).
    shot_headings : int, optional
        Final headings an analytic shot tries for a goal position (default 36).
    shot_candidates : int, optional
        Analytic paths checked per shot, shortest first (default 4).
    shot_every : int, optional
        Shoot from every this many expanded poses (default 1: every one).
    heuristic_weight : float, optional
        Weight of the heuristic (the object's straight-line distance to its goal; 1 by
        default, > 1 trades length for speed).
    collision_step : float, optional
        Spacing of the collision checks along moves and shots, metres. Default None: the
        spacing whose between-sample motion the clearance of
        :data:`SWEEP_EXCESS` (1 cm) covers; given, the clearance is half of it times
        ``1 + |k| reach`` (:func:`sweep_step`), the bound on the tests' excess.
    max_expansions : int, optional
        Give up (status ``EXPANSION_LIMIT``) after this many expansions.
    improve_expansions : int, optional
        After the first free path, expand at most this many more poses looking for a
        shorter one (default 300; 0 returns the first). The search stops earlier when no
        open pose can beat the best path under the heuristic.

    Returns
    -------
    PathSearchResult
        The status, the path (with the offset: ``path.object_poses`` is the object's)
        and the effort.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> r = plan_push_path(PAPER_PUSH, (-2, 1, 0), (2, 1), workspace=(-8, 8, -8, 8))
    >>> str(r.status), r.path.word, round(r.path.length, 3)
    ('found', 'S', 3.34)
    """
    t0 = time.perf_counter()
    one_push(push)
    steering = steering_limits(planning_bounds(push) if bounds is None else bounds)
    k_range = (-1.0, 1.0) if steering is None else steering  # (the options' checks)
    s = as_float_array("start", start, meaning="robot pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="object goal (x, y[, theta])")
    if s.shape != (3,):
        raise ValueError(f"start must have shape (3,), got shape {s.shape}")
    if g.shape not in ((2,), (3,)):
        raise ValueError(f"goal must have shape (2,) or (3,), got shape {g.shape}")
    footprint = footprint_of(push, robot)
    h_step, pad = sweep_step(footprint, max(-k_range[0], k_range[1]),
                             collision_spacing(collision_step))
    scene = make_scene(obstacles, workspace, footprint, pad)
    ints = {n: int(positive(n, v, True)) for n, v in (
        ("heading_bins", heading_bins), ("shot_headings", shot_headings),
        ("shot_candidates", shot_candidates), ("shot_every", shot_every),
        ("max_expansions", max_expansions))}
    improve = int(as_float_array("improve_expansions", improve_expansions, lower=0.0))
    # every option checked now, whether or not the search comes to use it
    move_step, resolution = positive("step", step), positive("xy_resolution", xy_resolution)
    weight = float(as_float_array("heuristic_weight", heuristic_weight, lower=0.0))
    heads = goal_headings(g[2], goal_symmetry) if g.shape == (3,) else \
        np.linspace(-np.pi, np.pi, ints["shot_headings"], endpoint=False)
    if steering is None:  # nothing to steer the box with: an answer, not an error
        return PathSearchResult(Status.UNSTEERABLE, None, 0, time.perf_counter() - t0)
    target = ShotGoal(g, k_range, heads, ints["shot_candidates"], h_step)
    status, target = first_checks(s, target, scene)
    path, n = None, 0
    if status is None:
        path = min((p for p in (free_shortest(s, gh, k_range, scene, h_step) for gh in (
            [np.array([g[0], g[1], th]) for th in heads] if g.shape == (3,) else [g]))
            if p is not None), key=lambda p: p.length, default=None)
        if path is not None:
            status = Status.FOUND
        else:
            grid = move_grid(move_step, resolution, ints["heading_bins"], k_range, h_step)
            limits = (ints["max_expansions"], ints["shot_every"], weight, improve)
            status, path, n = _search(s, target, scene, grid, limits)
    return PathSearchResult(status, path, n, time.perf_counter() - t0)


def move_grid(step: float, resolution: float, bins: int, k_range: tuple[float, float],
          collision_step: float) -> MoveGrid:
    """The moves at ``k_max``, ``0`` and ``k_min``, checked every ``collision_step``."""
    moves = (PathSegment("L", k_range[1], step), PathSegment("S", 0.0, step),
             PathSegment("R", k_range[0], step))
    n_sub = max(1, int(np.ceil(step / collision_step)))
    sub = np.linspace(0.0, step, n_sub + 1)[1:]
    local = tuple(advance(np.zeros(3), m.curvature, sub) for m in moves)
    return MoveGrid(step, resolution, bins, moves, local)


def first_checks(start: FloatArray, goal: ShotGoal,
                 scene: Scene) -> tuple[Status | None, ShotGoal]:
    """What stops a search at either end (else None), and the goal with its free headings.

    Shots to a final heading whose placement collides cannot succeed.
    """
    status = end_status(start, goal.goal, scene)
    if status is not None:
        return status, goal
    rg = robot_goals(goal.goal[:2], goal.headings, scene.offset)
    free = scene.free_each(rg)
    if not free.any():
        return Status.GOAL_IN_COLLISION, goal
    return None, placed(replace(goal, headings=goal.headings[free]), scene)


def end_status(start: FloatArray, goal: FloatArray, scene: Scene) -> Status | None:
    """The robot and the box at the start, the box at the goal: None if they fit (kernel).

    The robot's footprint or the box outside the workspace at the start, then either on
    an obstacle, then the box outside the workspace at the goal: at the goal heading (a
    goal pose), or at every heading (a goal position: its centre nearer a wall than half
    its smaller side). Exact (no sampling clearance).
    """
    robot = np.asarray(start, float)[None]
    walls = make_scene((), scene.box, scene.footprint)
    if not walls.free_each(robot, pad=0.0).all():
        return Status.START_OUTSIDE_WORKSPACE
    if not scene.free_each(robot, pad=0.0).all():
        return Status.START_IN_COLLISION
    g = np.asarray(goal, float)
    if g.shape == (3,):
        heads = g[2:]
        placed_robot = robot_goals(g[:2], heads, scene.offset)
        inside = bool(walls.free_each(placed_robot, pad=0.0, box=True).any()
                      or not _box_only_outside(g, scene))
        if not inside:
            return Status.GOAL_OUTSIDE_WORKSPACE
    else:
        x0, x1, y0, y1 = scene.box
        least = min(scene.footprint.box_half)
        if not (x0 + least <= g[0] <= x1 - least and y0 + least <= g[1] <= y1 - least):
            return Status.GOAL_OUTSIDE_WORKSPACE
    return None


def _box_only_outside(goal: FloatArray, scene: Scene) -> bool:
    """Whether the box alone at a goal pose leaves the workspace."""
    x0, x1, y0, y1 = scene.box
    fb = scene.footprint
    corners = rectangle_corners(goal[:2], goal[2], fb.box_half)
    return bool((corners[:, 0] < x0).any() or (corners[:, 0] > x1).any()
                or (corners[:, 1] < y0).any() or (corners[:, 1] > y1).any())


def free_shortest(start: FloatArray, goal: FloatArray, k_range: tuple[float, float],
                   scene: Scene, h_step: float) -> PushPath | None:
    """The analytic shortest path when it is collision-free."""
    path = offset_push_path(start, goal, k_range, scene.offset)
    return path if scene.free(path.sample(h_step)) else None
