"""A push phase's sticking violation is measured at the contact where the box really sits.

A box docked off its face's centre (a repositioning's docking error, a true box offset)
meets the bumper elsewhere, and its sticking bounds are that contact's: the executor's
check holds the commands to them, and the simulator's physics says which are right.
"""

from __future__ import annotations

import numpy as np
import pytest

from motioncone import PushConfiguration
from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH
from motioncone.outcome import Status
from motioncone.planning.closed_loop import bumper_slide, push_metrics, seated
from motioncone.planning.execute import execute_plan, seat_bounds
from motioncone.planning.paths import PathSegment, PushPath
from motioncone.planning.reposition import PushPhase, PushPlan
from motioncone.sim import Command, SimState, simulate_push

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
    got = seat_bounds(PAPER_PUSH, tr)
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
    held = push_metrics(tr, end, bounds=seat_bounds(PAPER_PUSH, tr))[0]
    centred = push_metrics(tr, end, bounds=nominal)[0]
    assert held["max_violation"] > 1e-3 and centred["max_violation"] == 0.0
    # just inside the seat's bound it sticks, and the check finds nothing
    tr = _run(OVERHANG, float(seat.k_max) * (1 - 1e-3))
    assert float(bumper_slide(tr).max()) < 1e-9
    assert push_metrics(tr, tr.object_W[0, -1][None, :2],
                        bounds=seat_bounds(PAPER_PUSH, tr))[0]["max_violation"] == 0.0


class _Turn:
    """Drives one curvature at 0.5 m/s for the phase's time."""

    def __init__(self, k):
        self.k = k

    def __call__(self, state):
        n = np.shape(state.robot_W)[:-1]
        return Command(np.full(n, 0.5), np.full(n, 0.5 * self.k), np.zeros(n, bool))


def _one_phase(length=1.0):
    path = PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, length),),
                    offset=(float(PAPER_PUSH.d_ro), 0.0))
    return PushPlan(Status.FOUND, (PushPhase(0, path, (-0.3, 0.3)),),
                    (float(PAPER_PUSH.d_ro) + length, 0.0), length, 1.0, 1, 0.0)


def test_a_plan_run_with_the_box_overhanging_is_held_to_that_contacts_bounds():
    """execute_plan starting with the box 11 cm along the bumper: a turn between that
    contact's k' and the centred one's slides the box in the simulator and is the
    step's violation; just inside that contact's k' it sticks and is none."""
    seat = compute_curvature_bounds(seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), OVERHANG)))
    nominal = compute_curvature_bounds(PAPER_PUSH)
    start = SimState.flush(seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), OVERHANG)),
                           robot_W=[[0.0, 0.0, 0.0]])
    for k, slides in ((0.5 * (float(seat.k_max) + float(nominal.k_max)), True),
                      (float(seat.k_max) * (1 - 1e-3), False)):
        run = execute_plan(PAPER_PUSH, _one_phase(), controller=lambda phase, push, k=k: _Turn(k),
                           start=start, replan=False)
        (step,) = run.steps
        assert (step.max_slide > 1e-3) is slides
        assert (step.max_violation > 1e-3) is slides
        if not slides:
            assert step.max_violation == 0.0


def test_a_bumperless_partial_contact_keeps_its_segment_where_the_box_sits():
    """Without a bumper a contact on part of the face is the bumper: seated at its own
    offset the push is itself (same bounds); a turn the centred whole face would allow
    but that contact does not slides the box (simulator) and is a violation."""
    push = PushConfiguration(0.2, 0.66, 0.0, 0.32, 0.48, contact=(0.0, 0.2))
    own = compute_curvature_bounds(push)
    again = compute_curvature_bounds(seated(push, (0.66, 0.0)))
    assert float(again.k_min) == pytest.approx(float(own.k_min), rel=1e-12)
    assert float(again.k_max) == pytest.approx(float(own.k_max), abs=1e-12)
    start = SimState.flush(push, robot_W=[[0.0, 0.0, 0.0]])
    tr = simulate_push(push, v=[0.5], omega=[0.5 * 0.15], duration=2.0, start=start)
    assert float(bumper_slide(tr).max()) > 1e-2  # k = 0.15 > that contact's k' (about 0)
    held = push_metrics(tr, tr.object_W[0, -1][None, :2], bounds=seat_bounds(push, tr))[0]
    assert held["max_violation"] > 1e-3


def test_where_nothing_sticks_the_push_own_bounds_are_kept():
    """The box 0.45 m along the bumper: no motion sticks there (NaN bounds); the check
    keeps the push's own bounds rather than reporting no violation from NaN."""
    far = seated(PAPER_PUSH, (float(PAPER_PUSH.d_ro), 0.45))
    assert np.isnan(float(compute_curvature_bounds(far).k_max))
    start = SimState.flush(far, robot_W=[[0.0, 0.0, 0.0]])
    tr = simulate_push(PAPER_PUSH, v=[0.5], omega=[0.0], duration=0.2, start=start)
    got = seat_bounds(PAPER_PUSH, tr)
    assert float(got.k_max) == pytest.approx(float(compute_curvature_bounds(PAPER_PUSH).k_max))
