"""Reference tracking: the NMPC's tracking term and the closed loop along a path.

Cross-track errors are measured on the simulator's box, against the reference in closed
form (a line, a circle) or densely sampled. The bound for a reference the pushed box can
follow exactly is ``TRACK_TOL`` = 1 cm: four times the estimate ``q_goal / (2 N q_track)``
(2.5 mm) of how far the goal's pull on the last stage moves the tracked stages; the
same runs without tracking deviate by decimetres, so the bound can fail.
"""

from __future__ import annotations

import numpy as np
import pytest

from motioncone import PushConfiguration, simulate_push
from motioncone.planning import PathSegment, PushPath, push_metrics
from motioncone.planning.closed_loop import MPCController, ReferencePath

MU = float(np.tan(np.radians(12.0)))
D_RO = 0.66
PUSH = PushConfiguration(MU, D_RO, depth=0.32, width=0.48, bumper=(-0.335, 0.335))
TRACK_TOL = 0.01


# -- the polyline ---------------------------------------------------------------------------


def test_reference_path_arc_length_points_and_progress():
    ref = ReferencePath([[0, 0], [0, 0], [3, 4], [3, 10]])  # the repeat is dropped
    assert ref.length == pytest.approx(11.0) and len(ref.points) == 3
    np.testing.assert_allclose(ref.at([-1.0, 2.5, 5.0, 8.0, 20.0]),
                               [[0, 0], [1.5, 2.0], [3, 4], [3, 7], [3, 10]])
    # nearest point: the foot of the perpendicular on the second leg
    assert ref.progress([4.0, 7.0], since=0.0, window=20.0) == pytest.approx(8.0)
    # never back: a point near the start, seen after progress 6, stays at 6
    assert ref.progress([0.1, 0.0], since=6.0, window=20.0) == pytest.approx(6.0)
    # the window keeps the search near the current progress
    assert ref.progress([4.0, 7.0], since=0.0, window=2.0) == pytest.approx(2.0)


@pytest.mark.parametrize("bad, match", [
    ([[0.0, 0.0, 0.0]], "shape"), ([[1.0, 2.0], [1.0, 2.0]], "two distinct"),
    ([[0.0, 0.0], [np.nan, 1.0]], "reference")])
def test_reference_path_validation(bad, match):
    with pytest.raises(ValueError, match=match):
        ReferencePath(bad)


# -- the tracking term ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def mpc():
    pytest.importorskip("casadi")
    from motioncone.planning import StablePushingMPC
    return StablePushingMPC(PUSH)


def test_tracking_its_own_plan_changes_nothing(mpc):
    """The tracking term's gradient vanishes on the untracked optimum: same optimum."""
    from motioncone.planning import StablePushingMPC
    tight = StablePushingMPC(PUSH, tolerance=1e-9)
    x0, goal = [0.0, 0.0, 0.0, 0.2, 0.0], [3.0, 1.0]
    plain = tight.solve(x0, goal)
    own = tight.object_position(plain.states[1:])
    tracked = tight.solve(x0, goal, reference=own)
    assert plain.success and tracked.success
    np.testing.assert_allclose(tracked.states, plain.states, atol=1e-5)
    # a reference 0.5 m to the left does pull the plan to the left
    left = tight.solve(x0, goal, reference=own + [0.0, 0.5])
    assert left.success
    assert tight.object_position(left.states[-1])[1] > own[-1, 1] + 0.05
    with pytest.raises(ValueError, match="reference"):
        mpc.solve(x0, goal, reference=own[:-1])


# -- closed loop with the simulator -----------------------------------------------------------


def _run(mpc, reference, goals=None, duration=10.0):
    ctrl = MPCController(mpc, goals, reference=reference)
    tr = simulate_push(PUSH, v=np.zeros(1), duration=duration, dt=0.05, controller=ctrl)
    (row,) = push_metrics(tr, ctrl.goals, bounds=mpc.bounds, records=ctrl.records)
    return tr.object_W[0, :, :2], row


def _stuck_and_delivered(row):
    assert row["success"] and row["failures"] == 0
    assert row["max_slide"] < 1e-9 and row["max_k_ratio"] <= 1.0 + 1e-6


def _arc(mpc, turn):
    """The box's circle while the robot, starting at the origin, drives 0.8 k_max."""
    radius = 1.0 / (0.8 * float(mpc.bounds.k_max))
    r_obj = np.hypot(radius, D_RO)  # the box rides at (d_ro, 0) in R: same centre
    phi = np.arctan2(-radius, D_RO) + np.linspace(0.0, turn, 400)
    centre = np.array([0.0, radius])
    return centre + r_obj * np.c_[np.cos(phi), np.sin(phi)], centre, r_obj


def test_tracks_a_constant_curvature_arc(mpc):
    ref, centre, r_obj = _arc(mpc, np.pi / 4)
    obj, row = _run(mpc, ref)
    _stuck_and_delivered(row)
    assert np.abs(np.hypot(*(obj - centre).T) - r_obj).max() < TRACK_TOL
    # without tracking the NMPC heads for the arc's end and cuts the corner
    # (the arc's sagitta is 0.30 m)
    obj, row = _run(mpc, None, goals=ref[-1])
    assert row["success"]
    assert np.abs(np.hypot(*(obj - centre).T) - r_obj).max() > 5 * TRACK_TOL


def test_tracks_a_straight_line_beside_the_start(mpc):
    """A line 0.1 m to the left: reached within the robot's shortest S-curve, never overshot."""
    offset = 0.1
    obj, row = _run(mpc, [[D_RO, offset], [D_RO + 3.0, offset]])
    _stuck_and_delivered(row)
    cross = np.abs(obj[:, 1] - offset)
    assert cross.max() <= offset + 1e-9
    # two arcs of radius 1 / k_max turning by phi shift sideways by 2 r (1 - cos phi)
    r = 1.0 / float(mpc.bounds.k_max)
    s_curve = 2 * r * np.sin(np.arccos(1.0 - offset / (2 * r)))
    assert cross[obj[:, 0] > D_RO + s_curve].max() < TRACK_TOL
    assert cross[-1] < TRACK_TOL


def test_tracks_a_push_path_object(mpc):
    """A PushPath (straight, then a left arc at 0.8 k_max) is sampled and followed."""
    k = 0.8 * float(mpc.bounds.k_max)
    path = PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, 1.0), PathSegment("L", k, 2.0)),
                    offset=(D_RO, 0.0))
    obj, row = _run(mpc, path)
    _stuck_and_delivered(row)
    dense = path.object_poses(0.001)[:, :2]
    cross = np.min(np.hypot(*(obj[:, None, :] - dense[None]).transpose(2, 0, 1)), axis=1)
    assert cross.max() < TRACK_TOL


def test_user_polyline_with_a_corner(mpc):
    """A 10 degree corner is cut by no more than the box's tightest fillet arc."""
    beta = np.radians(10.0)
    corner = np.array([[D_RO, 0.0], [2.0, 0.0],
                       [2.0 + 1.5 * np.cos(beta), 1.5 * np.sin(beta)]])
    obj, row = _run(mpc, corner)
    _stuck_and_delivered(row)
    ref = ReferencePath(corner)
    dense = ref.at(np.linspace(0.0, ref.length, 5000))
    cross = np.min(np.hypot(*(obj[:, None, :] - dense[None]).transpose(2, 0, 1)), axis=1)
    # the box's tightest turn: radius hypot(1 / k_max, d_ro) about the robot's centre
    r_obj = np.hypot(1.0 / float(mpc.bounds.k_max), D_RO)
    assert cross.max() <= r_obj * (1.0 / np.cos(beta / 2) - 1.0)


def test_controller_references_per_configuration_and_validation(mpc):
    line = [[D_RO, 0.0], [3.0, 0.0]]
    ctrl = MPCController(mpc, [[3.0, 0.0], [2.0, 1.0]], reference=[line, None])
    assert ctrl.references[1] is None and ctrl.references[0].length == pytest.approx(2.34)
    plain = MPCController(mpc, [[2.0, 1.0]])
    robot, box = np.zeros((2, 3)), np.array([[D_RO, 0.0, 0.0]] * 2)
    v, w = ctrl(0.0, robot, box)
    v1, w1 = plain(0.0, robot[:1], box[:1])
    assert (v[1], w[1]) == pytest.approx((v1[0], w1[0]), abs=1e-6)
    np.testing.assert_allclose(MPCController(mpc, None, reference=line).goals, [[3.0, 0.0]])
    with pytest.raises(ValueError, match="goals"):
        MPCController(mpc, None)
    with pytest.raises(ValueError, match="one path per configuration"):
        MPCController(mpc, [[3.0, 0.0], [2.0, 1.0]], reference=[line, line, line])
    with pytest.raises(ValueError, match="reference_speed"):
        MPCController(mpc, None, reference=line, reference_speed=0.0)
