"""The stable-pushing MPC, its closed loop against the simulator and the reactive baseline."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from motioncone import PushConfiguration, simulate_push
from motioncone.cases import PAPER_MU as MU
from motioncone.cases import PAPER_PUSH as PUSH
from motioncone.planning import EllipticalObstacle, RobotLimits, planning_bounds
from motioncone.sim import SimState


def state_at(t, robot_W, object_W):
    """The simulator's state at ``t`` with these world poses (a batch ``(B, 3)``)."""
    robot_W = np.asarray(robot_W, float)
    flush = SimState.flush(PUSH, robot_W=robot_W)
    return dataclasses.replace(flush, t=t, object_W=np.asarray(object_W, float))


def test_planning_bounds_use_the_exact_surface_for_a_short_contact():
    short = PushConfiguration(MU, 0.66, depth=0.32, width=0.48, contact=(-0.02, 0.02))
    b = planning_bounds(short)
    assert str(b.regime) in ("contact_limited", "single_curvature")
    from motioncone import compute_curvature_bounds
    exact = compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48, contact=(-0.02, 0.02),
                                     limit_surface="exact")
    assert float(b.k_max) == float(exact.k_max)
    assert float(planning_bounds(PUSH).k_max) == pytest.approx(0.32206, abs=1e-5)


@pytest.mark.parametrize("bad, match", [
    (dict(v_max=-1.0), "v_max"), (dict(a_max=float("nan")), "a_max")])
def test_limits_name_the_parameter(bad, match):
    with pytest.raises(ValueError, match=match):
        RobotLimits(**bad)


def test_obstacle_level_and_validation():
    obs = EllipticalObstacle(1.0, 0.0, 0.4, 0.2, theta=np.pi / 2)
    assert obs.contains(1.0, 0.35) and not obs.contains(1.3, 0.0)
    assert obs.contains(1.3, 0.0, radius=0.11)
    with pytest.raises(ValueError, match="b"):
        EllipticalObstacle(0.0, 0.0, 0.3, 0.0)


def test_planning_bounds_reject_a_batch():
    with pytest.raises(ValueError, match="one configuration"):
        planning_bounds(PushConfiguration([0.1, 0.2], 0.66, depth=0.32, width=0.48))


# -- the MPC (CasADi) ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def casadi():
    return pytest.importorskip("casadi")


@pytest.fixture(scope="module")
def mpc(casadi):
    from motioncone.planning import StablePushingMPC
    return StablePushingMPC(PUSH)


def test_mpc_plan_sticks_and_respects_limits(mpc):
    sol = mpc.solve([0, 0, 0, 0, 0], [3.0, -1.0])
    assert sol.success
    v, w = sol.states[:, 3], sol.states[:, 4]
    lim = mpc.limits
    assert np.all(v >= -1e-8) and np.all(v <= lim.v_max + 1e-8)
    assert np.all(w <= mpc.bounds.k_max * v + 1e-7) and np.all(w >= mpc.bounds.k_min * v - 1e-7)
    assert np.all(np.abs(sol.inputs[:, 0]) <= lim.a_max + 1e-8)
    assert np.all(np.diff(sol.states[:, 3]) <= lim.a_max * mpc.problem.dt + 1e-8)
    # it turns right towards the goal, as sharply as the bounds let it at the end
    assert sol.states[-1, 2] < 0


def test_fatrop_and_ipopt_agree(mpc, casadi):
    from motioncone.planning import StablePushingMPC
    ipopt = StablePushingMPC(PUSH, solver="ipopt")
    a = mpc.solve([0, 0, 0, 0.1, 0], [2.0, 1.0])
    b = ipopt.solve([0, 0, 0, 0.1, 0], [2.0, 1.0])
    assert a.success and b.success
    np.testing.assert_allclose(a.states, b.states, atol=1e-4)


def test_sqp_agrees_with_fatrop_and_falls_back_to_it(mpc, casadi):
    from motioncone.planning import StablePushingMPC
    sqp = StablePushingMPC(PUSH, solver="sqp")
    a = mpc.solve([0, 0, 0, 0.1, 0], [2.0, 1.0])
    b = sqp.solve([0, 0, 0, 0.1, 0], [2.0, 1.0])
    assert a.success and b.success and sqp.fallbacks == 0
    np.testing.assert_allclose(b.states, a.states, atol=1e-3)
    # one SQP iteration cannot solve a cold start: fatrop takes over, and it is counted
    short = StablePushingMPC(PUSH, solver="sqp", solver_options=dict(max_iter=1))
    c = short.solve([0, 0, 0, 0.1, 0], [2.0, 1.0])
    assert c.success and short.fallbacks == 1 and "fatrop fallback" in c.status
    np.testing.assert_allclose(c.states, a.states, atol=1e-6)


def test_warm_start_reproduces_the_solution(casadi):
    from motioncone.planning import StablePushingMPC
    mpc = StablePushingMPC(PUSH, tolerance=1e-8)  # tight: the default 1e-6 leaves ~1e-4
    sol = mpc.solve([0, 0, 0, 0, 0], [3.0, 0.5])
    again = mpc.solve([0, 0, 0, 0, 0], [3.0, 0.5], warm=sol)
    assert again.success
    np.testing.assert_allclose(again.states, sol.states, atol=1e-5)
    shifted = sol.shifted(0.1, 0.1)
    np.testing.assert_allclose(shifted.states[:-1], sol.states[1:], atol=1e-12)


def test_margin_shrinks_the_constraint(casadi):
    from motioncone.planning import StablePushingMPC
    m = StablePushingMPC(PUSH, margin=0.5)
    assert m.problem.k_range == pytest.approx((-0.161028, 0.161028), abs=1e-6)
    sol = m.solve([0, 0, 0, 0, 0], [1.0, -2.0])
    v, w = sol.states[:, 3], sol.states[:, 4]
    assert np.all(np.abs(w) <= 0.161028 * v + 1e-7)


def test_obstacle_keeps_both_discs_out(casadi):
    from motioncone.planning import StablePushingMPC
    obs = EllipticalObstacle(1.6, 0.0, 0.2, 0.2)
    m = StablePushingMPC(PUSH, obstacles=[obs], robot_radius=0.3, object_radius=0.3)
    sol = m.solve([0, 0, 0, 0.3, 0.05], [3.0, 0.3])
    assert sol.success
    po = m.object_position(sol.states)
    assert np.all(obs.level(sol.states[1:, 0], sol.states[1:, 1], 0.3) >= 1 - 1e-6)
    assert np.all(obs.level(po[1:, 0], po[1:, 1], 0.3) >= 1 - 1e-6)


@pytest.mark.parametrize("kwargs, match", [
    (dict(horizon=0), "horizon"), (dict(dt=0.0), "dt"), (dict(solver="acados"), "solver"),
    (dict(margin=1.0), "margin"), (dict(smoothing=-1.0), "smoothing")])
def test_mpc_arguments_are_validated(casadi, kwargs, match):
    from motioncone.planning import StablePushingMPC
    with pytest.raises(ValueError, match=match):
        StablePushingMPC(PUSH, **kwargs)


def test_closed_loop_delivers_a_reachable_goal_without_sliding(mpc):
    from motioncone.planning.closed_loop import MPCController, push_metrics
    goal = np.array([[0.0, 1.0]])
    ctrl = MPCController(mpc, goal, start=(-2.0, 1.0, 0.0))
    tr = simulate_push(PUSH, v=np.zeros(1), duration=8.0, dt=0.05, controller=ctrl)
    (row,) = push_metrics(tr, goal, start=(-2.0, 1.0, 0.0), bounds=mpc.bounds,
                          records=ctrl.records)
    assert row["success"] and row["time"] < 8.0
    assert row["max_slide"] < 1e-9 and row["max_k_ratio"] <= 1.0 + 1e-6
    assert row["failures"] == 0


def test_reactive_baseline_pushes_straight_and_repositions_when_the_box_is_lost():
    from motioncone.planning import ReactivePushController, push_metrics
    goals = np.array([[0.0, 1.0]])
    ctrl = ReactivePushController(goals, d_ro=0.66, bumper_half_width=0.335,
                                  start=(-2.0, 1.0, 0.0))
    tr = simulate_push(PUSH, v=np.zeros(1), duration=8.0, dt=0.05, controller=ctrl)
    (row,) = push_metrics(tr, goals, start=(-2.0, 1.0, 0.0), records=ctrl.records)
    assert row["success"] and ctrl.contacts_lost == [0]
    # a box off the bumper's end starts a reposition: back off first
    lost = ReactivePushController([2.0, 0.0], d_ro=0.66, bumper_half_width=0.335)
    v, _, stop = lost(state_at(0.0, np.zeros((1, 3)), [[0.66, 0.5, 0.0]]))
    assert lost.contacts_lost == [1] and stop[0]  # it stops the push phase to reposition
    v, _, _ = lost(state_at(0.05, np.zeros((1, 3)), [[0.66, 0.5, 0.0]]))
    assert v[0] < 0


def test_task_frame_round_trip():
    from motioncone.planning import to_task_frame
    start = np.array([1.0, -2.0, 0.7])
    p = to_task_frame(start, np.array([[0.3, 0.4, 0.1], [0.0, 0.0, 0.0]]))
    np.testing.assert_allclose(p[1], start)
    np.testing.assert_allclose(np.hypot(*(p[0, :2] - start[:2])), 0.5)


def test_bench_plan_runs(casadi, capsys, monkeypatch):
    """``python benchmarks/bench_plan.py --steps 3 --quick --no-jit``, as __main__ in-process."""
    import runpy
    import sys
    from pathlib import Path
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_plan.py"
    monkeypatch.setattr(sys, "argv", [str(script), "--steps", "3", "--quick", "--no-jit"])
    try:
        runpy.run_path(str(script), run_name="__main__")
    except SystemExit as stop:
        assert stop.code in (0, None)
    out = capsys.readouterr().out
    assert "fatrop (default: tol 1e-6)" in out and "load average" in out


def test_a_warm_start_that_is_no_solution_is_refused(casadi):
    from motioncone.planning import StablePushingMPC
    from motioncone.planning.ltv_mpc import LTVPushingMPC

    for mpc, kind in ((StablePushingMPC(PUSH), "MPCSolution"), (LTVPushingMPC(PUSH),
                                                                "LTVSolution")):
        with pytest.raises(ValueError, match=f"warm must be an {kind}"):
            mpc.solve((0, 0, 0, 0, 0), (2, 0), warm="x")
