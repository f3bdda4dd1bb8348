"""Pushes that cannot steer the box (zero friction, a point contact, no sticking motion):
the planners and the delivery answer ``unsteerable`` instead of raising."""

import numpy as np
import pytest

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.bounds import CurvatureBounds
from motioncone.cases import PAPER_MU, PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.cli import main
from motioncone.outcome import Status
from motioncone.planning import plan_push_path, plan_repositioning_push, run_push
from motioncone.planning.limits import planning_bounds
from motioncone.planning.paths import steering_limits
from motioncone.planning.reposition import face_pushes
from motioncone.planning.run import delivery_bounds
from tests.test_reposition import assert_pushes_valid

BOX = dict(depth=0.32, width=0.48)
#: Zero friction: the closed form k = sin(phi) / (...) is 0 on both sides (straight only).
FRICTIONLESS = PushConfiguration(0.0, 0.66, **BOX)
#: A point contact on the centre line: one curvature (the paper's section III).
POINT = PushConfiguration(PAPER_MU, 0.66, contact=(0.0, 0.0), **BOX)
#: A contact wholly to one side of the centre line and short: nothing sticks.
ASIDE = PushConfiguration(PAPER_MU, 0.66, contact=(0.1, 0.2), **BOX)


def test_the_bounds_of_these_pushes_leave_no_turn_on_one_side():
    b = compute_curvature_bounds(FRICTIONLESS)
    assert float(b.k_min) == 0.0 and float(b.k_max) == 0.0  # sin(0) = 0 in the closed form
    p = compute_curvature_bounds(POINT)
    assert float(p.k_min) == pytest.approx(float(p.k_max), abs=1e-12)  # a single curvature
    assert not bool(planning_bounds(ASIDE).feasible)  # an answer, not a ValueError
    for push in (FRICTIONLESS, POINT, ASIDE):
        assert steering_limits(planning_bounds(push)) is None


@pytest.mark.parametrize("pair, expect", [
    ((-0.5, 0.25), (-0.5, 0.25)), ((0.0, 0.0), None), ((0.1, 0.3), None),
    ((-0.3, -0.1), None), ((-np.inf, 0.0), None)])
def test_steering_limits_of_pairs(pair, expect):
    assert steering_limits(pair) == expect


@pytest.mark.parametrize("pair, match", [
    ((0.3, -0.3), "k_min <= k_max"), ((np.nan, 0.3), "not NaN"), ((0.1,), "shape")])
def test_malformed_bounds_still_raise(pair, match):
    with pytest.raises(ValueError, match=match):
        steering_limits(pair)


def test_infeasible_bounds_are_unsteerable():
    b = CurvatureBounds(k_min=np.float64(np.nan), k_max=np.float64(np.nan),
                        **{k: v for k, v in vars(planning_bounds(ASIDE)).items()
                           if k not in ("k_min", "k_max")})
    assert steering_limits(b) is None


@pytest.mark.parametrize("push", [FRICTIONLESS, POINT, ASIDE], ids=["mu0", "point", "aside"])
def test_the_planners_answer_unsteerable(push):
    path = plan_push_path(push, PAPER_START, (2.0, 1.0), workspace=(-8, 8, -8, 8))
    assert path.status == Status.UNSTEERABLE and path.path is None and not path.success
    plan = plan_repositioning_push(push, PAPER_START, (1.0, 1.0), workspace=PAPER_WORKSPACE)
    assert plan.status == Status.UNSTEERABLE and plan.steps == () and not plan.success
    for planner in ("global", "local"):
        run = run_push(push, PAPER_START, (1.0, 1.0), planner=planner, duration=1.0)
        assert run.status == Status.UNSTEERABLE and not run.report["success"]
        assert run.report["distance"] == 0.0 and len(run.t) == 1  # nothing moved


def test_bad_options_are_still_errors_for_an_unsteerable_push():
    with pytest.raises(ValueError, match="step must be"):
        plan_push_path(FRICTIONLESS, PAPER_START, (2.0, 1.0), workspace=(-8, 8, -8, 8),
                       step=-1.0)
    with pytest.raises(ValueError, match="workspace"):
        plan_repositioning_push(FRICTIONLESS, PAPER_START, (1.0, 1.0), workspace=(1, -1, 0, 1))


def test_a_friction_range_where_nothing_sticks_is_an_answer():
    b = delivery_bounds(ASIDE, friction_range=np.radians((9.6, 14.4)))
    assert not bool(b.feasible)
    run = run_push(ASIDE, PAPER_START, (1.0, 1.0), friction_range=np.radians((9.6, 14.4)))
    assert run.status == Status.UNSTEERABLE


def test_the_command_line_says_why_in_one_line(capsys):
    assert main(["push", "--friction-angle", "0", "--goal", "1", "1"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sticks on no curvature on one side" in err[0]
    assert "0 .. 0 1/m" in err[0]


def test_an_end_of_the_range_where_nothing_sticks_at_speed_makes_it_all_unsafe():
    """Robust over a friction range and at a speed: where an end of the range has no
    sticking turn at that speed the result says so (feasible False), not the rest."""
    from motioncone.steady_turn import steady_turn_bounds

    push = PushConfiguration(PAPER_MU, 0.66, contact=(0.01, 0.24), **BOX)
    ends = [planning_bounds(PushConfiguration(np.tan(a), 0.66, contact=(0.01, 0.24), **BOX),
                            speed=3.0, floor_friction=0.5) for a in np.radians((9.6, 14.4))]
    b = delivery_bounds(push, friction_range=np.radians((9.6, 14.4)), floor_friction=0.5,
                        speed=3.0)
    assert [bool(e.feasible) for e in ends] == [False, True]  # the low friction end fails
    assert not bool(b.feasible) and np.isnan(float(b.k_min)) and np.isnan(float(b.k_max))
    slower = delivery_bounds(push, friction_range=np.radians((9.6, 14.4)), floor_friction=0.5,
                             speed=1.5)  # both ends stick: the intersection of them all
    ends = [planning_bounds(PushConfiguration(np.tan(a), 0.66, contact=(0.01, 0.24), **BOX),
                            speed=1.5, floor_friction=0.5) for a in np.radians((9.6, 14.4))]
    assert bool(slower.feasible) and all(
        float(e.k_min) <= float(slower.k_min) <= float(slower.k_max) <= float(e.k_max)
        for e in ends)
    assert np.isnan(steady_turn_bounds(push, 3.0, floor_friction=0.5)[0]) == (
        not bool(planning_bounds(push, speed=3.0, floor_friction=0.5).feasible))


@pytest.mark.parametrize("kw, match", [
    (dict(planner="local", goal=(1.0, 1.0, 0.5)), "goal must have shape"),
    (dict(planner="local", goal_symmetry="pi"), "goal_symmetry needs the global planner"),
    (dict(planner="local", workspace=(-4, 4, -4, 4)), "workspace needs the global planner"),
    (dict(goal=(1.0, 1.0, 0.5), goal_symmetry="bogus"), "goal_symmetry must be")])
def test_run_push_checks_its_options_before_it_answers_unsteerable(kw, match):
    goal = kw.pop("goal", (1.0, 1.0))
    with pytest.raises(ValueError, match=match):
        run_push(FRICTIONLESS, PAPER_START, goal, **kw)


def _sides_unsteerable():
    """Four pushes whose side faces' contacts lie wholly to one side of the centre line."""
    faces = face_pushes(PAPER_PUSH)
    side = PushConfiguration(PAPER_MU, float(faces[1].d_ro), depth=float(faces[1].depth),
                             width=float(faces[1].width), contact=(0.08, 0.15))
    return (faces[0], side, faces[2], side)


@pytest.mark.parametrize("goal", [(0.0, 0.0), (0.0, 1.0, 1.0)])
def test_a_face_that_cannot_steer_is_left_out_and_the_others_plan(goal):
    pushes = _sides_unsteerable()
    assert [steering_limits(planning_bounds(p)) is None for p in pushes] == [
        False, True, False, True]
    plan = plan_repositioning_push(pushes, PAPER_START, goal, workspace=PAPER_WORKSPACE)
    assert plan.status == Status.FOUND and len(plan.repositionings) >= 1
    assert {ph.face for ph in plan.phases} <= {0, 2}
    assert_pushes_valid(plan, [], PAPER_WORKSPACE)  # the true shapes clear
    for ph in plan.phases:  # every turn sticks under the face's own bounds, computed here
        b = planning_bounds(pushes[ph.face])
        assert all(b.admits(1.0, g.curvature) for g in ph.path.segments)
    end = plan.box_poses(0.01)[-1]
    assert np.allclose(end[:2], goal[:2], atol=1e-7)
    # starting on a face that cannot steer is the answer
    start_side = plan_repositioning_push(pushes, PAPER_START, goal, workspace=PAPER_WORKSPACE,
                                         start_face=1)
    assert start_side.status == Status.UNSTEERABLE and start_side.steps == ()
