"""A push that sticks however tight the turn on one side (regime ``"unbounded"``): the
planners turn there at a finite curvature inside the bounds, and the box arrives without
slipping."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from motioncone import PushConfiguration
from motioncone.outcome import Status
from motioncone.planning import (
    EllipticalObstacle,
    plan_repositioning_push,
    run_push,
    shortest_push_path,
)
from motioncone.planning.limits import planning_bounds
from motioncone.planning.paths import (
    MAX_PATH_CURVATURE,
    MAX_STEERING_CURVATURE,
    UNBOUNDED_SIDE_CURVATURE,
    hold_unbounded_side,
    shortest_path_to_point,
    steering_limits,
)
from motioncone.planning.plants import Noise

#: The box 1 m to the robot's left, 0.3 m ahead: mu |y_o| > d_ro, so any right turn sticks.
FAR = PushConfiguration(0.5, 0.3, y_o=1.0, depth=0.32, width=0.48)
GOAL = (2.0, 1.0)


@pytest.mark.parametrize("pair, expect", [
    ((-np.inf, 0.625), (-UNBOUNDED_SIDE_CURVATURE, 0.625)),
    ((-0.3, np.inf), (-0.3, UNBOUNDED_SIDE_CURVATURE)),
    ((-np.inf, 5.0), (-5.0, 5.0)),  # the other side's turn, when it is tighter
    ((-np.inf, np.inf), (-UNBOUNDED_SIDE_CURVATURE, UNBOUNDED_SIDE_CURVATURE)),
    ((0.0, np.inf), None), ((-np.inf, -0.1), None),  # still one sign only
    ((-1e8, np.inf), (-MAX_STEERING_CURVATURE, MAX_STEERING_CURVATURE)),  # at most 0.1 m
    ((-50.0, 0.3), (-MAX_STEERING_CURVATURE, 0.3))])
def test_an_unbounded_side_is_held_at_a_finite_turn(pair, expect):
    assert steering_limits(pair) == expect


SIDES = st.one_of(st.floats(-1e6, 1e6), st.sampled_from([-np.inf, np.inf, 0.0, -0.0]))
HELD = MAX_STEERING_CURVATURE


@given(SIDES, SIDES)
def test_steering_limits_keep_every_finite_side_and_stay_inside(a, b):
    k_min, k_max = min(a, b), max(a, b)
    out = steering_limits((k_min, k_max))
    if not k_min < 0.0 < k_max:
        assert out is None
        return
    assert out is not None and np.isfinite(out).all() and k_min <= out[0] < 0.0 < out[1] <= k_max
    for given_k, held in zip((k_min, k_max), out, strict=True):
        if np.isfinite(given_k) and abs(given_k) <= HELD:
            assert held == given_k
        else:  # held at a finite turn, no tighter than the cap
            assert min(UNBOUNDED_SIDE_CURVATURE, abs(given_k)) <= abs(held) <= HELD


def test_the_push_is_unbounded_on_the_right():
    b = planning_bounds(FAR)
    assert str(b.regime) == "unbounded" and np.isneginf(b.k_min) and 0 < float(b.k_max) < 1
    assert steering_limits(b) == (-UNBOUNDED_SIDE_CURVATURE, float(b.k_max))


def _curvatures(path):
    return [s.curvature for s in path.segments if s.length > 0.0]


def test_the_shortest_path_and_the_planner_turn_inside_the_bounds():
    b = planning_bounds(FAR)
    path = shortest_push_path(FAR, (0, 0, 0), GOAL)
    ks = _curvatures(path)
    assert min(ks) == -UNBOUNDED_SIDE_CURVATURE  # it takes the tight right turn
    assert all(b.admits(1.0, k) for k in ks)
    assert np.allclose(path.object_poses(0.05)[-1, :2], GOAL, atol=1e-9)
    plan = plan_repositioning_push(FAR, (0, 0, 0), GOAL, workspace=(-3, 3, -3, 3))
    assert plan.status == Status.FOUND
    for phase in plan.phases:
        assert all(b.admits(1.0, k) for k in _curvatures(phase.path))
    assert np.allclose(plan.phases[-1].path.object_poses(0.05)[-1, :2], GOAL, atol=1e-9)


@pytest.mark.parametrize("planner", ["global", "local"])
def test_run_push_delivers_it_without_slipping(planner):
    run = run_push(FAR, (0, 0, 0), GOAL, planner=planner)
    assert run.status == Status.DELIVERED
    assert run.report["max_slide"] == 0.0 and run.report["max_constraint_violation"] == 0.0


def test_run_push_delivers_it_with_pose_noise():
    """The tracker holds the measured contact's bounds, unbounded on the right too (the
    noise puts the measured contact off by millimetres: a slide below 1 mm)."""
    run = run_push(FAR, (0, 0, 0), GOAL, noise=Noise(pose=(0.005, 0.01)))
    assert run.status == Status.DELIVERED and run.report["max_slide"] < 1e-3


def test_a_tight_turn_that_moves_the_box_faster_than_the_robot_is_given_its_time():
    """On the right turn at the cap the box, 1 m to the side, moves 3 times as fast as the
    robot: the phase is given the box's path length, not the robot's."""
    plan = plan_repositioning_push(FAR, (0, 0, 0), (-1.5, 1.0), workspace=(-3, 3, -3, 3))
    path = plan.phases[0].path
    box = path.object_poses(0.01)
    box_length = float(np.hypot(*np.diff(box[:, :2], axis=0).T).sum())
    assert box_length > 2.5 * path.length  # independent: the sampled box path
    run = run_push(FAR, (0, 0, 0), (-1.5, 1.0))
    assert run.status == Status.DELIVERED and run.report["max_slide"] == 0.0


def test_a_huge_bound_reaches_its_goal_and_the_kernels_refuse_one_beyond_their_arithmetic():
    """A huge finite side (or one the cap would take from the other side) is planned at
    the cap; the path kernels, given one directly, refuse it rather than miss the goal."""
    for bounds in ((-1e8, np.inf), (-1e8, 1e8)):
        path = shortest_push_path(FAR, (0, 0, 0), GOAL, bounds=bounds)
        assert np.allclose(path.object_poses(0.01)[-1, :2], GOAL, atol=1e-9)
        assert max(abs(s.curvature) for s in path.segments) <= MAX_STEERING_CURVATURE
    with pytest.raises(ValueError, match="MAX_PATH_CURVATURE"):
        shortest_path_to_point((0, 0, 0), (1, 1), (-10 * MAX_PATH_CURVATURE, 1.0))


def test_a_push_tracked_along_its_path_near_an_obstacle_is_delivered():
    """Where the plan passes nearer an obstacle than the NMPC's discs allow, run_push
    tracks the path itself, within the same finite turn."""
    run = run_push(FAR, (0, 0, 0), GOAL, obstacles=[EllipticalObstacle(1.0, 1.6, 0.15, 0.15)])
    assert run.report["phases_path_tracked"] >= 1
    assert run.status == Status.DELIVERED and run.report["max_slide"] == 0.0


def test_an_unbounded_side_is_held_at_the_largest_finite_turn_given():
    """The hold the planners and the NMPC share: 2 1/m, or a larger finite turn among the
    pair and the others given (the NMPC's own bounds); finite sides are kept."""
    pair = np.array([-np.inf, 0.5])
    assert hold_unbounded_side(pair).tolist() == [-UNBOUNDED_SIDE_CURVATURE, 0.5]
    assert hold_unbounded_side(pair, (-4.0, 3.0)).tolist() == [-4.0, 0.5]
    assert hold_unbounded_side(np.array([-7.0, np.inf]), (-1.0, 1.0)).tolist() == [-7.0, 7.0]
    finite = np.array([-30.0, 0.2])
    assert hold_unbounded_side(finite, (-1.0, 1.0)) is finite  # nothing to hold
