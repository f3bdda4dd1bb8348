"""One closed-loop push of the paper's box to a goal: what ``motioncone push`` runs.

The paper's setup (theta_mu = 12 deg, the box 0.32 x 0.48 m with its centre 0.66 m ahead
of the wheel axis, a 0.67 m bumper), its local NMPC
(:class:`~motioncone.planning.mpc.StablePushingMPC`) at 20 Hz in closed loop with
:func:`motioncone.sim.simulate_push`, and the metrics the simulator measured
(:func:`~motioncone.planning.closed_loop.push_metrics`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from motioncone._checks import as_float_array
from motioncone.bounds import compute_curvature_bounds
from motioncone.push import PushConfiguration
from motioncone.sim import simulate_push

__all__ = ["PAPER_PUSH", "push_to_goal"]

#: The paper's push: friction angle 12 deg, d_ro = 0.66 m, the 0.32 x 0.48 m box, a
#: bumper as wide as the Husky's (0.67 m).
PAPER_PUSH = PushConfiguration(float(np.tan(np.radians(12.0))), 0.66, depth=0.32,
                               width=0.48, bumper=(-0.335, 0.335))

#: Control period of the closed loop, seconds (the paper's 20 Hz).
CONTROL_PERIOD = 0.05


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
    obstacles : sequence of (x, y, a, b, theta), optional
        Elliptical obstacles (centre, semi-axes, orientation).
    duration : float, optional
        Simulated seconds at most (default 30).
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
    from motioncone.planning.closed_loop import MPCController, push_metrics
    from motioncone.planning.mpc import EllipticalObstacle, StablePushingMPC

    s = as_float_array("start", start, meaning="robot start pose (x, y, theta)")
    g = as_float_array("goal", goal, meaning="the box's goal (x, y), metres")
    if s.shape != (3,) or g.shape != (2,):
        raise ValueError(f"start must have shape (3,) and goal shape (2,), got {s.shape} "
                         f"and {g.shape}")
    dur = float(as_float_array("duration", duration, lower=0.0, strict=True,
                               meaning="seconds"))
    obs = [EllipticalObstacle(*map(float, o)) for o in obstacles]
    mpc = StablePushingMPC(push, obstacles=obs)
    ctrl = MPCController(mpc, g, start=s, period=CONTROL_PERIOD)
    tr = simulate_push(push, v=np.zeros(1), duration=dur, dt=CONTROL_PERIOD, controller=ctrl)
    row = push_metrics(tr, g, start=s, bounds=compute_curvature_bounds(push),
                       records=ctrl.records)[0]
    return {
        "success": row["success"], "time": row["time"], "distance": row["distance"],
        "final_distance": row["final_distance"],
        "max_constraint_violation": row["max_violation"], "max_slide": row["max_slide"],
        "solver_failures": row["failures"], "solve_time_median": row["solve_time_median"],
    }
