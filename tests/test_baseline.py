"""The reactive pushing baseline with a robot body: around the box, face by face.

Independent sources: the simulator's own placement of a robot behind a face
(``SimState.against``) and its body/box overlap test (``motioncone.sim.body.overlaps``),
the simulator's ``blocked`` record (the body ran into the box), and the PID's closed
form on the first step.
"""

import dataclasses

import numpy as np
import pytest

from motioncone import PushConfiguration, simulate_push
from motioncone.cases import HUSKY_BODY as HUSKY
from motioncone.cases import PAPER_MU as MU
from motioncone.cases import PAPER_PUSH as PUSH
from motioncone.cases import PAPER_START as START
from motioncone.planning.baseline import (
    FreeDrive,
    ReactivePushController,
    face_push,
    facing_face,
    keep_out_radius,
    reactive_push,
)
from motioncone.sim import Command, SimState
from motioncone.sim.body import BoxExtent, overlaps


@pytest.mark.parametrize("face", [0, 1, 2, 3])
@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.9])
def test_facing_face_is_the_face_the_simulator_puts_the_robot_behind(face, yaw):
    state = SimState.against(face_push(PUSH, face), (1.0, -0.5, yaw), face=face, gap=0.2)
    heading = float(state.robot_W[2])
    for tilt in (-0.7, 0.0, 0.7):  # within 45 degrees of the face's normal
        assert facing_face(heading + tilt, yaw) == face


@pytest.mark.parametrize("face", [1, 3])
def test_a_side_face_push_starts_flush_with_the_bumper_where_it_was(face):
    side = face_push(PUSH, face)
    assert float(side.d_ro) - 0.5 * float(side.depth) == pytest.approx(0.66 - 0.16)
    assert (float(side.depth), float(side.width)) == (0.48, 0.32)
    start = SimState.against(side, (0.0, 0.0, 0.3), face=face)
    tr = simulate_push(side, v=0.1, duration=1.0, dt=0.05, start=start, body=HUSKY)
    # the box moves with the robot, in line contact, never inside the body
    assert (tr.contact == 2).all() and not tr.blocked.any()
    assert np.hypot(*(tr.object_W[-1, :2] - tr.object_W[0, :2])) == pytest.approx(0.1, 1e-9)


def test_face_push_rejects_a_face_that_is_not_one():
    with pytest.raises(ValueError, match="face must be 0, 1, 2 or 3, got 4"):
        face_push(PUSH, 4)
    with pytest.raises(ValueError, match="depth and width"):
        face_push(PushConfiguration(MU, 0.66), 1)


def _box_extent():
    return BoxExtent(*(np.array([a]) for a in (-0.16, 0.16, -0.24, 0.24, 0.5)))


def test_keep_out_is_the_closest_the_body_may_turn_beside_the_box():
    r = keep_out_radius(PUSH, HUSKY)
    box = _box_extent()
    rng = np.random.default_rng(3)
    # any box pose with its centre just outside r of the robot's: no overlap
    bearing, yaw, rel = rng.uniform(-np.pi, np.pi, (3, 5000))
    d = r + 1e-6
    pose_R = np.stack([d * np.cos(bearing), d * np.sin(bearing), yaw], -1)
    box_b = BoxExtent(*(np.full(5000, float(a[0])) for a in box))
    assert not overlaps(HUSKY, box_b, pose_R).any()
    # the discs are tight: the body's far corner against the box's corner, 5 mm closer
    corner = np.arctan2(0.335, 0.5)
    psi = corner + np.pi - np.arctan2(-0.24, -0.16)
    centre = (r - 0.005) * np.array([np.cos(corner), np.sin(corner)])
    assert overlaps(HUSKY, box, np.array([[*centre, psi]]))[0]


def test_the_pid_steers_towards_the_goal_line_on_the_first_step():
    ctrl = ReactivePushController([2.0, 0.5], d_ro=0.66, bumper_half_width=0.335, kp=1.0,
                                  ki=0.05, kd=0.1, period=0.05)
    v, w, stop = ctrl(SimState.flush(PUSH, robot_W=np.zeros((1, 3))))
    assert not stop[0]
    err = np.arctan2(0.5, 2.0 - 0.66)  # robot -> box is +x; box -> goal turns left
    assert (v[0], w[0]) == (0.2, pytest.approx(1.0 * err + 0.05 * err * 0.05))


def test_a_blocked_body_backs_off_and_is_counted():
    ctrl = ReactivePushController([2.0, 0.0], d_ro=0.66, bumper_half_width=0.335)
    state = dataclasses.replace(SimState.flush(PUSH, robot_W=np.zeros((1, 3))),
                                blocked=np.array([True]))
    v, _, stop = ctrl(state)
    assert ctrl.bumps == [1] and stop[0]  # it stops the push phase to reposition
    v, _, _ = ctrl(dataclasses.replace(state, t=0.05, blocked=np.array([False])))
    assert v[0] < 0


def test_the_controller_is_called_with_the_state_only():
    ctrl = ReactivePushController([2.0, 0.0], d_ro=0.66, bumper_half_width=0.335)
    with pytest.raises(TypeError):
        ctrl(0.0, np.zeros((1, 3)), np.array([[0.66, 0.0, 0.0]]))
    out = ctrl(SimState.flush(PUSH, robot_W=np.zeros((1, 3))))
    assert isinstance(out, Command) and out.stop.shape == (1,)


@pytest.mark.parametrize("goal", [(-2.5, 0.0), (-2.0, -1.0)])
def test_repositioning_goes_around_the_box_where_a_straight_drive_runs_into_it(goal):
    # the goal is behind the robot: the approach point is on the box's far side
    straight = reactive_push(PUSH, goal, duration=40.0, body=HUSKY, keep_out=0.0).metrics()
    around = reactive_push(PUSH, goal, duration=60.0, body=HUSKY)
    m = around.metrics()
    assert straight["blocked_steps"] > 0 and straight["bumps"] > 0 and not straight["success"]
    assert m["success"] and m["blocked_steps"] == 0 and m["bumps"] == 0
    assert around.faces == [0, 2]  # pushed back on the far face
    # while the robot drove alone the box stood still
    (drive,) = [s for s in around.segments if isinstance(s, FreeDrive)]
    np.testing.assert_array_equal(drive.object_W, around.pushes[0].object_W[0, -1])


def test_a_box_turned_on_the_bumper_is_pushed_on_the_face_the_robot_meets():
    run = reactive_push(PUSH, (0.0, -1.0), duration=60.0, start=START, body=HUSKY)
    m = run.metrics()
    assert m["success"] and run.faces == [0, 3] and m["blocked_steps"] == 0
    first, drive, second = run.segments
    # each segment starts where the last one ended: no teleport
    np.testing.assert_allclose(drive.robot_W[0], first.robot_W[0, -1], atol=1e-12)
    np.testing.assert_allclose(second.robot_W[0, 0], drive.robot_W[-1], atol=1e-12)
    turn = second.object_W[0, 0] - first.object_W[0, -1]
    np.testing.assert_allclose([*turn[:2], np.sin(turn[2])], 0.0, atol=1e-12)
    assert second.final_state.face.tolist() == [3]
    # the run as one trajectory: the three segments in time, the box still while driving
    tr = run.trajectory
    assert set(tr.phase[0].tolist()) == {0, 1, 2} and np.all(np.diff(tr.t) > 0)
    drove = tr.object_W[0, tr.phase[0] == 1]
    assert np.ptp(drove, axis=0).max() == 0.0 and not tr.contact[0, tr.phase[0] == 1].any()
    assert len(tr.t) == len(first.t) + len(drive.t) + len(second.t) - 2
    assert run.t[-1] == pytest.approx(m["time"])  # stopped at the delivery


def test_reactive_push_needs_a_bumper():
    with pytest.raises(ValueError, match="with a bumper"):
        reactive_push(PushConfiguration(MU, 0.66, depth=0.32, width=0.48), (1.0, 0.0),
                      duration=1.0)
