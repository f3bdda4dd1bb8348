"""The contract of the modules round the mechanics, pinned on minimal inputs.

Each test holds one argument that once returned a silent wrong answer, hung or crashed
deep inside NumPy: now a ValueError naming the parameter (every call that could loop
runs under ``tests.helpers.call_within``, a SIGALRM time limit), or an answer checked
against an independent route (the float version of a NumPy scalar, a pose composed by
:func:`motioncone.poses.compose`, the ellipse's boundary sampled densely). Two reports
are pinned too: blocked steps are counted in the metrics of a run, and a local NMPC run
says how close the robot's and the box's discs came to an obstacle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU, PAPER_PUSH
from motioncone.planning import (
    EllipticalObstacle,
    PathSegment,
    PushPath,
    StablePushingMPC,
    path_tracking_controller,
    push_metrics,
    reactive_push,
    run_push,
    shortest_push_path,
    to_task_frame,
)
from motioncone.planning.closed_loop import CLEARANCE_TOL, obstacle_clearance
from motioncone.poses import compose
from motioncone.sim import RobotBody, SimState, simulate_push
from motioncone.steady_turn import MIN_REL_TOL, steady_turn_bounds
from tests.helpers import call_within

BUMPED = PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48, bumper=(-0.335, 0.335))
INFEASIBLE = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48,
                                      contact=(0.24, 0.24))
STRAIGHT = PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, 1.0),), offset=(0.66, 0.0))


# ------------------------------------------------------------- steady_turn_bounds

@pytest.mark.parametrize("rel_tol", [0.0, -1e-6, math.nan, 1e-300, 0.9])
def test_steady_turn_rel_tol_outside_its_range_is_refused_at_once(rel_tol):
    # a tolerance below a float's resolution bisected for ever; NaN returned (-0.0, 0.0)
    with call_within(2.0), pytest.raises(ValueError, match="rel_tol"):
        steady_turn_bounds(PAPER_PUSH, 0.5, floor_friction=0.5, rel_tol=rel_tol)


def test_steady_turn_finest_tolerance_ends_and_agrees():
    with call_within(2.0):
        fine = steady_turn_bounds(PAPER_PUSH, 0.5, floor_friction=0.5, rel_tol=MIN_REL_TOL)
    coarse = steady_turn_bounds(PAPER_PUSH, 0.5, floor_friction=0.5, rel_tol=1e-6)
    k = abs(fine[1])
    assert fine == pytest.approx(coarse, abs=1.1e-6 * k)


@pytest.mark.parametrize("speed, as_float", [(np.int64(1), 1.0), (np.float32(0.5), 0.5),
                                             (np.int32(0), 0.0)])
def test_steady_turn_takes_numpy_scalars(speed, as_float):
    # the same bounds as the Python float (np.float32(0.5) is exact)
    got = steady_turn_bounds(PAPER_PUSH, speed, floor_friction=np.int64(1))
    assert got == steady_turn_bounds(PAPER_PUSH, as_float, floor_friction=1.0)


def test_steady_turn_refuses_an_overflowing_centripetal_force():
    with pytest.raises(ValueError, match="speed and floor_friction"):
        steady_turn_bounds(PAPER_PUSH, 1e60, floor_friction=1e-60)


# ------------------------------------------------------------------ the NMPC

def test_mpc_refuses_bounds_where_nothing_sticks():
    # NaN bounds dropped the sticking constraint: the plan moved, unconstrained
    assert not bool(INFEASIBLE.feasible)
    with pytest.raises(ValueError, match="bounds must admit a sticking motion"):
        StablePushingMPC(PAPER_PUSH, bounds=INFEASIBLE, horizon=3)
    free = StablePushingMPC(PAPER_PUSH, bounds=INFEASIBLE, horizon=3, sticking=False)
    assert free.problem.k_range == (-math.inf, math.inf)  # the ablation: no constraint


@pytest.mark.parametrize("kw, name", [(dict(horizon=10**400), "horizon"),
                                      (dict(horizon=True), "horizon"),
                                      (dict(margin=[0.1, 0.2]), "margin"),
                                      (dict(limits=(1, 2)), "limits"),
                                      (dict(obstacles=EllipticalObstacle(0, 1, 0.3, 0.2)),
                                       "obstacles")])
def test_mpc_names_a_bad_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        StablePushingMPC(PAPER_PUSH, **kw)


# ---------------------------------------------------------- path tracking

def test_path_tracking_takes_curvature_bounds_as_their_pair():
    # it raised "cannot unpack non-iterable CurvatureBounds"
    b = compute_curvature_bounds(PAPER_PUSH)
    state = SimState.flush(PAPER_PUSH, robot_W=np.array([0.0, 0.05, 0.1]))
    from_bounds = path_tracking_controller(STRAIGHT, b)(state)
    from_pair = path_tracking_controller(STRAIGHT, (float(b.k_min), float(b.k_max)))(state)
    assert np.array_equal(np.r_[from_bounds[:2]], np.r_[from_pair[:2]])
    v, w = float(from_bounds[0]), float(from_bounds[1])
    assert v > 0 and float(b.k_min) * v <= w <= float(b.k_max) * v  # held in the bounds


@pytest.mark.parametrize("bounds", [(math.nan, math.nan), (0.3, -0.3), (math.nan, 0.3),
                                    INFEASIBLE, (0.3,)])
def test_path_tracking_refuses_bounds_where_nothing_sticks(bounds):
    with pytest.raises(ValueError, match="bounds"):
        path_tracking_controller(STRAIGHT, bounds)


# ---------------------------------------------------------------- to_task_frame

@pytest.mark.parametrize("start, pose, name", [((0, 0), np.zeros((3, 3)), "start"),
                                               ((math.nan, 0, 0), np.zeros(3), "start"),
                                               ((0, 0, 0), np.zeros((3, 2)), "pose"),
                                               ((0, 0, 0), (math.inf, 0, 0), "pose"),
                                               (np.zeros((2, 3)), np.zeros((3, 5, 3)),
                                                "start")])
def test_to_task_frame_names_a_bad_pose(start, pose, name):
    # an IndexError, and a NaN start returned NaN
    with pytest.raises(ValueError, match=name):
        to_task_frame(start, pose)


def test_to_task_frame_is_composition():
    rng = np.random.default_rng(3)
    start, poses = rng.normal(size=(4, 3)), rng.normal(size=(4, 7, 3))
    assert np.allclose(to_task_frame(start, poses), compose(start[:, None, :], poses),
                       atol=1e-12)


# ---------------------------------------------------------- reactive baseline, paths

@pytest.mark.parametrize("kw, name", [(dict(goal=()), "goal"),
                                      (dict(goal=(1.0, 0.0, 0.0)), "goal"),
                                      (dict(duration=-1.0), "duration"),
                                      (dict(duration=math.inf), "duration"),
                                      (dict(body=(0.9, 0.6)), "body")])
def test_reactive_push_names_a_bad_argument(kw, name):
    # () failed in numpy's reshape; duration=-1 returned an empty run
    args = dict(goal=(1.0, 0.0), duration=1.0) | kw
    with pytest.raises(ValueError, match=name):
        reactive_push(BUMPED, args.pop("goal"), **args)


def test_a_push_path_places_the_box_only_where_a_push_can():
    # the path's d_ro is the push's, which refuses a negative one
    with pytest.raises(ValueError, match="d_ro"):
        PushConfiguration(PAPER_MU, -1.0, depth=0.32, width=0.48)
    p = shortest_push_path(PAPER_PUSH, (0, 0, 0), (2.0, 0.0), heading_samples=16)
    assert p.offset == (float(PAPER_PUSH.d_ro), float(PAPER_PUSH.y_o))
    assert np.allclose(p.object_poses(0.1)[-1, :2], (2.0, 0.0), atol=1e-9)
    with pytest.raises(ValueError, match="heading_samples"):
        shortest_push_path(PAPER_PUSH, (0, 0, 0), (2.0, 0.0), heading_samples=10**9)


# ------------------------------------------------------------ blocked steps counted

def test_a_run_blocked_at_every_step_reads_blocked_not_clean():
    # the robot's body stops the box at every step: every mode "stick", slide 0
    push = PushConfiguration.from_bumper(PAPER_MU, 0.66, depth=0.32, width=0.48,
                                         bumper_width=0.3, bumper_offset=0.1)
    k = 3.0 * float(compute_curvature_bounds(push).k_max)
    tr = simulate_push(push, v=[0.1], omega=[0.1 * k], duration=1.0, dt=0.01,
                       body=RobotBody.rectangle(0.985, 0.67))
    steps = tr.mode.shape[-1]
    # the physical fact: nothing moved, and the modes alone read a clean stick
    assert np.ptp(tr.robot_W[0], axis=0).max() == 0.0
    assert set(tr.mode_names[0].tolist()) == {"stick"}
    row = push_metrics(tr, (2.0, 0.0))[0]
    assert row["max_slide"] == 0.0 and math.isnan(row["first_slip"])
    assert row["blocked_steps"] == steps == 100 and row["first_blocked"] == 0.0
    assert row["distance"] == 0.0
    free = simulate_push(push, v=[0.1], omega=[0.1 * k], duration=1.0, dt=0.01)
    row = push_metrics(free, (2.0, 0.0))[0]
    assert row["blocked_steps"] == 0 and math.isnan(row["first_blocked"])
    for bad in ("x", [], [object()]):  # one record per configuration, of the right kind
        with pytest.raises(ValueError, match="records must be one controller record"):
            push_metrics(free, (2.0, 0.0), records=bad)


# ---------------------------------------------------- clearance from the obstacles

ELLIPSE = EllipticalObstacle(0.0, 0.0, 0.3, 0.2)
DISC = 0.59


def _sampled_clearance(points, radius, e=ELLIPSE, n=50_000):
    """Distance to the ellipse's boundary sampled every 2 pi / n (points outside it)."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    bx, by = e.x + e.a * np.cos(t), e.y + e.b * np.sin(t)
    p = np.atleast_2d(points)
    return np.array([np.hypot(bx - x, by - y).min() for x, y in p]) - radius


def _on_grown_ellipse(angle, level=1.0 + 1e-6):
    """A centre on the MPC's grown ellipse (semi-axes a + r, b + r), just outside it."""
    s = math.sqrt(level)
    return (s * (ELLIPSE.a + DISC) * math.cos(angle), s * (ELLIPSE.b + DISC) * math.sin(angle))


def test_clearance_is_the_distance_to_the_ellipse():
    pts = np.array([_on_grown_ellipse(a) for a in (0.0, 0.3, 1.0, 2.0, 4.5)])
    got = obstacle_clearance(pts, DISC, [ELLIPSE])
    assert np.allclose(got, _sampled_clearance(pts, DISC), atol=1e-8)
    # on the axes the grown ellipse is the clearance; off them a disc outside it overlaps
    assert got[0] > 0 and (got[1:] < -5e-4).all()
    assert float(ELLIPSE.level(*pts[2], DISC)) >= 1.0


def test_a_local_run_reports_how_close_its_discs_came():
    # the NMPC's constraint held (the robot's centre outside the grown ellipse) while its
    # disc overlapped the obstacle: the report said nothing of it
    x, y = _on_grown_ellipse(1.0)
    heading = math.atan2(y, x)  # facing away from the obstacle
    goal = (x + 2.5 * math.cos(heading), y + 2.5 * math.sin(heading))
    run = run_push(PAPER_PUSH, (x, y, heading), goal, obstacles=[ELLIPSE], planner="local",
                   duration=0.2)
    r = run.report
    assert r["min_robot_clearance"] == pytest.approx(
        _sampled_clearance(run.robot_W[:, :2], DISC).min(), abs=1e-8)
    box_r = 0.5 * math.hypot(0.32, 0.48)
    assert r["min_box_clearance"] == pytest.approx(
        _sampled_clearance(run.object_W[:, :2], box_r).min(), abs=1e-8)
    assert r["min_robot_clearance"] < -1e-3
    overlapping = (_sampled_clearance(run.robot_W[:, :2], DISC) < -CLEARANCE_TOL).sum()
    assert r["clearance_violations"] == overlapping >= 1
    assert r["blocked_steps"] == 0
    clear = run_push(PAPER_PUSH, (0, 0, 0), (1.5, 0.0), planner="local", duration=0.1)
    assert clear.report["min_robot_clearance"] is None
    assert clear.report["clearance_violations"] == 0
