"""A push phase's sticking violation is measured at the contact where the box really sits.

A box docked off its face's centre (a repositioning's docking error, a true box offset)
meets the bumper elsewhere, and its sticking bounds are that contact's: the executor's
check holds the commands to them, and the simulator's physics says which are right.
"""

from __future__ import annotations

import pytest

from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH
from motioncone.planning.closed_loop import bumper_slide, push_metrics, seated
from motioncone.planning.execute import _seat_bounds
from motioncone.sim import SimState, simulate_push

#: 11 cm along the bumper: the 0.48 m face overhangs the 0.67 m bumper's end, so the
#: contact is the overlap and the bounds are narrower than the centred push's.
OVERHANG = 0.11


def _run(offset: float, k: float, duration: float = 2.0):
    start = SimState.flush(seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), offset)),
                           robot_W=[[0.0, 0.0, 0.0]])  # a batch of one
    return simulate_push(PAPER_PUSH, v=[0.5], omega=[0.5 * k], duration=duration,
                         start=start)


def test_the_seat_bounds_are_the_bounds_of_the_contact_where_the_box_sits():
    tr = _run(OVERHANG, 0.0, duration=0.2)
    seat = compute_curvature_bounds(seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), OVERHANG)))
    nominal = compute_curvature_bounds(PAPER_PUSH)
    got = _seat_bounds(PAPER_PUSH, tr)
    assert float(got.k_max) == pytest.approx(float(seat.k_max), rel=1e-12)
    assert float(got.k_min) == pytest.approx(float(seat.k_min), rel=1e-12)
    assert float(seat.k_max) < float(nominal.k_max) - 5e-3  # overhanging: narrower


def test_a_turn_inside_the_centred_bounds_slides_an_overhanging_box_and_is_a_violation():
    """Between the overhanging contact's k_max and the centred one's, the simulator slides
    the box (physics), the seat's check flags it, the centred push's would not."""
    seat = compute_curvature_bounds(seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), OVERHANG)))
    nominal = compute_curvature_bounds(PAPER_PUSH)
    k = 0.5 * (float(seat.k_max) + float(nominal.k_max))
    tr = _run(OVERHANG, k)
    assert float(bumper_slide(tr).max()) > 1e-3  # it slides
    end = tr.object_W[0, -1][None, :2]
    held = push_metrics(tr, end, bounds=_seat_bounds(PAPER_PUSH, tr))[0]
    centred = push_metrics(tr, end, bounds=nominal)[0]
    assert held["max_violation"] > 1e-3 and centred["max_violation"] == 0.0
    # just inside the seat's bound it sticks, and the check finds nothing
    tr = _run(OVERHANG, float(seat.k_max) * (1 - 1e-3))
    assert float(bumper_slide(tr).max()) < 1e-9
    assert push_metrics(tr, tr.object_W[0, -1][None, :2],
                        bounds=_seat_bounds(PAPER_PUSH, tr))[0]["max_violation"] == 0.0
