"""Closed loops against :func:`motioncone.sim.simulate_push`, and what a run measured.

:class:`MPCController` turns a :class:`~motioncone.planning.StablePushingMPC` into the
simulator's ``controller(t, robot_W, object_W) -> (v, omega)``, one plan per
configuration of the batch, warm-started from the previous plan shifted by the control
period. The command held over a period is the plan's velocity after its first
acceleration for that period, projected into the bounds
(:meth:`~motioncone.CurvatureBounds.project`) so that rounding never commands the
simulator outside them. A failed solve is not applied: the shifted previous plan is
used instead, and counted.

The simulator's robot starts at the origin of its world facing +x; ``start`` places that
origin in the task's frame (the paper's start is ``(-2, 1, 0)``), so goals, obstacles and
results are in the task's frame. :func:`push_metrics` reads a trajectory back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from ..bounds import CurvatureBounds
from ..sim import PushTrajectory
from ..sim.modes import MODES
from .mpc import MPCSolution, StablePushingMPC

__all__ = ["MPCController", "PlanRecord", "push_metrics", "to_task_frame"]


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

    Examples
    --------
    >>> to_task_frame([-2.0, 1.0, 0.0], [0.66, 0.0, 0.0]).tolist()
    [-1.34, 1.0, 0.0]
    """
    s = np.asarray(start, dtype=float)
    p = np.asarray(pose, dtype=float)
    c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
    if p.ndim > s.ndim:  # a time axis: broadcast the start over it
        c, sn, s = c[..., None], sn[..., None], s[..., None, :]
    x = s[..., 0] + c * p[..., 0] - sn * p[..., 1]
    y = s[..., 1] + sn * p[..., 0] + c * p[..., 1]
    return np.stack([x, y, s[..., 2] + p[..., 2]], axis=-1)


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
    """

    solve_times: list[float] = field(default_factory=list)
    failures: int = 0
    commands: list[tuple[float, float, float]] = field(default_factory=list)
    reached: float | None = None


class MPCController:
    """The simulator's controller from a stable-pushing MPC, one plan per configuration.

    Parameters
    ----------
    mpc : StablePushingMPC
        The planner (its bounds are the ones commands are projected into).
    goals : array_like, shape (B, 2) or (2,)
        The object's goal per configuration, in the task frame.
    start : array_like, shape (B, 3) or (3,), optional
        Where the simulator's robot starts, in the task frame (default the origin).
    period : float, optional
        Control period, seconds: the simulator's ``dt`` (default 0.05, 20 Hz).
    tolerance : float, optional
        The object within this distance of its goal is delivered: the robot stops
        (default 0.1 m).
    project : bool, optional
        Project commands into the bounds (default: when the MPC holds them).

    Examples
    --------
    >>> from motioncone import PushConfiguration, simulate_push
    >>> push = PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48)
    >>> ctrl = MPCController(StablePushingMPC(push), [1.0, 0.0])  # doctest: +SKIP
    >>> tr = simulate_push(push, v=[0.0], duration=0.5, dt=0.05,
    ...                    controller=ctrl)  # doctest: +SKIP
    >>> len(ctrl.records[0].solve_times)  # doctest: +SKIP
    10
    """

    def __init__(self, mpc: StablePushingMPC, goals: ArrayLike, *, start: ArrayLike = (0, 0, 0),
                 period: float = 0.05, tolerance: float = 0.1,
                 project: bool | None = None) -> None:
        if not isinstance(mpc, StablePushingMPC):
            raise ValueError(f"mpc must be a StablePushingMPC, got {type(mpc).__name__}")
        g = as_float_array("goals", goals, meaning="object goals, metres")
        if g.shape[-1:] != (2,):
            raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
        self.goals = g.reshape(-1, 2)
        s = as_float_array("start", start, meaning="(x, y, theta) of the start")
        if s.shape[-1:] != (3,):
            raise ValueError(f"start must have shape (B, 3) or (3,), got shape {s.shape}")
        self.start = np.broadcast_to(s.reshape(-1, 3), (len(self.goals), 3)).copy()
        self.period = float(as_float_array("period", period, lower=0.0, strict=True))
        self.tolerance = float(as_float_array("tolerance", tolerance, lower=0.0))
        self.mpc = mpc
        self.project = mpc.sticking if project is None else bool(project)
        n = len(self.goals)
        self.records = [PlanRecord() for _ in range(n)]
        self._plans: list[MPCSolution | None] = [None] * n
        self._velocity = np.zeros((n, 2))

    def __call__(self, t: float, robot_W: FloatArray,
                 object_W: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Commands ``(v, omega)``, shape (B,), for the batch's current poses."""
        if len(robot_W) != len(self.goals):
            raise ValueError(f"the batch has {len(robot_W)} configurations but "
                             f"{len(self.goals)} goals were given")
        robot = to_task_frame(self.start, robot_W)
        obj = to_task_frame(self.start, object_W)
        for i in range(len(self.goals)):
            rec = self.records[i]
            if rec.reached is None and np.hypot(*(obj[i, :2] - self.goals[i])) < self.tolerance:
                rec.reached = t
            if rec.reached is not None:
                self._velocity[i] = 0.0
            else:
                self._velocity[i] = self._command(i, robot[i])
            rec.commands.append((t, *self._velocity[i]))
        return self._velocity[:, 0].copy(), self._velocity[:, 1].copy()

    def _command(self, i: int, pose: FloatArray) -> FloatArray:
        """One configuration's command: solve, fall back on failure, ramp, project."""
        prev = self._plans[i]
        warm = None if prev is None else prev.shifted(self.period, self.mpc.problem.dt)
        fresh = self.mpc.solve(np.r_[pose, self._velocity[i]], self.goals[i], warm)
        rec = self.records[i]
        rec.solve_times.append(fresh.solve_time)
        sol: MPCSolution | None = fresh
        if not fresh.success:
            rec.failures += 1
            sol = warm
        self._plans[i] = sol
        if sol is None:  # no plan yet: brake
            accel = -np.sign(self._velocity[i]) * [self.mpc.limits.a_max,
                                                   self.mpc.limits.alpha_max]
        else:
            accel = sol.inputs[0]
        lim = self.mpc.limits
        v = float(np.clip(self._velocity[i, 0] + accel[0] * self.period, 0.0, lim.v_max))
        w = float(np.clip(self._velocity[i, 1] + accel[1] * self.period, -lim.omega_max,
                          lim.omega_max))
        if self.project:
            v_p, w_p = self.mpc.bounds.project(v, w)
            v, w = float(v_p), float(w_p)
        return np.array([v, w])


def push_metrics(traj: PushTrajectory, goals: ArrayLike, *, start: ArrayLike = (0, 0, 0),
                 bounds: CurvatureBounds | None = None, tolerance: float = 0.1,
                 records: list[Any] | None = None) -> list[dict[str, Any]]:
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

    Returns
    -------
    list of dict
        Keys ``success``, ``final_distance``, ``time``, ``distance``, ``max_slide``,
        ``first_slip``, ``max_violation``, ``max_k_ratio``, ``failures``,
        ``solve_time_median``.
    """
    g = np.asarray(goals, dtype=float).reshape(-1, 2)
    rob = to_task_frame(np.broadcast_to(np.asarray(start, float), (len(g), 3)), traj.robot_W)
    obj = to_task_frame(np.broadcast_to(np.asarray(start, float), (len(g), 3)), traj.object_W)
    dist = np.hypot(*np.moveaxis(obj[..., :2] - g[:, None, :], -1, 0))
    dt = np.diff(traj.t)
    v, w = _driven(traj.robot_W, dt)
    slide = np.hypot(*np.moveaxis(traj.object_R[..., :2] - traj.object_R[..., :1, :2], -1, 0))
    out = []
    for i in range(len(g)):
        hit = np.flatnonzero(dist[i] < tolerance)
        slip = np.flatnonzero(traj.mode[i] != MODES.index("stick"))
        rec = records[i] if records is not None else None
        row = dict(
            success=bool(hit.size), final_distance=float(dist[i, -1]),
            time=float(traj.t[hit[0]]) if hit.size else float("nan"),
            distance=float(np.hypot(*np.diff(rob[i, :, :2], axis=0).T).sum()),
            max_slide=float(slide[i].max()),
            first_slip=float(traj.t[slip[0]]) if slip.size else float("nan"),
            failures=int(rec.failures) if rec is not None else 0,
            solve_time_median=float(np.median(rec.solve_times))
            if rec is not None and rec.solve_times else float("nan"))
        touching = traj.mode[i] != MODES.index("separated")
        row.update(_sticking_violation(v[i][touching], w[i][touching], bounds))
        out.append(row)
    return out


def _driven(robot_W: FloatArray, dt: FloatArray) -> tuple[FloatArray, FloatArray]:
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
