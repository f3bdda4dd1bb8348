"""How long a push phase of a plan may run: its length at the controller's speed."""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.outcome import Status
from motioncone.planning.execute import SLACK, execute_plan
from motioncone.planning.paths import PathSegment, PushPath
from motioncone.planning.reposition import PushPhase, PushPlan
from motioncone.sim import Command

LENGTH = 0.2
PLAN = PushPlan(Status.FOUND, (PushPhase(0, PushPath((0.0, 0.0, 0.0), (
    PathSegment("S", 0.0, LENGTH),), offset=(float(PAPER_PUSH.d_ro), 0.0)), (-0.3, 0.3)),),
    (1.16, 0.0), LENGTH, 1.0, 1, 0.0)


class _Still:
    """Never moves, never stops: the phase runs to its time limit."""

    def __init__(self, speed=None):
        if speed is not None:
            self.speed = speed

    def __call__(self, state):
        n = np.shape(state.robot_W)[:-1]
        return Command(np.zeros(n), np.zeros(n), np.zeros(n, bool))


@pytest.mark.parametrize("speed, push_speed", [(None, 0.5), (0.1, 0.5)])
def test_a_phase_runs_its_length_at_the_controller_speed_plus_the_slack(speed, push_speed):
    run = execute_plan(PAPER_PUSH, PLAN, controller=lambda phase, push: _Still(speed),
                       replan=False, push_speed=push_speed)
    (step,) = run.steps
    assert not run.success
    assert step.time == pytest.approx(LENGTH / (speed or push_speed) + SLACK, abs=1e-9)


def test_the_nmpc_of_a_phase_says_its_reference_speed_and_models_the_true_shapes():
    """The NMPC's reference runs at 0.8 of the top speed: the phase is given its length at
    that speed; the robot's footprint and the box are each covered by discs."""
    pytest.importorskip("casadi")
    from motioncone.planning.closed_loop import REFERENCE_SPEED_FRACTION
    from motioncone.planning.run import NMPCPhaseTracking
    from motioncone.planning.world import footprint_of

    ctrl = NMPCPhaseTracking(PLAN)(PLAN.steps[0], PAPER_PUSH)
    mpc = ctrl.inner.mpc
    assert ctrl.speed == pytest.approx(REFERENCE_SPEED_FRACTION * mpc.limits.v_max)
    shapes = footprint_of(PAPER_PUSH)
    bodies = ((mpc.problem.robot_discs, shapes.robot_centre, shapes.robot_half),
              (mpc.problem.box_discs, (0.0, 0.0), shapes.box_half))
    for discs, (cx, cy), (hx, hy) in bodies:
        assert len(discs) > 1
        xy, r = np.array([d[:2] for d in discs]), discs[0][2]
        corners = np.array([[cx + sx * hx, cy + sy * hy] for sx in (-1, 1) for sy in (-1, 1)])
        assert (np.hypot(*(corners[:, None] - xy[None]).transpose(2, 0, 1)).min(1)
                <= r + 1e-12).all()
