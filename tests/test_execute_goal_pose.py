"""A goal pose is delivered only with the box's heading within 5 degrees of it."""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.outcome import Status
from motioncone.planning.execute import execute_plan
from motioncone.planning.paths import PathSegment, PushPath
from motioncone.planning.reposition import PushPhase, PushPlan

LENGTH = 1.0
D_RO = float(PAPER_PUSH.d_ro)
#: The box's centre where the straight push ends: the robot from (0, 0, 0) 1 m along +x.
END = (D_RO + LENGTH, 0.0)


def _plan(goal, symmetry=None):
    phase = PushPhase(0, PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, LENGTH),),
                                  offset=(D_RO, 0.0)), (-0.3, 0.3))
    return PushPlan(Status.FOUND, (phase,), goal, LENGTH, 2.0, 1, 0.0, symmetry)


@pytest.fixture(scope="module")
def driven():
    """The straight push driven once; its final box pose (independent of any goal)."""
    run = execute_plan(PAPER_PUSH, _plan(END), replan=False)
    return run, np.asarray(run.trajectory.object_W, float).reshape(-1, 3)[-1]


@pytest.mark.parametrize("heading, symmetry, delivered", [
    (0.0, None, True), (0.08, None, True),  # 4.6 deg off: within 5
    (0.1, None, False), (1.0, None, False),  # 5.7 and 57 deg off
    (np.pi, None, False), (np.pi, "pi", True),  # the box turned round: alike modulo pi
    (np.pi / 2, "pi", False), (np.pi / 2, "half_pi", True),
])
def test_a_goal_pose_needs_the_heading(driven, heading, symmetry, delivered):
    _, box = driven
    assert np.hypot(box[0] - END[0], box[1] - END[1]) < 0.03  # the position is reached
    run = execute_plan(PAPER_PUSH, _plan((*END, heading), symmetry), replan=False)
    n = {None: 1, "pi": 2, "half_pi": 4}[symmetry]
    # the error from the run's own last box pose, wrapped to [-pi, pi) after the symmetry
    want = abs((n * (box[2] - heading) + np.pi) % (2 * np.pi) - np.pi) / n
    assert run.heading_error == pytest.approx(want, abs=1e-9)
    assert run.success is delivered
    assert run.status == (Status.DELIVERED if delivered else Status.NOT_DELIVERED)


def test_a_goal_position_has_no_heading_error(driven):
    run, _ = driven
    assert run.heading_error is None and run.success


def test_a_plan_refuses_an_unknown_symmetry():
    with pytest.raises(ValueError, match="goal_symmetry"):
        _plan((*END, 0.0), "quarter")


def test_a_plan_keeps_the_symmetry_it_was_planned_under():
    from motioncone.cases import PAPER_START, PAPER_WORKSPACE
    from motioncone.planning.reposition import plan_repositioning_push

    ahead = (PAPER_START[0] + D_RO + 1.0, PAPER_START[1])
    pose = plan_repositioning_push(PAPER_PUSH, PAPER_START, (*ahead, np.pi),
                                   workspace=PAPER_WORKSPACE, goal_symmetry="pi")
    assert pose.success and pose.goal_symmetry == "pi"
    # the box pushed straight ahead ends at heading 0: pi away, alike modulo pi
    assert execute_plan(PAPER_PUSH, pose, replan=False).success
    position = plan_repositioning_push(PAPER_PUSH, PAPER_START, ahead,
                                       workspace=PAPER_WORKSPACE, goal_symmetry="pi")
    assert position.success and position.goal_symmetry is None


def test_plans_made_again_keep_the_plans_symmetry():
    """A knock mid-push: the plans made again aim at the goal modulo pi, as the first did.

    The box heads 0 for a goal at heading pi: alike modulo pi, so no plan need turn it
    round (planned for heading pi exactly, the first plan made again here takes four
    repositionings round the box).
    """
    from motioncone.cases import PAPER_START, PAPER_WORKSPACE
    from motioncone.planning.reposition import plan_repositioning_push

    ahead = (PAPER_START[0] + D_RO + 1.5, PAPER_START[1])
    first = plan_repositioning_push(PAPER_PUSH, PAPER_START, (*ahead, np.pi),
                                    workspace=PAPER_WORKSPACE, goal_symmetry="pi")
    assert first.success and not first.repositionings
    run = execute_plan(PAPER_PUSH, first, workspace=PAPER_WORKSPACE,
                       disturbances=[(1.0, 0.0, 0.0, np.radians(15.0))])
    assert run.replans >= 1
    assert all(p.goal_symmetry == "pi" for p in run.plans)
    assert max(len(p.repositionings) for p in run.plans) <= 1
    assert run.success and run.heading_error <= np.radians(5.0)


@pytest.mark.parametrize(("options", "match"), [
    ({"workspace": (-3, 3, -3, 3)}, "workspace"), ({"start_face": 1}, "start_face"),
    ({"obstacles": []}, "obstacles"), ({"goal_symmetry": None}, "goal_symmetry"),
    ("step=0.2", "dict"),
])
def test_planner_options_may_not_hold_what_the_execution_sets(options, match):
    with pytest.raises(ValueError, match=match):
        execute_plan(PAPER_PUSH, _plan((*END, np.pi), "pi"), planner_options=options)


def test_a_goal_position_takes_no_symmetry():
    with pytest.raises(ValueError, match="goal pose"):
        _plan(END, "pi")
