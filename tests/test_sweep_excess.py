"""The planner's collision tests are conservative by at most SWEEP_EXCESS (1 cm)."""

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.planning.search import SWEEP_EXCESS, plan_push_path
from motioncone.planning.world import PolygonalObstacle, footprint_of

GOAL = (1.0, 1.0)  # straight ahead of the start: the box rides along y = 1


def _wall_above(gap):
    """A wall along the push, ``gap`` above the footprint's and the box's upper edge."""
    f = footprint_of(PAPER_PUSH)
    top = PAPER_START[1] + max(f.robot_centre[1] + f.robot_half[1],
                               f.box_centre[1] + f.box_half[1])
    y = top + gap
    return PolygonalObstacle([[-2.6, y], [1.5, y], [1.5, y + 0.3], [-2.6, y + 0.3]])


@pytest.mark.parametrize("excess", [-0.0005, 0.0005])
def test_a_straight_push_beside_a_wall_is_refused_only_within_the_excess(excess):
    """The true gap is the wall's distance from the footprint's edge: > 0 in both cases."""
    assert SWEEP_EXCESS == pytest.approx(0.01)  # the 1 cm the docs state
    gap = SWEEP_EXCESS + excess
    r = plan_push_path(PAPER_PUSH, PAPER_START, GOAL, workspace=PAPER_WORKSPACE,
                       obstacles=[_wall_above(gap)])
    if gap > SWEEP_EXCESS:
        assert str(r.status) == "found"
        pieces = r.path.segments
        assert all(s.curvature == 0.0 for s in pieces if s.length > 1e-12)  # straight
        end = r.path.sample(0.05)[-1]
        assert np.allclose(end[1:], (PAPER_START[1], 0.0), atol=1e-9)
    else:  # truly free by 9.5 mm, but nearer than the clearance: refused (conservative)
        assert str(r.status) == "no_plan_at_resolution"  # the start fits; it cannot move
