"""One closed-loop push of a box to a goal: what ``motioncone push`` runs.

A push (the paper's, :data:`motioncone.cases.PAPER_PUSH`, by default on the command line)
in closed loop at 20 Hz with :func:`motioncone.sim.simulate_push`, by one of two planners:

* ``"global"`` (the default): :func:`~motioncone.planning.reposition.plan_repositioning_push`
  plans pushes from several faces and repositionings round the box inside the workspace
  (default :data:`motioncone.cases.PAPER_WORKSPACE`), and
  :func:`~motioncone.planning.execute.execute_plan` runs it, every push phase under the
  paper's NMPC tracking the phase's box path
  (:class:`~motioncone.planning.closed_loop.MPCController` with a reference) with the
  robot's body (:data:`motioncone.cases.HUSKY_BODY`) in the simulator;
* ``"local"``: the paper's local NMPC
  (:class:`~motioncone.planning.mpc.StablePushingMPC`) alone, pulled by the goal.

:func:`run_push` returns a :class:`PushRun`: its :class:`~motioncone.outcome.Status`,
the report of what the simulator measured
(:func:`~motioncone.planning.closed_loop.push_metrics`) and the trajectories (for
:func:`motioncone.plot.plot_push_run`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motioncone._checks import FloatArray, as_float_array
from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_WORKSPACE
from motioncone.outcome import Status
from motioncone.push import PushConfiguration
from motioncone.sim import Command, PushTrajectory, SimState, simulate_push

from .limits import one_push
from .world import EllipticalObstacle, as_obstacles, as_workspace

__all__ = ["NMPCPhaseTracking", "PushRun", "run_push"]

#: Control period of the closed loop, seconds (the paper's 20 Hz).
CONTROL_PERIOD = 0.05
#: Delivery of a global plan's push phase: the box within this distance (metres) of the
#: phase's end (and its progress at the end of the path), tighter than the goal's 0.1 m so
#: the next phase starts where it was planned.
PHASE_TOLERANCE = 0.03
PLANNERS = ("global", "local")
#: The box within this distance (metres) of its goal is delivered (the report's success).
TOLERANCE = 0.1

#: The report's keys, in the order ``motioncone push`` prints them.
REPORT_KEYS = ("status", "success", "time", "distance", "final_distance",
               "max_constraint_violation", "max_slide", "solver_failures", "solve_time_median")


@dataclass(frozen=True, eq=False)
class PushRun:
    """One closed-loop push as the simulator ran it: the report and the trajectories.

    Parameters
    ----------
    status : Status
        ``DELIVERED`` (the box within 0.1 m of its goal), ``DELIVERED_AT_START``,
        ``NOT_DELIVERED``, or for a global run without a plan the planner's
        :attr:`~motioncone.planning.PushPlan.status`.
    report : dict
        What the simulator measured (keys :data:`REPORT_KEYS`, then the planner's own:
        :func:`run_push`); JSON-serialisable.
    trajectory : PushTrajectory
        The run in W, batch shape ``(1,)``: a local run's simulation, or a global run's
        steps on one time line (:attr:`PlanExecution.trajectory
        <motioncone.planning.PlanExecution.trajectory>`: ``phase`` is the step's
        index; repositionings at their estimated pace, the box at rest); one state when
        nothing ran.
    goal : numpy.ndarray, shape (2,)
        The box's goal in W.
    obstacles : tuple of EllipticalObstacle
        The obstacles.
    push : PushConfiguration
        The push (its ``depth`` and ``width`` draw the box).
    planner : str
        ``"global"`` or ``"local"`` (module docs).
    segments : tuple of (str, int)
        Per step: ``"push"`` or ``"reposition"``, and the face pushed (or gone to).
    workspace : tuple of float or None
        ``(x_min, x_max, y_min, y_max)`` of a global run.
    """

    status: Status
    report: dict[str, Any]
    trajectory: PushTrajectory
    goal: FloatArray
    obstacles: tuple[Any, ...]
    push: PushConfiguration
    planner: str = "local"
    segments: tuple[tuple[str, int], ...] = (("push", 0),)
    workspace: tuple[float, ...] | None = None

    @property
    def t(self) -> FloatArray:
        """Time, seconds, shape (T,)."""
        return self.trajectory.t

    @property
    def robot_W(self) -> FloatArray:
        """The robot's (wheel axis) poses in W, shape (T, 3)."""
        return self.trajectory.robot_W[0]

    @property
    def object_W(self) -> FloatArray:
        """The box frame B's poses in W, shape (T, 3)."""
        return self.trajectory.object_W[0]

    @property
    def touching(self) -> NDArray[np.bool_]:
        """Whether the box touched the bumper at each instant, shape (T,)."""
        return self.trajectory.contact[0] > 0

    @property
    def segment(self) -> NDArray[np.intp]:
        """Which step of the plan each instant belongs to (all 0 for a local run), (T,)."""
        phase = self.trajectory.phase
        return np.zeros(len(self.t), np.intp) if phase is None else phase[0]

    @property
    def success(self) -> bool:
        """Whether the box was delivered."""
        return self.status.success


class _Watch:
    """The controller, reporting progress and stopping the run once the box is there."""

    def __init__(self, inner: Any, duration: float,
                 progress: Callable[[float], None] | None,
                 share: tuple[float, float] = (0, 1)) -> None:
        self.inner, self.duration, self.progress = inner, duration, progress
        self.share = share

    def __call__(self, state: SimState) -> Command:
        v, w, done = self.inner(state)
        if self.progress is not None:
            part = 1.0 if np.all(done) else min(float(state.t) / self.duration, 1.0)
            self.progress(self.share[0] + part * (self.share[1] - self.share[0]))
        return Command(v, w, done)


def _inputs(start: ArrayLike, goal: ArrayLike, obstacles: Any,
            duration: float) -> tuple[FloatArray, FloatArray, list[EllipticalObstacle], float]:
    """Validated start, goal, obstacles and duration."""
    s = as_float_array("start", start, meaning="robot start pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="the box's goal (x, y), metres")
    if s.shape != (3,) or g.shape != (2,):
        raise ValueError(f"start must have shape (3,) and goal shape (2,), got {s.shape} "
                         f"and {g.shape}")
    dur = float(as_float_array("duration", duration, lower=0.0, strict=True,
                               meaning="seconds"))
    return s, g, list(as_obstacles(obstacles)), dur


def run_push(
    push: PushConfiguration, start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (),
    duration: float = 30.0, planner: str = "global", workspace: ArrayLike = PAPER_WORKSPACE,
    progress: Callable[[float], None] | None = None,
) -> PushRun:
    """Push the box of ``push`` from a robot start pose to a goal; what the simulator measured.

    Parameters
    ----------
    push : PushConfiguration
        The push (e.g. :data:`motioncone.cases.PAPER_PUSH`), with its footprint; a global
        plan pushes the other faces with
        :func:`~motioncone.planning.reposition.face_pushes` of it.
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
    planner : {"global", "local"}, optional
        Pushes and repositionings tracked by the NMPC (default), or the paper's local
        NMPC alone (module docs).
    workspace : array_like, shape (4,), optional
        ``(x_min, x_max, y_min, y_max)`` the global plan keeps both discs in (default
        :data:`motioncone.cases.PAPER_WORKSPACE`).
    progress : callable, optional
        Called at every control instant with the fraction of the run done, in
        ``[0, 1]`` (1 when the box is delivered).

    Returns
    -------
    PushRun
        Its :attr:`~PushRun.status` and ``success``, the trajectories in W and the
        report: ``status`` (its value), ``success`` (the box within 0.1 m of the goal:
        for ``"local"`` at any moment of the run, for ``"global"`` at its end, the last
        phase delivered within 3 cm of the plan's end), ``time`` (s, NaN if not
        delivered: ``"local"`` the first moment within 0.1 m; ``"global"`` the whole
        plan's, its repositionings counted at 0.5 m/s and 1 rad/s), ``distance`` (robot,
        m), ``final_distance`` (m), ``max_constraint_violation`` (of
        ``k_min v <= omega <= k_max v`` by the driven commands while the box touched),
        ``max_slide`` (m), ``solver_failures``, ``solve_time_median`` (s), ``planner``;
        a global run adds ``plan_status`` (the planner's
        :attr:`~motioncone.planning.PushPlan.status`, e.g.
        ``"start_outside_workspace"`` when the robot's or the box's disc does not fit
        there, or ``"delivered_at_start"``), ``planning_time`` (s), ``repositionings``,
        ``faces`` (pushed, in order), ``touched_box`` (the robot's footprint while
        repositioning) and ``in_workspace`` (both ``None`` when no plan was found),
        ``repositionings_not_replanned`` (driven as planned because no way round the box
        where it really lay was found: :attr:`StepResult.replanned
        <motioncone.planning.StepResult.replanned>`).

    Raises
    ------
    ValueError
        For a bad push, start, goal, obstacle, duration, planner or workspace.
    ImportError
        Without the ``plan`` extra (CasADi).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_START
    >>> run = run_push(PAPER_PUSH, PAPER_START, [0, 0])  # doctest: +SKIP
    >>> str(run.status), run.report["repositionings"]  # doctest: +SKIP
    ('delivered', 1)
    """
    one_push(push)
    s, g, obs, dur = _inputs(start, goal, obstacles, duration)
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    if planner == "local":
        return _run_local(s, g, obs, dur, push, progress)
    return _run_global(s, g, obs, push, as_workspace(workspace), progress)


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
    status = Status.DELIVERED if row["success"] else Status.NOT_DELIVERED
    report = _report(status, status.success, row["time"], row["distance"],
                     row["final_distance"], row["max_violation"], row["max_slide"],
                     row["failures"], row["solve_time_median"], planner="local")
    return PushRun(status, report, tr, g, tuple(obs), push)


class _Stopped:
    """A controller that stops the simulation at once (a phase with nothing to push)."""

    def __call__(self, state: SimState) -> Command:
        return Command(0.0, 0.0, True)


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
    >>> from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
    >>> plan = plan_repositioning_push(PAPER_PUSH, (-2, 1, 0), (0, 1),
    ...                                workspace=PAPER_WORKSPACE)
    >>> tracking = NMPCPhaseTracking(plan)
    >>> run = execute_plan(PAPER_PUSH, plan, controller=tracking)  # doctest: +SKIP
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
    from motioncone.planning.closed_loop import driven_trajectory
    from motioncone.planning.execute import execute_plan
    from motioncone.planning.reposition import PushPhase, box_from_robot, plan_repositioning_push

    box0 = box_from_robot(s, 0, (float(push.d_ro), float(push.y_o)))
    left = float(np.hypot(*(box0[:2] - g)))
    if left < TOLERANCE:  # delivered before anything moves: nothing to plan
        plan, status = None, Status.DELIVERED_AT_START
        base: dict[str, Any] = {"planner": "global", "plan_status": status,
                                "planning_time": 0.0}
    else:
        plan = plan_repositioning_push(push, s, g, workspace=ws, obstacles=obs)
        status = plan.status
        base = {"planner": "global", "plan_status": status,
                "planning_time": plan.planning_time}
    if plan is None or not plan.success:
        done = plan is None
        report = _report(status, done, 0.0 if done else float("nan"), 0.0, left, 0.0, 0.0, 0,
                         float("nan"), **base, repositionings=0, faces=[],
                         touched_box=False if done else None,  # None: no plan ran
                         in_workspace=None, repositionings_not_replanned=0)
        still = driven_trajectory(np.zeros(1), s[None], box0, 0,
                                  SimState.flush(push, robot_W=s[None]), contact=2)
        return PushRun(status, report, still, g, tuple(obs), push, "global", (("push", 0),),
                       ws)
    tracking = NMPCPhaseTracking(plan, obs, progress)
    run = execute_plan(push, plan, controller=tracking, workspace=ws, obstacles=obs,
                       control_period=CONTROL_PERIOD)
    fails, median = tracking.solver_stats()
    report = _report(
        run.status, run.success, run.time if run.success else float("nan"), run.distance,
        run.final_distance, run.max_violation, run.max_slide, fails, median, **base,
        repositionings=len(plan.repositionings),
        faces=[int(st.face) for st in plan.steps if isinstance(st, PushPhase)],
        touched_box=run.touched, in_workspace=run.in_workspace,
        repositionings_not_replanned=sum(not st.replanned for st in run.steps))
    if progress is not None:
        progress(1.0)
    return _stitched(run.status, report, run, g, obs, push, ws)


def _stitched(status: Status, report: dict[str, Any], run: Any, g: FloatArray,
              obs: list[Any], push: PushConfiguration, ws: tuple[float, ...]) -> PushRun:
    """The run of a plan: its steps on one time line, and what each step was."""
    segments = tuple((str(st.kind), int(st.face)) for st in run.steps)
    return PushRun(status, report, run.trajectory, g, tuple(obs), push, "global", segments,
                   ws)
