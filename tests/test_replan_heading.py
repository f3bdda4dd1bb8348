"""A box turned more than REPLAN_HEADING (10 deg) off its path is planned for again."""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE
from motioncone.planning.execute import REPLAN_HEADING, execute_plan
from motioncone.planning.reposition import plan_repositioning_push


@pytest.fixture(scope="module")
def plan():
    """A straight push of the paper's box, 2 m along +x (the default path tracker drives it)."""
    p = plan_repositioning_push(PAPER_PUSH, (-2.0, 1.0, 0.0), (0.0, 1.0),
                                workspace=PAPER_WORKSPACE)
    assert p.success and len(p.phases) == 1
    return p


@pytest.mark.parametrize("turn_deg", [7.0, 15.0])
def test_a_box_turned_on_the_bumper_is_replanned_past_the_threshold(plan, turn_deg):
    assert REPLAN_HEADING == pytest.approx(np.radians(10.0))  # as the docs say
    turn = np.radians(turn_deg)
    run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE,
                       disturbances=[(1.5, 0.0, 0.0, turn)])
    # the knock is in the simulated world: the box's heading jumps by it at t = 1.5 s (the
    # step that records it also turns the loose box back a little against the bumper)
    heading = np.asarray(run.trajectory.object_W, float).reshape(-1, 3)[:, 2]
    assert turn - np.radians(2.0) < np.abs(np.diff(heading)).max() <= turn + 1e-9
    first = run.steps[0].left_plan
    if turn > REPLAN_HEADING:
        assert run.replans >= 1 and first == f"the box turned {turn_deg:.1f} deg off its path"
    else:
        assert run.replans == 0 and first == ""
    assert run.success
