"""The paper's cases, written once: its push, robot, start, goals and workspace.

What the paper's experiments use (the Husky with a flat 0.67 m bumper pushing a 0.32 x
0.48 m box at a friction angle of 12 degrees, from ``(-2, 1)`` facing +x to six goals
inside a motion-capture area) is defined here and nowhere else; the command line's
defaults, the examples, the benchmarks and the tests take it from here.

Examples
--------
>>> from motioncone import compute_curvature_bounds
>>> round(float(compute_curvature_bounds(PAPER_PUSH).k_max), 5)
0.32206
>>> len(PAPER_GOALS), PAPER_START
(6, (-2.0, 1.0, 0.0))
"""

from __future__ import annotations

import math

from .push import PushConfiguration
from .sim.body import RobotBody

__all__ = [
    "HUSKY_BODY",
    "PAPER_FRICTION_ANGLE",
    "PAPER_GOALS",
    "PAPER_MU",
    "PAPER_PUSH",
    "PAPER_START",
    "PAPER_WORKSPACE",
]

#: The friction cone's half-angle between bumper and box in the paper, degrees.
PAPER_FRICTION_ANGLE = 12.0
#: Its Coulomb coefficient, ``tan(12 deg)``.
PAPER_MU = math.tan(math.radians(PAPER_FRICTION_ANGLE))
#: The paper's push: friction angle 12 deg, the box's centre of friction d_ro = 0.66 m ahead
#: of the wheel axis, the 0.32 x 0.48 m box, a bumper as wide as the Husky (0.67 m).
PAPER_PUSH = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48, bumper=(-0.335, 0.335))
#: The robot's footprint behind the bumper line in the paper (a Husky): 0.985 m deep,
#: 0.67 m wide.
HUSKY_BODY = RobotBody.rectangle(0.985, 0.67)
#: The robot's start in W, ``(x, y, theta)``: metres, radians (facing +x).
PAPER_START = (-2.0, 1.0, 0.0)
#: The six goals of the box's centre in W, metres (the paper's Fig. 6 and Table I).
PAPER_GOALS = ((2.0, 1.0), (2.0, 0.0), (2.0, -1.0), (0.0, 1.0), (0.0, 0.0), (0.0, -1.0))
#: The paper's workspace (its motion-capture area), ``(x_min, x_max, y_min, y_max)`` in W,
#: metres: the 4 m square about the start and the goals with a 1 m margin.
PAPER_WORKSPACE = (-3.0, 3.0, -3.0, 3.0)
