"""A plan run in the simulator reports the obstacles and the workspace edges it really hit.

:func:`motioncone.planning.execute.execute_plan` checks what the simulator measured, not
what was planned: ``clear_of_obstacles`` is False as soon as the robot's footprint or the
box overlaps an obstacle at one simulated instant, ``in_workspace`` is False as soon as
either crosses the workspace's edge, and each is reported per step too.

The scene: the paper's push, planned in an empty workspace straight from the robot at
``(-2, 1)`` to the box at ``(2, 1)``; then run with obstacles and workspaces the planner
never saw. Whether a shape truly overlaps an ellipse is decided here by shapely on the
simulated poses (the robot's rectangle from the Husky's published sizes, the box's from
its depth and width, the ellipse as a circumscribed 512-gon), not by the library's
collision test; each scene is built so the answer is clear by centimetres, and scenes
that are clear check that the report is not simply False.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from motioncone.cases import PAPER_PUSH
from motioncone.planning.execute import execute_plan
from motioncone.planning.reposition import plan_repositioning_push
from motioncone.planning.world import EllipticalObstacle
from tests.true_shapes import ellipse_polygon, rectangles

ROOM = (-3.0, 3.0, -3.0, 3.0)
#: The Husky's footprint in R, from its published sizes (not the library's): 0.985 m deep
#: behind the bumper line, 0.67 m wide, the bumper line 0.66 - 0.32 / 2 = 0.50 m ahead of
#: the wheel axis.
ROBOT_CENTRE, ROBOT_HALF = (0.50 - 0.985 / 2, 0.0), (0.985 / 2, 0.67 / 2)
#: The box as seen from its pushed face: 0.32 deep, 0.48 wide.
BOX_HALF = (0.16, 0.24)


@pytest.fixture(scope="module")
def plan():
    return plan_repositioning_push(PAPER_PUSH, (-2.0, 1.0, 0.0), (2.0, 1.0), workspace=ROOM)


def run(plan, **kw):
    kw.setdefault("workspace", ROOM)
    return execute_plan(PAPER_PUSH, plan, **kw)


def shapes(execution):
    """shapely polygons of every simulated robot footprint and box of the run."""
    robot = np.concatenate([np.asarray(s.trajectory.robot_W).reshape(-1, 3)
                            for s in execution.steps if s.trajectory is not None])
    box = np.concatenate([np.asarray(s.trajectory.object_W).reshape(-1, 3)
                          for s in execution.steps if s.trajectory is not None])
    face = np.concatenate([np.asarray(s.trajectory.face).reshape(-1)
                           for s in execution.steps if s.trajectory is not None])
    box_O = box.copy()
    box_O[:, 2] += 0.5 * np.pi * face
    return rectangles(robot, ROBOT_CENTRE, ROBOT_HALF), rectangles(box_O, (0.0, 0.0), BOX_HALF)


def gap(polygons, ellipse):
    """Smallest separation of the polygons from the ellipse, metres (< 0: overlap, by the
    depth of the deepest vertex of the ellipse's 512-gon inside them, roughly)."""
    e = ellipse_polygon(*ellipse)
    hit = shapely.intersects(polygons, e)
    if hit.any():
        depth = shapely.area(shapely.intersection(polygons[hit], e)).max()
        return -float(np.sqrt(depth))
    return float(shapely.distance(polygons, e).min())


# (x, y, a, b, theta) and which shape truly overlaps it: "robot", "box" or neither
SCENES = {
    "beside the robot's way": ((0.0, 1.50, 0.2, 0.2, 0.0), "robot"),
    "past the box's goal": ((2.25, 1.0, 0.15, 0.15, 0.0), "box"),
    "a turned ellipse reaching down": ((-0.5, 2.03, 0.75, 0.1, 0.5 * np.pi), "robot"),
    "a turned ellipse clear above": ((-0.5, 2.4, 0.75, 0.1, 0.5 * np.pi), None),
    "far away": ((0.0, -2.0, 0.3, 0.3, 0.0), None),
}


@pytest.mark.parametrize("name", list(SCENES))
def test_an_obstacle_the_run_hits_is_reported(plan, name):
    ellipse, hit = SCENES[name]
    execution = run(plan, obstacles=[EllipticalObstacle(*ellipse)])
    robot, box = shapes(execution)
    robot_gap, box_gap = gap(robot, ellipse), gap(box, ellipse)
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


# (x_min, x_max, y_min, y_max) and whether robot and box stay inside, by the test's geometry
WORKSPACES = {
    "the planning room": (ROOM, True),
    "the box crosses x_max": ((-3.0, 2.1, -3.0, 3.0), False),
    "the robot crosses y_max": ((-3.0, 3.0, -3.0, 1.3), False),
    "the robot starts past x_min": ((-2.45, 3.0, -3.0, 3.0), False),
    "snug but inside": ((-2.65, 2.35, 0.35, 1.65), True),
}


@pytest.mark.parametrize("name", list(WORKSPACES))
def test_leaving_the_workspace_is_reported(plan, name):
    workspace, stays = WORKSPACES[name]
    execution = run(plan, workspace=workspace)
    x0, x1, y0, y1 = workspace
    margins = []
    for polygons in shapes(execution):
        xy = shapely.get_coordinates(polygons)
        margins.append(min(xy[:, 0].min() - x0, x1 - xy[:, 0].max(), xy[:, 1].min() - y0,
                           y1 - xy[:, 1].max()))
    assert (min(margins) > 0.02) if stays else (min(margins) < -0.02), margins
    assert execution.in_workspace is stays
    assert [s.in_workspace for s in execution.steps] == [stays]
    assert execution.clear_of_obstacles is True
