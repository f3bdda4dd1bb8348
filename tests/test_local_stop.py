"""The local NMPC's stop: it pushes the box well inside the delivery tolerance, noise or not.

A robot that stops the moment the measured box comes within 0.1 m leaves the box at the
tolerance's edge (0.098 m on the paper's goal a), and a pose measurement off by a few
millimetres leaves the true box outside it: with pose noise (5 mm / 0.5 deg; 1 cm / 1
deg, also with latency and actuation noise) 16 of 24 such runs on the paper's goals a-d
are not delivered (``MPCController``'s default, ``stop_tolerance=None``). The local run
pushes on to ``LOCAL_STOP_TOLERANCE`` or until the box gets no nearer.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

pytest.importorskip("casadi")

from motioncone.cases import PAPER_PUSH, PAPER_START  # noqa: E402
from motioncone.planning.closed_loop import SETTLE_WINDOW, MPCController  # noqa: E402
from motioncone.planning.mpc import StablePushingMPC  # noqa: E402
from motioncone.planning.plants import Noise  # noqa: E402
from motioncone.planning.run import LOCAL_STOP_TOLERANCE, TOLERANCE, run_push  # noqa: E402
from motioncone.sim import SimState, simulate_push  # noqa: E402

NOISE = Noise(pose=(0.01, np.radians(1.0)))


def _final(run):
    box = run.trajectory.object_W[0, -1, :2]
    return float(np.hypot(*(box - run.goal)))


@pytest.mark.parametrize("goal, seed", [((2.0, 1.0), 1), ((2.0, 0.0), 0), ((0.0, 1.0), 1)])
def test_noisy_local_run_ends_well_inside_the_tolerance(goal, seed):
    """With 1 cm / 1 deg pose noise the true box ends nearer than 0.06 m (not at 0.1)."""
    run = run_push(PAPER_PUSH, PAPER_START, goal, planner="local", noise=NOISE, seed=seed)
    assert str(run.status) == "delivered"
    assert _final(run) < 0.06
    assert run.report["final_distance"] == pytest.approx(_final(run))


def test_noise_free_local_run_stops_within_the_stop_tolerance():
    """Without noise the measured box is the true one: it stops within 3 cm."""
    run = run_push(PAPER_PUSH, PAPER_START, (2.0, 1.0), planner="local")
    assert str(run.status) == "delivered"
    # stopped by the 3 cm rule (within a step of it: the NMPC moves ~3 mm a step here),
    # not by stalling, which would come later and nearer
    assert LOCAL_STOP_TOLERANCE - 0.005 < _final(run) <= LOCAL_STOP_TOLERANCE
    assert float(run.trajectory.t[-1]) - run.report["time"] < 5.0
    # delivered (the report's time) when it first came within 0.1 m, as before
    box = run.trajectory.object_W[0, :, :2]
    first = np.flatnonzero(np.hypot(*(box - run.goal).T) < TOLERANCE)[0]
    assert run.report["time"] == pytest.approx(float(run.trajectory.t[first]))


def test_a_box_that_gets_no_nearer_stops():
    """stop_tolerance 0 is never met: the robot stops when the box no longer gets nearer
    (its mean distance over SETTLE_WINDOW no smaller than over the window before)."""
    goal = (2.0 - PAPER_START[0], 1.0 - PAPER_START[1])  # the paper's goal a, task frame
    ctrl = MPCController(StablePushingMPC(PAPER_PUSH), goal, period=0.05,
                         stop_tolerance=0.0)
    tr = simulate_push(PAPER_PUSH, v=[0.0], duration=30.0, dt=0.05, controller=ctrl)
    rec = ctrl.records[0]
    assert rec.reached is not None and rec.stopped is not None
    n = round(SETTLE_WINDOW / 0.05)
    assert rec.stopped >= rec.reached + (2 * n - 1) * 0.05 - 1e-9  # two windows, at least
    assert float(tr.t[-1]) < 30.0 - 1.0  # stopped, not run out
    d = np.hypot(*(tr.object_W[0, :, :2] - np.asarray(goal)).T)
    # the distances the controller saw (no noise: the true ones), from reached to stopped
    times = np.array([c[0] for c in rec.commands])
    seen = d[np.searchsorted(tr.t, times - 1e-9)][(times >= rec.reached)
                                                   & (times <= rec.stopped)]
    assert seen.size >= 2 * n
    # it stopped where the distance had stopped falling, nearer than where it was reached
    assert seen[-1] < seen[0] < TOLERANCE
    assert seen[-n:].mean() >= seen[-2 * n:-n].mean()


def test_a_stalled_box_stops_its_robot_alone():
    """Two configurations: the first's box sits 5 cm from its goal and does not move (a
    stalled push: equal means are no nearer), the second's is far from its own. The first
    stops 2 n - 1 steps after it was reached, the second pushes on."""
    mpc = StablePushingMPC(PAPER_PUSH)
    period = 0.05
    goals = [(PAPER_PUSH.d_ro + 0.05, 0.0), (5.0, 0.0)]
    ctrl = MPCController(mpc, goals, period=period, stop_tolerance=0.03)
    robot = np.zeros((2, 3))
    away = SimState.flush(PAPER_PUSH, robot_W=robot - [[0.2, 0.0, 0.0]] * 2)
    there = SimState.flush(PAPER_PUSH, robot_W=robot)  # box 5 cm short of goal 0
    n = max(2, int(np.ceil(SETTLE_WINDOW / period - 1e-9)))
    ctrl(away)  # the first step: not within the tolerance (a box there is not pushed)
    stops = []
    for step in range(1, 2 * n + 3):
        out = ctrl(dataclasses.replace(there, t=step * period))
        stops.append(out.stop.tolist())
    rec = ctrl.records
    assert rec[0].reached == pytest.approx(period) and rec[1].reached is None
    assert rec[0].stopped == pytest.approx((2 * n) * period)  # the 2n-th distance seen
    assert stops[2 * n - 2] == [False, False] and stops[2 * n - 1] == [True, False]
    assert out.v[0] == 0.0 and out.v[1] > 0.0


def test_without_stop_tolerance_the_robot_stops_at_the_tolerance():
    """The default: stopped the moment the box is within ``tolerance``."""
    goal = (2.0 - PAPER_START[0], 1.0 - PAPER_START[1])
    ctrl = MPCController(StablePushingMPC(PAPER_PUSH), goal, period=0.05)
    simulate_push(PAPER_PUSH, v=[0.0], duration=30.0, dt=0.05, controller=ctrl)
    rec = ctrl.records[0]
    assert rec.reached is not None and rec.stopped == rec.reached


@pytest.mark.parametrize("value, match", [(0.2, "stop_tolerance must be at most tolerance"),
                                          (-0.01, "stop_tolerance"),
                                          (float("nan"), "stop_tolerance")])
def test_bad_stop_tolerance_is_named(value, match):
    with pytest.raises(ValueError, match=match):
        MPCController(StablePushingMPC(PAPER_PUSH), (1.0, 0.0), stop_tolerance=value)
