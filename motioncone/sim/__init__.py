"""Quasi-static simulation of a differential-drive robot pushing a box with a flat bumper.

The state is the object's pose relative to the robot -- its centre of friction
``(x, y)`` in R and its relative yaw -- and the robot's pose in the world; the input is
the robot command ``(v, omega)``. Every step resolves the contact mode under
quasi-static mechanics, with Coulomb friction at the bumper and the ellipsoidal limit
surface (a linear system per mode) or an exact one (root finding per mode).

The package reads in layers:

* :mod:`~motioncone.sim.contact_geometry`: SE(2) steps, and where the box touches the
  bumper (the contact segment or point, its normal, the gap);
* :mod:`~motioncone.sim.modes` (with :mod:`~motioncone.sim.mode_solvers`): one
  function per mode family (stick, slide, pivot, pivot-slide, separation) and the total
  choice among them;
* :mod:`~motioncone.sim.model`: the push's arrays, broadcast and flattened, and its mode
  solver (asked of the limit surface's protocol);
* :mod:`~motioncone.sim.integrator`: :func:`simulate_push`, the stepping and the
  closed-loop schedule;
* :mod:`~motioncone.sim.trajectory`: :class:`PushTrajectory`, the one trajectory type
  (also the engine's), with ``plot``, ``save`` and ``concatenate``;
* :mod:`~motioncone.sim.state`: :class:`SimState`, what a simulation starts from and
  ends in (world poses, the pushed face, contact, mode, time), and
  :class:`SimulationError`;
* :mod:`~motioncone.sim.controller`: the one controller protocol, :class:`Controller`
  (``controller(state) -> Command``), :class:`Command` ``(v, omega, stop)``, and the
  schedule (a control period with a zero-order hold);
* :mod:`~motioncone.sim.pursuit`: :func:`pursuit_controller`, a controller;
* :mod:`~motioncone.sim.arc`: :func:`slide_after_arc`, the paper's sensitivity
  experiment;
* :mod:`~motioncone.sim.body`: :class:`RobotBody`, the robot's footprint behind the
  bumper, which the box does not pass through.

Everything is batched: a batch of configurations advances in lockstep, with no Python
loop over configurations (one loop over time steps).
"""

from __future__ import annotations

from .arc import slide_after_arc
from .body import RobotBody
from .controller import Command, Controller
from .integrator import simulate_push
from .modes import MODES
from .pursuit import pursuit_controller
from .state import SimState, SimulationError
from .trajectory import PushTrajectory

__all__ = [
    "MODES",
    "Command",
    "Controller",
    "PushTrajectory",
    "RobotBody",
    "SimState",
    "SimulationError",
    "pursuit_controller",
    "simulate_push",
    "slide_after_arc",
]
