"""The reachability check of the scene set: free room is found, a wedged box is not moved.

``benchmarks/scene_reachability.py`` searches, at its resolution, for forward stable
pushes with free repositionings that bring a box to its goal. Its two answers are pinned
on scenes whose answer follows from the geometry alone.
"""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks"
D_RO = 0.66


@pytest.fixture(scope="module")
def check():
    sys.path.insert(0, str(BENCH))  # the check imports scene_set beside it
    try:
        spec = importlib.util.spec_from_file_location("scene_reachability",
                                                      BENCH / "scene_reachability.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(BENCH))
    return module


def test_a_box_in_open_room_reaches_a_goal_ahead_of_it(check):
    scene = {"start": [-1.0, 0.0, 0.0], "goal": [1.0, 0.3], "ellipses": []}
    status, cells, nearest = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "reached" and nearest < check.TOLERANCE


def test_a_box_already_at_its_goal_is_reached_where_it_starts(check):
    scene = {"start": [-D_RO + 0.05, 0.0, 0.0], "goal": [0.0, 0.0], "ellipses": []}
    assert check.reachable(scene, 0.05, 72, 0.1, 5) == ("reached", 1, pytest.approx(0.05))


def test_a_box_in_a_corner_is_only_pushed_into_the_walls(check):
    """The box 9.7 cm below the +y wall and 9 cm short of the +x wall (x = y = 3), the
    robot's footprint (half-width 0.335 m) just inside on face 0: faces 0 and the one
    pushing +y can only push it towards a wall, the two others would put the robot
    outside the room: the goal at the origin is unreachable and the box never comes
    nearer it than it starts."""
    box = (3.0 - 0.09 - 0.16, 3.0 - 0.097 - 0.24)
    scene = {"start": [box[0] - D_RO, box[1], 0.0], "goal": [0.0, 0.0], "ellipses": []}
    status, cells, nearest = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "unreachable"
    assert nearest == pytest.approx(math.hypot(*box), abs=1e-9)


def test_an_ellipse_ahead_and_a_wall_beside_leave_no_way_to_the_goal(check):
    """The box 9.7 cm below the +y wall, an ellipse 1 cm ahead of its face 0: face 0 pushes
    it into the ellipse, the robot behind the opposite face would stand in the ellipse,
    the two others push it into the wall or stand outside the room."""
    y = 3.0 - 0.097 - 0.24
    scene = {"start": [-D_RO, y, 0.0], "goal": [0.0, 0.0],
             "ellipses": [(0.16 + 0.01 + 0.3, 2.6, 0.3, 0.4, 0.0)]}
    status, _, nearest = check.reachable(scene, 0.05, 72, 0.1, 5)
    assert status == "unreachable" and nearest == pytest.approx(y, abs=1e-9)


def test_contacts_where_nothing_sticks_are_left_out(check):
    """Shifted 0.4 m along a face the contact is a sliver of the box's end: where its
    bounds stick on nothing it is no contact of the check (no NaN curvatures)."""
    rows = check.contacts((0.0, 0.4))
    assert rows and all(bool(b.feasible) and math.isfinite(float(b.k_min))
                        and math.isfinite(float(b.k_max)) for _, _, b in rows)
    assert {f for f, _, _ in rows} == {0, 1, 2, 3}  # the centred contact of every face
