"""The turns the paper's goals need: e and f inside the box's least turning circle, c not.

The box rides ``d_ro`` ahead of the wheel axis. On a robot arc of radius ``R`` about the
centre ``(0, R)`` in the start frame, the box's centre runs on the circle of radius
``sqrt(R^2 + d_ro^2)`` about the same centre, so the arc that carries it through a goal
``(x, y)`` (relative to the start, robot facing +x) has ``R = (x^2 + y^2 - d_ro^2) / (2 y)``.
"""

import numpy as np
import pytest

from motioncone.cases import PAPER_GOALS, PAPER_PUSH, PAPER_START
from motioncone.planning import planning_bounds
from motioncone.planning.paths import advance

D_RO = float(PAPER_PUSH.d_ro)
GOALS = dict(zip("abcdef", PAPER_GOALS, strict=True))


def arc_curvature(goal):
    x, y = goal[0] - PAPER_START[0], goal[1] - PAPER_START[1]
    return 2.0 * y / (x * x + y * y - D_RO * D_RO)


@pytest.mark.parametrize(("name", "k_abs"), [("c", 0.20), ("e", 0.44), ("f", 0.53)])
def test_the_arc_through_a_goal_needs_the_turn_the_docs_give(name, k_abs):
    k = arc_curvature(GOALS[name])
    assert abs(k) == pytest.approx(k_abs, abs=0.005)
    # the library's arc of that curvature carries the box's centre through the goal
    robot = advance(np.array(PAPER_START, float), k, np.linspace(0.0, 2 * np.pi / abs(k), 20001))
    box = robot[:, :2] + D_RO * np.stack([np.cos(robot[:, 2]), np.sin(robot[:, 2])], axis=-1)
    assert np.hypot(*(box - GOALS[name]).T).min() < 1e-3
    # within the sticking bounds for c only: e and f lie inside the least turning circle
    bound = float(planning_bounds(PAPER_PUSH).k_max)
    assert (abs(k) <= bound) == (name == "c")
