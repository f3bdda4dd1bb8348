"""A push plan run in the simulator, phase by phase, and what the simulator measured.

Each :class:`~motioncone.planning.reposition.PushPhase` of a
:class:`~motioncone.planning.reposition.PushPlan` is one
:func:`~motioncone.sim.simulate_push` of that face's push, started with the robot flush
on that face of the box where the previous phase left it
(:meth:`~motioncone.sim.SimState.against`), under a controller: by default
:func:`path_tracking_controller`, which follows the phase's robot path (its curvature
fed forward, lateral and heading errors fed back) with every command projected into
the face's bounds. Each repositioning is kinematic: the box does not move, the robot's
way is planned again from where the box really is
(:func:`~motioncone.planning.reposition.repositioning_path`) and checked: the robot's
footprint (a rectangle behind the bumper line) must not touch the box's rectangle
between leaving one face and reaching the next, and its disc must stay in the workspace
and out of the obstacles.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .._checks import FloatArray, as_float_array
from ..bounds import compute_curvature_bounds
from ..cases import HUSKY_BODY
from ..outcome import Status
from ..poses import wrap_angle
from ..push import PushConfiguration
from ..sim import Command, PushTrajectory, RobotBody, SimState, simulate_push
from ..sim.controller import Controller
from .closed_loop import driven_trajectory, push_metrics
from .paths import PushPath
from .reposition import (
    PushPhase,
    PushPlan,
    Repositioning,
    box_from_robot,
    face_pushes,
    repositioning_path,
)
from .world import EllipticalObstacle, clear_of_obstacles, inside_workspace

__all__ = ["PlanExecution", "StepResult", "execute_plan", "path_tracking_controller"]

#: Lateral (1/m^2) and heading (1/m) gains of :func:`path_tracking_controller`.
TRACKING_GAINS = (4.0, 2.0)
#: Slack of the simulated discs' workspace and obstacle checks (metres; the ellipse's level).
CHECK_TOL = 1e-9
#: Extra simulated seconds a phase may take beyond its length at the speed.
SLACK = 5.0


def path_tracking_controller(path: PushPath, bounds: tuple[float, float], *,
                             speed: float = 0.5, period: float = 0.05,
                             gains: tuple[float, float] = TRACKING_GAINS,
                             step: float = 0.005) -> Controller:
    r"""A controller that drives the robot along ``path``, never outside ``bounds``.

    At each call the nearest point of the path ahead of the last one (within a window of
    half a metre, so loops are followed in order) gives the path's curvature
    :math:`k_p`, the lateral error :math:`e_y` and the heading error :math:`e_\theta` of
    the robot; the command is :math:`v` = ``speed`` (slowed to arrive at the path's end
    within one period) and :math:`\omega = k v`, with
    :math:`k = \mathrm{clip}(k_p - g_y e_y - g_\theta e_\theta, k_{min}, k_{max})`.
    It asks to stop at the end of the path.

    Parameters
    ----------
    path : PushPath
        The robot's path.
    bounds : tuple of float
        ``(k_min, k_max)``, 1/m.
    speed : float, optional
        Forward speed, m/s (default 0.5).
    period : float, optional
        The control period, seconds (default 0.05).
    gains : tuple of float, optional
        ``(g_y, g_theta)``, default :data:`TRACKING_GAINS`.
    step : float, optional
        Spacing of the path's samples, metres (default 0.005).

    Returns
    -------
    callable
        ``controller(state) -> Command(v, omega, stop)`` for
        :func:`~motioncone.sim.simulate_push` (batch of one).

    Examples
    --------
    >>> from motioncone.planning.paths import PathSegment
    >>> p = PushPath((0.0, 0.0, 0.0), (PathSegment("L", 0.3, 1.0),))
    >>> c = path_tracking_controller(p, (-0.3, 0.3))
    >>> from motioncone.sim import SimState
    >>> from motioncone.cases import PAPER_PUSH
    >>> v, w, stop = c(SimState.flush(PAPER_PUSH))
    >>> float(v), round(float(w / v), 6), bool(stop)
    (0.5, 0.3, False)
    """
    poses = path.sample(step)
    ds = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    arc = np.concatenate([[0.0], np.cumsum(ds)])
    lengths = np.cumsum([g.length for g in path.segments])
    kinds = np.array([g.curvature for g in path.segments] or [0.0])
    curv = kinds[np.minimum(np.searchsorted(lengths, arc + 1e-12), len(kinds) - 1)]
    lo, hi = bounds
    window = int(np.ceil(0.5 / step))
    track = {"i": 0}

    def controller(state: SimState) -> Command:
        r = np.asarray(state.robot_W, float).reshape(-1, 3)[0]
        i0 = track["i"]
        near = poses[i0:i0 + window]
        i = i0 + int(np.argmin(np.hypot(near[:, 0] - r[0], near[:, 1] - r[1])))
        track["i"] = i
        p = poses[i]
        c, s = np.cos(p[2]), np.sin(p[2])
        ex, ey = c * (r[0] - p[0]) + s * (r[1] - p[1]), -s * (r[0] - p[0]) + c * (r[1] - p[1])
        eth = float(wrap_angle(r[2] - p[2]))
        remaining = arc[-1] - arc[i] - ex
        k = float(np.clip(curv[i] - gains[0] * ey - gains[1] * eth, lo, hi))
        v = float(np.clip(remaining / period, 0.0, speed))
        stop = remaining <= 1e-4
        shape = np.shape(state.robot_W)[:-1]
        return Command(np.full(shape, 0.0 if stop else v),
                       np.full(shape, 0.0 if stop else k * v), np.full(shape, stop))

    return controller


@dataclass(frozen=True)
class StepResult:
    """What one step of a plan measured.

    Parameters
    ----------
    kind : str
        ``"push"`` or ``"reposition"``.
    face : int
        The face pushed (a repositioning: the face it goes to).
    distance, time : float
        The robot's distance (m) and the step's duration (s; simulated for a push,
        estimated at the speeds for a repositioning).
    max_slide, max_violation, max_k_ratio : float
        A push: the box's largest slide on the bumper (m), the largest violation of
        ``k_min v <= omega <= k_max v`` and of ``|k| / bound`` by what the robot drove
        while touching (0 for a repositioning).
    min_gap : float
        A repositioning: the smallest separation of the robot's footprint from the box
        between leaving and reaching it, metres (> 0: never touches); NaN for a push.
    in_workspace, clear_of_obstacles : bool
        Whether both discs stayed inside the workspace and outside every obstacle.
    end_error : float
        A push: the box's distance from where the plan ends the phase, metres (NaN for
        a repositioning).
    box_W : numpy.ndarray, shape (3,)
        The box frame's pose at the end.
    trajectory : PushTrajectory
        Batch shape ``(1,)``, from ``t = 0``: the simulation (a push), or the robot's
        drive at the repositioning's pace with the box at rest (separated steps, the
        commands read back from the poses).
    poses : numpy.ndarray, shape (n, 3)
        The robot's poses (a push: the simulated ones).
    replanned : bool
        A repositioning: whether it was planned again round the box where it really
        lay; False when that failed and the plan's own way was driven (its end may then
        miss the face: the next push starts flush on it all the same). True for a push.
    """

    kind: str
    face: int
    distance: float
    time: float
    max_slide: float
    max_violation: float
    max_k_ratio: float
    min_gap: float
    in_workspace: bool
    clear_of_obstacles: bool
    end_error: float
    box_W: FloatArray = field(compare=False)
    trajectory: PushTrajectory = field(compare=False)
    poses: FloatArray = field(compare=False)
    replanned: bool = True


@dataclass(frozen=True)
class PlanExecution:
    """A plan run in the simulator.

    Parameters
    ----------
    steps : tuple of StepResult
        One per step of the plan.
    goal : numpy.ndarray, shape (2,)
        The box's goal.
    tolerance : float
        Delivery distance, metres.
    """

    steps: tuple[StepResult, ...]
    goal: FloatArray = field(compare=False)
    tolerance: float = 0.1

    @property
    def trajectory(self) -> PushTrajectory:
        """The steps on one time line (batch ``(1,)``): ``phase`` is the step's index.

        Each step's trajectory starts where the previous one ends (repositionings at
        their estimated pace, :attr:`StepResult.time`).
        """
        pieces, now = [], 0.0
        for step in self.steps:
            piece = shifted(step.trajectory, now - float(step.trajectory.t[0]))
            pieces.append(piece)
            now = float(piece.t[-1])
        return PushTrajectory.concatenate(pieces)

    @property
    def final_distance(self) -> float:
        """The box's distance from its goal at the end, metres."""
        return float(np.hypot(*(self.steps[-1].box_W[:2] - self.goal[:2])))

    @property
    def status(self) -> Status:
        """``DELIVERED`` (the box ended within ``tolerance`` of its goal) or ``NOT_DELIVERED``."""
        return Status.DELIVERED if self.final_distance < self.tolerance else Status.NOT_DELIVERED

    @property
    def success(self) -> bool:
        """Whether the box ended within ``tolerance`` of its goal."""
        return self.status.success

    @property
    def distance(self) -> float:
        """The robot's total distance, metres."""
        return float(sum(s.distance for s in self.steps))

    @property
    def time(self) -> float:
        """The total duration, seconds."""
        return float(sum(s.time for s in self.steps))

    @property
    def max_slide(self) -> float:
        """The largest slide of the box on the bumper over the pushes, metres."""
        return float(max(s.max_slide for s in self.steps))

    @property
    def max_violation(self) -> float:
        """The largest sticking violation over the pushes."""
        return float(max(s.max_violation for s in self.steps))

    @property
    def touched(self) -> bool:
        """Whether the robot touched the box while repositioning."""
        return any(s.kind == "reposition" and not s.min_gap > 0 for s in self.steps)

    @property
    def in_workspace(self) -> bool:
        """Whether every step stayed in the workspace."""
        return all(s.in_workspace for s in self.steps)

    @property
    def clear_of_obstacles(self) -> bool:
        """Whether every step stayed clear of the obstacles."""
        return all(s.clear_of_obstacles for s in self.steps)


def shifted(traj: PushTrajectory, by: float) -> PushTrajectory:
    """``traj`` ``by`` seconds later (its times and its final state's)."""
    return replace(traj, t=traj.t + by,
                   final_state=replace(traj.final_state, t=float(traj.final_state.t) + by))


def rectangle_gap(centre_a: FloatArray, half_a: tuple[float, float], angle_a: FloatArray,
                  centre_b: FloatArray, half_b: tuple[float, float],
                  angle_b: float) -> FloatArray:
    """Separation of rectangles ``a`` (a batch, ``(n, 2)``, ``(n,)``) and ``b`` (kernel).

    The largest gap along the four separating axes: > 0 exactly when they are disjoint
    (then a lower bound on their distance), <= 0 when they touch or overlap.
    """
    d = np.asarray(centre_b, float) - centre_a
    gaps = []
    for axis_angle in (angle_a, angle_a + 0.5 * np.pi, np.full_like(angle_a, angle_b),
                       np.full_like(angle_a, angle_b + 0.5 * np.pi)):
        u = np.stack([np.cos(axis_angle), np.sin(axis_angle)], -1)
        reach: Any = 0.0
        for half, ang in ((half_a, angle_a), (half_b, angle_b)):
            reach = reach + half[0] * np.abs(np.cos(ang - axis_angle)) + half[1] * np.abs(
                np.sin(ang - axis_angle))
        gaps.append(np.abs(np.einsum("...i,...i", d, u)) - reach)
    return np.max(np.stack(gaps), axis=0)


@dataclass(frozen=True)
class _Setup:
    """What every step of an execution needs."""

    pushes: tuple[PushConfiguration, ...]
    workspace: Any
    obstacles: tuple[EllipticalObstacle, ...]
    radii: tuple[float, float]
    clearance: float
    body: RobotBody
    speeds: tuple[float, float, float]
    dt: float
    period: float
    controller: Callable[[PushPhase, PushConfiguration], Controller] | None


def _run_push(phase: PushPhase, box_W: FloatArray, setup: _Setup) -> StepResult:
    """One push phase in the simulator, from the box's actual pose."""
    push = setup.pushes[phase.face]
    start = SimState.against(push, box_W[None], face=np.array([phase.face]))
    ctrl = (path_tracking_controller(phase.path, phase.bounds, speed=setup.speeds[0],
                                     period=setup.period)
            if setup.controller is None else setup.controller(phase, push))
    duration = phase.length / setup.speeds[0] + SLACK
    tr = simulate_push(push, v=np.zeros(1), duration=duration, dt=setup.dt, controller=ctrl,
                       start=start, control_period=setup.period, body=setup.body)
    end = tr.object_W[0, -1]
    row = push_metrics(tr, end[None, :2], bounds=compute_curvature_bounds(push))[0]
    rob, box = tr.robot_W[0], tr.object_W[0]
    return StepResult(
        "push", phase.face, row["distance"], float(tr.t[-1] - tr.t[0]), row["max_slide"],
        row["max_violation"], row["max_k_ratio"], float("nan"),
        inside_workspace(rob, setup.radii[0], setup.workspace, CHECK_TOL)
        and inside_workspace(box, setup.radii[1], setup.workspace, CHECK_TOL),
        clear_of_obstacles(rob, setup.radii[0], setup.obstacles, CHECK_TOL)
        and clear_of_obstacles(box, setup.radii[1], setup.obstacles, CHECK_TOL),
        float(np.hypot(*(end[:2] - phase.box_pose[:2]))), end.copy(), tr, rob.copy())


def _run_reposition(rep: Repositioning, box_W: FloatArray, setup: _Setup) -> StepResult:
    """A repositioning round the box where it really lies, checked."""
    again = repositioning_path(
        setup.pushes, box_W, rep.from_face, rep.to_face,
        workspace=(-1e9, 1e9, -1e9, 1e9) if setup.workspace is None else setup.workspace,
        obstacles=setup.obstacles, robot_radius=setup.radii[0],
        object_radius=setup.radii[1], clearance=setup.clearance)
    way = rep if again is None else again
    poses = way.poses
    line = float(setup.pushes[0].d_ro) - 0.5 * float(setup.pushes[0].depth)
    back = np.array([line - 0.5 * setup.body.length, setup.body.offset])
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    centre = poses[:, :2] + np.stack([c * back[0] - s * back[1], s * back[0] + c * back[1]],
                                     -1)
    half_box = (0.5 * float(setup.pushes[0].depth), 0.5 * float(setup.pushes[0].width))
    gap = rectangle_gap(centre, (0.5 * setup.body.length, 0.5 * setup.body.width),
                        poses[:, 2], box_W[:2], half_box, float(box_W[2]))
    moving = np.hypot(*(poses[:, :2] - poses[0, :2]).T) > 1e-6
    arriving = np.hypot(*(poses[:, :2] - poses[-1, :2]).T) > 1e-6
    inner = gap[moving & arriving]
    duration = way.duration(*setup.speeds[1:])
    times = np.linspace(0.0, duration, len(poses))
    final = replace(SimState.against(setup.pushes[rep.to_face], box_W[None],
                                     face=np.array([rep.to_face]), t=duration),
                    robot_W=poses[-1:].copy(), contact=np.zeros(1, np.intp))
    return StepResult(
        "reposition", rep.to_face, way.length, duration, 0.0, 0.0,
        0.0, float(inner.min()) if inner.size else float("inf"),
        inside_workspace(poses, setup.radii[0], setup.workspace, CHECK_TOL),
        clear_of_obstacles(poses, setup.radii[0], setup.obstacles, CHECK_TOL), float("nan"),
        box_W.copy(), driven_trajectory(times, poses, box_W, rep.to_face, final),
        poses, again is not None)


def execute_plan(
    push: PushConfiguration | Sequence[PushConfiguration], plan: PushPlan, *,
    controller: Callable[[PushPhase, PushConfiguration], Any] | None = None,
    workspace: Any = None, obstacles: Sequence[EllipticalObstacle] = (),
    robot_radius: float = 0.59, object_radius: float = 0.29, clearance: float = 0.05,
    body: RobotBody = HUSKY_BODY, push_speed: float = 0.5, travel_speed: float = 0.5,
    turn_rate: float = 1.0, dt: float = 0.01, control_period: float = 0.05,
    tolerance: float = 0.1,
) -> PlanExecution:
    """Run a plan in :mod:`motioncone.sim`, phase by phase (module docs).

    Parameters
    ----------
    push : PushConfiguration or sequence of four
        As given to :func:`~motioncone.planning.reposition.plan_repositioning_push` (the
        simulator runs each face's push).
    plan : PushPlan
        A found plan.
    controller : callable, optional
        ``controller(phase, push) -> controller`` for :func:`~motioncone.sim.simulate_push`
        (called once per phase); default :func:`path_tracking_controller` of the phase's
        path and bounds at ``push_speed``.
    workspace : array_like, shape (4,), optional
        ``(x_min, x_max, y_min, y_max)`` to check the discs against (default unchecked).
    obstacles : sequence of EllipticalObstacle, optional
        Ellipses the discs are checked against.
    robot_radius, object_radius, clearance : float, optional
        As given to the planner (the repositionings are planned again with them).
    body : RobotBody, optional
        The robot's footprint behind the bumper (default a Husky's, 0.985 x 0.67 m): the
        simulator's body, and the rectangle checked against the box while repositioning.
    push_speed, travel_speed, turn_rate : float, optional
        m/s pushing (the default controller's), m/s and rad/s of the repositionings'
        time estimate.
    dt, control_period : float, optional
        The simulator's step and the control period, seconds.
    tolerance : float, optional
        Delivery distance, metres (default 0.1).

    Returns
    -------
    PlanExecution

    Raises
    ------
    ValueError
        For a plan that was not found or a malformed argument.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
    >>> from motioncone.planning.reposition import plan_repositioning_push
    >>> plan = plan_repositioning_push(PAPER_PUSH, (-2, 1, 0), (2, 1),
    ...                                workspace=PAPER_WORKSPACE)
    >>> run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE)
    >>> str(run.status), round(run.distance, 2), run.max_slide < 1e-9
    ('delivered', 3.34, True)
    """
    if not isinstance(plan, PushPlan) or not plan.success:
        raise ValueError(f"plan must be a found PushPlan, got "
                         f"{getattr(plan, 'status', type(plan).__name__)!r}")
    pushes = face_pushes(push) if isinstance(push, PushConfiguration) else tuple(push)
    if len(pushes) != 4 or not all(isinstance(p, PushConfiguration) for p in pushes):
        raise ValueError(f"push must be a PushConfiguration or four of them, got {push!r}")
    if controller is not None and not callable(controller):
        raise ValueError(f"controller must be callable (phase, push) -> controller, got "
                         f"{controller!r}")
    if not isinstance(body, RobotBody):
        raise ValueError(f"body must be a RobotBody, got {body!r}")
    ws = None if workspace is None else tuple(float(v) for v in as_float_array(
        "workspace", workspace, meaning="(x_min, x_max, y_min, y_max), metres"))
    nums = [float(as_float_array(n, v, lower=0.0, strict=True)) for n, v in (
        ("robot_radius", robot_radius), ("object_radius", object_radius),
        ("push_speed", push_speed), ("travel_speed", travel_speed), ("turn_rate", turn_rate),
        ("dt", dt), ("control_period", control_period))]
    setup = _Setup(pushes, ws, tuple(obstacles), (nums[0], nums[1]),
                   float(as_float_array("clearance", clearance, lower=0.0)), body,
                   (nums[2], nums[3], nums[4]), nums[5], nums[6], controller)
    box = _box_at_start(plan)
    results: list[StepResult] = []
    for step in plan.steps:
        res = (_run_push(step, box, setup) if isinstance(step, PushPhase)
               else _run_reposition(step, box, setup))
        results.append(res)
        box = res.box_W
    tol = float(as_float_array("tolerance", tolerance, lower=0.0, strict=True))
    return PlanExecution(tuple(results), np.array(plan.goal[:2]), tol)


def _box_at_start(plan: PushPlan) -> FloatArray:
    """The box frame's pose at the plan's start."""
    step = plan.steps[0]
    if isinstance(step, PushPhase):
        return box_from_robot(np.array(step.path.start), step.face, step.path.offset)
    return np.array(step.box, float)
