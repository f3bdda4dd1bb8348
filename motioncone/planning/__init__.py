"""Planning: the paper's stable-pushing NMPC, a reactive baseline, closed loops (extra: plan).

* :mod:`~motioncone.planning.world`: :class:`EllipticalObstacle` and
  :class:`~motioncone.planning.world.PolygonalObstacle`, the workspace, the robot's
  footprint and the box as rectangles and which of their poses are free (NumPy only);
* :mod:`~motioncone.planning.collision`: the exact tests of rectangles against
  ellipses, convex polygons and the workspace's walls (NumPy only);
* :mod:`~motioncone.planning.limits`: :class:`RobotLimits` and :func:`planning_bounds`
  (NumPy only);
* :mod:`~motioncone.planning.mpc`: :class:`StablePushingMPC` (CasADi, imported on
  first use: ``pip install "motioncone[plan]"``);
* :mod:`~motioncone.planning.baseline`: the reactive pushing baseline (NumPy only);
* :mod:`~motioncone.planning.ltv_mpc`: :class:`LTVPushingMPC`, the LTV MPC baseline with
  the contact forces as decision variables (CasADi, on first use);
* :mod:`~motioncone.planning.closed_loop`: controllers for
  :func:`motioncone.sim.simulate_push` and the metrics of a run;
* :mod:`~motioncone.planning.paths`: shortest forward stable-pushing paths (Dubins paths
  with the two turn radii of the bounds), :class:`PushPath` (NumPy and SciPy only);
* :mod:`~motioncone.planning.search`: :func:`plan_push_path`, a hybrid A* around
  elliptical and convex polygonal obstacles in a rectangular workspace (NumPy and SciPy
  only);
* :mod:`~motioncone.planning.reposition`: :func:`plan_repositioning_push`, plans that push
  the box from several faces with repositionings round it (NumPy and SciPy only);
* :mod:`~motioncone.planning.execute`: :func:`execute_plan`, such a plan run in
  :mod:`motioncone.sim` phase by phase;
* :mod:`~motioncone.planning.run`: :func:`run_push`, one closed-loop push of a box to
  a goal (what ``motioncone push`` runs).

Every function here that takes a push takes it first, as a
:class:`~motioncone.PushConfiguration`; every search, plan and run reports a
:class:`~motioncone.outcome.Status` and ``success``; every controller is called with a
:class:`~motioncone.sim.SimState` and returns a :class:`~motioncone.sim.Command`.

``import motioncone.planning`` needs only NumPy: CasADi is imported when an MPC is built.
"""

from __future__ import annotations

from motioncone.planning.baseline import ReactivePushController, ReactiveRun, reactive_push
from motioncone.planning.closed_loop import (
    MPCController,
    PlanRecord,
    ReferencePath,
    push_metrics,
    to_task_frame,
)
from motioncone.planning.execute import (
    PlanExecution,
    StepResult,
    execute_plan,
    path_tracking_controller,
)
from motioncone.planning.limits import RobotLimits, planning_bounds
from motioncone.planning.ltv_mpc import LTVController, LTVPushingMPC, LTVSolution
from motioncone.planning.mpc import MPCSolution, StablePushingMPC, import_casadi
from motioncone.planning.paths import (
    PathSegment,
    PushPath,
    curvature_limits,
    shortest_path_to_point,
    shortest_path_to_pose,
    shortest_push_path,
)
from motioncone.planning.reposition import (
    PushPhase,
    PushPlan,
    Repositioning,
    face_pushes,
    plan_repositioning_push,
    repositioning_path,
)
from motioncone.planning.run import NMPCPhaseTracking, PushRun, run_push
from motioncone.planning.search import PathSearchResult, plan_push_path
from motioncone.planning.world import EllipticalObstacle

__all__ = [
    "EllipticalObstacle",
    "LTVController",
    "LTVPushingMPC",
    "LTVSolution",
    "MPCController",
    "MPCSolution",
    "NMPCPhaseTracking",
    "PathSearchResult",
    "PathSegment",
    "PlanExecution",
    "PlanRecord",
    "PushPath",
    "PushPhase",
    "PushPlan",
    "PushRun",
    "ReactivePushController",
    "ReactiveRun",
    "ReferencePath",
    "Repositioning",
    "RobotLimits",
    "StablePushingMPC",
    "StepResult",
    "curvature_limits",
    "execute_plan",
    "face_pushes",
    "import_casadi",
    "path_tracking_controller",
    "plan_push_path",
    "plan_repositioning_push",
    "planning_bounds",
    "push_metrics",
    "reactive_push",
    "repositioning_path",
    "run_push",
    "shortest_path_to_point",
    "shortest_path_to_pose",
    "shortest_push_path",
    "to_task_frame",
]
