"""Quasi-static simulation of a differential-drive robot pushing a box with a flat bumper.

The state is the object's pose relative to the robot -- its centre of friction
``(x, y)`` in R and its relative yaw -- and the robot's pose in the world; the input is
the robot command ``(v, omega)``. Every step resolves the contact mode under
quasi-static mechanics, with Coulomb friction at the bumper and the ellipsoidal limit
surface (a linear system per mode) or an exact one (root finding per mode).

The package reads in three layers:

* :mod:`~motioncone.sim.contact_geometry`: SE(2) steps, and where the box touches the
  bumper (the contact segment or point, its normal, the gap);
* :mod:`~motioncone.sim.modes` (with :mod:`~motioncone.sim.mode_solvers`): one
  function per mode family (stick, slide, pivot, pivot-slide, separation) and the total
  choice among them;
* :mod:`~motioncone.sim.integrator`: :func:`simulate_push`, :class:`PushTrajectory`,
  :func:`slide_after_arc` and :func:`pursuit_controller`;
* :mod:`~motioncone.sim.state`: :class:`SimState`, what a simulation starts from and
  ends in (world poses, the pushed face, contact, mode, time), and
  :class:`SimulationError`;
* :mod:`~motioncone.sim.controller`: the closed-loop protocol (a control period with
  a zero-order hold, the state given, a stop), :class:`Command`;
* :mod:`~motioncone.sim.body`: :class:`RobotBody`, the robot's footprint behind the
  bumper, which the box does not pass through.

Everything is batched: a batch of configurations advances in lockstep, with no Python
loop over configurations (one loop over time steps).
"""

from __future__ import annotations

from .body import RobotBody
from .controller import Command
from .integrator import PushTrajectory, pursuit_controller, simulate_push, slide_after_arc
from .modes import MODES
from .state import SimState, SimulationError

__all__ = [
    "MODES",
    "Command",
    "PushTrajectory",
    "RobotBody",
    "SimState",
    "SimulationError",
    "pursuit_controller",
    "simulate_push",
    "slide_after_arc",
]
