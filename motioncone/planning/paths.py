r"""Shortest forward stable-pushing paths: Dubins paths with asymmetric turn radii.

While the contact sticks, the robot's curvature ``k = omega / v`` stays in
``[k_min, k_max]`` with ``v >= 0`` (a :class:`~motioncone.CurvatureBounds`): the robot is a
Dubins car whose left turns have radius ``r_L = 1 / k_max`` and right turns radius
``r_R = 1 / |k_min|``; the two differ when ``y_o != 0`` or the contact is off-centre.
The object rides rigidly at ``(d_ro, y_o)`` in R, so its pose is

.. math::

    p_o = p_r + R(\theta) (d_{ro}, y_o)^T, \qquad \theta_o = \theta,

and a goal of the object fixes the robot's: a goal pose of the object gives one robot
pose; a goal position of the object gives a circle of robot poses (one per final
heading).

Paths are measured by the robot's path length. The candidates are Dubins' families with
the two radii: ``CSC`` (LSL, RSR, LSR, RSL) and ``CCC`` (LRL, RLR, both middle circles)
for a goal pose; ``CS`` and ``CC`` (of which ``C`` is the degenerate case) for a goal
point of the robot. The heading-free goal of the *object* is solved by a fine search over
the robot's final heading (``heading_samples`` values, every word of every sample at
once) refined by a bounded scalar search around the best sample: exact to the
refinement's tolerance whenever the sampling brackets the minimiser, which 720 samples
(0.5 degree) do for every scene tested.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from .._checks import FloatArray, as_float_array, as_scalar
from ..bounds import CurvatureBounds
from ..poses import wrap_angle
from ..push import PushConfiguration
from .limits import one_push, sticking_bounds

__all__ = [
    "PathSegment",
    "PushPath",
    "curvature_limits",
    "shortest_path_to_point",
    "shortest_path_to_pose",
    "shortest_push_path",
]

TWO_PI = 2.0 * np.pi
#: An arc turning this close to 0 or a full turn (radians) is taken as no turn at all.
ANGLE_TOL = 1e-9
#: Segments shorter than this (metres) are dropped from a path (the end moves by at most as
#: much): the heading refinement leaves arcs of about HEADING_XTOL * radius.
LENGTH_TOL = 1e-8
#: Turns (radians) below this are integrated as chords (error of order turn^2 * s).
SMALL_TURN = 1e-9
#: Final headings tried for a heading-free object goal (default of ``heading_samples``).
HEADING_SAMPLES = 720
#: The most final headings :func:`shortest_push_path` tries (under a second of CPU).
MAX_HEADING_SAMPLES = 100_000
#: Tolerance of the refinement of the final heading, radians.
HEADING_XTOL = 1e-10
#: The refined heading replaces the best sample only if it shortens the path by more (m).
REFINE_GAIN = 1e-9

# A word: the turn direction of each segment (+1 left, -1 right, 0 straight).
_CSC = ((1, 0, 1), (-1, 0, -1), (1, 0, -1), (-1, 0, 1))
_CCC = ((1, -1, 1), (-1, 1, -1))
_KIND = {1: "L", 0: "S", -1: "R"}
#: The words of :func:`pose_word_lengths` in its order: CSC, then each CCC on both branches.
POSE_WORDS = (*_CSC, *(w for w in _CCC for _ in (1, -1)))
# Per word: first and last turn (CSC), first turn and branch of the middle circle (CCC).
_CSC_FIRST, _CSC_LAST = np.array([1.0, -1.0, 1.0, -1.0]), np.array([1.0, -1.0, -1.0, 1.0])
_CCC_FIRST, _CCC_BRANCH = np.array([1.0, 1.0, -1.0, -1.0]), np.array([1.0, -1.0, 1.0, -1.0])
# Which radius and centre (0 left, 1 right) each of those turns uses.
_CSC_I1, _CSC_I3, _CCC_I1 = ((s < 0).astype(int) for s in (_CSC_FIRST, _CSC_LAST, _CCC_FIRST))


#: The most poses :meth:`PushPath.sample` makes (a finer ``step`` is refused).
MAX_SAMPLES = 10_000_000


@dataclass(frozen=True)
class PathSegment:
    """One piece of a path: a left arc, a straight or a right arc of the robot.

    Parameters
    ----------
    kind : str
        ``"L"`` (curvature ``k_max > 0``), ``"S"`` (0) or ``"R"`` (``k_min < 0``).
    curvature : float
        The robot's curvature on the segment, 1/m.
    length : float
        The robot's path length on the segment, metres, >= 0.

    Examples
    --------
    >>> PathSegment("S", 0.0, 1.5).length
    1.5
    """

    kind: str
    curvature: float
    length: float

    def __post_init__(self) -> None:
        if not isinstance(self.kind, str) or self.kind not in ("L", "S", "R"):
            raise ValueError(f"kind must be 'L', 'S' or 'R', got {self.kind!r}")
        sign = {"L": 1.0, "S": 0.0, "R": -1.0}[self.kind]
        k = as_scalar("curvature", self.curvature, meaning="1/m")
        if np.sign(k) != sign:
            raise ValueError(f"curvature {self.curvature!r} does not match kind {self.kind!r}")
        length = as_scalar("length", self.length, lower=0.0, meaning="metres")
        object.__setattr__(self, "curvature", k)
        object.__setattr__(self, "length", length)


def advance(pose: FloatArray, k: Any, s: Any) -> FloatArray:
    """Poses ``(..., 3)`` after driving ``s`` at curvature ``k`` from ``pose`` (kernel)."""
    x, y, th = pose[..., 0], pose[..., 1], pose[..., 2]
    k, s = np.asarray(k, float), np.asarray(s, float)
    turn = k * s
    small = np.abs(turn) < SMALL_TURN
    safe_k = np.where(small, 1.0, k)
    dx = np.where(small, s * np.cos(th + 0.5 * turn),
                  (np.sin(th + turn) - np.sin(th)) / safe_k)
    dy = np.where(small, s * np.sin(th + 0.5 * turn),
                  -(np.cos(th + turn) - np.cos(th)) / safe_k)
    parts = (x + dx, y + dy, th + turn)
    if parts[0].shape == parts[1].shape == parts[2].shape:
        return np.stack(parts, axis=-1)
    return np.stack(np.broadcast_arrays(*parts), axis=-1)


def _advance_one(pose: tuple[float, float, float], k: float,
                 s: float) -> tuple[float, float, float]:
    """One pose after driving ``s`` at curvature ``k`` (scalar :func:`advance`)."""
    x, y, th = pose
    turn = k * s
    if abs(turn) < SMALL_TURN:
        mid = th + 0.5 * turn
        return x + s * math.cos(mid), y + s * math.sin(mid), th + turn
    return (x + (math.sin(th + turn) - math.sin(th)) / k,
            y - (math.cos(th + turn) - math.cos(th)) / k, th + turn)


@dataclass(frozen=True)
class PushPath:
    """A forward path of the robot (arcs and straights) and of the object it pushes.

    Parameters
    ----------
    start : tuple of float
        The robot's start pose ``(x, y, theta)`` in W.
    segments : tuple of PathSegment
        The pieces, in order.
    offset : tuple of float, optional
        ``(d_ro, y_o)``: the object's centre in R (default ``(0, 0)``: the robot alone).

    Examples
    --------
    >>> p = PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, 2.0),), offset=(0.5, 0.0))
    >>> p.length, p.word
    (2.0, 'S')
    >>> p.sample(1.0)[:, 0].tolist(), p.object_poses(1.0)[-1].tolist()
    ([0.0, 1.0, 2.0], [2.5, 0.0, 0.0])
    """

    start: tuple[float, float, float]
    segments: tuple[PathSegment, ...]
    offset: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        s = as_float_array("start", self.start, meaning="robot pose (x, y, theta)")
        if s.shape != (3,):
            raise ValueError(f"start must have shape (3,), got shape {s.shape}")
        o = as_float_array("offset", self.offset, meaning="(d_ro, y_o), metres")
        if o.shape != (2,):
            raise ValueError(f"offset must have shape (2,), got shape {o.shape}")
        if not isinstance(self.segments, (tuple, list)) or not all(
                isinstance(g, PathSegment) for g in self.segments):
            raise ValueError(f"segments must be a sequence of PathSegment instances, got "
                             f"{self.segments!r}")
        object.__setattr__(self, "start", tuple(float(v) for v in s))
        object.__setattr__(self, "offset", tuple(float(v) for v in o))
        object.__setattr__(self, "segments", tuple(self.segments))

    @property
    def length(self) -> float:
        """Total path length of the robot, metres."""
        return float(sum(g.length for g in self.segments))

    @property
    def object_length(self) -> float:
        """Total path length of the object's centre, metres.

        On an arc of curvature ``k`` the centre ``(d_ro, y_o)`` moves
        ``hypot(1 - k y_o, k d_ro)`` times as far as the robot: more on a tight turn with
        the object to one side.

        Examples
        --------
        >>> quarter = PathSegment("L", 1.0, np.pi / 2)  # a quarter turn of radius 1 m
        >>> round(PushPath((0.0, 0.0, 0.0), (quarter,), offset=(1.0, 0.0)).object_length, 6)
        2.221441
        """
        d, y = self.offset
        return float(sum(g.length * math.hypot(1.0 - g.curvature * y, g.curvature * d)
                         for g in self.segments))

    @property
    def word(self) -> str:
        """The kinds of the segments, e.g. ``"LSR"`` (``""`` for no motion)."""
        return "".join(g.kind for g in self.segments)

    @property
    def end(self) -> FloatArray:
        """The robot's final pose ``(x, y, theta)``, shape (3,)."""
        pose = self.start
        for g in self.segments:
            pose = _advance_one(pose, g.curvature, g.length)
        return np.array(pose)

    def sample(self, step: float) -> FloatArray:
        """Robot poses ``(n, 3)`` along the path, at most ``step`` apart, both ends included.

        Parameters
        ----------
        step : float
            Largest distance between samples along the path, metres, > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            Poses in W; the heading is unwrapped (continuous).
        """
        h = float(as_float_array("step", step, lower=0.0, strict=True, meaning="metres"))
        if self.length / h > MAX_SAMPLES:
            raise ValueError(f"step = {step!r} m along the {self.length:.6g} m path makes more "
                             f"than MAX_SAMPLES = {MAX_SAMPLES} poses: expected a larger step")
        pieces = [(g.curvature, g.length) for g in self.segments]
        return sample_paths(self.start, [pieces], h)[0]

    def object_poses(self, step: float) -> FloatArray:
        """The object's poses ``(n, 3)`` at the samples of :meth:`sample`.

        Parameters
        ----------
        step : float
            Largest distance between samples of the robot's path, metres, > 0.

        Returns
        -------
        numpy.ndarray, shape (n, 3)
            ``p_o = p_r + R(theta) (d_ro, y_o)`` and the robot's heading.
        """
        return object_from_robot(self.sample(step), self.offset)


def sample_paths(start: tuple[float, float, float] | list[tuple[float, float, float]],
                 paths: list[list[tuple[float, float]]],
                 step: float) -> tuple[FloatArray, NDArray[np.int_]]:
    """Poses along several paths, as :meth:`PushPath.sample` of each (kernel).

    Each path is a list of ``(curvature, length)`` pieces from ``start`` (one pose, or a
    list of one per path); returns the poses ``(n, 3)`` of all the paths one after the
    other and the number of poses of each, ``(P,)``.
    """
    firsts = start if isinstance(start, list) else [start] * len(paths)
    if len(paths) >= MANY_PATHS:
        return _sample_many(firsts, paths, step)
    starts: list[tuple[float, float, float]] = []
    ks: list[float] = []
    counts: list[int] = []
    hs: list[float] = []
    sizes = []
    for pose, pieces in zip(firsts, paths, strict=True):
        starts.append(pose)
        ks.append(0.0)
        counts.append(1)
        hs.append(0.0)  # the path's first sample is its start
        size = 1
        for k, length in pieces:
            n = max(1, math.ceil(length / step))
            starts.append(pose)
            ks.append(k)
            counts.append(n)
            hs.append(length / n)
            size += n
            pose = _advance_one(pose, k, length)
        sizes.append(size)
    counts_a = np.array(counts)
    first = np.repeat(np.cumsum(counts_a) - counts_a, counts_a)
    s = (np.arange(first.size) - first + 1) * np.repeat(hs, counts_a)
    return (advance(np.repeat(np.array(starts), counts_a, axis=0), np.repeat(ks, counts_a), s),
            np.array(sizes, dtype=int))


#: From this many paths on, :func:`sample_paths` finds the pieces' ends for all paths
#: at once (one array step per piece), not path by path.
MANY_PATHS = 4


def _sample_many(firsts: list[tuple[float, float, float]],
                 paths: list[list[tuple[float, float]]],
                 step: float) -> tuple[FloatArray, NDArray[np.int_]]:
    """:func:`sample_paths` with the pieces' ends found for all the paths together."""
    runs = SampleRuns.of(firsts, paths, step)
    return runs.poses(), runs.sizes


@dataclass(frozen=True)
class SampleRuns:
    """The samples of several paths (as :func:`sample_paths`), to be made in parts (kernel).

    A path's samples are runs: its start, then each piece's, ``counts`` samples each
    ``hs`` apart at curvature ``ks`` from the pose ``starts`` (the piece's first end);
    ``sizes`` samples per path, ``first_run`` its first run.
    """

    starts: FloatArray
    ks: FloatArray
    counts: NDArray[np.int_]
    hs: FloatArray
    sizes: NDArray[np.int_]
    first_run: NDArray[np.int_]

    @classmethod
    def of(cls, firsts: list[tuple[float, float, float]],
           paths: list[list[tuple[float, float]]], step: float) -> SampleRuns:
        """The runs of each path from its start: the pieces' ends found for all at once.

        The same arithmetic as the scalar chain of :func:`_advance_one` (the same
        operations in the same order), one array operation per piece position.
        """
        lens = np.array([len(p) for p in paths], dtype=int)
        flat = [piece for p in paths for piece in p]
        return cls.of_pieces(np.array(firsts, float).reshape(-1, 3),
                             np.array([k for k, _ in flat], float),
                             np.array([n for _, n in flat], float), lens, step)

    @classmethod
    def of_pieces(cls, firsts: FloatArray, ks_p: FloatArray, ls_p: FloatArray,
                  lens: NDArray[np.int_], step: float) -> SampleRuns:
        """:meth:`of` of the paths' starts ``(P, 3)`` and their pieces as arrays.

        The pieces one path after the other: curvatures ``ks_p`` and lengths ``ls_p``,
        ``lens[i]`` pieces for path ``i``.
        """
        n_p = np.maximum(1, np.ceil(ls_p / step)).astype(int)
        runs = lens + 1
        run_at = np.cumsum(runs) - runs
        piece_at = np.cumsum(lens) - lens
        total = int(runs.sum())
        starts = np.empty((total, 3))
        ks = np.zeros(total)
        counts = np.ones(total, dtype=int)
        hs = np.zeros(total)
        cur = np.array(firsts, float).reshape(-1, 3)  # a copy: the ends are found in it
        starts[run_at] = cur
        for r in range(int(lens.max()) if lens.size else 0):
            on = np.flatnonzero(lens > r)
            idx = piece_at[on] + r
            slot = run_at[on] + 1 + r
            starts[slot] = cur[on]
            k, length = ks_p[idx], ls_p[idx]
            ks[slot], counts[slot], hs[slot] = k, n_p[idx], length / n_p[idx]
            x, y, th = cur[on, 0], cur[on, 1], cur[on, 2]
            turn = k * length
            small = np.abs(turn) < SMALL_TURN
            safe_k = np.where(small, 1.0, k)
            mid = th + 0.5 * turn
            cur[on, 0] = np.where(small, x + length * np.cos(mid),
                                  x + (np.sin(th + turn) - np.sin(th)) / safe_k)
            cur[on, 1] = np.where(small, y + length * np.sin(mid),
                                  y - (np.cos(th + turn) - np.cos(th)) / safe_k)
            cur[on, 2] = th + turn
        sums = np.concatenate([[0], np.cumsum(n_p)])
        sizes = 1 + sums[piece_at + lens] - sums[piece_at]
        return cls(starts, ks, counts, hs, np.asarray(sizes, dtype=int), run_at)

    def poses(self) -> FloatArray:
        """Every path's samples ``(n, 3)``, one path after the other."""
        first = np.repeat(np.cumsum(self.counts) - self.counts, self.counts)
        s = (np.arange(first.size) - first + 1) * np.repeat(self.hs, self.counts)
        return advance(np.repeat(self.starts, self.counts, axis=0),
                       np.repeat(self.ks, self.counts), s)

    def part(self, ids: NDArray[np.int_], lo: int, hi: int
             ) -> tuple[FloatArray, NDArray[np.int_]]:
        """The samples ``lo`` to ``hi - 1`` of each path ``ids`` (those it has), in order.

        The poses ``(n, 3)``, each the one :meth:`poses` gives, and how many per path.
        """
        take = np.clip(self.sizes[ids], lo, hi) - lo
        path = np.repeat(np.arange(ids.size), take)
        j = lo + np.arange(path.size) - np.repeat(np.cumsum(take) - take, take)
        # the run of sample j of a path: its runs' cumulative counts
        ends = np.cumsum(self.counts)
        before = ends - self.counts  # each run's first sample, counted over all paths
        g = (ends[self.first_run] - 1)[ids][path] + j  # run 0 holds one sample
        run = np.searchsorted(ends, g, side="right")
        s = (g - before[run] + 1) * self.hs[run]
        return advance(self.starts[run], self.ks[run], s), take


#: The curvature (1/m) a planner turns at on a side the sticking bounds leave unbounded
#: (:func:`steering_limits`): a 0.5 m radius, the order of a mobile base's length.
UNBOUNDED_SIDE_CURVATURE = 2.0
#: The tightest turn (1/m) a planner plans (:func:`steering_limits`): a 0.1 m radius, as
#: good as a turn in place for a mobile base; tighter bounds are held at it (their
#: collision checks would need samples closer than a millimetre).
MAX_STEERING_CURVATURE = 10.0
#: The largest curvature magnitude (1/m) the paths' arithmetic takes
#: (:func:`curvature_limits`): a 1 mm turn radius. Beyond it the words' circle
#: geometry loses accuracy to rounding (1e-8 m at 1e4 1/m, the goal itself at 1e8).
MAX_PATH_CURVATURE = 1e3


def object_from_robot(poses: FloatArray, offset: tuple[float, float]) -> FloatArray:
    """Object poses ``(..., 3)`` of robot poses ``(..., 3)`` (kernel)."""
    d, y = offset
    if poses.shape == (3,):  # one pose: the same arithmetic without the array overhead
        px, py, th = (float(v) for v in poses)
        c1, s1 = math.cos(th), math.sin(th)
        return np.array([px + c1 * d - s1 * y, py + s1 * d + c1 * y, th])
    c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    return np.stack([poses[..., 0] + c * d - s * y, poses[..., 1] + s * d + c * y,
                     poses[..., 2]], axis=-1)


def hold_unbounded_side(pair: FloatArray, others: Sequence[float] = ()) -> FloatArray:
    """``(k_min, k_max)`` with an infinite side held at a finite turn inside it (kernel).

    At :data:`UNBOUNDED_SIDE_CURVATURE`, or at the largest finite magnitude among the
    pair and ``others`` when that is larger; finite sides are kept.
    """
    if not np.isinf(pair).any():
        return pair
    turns = [abs(float(v)) for v in (*pair, *others) if np.isfinite(v)]
    cap = max([UNBOUNDED_SIDE_CURVATURE, *turns])
    return np.clip(pair, -cap, cap)


def steering_limits(bounds: CurvatureBounds | ArrayLike) -> tuple[float, float] | None:
    """The curvatures a planner turns within; None where the bounds leave no turn one way.

    :func:`curvature_limits` of the bounds, with an unbounded side (the object sticks
    however tight the turn, e.g. ``mu |y_o| >= d_ro``: regime ``"unbounded"``) held at
    :data:`UNBOUNDED_SIDE_CURVATURE`, or at the other side's magnitude when that is
    larger, and both sides at most :data:`MAX_STEERING_CURVATURE`: every curvature
    within the bounds sticks, so this is safe, and the paths keep a turn radius their
    arithmetic and collision checks can hold. None is the mechanics' answer, not an
    error: bounds that stick on no motion at all, or on curvatures of one sign only
    (``k_min >= 0`` or ``k_max <= 0``: zero friction gives ``(0, 0)``, a point contact
    one curvature).
    Malformed bounds (a batch, NaN in a pair, ``k_min > k_max``) still raise.

    Examples
    --------
    >>> steering_limits((-0.5, 0.25)), steering_limits((0.0, 0.0))
    ((-0.5, 0.25), None)
    >>> steering_limits((-np.inf, 0.625)), steering_limits((-1e8, np.inf))
    ((-2.0, 0.625), (-10.0, 10.0))
    """
    if isinstance(bounds, CurvatureBounds):
        pair = np.array([np.asarray(bounds.k_min, float), np.asarray(bounds.k_max, float)])
        if pair.ndim != 1:
            return curvature_limits(bounds)  # a batch: its error
        if not bool(np.all(bounds.feasible)) or not pair[0] <= pair[1]:  # nothing sticks
            return None
    else:
        pair = as_float_array("bounds", bounds, finite=False, meaning="(k_min, k_max), 1/m")
        if pair.shape == (2,) and not np.isnan(pair).any() and pair[0] > pair[1]:
            raise ValueError(f"bounds must have k_min <= k_max, got ({pair[0]}, {pair[1]})")
    if pair.shape == (2,) and not np.isnan(pair).any():
        if not pair[0] < 0.0 < pair[1]:
            return None
        pair = np.clip(hold_unbounded_side(pair), -MAX_STEERING_CURVATURE,
                       MAX_STEERING_CURVATURE)
    return curvature_limits(pair)


def curvature_limits(bounds: CurvatureBounds | ArrayLike) -> tuple[float, float]:
    """``(k_min, k_max)`` of a :class:`~motioncone.CurvatureBounds` or of a pair, checked.

    Parameters
    ----------
    bounds : CurvatureBounds or array_like, shape (2,)
        Scalar bounds with ``k_min < 0 < k_max``, both finite (a path planner needs a
        minimum turn radius on each side) and within :data:`MAX_PATH_CURVATURE`.

    Returns
    -------
    tuple of float
        ``(k_min, k_max)`` in 1/m.

    Raises
    ------
    ValueError
        For a batch, a bound that is infinite, NaN or beyond :data:`MAX_PATH_CURVATURE`,
        or ``k_min >= 0`` or ``k_max <= 0``.

    Examples
    --------
    >>> curvature_limits((-0.5, 0.25))
    (-0.5, 0.25)
    """
    if isinstance(bounds, CurvatureBounds):
        pair = np.array([np.asarray(bounds.k_min, float), np.asarray(bounds.k_max, float)])
        if pair.ndim != 1:
            raise ValueError(f"bounds must be scalar bounds, got shape {pair.shape[1:]}")
    else:
        pair = as_float_array("bounds", bounds, finite=False, meaning="(k_min, k_max), 1/m")
    if pair.shape != (2,):
        raise ValueError(f"bounds must be (k_min, k_max), got shape {pair.shape}")
    k_min, k_max = (float(v) for v in pair)
    if not (np.isfinite(k_min) and np.isfinite(k_max)):
        raise ValueError(f"bounds must be finite for a path (turn radii > 0), got "
                         f"({k_min}, {k_max})")
    if max(-k_min, k_max) > MAX_PATH_CURVATURE:
        raise ValueError(f"bounds must be within +-MAX_PATH_CURVATURE = {MAX_PATH_CURVATURE}"
                         f" 1/m for a path (turn radii >= 1 mm), got ({k_min}, {k_max})")
    if not k_min < 0.0 < k_max:
        raise ValueError(f"bounds must have k_min < 0 < k_max, got ({k_min}, {k_max})")
    return k_min, k_max


def _turn(delta: FloatArray) -> FloatArray:
    """``delta`` mod 2 pi in ``[0, 2 pi)``, with near-full turns taken as none."""
    a = mod_two_pi(delta)
    return np.where(a > TWO_PI - ANGLE_TOL, 0.0, a)


def mod_two_pi(x: FloatArray) -> FloatArray:
    """``np.mod(x, TWO_PI)``, bitwise, without its ``fmod`` where ``|x| < 4 pi`` (kernel).

    There ``fmod(x, 2 pi)`` is ``x`` less or plus ``2 pi`` at most once, exactly (the
    difference of two floats within a factor 2 of each other is a float); NumPy then
    adds ``2 pi`` to a negative remainder and gives ``+0.0`` for a zero one: the same
    steps here. Larger values, infinities and NaN go to ``np.mod``.

    Examples
    --------
    >>> x = np.array([-7.0, -0.0, 1.0, 6.5, 20.0])
    >>> bool(np.array_equal(mod_two_pi(x), np.mod(x, TWO_PI)))
    True
    """
    x = np.asarray(x, float)
    if x.ndim == 0:
        return np.asarray(np.mod(x, TWO_PI))
    r = np.where(x >= TWO_PI, x - TWO_PI, np.where(x <= -TWO_PI, x + TWO_PI, x))
    r = np.where(r < 0.0, r + TWO_PI, r) + 0.0  # + 0.0: a zero remainder is +0.0
    far = ~(np.abs(x) < 2.0 * TWO_PI)  # also inf and NaN
    if far.any():
        r[far] = np.mod(x[far], TWO_PI)
    return np.asarray(r)


def _centre(pose: FloatArray, side: int, radius: Any) -> FloatArray:
    """Centre ``(..., 2)`` of the turning circle on ``side`` (+1 left, -1 right)."""
    th = pose[..., 2]
    return np.stack([pose[..., 0] - side * radius * np.sin(th),
                     pose[..., 1] + side * radius * np.cos(th)], axis=-1)


def _heading_on(normal: FloatArray, side: int) -> FloatArray:
    """Heading on a circle of ``side`` at the point whose outward radial is ``normal``."""
    return np.arctan2(side * normal[..., 0], -side * normal[..., 1])


def goal_centres(goals: FloatArray, k_min: Any, k_max: Any) -> FloatArray:
    """Centres ``(2, ..., 2)`` of the left and right turning circles at goal poses (kernel).

    What :func:`pose_word_lengths` computes at the goals; pass it as ``centres`` when the
    same goals are reached from many starts.
    """
    return _circle_centres(goals, 1.0 / k_max, -1.0 / k_min)


def _circle_centres(pose: FloatArray, left: Any, right: Any) -> FloatArray:
    """:func:`_centre` of the left circle (radius ``left``) and the right one: ``(2, ..., 2)``.

    The pose's sine and cosine are found once for both.
    """
    x, y, sin, cos = pose[..., 0], pose[..., 1], np.sin(pose[..., 2]), np.cos(pose[..., 2])
    sides = (1 * left, -1 * right)  # side * radius, as _centre
    return np.stack([np.stack([x - r * sin for r in sides]),
                     np.stack([y + r * cos for r in sides])], axis=-1)


def _csc(th0: FloatArray, goal_th: FloatArray, radii: FloatArray, starts: FloatArray,
         ends: FloatArray, out: FloatArray, turns: FloatArray) -> None:
    """The CSC words' segment lengths into ``out`` ``(4, ..., 3)`` (NaN: no such word).

    ``radii`` are the left and right radii; ``starts`` and ``ends`` the left and right
    turning circles' centres at the start and at the goals, each ``(2, ..., 2)``. The
    two turns (before :func:`_turn`) go to ``turns`` ``(2, 4, ...)``.
    """
    i1, i3 = _CSC_I1, _CSC_I3
    dx, dy = ends[i3, ..., 0] - starts[i1, ..., 0], ends[i3, ..., 1] - starts[i1, ..., 1]
    shape = (-1,) + (1,) * (dx.ndim - 1)
    r1, r3 = radii[i1], radii[i3]
    s1, s3 = _CSC_FIRST.reshape(shape), _CSC_LAST.reshape(shape)
    a = s3 * r3 - s1 * r1
    dd = (dx * dx + dy * dy) - a * a
    out[..., 1] = np.sqrt(np.where(dd >= 0, dd, np.nan))
    phi = np.arctan2(dy, dx) - np.arctan2(a, out[..., 1])
    turns[0] = s1 * (phi - th0)
    turns[1] = s3 * (goal_th - phi)


def _ccc(th0: FloatArray, goal_th: FloatArray, radii: FloatArray, starts: FloatArray,
         ends: FloatArray, turns: FloatArray) -> None:
    """The CCC words' three turns (before :func:`_turn`) into ``turns`` ``(3, 4, ...)``.

    Each word on both branches of its middle circle; arguments as :func:`_csc`.
    """
    i1 = _CCC_I1
    c1x, c1y = starts[i1, ..., 0], starts[i1, ..., 1]
    c3x, c3y = ends[i1, ..., 0], ends[i1, ..., 1]
    dx, dy = c3x - c1x, c3y - c1y
    shape = (-1,) + (1,) * (dx.ndim - 1)
    s1, branch = _CCC_FIRST.reshape(shape), _CCC_BRANCH.reshape(shape)
    big = radii[i1] + radii[1 - i1]
    d = np.hypot(dx, dy)
    hh = big * big - 0.25 * d * d
    bh = branch * np.sqrt(np.where((hh >= 0) & (d > 0), hh, np.nan))
    safe = np.where(d > 0, d, 1.0)
    ux, uy = dx / safe, dy / safe
    c2x, c2y = c1x + 0.5 * dx + bh * -uy, c1y + 0.5 * dy + bh * ux
    h1 = np.arctan2(s1 * ((c2x - c1x) / big), -s1 * ((c2y - c1y) / big))
    h2 = np.arctan2(-s1 * ((c3x - c2x) / big), s1 * ((c3y - c2y) / big))
    turns[0] = s1 * (h1 - th0)
    turns[1] = -s1 * (h2 - h1)
    turns[2] = s1 * (goal_th - h2)


def pose_word_lengths(start: FloatArray, goals: FloatArray, k_min: Any, k_max: Any,
                      centres: FloatArray | None = None
                      ) -> tuple[list[tuple[int, ...]], FloatArray]:
    """Every CSC and CCC word to every goal pose (kernel).

    Returns the words (:data:`POSE_WORDS`) and their segment lengths, shape ``(W, M, 3)``
    for goals ``(M, 3)``, NaN where a word does not exist; all words and goals at once.
    Starts, goals and the bounds broadcast: starts ``(N, 1, 3)``, goals ``(N, M, 3)`` and
    bounds ``(N, 1)`` give ``(W, N, M, 3)``. ``centres`` is :func:`goal_centres` of the
    goals, if already known.
    """
    left, right = 1.0 / np.asarray(k_max, float), -1.0 / np.asarray(k_min, float)
    starts = _circle_centres(start, left, right)
    ends = goal_centres(goals, k_min, k_max) if centres is None else centres
    extra = max(0, ends.ndim - starts.ndim)  # a start for many goals: axes for the goals
    starts = starts.reshape(starts.shape[:1] + (1,) * extra + starts.shape[1:])
    th0, goal_th = start[..., 2], goals[..., 2]
    shape = np.broadcast_shapes(th0.shape, goal_th.shape, ends.shape[1:-1])
    radii = np.stack([left, right] if left.shape == right.shape
                     else np.broadcast_arrays(left, right))
    radii = radii.reshape((2,) + (1,) * (len(shape) + 1 - radii.ndim) + radii.shape[1:])
    out = np.empty((8, *shape, 3))
    turns = np.empty((5, 4, *shape))
    _csc(th0, goal_th, radii, starts, ends, out[:4], turns[:2])
    _ccc(th0, goal_th, radii, starts, ends, turns[2:])
    turned = _turn(turns)
    i1, i3, j1 = _CSC_I1, _CSC_I3, _CCC_I1
    out[:4, ..., 0] = radii[i1] * turned[0]
    out[:4, ..., 2] = radii[i3] * turned[1]
    out[4:, ..., 0] = radii[j1] * turned[2]
    out[4:, ..., 1] = radii[1 - j1] * turned[3]
    out[4:, ..., 2] = radii[j1] * turned[4]
    return list(POSE_WORDS), out


def point_word_lengths(start: FloatArray, goals: FloatArray, k_min: float,
                       k_max: float) -> tuple[list[tuple[int, ...]], FloatArray]:
    """Every CS and CC word to every goal point ``(M, 2)`` (kernel): lengths ``(W, M, 2)``."""
    radius = {1: 1.0 / k_max, -1: -1.0 / k_min}
    words: list[tuple[int, ...]] = []
    lengths = []
    for s1 in (1, -1):
        r1 = radius[s1]
        c1 = _centre(start, s1, r1)
        dvec = goals - c1
        a = -s1 * r1
        dd = np.einsum("...i,...i", dvec, dvec) - a * a
        straight = np.sqrt(np.where(dd >= 0, dd, np.nan))
        phi = np.arctan2(dvec[..., 1], dvec[..., 0]) - np.arctan2(a, straight)
        words.append((s1, 0))
        lengths.append(np.stack([r1 * _turn(s1 * (phi - start[2])), straight], axis=-1))
        r2 = radius[-s1]
        d = np.hypot(dvec[..., 0], dvec[..., 1])
        big = r1 + r2
        along = (big * big - r2 * r2 + d * d) / (2 * np.where(d > 0, d, 1.0))
        hh = big * big - along * along
        for branch in (1, -1):
            h = np.sqrt(np.where((hh >= 0) & (d > 0), hh, np.nan))
            u = dvec / np.where(d > 0, d, 1.0)[..., None]
            perp = np.stack([-u[..., 1], u[..., 0]], axis=-1)
            c2 = c1 + along[..., None] * u + branch * h[..., None] * perp
            h1 = _heading_on((c2 - c1) / big, s1)
            hg = _heading_on((goals - c2) / r2, -s1)
            words.append((s1, -s1))
            lengths.append(np.stack([r1 * _turn(s1 * (h1 - start[2])),
                                     r2 * _turn(-s1 * (hg - h1))], axis=-1))
    return words, np.stack(lengths)


def _path(start: FloatArray, word: tuple[int, ...], lengths: FloatArray, k_min: float,
          k_max: float, offset: tuple[float, float]) -> PushPath:
    """The :class:`PushPath` of a word and its segment lengths (zero-length pieces dropped)."""
    curv = {1: k_max, 0: 0.0, -1: k_min}
    segs = tuple(PathSegment(_KIND[s], curv[s], float(n))
                 for s, n in zip(word, lengths, strict=True) if n > LENGTH_TOL)
    return PushPath((float(start[0]), float(start[1]), float(start[2])), segs, offset)


def _best(words: list[tuple[int, ...]], lengths: FloatArray) -> tuple[int, int]:
    """Indices (word, goal) of the shortest existing candidate."""
    total = np.where(np.isnan(lengths).any(-1), np.inf, lengths.sum(-1))
    w, m = np.unravel_index(int(np.argmin(total)), total.shape)
    return int(w), int(m)


def _as_pose(name: str, value: ArrayLike, size: int) -> FloatArray:
    """A pose (3,) or a point (2,), checked."""
    p = as_float_array(name, value, meaning="(x, y, theta)" if size == 3 else "(x, y)")
    if p.shape != (size,):
        raise ValueError(f"{name} must have shape ({size},), got shape {p.shape}")
    return p


def shortest_path_to_pose(start: ArrayLike, goal: ArrayLike,
                          bounds: CurvatureBounds | ArrayLike) -> PushPath:
    """Shortest forward path of the robot from a pose to a pose under curvature bounds.

    The best of Dubins' CSC and CCC words with left radius ``1/k_max`` and right radius
    ``1/|k_min|``.

    Parameters
    ----------
    start, goal : array_like, shape (3,)
        The robot's poses ``(x, y, theta)`` in W.
    bounds : CurvatureBounds or array_like, shape (2,)
        ``(k_min, k_max)``, ``k_min < 0 < k_max`` (see :func:`curvature_limits`).

    Returns
    -------
    PushPath
        The path of the robot alone (offset ``(0, 0)``).

    Examples
    --------
    >>> p = shortest_path_to_pose((0, 0, 0), (0, 2, np.pi), (-1.0, 1.0))
    >>> p.word, round(p.length, 6)
    ('L', 3.141593)
    """
    k_min, k_max = curvature_limits(bounds)
    s, g = _as_pose("start", start, 3), _as_pose("goal", goal, 3)
    words, lengths = pose_word_lengths(s, g[None], k_min, k_max)
    w, _ = _best(words, lengths)
    return _path(s, words[w], lengths[w, 0], k_min, k_max, (0.0, 0.0))


def shortest_path_to_point(start: ArrayLike, goal: ArrayLike,
                           bounds: CurvatureBounds | ArrayLike) -> PushPath:
    """Shortest forward path of the robot from a pose to a point (heading free).

    The best of the CS and CC words (Bui, Boissonnat, Soueres and Laumond, 1994) with
    left radius ``1/k_max`` and right radius ``1/|k_min|``.

    Parameters
    ----------
    start : array_like, shape (3,)
        The robot's pose ``(x, y, theta)`` in W.
    goal : array_like, shape (2,)
        The robot's goal position in W.
    bounds : CurvatureBounds or array_like, shape (2,)
        ``(k_min, k_max)``, ``k_min < 0 < k_max``.

    Returns
    -------
    PushPath
        The path of the robot alone.

    Examples
    --------
    >>> p = shortest_path_to_point((0, 0, 0), (3, 0), (-1.0, 1.0))
    >>> p.word, p.length
    ('S', 3.0)
    """
    k_min, k_max = curvature_limits(bounds)
    s, g = _as_pose("start", start, 3), _as_pose("goal", goal, 2)
    words, lengths = point_word_lengths(s, g[None], k_min, k_max)
    w, _ = _best(words, lengths)
    return _path(s, words[w], lengths[w, 0], k_min, k_max, (0.0, 0.0))


def robot_goals(goal_O: FloatArray, headings: FloatArray,
                offset: tuple[float, float]) -> FloatArray:
    """Robot poses ``(M, 3)`` that put the object's centre at ``goal_O`` (kernel)."""
    d, y = offset
    c, s = np.cos(headings), np.sin(headings)
    return np.stack([goal_O[0] - c * d + s * y, goal_O[1] - s * d - c * y, headings], axis=-1)


def _heading_free(s: FloatArray, g: FloatArray, k_min: float, k_max: float,
                  offset: tuple[float, float], samples: int) -> tuple[int, FloatArray, float]:
    """Best word, its lengths and the final heading for an object goal position."""
    def shortest(th: FloatArray) -> tuple[FloatArray, FloatArray]:
        words, lengths = pose_word_lengths(s, robot_goals(g, th, offset), k_min, k_max)
        return np.where(np.isnan(lengths).any(-1), np.inf, lengths.sum(-1)), lengths

    grid = np.linspace(-np.pi, np.pi, samples, endpoint=False)
    total, _ = shortest(grid)
    best = int(np.argmin(np.min(total, axis=0)))
    width = TWO_PI / samples
    res = minimize_scalar(lambda t: float(np.min(shortest(np.array([t]))[0])),
                          bounds=(grid[best] - width, grid[best] + width), method="bounded",
                          options={"xatol": HEADING_XTOL})
    gain = float(np.min(total[:, best])) - float(res.fun)
    th = float(res.x) if gain > REFINE_GAIN else float(grid[best])
    total1, lengths1 = shortest(np.array([th]))
    w = int(np.argmin(total1[:, 0]))
    return w, lengths1[w, 0], th


def shortest_push_path(push: PushConfiguration, start: ArrayLike, goal: ArrayLike, *,
                       bounds: CurvatureBounds | ArrayLike | None = None,
                       heading_samples: int = HEADING_SAMPLES) -> PushPath:
    """Shortest forward stable-pushing path that brings the *object* of ``push`` to a goal.

    Parameters
    ----------
    push : PushConfiguration
        One push: its ``d_ro`` and ``y_o`` place the object on the robot, and, unless
        ``bounds`` is given, :func:`~motioncone.planning.planning_bounds` of it bound the
        curvature.
    start : array_like, shape (3,)
        The robot's start pose ``(x, y, theta)`` in W.
    goal : array_like, shape (3,) or (2,)
        The object's goal pose ``(x, y, theta)`` (exact: one robot goal pose) or goal
        position ``(x, y)`` (heading free: the robot's final heading is searched on
        ``heading_samples`` values and refined, see the module docstring).
    bounds : CurvatureBounds or array_like, shape (2,), optional
        ``(k_min, k_max)`` to hold instead, ``k_min < 0 < k_max``. An unbounded side is
        turned at :data:`UNBOUNDED_SIDE_CURVATURE` (:func:`steering_limits`).
    heading_samples : int, optional
        Final headings tried for a goal position (default 720), an integer in
        ``8..MAX_HEADING_SAMPLES`` (100 000).

    Returns
    -------
    PushPath
        The robot's path, with the offset, so that :meth:`PushPath.object_poses` gives
        the object's.

    Raises
    ------
    ValueError
        Naming the parameter that is malformed.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> p = shortest_push_path(PAPER_PUSH, (-2, 1, 0), (2, 1), bounds=(-0.322, 0.322))
    >>> p.word, round(p.length, 6), np.round(p.object_poses(0.1)[-1, :2], 6).tolist()
    ('S', 3.34, [2.0, 1.0])
    """
    one_push(push)
    b = sticking_bounds(push) if bounds is None else bounds
    k_range = steering_limits(b)
    if k_range is None:  # a turn of one sign only: curvature_limits says why
        k_range = curvature_limits(b)
    return offset_push_path(start, goal, k_range, (float(push.d_ro), float(push.y_o)),
                            heading_samples)


def offset_push_path(start: ArrayLike, goal: ArrayLike, k_range: tuple[float, float],
                     offset: tuple[float, float],
                     heading_samples: int = HEADING_SAMPLES) -> PushPath:
    """:func:`shortest_push_path` for the object at ``offset`` ``(d_ro, y_o)`` in R (kernel)."""
    k_min, k_max = k_range
    s = _as_pose("start", start, 3)
    g = as_float_array("goal", goal, meaning="object goal (x, y[, theta])")
    if g.shape not in ((2,), (3,)):
        raise ValueError(f"goal must have shape (2,) or (3,), got shape {g.shape}")
    off = offset
    if (isinstance(heading_samples, bool) or not isinstance(heading_samples, (int, np.integer))
            or not 8 <= heading_samples <= MAX_HEADING_SAMPLES):
        raise ValueError(f"heading_samples must be an integer in 8..{MAX_HEADING_SAMPLES}, "
                         f"got {heading_samples!r}")
    if g.shape == (3,):  # the goal heading nearest the start's: the same pose, a turn apart,
        # is the same float (else the circles of the two ends are apart by rounding)
        g = np.array([g[0], g[1], s[2] + float(wrap_angle(g[2] - s[2]))])
        rg = robot_goals(g[:2], g[2:], off)
        words, lengths = pose_word_lengths(s, rg, k_min, k_max)
        w, _ = _best(words, lengths)
        return _path(s, words[w], lengths[w, 0], k_min, k_max, off)
    w, seg, _ = _heading_free(s, g, k_min, k_max, off, int(heading_samples))
    return _path(s, pose_word_lengths(s, s[None], k_min, k_max)[0][w], seg, k_min, k_max, off)
