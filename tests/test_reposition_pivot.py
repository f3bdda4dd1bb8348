"""A repositioning into the gap between the box and a wall: back off, pivot, drive.

The box (the paper's, 0.32 x 0.48 m) stands 1.26 m from the workspace's +x wall; the
Husky pushing its far face (face 2) stands in that gap, and backing straight off that
face to where it may turn in place would take its footprint through the wall. The way in
is a pivot: drive into the gap, turn in place where the turn clears both the wall and
the box, and drive onto the face. Checked here with shapely polygons of the footprint and
the box at every pose (densified to 5 mm and 0.005 rad), not with the planner's tests.
"""

import numpy as np
import pytest
import shapely

from motioncone.cases import PAPER_PUSH
from motioncone.planning.reposition import repositioning_path

from .true_shapes import densified, rectangles

WORKSPACE = (-3.0, 3.0, -3.0, 3.0)
BOX = (1.58, -1.75, 0.0)
#: The Husky's footprint in R (centre, half sizes), 0.985 m behind the bumper line.
ROBOT = ((0.0075, 0.0), (0.4925, 0.335))


@pytest.fixture(scope="module")
def way():
    return repositioning_path(PAPER_PUSH, BOX, 0, 2, workspace=WORKSPACE)


def test_backing_straight_off_the_far_face_would_leave_the_workspace():
    # the robot on face 2 faces -x at x = 1.58 + 0.66; turning in place needs its axis
    # 0.94 m from the box's centre (0.60 m reach + 0.29 m half diagonal + 5 cm)
    axis = np.array([[1.58 + 0.94, -1.75, np.pi]])
    rect = rectangles(axis, *ROBOT)[0]
    assert not shapely.box(-3, -3, 3, 3).contains(rect)


def test_the_way_into_the_gap_ends_on_the_far_face_clear_of_wall_and_box(way):
    assert way is not None
    assert np.allclose(way.poses[-1, :2], [1.58 + 0.66, -1.75], atol=1e-9)
    assert abs(np.cos(way.poses[-1, 2]) + 1) < 1e-9  # facing -x, onto the face
    dense = densified(way.poses)
    robots = rectangles(dense, *ROBOT)
    assert shapely.contains(shapely.box(-3, -3, 3, 3), robots).all()
    box = rectangles(np.array([BOX]), (0.0, 0.0), (0.16, 0.24))[0]
    assert float(shapely.area(shapely.intersection(robots, box)).max()) < 1e-12
    # the robot turns in place inside the gap: somewhere there its axis is beyond the
    # box's far face (x > 1.74) while its heading changes with its position fixed
    d = np.diff(way.poses, axis=0)
    turns = (np.hypot(d[:, 0], d[:, 1]) < 1e-12) & (np.abs(d[:, 2]) > 0.1)
    assert (way.poses[:-1][turns, 0] > 1.74).any()
