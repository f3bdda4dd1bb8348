"""Closed loops against :func:`motioncone.sim.simulate_push`, and what a run measured.

:class:`MPCController` turns a :class:`~motioncone.planning.StablePushingMPC` into a
controller of the library's protocol, ``controller(state) -> Command(v, omega, stop)``
(:mod:`motioncone.sim.controller`), one plan per configuration of the batch,
warm-started from the previous plan shifted by the control period; a configuration
whose box is delivered asks to stop (with ``stop_tolerance``, once it is settled
nearer). The command held over a period is the plan's velocity after its first
acceleration for that period, projected into the bounds
(:meth:`~motioncone.CurvatureBounds.project`) so that rounding never commands the
simulator outside them. A failed solve is not applied: the shifted previous plan is
used instead, and counted.

The loop is closed on the box. At every control instant the controller measures, from
the state it is given (the robot's pose and the box's, :class:`~motioncone.sim.SimState`),
where the box sits on the bumper: the pushed face's pose in R,
:attr:`~motioncone.sim.SimState.object_R`, whose ``(x, y)`` are the contact's true
``(d_ro, y_o)`` and whose yaw is the box's yaw on the bumper (recorded in
:attr:`PlanRecord.contacts`). The NMPC's model of the box is that contact (its
``offset``), and its sticking bounds are the ones of that contact: the bounds of the
push with the measured ``d_ro`` and ``y_o`` and the contact segment where the bumper
meets the face (:func:`~motioncone.planning.limits.planning_bounds`, recomputed when the
offset moves by more than :data:`CONTACT_RESOLUTION`; an MPC built with given bounds
keeps them). The goal and the reference are the box's, so a box off the bumper's centre
is steered to its goal, not the point ahead of the robot's axle where the plan thought
it was. While the face is off the bumper (a contact of 0 points) the last measured
contact is kept.

The simulator's robot starts at the origin of its world facing +x; ``start`` places that
origin in the task's frame (the paper's start is ``(-2, 1, 0)``), so goals, obstacles and
results are in the task's frame. :func:`push_metrics` reads a trajectory back.

With a reference path (:class:`ReferencePath`: a polyline of object positions, or a path
object with ``object_poses(step)`` such as :class:`~motioncone.planning.PushPath`), the
controller tracks it: each step it finds the object's progress along the polyline (the
nearest point, never going back), hands the MPC the ``N`` points ``reference_speed * dt``
apart ahead of it (clamped at the end) as the tracking reference, and the polyline's end
as the goal.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array, as_scalar, broadcast_named
from ..bounds import CurvatureBounds
from ..poses import QUARTER_TURN, compose, relative_pose
from ..push import PushConfiguration, bumper_from_contact
from ..sim import Command, PushTrajectory, SimState
from ..sim.modes import MODES
from .limits import RobotLimits, sticking_bounds
from .mpc import MPCSolution, StablePushingMPC

__all__ = ["MPCController", "PlanRecord", "ReferencePath", "contact_bounds",
           "obstacle_clearance", "push_metrics", "to_task_frame"]

#: Spacing (metres, along the robot's path) at which a path object is sampled.
REFERENCE_STEP = 0.01
#: The default ``reference_speed`` as a fraction of the robot's ``v_max``: on a turn of
#: curvature ``k`` the object moves ``sqrt((1 - k y_o)^2 + (k d_ro)^2)`` times faster than
#: the robot (1.02 at the paper's bounds), and the rest is room to catch up.
REFERENCE_SPEED_FRACTION = 0.8
#: The measured contact's bounds are recomputed when its ``(d_ro, y_o)`` moves by more
#: than this, metres.
CONTACT_RESOLUTION = 1e-3
#: Seconds over which :class:`MPCController` averages the object's measured distance to
#: its goal to tell whether it still gets nearer (``stop_tolerance``).
SETTLE_WINDOW = 0.5


def to_task_frame(start: ArrayLike, pose: ArrayLike) -> FloatArray:
    """Poses ``(..., 3)`` of the simulator's world in the task frame where it starts at ``start``.

    Parameters
    ----------
    start : array_like, shape (..., 3)
        The simulator's origin (the robot's start) in the task frame.
    pose : array_like, shape (..., 3)
        Poses in the simulator's world.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        The same poses in the task frame.

    Raises
    ------
    ValueError
        Unless both are finite with a last axis of 3 (``x, y, theta``) and the start's
        batch broadcasts with the poses' (a pose of more axes has a time axis too).

    Examples
    --------
    >>> to_task_frame([-2.0, 1.0, 0.0], [0.66, 0.0, 0.0]).tolist()
    [-1.34, 1.0, 0.0]
    """
    s = as_float_array("start", start, meaning="the start pose (x, y, theta) in the task frame")
    p = as_float_array("pose", pose, meaning="poses (x, y, theta) in the simulator's world")
    for name, arr in (("start", s), ("pose", p)):
        if arr.shape[-1:] != (3,):
            raise ValueError(f"{name} must have shape (..., 3) holding (x, y, theta), got "
                             f"shape {arr.shape}")
    c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
    if p.ndim > s.ndim:  # a time axis: broadcast the start over it
        c, sn, s = c[..., None], sn[..., None], s[..., None, :]
    broadcast_named(start=s, pose=p)
    x = s[..., 0] + c * p[..., 0] - sn * p[..., 1]
    y = s[..., 1] + sn * p[..., 0] + c * p[..., 1]
    return np.stack([x, y, s[..., 2] + p[..., 2]], axis=-1)


@dataclass(frozen=True)
class ReferencePath:
    """A polyline of object positions to track, with its arc length.

    Parameters
    ----------
    points : array_like, shape (M, 2)
        Object positions in the task frame, M >= 2, in the order to follow; repeated
        consecutive points are dropped.
    arc : numpy.ndarray, shape (M,)
        Computed, not given: the arc length along the polyline at each point, metres
        (0 at the first).

    Raises
    ------
    ValueError
        For a shape other than (M, 2), non-finite points, or fewer than two distinct ones.

    Examples
    --------
    >>> ref = ReferencePath([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    >>> ref.length, ref.at([0.5, 1.5, 9.0]).tolist()
    (2.0, [[0.5, 0.0], [1.0, 0.5], [1.0, 1.0]])
    >>> ref.progress([0.9, 0.6], since=0.0, window=5.0)
    1.6
    """

    points: FloatArray
    arc: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        pts = as_float_array("reference", self.points, meaning="object positions, metres")
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ValueError(f"reference must have shape (M, 2) (object positions in the "
                             f"task frame), got shape {pts.shape}")
        keep = np.r_[True, np.any(np.diff(pts, axis=0) != 0.0, axis=1)]
        pts = pts[keep]
        if len(pts) < 2:
            raise ValueError(f"reference must hold at least two distinct points, got "
                             f"{len(pts)}")
        object.__setattr__(self, "points", pts)
        seg = np.hypot(*np.diff(pts, axis=0).T)
        object.__setattr__(self, "arc", np.r_[0.0, np.cumsum(seg)])

    @classmethod
    def from_path(cls, path: Any, step: float = REFERENCE_STEP) -> ReferencePath:
        """The reference of an array ``(M, 2)`` or of a path with ``object_poses(step)``."""
        if isinstance(path, ReferencePath):
            return path
        if hasattr(path, "object_poses"):
            return cls(np.asarray(path.object_poses(step), dtype=float)[:, :2])
        return cls(path)

    @property
    def length(self) -> float:
        """Arc length of the polyline, metres."""
        return float(self.arc[-1])

    @property
    def end(self) -> FloatArray:
        """The last point, shape (2,)."""
        return self.points[-1].copy()

    def at(self, s: ArrayLike) -> FloatArray:
        """Points ``(..., 2)`` at arc lengths ``s``, clamped to ``[0, length]``."""
        t = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        return np.stack([np.interp(t, self.arc, c) for c in self.points.T], axis=-1)

    def progress(self, point: ArrayLike, since: float, window: float) -> float:
        """Arc length of the point of the polyline nearest ``point``, not before ``since``.

        Only the stretch ``[since, since + window]`` is searched, so that a path passing
        near itself is not short-cut; the result is never below ``since``.
        """
        q = np.asarray(point, dtype=float)
        lo, hi = since, min(since + window, self.length)
        i0 = max(int(np.searchsorted(self.arc, lo, side="right")) - 1, 0)
        i1 = min(int(np.searchsorted(self.arc, hi, side="left")), len(self.arc) - 1)
        a, b = self.points[i0:i1], self.points[i0 + 1:i1 + 1]
        seg = self.arc[i0 + 1:i1 + 1] - self.arc[i0:i1]
        if not len(seg):
            return float(lo)
        u = np.clip(np.einsum("ij,ij->i", q - a, b - a) / seg**2, 0.0, 1.0)
        s = np.clip(self.arc[i0:i1] + u * seg, lo, hi)
        d = np.hypot(*(self.at(s) - q).T)
        return float(s[int(np.argmin(d))])


@dataclass
class PlanRecord:
    """What a controller did for one configuration of the batch.

    Parameters
    ----------
    solve_times : list of float
        Wall time of every solve, seconds.
    failures : int
        Solves that did not converge (their plan was not applied).
    commands : list of tuple
        ``(t, v, omega)`` sent to the simulator.
    reached : float or None
        Time the object first came within the tolerance of its goal, seconds.
    stopped : float or None
        Time the robot stopped, seconds: when it was reached, or later where an
        :class:`MPCController`'s ``stop_tolerance`` kept it pushing nearer.
    progress : list of float
        With a reference: the object's progress along it at every step, metres.
    contacts : list of tuple
        ``(t, d_ro, y_o, yaw, k_min, k_max)`` measured at every step: the pushed face's
        pose in R (metres, radians) and the bounds held for it (1/m).
    """

    solve_times: list[float] = field(default_factory=list)
    failures: int = 0
    commands: list[tuple[float, float, float]] = field(default_factory=list)
    reached: float | None = None
    stopped: float | None = None
    progress: list[float] = field(default_factory=list)
    contacts: list[tuple[float, ...]] = field(default_factory=list)


class MPCController:
    """The simulator's controller from a stable-pushing MPC, one plan per configuration.

    Parameters
    ----------
    mpc : StablePushingMPC
        The planner (its bounds are the ones commands are projected into).
    goals : array_like, shape (B, 2) or (2,), or None
        The object's goal per configuration, in the task frame; None (only with a
        ``reference``): the end of each reference.
    start : array_like, shape (B, 3) or (3,), optional
        Where the simulator's robot starts, in the task frame (default the origin).
    period : float, optional
        Control period, seconds: the simulator's ``dt`` (default 0.05, 20 Hz).
    tolerance : float, optional
        The object within this distance of its goal is delivered: the robot stops
        (default 0.1 m; with ``stop_tolerance``, later). With a reference, the object
        must also have progressed to within ``2 * tolerance`` of the reference's end.
    project : bool, optional
        Project commands into the bounds (default: when the MPC holds them).
    reference : optional
        Object paths to track, in the task frame: for B = 1 one polyline (array
        ``(M, 2)``), a :class:`ReferencePath` or a path with ``object_poses(step)``
        (:class:`~motioncone.planning.PushPath`, sampled every ``REFERENCE_STEP`` m);
        for a batch a sequence of B of them (None entries: no tracking). One path with
        B > 1 is tracked by every configuration. Default None: no tracking.
    reference_speed : float, optional
        Speed of the reference points ahead of the object's progress, m/s, > 0: the
        stage ``k`` point is ``k * reference_speed * dt`` ahead along the polyline
        (default ``REFERENCE_SPEED_FRACTION * v_max``, 0.4 m/s).
    measure_contact : bool, optional
        Model the box where it is measured on the bumper, with that contact's bounds
        (default True, module docs); False models it where the MPC's push puts it.
    stop_tolerance : float, optional
        Once the object is within ``tolerance`` (delivered, ``reached``), keep pushing
        until it is within this distance of its goal, metres, or until it gets no nearer
        (it stalls or passes by), then stop (``stopped``). Default
        None: stop at ``tolerance``, where the object then lies at the edge of it, so
        that a measurement off by millimetres leaves the true object outside. At most
        ``tolerance``. Nearer is judged on the mean measured distance over
        :data:`SETTLE_WINDOW` seconds (at least two steps) against the window before,
        so a stalled object stops ``2 n - 1`` steps after it was reached at the
        earliest. An object within ``tolerance`` at the first step is not pushed.

    Examples
    --------
    >>> from motioncone import PushConfiguration, simulate_push
    >>> push = PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48)
    >>> ctrl = MPCController(StablePushingMPC(push), [1.0, 0.0])  # doctest: +SKIP
    >>> tr = simulate_push(push, v=[0.0], duration=0.5, dt=0.05,
    ...                    controller=ctrl)  # doctest: +SKIP
    >>> len(ctrl.records[0].solve_times)  # doctest: +SKIP
    10
    >>> line = MPCController(StablePushingMPC(push), None,
    ...                      reference=[[0.66, 0.0], [3.0, 0.2]])  # doctest: +SKIP
    """

    def __init__(self, mpc: StablePushingMPC, goals: ArrayLike | None, *,
                 start: ArrayLike = (0, 0, 0), period: float = 0.05,
                 tolerance: float = 0.1, project: bool | None = None,
                 reference: Any = None, reference_speed: float | None = None,
                 measure_contact: bool = True, stop_tolerance: float | None = None) -> None:
        if not isinstance(mpc, StablePushingMPC):
            raise ValueError(f"mpc must be a StablePushingMPC, got {type(mpc).__name__}")
        given = None if goals is None else _goals(goals, [])
        refs = _references(reference, None if given is None else len(given))
        self.references = refs
        self.goals = _goals(goals, refs) if given is None else given
        self.start = batch_starts(start, len(self.goals))
        self.period = as_scalar("period", period, lower=0.0, strict=True, meaning="seconds")
        self.tolerance = as_scalar("tolerance", tolerance, lower=0.0, meaning="metres")
        self.stop_tolerance = None if stop_tolerance is None else as_scalar(
            "stop_tolerance", stop_tolerance, lower=0.0, meaning="metres")
        if self.stop_tolerance is not None and self.stop_tolerance > self.tolerance:
            raise ValueError(f"stop_tolerance must be at most tolerance ({self.tolerance:g} "
                             f"m), got {stop_tolerance!r}")
        speed = (REFERENCE_SPEED_FRACTION * mpc.limits.v_max if reference_speed is None
                 else reference_speed)
        self.reference_speed = as_scalar("reference_speed", speed, lower=0.0, strict=True,
                                         meaning="m/s")
        self.mpc = mpc
        self.project = mpc.sticking if project is None else bool(project)
        n = len(self.goals)
        self.records = [PlanRecord() for _ in range(n)]
        self._plans: list[MPCSolution | None] = [None] * n
        self._velocity = np.zeros((n, 2))
        self._progress = np.zeros(n)
        self._since: list[list[float]] = [[] for _ in range(n)]  # distances once reached
        self.measure_contact = bool(measure_contact)
        nominal = (float(mpc.push.d_ro), float(mpc.push.y_o))
        #: Per configuration: the contact ``(d_ro, y_o)`` modelled and its bounds.
        self._offsets = np.tile(nominal, (n, 1))
        self._bounds: list[CurvatureBounds] = [mpc.bounds] * n

    def __call__(self, state: SimState) -> Command:
        """Commands ``(v, omega)`` and ``stop`` (stopped), shape (B,), for the batch's state."""
        t = float(state.t)
        robot_W = np.asarray(state.robot_W, dtype=float).reshape(-1, 3)
        object_W = np.asarray(state.object_W, dtype=float).reshape(-1, 3)
        if len(robot_W) != len(self.goals):
            raise ValueError(f"the batch has {len(robot_W)} configurations but "
                             f"{len(self.goals)} goals were given")
        robot = to_task_frame(self.start, robot_W)
        obj = to_task_frame(self.start, object_W)
        on_bumper = np.asarray(state.object_R, dtype=float).reshape(-1, 3)
        touching = np.asarray(state.contact).reshape(-1) != 0  # UNKNOWN: a start, flush
        for i in range(len(self.goals)):
            rec = self.records[i]
            if self.measure_contact and touching[i]:
                self._measure(i, on_bumper[i])
            b = self._bounds[i]
            rec.contacts.append((t, *self._offsets[i], float(on_bumper[i, 2]),
                                 float(b.k_min), float(b.k_max)))
            ref, path = self._track(i, obj[i, :2]), self.references[i]
            left = float(np.hypot(*(obj[i, :2] - self.goals[i])))
            if (rec.reached is None and left < self.tolerance
                    and (path is None or self._progress[i] >= path.length
                         - 2 * self.tolerance)):
                rec.reached = t
            if rec.reached is not None and rec.stopped is None:
                self._settle(i, t, left)
            if rec.stopped is not None:
                self._velocity[i] = 0.0
            else:
                self._velocity[i] = self._command(i, robot[i], ref)
            rec.commands.append((t, float(self._velocity[i, 0]), float(self._velocity[i, 1])))
        stop = np.array([r.stopped is not None for r in self.records])
        return Command(self._velocity[:, 0].copy(), self._velocity[:, 1].copy(), stop)

    def _settle(self, i: int, t: float, left: float) -> None:
        """Stop configuration ``i`` (reached, ``left`` metres off) unless it gets nearer.

        Nearer: the mean of the last ``n`` measured distances below the mean of the ``n``
        before, ``n`` the control steps in :data:`SETTLE_WINDOW` (at least 2): the NMPC
        slows to millimetres a step near the goal, less than a measurement's noise, so
        one step against the last says nothing.
        """
        seen = self._since[i]
        seen.append(left)
        n = max(2, math.ceil(SETTLE_WINDOW / self.period - 1e-9))
        if (self.stop_tolerance is None or not self.records[i].commands  # there at the start
                or left < self.stop_tolerance
                or (len(seen) >= 2 * n and np.mean(seen[-n:]) >= np.mean(seen[-2 * n:-n]))):
            self.records[i].stopped = t

    def _measure(self, i: int, on_bumper: FloatArray) -> None:
        """Model configuration ``i``'s box at its measured contact, with its bounds."""
        offset = on_bumper[:2]
        if np.max(np.abs(offset - self._offsets[i])) <= CONTACT_RESOLUTION:
            return
        self._offsets[i] = offset
        if not (self.mpc.own_bounds and self.mpc.sticking):
            return
        try:
            self._bounds[i] = contact_bounds(
                self.mpc.push, offset, speed=self.mpc.limits.v_max,
                floor_friction=self.mpc.floor_friction)
        except ValueError:  # the face barely on the bumper: no sticking there; keep the last
            pass

    def _track(self, i: int, obj: FloatArray) -> FloatArray | None:
        """The stage 1..N reference of configuration ``i`` ahead of its progress (or None)."""
        path = self.references[i]
        if path is None:
            return None
        prob = self.mpc.problem
        reach = self.mpc.limits.v_max * prob.horizon * prob.dt  # the horizon's reach
        s = path.progress(obj, since=float(self._progress[i]), window=reach)
        self._progress[i] = s
        self.records[i].progress.append(s)
        ahead = s + self.reference_speed * prob.dt * np.arange(1, prob.horizon + 1)
        return path.at(ahead)

    def _command(self, i: int, pose: FloatArray, ref: FloatArray | None = None) -> FloatArray:
        """One configuration's command: solve, fall back on failure, ramp, project."""
        b = self._bounds[i]
        k_range = (None if b is self.mpc.bounds
                   else np.asarray(b.shrunk(self.mpc.margin), dtype=float))
        state = np.r_[pose, self._velocity[i]]

        def solve(warm: MPCSolution | None) -> MPCSolution:
            return self.mpc.solve(state, self.goals[i], warm, ref, offset=self._offsets[i],
                                  k_range=k_range)

        self._plans[i], (v, w) = receding_step(
            solve, self._plans[i], self._velocity[i], self.records[i], self.mpc.limits,
            self.period, self.mpc.problem.dt)
        if self.project:
            v_p, w_p = b.project(v, w)
            v, w = float(v_p), float(w_p)
        return np.array([v, w])


def receding_step(solve: Callable[[Any], Any], plan: Any, velocity: FloatArray,
                  record: PlanRecord, limits: RobotLimits, period: float,
                  dt: float) -> tuple[Any, tuple[float, float]]:
    """One receding-horizon step of an MPC controller: solve, fall back, ramp.

    The last plan, shifted by ``period`` (its ``shifted(period, dt)``), warm-starts
    ``solve(warm)``; the solve's time and a failure are recorded. A converged plan is
    kept; after a failure the shifted last one is (None before any plan). The command is
    ``velocity`` plus the kept plan's first accelerations over ``period`` (without a
    plan: braking at the acceleration limits), within the speed limits, ``v >= 0``.

    Parameters
    ----------
    solve : callable
        ``solve(warm) -> solution`` with ``success``, ``solve_time``, ``inputs`` and
        ``shifted(by, dt)``.
    plan : solution or None
        The plan kept at the last step.
    velocity : numpy.ndarray, shape (2,)
        The last command ``(v, omega)``.
    record : PlanRecord
        Where the solve time and a failure are counted.
    limits : RobotLimits
        Speed and acceleration limits.
    period, dt : float
        The control period and the plan's stage length, seconds.

    Returns
    -------
    tuple
        The plan kept and the command ``(v, omega)``.
    """
    warm = None if plan is None else plan.shifted(period, dt)
    fresh = solve(warm)
    record.solve_times.append(fresh.solve_time)
    kept = fresh
    if not fresh.success:
        record.failures += 1
        kept = warm
    if kept is None:  # no plan yet: brake
        accel = -np.sign(velocity) * [limits.a_max, limits.alpha_max]
    else:
        accel = kept.inputs[0]
    v = float(np.clip(velocity[0] + accel[0] * period, 0.0, limits.v_max))
    w = float(np.clip(velocity[1] + accel[1] * period, -limits.omega_max, limits.omega_max))
    return kept, (v, w)


def contact_bounds(push: PushConfiguration, offset: ArrayLike, *, speed: float | None = None,
                   floor_friction: float | None = None) -> CurvatureBounds:
    """The bounds of ``push`` with the object's centre at ``offset`` ``(d_ro, y_o)`` in R.

    The contact segment is where the bumper meets the face there (the whole face without
    a bumper); the bounds are :func:`~motioncone.planning.limits.planning_bounds`' (the
    steady turn's at ``speed`` on ``floor_friction`` when both are given).

    Raises
    ------
    ValueError
        When the face does not meet the bumper there or nothing sticks.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> round(float(contact_bounds(PAPER_PUSH, (0.66, 0.11)).k_max), 4)
    0.311
    """
    extra = ({} if speed is None or floor_friction is None else
             dict(speed=speed, floor_friction=floor_friction))
    return sticking_bounds(seated(push, offset), **extra)


def seated(push: PushConfiguration, offset: ArrayLike) -> PushConfiguration:
    """``push`` with the object's centre at ``offset`` ``(d_ro, y_o)`` in R (a kernel).

    The contact segment is where the bumper meets the face there (a push without a
    bumper whose contact is part of the face has that contact as its bumper, fixed in R;
    with the whole face it stays whole); raises ValueError when the face does not meet
    the bumper.
    """
    d, y = (float(c) for c in np.asarray(offset, dtype=float))
    if push.width is None:  # no footprint: the contact as given
        return PushConfiguration(push.mu, **dict(push.geometry, d_ro=d, y_o=y))
    geometry = {k: v for k, v in push.geometry.items() if k != "contact"}
    if push.bumper is None:
        lo, hi = (float(c) for c in np.asarray(push.contact, dtype=float))
        half = 0.5 * float(push.width)
        if lo > -half or hi < half:  # a partial contact is the bumper's extent
            geometry["bumper"] = bumper_from_contact(push.contact, push.y_o)
    return PushConfiguration(push.mu, **dict(geometry, d_ro=d, y_o=y))


def batch_starts(start: ArrayLike, n: int) -> FloatArray:
    """Starts ``(n, 3)`` of a batch of ``n`` from one ``(3,)`` or ``(n, 3)``, checked."""
    s = as_float_array("start", start, meaning="(x, y, theta) of the start")
    if s.shape not in ((3,), (1, 3), (n, 3)):
        raise ValueError(f"start must have shape ({n}, 3) or (3,) for a batch of {n}, got "
                         f"shape {s.shape}")
    return np.broadcast_to(s.reshape(-1, 3), (n, 3)).copy()


def _references(reference: Any, batch: int | None) -> list[ReferencePath | None]:
    """One :class:`ReferencePath` (or None) per configuration."""
    if reference is None:
        return [None] * (batch or 0)
    single = isinstance(reference, ReferencePath) or hasattr(reference, "object_poses")
    if not single and not isinstance(reference, list | tuple):
        single = True  # an array: one polyline
    elif not single:
        try:
            arr = np.asarray(reference, dtype=float)
            single = arr.ndim == 2 and arr.shape[1] == 2
        except (TypeError, ValueError):  # ragged: one entry per configuration
            single = False
    if single:
        return [ReferencePath.from_path(reference)] * (batch or 1)
    refs = [None if r is None else ReferencePath.from_path(r) for r in reference]
    if batch is not None and len(refs) != batch:
        raise ValueError(f"reference must hold one path per configuration ({batch}), got "
                         f"{len(refs)}")
    return refs


def _goals(goals: ArrayLike | None, refs: list[ReferencePath | None]) -> FloatArray:
    """The goals ``(B, 2)``: as given, or the ends of the references."""
    if goals is None:
        if not refs or any(r is None for r in refs):
            raise ValueError("goals must be given (shape (B, 2) or (2,)) unless every "
                             "configuration has a reference, got goals=None")
        return np.array([r.end for r in refs if r is not None])
    g = as_float_array("goals", goals, meaning="object goals, metres")
    if g.shape[-1:] != (2,) or g.ndim > 2:
        raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
    return g.reshape(-1, 2)


def push_metrics(traj: PushTrajectory, goals: ArrayLike, *, start: ArrayLike = (0, 0, 0),
                 bounds: CurvatureBounds | None = None, tolerance: float = 0.1,
                 records: list[Any] | None = None, obstacles: Any = (),
                 radii: ArrayLike | None = None) -> list[dict[str, Any]]:
    """What a closed-loop run measured, per configuration of a 1-d batch.

    Parameters
    ----------
    traj : PushTrajectory
        A run of :func:`~motioncone.sim.simulate_push`, batch shape ``(B,)``.
    goals : array_like, shape (B, 2) or (2,)
        The object's goals in the task frame.
    start : array_like, shape (B, 3) or (3,), optional
        Where the simulator's robot started, in the task frame.
    bounds : CurvatureBounds, optional
        The true bounds: the sticking violation and ``|k| / bound`` of the commands
        the robot actually drove while the box touched the bumper are measured
        against them.
    tolerance : float, optional
        Delivery distance, metres (default 0.1).
    records : list, optional
        The controller's records (:class:`PlanRecord` or anything with ``reached``,
        ``failures`` and ``solve_times``).
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        Obstacles in the task frame: the robot's disc and the box's disc are measured
        against them (:func:`obstacle_clearance`).
    radii : array_like, shape (2,), optional
        The radii of the robot's disc (about its wheel axis) and the box's disc (about
        its centre), metres, >= 0 (e.g. a :class:`StablePushingMPC`'s
        ``problem.radii``); needed with ``obstacles``.

    Returns
    -------
    list of dict
        Keys ``success``, ``final_distance``, ``time``, ``distance``, ``max_slide``,
        ``first_slip``, ``max_violation``, ``max_k_ratio``, ``failures``,
        ``solve_time_median``; ``blocked_steps`` (the steps the robot's body undid
        because they would have carried the box into it: the robot and the box stood
        still over them, their mode is the contact's at rest, ``stick`` while
        touching, so a run blocked throughout reads ``max_slide`` 0 but not
        ``blocked_steps`` 0) and ``first_blocked`` (s, NaN if never); with
        ``obstacles``: ``min_robot_clearance`` and ``min_box_clearance`` (the smallest
        signed distance of each disc from an obstacle over the run, metres, negative
        where the disc overlapped one; ``None`` without obstacles) and
        ``clearance_violations`` (the states where either disc overlapped an obstacle
        by more than :data:`CLEARANCE_TOL`).

    Raises
    ------
    ValueError
        For a trajectory that is not a 1-d batch, goals or starts of the wrong shape, a
        bad tolerance, or obstacles without radii.

    Examples
    --------
    >>> from motioncone import simulate_push
    >>> from motioncone.cases import PAPER_PUSH
    >>> tr = simulate_push(PAPER_PUSH, v=[0.2], duration=2.0)
    >>> row = push_metrics(tr, [1.0, 0.0])[0]
    >>> row["success"], round(row["final_distance"], 6), row["blocked_steps"]
    (True, 0.06, 0)
    """
    g, st, tol, obs, rad = _metrics_inputs(traj, goals, start, tolerance, obstacles, radii,
                                           bounds)
    if records is not None and (
            isinstance(records, (str, bytes)) or not hasattr(records, "__len__")
            or len(records) != len(g) or not all(
                all(hasattr(r, a) for a in ("reached", "failures", "solve_times"))
                for r in records)):
        raise ValueError(f"records must be one controller record per configuration "
                         f"({len(g)}: PlanRecord, or with reached, failures and "
                         f"solve_times), got {records!r}")
    rob = to_task_frame(st, traj.robot_W)
    obj = to_task_frame(st, traj.object_W)
    dist = np.hypot(*np.moveaxis(obj[..., :2] - g[:, None, :], -1, 0))
    dt = np.diff(traj.t)
    v, w = driven_commands(traj.robot_W, dt)
    slide = bumper_slide(traj)
    blocked = np.asarray(traj.blocked, bool)
    out = []
    for i in range(len(g)):
        hit = np.flatnonzero(dist[i] < tol)
        slip = np.flatnonzero(traj.mode[i] != MODES.index("stick"))
        stuck = np.flatnonzero(blocked[i])
        rec = records[i] if records is not None else None
        row = dict(
            success=bool(hit.size), final_distance=float(dist[i, -1]),
            time=float(traj.t[hit[0]]) if hit.size else float("nan"),
            distance=float(np.hypot(*np.diff(rob[i, :, :2], axis=0).T).sum()),
            max_slide=float(slide[i].max()),
            first_slip=float(traj.t[slip[0]]) if slip.size else float("nan"),
            failures=int(rec.failures) if rec is not None else 0,
            solve_time_median=float(np.median(rec.solve_times))
            if rec is not None and rec.solve_times else float("nan"),
            blocked_steps=int(stuck.size),
            first_blocked=float(traj.t[stuck[0]]) if stuck.size else float("nan"))
        touching = traj.mode[i] != MODES.index("separated")
        row.update(_sticking_violation(v[i][touching], w[i][touching], bounds))
        if obs:
            c_rob = obstacle_clearance(rob[i, :, :2], rad[0], obs)
            c_box = obstacle_clearance(obj[i, :, :2], rad[1], obs)
            row.update(min_robot_clearance=float(c_rob.min()),
                       min_box_clearance=float(c_box.min()),
                       clearance_violations=int(np.sum(np.minimum(c_rob, c_box)
                                                       < -CLEARANCE_TOL)))
        out.append(row)
    return out


def _metrics_inputs(traj: Any, goals: ArrayLike, start: ArrayLike, tolerance: float,
                    obstacles: Any, radii: ArrayLike | None, bounds: Any
                    ) -> tuple[FloatArray, FloatArray, float, tuple[Any, ...], FloatArray]:
    """:func:`push_metrics`' arguments, checked: goals (B, 2), starts (B, 3), ..."""
    from .world import as_obstacles

    if bounds is not None and (not isinstance(bounds, CurvatureBounds) or bounds.shape != ()):
        raise ValueError(f"bounds must be scalar CurvatureBounds or None, got {bounds!r}")
    if not isinstance(traj, PushTrajectory) or len(traj.shape) != 1:
        raise ValueError(f"traj must be a PushTrajectory of batch shape (B,), got "
                         f"{getattr(traj, 'shape', type(traj).__name__)!r}")
    n = traj.shape[0]
    g = as_float_array("goals", goals, meaning="object goals in the task frame, metres")
    if g.shape not in ((2,), (n, 2)):
        raise ValueError(f"goals must have shape ({n}, 2) or (2,) for a batch of {n}, got "
                         f"shape {g.shape}")
    st = as_float_array("start", start, meaning="the robot's start (x, y, theta)")
    if st.shape not in ((3,), (n, 3)):
        raise ValueError(f"start must have shape ({n}, 3) or (3,) for a batch of {n}, got "
                         f"shape {st.shape}")
    tol = as_float_array("tolerance", tolerance, lower=0.0, meaning="metres")
    if tol.ndim:
        raise ValueError(f"tolerance must be one number of metres, got shape {tol.shape}")
    obs = as_obstacles(obstacles)
    rad = np.zeros(2)
    if obs and radii is None:
        raise ValueError("radii must be given with obstacles: (robot disc, box disc), metres")
    if radii is not None:
        rad = as_float_array("radii", radii, lower=0.0, meaning="(robot disc, box disc), m")
        if rad.shape != (2,):
            raise ValueError(f"radii must have shape (2,): (robot disc, box disc), got "
                             f"shape {rad.shape}")
    return (np.broadcast_to(g, (n, 2)), np.broadcast_to(st, (n, 3)), float(tol), obs, rad)


#: Overlap of a disc and an obstacle, metres, below which :func:`push_metrics` counts no
#: clearance violation (rounding of a disc that only touches).
CLEARANCE_TOL = 1e-9


def obstacle_clearance(points: ArrayLike, radius: float, obstacles: Any) -> FloatArray:
    """The signed clearance of discs from obstacles: distance to the nearest, less ``radius``.

    Parameters
    ----------
    points : array_like, shape (..., 2)
        The discs' centres, metres.
    radius : float
        Their radius, metres, >= 0.
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle (or rows)
        The obstacles (:func:`~motioncone.planning.world.as_obstacles`).

    Returns
    -------
    numpy.ndarray, shape (...)
        Metres: the Euclidean distance from each centre to the nearest obstacle minus
        ``radius`` (to within 1e-9 m), negative where the disc overlaps an obstacle; a
        centre inside an obstacle reads ``-radius`` (at most: the overlap is deeper).
        ``inf`` without obstacles.

    Examples
    --------
    >>> from motioncone.planning.world import EllipticalObstacle
    >>> e = EllipticalObstacle(0.0, 0.0, 0.3, 0.2)
    >>> obstacle_clearance([[1.0, 0.0], [0.0, 0.25]], 0.1, [e]).round(9).tolist()
    [0.6, -0.05]

    The disc's centre outside the ellipse grown to semi-axes ``(a + r, b + r)`` is
    weaker than clearance off the axes: a centre on the grown ellipse overlaps. The
    NMPC's constraint (:meth:`~motioncone.planning.world.EllipticalObstacle.disc_level`)
    is not.

    >>> c = np.array([np.cos(1.0) * 0.89, np.sin(1.0) * 0.79])
    >>> bool(e.level(*c, 0.59) >= 1.0), bool(obstacle_clearance(c, 0.59, [e]) < 0)
    (True, True)
    >>> bool(e.disc_level(*c, 0.59) >= 1.0)
    False
    """
    from .collision import point_ellipse_distances
    from .world import EllipticalObstacle, as_obstacles

    q = as_float_array("points", points, meaning="disc centres (x, y), metres")
    if q.shape[-1:] != (2,):
        raise ValueError(f"points must have shape (..., 2), got shape {q.shape}")
    r = as_float_array("radius", radius, lower=0.0, meaning="metres")
    if r.ndim:
        raise ValueError(f"radius must be one number of metres, got shape {r.shape}")
    x, y = q[..., 0].ravel(), q[..., 1].ravel()
    best = np.full(x.shape, np.inf)
    for o in as_obstacles(obstacles):
        if isinstance(o, EllipticalObstacle):
            c, sn = np.cos(o.theta), np.sin(o.theta)
            ex, ey = c * (x - o.x) + sn * (y - o.y), -sn * (x - o.x) + c * (y - o.y)
            inside = (ex / o.a) ** 2 + (ey / o.b) ** 2 < 1.0
            d = np.zeros(x.shape)
            if (~inside).any():
                d[~inside] = point_ellipse_distances(ex[~inside][None], ey[~inside][None],
                                                     np.array([o.a]), np.array([o.b]))[0]
        else:
            inside = np.asarray(o.contains(x, y), bool)
            v = o.vertices
            e = np.roll(v, -1, axis=0) - v
            dx, dy = x[:, None] - v[:, 0], y[:, None] - v[:, 1]
            t = np.clip((dx * e[:, 0] + dy * e[:, 1]) / (e * e).sum(axis=1), 0.0, 1.0)
            d = np.where(inside, 0.0,
                         np.hypot(dx - t * e[:, 0], dy - t * e[:, 1]).min(axis=-1))
        best = np.minimum(best, d)
    return (best - float(r)).reshape(q.shape[:-1])


def bumper_slide(traj: PushTrajectory) -> FloatArray:
    """The box's displacement on the bumper ``(B, T)`` from its first touching state.

    Before the face first touches the bumper (a gap closing) nothing slides: 0.
    """
    rel = traj.object_R[..., :2]
    touching = np.asarray(traj.contact) > 0
    first = np.where(touching.any(axis=-1), np.argmax(touching, axis=-1), 0)
    seat = np.take_along_axis(rel, first[..., None, None], axis=-2)
    slide = np.hypot(*np.moveaxis(rel - seat, -1, 0))
    return np.where(np.arange(rel.shape[-2]) >= first[..., None], slide, 0.0)


def driven_trajectory(t: FloatArray, robot_W: FloatArray, box_W: FloatArray, face: int,
                      final: SimState, contact: int = 0) -> PushTrajectory:
    """The robot driving alone by ``robot_W`` ``(n, 3)`` at times ``t``, the box at rest.

    A :class:`~motioncone.sim.PushTrajectory` of batch shape ``(1,)``: the box frame at
    ``box_W``, ``face`` (the one the robot goes to) pushed, ``contact`` touching points
    at every state (0: none), separated steps whose commands are read back from the
    poses (exact arcs), and ``final`` the state at ``t[-1]`` (kernel).
    """
    n = len(t)
    robot = np.asarray(robot_W, float)[None]
    box = np.broadcast_to(np.asarray(box_W, float), (1, n, 3)).copy()
    frame_o = compose(box, np.array([0.0, 0.0, face * QUARTER_TURN]))
    v, w = (driven_commands(robot, np.diff(t)) if n > 1
            else (np.zeros((1, 0)), np.zeros((1, 0))))
    return PushTrajectory(
        np.asarray(t, float), relative_pose(robot, frame_o), robot, box,
        np.full((1, n - 1), MODES.index("separated"), np.int8), np.zeros((1, n - 1)),
        np.full((1, n), contact, np.intp), np.stack([v, w], -1), np.zeros((1, n - 1), bool),
        final, False, np.full((1, n), face, np.intp))


def driven_commands(robot_W: FloatArray, dt: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The commands the robot drove, read back from its poses (exact arcs)."""
    d = np.diff(robot_W, axis=-2)
    dth = d[..., 2]
    heading = robot_W[..., :-1, 2] + 0.5 * dth
    chord = np.cos(heading) * d[..., 0] + np.sin(heading) * d[..., 1]
    half = 0.5 * dth
    with np.errstate(divide="ignore", invalid="ignore"):
        arc = np.where(np.abs(half) > 1e-12, chord * half / np.sin(half), chord)
    return arc / dt, dth / dt


def _sticking_violation(v: FloatArray, w: FloatArray,
                        bounds: CurvatureBounds | None) -> dict[str, float]:
    """Largest ``max(0, w - k_max v, k_min v - w)`` and ``|k| / bound`` of moving steps."""
    if bounds is None:
        return dict(max_violation=float("nan"), max_k_ratio=float("nan"))
    lo, hi = float(bounds.k_min), float(bounds.k_max)
    with np.errstate(invalid="ignore", over="ignore"):
        viol = np.maximum.reduce([np.zeros_like(v), w - hi * v, lo * v - w, -v])
        moving = v > 1e-6
        k = np.where(moving, w / np.where(moving, v, 1.0), 0.0)
        ratio = np.where(k > 0, k / hi if hi > 0 else np.inf,
                         np.where(k < 0, k / lo if lo < 0 else np.inf, 0.0))
    return dict(max_violation=max(0.0, float(np.nan_to_num(viol).max(initial=0.0))),
                max_k_ratio=float(ratio.max(initial=0.0)))
