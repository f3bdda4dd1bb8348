"""One closed-loop push of the paper's box to a goal: what ``motioncone push`` runs.

The paper's setup (theta_mu = 12 deg, the box 0.32 x 0.48 m with its centre 0.66 m ahead
of the wheel axis, a 0.67 m bumper), in closed loop at 20 Hz with
:func:`motioncone.sim.simulate_push`, by one of two planners:

* ``"global"`` (the default): :func:`~motioncone.planning.reposition.plan_repositioning_push`
  plans pushes from several faces and repositionings round the box inside the workspace
  (default :data:`PAPER_WORKSPACE`), and :func:`~motioncone.planning.execute.execute_plan`
  runs it, every push phase under the paper's NMPC tracking the phase's box path
  (:class:`~motioncone.planning.closed_loop.MPCController` with a reference) with the
  robot's body (:data:`~motioncone.planning.execute.HUSKY_BODY`) in the simulator;
* ``"local"``: the paper's local NMPC
  (:class:`~motioncone.planning.mpc.StablePushingMPC`) alone, pulled by the goal.

The report holds what the simulator measured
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

__all__ = ["PAPER_PUSH", "PAPER_WORKSPACE", "NMPCPhaseTracking", "PushRun", "push_to_goal",
           "run_push"]

#: The paper's push: friction angle 12 deg, d_ro = 0.66 m, the 0.32 x 0.48 m box, a
#: bumper as wide as the Husky's (0.67 m).
PAPER_PUSH = PushConfiguration(float(np.tan(np.radians(12.0))), 0.66, depth=0.32,
                               width=0.48, bumper=(-0.335, 0.335))

#: The paper's workspace (its motion-capture area), ``(x_min, x_max, y_min, y_max)`` in W,
#: metres: the 4 m square about the start (-2, 1) and the goals (x in [-2, 2], y in
#: [-1, 1]) with a 1 m margin, both discs (robot and box) inside it.
PAPER_WORKSPACE = (-3.0, 3.0, -3.0, 3.0)

#: Control period of the closed loop, seconds (the paper's 20 Hz).
CONTROL_PERIOD = 0.05
#: Delivery of a global plan's push phase: the box within this distance (metres) of the
#: phase's end (and its progress at the end of the path), tighter than the goal's 0.1 m so
#: the next phase starts where it was planned.
PHASE_TOLERANCE = 0.03
PLANNERS = ("global", "local")
#: The discs bounding the robot and the box in the global plan (the planner's defaults).
ROBOT_RADIUS, OBJECT_RADIUS = 0.59, 0.29
#: The box within this distance (metres) of its goal is delivered (the report's success).
TOLERANCE = 0.1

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
        ``"global"`` or ``"local"`` (module docs).
    segment : numpy.ndarray of int, shape (T,)
        Which step of the plan each instant belongs to (all 0 for a local run).
    segments : tuple of (str, int)
        Per step: ``"push"`` or ``"reposition"``, and the face pushed (or gone to).
    workspace : tuple of float or None
        ``(x_min, x_max, y_min, y_max)`` of a global run.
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
    segment: np.ndarray | None = None
    segments: tuple[tuple[str, int], ...] = (("push", 0),)
    workspace: tuple[float, ...] | None = None


class _Watch:
    """The controller, reporting progress and stopping the run once the box is there."""

    def __init__(self, inner: Any, duration: float,
                 progress: Callable[[float], None] | None,
                 share: tuple[float, float] = (0, 1)) -> None:
        self.inner, self.duration, self.progress = inner, duration, progress
        self.share = share

    def __call__(self, state: SimState) -> tuple[FloatArray, FloatArray, np.ndarray]:
        t = float(state.t)
        v, w = self.inner(t, state.robot_W.reshape(-1, 3), state.object_W.reshape(-1, 3))
        done = np.array([r.reached is not None for r in self.inner.records])
        if self.progress is not None:
            part = 1.0 if done.all() else min(t / self.duration, 1.0)
            self.progress(self.share[0] + part * (self.share[1] - self.share[0]))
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
            raise ValueError(f"obstacles must hold (x, y, a, b, theta) rows or "
                             f"EllipticalObstacle, got {o!r}")
        obs.append(EllipticalObstacle(*map(float, row)))
    return s, g, obs, dur


def run_push(
    start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (), duration: float = 30.0,
    push: PushConfiguration = PAPER_PUSH, planner: str = "global",
    workspace: ArrayLike = PAPER_WORKSPACE, progress: Callable[[float], None] | None = None,
) -> PushRun:
    """Push the box from a robot start pose to an object goal, keeping the trajectories.

    Parameters
    ----------
    start, goal, obstacles, duration, push, planner, workspace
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
        For a bad start, goal, obstacle, duration, planner or workspace.
    ImportError
        Without the ``plan`` extra (CasADi).

    Examples
    --------
    >>> run = run_push([-2, 1, 0], [0, 0])  # doctest: +SKIP
    >>> run.report["success"], run.report["repositionings"]  # doctest: +SKIP
    (True, 1)
    """
    s, g, obs, dur = _inputs(start, goal, obstacles, duration)
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    if planner == "local":
        return _run_local(s, g, obs, dur, push, progress)
    ws = as_float_array("workspace", workspace, meaning="(x_min, x_max, y_min, y_max), metres")
    if ws.shape != (4,) or not (ws[0] < ws[1] and ws[2] < ws[3]):
        raise ValueError(f"workspace must be (x_min, x_max, y_min, y_max) with x_min < x_max "
                         f"and y_min < y_max, got {workspace!r}")
    x0, x1, y0, y1 = (float(v) for v in ws)
    return _run_global(s, g, obs, push, (x0, x1, y0, y1), progress)


def _report(*values: Any, **extra: Any) -> dict[str, Any]:
    """The report: the :data:`REPORT_KEYS` in order, then the planner's own keys."""
    return dict(zip(REPORT_KEYS, values, strict=True), **extra)


def _run_local(s: FloatArray, g: FloatArray, obs: list[Any], dur: float,
               push: PushConfiguration, progress: Callable[[float], None] | None) -> PushRun:
    """The paper's local NMPC alone, pulled by the goal."""
    from motioncone.planning.closed_loop import MPCController, push_metrics
    from motioncone.planning.mpc import StablePushingMPC

    mpc = StablePushingMPC(push, obstacles=obs)
    ctrl = MPCController(mpc, g, period=CONTROL_PERIOD)  # the simulator runs in W
    tr = simulate_push(push, duration=dur, dt=CONTROL_PERIOD,
                       start=SimState.flush(push, robot_W=s[None, :]),
                       controller=_Watch(ctrl, dur, progress))
    row = push_metrics(tr, g, bounds=compute_curvature_bounds(push), records=ctrl.records)[0]
    report = _report(row["success"], row["time"], row["distance"], row["final_distance"],
                     row["max_violation"], row["max_slide"], row["failures"],
                     row["solve_time_median"], planner="local")
    return PushRun(report, tr.t.copy(), tr.robot_W[0].copy(), tr.object_W[0].copy(),
                   tr.contact[0] > 0, g, tuple(obs), push)


class _Stopped:
    """A controller that stops the simulation at once (a phase with nothing to push)."""

    def __call__(self, state: SimState) -> tuple[float, float, bool]:
        return 0.0, 0.0, True


class NMPCPhaseTracking:
    """Per push phase of a plan, the NMPC of the face's push tracking the phase's path.

    The ``controller`` of :func:`~motioncone.planning.execute.execute_plan`: called with
    a phase and its face's push, it builds a
    :class:`~motioncone.planning.StablePushingMPC` of that push (the obstacles in its
    constraints) and an :class:`~motioncone.planning.MPCController` tracking the
    phase's box path (delivery within :data:`PHASE_TOLERANCE` of the phase's end), and
    stops the phase's simulation once the box is delivered.

    Parameters
    ----------
    plan : PushPlan
        The plan being run (to place a phase in the progress).
    obstacles : sequence of EllipticalObstacle, optional
        Known obstacles.
    progress : callable, optional
        Called with the fraction of the plan done, as in :func:`run_push`.

    Examples
    --------
    >>> from motioncone.planning.reposition import plan_repositioning_push
    >>> from motioncone.planning.execute import execute_plan
    >>> plan = plan_repositioning_push((-2, 1, 0), (0, 1), PAPER_PUSH,
    ...                                workspace=PAPER_WORKSPACE)
    >>> tracking = NMPCPhaseTracking(plan)
    >>> run = execute_plan(plan, PAPER_PUSH, controller=tracking)  # doctest: +SKIP
    >>> run.success, tracking.solver_stats()[0]  # doctest: +SKIP
    (True, 0)
    """

    def __init__(self, plan: Any, obstacles: Any = (),
                 progress: Callable[[float], None] | None = None) -> None:
        self.plan, self.obstacles, self.progress = plan, list(obstacles), progress
        self.controllers: list[Any] = []

    def __call__(self, phase: Any, push: PushConfiguration) -> _Watch | _Stopped:
        """The simulator's controller of one push phase (a new NMPC of its face's push)."""
        from motioncone.planning.closed_loop import MPCController
        from motioncone.planning.mpc import StablePushingMPC

        if phase.length <= 0.0:  # nothing to push: stop at once
            return _Stopped()
        ctrl = MPCController(StablePushingMPC(push, obstacles=self.obstacles),
                             phase.box_pose[:2], reference=phase.path,
                             tolerance=PHASE_TOLERANCE, period=CONTROL_PERIOD)
        self.controllers.append(ctrl)
        i, n = next(j for j, st in enumerate(self.plan.steps) if st is phase), len(self.plan.steps)
        return _Watch(ctrl, phase.length / max(float(ctrl.mpc.limits.v_max), 1e-9),
                      self.progress, (i / n, (i + 1) / n))

    def solver_stats(self) -> tuple[int, float]:
        """Failures and the median solve time over every phase."""
        times = [t for c in self.controllers for r in c.records for t in r.solve_times]
        fails = sum(r.failures for c in self.controllers for r in c.records)
        return fails, float(np.median(times)) if times else float("nan")


def _run_global(s: FloatArray, g: FloatArray, obs: list[Any], push: PushConfiguration,
                ws: tuple[float, float, float, float],
                progress: Callable[[float], None] | None) -> PushRun:
    """Plan pushes and repositionings, run the plan with the NMPC tracking each push."""
    from motioncone.planning.execute import execute_plan
    from motioncone.planning.reposition import PushPhase, box_from_robot, plan_repositioning_push
    from motioncone.planning.search import discs_free

    box0 = box_from_robot(s, 0, (float(push.d_ro), float(push.y_o)))
    left = float(np.hypot(*(box0[:2] - g)))
    if left < TOLERANCE:  # delivered before anything moves: nothing to plan
        plan = None
        base: dict[str, Any] = {"planner": "global", "plan_status": "delivered_at_start",
                                "planning_time": 0.0}
    else:
        plan = plan_repositioning_push(s, g, push, workspace=ws, obstacles=obs)
        status = plan.status
        if not plan.found:  # say which end leaves the workspace, if one does
            for where, centre, radius in (("start", s[:2], ROBOT_RADIUS),
                                          ("start", box0[:2], OBJECT_RADIUS),
                                          ("goal", g, OBJECT_RADIUS)):
                if not discs_free(np.asarray(centre)[None], radius, (), ws):
                    status = f"{where}_outside_workspace"
                    break
        base = {"planner": "global", "plan_status": status,
                "planning_time": plan.planning_time}
    if plan is None or not plan.found:
        done = plan is None
        report = _report(done, 0.0 if done else float("nan"), 0.0, left, 0.0, 0.0, 0,
                         float("nan"), **base, repositionings=0, faces=[],
                         touched_box=False if done else None,  # None: no plan ran
                         in_workspace=None, repositionings_not_replanned=0)
        return PushRun(report, np.zeros(1), s[None, :].copy(), box0[None, :].copy(),
                       np.ones(1, bool), g, tuple(obs), push, "global", np.zeros(1, int),
                       (("push", 0),), ws)
    tracking = NMPCPhaseTracking(plan, obs, progress)
    run = execute_plan(plan, push, controller=tracking, workspace=ws, obstacles=obs,
                       control_period=CONTROL_PERIOD)
    fails, median = tracking.solver_stats()
    report = _report(
        run.success, run.time if run.success else float("nan"), run.distance,
        run.final_distance, run.max_violation, run.max_slide, fails, median, **base,
        repositionings=len(plan.repositionings),
        faces=[int(st.face) for st in plan.steps if isinstance(st, PushPhase)],
        touched_box=run.touched, in_workspace=run.in_workspace,
        repositionings_not_replanned=sum(not st.replanned for st in run.steps))
    if progress is not None:
        progress(1.0)
    return _stitched(report, run, g, obs, push, ws)


def _stitched(report: dict[str, Any], run: Any, g: FloatArray, obs: list[Any],
              push: PushConfiguration, ws: tuple[float, ...]) -> PushRun:
    """One time line of the plan's steps: simulated pushes, repositionings at their pace."""
    t, rob, box, touch, seg = [], [], [], [], []
    now = 0.0
    for i, st in enumerate(run.steps):
        if st.trajectory is not None:
            tr = st.trajectory
            tt, r, b, c = tr.t - tr.t[0], tr.robot_W[0], tr.object_W[0], tr.contact[0] > 0
        else:
            n = len(st.poses)
            tt, r = np.linspace(0.0, st.time, n), st.poses
            b, c = np.broadcast_to(st.box_W, (n, 3)), np.zeros(n, bool)
        t.append(now + tt)
        rob.append(r)
        box.append(b)
        touch.append(c)
        seg.append(np.full(len(tt), i))
        now += float(tt[-1]) if len(tt) else 0.0
    segments = tuple((str(st.kind), int(st.face)) for st in run.steps)
    return PushRun(report, np.concatenate(t), np.concatenate(rob), np.concatenate(box),
                   np.concatenate(touch), g, tuple(obs), push, "global", np.concatenate(seg),
                   segments, ws)


def push_to_goal(
    start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (), duration: float = 30.0,
    push: PushConfiguration = PAPER_PUSH, planner: str = "global",
    workspace: ArrayLike = PAPER_WORKSPACE,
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
        The local planner's simulated seconds at most (default 30); the run ends when the
        box is delivered. A global plan's push phase may take its path's length at the
        robot's top speed plus 5 s.
    push : PushConfiguration, optional
        The push (default :data:`PAPER_PUSH`); a global plan pushes the other faces with
        :func:`~motioncone.planning.reposition.face_pushes` of it.
    planner : {"global", "local"}, optional
        Pushes and repositionings tracked by the NMPC (default), or the paper's local
        NMPC alone (module docs).
    workspace : array_like, shape (4,), optional
        ``(x_min, x_max, y_min, y_max)`` the global plan keeps both discs in (default
        :data:`PAPER_WORKSPACE`).

    Returns
    -------
    dict
        ``success`` (the box within 0.1 m of the goal: for ``"local"`` at any moment of
        the run, for ``"global"`` at its end, the last phase delivered within 3 cm of the
        plan's end), ``time`` (s, NaN if not reached: ``"local"`` the first moment within
        0.1 m; ``"global"`` the whole plan's, its repositionings counted at 0.5 m/s and
        1 rad/s), ``distance``
        (robot, m), ``final_distance`` (m), ``max_constraint_violation`` (of
        ``k_min v <= omega <= k_max v`` by the driven commands while the box touched),
        ``max_slide`` (m), ``solver_failures``, ``solve_time_median`` (s), ``planner``;
        a global run adds ``plan_status`` (the planner's
        :attr:`~motioncone.planning.PushPlan.status`, ``"delivered_at_start"``, or
        ``"start_outside_workspace"`` / ``"goal_outside_workspace"`` when no plan was
        found because the robot's or the box's disc does not fit there),
        ``planning_time`` (s), ``repositionings``, ``faces`` (pushed, in order),
        ``touched_box`` (the robot's footprint while repositioning) and
        ``in_workspace`` (both ``None`` when no plan was found),
        ``repositionings_not_replanned`` (driven as planned because no way round the box
        where it really lay was found: :attr:`StepResult.replanned
        <motioncone.planning.StepResult.replanned>`).

    Raises
    ------
    ValueError
        For a bad start, goal, obstacle, duration, planner or workspace.
    ImportError
        Without the ``plan`` extra (CasADi).
    """
    return run_push(start, goal, obstacles=obstacles, duration=duration, push=push,
                    planner=planner, workspace=workspace).report
