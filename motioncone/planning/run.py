"""One closed-loop push of a box to a goal: what ``motioncone push`` runs.

A push (the paper's, :data:`motioncone.cases.PAPER_PUSH`, by default on the command line)
in closed loop at 20 Hz on a plant (by default the quasi-static simulator,
:func:`motioncone.sim.simulate_push`; MuJoCo or Drake by ``plant=``), by one of two
planners:

* ``"global"`` (the default): :func:`~motioncone.planning.reposition.plan_repositioning_push`
  plans pushes from several faces and repositionings round the box inside the workspace
  (default :data:`motioncone.cases.PAPER_WORKSPACE`), and
  :func:`~motioncone.planning.execute.execute_plan` runs it, every push phase under the
  paper's NMPC tracking the phase's box path
  (:class:`~motioncone.planning.closed_loop.MPCController` with a reference) with the
  robot's body in the simulator (by default the Husky's,
  :data:`motioncone.cases.HUSKY_BODY`; any ``Robot`` by ``robot=``);
* ``"local"``: the paper's local NMPC
  (:class:`~motioncone.planning.mpc.StablePushingMPC`) alone, pulled by the goal; once
  the box is within :data:`TOLERANCE` it pushes on until the box is within
  :data:`LOCAL_STOP_TOLERANCE` or gets no nearer, then stops.

:func:`run_push` returns a :class:`PushRun`: its :class:`~motioncone.outcome.Status`,
the report of what the simulator measured
(:func:`~motioncone.planning.closed_loop.push_metrics`) and the trajectories (for
:func:`motioncone.plot.plot_push_run`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from motioncone._checks import FloatArray, as_float_array, as_scalar, degrees_hint
from motioncone.bounds import CurvatureBounds, compute_curvature_bounds
from motioncone.cases import HUSKY_BODY, PAPER_WORKSPACE, Robot
from motioncone.outcome import Status
from motioncone.push import PushConfiguration
from motioncone.sim import Command, PushTrajectory, SimState

from .limits import RobotLimits, one_push, planning_bounds
from .paths import steering_limits
from .world import as_obstacles, as_workspace

__all__ = ["NMPCPhaseTracking", "PushRun", "delivery_bounds", "run_push"]

#: Control period of the closed loop, seconds (the paper's 20 Hz).
CONTROL_PERIOD = 0.05
#: Delivery of a global plan's push phase: the box within this distance (metres) of the
#: phase's end (and its progress at the end of the path), tighter than the goal's 0.1 m so
#: the next phase starts where it was planned.
PHASE_TOLERANCE = 0.03
PLANNERS = ("global", "local")
#: The global planner's default ``plan_margin``: it plans with each face's curvature
#: bounds shrunk by this fraction of their half-width and the trackers hold the full ones,
#: so that a push planned at its bound leaves the tracker room to correct.
DEFAULT_PLAN_MARGIN = 0.1
#: The box within this distance (metres) of its goal is delivered (the report's success).
TOLERANCE = 0.1
#: The local run pushes on, once the box is within :data:`TOLERANCE`, until it is within
#: this distance of its goal (metres) or gets no nearer
#: (:class:`~motioncone.planning.closed_loop.MPCController`'s ``stop_tolerance``): stopped
#: at :data:`TOLERANCE` itself, the box lay at its edge, and a measurement off by
#: millimetres left the true box outside.
LOCAL_STOP_TOLERANCE = 0.03

#: A local run's report: the smallest signed clearance of the robot's and the box's disc
#: from the obstacles over the run, metres (negative: the disc overlapped one; ``None``
#: without obstacles), as :func:`~motioncone.planning.closed_loop.push_metrics` measures.
CLEARANCE_KEYS = ("min_robot_clearance", "min_box_clearance")
#: The report's keys, in the order ``motioncone push`` prints them.
REPORT_KEYS = ("status", "success", "time", "distance", "final_distance",
               "max_constraint_violation", "max_slide", "solver_failures", "solve_time_median")


@dataclass(frozen=True, eq=False)
class PushRun:
    """One closed-loop push as the simulator ran it: the report and the trajectories.

    Parameters
    ----------
    status : Status
        ``DELIVERED`` (the box within 0.1 m of its goal), ``DELIVERED_AT_START`` (within
        it before anything moved, either planner), ``NOT_DELIVERED``, ``UNSTEERABLE``
        (the push's bounds leave no turn on one side: nothing moved, either planner), or
        for a global run without a plan the
        planner's :attr:`~motioncone.planning.PushPlan.status`.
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
    obstacles : tuple of EllipticalObstacle or PolygonalObstacle
        The obstacles, checked.
    push : PushConfiguration
        The push (its ``depth`` and ``width`` draw the box).
    planner : str
        ``"global"`` or ``"local"`` (module docs).
    segments : tuple of (str, int)
        Per step: ``"push"`` or ``"reposition"``, and the face pushed (or gone to).
    workspace : tuple of float or None
        ``(x_min, x_max, y_min, y_max)`` of a global run.
    plan : PushPlan or None
        The global plan the run set out to follow (``None`` for a local run, or when no
        plan was found); plans made again on the way are in the steps' executions.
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
    plan: Any = field(default=None, compare=False)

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

    def animate(self, path: str | Path | None = None, **options: Any) -> Any:
        """The run in motion, written to ``path`` (``.gif`` or ``.mp4``) when given.

        :func:`motioncone.animation.animate_push_run` (the ``plot`` extra): the robot's
        body and bumper, the box, the contact, the path, the goal, the obstacles, the
        workspace, the time and the slide, at most 150 frames by default.

        Parameters
        ----------
        path : str or pathlib.Path, optional
            ``.gif`` (Pillow) or ``.mp4`` (FFmpeg on the ``PATH``).
        **options
            ``frames``, ``fps``, ``dpi``, ``robot_length``, ``robot_width``.

        Returns
        -------
        motioncone.animation.PushRunAnimation
            The figure, the instants drawn and the artists each frame moves.
        """
        from ..animation import animate_push_run

        return animate_push_run(self, path, **options)

    def save(self, path: str | Path) -> Path:
        """Write the run to ``path``: ``.csv`` (a table) or ``.npz`` (arrays and the scene).

        The trajectory without its batch axis (:meth:`PushTrajectory.save
        <motioncone.sim.PushTrajectory.save>`: the csv columns ``t, robot_x, robot_y,
        robot_theta, box_x, box_y, box_theta, v, omega, mode, contact, face, phase``, the
        npz arrays ``robot_W`` of shape (T, 3), ...); the ``.npz`` adds the scene: ``depth``
        and ``width`` (the box, m), ``goal`` (m), ``workspace`` (``x_min, x_max, y_min,
        y_max``, NaN for a local run), ``status`` and ``report`` (the report as JSON).

        Parameters
        ----------
        path : str or pathlib.Path
            Ends in ``.npz`` or ``.csv``.

        Returns
        -------
        pathlib.Path
            The path written.

        Raises
        ------
        ValueError
            For another suffix.
        """
        import json

        tr = self.trajectory
        flat = replace(tr, **{name: getattr(tr, name)[0] for name in (
            "object_R", "robot_W", "object_W", "mode", "violation", "contact", "command",
            "blocked", "face")}, phase=None if tr.phase is None else tr.phase[0])
        if Path(path).suffix.lower() != ".npz":
            return flat.save(path)
        ws = np.full(4, np.nan) if self.workspace is None else np.asarray(self.workspace)
        return flat.save(path, depth=float(self.push.depth), width=float(self.push.width),
                         goal=np.asarray(self.goal, float), workspace=ws.astype(float),
                         status=str(self.status.value),
                         report=json.dumps(self.report, default=_jsonable))


def _jsonable(value: Any) -> Any:
    """A report value JSON cannot write by itself (a Status, a NumPy number)."""
    if hasattr(value, "value"):
        return value.value
    if isinstance(value, np.generic):
        return value.item()
    return str(value)


class _Watch:
    """The controller, reporting progress and stopping the run once the box is there."""

    def __init__(self, inner: Any, duration: float,
                 progress: Callable[[float], None] | None,
                 share: tuple[float, float] = (0, 1), speed: float | None = None) -> None:
        self.inner, self.duration, self.progress = inner, duration, progress
        self.share = share
        if speed is not None:  # the speed it moves the box along its path at, m/s
            self.speed = float(speed)

    def __call__(self, state: SimState) -> Command:
        v, w, done = self.inner(state)
        if self.progress is not None:
            part = 1.0 if np.all(done) else min(float(state.t) / self.duration, 1.0)
            self.progress(self.share[0] + part * (self.share[1] - self.share[0]))
        return Command(v, w, done)


def _inputs(start: ArrayLike, goal: ArrayLike, obstacles: Any,
            duration: float) -> tuple[FloatArray, FloatArray, list[Any], float]:
    """Validated start, goal, obstacles and duration."""
    s = as_float_array("start", start, meaning="robot start pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="the box's goal (x, y) or pose (x, y, theta)")
    if s.shape != (3,) or g.shape not in ((2,), (3,)):
        raise ValueError(f"start must have shape (3,) and goal shape (2,) or (3,), got "
                         f"{s.shape} and {g.shape}")
    dur = float(as_float_array("duration", duration, lower=0.0, strict=True,
                               meaning="seconds"))
    return s, g, list(as_obstacles(obstacles)), dur


def delivery_bounds(push: PushConfiguration, *, friction_range: ArrayLike | None = None,
                    floor_friction: float | None = None,
                    speed: float | None = None) -> CurvatureBounds:
    """The sticking bounds a delivery plans and tracks with, safe for what is uncertain.

    * Nothing said: :func:`~motioncone.planning.limits.planning_bounds` of ``push``
      (quasi-static, the nominal friction).
    * ``friction_range=(lo, hi)`` (radians): the robust bounds over that range of the
      bumper's friction angle
      (:func:`motioncone.robust.compute_robust_curvature_bounds` with ``mu_range``),
      which stick for every friction in it (under the exact limit surface where
      :func:`~motioncone.planning.limits.planning_bounds` would use it).
    * ``floor_friction=mu_g``: the bounds of a steady turn at ``speed`` (default the
      robot's top speed, :class:`~motioncone.planning.limits.RobotLimits`' 0.5 m/s),
      the box's centripetal force included, safe at every lower speed; with a friction
      range too, the intersection with the steady turns at both ends of the range.

    Parameters
    ----------
    push : PushConfiguration
        One push with its footprint.
    friction_range : (float, float), optional
        ``(lo, hi)``, radians, ``0 < lo <= hi < pi / 2``.
    floor_friction : float, optional
        The floor's friction coefficient, > 0.
    speed : float, optional
        m/s, > 0 (only with ``floor_friction``).

    Returns
    -------
    CurvatureBounds
        Scalar bounds.

    Raises
    ------
    ValueError
        For a bad range, friction or speed, or ``speed`` without ``floor_friction``.
        Bounds where nothing sticks over the range are an answer: ``feasible`` False.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> nominal = delivery_bounds(PAPER_PUSH)
    >>> safe = delivery_bounds(PAPER_PUSH, friction_range=np.radians([9.6, 14.4]))
    >>> bool(nominal.k_min < safe.k_min < 0 < safe.k_max < nominal.k_max)
    True
    """
    from dataclasses import replace

    from motioncone.robust import compute_robust_curvature_bounds

    if speed is not None and floor_friction is None:
        raise ValueError(f"speed needs floor_friction (steady-turn bounds), got "
                         f"speed={speed!r} without floor_friction")
    turn: dict[str, float] = {}
    if floor_friction is not None:
        mu_g = float(as_float_array("floor_friction", floor_friction, lower=0.0, strict=True))
        v = RobotLimits().v_max if speed is None else float(
            as_float_array("speed", speed, lower=0.0, strict=True, meaning="m/s"))
        turn = dict(speed=v, floor_friction=mu_g)
    if friction_range is None:
        return planning_bounds(push, **turn)
    rng = as_float_array("friction_range", friction_range, meaning="(lo, hi) radians")
    if rng.shape != (2,) or not 0.0 < rng[0] <= rng[1] < np.pi / 2:
        raise ValueError(f"friction_range must be (lo, hi) radians with 0 < lo <= hi < "
                         f"pi / 2, got {friction_range!r}{degrees_hint(rng)}")
    mus = np.tan(rng)
    nominal = compute_curvature_bounds(push)
    if push.limit_surface is None and str(nominal.regime) in ("contact_limited",
                                                              "single_curvature"):
        push = replace(push, limit_surface="exact")
    b = compute_robust_curvature_bounds(push, mu_range=(float(mus[0]), float(mus[1])))
    if turn:
        ends = [planning_bounds(replace(push, mu=float(m)), **turn)
                for m in mus]
        if not all(bool(e.feasible) for e in ends):  # an end where nothing sticks at speed
            return replace(b, k_min=np.float64(np.nan), k_max=np.float64(np.nan),
                           feasible=np.bool_(False))
        b = replace(b, k_min=np.float64(max(float(b.k_min), *(float(e.k_min) for e in ends))),
                    k_max=np.float64(min(float(b.k_max), *(float(e.k_max) for e in ends))))
    if not float(b.k_min) <= float(b.k_max):  # nothing sticks over the whole range
        b = replace(b, feasible=np.bool_(False))
    return b


@dataclass(frozen=True)
class _Setting:
    """What a run's planner, controller and plant take from ``run_push``'s keywords."""

    plant: Any
    world: Any  # a RealWorld, or None
    start: SimState  # the true world at the start
    bounds: tuple[CurvatureBounds, ...] | None  # per face, None: the planner's own
    reported: CurvatureBounds  # face 0's, for the report
    floor_friction: float | None
    body: Any
    robot: str
    limits: RobotLimits | None  # the NMPC's, its top speed capped at ``speed``
    plan_margin: float = 0.0  # the global planner's bounds: the held ones shrunk by it


def _setting(push: PushConfiguration, s: FloatArray, *, robot: Any, plant: Any,
             friction_range: Any, floor_friction: Any, speed: Any, noise: Any,
             true_push: Any, seed: Any) -> _Setting:
    """The plant, the noise, the true start and the bounds of a run (``run_push``)."""
    from dataclasses import replace

    from .plants import Noise, RealWorld, TruePush, make_plant
    from .reposition import face_pushes

    if noise is not None and not isinstance(noise, Noise):
        raise ValueError(f"noise must be a motioncone.planning.plants.Noise, got {noise!r}")
    if true_push is not None and not isinstance(true_push, TruePush):
        raise ValueError(f"true_push must be a motioncone.planning.plants.TruePush, got "
                         f"{true_push!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    body = HUSKY_BODY if robot is None else robot.body
    name = "husky" if robot is None else str(robot.name).lower()
    if floor_friction is None and plant in ("mujoco", "drake"):
        from motioncone.validation.scene import EngineSettings
        floor_friction = EngineSettings().mu_g  # the engine's floor: the box's inertia counts
    the_plant = make_plant(plant, body=body, true_push=true_push, floor_friction=floor_friction)
    offset = 0.0 if true_push is None else true_push.box_offset
    # the true box sits off the planner's: where a bumper is given, the contact is where
    # it meets the shifted face (part of the face may overhang the bumper's end)
    true_start = (push if not offset else
                  replace(push, y_o=float(push.y_o) + offset,
                          **({"contact": None} if push.bumper is not None else {})))
    start = SimState.flush(true_start, robot_W=s[None])
    world = None if noise is None or noise.none else RealWorld(noise, int(seed))
    kw = dict(friction_range=friction_range, floor_friction=floor_friction,
              speed=None if floor_friction is None else speed)  # alone it caps the speed
    reported = delivery_bounds(push, **kw)
    faces = face_pushes(push) if push.limit_surface is None else (push,) * 4
    bounds = (None if friction_range is None and floor_friction is None else
              (reported, *(delivery_bounds(p, **kw) for p in faces[1:])))
    mu_g = None if floor_friction is None else float(floor_friction)
    limits = None if speed is None else RobotLimits(v_max=float(speed))
    return _Setting(the_plant, world, start, bounds, reported, mu_g, body, name, limits)


def run_push(
    push: PushConfiguration, start: ArrayLike, goal: ArrayLike, *, obstacles: Any = (),
    duration: float = 30.0, planner: str = "global", workspace: ArrayLike = PAPER_WORKSPACE,
    robot: Any = None, plant: Any = "sim", friction_range: ArrayLike | None = None,
    floor_friction: float | None = None, speed: float | None = None, noise: Any = None,
    true_push: Any = None, replan: bool = True, goal_symmetry: str | None = None,
    plan_margin: float | None = None,
    progress: Callable[[float], None] | None = None, seed: int = 0,
) -> PushRun:
    """Push the box of ``push`` from a robot start pose to a goal; what the plant measured.

    Parameters
    ----------
    push : PushConfiguration
        The planner's push (e.g. :data:`motioncone.cases.PAPER_PUSH`), with its
        footprint; a global plan pushes the other faces with
        :func:`~motioncone.planning.reposition.face_pushes` of it.
    start : array_like, shape (3,)
        The robot's start pose ``(x, y, theta)`` in W (metres, radians).
    goal : array_like, shape (2,) or (3,)
        The box's goal in W, metres, or its pose (the heading of its frame B, radians;
        global planner).
    obstacles : sequence of (x, y, a, b, theta), EllipticalObstacle or PolygonalObstacle
        Ellipses (centre, semi-axes, orientation) and convex polygons (optional). The
        planner and the executor test them as they are; the NMPC holds a polygon as its
        least-area enclosing ellipse (:func:`~motioncone.planning.mpc.enclosing_ellipse`).
    duration : float, optional
        The local planner's seconds at most (default 30); the run ends when the box is
        delivered (the local one once the box is within :data:`LOCAL_STOP_TOLERANCE` or
        gets no nearer). A global plan's push phase may take its path's length at the
        speed its tracker runs at (the NMPC's reference, 0.8 of the top speed) plus 5 s.
    planner : {"global", "local"}, optional
        Pushes and repositionings tracked by the NMPC (default), or the paper's local
        NMPC alone (module docs).
    workspace : array_like, shape (4,), optional
        ``(x_min, x_max, y_min, y_max)`` the global plan keeps the robot's footprint and
        the box in (default
        :data:`motioncone.cases.PAPER_WORKSPACE`).
    robot : motioncone.cases.Robot, optional
        The robot (its body behind the bumper, its name in the report; default the
        Husky, :data:`motioncone.cases.HUSKY_BODY`).
    plant : {"sim", "mujoco", "drake"} or Plant, optional
        What runs the delivery (default ``"sim"``, the quasi-static simulator with the
        robot's body; ``"mujoco"``: one MuJoCo scene for the whole delivery, extra
        ``mujoco``; ``"drake"``: the same in Drake, extra ``drake``; or any
        :class:`~motioncone.planning.plants.Plant`).
    friction_range : (float, float), optional
        The bumper's friction angle is only known to lie in ``(lo, hi)`` radians: the
        planner and the NMPC hold the robust bounds over it (:func:`delivery_bounds`).
        Default: the push's friction is trusted.
    floor_friction : float, optional
        The floor's friction coefficient: the bounds are a steady turn's at ``speed``
        (:func:`delivery_bounds`). Default: quasi-static bounds with ``plant="sim"``
        (the simulator has no inertia); with ``plant="mujoco"`` or ``"drake"`` the
        engine's floor friction (0.5), so the box's centripetal inertia is planned for.
    speed : float, optional
        The robot's top speed while pushing, m/s (default
        :class:`~motioncone.planning.limits.RobotLimits`' 0.5): the NMPC's speed limit,
        and with ``floor_friction`` the speed of the steady-turn bounds.
    noise : motioncone.planning.plants.Noise, optional
        Measurement noise on the robot's and the box's poses, latency and actuation
        noise (:class:`~motioncone.planning.plants.RealWorld`, seeded by ``seed``),
        round every controller of the run (default none).
    true_push : motioncone.planning.plants.TruePush, optional
        How the true push differs from the planner's: friction, the box's offset along
        the bumper at the start, limit surface (default none).
    replan : bool, optional
        Plan again from the measured world when the box leaves the plan (default True;
        :func:`~motioncone.planning.execute.execute_plan`).
    goal_symmetry : {None, "pi", "half_pi"}, optional
        A goal pose's heading holds modulo this symmetry of the box (global planner).
    plan_margin : float, optional
        Global planner: plan with every face's bounds shrunk by this fraction of their
        half-width (:meth:`~motioncone.CurvatureBounds.shrunk`, in ``[0, 1)``), while
        the trackers hold the full bounds, so that a push planned at its bound leaves
        the tracker room to correct (default
        :data:`~motioncone.planning.run.DEFAULT_PLAN_MARGIN`, 0.1, for the global
        planner; 0 plans at the full bounds, as the paper's planner does; the local NMPC
        has no plan: 0). The report's ``bounds`` are the full ones.
    progress : callable, optional
        Called at every control instant with the fraction of the run done, in
        ``[0, 1]`` (1 when the box is delivered).
    seed : int, optional
        The seed of the noise (default 0): a run is reproduced by it.

    Returns
    -------
    PushRun
        Its :attr:`~PushRun.status` and ``success``, the trajectories in W and the
        report: ``status`` (its value), ``success`` (the box within 0.1 m of the goal:
        for ``"local"`` at any moment of the run, for ``"global"`` at its end, the last
        phase delivered within 3 cm of the plan's end), ``time`` (s, NaN if not
        delivered: ``"local"`` the first moment within 0.1 m; ``"global"`` every step
        as the plant ran it), ``distance`` (robot, m), ``final_distance`` (m),
        ``max_constraint_violation`` (of ``k_min v <= omega <= k_max v`` by the driven
        commands while the box touched, against the true push's quasi-static bounds;
        ``"global"``: of each face, with the box where it sat on the bumper; the steps'
        own ``max_violation``, :class:`~motioncone.planning.StepResult`, are against the
        planner's push),
        ``max_slide`` (m), ``solver_failures``, ``solve_time_median`` (s), ``planner``,
        ``plant`` (its name), ``robot``, ``bounds`` (``{"k_min", "k_max"}``, 1/m, of face
        0 as the trackers held them; the planner's are shrunk by ``plan_margin``),
        ``replans`` (plans made again from the measured world), ``pushes_carried_on``
        (pushes cut short that no new plan replaced, carried on to their path's end),
        ``phases_path_tracked`` (push phases tracked by the path's tracker because the
        NMPC's obstacle model refuses their path, :class:`NMPCPhaseTracking`; the three
        0 for a local run), ``plan_margin``, ``goal_heading_error`` (rad, of a goal
        pose, modulo ``goal_symmetry``; else ``None``: a goal pose is delivered only within
        :data:`~motioncone.planning.world.GOAL_HEADING_TOL`, 5 deg, of its heading),
        ``blocked_steps`` (steps of the plant the robot's body undid: nothing moved
        over them, though their mode may read ``stick``);
        a local run adds ``min_robot_clearance`` and ``min_box_clearance`` (m, the
        smallest signed distance of the NMPC's robot disc and box disc from an obstacle
        over the run, negative where a disc overlapped one; ``None`` without obstacles)
        and ``clearance_violations`` (the states where one did: the NMPC's obstacle
        constraint is conservative, :mod:`~motioncone.planning.mpc`, but its first
        state is the measured one and is not constrained);
        a global run adds ``plan_status`` (the planner's
        :attr:`~motioncone.planning.PushPlan.status`, e.g.
        ``"start_outside_workspace"`` when the robot's footprint or the box does not fit
        there, or ``"delivered_at_start"``), ``planning_time`` (s), ``repositionings``,
        ``faces`` (pushed, in order), ``touched_box`` (the robot's footprint while
        repositioning) and ``in_workspace`` (both ``None`` when no plan was found),
        ``repositionings_not_replanned`` (driven as planned because no way round the box
        where it really lay was found: :attr:`StepResult.replanned
        <motioncone.planning.StepResult.replanned>`).

    Raises
    ------
    ValueError
        For a bad push, start, goal, obstacle, duration, planner, workspace, plant,
        friction range, floor friction, speed, noise, true push or seed.
    ImportError
        Without the ``plan`` extra (CasADi), or the ``mujoco`` or ``drake`` extra for
        that plant.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH, PAPER_START
    >>> run = run_push(PAPER_PUSH, PAPER_START, [0, 0])  # doctest: +SKIP
    >>> str(run.status), run.report["repositionings"]  # doctest: +SKIP
    ('delivered', 1)
    """
    one_push(push)
    s, g, obs, dur = _inputs(start, goal, obstacles, duration)
    if speed is not None:
        speed = as_scalar("speed", speed, lower=0.0, strict=True, meaning="m/s")
    if not isinstance(planner, str) or planner not in PLANNERS:
        raise ValueError(f"planner must be one of {PLANNERS}, got {planner!r}")
    if plan_margin is None:
        plan_margin = DEFAULT_PLAN_MARGIN if planner == "global" else 0.0
    if isinstance(plan_margin, (bool, np.bool_)):
        raise ValueError(f"plan_margin must be a fraction in [0, 1), got {plan_margin!r}")
    margin = as_scalar("plan_margin", plan_margin, lower=0.0, meaning="a fraction in [0, 1)")
    if margin >= 1.0:
        raise ValueError(f"plan_margin must be a fraction in [0, 1), got {plan_margin!r}")
    if margin > 0.0 and planner == "local":
        raise ValueError(f"plan_margin needs the global planner (the local NMPC has no "
                         f"plan), got plan_margin={plan_margin!r} with planner='local'")
    if robot is not None and not isinstance(robot, Robot):
        raise ValueError(f"robot must be a motioncone.cases.Robot (e.g. HUSKY, BOXER), got "
                         f"{robot!r}")
    if progress is not None and not callable(progress):
        raise ValueError(f"progress must be callable (it is called with the fraction done), "
                         f"got {progress!r}")
    if not isinstance(replan, (bool, np.bool_)):
        raise ValueError(f"replan must be True or False, got {replan!r}")
    setting = _setting(push, s, robot=robot, plant=plant, friction_range=friction_range,
                       floor_friction=floor_friction, speed=speed, noise=noise,
                       true_push=true_push, seed=seed)
    setting = replace(setting, plan_margin=margin)
    true = push if true_push is None else true_push.apply(push)
    if planner == "local":
        if g.shape != (2,):
            raise ValueError(f"goal must have shape (2,) for the local planner (it takes no "
                             f"heading), got {g.shape}")
        if goal_symmetry is not None:
            raise ValueError(f"goal_symmetry needs the global planner, got "
                             f"goal_symmetry={goal_symmetry!r} with planner='local'")
        if not np.array_equal(np.asarray(workspace, float), np.asarray(PAPER_WORKSPACE)):
            raise ValueError(f"workspace needs the global planner (the local NMPC keeps to "
                             f"no workspace), got workspace={workspace!r} with "
                             f"planner='local'")
        if steering_limits(setting.reported) is None:  # nothing to steer with: an answer
            return _completed(_still(Status.UNSTEERABLE, s, g, obs, push, None, "local",
                                     {"planner": "local", "plan_status": Status.UNSTEERABLE,
                                      "planning_time": 0.0}), g, setting, goal_symmetry)
        run = _run_local(g, obs, dur, push, progress, setting, true)
    else:
        run = _run_global(s, g, obs, push, as_workspace(workspace), progress, setting, replan,
                          goal_symmetry, true, robot)
    return _completed(run, g, setting, goal_symmetry)


def _completed(run: PushRun, g: FloatArray, setting: _Setting,
               goal_symmetry: str | None) -> PushRun:
    """The run with the report's keys every run has: plant, robot, bounds, heading error.

    A goal pose's heading is held to by the execution (``PlanExecution.status``): only
    global runs take one.
    """
    from .world import heading_error

    report = dict(run.report)
    report.setdefault("replans", 0)  # counts a run did not set (no plan, local) are 0
    report.setdefault("pushes_carried_on", 0)
    report.setdefault("phases_path_tracked", 0)
    report["plan_margin"] = setting.plan_margin
    report.setdefault("blocked_steps", int(np.sum(run.trajectory.blocked)))
    heading = None
    if g.shape == (3,):
        heading = float(heading_error(run.object_W[-1, 2], float(g[2]), goal_symmetry))
    report.update(plant=str(getattr(setting.plant, "name", type(setting.plant).__name__)),
                  robot=setting.robot,
                  bounds={"k_min": float(setting.reported.k_min),
                          "k_max": float(setting.reported.k_max)},
                  goal_heading_error=heading)
    return replace(run, report=report, goal=g[:2].copy())


def _report(*values: Any, **extra: Any) -> dict[str, Any]:
    """The report: the :data:`REPORT_KEYS` in order, then the planner's own keys."""
    return dict(zip(REPORT_KEYS, values, strict=True), **extra)


def _run_local(g: FloatArray, obs: list[Any], dur: float, push: PushConfiguration,
               progress: Callable[[float], None] | None, setting: _Setting,
               true: PushConfiguration) -> PushRun:
    """The paper's local NMPC alone, pulled by the goal, on the plant."""
    from motioncone.planning.closed_loop import MPCController, push_metrics
    from motioncone.planning.mpc import StablePushingMPC

    mpc = StablePushingMPC(push, obstacles=obs, floor_friction=setting.floor_friction,
                           bounds=None if setting.bounds is None else setting.bounds[0],
                           limits=setting.limits)
    ctrl = MPCController(mpc, g, period=CONTROL_PERIOD,  # the plant runs in W
                         stop_tolerance=LOCAL_STOP_TOLERANCE)
    inner = ctrl if setting.world is None else setting.world.wrap(ctrl)
    tr = setting.plant.run(push, setting.start, _Watch(inner, dur, progress), duration=dur,
                           control_period=CONTROL_PERIOD)
    row = push_metrics(tr, g, bounds=compute_curvature_bounds(true), records=ctrl.records,
                       obstacles=obs, radii=mpc.problem.radii)[0]
    status = Status.DELIVERED if row["success"] else Status.NOT_DELIVERED
    if row["success"] and row["time"] == 0.0:  # within the tolerance before anything moved
        status = Status.DELIVERED_AT_START
    report = _report(status, status.success, row["time"], row["distance"],
                     row["final_distance"], row["max_violation"], row["max_slide"],
                     row["failures"], row["solve_time_median"], planner="local",
                     **{k: row.get(k) for k in CLEARANCE_KEYS},
                     clearance_violations=row.get("clearance_violations", 0))
    return PushRun(status, report, tr, g, tuple(obs), push)


class _Stopped:
    """A controller that stops the simulation at once (a phase with nothing to push)."""

    def __call__(self, state: SimState) -> Command:
        return Command(0.0, 0.0, True)


#: Metres between the samples of a phase's path checked against the NMPC's obstacle model.
PATH_CHECK_STEP = 0.02
#: m/s: the path tracker's speed on a phase the NMPC's obstacle model refuses.
TRACKING_SPEED = 0.5


class NMPCPhaseTracking:
    """Per push phase of a plan, the NMPC of the face's push tracking the phase's path.

    The ``controller`` of :func:`~motioncone.planning.execute.execute_plan`: called with
    a phase and its face's push, it builds a
    :class:`~motioncone.planning.StablePushingMPC` of that push (the obstacles in its
    constraints) and an :class:`~motioncone.planning.MPCController` tracking the
    phase's box path (delivery within :data:`PHASE_TOLERANCE` of the phase's end), and
    stops the phase's simulation once the box is delivered. The NMPC keeps the robot's
    footprint and the box's rectangle, each covered by discs, clear of the obstacles; a
    phase's controller has the ``speed`` its reference runs at, so a phase may take its
    length at that speed (plus :data:`~motioncone.planning.execute.SLACK`).

    The discs reach up to :data:`~motioncone.planning.mpc.COVER_EXCESS` outside the
    rectangles, and the planner's exact test lets a path pass closer: a phase whose path
    (sampled every :data:`PATH_CHECK_STEP`) the NMPC's obstacle constraint would refuse
    (:meth:`~motioncone.planning.StablePushingMPC.obstacle_levels` below 1) is tracked
    instead by :func:`~motioncone.planning.execute.path_tracking_controller` at
    :data:`TRACKING_SPEED` or the robot's top speed if lower (counted in
    :attr:`path_tracked`), holding the NMPC's bounds: the NMPC would stall there.

    Parameters
    ----------
    plan : PushPlan
        The plan being run (to place a phase in the progress).
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        Known obstacles; the NMPC holds a convex polygon as its least-area enclosing
        ellipse (:func:`~motioncone.planning.mpc.enclosing_ellipse`, conservative), and a
        phase planned nearer the polygon than that ellipse is path-tracked (above).
    progress : callable, optional
        Called with the fraction of the plan done, as in :func:`run_push`.
    robot : optional
        The robot whose footprint the NMPC keeps clear of the obstacles, with the box's
        rectangle, each covered by discs (the ``robot`` of
        :func:`~motioncone.planning.world.footprint_of`; default the Husky's body).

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
                 progress: Callable[[float], None] | None = None, *,
                 bounds: Any = None, floor_friction: float | None = None,
                 world: Any = None, limits: RobotLimits | None = None,
                 robot: Any = None) -> None:
        self.plan, self.obstacles, self.progress = plan, list(obstacles), progress
        self.robot = robot
        self.bounds, self.floor_friction, self.world = bounds, floor_friction, world
        self.limits = limits
        self.controllers: list[Any] = []
        #: Phases tracked by the path's tracker, not the NMPC (their path nearer an
        #: obstacle than the NMPC's covering discs allow).
        self.path_tracked = 0

    def __call__(self, phase: Any, push: PushConfiguration) -> _Watch | _Stopped:
        """The simulator's controller of one push phase (a new NMPC of its face's push)."""
        from motioncone.planning.closed_loop import MPCController
        from motioncone.planning.mpc import StablePushingMPC
        from motioncone.planning.world import footprint_of

        if phase.length <= 0.0:  # nothing to push: stop at once
            return _Stopped()
        mpc = StablePushingMPC(
            push, obstacles=self.obstacles, floor_friction=self.floor_friction,
            footprint=footprint_of(push, self.robot),
            bounds=None if self.bounds is None else self.bounds[phase.face],
            limits=self.limits)
        n = len(self.plan.steps)
        i = next((j for j, st in enumerate(self.plan.steps) if st is phase), None)
        share = (0.0, 1.0) if i is None else (i / n, (i + 1) / n)  # a phase planned again
        ctrl: Any
        if float(mpc.obstacle_levels(phase.path.sample(PATH_CHECK_STEP)).min()) < 1.0:
            # the plan passes nearer an obstacle than the NMPC's discs allow: it would
            # stall; the path's tracker holds the plan (exactly clear of the obstacles)
            from motioncone.planning.execute import path_tracking_controller
            from motioncone.planning.paths import curvature_limits

            self.path_tracked += 1
            speed = min(TRACKING_SPEED, float(mpc.limits.v_max))  # within the run's cap
            # the plan's turns are within them (curvature_limits: the error of none)
            held = steering_limits(mpc.bounds) or curvature_limits(mpc.bounds)
            ctrl = path_tracking_controller(phase.path, held,
                                            speed=speed, period=CONTROL_PERIOD, push=push)
        else:
            ctrl = MPCController(mpc, phase.box_pose[:2], reference=phase.path,
                                 tolerance=PHASE_TOLERANCE, period=CONTROL_PERIOD)
            self.controllers.append(ctrl)
            speed = float(ctrl.reference_speed)  # its reference runs ahead of the box at it
        inner = ctrl if self.world is None else self.world.wrap(ctrl)
        return _Watch(inner, phase.length / speed, self.progress, share, speed)

    def solver_stats(self) -> tuple[int, float]:
        """Failures and the median solve time over every phase."""
        times = [t for c in self.controllers for r in c.records for t in r.solve_times]
        fails = sum(r.failures for c in self.controllers for r in c.records)
        return fails, float(np.median(times)) if times else float("nan")


def _run_global(s: FloatArray, g: FloatArray, obs: list[Any], push: PushConfiguration,
                ws: tuple[float, float, float, float],
                progress: Callable[[float], None] | None, setting: _Setting, replan: bool,
                goal_symmetry: str | None, true: PushConfiguration, robot: Any) -> PushRun:
    """Plan pushes and repositionings, run the plan with the NMPC tracking each push."""
    from motioncone.planning.execute import execute_plan
    from motioncone.planning.reposition import PushPhase, box_from_robot, plan_repositioning_push

    box0 = box_from_robot(s, 0, (float(push.d_ro), float(push.y_o)))
    left = float(np.hypot(*(box0[:2] - g[:2])))
    options: dict[str, Any] = {}
    if setting.plan_margin > 0.0:  # plan inside the bounds the trackers hold
        from motioncone.planning.reposition import face_pushes

        held = setting.bounds or tuple(planning_bounds(p) for p in face_pushes(push))
        options["bounds"] = [tuple(float(k) for k in b.shrunk(setting.plan_margin))
                             if steering_limits(b) is not None else b  # unsteerable: as is
                             for b in held]
    elif setting.bounds is not None:
        options["bounds"] = list(setting.bounds)
    if goal_symmetry is not None and g.shape == (3,):  # a position has no heading
        options["goal_symmetry"] = goal_symmetry
    if robot is not None:  # its footprint for the planner's collision tests
        options["robot"] = robot
    if left < TOLERANCE and g.shape == (2,):  # delivered before anything moves
        plan, status = None, Status.DELIVERED_AT_START
        base: dict[str, Any] = {"planner": "global", "plan_status": status,
                                "planning_time": 0.0}
    else:
        plan = plan_repositioning_push(push, s, g, workspace=ws, obstacles=obs, **options)
        status = plan.status
        base = {"planner": "global", "plan_status": status,
                "planning_time": plan.planning_time}
    if plan is None or not plan.success:
        return _still(status, s, g, obs, push, ws, "global", base)
    tracking = NMPCPhaseTracking(plan, obs, progress, bounds=setting.bounds,
                                 floor_friction=setting.floor_friction, world=setting.world,
                                 limits=setting.limits, robot=robot)
    run = execute_plan(push, plan, controller=tracking, workspace=ws, obstacles=obs,
                       control_period=CONTROL_PERIOD, start=setting.start,
                       plant=setting.plant, body=setting.body, replan=replan,
                       planner_options=options or None)
    fails, median = tracking.solver_stats()
    report = _report(
        run.status, run.success, run.time if run.success else float("nan"), run.distance,
        run.final_distance, run.max_violation if true is push else _true_violation(run, true),
        run.max_slide, fails, median, **base,
        repositionings=len(plan.repositionings),
        faces=[int(st.face) for st in plan.steps if isinstance(st, PushPhase)],
        touched_box=run.touched, in_workspace=run.in_workspace,
        repositionings_not_replanned=sum(not st.replanned for st in run.steps),
        replans=run.replans, pushes_carried_on=sum(st.resumed for st in run.steps),
        phases_path_tracked=tracking.path_tracked)
    if progress is not None:
        progress(1.0)
    return _stitched(run.status, report, run, g, obs, push, ws)


def _still(status: Status, s: FloatArray, g: FloatArray, obs: list[Any],
           push: PushConfiguration, ws: tuple[float, float, float, float] | None,
           planner: str, base: dict[str, Any]) -> PushRun:
    """The run of a delivery where nothing moved: delivered at the start, or not begun.

    ``base``: the planner's keys of the report (its ``plan_status`` and planning time).
    """
    from motioncone.planning.closed_loop import driven_trajectory
    from motioncone.planning.reposition import box_from_robot

    box0 = box_from_robot(s, 0, (float(push.d_ro), float(push.y_o)))
    done = status.success
    report = _report(status, done, 0.0 if done else float("nan"), 0.0,
                     float(np.hypot(*(box0[:2] - g[:2]))), 0.0, 0.0, 0, float("nan"), **base,
                     repositionings=0, faces=[],
                     touched_box=False if done else None,  # None: no plan ran
                     in_workspace=None, repositionings_not_replanned=0, replans=0)
    still = driven_trajectory(np.zeros(1), s[None], box0, 0,
                              SimState.flush(push, robot_W=s[None]), contact=2)
    return PushRun(status, report, still, g, tuple(obs), push, planner, (("push", 0),), ws)


def _true_violation(run: Any, true: PushConfiguration) -> float:
    """The largest sticking violation of a plan's pushes against the true push's bounds.

    Each push step's driven commands while the box touched, against the true push of
    its face with the box where it sat (:func:`~motioncone.planning.execute.seat_bounds`),
    as a :class:`~motioncone.planning.StepResult`'s ``max_violation`` measures them
    against the planner's.
    """
    from motioncone.planning.execute import seat_metrics
    from motioncone.planning.reposition import face_pushes

    faces = face_pushes(true)
    return max((float(seat_metrics(faces[st.face], st.trajectory)["max_violation"])
                for st in run.steps if st.kind == "push"), default=0.0)


def _stitched(status: Status, report: dict[str, Any], run: Any, g: FloatArray,
              obs: list[Any], push: PushConfiguration, ws: tuple[float, ...]) -> PushRun:
    """The run of a plan: its steps on one time line, and what each step was."""
    segments = tuple((str(st.kind), int(st.face)) for st in run.steps)
    return PushRun(status, report, run.trajectory, g, tuple(obs), push, "global", segments,
                   ws, run.plans[0] if run.plans else None)
