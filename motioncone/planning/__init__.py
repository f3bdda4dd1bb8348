"""Planning: the paper's stable-pushing NMPC, a reactive baseline, closed loops (extra: plan).

* :mod:`~motioncone.planning.mpc`: :class:`StablePushingMPC` (CasADi, imported on
  first use: ``pip install "motioncone[plan]"``), its obstacles and limits;
* :mod:`~motioncone.planning.baseline`: the reactive pushing baseline (NumPy only);
* :mod:`~motioncone.planning.closed_loop`: controllers for
  :func:`motioncone.sim.simulate_push` and the metrics of a run.

``import motioncone.planning`` needs only NumPy: CasADi is imported when an MPC is built.
"""

from __future__ import annotations

from motioncone.planning.baseline import ReactivePushController
from motioncone.planning.closed_loop import MPCController, PlanRecord, push_metrics, to_task_frame
from motioncone.planning.mpc import (
    EllipticalObstacle,
    MPCSolution,
    RobotLimits,
    StablePushingMPC,
    import_casadi,
    planning_bounds,
)

__all__ = [
    "EllipticalObstacle",
    "MPCController",
    "MPCSolution",
    "PlanRecord",
    "ReactivePushController",
    "RobotLimits",
    "StablePushingMPC",
    "import_casadi",
    "planning_bounds",
    "push_metrics",
    "to_task_frame",
]
