"""Under a latency, a controller's request to stop takes effect at once.

``RealWorld(Noise(latency=k))`` delivers each command ``k`` control periods after it was
computed (the robot holds still before the first); a request to stop is not a command
in that queue: it ends the run at the call that asks for it. Independent sources: the
time the controller asks to stop (the run ends there for every latency) and the
distance driven, counted by hand from the periods in which a command had arrived.
"""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.planning.plants import Noise, RealWorld, SimPlant
from motioncone.sim import Command, SimState

PERIOD = 0.05
SPEED = 0.1
#: The controller asks to stop at its call at this time (the 11th call, t = 10 periods).
STOP_AT = 0.5


def drive_then_stop(state):
    """Drive straight at SPEED; ask to stop from STOP_AT on."""
    return Command(SPEED, 0.0, bool(state.t >= STOP_AT - 1e-9))


@pytest.mark.parametrize("latency", [0, 1, 3])
def test_a_stop_is_not_delayed_by_the_latency(latency):
    start = SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3)))
    tr = SimPlant().run(PAPER_PUSH, start, RealWorld(Noise(latency=latency)).wrap(drive_then_stop),
                        duration=2.0, control_period=PERIOD)
    assert tr.stopped
    assert tr.t[-1] == pytest.approx(STOP_AT, abs=1e-12)
    # the calls at 0, ..., STOP_AT - PERIOD sent a command; the first `latency` of the
    # periods had none yet (the robot held still), the others drove at SPEED
    periods = round(STOP_AT / PERIOD)
    driven = SPEED * PERIOD * (periods - latency)
    assert tr.robot_W[0, -1, 0] == pytest.approx(driven, abs=1e-9)
    assert np.allclose(tr.robot_W[0, -1, 1:], 0.0, atol=1e-12)
