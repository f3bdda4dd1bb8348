"""A robot's state, mode and contact unknown and no events, drives a controller unchanged.

A robot adapter builds each period's ``SimState`` from what the robot measures: its pose
and the box's, the face pushed and the command it last sent, with ``mode`` and
``contact`` :data:`~motioncone.sim.state.UNKNOWN` and no events (the robot-adapter
page's ROS 2 node, whose positional field order is used here). The controller must
command from it exactly what it commands from the simulator's own state at the same
instant. Independent source: the same controller, built the same way, fed the
simulator's state of the same instant in lockstep. The box sits 5 cm off the bumper's
centre, so the controller's measurement of the contact (which an unknown contact must
not turn off) changes its commands.
"""

import numpy as np
import pytest

from motioncone import PushConfiguration, simulate_push
from motioncone.cases import PAPER_MU, PAPER_PUSH, PAPER_START
from motioncone.sim import SimState
from motioncone.sim.state import UNKNOWN

pytest.importorskip("casadi")

from motioncone.planning import MPCController, StablePushingMPC  # noqa: E402

PERIOD = 0.05
GOAL = (2.0, 0.0)  # the paper's goal b
#: The true box: 5 cm to the left of where the planner's push puts it.
OFF_CENTRE = PushConfiguration(PAPER_MU, 0.66, y_o=0.05, depth=0.32, width=0.48,
                               bumper=(-0.335, 0.335))


def robot_state(t, robot, box, face, command):
    """The state a robot adapter builds (the robot-adapter page's node)."""
    no = np.zeros(1, bool)
    return SimState(t, robot[None].copy(), box[None].copy(), np.full(1, face),
                    np.full(1, UNKNOWN, np.int8), np.full(1, UNKNOWN), command[None].copy(),
                    no, no, no)


def controller():
    return MPCController(StablePushingMPC(PAPER_PUSH), GOAL, period=PERIOD)


def test_a_robot_s_state_drives_the_controller_to_the_simulator_s_commands():
    on_robot, on_sim = controller(), controller()
    sent = np.full(2, np.nan)  # what the robot last sent: nothing before the first call
    calls = []

    def robot_side(state):
        nonlocal sent
        measured = robot_state(float(state.t), state.robot_W[0], state.object_W[0],
                               int(state.face[0]), sent)
        out, ref = on_robot(measured), on_sim(state)
        calls.append((np.ravel(out[:2]).astype(float), np.ravel(ref[:2]).astype(float),
                      bool(np.all(out[2])), bool(np.all(ref[2])), int(state.contact[0])))
        sent = np.array([float(np.ravel(out[0])[0]), float(np.ravel(out[1])[0])])
        return out

    start = SimState.flush(OFF_CENTRE, robot_W=PAPER_START)
    tr = simulate_push(OFF_CENTRE, v=np.zeros(1), duration=2.0, controller=robot_side,
                       control_period=PERIOD, start=start)
    assert len(calls) >= 40
    robot_cmd = np.array([c[0] for c in calls])
    sim_cmd = np.array([c[1] for c in calls])
    np.testing.assert_allclose(robot_cmd, sim_cmd, rtol=0.0, atol=1e-12)
    assert [c[2] for c in calls] == [c[3] for c in calls]
    # the run pushed and turned, on states the simulator said were touching flush
    assert robot_cmd[-1, 0] > 0.2 and np.abs(robot_cmd[:, 1]).max() > 0.01
    assert all(c[4] == 2 for c in calls)
    # both controllers modelled the box where it is: 5 cm off the bumper's centre
    for ctrl in (on_robot, on_sim):
        _, d_ro, y_o, *_ = ctrl.records[0].contacts[-1]
        assert (d_ro, y_o) == pytest.approx((0.66, 0.05), abs=2e-3)
    assert float(tr.slid_distance[0]) < 1e-6
