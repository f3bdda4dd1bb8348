"""The multi-face search's goal-pose heuristic and the cost at which switches are queued."""

from types import SimpleNamespace

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.planning import reposition
from motioncone.planning.reposition import (
    face_pushes,
    plan_repositioning_push,
    repositioning_path,
    robot_from_box,
)
from motioncone.planning.search import plan_push_path
from motioncone.planning.world import goal_headings
from tests.test_reposition import assert_pushes_valid, assert_repositioning_is_clear

#: The robot's reach (its footprint's farthest corner from the wheel axis), the box's half
#: diagonal and the default clearance: the circle the robot drives round the box on.
STANDOFF = np.hypot(0.5, 0.335) + np.hypot(0.16, 0.24) + 0.05
#: Each face's d_ro: the bumper line 0.5 m ahead of the axis plus the half depth seen.
D_RO = (0.66, 0.74, 0.66, 0.74)


def problem(goal, symmetry=None, k_turn=0.3):
    """A search problem with only what the heuristic reads: offsets, goal and bounds."""
    faces = {k: SimpleNamespace(offset=(D_RO[k], 0.0)) for k in range(4)}
    heads = None if len(goal) == 2 else goal_headings(goal[2], symmetry)
    return reposition._Problem(faces, None, 0.2, 48, 1.0, 1.0, np.array(goal[:2], float),
                               {}, {}, heads, k_turn)


@pytest.mark.parametrize("face", [0, 1, 3])
def test_the_heading_left_to_turn_bounds_a_goal_poses_heuristic(face):
    # the box turns with the robot, at most k per metre pushed: a heading error e needs
    # at least e / k metres of pushing, whatever the box's distance
    prob = problem((1.0, 2.0, 0.4))
    at = robot_from_box(np.array([1.0, 2.0, 0.4 - 0.9]), face, (D_RO[face], 0.0))
    assert prob.heuristic(at, face) == pytest.approx(0.9 / 0.3, rel=1e-12)
    # far away with the right heading: the distance
    far = robot_from_box(np.array([4.0, 6.0, 0.4 + 2 * np.pi]), face, (D_RO[face], 0.0))
    assert prob.heuristic(far, face) == pytest.approx(5.0, rel=1e-12)
    # modulo pi the box 3 rad off is 0.14 rad off; the error wraps across -pi / pi
    sym = problem((1.0, 2.0, 0.4), "pi")
    off = robot_from_box(np.array([1.0, 2.0, 0.4 + 3.0]), face, (D_RO[face], 0.0))
    assert sym.heuristic(off, face) == pytest.approx((np.pi - 3.0) / 0.3, rel=1e-9)
    assert prob.heuristic(off, face) == pytest.approx(3.0 / 0.3, rel=1e-9)
    # a goal position: the distance alone
    assert problem((1.0, 2.0)).heuristic(at, face) == pytest.approx(0.0, abs=1e-12)


def test_a_switch_is_queued_at_what_its_repositioning_costs_in_the_open():
    # back off to the standoff circle, round it by the angle between the two faces'
    # standoff points (a quarter or half turn), approach: the closed form, per pair
    faces = {k: SimpleNamespace(offset=(D_RO[k], 0.0)) for k in range(4)}
    least, pairs = reposition._switch_costs(faces, SimpleNamespace(standoff=STANDOFF), 1.0)
    box = np.array([0.2, -0.1, 0.3])
    for (a, b), queued in pairs.items():
        sweep = np.pi if (a - b) % 2 == 0 else np.pi / 2
        exact = (STANDOFF - D_RO[a]) + (STANDOFF - D_RO[b]) + STANDOFF * sweep
        assert queued == pytest.approx(1.0 + exact, rel=1e-12)
        planned = repositioning_path(PAPER_PUSH, box, a, b, workspace=(-5, 5, -5, 5))
        # the planned arc is sampled by chords of at most 5 cm: shorter, by under 1 mm
        assert exact - 1e-3 < planned.length <= exact + 1e-12
    assert least == {k: pytest.approx(min(v for (a, _), v in pairs.items() if a == k))
                     for k in range(4)}


def test_a_quarter_turn_goal_pose_is_planned_in_a_few_hundred_expansions():
    goal = (1.0, 1.0, -np.pi / 2)
    p = plan_repositioning_push(PAPER_PUSH, PAPER_START, goal, workspace=PAPER_WORKSPACE,
                                max_expansions=400)
    assert p.success and p.repositionings
    end = p.box_poses(0.01)[-1]
    assert np.allclose(end[:2], goal[:2], atol=1e-7)
    assert abs(np.remainder(end[2] - goal[2] + np.pi, 2 * np.pi) - np.pi) < 1e-7
    # the box turned a quarter while pushed: the integral of |k| over the pushes is at
    # least pi / 2, so they are at least pi / (2 k_max) long
    turned = sum(abs(s.curvature) * s.length for ph in p.phases for s in ph.path.segments)
    assert turned >= np.pi / 2 - 1e-9
    k_turn = max(max(-ph.bounds[0], ph.bounds[1]) for ph in p.phases)
    assert p.push_distance >= np.pi / 2 / k_turn
    assert p.cost == pytest.approx(p.distance + len(p.repositionings))
    assert_pushes_valid(p, (), PAPER_WORKSPACE)
    for rep in p.repositionings:
        assert_repositioning_is_clear(rep, (), PAPER_WORKSPACE)
    assert len(face_pushes(PAPER_PUSH)) == 4


@pytest.mark.parametrize("heading, symmetry", [
    (np.pi, "pi"), (np.pi / 2, "half_pi"), (-np.pi / 2, "half_pi"), (2 * np.pi, None),
    (-2 * np.pi, None)])
def test_a_box_at_its_goal_up_to_its_symmetry_is_there(heading, symmetry):
    """The box on the bumper already at the goal pose, its heading 0 equal to the goal's
    modulo the symmetry (or a whole turn): an empty plan, not a loop or no plan."""
    box = (PAPER_START[0] + 0.66, PAPER_START[1], heading)
    path = plan_push_path(PAPER_PUSH, PAPER_START, box, workspace=PAPER_WORKSPACE,
                          goal_symmetry=symmetry)
    assert path.status == "found" and path.expansions == 0 and path.path.length == 0.0
    plan = plan_repositioning_push(PAPER_PUSH, PAPER_START, box, workspace=PAPER_WORKSPACE,
                                   goal_symmetry=symmetry)
    assert plan.status == "found" and plan.cost == 0.0 and not plan.repositionings


def test_goal_headings_are_wrapped_the_given_one_first():
    """Each heading a goal stands for once, in [-pi, pi): a whole turn is the same one."""
    for theta, symmetry, n in ((3.0, "pi", 2), (7.0, "half_pi", 4), (-9.0, None, 1)):
        heads = goal_headings(theta, symmetry)
        assert heads.size == n and np.all((heads >= -np.pi) & (heads < np.pi))
        assert np.cos(heads[0] - theta) == pytest.approx(1.0)
        gaps = np.sort(np.mod(heads - theta, 2 * np.pi))
        np.testing.assert_allclose(gaps, 2 * np.pi / n * np.arange(n), atol=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(collision_step=1e-9), "collision_step must be >= MIN_COLLISION_STEP"),
    (dict(step=float("nan")), "step must be finite"), (dict(step=-1.0), "step must be"),
    (dict(xy_resolution=0.0), "xy_resolution must be"),
    (dict(heuristic_weight=float("nan")), "heuristic_weight must be finite")])
def test_every_search_option_is_checked_though_the_first_shot_is_free(kwargs, match):
    """The straight shot reaches the goal at once (no search): bad options still raise."""
    with pytest.raises(ValueError, match=match):
        plan_push_path(PAPER_PUSH, PAPER_START, (2.0, 1.0), workspace=(-8, 8, -8, 8),
                       **kwargs)
    with pytest.raises(ValueError, match="refine must be a whole number"):
        plan_repositioning_push(PAPER_PUSH, PAPER_START, (0.0, 0.0), workspace=PAPER_WORKSPACE,
                                refine=1.5)
    if "collision_step" in kwargs:
        with pytest.raises(ValueError, match=match):
            plan_repositioning_push(PAPER_PUSH, PAPER_START, (0.0, 0.0),
                                    workspace=PAPER_WORKSPACE, **kwargs)


def test_a_path_refuses_samples_finer_than_it_can_hold():
    path = plan_push_path(PAPER_PUSH, PAPER_START, (2.0, 1.0), workspace=(-8, 8, -8, 8)).path
    assert path.sample(0.5).shape == (1 + int(np.ceil(path.length / 0.5)), 3)
    with pytest.raises(ValueError, match="MAX_SAMPLES"):
        path.sample(1e-9)
