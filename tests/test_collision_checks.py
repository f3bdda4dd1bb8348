"""A plan run in the simulator reports the obstacles and the workspace edges it really hit.

:func:`motioncone.planning.execute.execute_plan` checks what the simulator measured, not
what was planned: ``clear_of_obstacles`` is False as soon as the robot's disc or the
box's disc overlaps an obstacle at one simulated instant, ``in_workspace`` is False as
soon as either disc crosses the workspace's edge, and each is reported per step too.

The scene: the paper's push, planned in an empty workspace straight from the robot at
``(-2, 1)`` to the box at ``(2, 1)``; then run with obstacles and workspaces the planner
never saw. Whether a disc truly overlaps an ellipse is decided here by plain geometry on
the simulated poses (the distance from each disc's centre to points sampled densely on
the ellipse's boundary, or the centre inside it), not by the library's collision test;
each scene is built so the answer is clear by centimetres, and scenes that are clear
check that the report is not simply False.
"""

from __future__ import annotations

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.planning.execute import execute_plan
from motioncone.planning.reposition import plan_repositioning_push
from motioncone.planning.world import EllipticalObstacle

ROBOT_RADIUS, OBJECT_RADIUS = 0.59, 0.29  # execute_plan's defaults, given explicitly
ROOM = (-3.0, 3.0, -3.0, 3.0)


@pytest.fixture(scope="module")
def plan():
    return plan_repositioning_push(PAPER_PUSH, (-2.0, 1.0, 0.0), (2.0, 1.0), workspace=ROOM)


def run(plan, **kw):
    kw.setdefault("workspace", ROOM)
    return execute_plan(plan=plan, push=PAPER_PUSH, robot_radius=ROBOT_RADIUS,
                        object_radius=OBJECT_RADIUS, **kw)


def discs(execution):
    """Every simulated centre of the robot's disc and of the box's disc, ``(n, 2)`` each."""
    robot = np.concatenate([np.asarray(s.trajectory.robot_W).reshape(-1, 3)
                            for s in execution.steps if s.trajectory is not None])
    box = np.concatenate([np.asarray(s.trajectory.object_W).reshape(-1, 3)
                          for s in execution.steps if s.trajectory is not None])
    return robot[:, :2], box[:, :2]


def boundary(x, y, a, b, theta, n=4000):
    """Points on the ellipse's boundary (a parametric sampling), ``(n, 2)``."""
    s = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    ex, ey = a * np.cos(s), b * np.sin(s)
    c, si = np.cos(theta), np.sin(theta)
    return np.stack([x + c * ex - si * ey, y + si * ex + c * ey], -1)


def inside(points, x, y, a, b, theta):
    c, s = np.cos(theta), np.sin(theta)
    dx, dy = points[:, 0] - x, points[:, 1] - y
    return ((c * dx + s * dy) / a) ** 2 + ((-s * dx + c * dy) / b) ** 2 <= 1.0


def gap(centres, radius, ellipse):
    """Smallest separation of discs at ``centres`` from the ellipse, metres (< 0: overlap)."""
    edge = boundary(*ellipse)
    d = np.min(np.hypot(centres[:, None, 0] - edge[None, :, 0],
                        centres[:, None, 1] - edge[None, :, 1]), axis=1)
    d = np.where(inside(centres, *ellipse), -d, d)
    return float(np.min(d - radius))


# (x, y, a, b, theta) and which disc truly overlaps it: "robot", "box" or neither
SCENES = {
    "beside the robot's way": ((0.0, 1.65, 0.2, 0.2, 0.0), "robot"),
    "past the box's goal": ((2.4, 1.0, 0.15, 0.15, 0.0), "box"),
    "a turned ellipse reaching down": ((-0.5, 2.1, 0.75, 0.1, 0.5 * np.pi), "robot"),
    "a turned ellipse clear above": ((-0.5, 2.4, 0.75, 0.1, 0.5 * np.pi), None),
    "far away": ((0.0, -2.0, 0.3, 0.3, 0.0), None),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_an_obstacle_the_run_hits_is_reported(plan, name):
    ellipse, hit = SCENES[name]
    execution = run(plan, obstacles=[EllipticalObstacle(*ellipse)])
    robot, box = discs(execution)
    robot_gap, box_gap = gap(robot, ROBOT_RADIUS, ellipse), gap(box, OBJECT_RADIUS, ellipse)
    # the scene is what it says, by a margin larger than the sampling's error
    assert (robot_gap < -0.02) == (hit == "robot") and abs(robot_gap) > 0.02, robot_gap
    assert (box_gap < -0.02) == (hit == "box") and abs(box_gap) > 0.02, box_gap
    assert execution.clear_of_obstacles is (hit is None)
    assert [s.clear_of_obstacles for s in execution.steps] == [hit is None]
    assert execution.in_workspace is True
    assert execution.success  # the obstacle is only checked, the push still delivers


def test_every_obstacle_is_checked(plan):
    """One clear and one hit obstacle: the hit is reported whichever comes first."""
    hit, clear = SCENES["past the box's goal"][0], SCENES["far away"][0]
    for order in ((hit, clear), (clear, hit)):
        execution = run(plan, obstacles=[EllipticalObstacle(*e) for e in order])
        assert execution.clear_of_obstacles is False
    assert run(plan, obstacles=[EllipticalObstacle(*clear)] * 2).clear_of_obstacles is True


# (x_min, x_max, y_min, y_max) and whether both discs stay inside, by the test's geometry
WORKSPACES = {
    "the planning room": (ROOM, True),
    "the box crosses x_max": ((-3.0, 2.2, -3.0, 3.0), False),
    "the robot crosses y_max": ((-3.0, 3.0, -3.0, 1.5), False),
    "the robot starts past x_min": ((-2.5, 3.0, -3.0, 3.0), False),
    "snug but inside": ((-2.65, 2.35, 0.35, 1.65), True),
}


@pytest.mark.parametrize("name", list(WORKSPACES))
def test_leaving_the_workspace_is_reported(plan, name):
    workspace, stays = WORKSPACES[name]
    execution = run(plan, workspace=workspace)
    x0, x1, y0, y1 = workspace
    margins = [min(c[:, 0].min() - x0, x1 - c[:, 0].max(), c[:, 1].min() - y0,
                   y1 - c[:, 1].max()) - r
               for c, r in zip(discs(execution), (ROBOT_RADIUS, OBJECT_RADIUS), strict=True)]
    assert (min(margins) > 0.02) if stays else (min(margins) < -0.02), margins
    assert execution.in_workspace is stays
    assert [s.in_workspace for s in execution.steps] == [stays]
    assert execution.clear_of_obstacles is True
