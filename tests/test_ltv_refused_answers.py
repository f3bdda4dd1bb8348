"""An LTV MPC answer that breaks a constraint counts as a failed solve, whatever the solver says.

CasADi's ``qrqp`` reports success on some QPs of the LTV MPC whose answers break its
bounds; ``LTVPushingMPC`` refuses every answer that violates a constraint by more than
``FEASIBILITY_TOLERANCE`` and the controller then does not apply it. Independent source:
every constraint of the QP written out here from its formulation and evaluated on the
solver's own answers: the measured initial state, the dynamics linearised about the
answer's linearisation point (a unicycle RK4 step written here, its Jacobians by
central differences), the box's twist equal to the limit surface's twist of the forces
(``t = diag(1, 1, gamma^2) W f``, wrench ``tau = x f_y - y f_x`` at the contact's ends),
the friction cones ``|f_t| <= mu f_n``, ``f_n >= 0``, and the speed and acceleration
limits. The answers the solver calls solved that break one of them by more than the
tolerance are exactly the refused ones.
"""

import numpy as np
import pytest

from motioncone import simulate_push
from motioncone.cases import PAPER_PUSH, PAPER_START

from .helpers import unicycle_rk4

pytest.importorskip("casadi")

from motioncone.planning.ltv_mpc import (  # noqa: E402
    FEASIBILITY_TOLERANCE,
    LTVController,
    LTVPushingMPC,
)

NX, NU, NF = 5, 2, 4
N, DT = 20, 0.1
#: The documented feasibility tolerance (in the constraints' units).
TOLERANCE = 1e-4


def test_the_tolerance_is_the_documented_one():
    assert FEASIBILITY_TOLERANCE == TOLERANCE


def unpack(w):
    """States (N+1, 5), inputs (N, 2), forces (N, 4) of the QP's vector.

    The vector's order is ``x0, u0, x1, f1, u1, ..., x_N, f_N`` (forces at stages 1..N).
    """
    xs, us, fs, o = [w[:NX]], [w[NX:NX + NU]], [], NX + NU
    for k in range(1, N + 1):
        xs.append(w[o:o + NX])
        fs.append(w[o + NX:o + NX + NF])
        o += NX + NF
        if k < N:
            us.append(w[o:o + NU])
            o += NU
    assert o == len(w)
    return np.array(xs), np.array(us), np.array(fs)


def rk4(x, u):
    """One RK4 step of the unicycle with integrators ``(x, y, theta, v, omega)``."""
    return unicycle_rk4(x, u, DT)


def linearised_step(xbar, ubar, x, u, h=1e-6):
    """``rk4(xbar, ubar) + A (x - xbar) + B (u - ubar)``, A and B by central differences."""
    out = rk4(xbar, ubar)
    for i in range(NX):
        e = np.eye(NX)[i] * h
        out = out + (rk4(xbar + e, ubar) - rk4(xbar - e, ubar)) / (2 * h) * (x - xbar)[i]
    for i in range(NU):
        e = np.eye(NU)[i] * h
        out = out + (rk4(xbar, ubar + e) - rk4(xbar, ubar - e)) / (2 * h) * (u - ubar)[i]
    return out


def violations(w, x0, w_bar, lim):
    """The largest violation of each constraint group by the answer ``w``.

    ``w_bar`` holds the linearisation point (the solver's starting vector), ``lim`` the
    speed and acceleration limits.
    """
    push = PAPER_PUSH
    xs, us, fs = unpack(w)
    xbar, ubar, _ = unpack(w_bar)
    mu, gamma = float(push.mu), float(push.surface().gamma)
    d, y = float(push.d_ro), float(push.y_o)
    y1, y2 = (float(c) for c in np.asarray(push.contact))
    face = -0.5 * float(push.depth)
    wrench = np.array([[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, 0.0, 1.0], [-y1, face, -y2, face]])
    twist_of_force = np.diag([1.0, 1.0, gamma**2]) @ wrench
    v, om = xs[1:, 3], xs[1:, 4]
    twist = np.stack([v - om * y, om * d, om], axis=1)
    fn, ft = fs[:, [0, 2]], fs[:, [1, 3]]
    dyn = [linearised_step(xbar[k], ubar[k], xs[k], us[k]) - xs[k + 1] for k in range(N)]
    return {
        "initial state": np.abs(xs[0] - x0).max(),
        "dynamics": np.abs(dyn).max(),
        "twist": np.abs(twist - fs @ twist_of_force.T).max(),
        "friction cones": (np.abs(ft) - mu * fn).max(),
        "f_n >= 0": (-fn).max(),
        "0 <= v <= v_max": np.maximum(-v, v - lim.v_max).max(),
        "|omega| <= omega_max": (np.abs(om) - lim.omega_max).max(),
        "|a| <= a_max": (np.abs(us[:, 0]) - lim.a_max).max(),
        "|alpha| <= alpha_max": (np.abs(us[:, 1]) - lim.alpha_max).max(),
    }


class QPLog:
    """The MPC's QP solver, every call's starting vector, answer and verdict recorded."""

    def __init__(self, qp):
        self.qp, self.calls = qp, []

    def __call__(self, **args):
        out = self.qp(**args)
        stats = self.qp.stats()
        self.calls.append((np.asarray(args["x0"], float).ravel(),
                           np.asarray(out["x"], float).ravel(), bool(stats["success"])))
        return out

    def stats(self):
        return self.qp.stats()


@pytest.fixture
def qrqp(monkeypatch):
    mpc = LTVPushingMPC(PAPER_PUSH, solver="qrqp")
    log = QPLog(mpc._qp)
    monkeypatch.setattr(mpc, "_qp", log)
    return mpc, log


#: The straight line from the box (0.66 m ahead of the robot at the paper's start) to
#: goal d, (0, 1), at 0.4 m/s: the reference the controller hands the MPC there.
BOX = np.array([PAPER_START[0] + 0.66, PAPER_START[1]])
GOAL_D = np.array([0.0, 1.0])
LINE = BOX + 0.04 * np.arange(1, N + 1)[:, None] * (GOAL_D - BOX) / np.hypot(*(GOAL_D - BOX))
CASES = {
    # (state, goal, reference, whether qrqp's answer breaks a constraint)
    "goal_d_with_its_line": (np.r_[PAPER_START, 0.0, 0.0], GOAL_D, LINE, True),
    "far_goal_from_rest": (np.zeros(5), np.array([3.0, -2.0]), None, False),
}


@pytest.mark.parametrize("case", list(CASES))
def test_answers_refused_are_the_answers_that_break_a_constraint(case, qrqp):
    mpc, log = qrqp
    x0, goal, ref, breaks = CASES[case]
    sol = mpc.solve(x0, goal, ref)
    assert log.calls and all(ok for *_, ok in log.calls)  # the solver said "solved"
    worst = [violations(w, x0, w_bar, mpc.limits) for w_bar, w, _ in log.calls]
    broken = [max(v, key=v.get) for v in worst]
    over = [bool(v[b] > TOLERANCE) for v, b in zip(worst, broken, strict=True)]
    # a solve stops at its first refused QP: only the last answer may break a constraint
    assert not any(over[:-1]), worst
    if over[-1]:
        assert not sol.success, (broken[-1], worst[-1])
        assert "constraint violation" in sol.status
    else:
        assert sol.success, worst[-1]
        xs, us, fs = unpack(log.calls[-1][1])  # the answer returned is the one checked
        assert np.array_equal(sol.states, xs) and np.array_equal(sol.forces, fs)
    assert over[-1] is breaks  # a refused and an accepted answer are both met
    if breaks:  # what the baselines page reports of goal d: speed and acceleration, not cones
        assert worst[-1]["0 <= v <= v_max"] == pytest.approx(0.105, abs=0.005)
        assert worst[-1]["|a| <= a_max"] == pytest.approx(0.114, abs=0.005)
        assert worst[-1]["friction cones"] <= TOLERANCE


def test_a_refused_answer_is_not_applied(qrqp):
    mpc, log = qrqp
    ctrl = LTVController(mpc, [GOAL_D], start=PAPER_START)
    tr = simulate_push(PAPER_PUSH, v=np.zeros(1), duration=0.15, dt=0.05, controller=ctrl,
                       control_period=0.05)
    rec = ctrl.records[0]
    assert rec.failures == len(rec.solve_times) >= 3
    # no plan was ever kept, so the robot only brakes: it never moves from rest
    assert all(v == 0.0 and w == 0.0 for _, v, w in rec.commands)
    assert np.allclose(tr.robot_W[0], 0.0, atol=1e-12)
    # every solve started from rest at the start; each answer the solver called solved
    # breaks a constraint
    refused = [violations(w, np.r_[PAPER_START, 0.0, 0.0], w_bar, mpc.limits)
               for w_bar, w, ok in log.calls if ok]
    assert refused and all(max(v.values()) > TOLERANCE for v in refused)
