"""One closed-loop push of the paper's box to a goal: what ``motioncone push`` runs.

The paper's setup (theta_mu = 12 deg, the box 0.32 x 0.48 m with its centre 0.66 m ahead
of the wheel axis, a 0.67 m bumper), its local NMPC
(:class:`~motioncone.planning.mpc.StablePushingMPC`) at 20 Hz in closed loop with
:func:`motioncone.sim.simulate_push`, and the metrics the simulator measured
(:func:`~motioncone.planning.closed_loop.push_metrics`). :func:`run_push` keeps the
trajectories (for :func:`motioncone.plot.plot_push_run`); :func:`push_to_goal` returns
only the report.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from motioncone._checks import FloatArray, as_float_array
from motioncone.bounds import compute_curvature_bounds
from motioncone.push import PushConfiguration
from motioncone.sim import SimState, simulate_push

__all__ = ["PAPER_PUSH", "PushRun", "push_to_goal", "run_push"]

#: The paper's push: friction angle 12 deg, d_ro = 0.66 m, the 0.32 x 0.48 m box, a
#: bumper as wide as the Husky's (0.67 m).
PAPER_PUSH = PushConfiguration(float(np.tan(np.radians(12.0))), 0.66, depth=0.32,
                               width=0.48, bumper=(-0.335, 0.335))

#: Control period of the closed loop, seconds (the paper's 20 Hz).
CONTROL_PERIOD = 0.05

#: The report's keys, in the order ``motioncone push`` prints them.
REPORT_KEYS = ("success", "time", "distance", "final_distance", "max_constraint_violation",
               "max_slide", "solver_failures", "solve_time_median")


@dataclass(frozen=True, eq=False)
class PushRun:
    """One closed-loop push as the simulator ran it: the report and the trajectories.

    Parameters
    ----------
    report : dict
        What :func:`push_to_goal` returns (keys :data:`REPORT_KEYS`).
    t : numpy.ndarray, shape (T,)
        Time, seconds.
    robot_W, object_W : numpy.ndarray, shape (T, 3)
        Poses in W of the robot (wheel axis) and of the box frame B.
    touching : numpy.ndarray of bool, shape (T,)
        Whether the box touched the bumper at each instant.
    goal : numpy.ndarray, shape (2,)
        The box's goal in W.
    obstacles : tuple of EllipticalObstacle
        The obstacles.
    push : PushConfiguration
        The push (its ``depth`` and ``width`` draw the box).
    planner : str
        ``"local"``: the paper's NMPC alone.
    """

    report: dict[str, Any]
    t: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    touching: np.ndarray
    goal: FloatArray
    obstacles: tuple[Any, ...]
    push: PushConfiguration
    planner: str = "local"


class _Watch:
    """The controller, reporting progress and stopping the run once the box is there."""

    def __init__(self, inner: Any, duration: float,
                 progress: Callable[[float], None] | None) -> None:
        self.inner, self.duration, self.progress = inner, duration, progress

    def __call__(self, state: SimState) -> tuple[FloatArray, FloatArray, np.ndarray]:
        t = float(state.t)
        v, w = self.inner(t, state.robot_W.reshape(-1, 3), state.object_W.reshape(-1, 3))
        done = np.array([r.reached is not None for r in self.inner.records])
        if self.progress is not None:
            self.progress(1.0 if done.all() else min(t / self.duration, 1.0))
        return v, w, done


def _inputs(start: ArrayLike, goal: ArrayLike, obstacles: Any,
            duration: float) -> tuple[FloatArray, FloatArray, list[Any], float]:
    """Validated start, goal, obstacles and duration."""
    from motioncone.planning.mpc import EllipticalObstacle

    s = as_float_array("start", start, meaning="robot start pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="the box's goal (x, y), metres")
    if s.shape != (3,) or g.shape != (2,):
        raise ValueError(f"start must have shape (3,) and goal shape (2,), got {s.shape} "
                         f"and {g.shape}")
    dur = float(as_float_array("duration", duration, lower=0.0, strict=True,
                               meaning="seconds"))
    obs = []
    for o in obstacles:
        if isinstance(o, EllipticalObstacle):
            obs.append(o)
            continue
        row = np.asarray(o, dtype=float).ravel()
        if row.shape != (5,):
            raise ValueError(f"an obstacle must be (x, y, a, b, theta), got {o!r}")
        obs.append(EllipticalObstacle(*map(float, row)))
    return s, g, obs, dur


def run_push(
    start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (), duration: float = 30.0,
    push: PushConfiguration = PAPER_PUSH, progress: Callable[[float], None] | None = None,
) -> PushRun:
    """Push the box from a robot start pose to an object goal, keeping the trajectories.

    Parameters
    ----------
    start, goal, obstacles, duration, push
        As in :func:`push_to_goal`.
    progress : callable, optional
        Called at every control instant with the fraction of the run done, in
        ``[0, 1]`` (1 when the box is delivered).

    Returns
    -------
    PushRun
        The report and the trajectories in W.

    Raises
    ------
    ValueError
        For a bad start, goal, obstacle or duration.
    ImportError
        Without the ``plan`` extra (CasADi).

    Examples
    --------
    >>> run = run_push([-2, 1, 0], [0, 1], duration=8)  # doctest: +SKIP
    >>> run.report["success"], run.robot_W.shape[1]  # doctest: +SKIP
    (True, 3)
    """
    from motioncone.planning.closed_loop import MPCController, push_metrics
    from motioncone.planning.mpc import StablePushingMPC

    s, g, obs, dur = _inputs(start, goal, obstacles, duration)
    mpc = StablePushingMPC(push, obstacles=obs)
    ctrl = MPCController(mpc, g, period=CONTROL_PERIOD)  # the simulator runs in W
    tr = simulate_push(push, duration=dur, dt=CONTROL_PERIOD,
                       start=SimState.flush(push, robot_W=s[None, :]),
                       controller=_Watch(ctrl, dur, progress))
    row = push_metrics(tr, g, bounds=compute_curvature_bounds(push), records=ctrl.records)[0]
    report = {
        "success": row["success"], "time": row["time"], "distance": row["distance"],
        "final_distance": row["final_distance"],
        "max_constraint_violation": row["max_violation"], "max_slide": row["max_slide"],
        "solver_failures": row["failures"], "solve_time_median": row["solve_time_median"],
    }
    return PushRun(report, tr.t.copy(), tr.robot_W[0].copy(), tr.object_W[0].copy(),
                   tr.contact[0] > 0, g, tuple(obs), push)


def push_to_goal(
    start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (), duration: float = 30.0,
    push: PushConfiguration = PAPER_PUSH,
) -> dict[str, Any]:
    """Push the box from a robot start pose to an object goal; what the simulator measured.

    Parameters
    ----------
    start : array_like, shape (3,)
        The robot's start pose ``(x, y, theta)`` in W (metres, radians).
    goal : array_like, shape (2,)
        The box's goal in W, metres.
    obstacles : sequence of (x, y, a, b, theta) or EllipticalObstacle, optional
        Elliptical obstacles (centre, semi-axes, orientation).
    duration : float, optional
        Simulated seconds at most (default 30); the run ends when the box is delivered.
    push : PushConfiguration, optional
        The push (default :data:`PAPER_PUSH`).

    Returns
    -------
    dict
        ``success`` (the box within 0.1 m of the goal), ``time`` (s, NaN if not reached),
        ``distance`` (robot, m), ``final_distance`` (m), ``max_constraint_violation``
        (of ``k_min v <= omega <= k_max v`` by the driven commands while the box touched),
        ``max_slide`` (m), ``solver_failures``, ``solve_time_median`` (s).

    Raises
    ------
    ValueError
        For a bad start, goal, obstacle or duration.
    ImportError
        Without the ``plan`` extra (CasADi).
    """
    return run_push(start, goal, obstacles=obstacles, duration=duration, push=push).report
