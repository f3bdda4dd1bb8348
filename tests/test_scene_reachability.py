"""The reachability check of the scene set: free room is found, a wedged box is not moved.

``benchmarks/scene_reachability.py`` decides whether any forward stable push with free
repositionings can bring a box to its goal. Its two answers are pinned on scenes whose
answer follows from the geometry alone.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"


@pytest.fixture(scope="module")
def check():
    sys.path.insert(0, str(BENCH))
    spec = importlib.util.spec_from_file_location("scene_reachability",
                                                  BENCH / "scene_reachability.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_box_in_open_room_reaches_a_goal_ahead_of_it(check):
    scene = {"start": [-1.0, 0.0, 0.0], "goal": [1.0, 0.3], "ellipses": []}
    status, cells, nearest = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "reached" and nearest < check.TOLERANCE


def test_a_box_in_a_corner_cannot_be_moved_from_any_face(check):
    """The box 9.7 cm below the +y wall and 9 cm short of the +x wall (x = y = 3), the
    robot's footprint (half-width 0.335 m) just inside on face 0: faces 0 and the one
    pushing +y push it into a wall within a push of 0.1 m, the two others put the robot
    outside the room: no push is free, nothing but the start is reached."""
    d_ro = 0.66
    box = (3.0 - 0.09 - 0.16, 3.0 - 0.097 - 0.24)
    scene = {"start": [box[0] - d_ro, box[1], 0.0], "goal": [0.0, 0.0], "ellipses": []}
    status, cells, nearest = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "unreachable" and cells == 1
    assert nearest == pytest.approx(float((box[0] ** 2 + box[1] ** 2) ** 0.5), abs=0.02)
    # 11 cm from both walls a push fits: the box moves (more than its start is reached)
    moved = {"start": [3.0 - 0.11 - 0.16 - d_ro, 3.0 - 0.11 - 0.24, 0.0], "goal": [0.0, 0.0],
             "ellipses": []}
    assert check.reachable(moved, 0.05, 72, 0.1, 5, max_cells=50)[1] > 1


def test_an_ellipse_ahead_and_a_wall_beside_leave_no_free_push(check):
    """The box 9.7 cm below the +y wall, an ellipse 1 cm ahead of its face 0: face 0 pushes it
    into the ellipse, the robot behind the opposite face would stand in the ellipse, the
    two others push into the wall or stand outside the room."""
    d_ro = 0.66
    scene = {"start": [-d_ro, 3.0 - 0.097 - 0.24, 0.0], "goal": [0.0, 0.0],
             "ellipses": [(0.16 + 0.01 + 0.3, 2.6, 0.3, 0.4, 0.0)]}
    status, cells, _ = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "unreachable" and cells == 1
