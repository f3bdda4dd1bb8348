"""A failed NMPC solve is not applied: the previous plan, shifted by a period, is.

``MPCController`` holds, over each control period, its last command plus the plan's
first accelerations for that period. When a solve does not converge its answer is
dropped: the command comes from the previous plan read one control period later, and
the failure is counted in the configuration's ``PlanRecord``. Independent source: that
command worked out here by hand from the previous solution (its inputs interpolated
half a stage on, since the period is half the plan's stage) and the last command sent.
"""

import dataclasses

import numpy as np
import pytest

from motioncone import simulate_push
from motioncone.cases import PAPER_PUSH, PAPER_START

pytest.importorskip("casadi")

from motioncone.planning import MPCController, StablePushingMPC  # noqa: E402

PERIOD = 0.05
#: The solve that fails (0-based): the robot is moving by then.
FAILING = 4


def test_a_failed_solve_applies_the_shifted_previous_plan_and_is_counted(monkeypatch):
    mpc = StablePushingMPC(PAPER_PUSH)
    lim, dt = mpc.limits, mpc.problem.dt
    ctrl = MPCController(mpc, [(2.0, 0.0)], start=PAPER_START, period=PERIOD)
    answers = []
    solve = mpc.solve

    def fails_once(*args, **kwargs):
        sol = solve(*args, **kwargs)
        if len(answers) == FAILING:  # an unconverged answer: full braking, full turn
            sol = dataclasses.replace(
                sol, success=False, status="max_iter_exceeded",
                inputs=np.tile([-lim.a_max, lim.alpha_max], (len(sol.inputs), 1)))
        answers.append(sol)
        return sol

    monkeypatch.setattr(mpc, "solve", fails_once)
    simulate_push(PAPER_PUSH, v=np.zeros(1), duration=(FAILING + 1.5) * PERIOD,
                  dt=0.01, controller=ctrl, control_period=PERIOD)
    rec = ctrl.records[0]
    assert len(answers) == len(rec.solve_times) > FAILING
    assert rec.failures == 1
    assert not answers[FAILING].success
    assert all(a.success for i, a in enumerate(answers) if i != FAILING)

    # by hand: the previous plan one period on is half a stage on (period = dt / 2),
    # so its first acceleration is the mean of the previous plan's first two
    previous = answers[FAILING - 1]
    assert PERIOD == pytest.approx(dt / 2)
    accel = 0.5 * (previous.inputs[0] + previous.inputs[1])
    _, v0, w0 = rec.commands[FAILING - 1]
    v = float(np.clip(v0 + accel[0] * PERIOD, 0.0, lim.v_max))
    w = float(np.clip(w0 + accel[1] * PERIOD, -lim.omega_max, lim.omega_max))
    assert v > 0.05  # the robot is pushing
    # inside the sticking bounds held at that call, so the projection keeps it as it is
    k_min, k_max = rec.contacts[FAILING][-2:]
    assert k_min * v <= w <= k_max * v
    t, v_sent, w_sent = rec.commands[FAILING]
    assert t == pytest.approx(FAILING * PERIOD)
    assert (v_sent, w_sent) == pytest.approx((v, w), abs=1e-12)
    # the failed answer applied would have braked: the test tells the two apart
    assert v0 - lim.a_max * PERIOD < v - 0.02
