"""The simulator as a plant: start states, pieces, a control period, stops, errors with
the trajectory so far, contact events, the robot's body, the controller protocol."""

import numpy as np
import pytest

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.sim import (
    Command,
    RobotBody,
    SimState,
    SimulationError,
    pursuit_controller,
    simulate_push,
)
from motioncone.sim.body import BODY_TOL, overlaps

MU = PAPER_MU
PUSH = PushConfiguration(MU, 0.66, depth=0.32, width=0.48)
SHORT = PushConfiguration.from_bumper(MU, 0.66, depth=0.32, width=0.48, bumper_width=0.2,
                                      bumper_offset=0.1)
ROUND = 1e-12  # "to rounding": metres and radians over a few seconds


def _pieces(push, cuts, **kwargs):
    """One simulation cut at the times ``cuts`` (from the start), the pieces joined."""
    state, parts, t0 = None, [], 0.0
    for t1 in cuts:
        tr = simulate_push(push, duration=t1 - t0, start=state, **kwargs)
        parts.append(tr)
        state, t0 = tr.final_state, t1
    return parts


@pytest.mark.parametrize("push, omega", [(PUSH, 0.045), (SHORT, -0.06), (SHORT, 0.5)])
def test_pieces_give_the_trajectory_of_one_call(push, omega):
    """Sliding, pivoting off a short bumper, a sharp turn: split at 0.7 s and 1.93 s."""
    one = simulate_push(push, v=0.1, omega=omega, duration=3.0)
    parts = _pieces(push, [0.7, 1.93, 3.0], v=0.1, omega=omega)
    assert set(one.mode_names.tolist()) != {"stick"}
    joined = np.concatenate([parts[0].object_W] + [p.object_W[1:] for p in parts[1:]])
    np.testing.assert_allclose(joined, one.object_W, atol=ROUND)
    rel = np.concatenate([parts[0].object_R] + [p.object_R[1:] for p in parts[1:]])
    np.testing.assert_allclose(rel, one.object_R, atol=ROUND)
    np.testing.assert_array_equal(np.concatenate([p.mode for p in parts]), one.mode)
    np.testing.assert_allclose(np.concatenate([parts[0].t] + [p.t[1:] for p in parts[1:]]),
                               one.t, atol=1e-12)


def test_pieces_of_a_closed_loop_cut_inside_a_control_period():
    """20 Hz control at 100 Hz: a cut at 0.73 s is inside a period; the held command
    travels in the state, and the controller is called at the same instants."""
    calls = []

    def ctrl(state):
        calls.append(round(state.t, 9))
        k = 0.6 * np.sin(3.0 * state.t)  # beyond the bounds at times: it slides
        return 0.1, 0.1 * k

    one = simulate_push(PUSH, duration=2.0, controller=ctrl, control_period=0.05)
    calls_one, calls[:] = list(calls), []
    parts = _pieces(PUSH, [0.73, 2.0], controller=ctrl, control_period=0.05)
    assert calls == calls_one and len(calls) == 40
    np.testing.assert_allclose(parts[1].object_W[-1], one.object_W[-1], atol=ROUND)
    np.testing.assert_allclose(parts[1].command, one.command[73:], atol=0.0)


def test_zero_order_hold_and_what_the_controller_sees():
    seen = []

    def ctrl(state):
        seen.append(state)
        return Command(np.full(state.shape, 0.1), np.array([0.0, 0.02]))

    tr = simulate_push(PUSH, v=np.zeros(2), duration=0.5, controller=ctrl, control_period=0.1)
    assert [s.t for s in seen] == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(tr.command[1, :, 1], 0.02)  # held between the calls
    s = seen[2]
    assert s.shape == (2,) and s.robot_W.shape == (2, 3) and s.object_W.shape == (2, 3)
    np.testing.assert_allclose(s.object_R, [[0.66, 0.0, 0.0]] * 2, atol=1e-12)
    assert s.mode_name.tolist() == ["stick", "stick"] and s.contact.tolist() == [2, 2]
    assert seen[0].mode_name.tolist() == ["unknown"] * 2  # nothing simulated yet
    np.testing.assert_allclose(s.command, [[0.1, 0.0], [0.1, 0.02]])


def test_the_controller_stops_the_simulation_at_the_goal():
    def ctrl(state):
        done = state.object_W[..., 0] >= 1.0
        return 0.1, 0.0, done

    tr = simulate_push(PUSH, v=np.zeros(2), duration=60.0, controller=ctrl, control_period=0.05)
    assert tr.stopped and tr.t[-1] == pytest.approx(3.4)
    assert tr.object_W.shape == (2, len(tr.t), 3) and tr.final_state.t == tr.t[-1]
    np.testing.assert_allclose(tr.object_W[:, -1, 0], 1.0, atol=1e-12)

    def staggered(state):  # the first arrives first and waits at rest for the second
        goal = np.array([0.8, 1.0])
        return 0.1, 0.0, state.object_W[..., 0] >= goal - 1e-9

    tr = simulate_push(PUSH, v=np.zeros(2), duration=60.0, controller=staggered,
                       control_period=0.05)
    np.testing.assert_allclose(tr.object_W[:, -1, 0], [0.8, 1.0], atol=1e-9)


def test_an_error_returns_the_trajectory_so_far_and_says_when():
    def ctrl(state):
        if state.t > 0.5 - 1e-9:
            raise RuntimeError("planner diverged")
        return 0.1, 0.03

    with pytest.raises(SimulationError, match=r"at t = 0\.5.* planner diverged") as info:
        simulate_push(PUSH, duration=2.0, controller=ctrl, control_period=0.05)
    err = info.value
    assert err.state.t == pytest.approx(0.5) and err.trajectory.t[-1] == pytest.approx(0.5)
    assert len(err.trajectory.t) == 51 and isinstance(err.__cause__, RuntimeError)
    np.testing.assert_allclose(err.state.object_W, err.trajectory.object_W[-1])
    with pytest.raises(SimulationError, match="must return \\(v, omega\\)") as info:
        simulate_push(PUSH, duration=1.0, controller=lambda s: 0.1)
    assert isinstance(info.value.__cause__, ValueError)


def test_contact_loss_and_recontact_are_events():
    """Back off 5 cm at 0.5 s, drive on at 1 s: the controller sees both events once."""
    events = []

    def ctrl(state):
        events.append((round(state.t, 6), bool(state.contact_lost), bool(state.contact_made)))
        return (-0.1 if 0.5 <= state.t < 1.0 else 0.1), 0.0

    tr = simulate_push(PUSH, duration=2.0, controller=ctrl, control_period=0.1)
    lost = [t for t, lo, _ in events if lo]
    made = [t for t, _, ma in events if ma]
    assert lost == [0.6] and made == [1.5]
    assert tr.contact[0] == 2 and tr.contact[60] == 0 and tr.contact[-1] == 2


def test_a_new_push_phase_on_another_face():
    """Push 1 m on face 0, then put the bumper on the box's -y face (face 1; the push
    of that face sees it 0.48 deep, 0.32 wide) and push 0.5 m: the box moves along +y
    of its own frame, its yaw unchanged."""
    first = simulate_push(PUSH, v=0.1, duration=10.0)
    box = first.final_state.object_W
    np.testing.assert_allclose(box, [1.66, 0.0, 0.0], atol=1e-12)
    side = PushConfiguration(MU, 0.5, depth=0.48, width=0.32)
    start = SimState.against(side, box, face=1, gap=0.02)
    np.testing.assert_allclose(start.robot_W, [1.66, -0.52, np.pi / 2], atol=1e-12)
    second = simulate_push(side, v=0.1, duration=5.2, start=start)
    np.testing.assert_allclose(second.final_state.object_W, [1.66, 0.5, 0.0], atol=1e-12)
    assert second.mode_names[0] == "separated" and second.mode_names[-1] == "stick"
    np.testing.assert_allclose(second.final_state.object_R, [0.5, 0.0, 0.0], atol=1e-12)


def test_a_start_pose_anywhere_in_the_world():
    start = SimState.flush(PUSH, robot_W=(3.0, -1.0, 2.0))
    here = simulate_push(PUSH, v=0.1, omega=0.02, duration=4.0, start=start)
    origin = simulate_push(PUSH, v=0.1, omega=0.02, duration=4.0)
    np.testing.assert_allclose(here.object_R, origin.object_R, atol=1e-12)
    np.testing.assert_allclose(here.final_state.object_R, origin.final_state.object_R,
                               atol=1e-12)
    assert here.final_state.robot_W[2] == pytest.approx(2.08)


def test_the_box_does_not_pass_through_the_robots_body():
    """Off the end of a short bumper the box pivots about the end and swings behind the
    bumper line: without a body it passes where the robot is, with one it is blocked."""
    body = RobotBody.rectangle(0.99, 0.67)
    free = simulate_push(SHORT, v=0.1, omega=-0.3, duration=8.0)
    held = simulate_push(SHORT, v=0.1, omega=-0.3, duration=8.0, body=body)
    box = held_box = None
    from motioncone.sim.model import model_from_push  # the box and bumper of the simulator

    box = model_from_push(SHORT, np.zeros(()), dict(v=np.zeros(()), omega=np.zeros(())),
                          ()).box
    held_box = np.array([overlaps(body, box, p[None])[0] for p in held.object_R])
    free_box = np.array([overlaps(body, box, p[None])[0] for p in free.object_R])
    assert free_box.any() and not held_box.any()
    assert held.blocked.any() and not free.blocked.any()
    disc = simulate_push(SHORT, v=0.1, omega=-0.3, duration=8.0, body=RobotBody.disc(0.4))
    assert disc.blocked.any()
    assert BODY_TOL > 0


def test_the_pursuit_controller_takes_a_state_and_keeps_the_box_stuck():
    b = compute_curvature_bounds(PUSH)
    ctrl = pursuit_controller([[3.0, 1.0]], d_ro=0.66, k_min=b.k_min, k_max=b.k_max)
    tr = simulate_push(PUSH, v=np.zeros(1), duration=20.0, dt=0.05, controller=ctrl)
    assert tr.slid_distance[0] < 1e-9 and len(tr.t) == 401


def test_commands_projected_into_the_stable_cone_keep_the_box_stuck():
    """A controller asking for twice k' and -3 k'': CurvatureBounds.project clips the
    curvature to the bounds shrunk by the margin, and the box never slides."""
    b = compute_curvature_bounds(PUSH)
    lo, hi = b.shrunk(0.05)

    def ctrl(state):
        k = np.where(np.sin(state.t) > 0, 2 * float(b.k_max), 3 * float(b.k_min))
        return b.project(0.1, 0.1 * k, margin=0.05)

    tr = simulate_push(PUSH, duration=10.0, controller=ctrl, control_period=0.05)
    assert set(tr.mode_names.tolist()) == {"stick"} and tr.slid_distance < 1e-12
    k = tr.command[:, 1] / tr.command[:, 0]
    np.testing.assert_allclose(np.unique(k.round(12)), np.sort([lo, hi]).round(12))


@pytest.mark.parametrize("kwargs, match", [
    (dict(control_period=0.033), "control_period must be a whole number of steps"),
    (dict(control_period=-1.0), "control_period must be finite and > 0"),
    (dict(start="origin"), "start must be a SimState"),
    (dict(start=SimState.flush(PUSH), gap=0.01), "gap must be 0 with a start state"),
    (dict(body=(0.5, 0.5)), "body must be a RobotBody"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate_push(PUSH, v=0.1, duration=1.0, **kwargs)


def test_bad_states_and_bodies():
    with pytest.raises(ValueError, match="face must be an integer 0 to 3"):
        SimState.flush(PUSH, face=4)
    with pytest.raises(ValueError, match=r"robot_W must have shape \(\.\.\., 3\)"):
        SimState.flush(PUSH, robot_W=(0.0, 0.0))
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        SimState.against(0.2, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="length must be finite and > 0"):
        RobotBody.rectangle(0.0, 0.5)
    with pytest.raises(ValueError, match="kind must be"):
        RobotBody("triangle", 1.0, 1.0)
