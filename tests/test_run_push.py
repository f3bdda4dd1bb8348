"""run_push in the real world: safe bounds from what is uncertain, noise, plants, the report."""

from __future__ import annotations

import json
import runpy
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH, PAPER_START
from motioncone.planning.limits import planning_bounds
from motioncone.planning.plants import Noise, TruePush
from motioncone.planning.run import DEFAULT_PLAN_MARGIN, delivery_bounds, run_push

ROOT = Path(__file__).resolve().parents[1]


def _mu(deg):
    return float(np.tan(np.radians(deg)))


def test_robust_bounds_are_inside_the_nominal_ones_and_the_low_frictions():
    """Over a friction range the bounds are those of its lowest friction (they grow with mu)."""
    nominal = delivery_bounds(PAPER_PUSH)
    safe = delivery_bounds(PAPER_PUSH, friction_range=np.radians((9.6, 14.4)))
    low = compute_curvature_bounds(replace(PAPER_PUSH, mu=_mu(9.6)))
    assert nominal.k_min < safe.k_min < 0.0 < safe.k_max < nominal.k_max
    assert float(safe.k_max) == pytest.approx(float(low.k_max), rel=1e-9)
    assert float(safe.k_min) == pytest.approx(float(low.k_min), rel=1e-9)
    assert float(nominal.k_max) == pytest.approx(float(planning_bounds(PAPER_PUSH).k_max))


def test_floor_friction_gives_the_steady_turn_at_the_speed_limit():
    turn = delivery_bounds(PAPER_PUSH, floor_friction=0.5)
    assert float(turn.k_max) == pytest.approx(
        float(planning_bounds(PAPER_PUSH, speed=0.5, floor_friction=0.5).k_max))
    slow = delivery_bounds(PAPER_PUSH, floor_friction=0.5, speed=0.2)
    assert turn.k_max < slow.k_max < delivery_bounds(PAPER_PUSH).k_max
    both = delivery_bounds(PAPER_PUSH, friction_range=np.radians((9.6, 14.4)), floor_friction=0.5)
    assert both.k_max < min(turn.k_max, delivery_bounds(
        PAPER_PUSH, friction_range=np.radians((9.6, 14.4))).k_max)


@pytest.mark.parametrize("kw, name", [
    (dict(friction_range=(0.25, 0.16)), "friction_range"),
    (dict(friction_range=(9.6, 14.4)), "angles are radians"),
    (dict(friction_range=(5.0,)), "friction_range"),
    (dict(speed=0.3), "speed"),
    (dict(floor_friction=-1.0), "floor_friction"),
])
def test_delivery_bounds_reject_bad_input(kw, name):
    with pytest.raises(ValueError, match=name):
        delivery_bounds(PAPER_PUSH, **kw)


@pytest.mark.parametrize("kw, name", [
    (dict(plant="gazebo"), "plant"), (dict(noise=(0.01, 1.0)), "noise"),
    (dict(true_push=9.6), "true_push"), (dict(seed=-1), "seed"),
    (dict(plan_margin=1.0), "plan_margin"), (dict(plan_margin=-0.1), "plan_margin"),
    (dict(plan_margin=float("nan")), "plan_margin"),
    (dict(robot="husky"), "robot must be a motioncone.cases.Robot"),
    (dict(progress=3), "progress must be callable"), (dict(replan="no"), "replan must be"),
])
def test_run_push_rejects_bad_knobs(kw, name):
    with pytest.raises(ValueError, match=name):
        run_push(PAPER_PUSH, PAPER_START, (0.0, 1.0), **kw)


@pytest.fixture(scope="module")
def casadi():
    return pytest.importorskip("casadi")


@pytest.mark.slow
def test_robust_bounds_deliver_a_box_on_lower_friction_without_a_slide(casadi):
    """True friction 9.6 deg, planned as 9.6-14.4 deg: goal b delivered, the box never slides."""
    run = run_push(PAPER_PUSH, PAPER_START, (2.0, 0.0), friction_range=np.radians((9.6, 14.4)),
                   true_push=TruePush(friction_angle=np.radians(9.6)))
    rep = run.report
    assert run.success and rep["max_slide"] <= 1e-3
    safe = delivery_bounds(PAPER_PUSH, friction_range=np.radians((9.6, 14.4)))
    assert rep["bounds"] == {"k_min": float(safe.k_min), "k_max": float(safe.k_max)}
    for key in ("replans", "plant", "bounds", "robot", "goal_heading_error"):
        assert key in rep
    assert rep["plant"] == "sim" and rep["robot"] == "husky" and rep["replans"] == 0
    json.dumps({k: str(v) if hasattr(v, "value") else v for k, v in rep.items()})


@pytest.mark.slow
def test_noise_and_latency_runs_are_reproduced_by_their_seed(casadi):
    """A straight delivery (goal d) under 1 cm / 1 deg noise and one period of latency."""
    noise = Noise(pose=(0.01, np.radians(1.0)), latency=1)
    a, b, c = (run_push(PAPER_PUSH, PAPER_START, (0.0, 1.0), noise=noise, seed=s)
               for s in (5, 5, 6))
    assert a.success and c.success
    assert np.array_equal(a.object_W, b.object_W)
    assert not np.array_equal(a.object_W, c.object_W)
    # the first command reaches the robot one period late
    v = a.trajectory.command[0, :, 0]
    assert np.all(v[:5] == 0.0) and v[5] > 0.0


@pytest.mark.slow
def test_success_rate_quick_study_runs(casadi, capsys, monkeypatch):
    """``python benchmarks/success_rate.py --quick --json``, run as __main__ in-process."""
    monkeypatch.setattr(sys, "argv", ["success_rate.py", "--quick", "--json"])
    with pytest.raises(SystemExit) as stop:
        runpy.run_path(str(ROOT / "benchmarks" / "success_rate.py"), run_name="__main__")
    assert stop.value.code == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["level"] for r in rows] == ["none", "1cm"]
    assert all(r["success_rate"] == 1.0 and r["max_slide"] < 5e-3 for r in rows)


@pytest.mark.parametrize("kw, name", [
    (dict(goal=(0.0, 1.0, 0.0)), "goal"), (dict(goal_symmetry="pi"), "goal_symmetry"),
    (dict(workspace=(-5, 5, -5, 5)), "workspace"), (dict(plan_margin=0.1), "plan_margin"),
])
def test_the_local_planner_refuses_what_it_cannot_honour(kw, name):
    kw = {"goal": (0.0, 1.0), **kw}
    with pytest.raises(ValueError, match=name):
        run_push(PAPER_PUSH, PAPER_START, kw.pop("goal"), planner="local", **kw)


def test_a_saved_run_reads_back_without_its_batch_axis(tmp_path):
    """A run delivered at its start (nothing planned) saved as csv and npz with its scene."""
    box = (PAPER_START[0] + 0.66, PAPER_START[1])
    run = run_push(PAPER_PUSH, PAPER_START, box)
    assert str(run.status) == "delivered_at_start"
    assert run.report["bounds"]["k_max"] == pytest.approx(
        float(planning_bounds(PAPER_PUSH).k_max))
    header = run.save(tmp_path / "run.csv").read_text().splitlines()[0]
    assert header == ("t,robot_x,robot_y,robot_theta,box_x,box_y,box_theta,v,omega,mode,"
                      "contact,face,phase")
    with np.load(run.save(tmp_path / "run.npz")) as z:
        assert z["robot_W"].shape == (len(run.t), 3)
        assert np.allclose(z["robot_W"][0], PAPER_START)
        assert float(z["depth"]) == 0.32 and float(z["width"]) == 0.48
        assert z["goal"].tolist() == list(box) and z["workspace"].tolist() == [-3, 3, -3, 3]
        assert json.loads(str(z["report"]))["plant"] == "sim"


@pytest.mark.parametrize("planner", ["global", "local"])
def test_both_planners_call_a_box_already_at_its_goal_delivered_at_start(casadi, planner):
    box = (PAPER_START[0] + 0.66, PAPER_START[1] + 0.05)  # 5 cm off: within 0.1 m
    run = run_push(PAPER_PUSH, PAPER_START, box, planner=planner)
    assert str(run.status) == "delivered_at_start" and run.success
    assert run.report["time"] == 0.0 and run.report["distance"] == 0.0
    far = (PAPER_START[0] + 0.66, PAPER_START[1] + 0.2)  # 20 cm off: it has to be pushed
    if planner == "local":
        assert str(run_push(PAPER_PUSH, PAPER_START, far, planner="local",
                            duration=0.5).status) != "delivered_at_start"


@pytest.mark.slow
def test_a_box_off_the_bumpers_centre_is_delivered(casadi):
    """The true box 9 cm off the bumper's centre at the start: delivered within 3 cm."""
    run = run_push(PAPER_PUSH, PAPER_START, (0.0, 1.0), true_push=TruePush(box_offset=0.09))
    start_R = run.trajectory.object_R[0, 0]
    assert start_R[1] == pytest.approx(0.09)
    assert run.success and run.report["final_distance"] <= 0.03


@pytest.mark.slow
def test_a_delivery_on_mujoco_plans_for_the_engines_floor(casadi):
    """On MuJoCo the bounds default to the steady turn on the engine's floor (0.5)."""
    pytest.importorskip("mujoco")
    run = run_push(PAPER_PUSH, PAPER_START, (0.0, 1.0), plant="mujoco")
    rep = run.report
    assert rep["plant"] == "mujoco" and run.success
    turn = planning_bounds(PAPER_PUSH, speed=0.5, floor_friction=0.5)
    assert rep["bounds"]["k_max"] == pytest.approx(float(turn.k_max))
    assert rep["max_slide"] <= 2e-3


@pytest.mark.slow
def test_a_plan_margin_plans_inside_the_bounds_the_trackers_hold(casadi):
    """plan_margin=0.2: every planned segment within 80 % of the half-width about the
    bounds' middle (symmetric here: 0.8 k'), the report on the full bounds; with robust
    bounds it is those that are shrunk."""
    full = planning_bounds(PAPER_PUSH)
    run = run_push(PAPER_PUSH, PAPER_START, (2.0, -1.0), plan_margin=0.2)
    assert run.success and run.report["plan_margin"] == 0.2
    assert run.report["bounds"] == {"k_min": float(full.k_min), "k_max": float(full.k_max)}
    mid, half = 0.5 * (full.k_min + full.k_max), 0.5 * (full.k_max - full.k_min)
    (phase,) = run.plan.phases
    assert phase.bounds == pytest.approx((mid - 0.8 * half, mid + 0.8 * half), rel=1e-12)
    curvatures = [abs(seg.curvature) for seg in phase.path.segments]
    assert max(curvatures) <= 0.8 * float(full.k_max) * (1 + 1e-12)
    # the full plan turns harder than the margin allows: the margin changed the plan
    from motioncone.planning.reposition import plan_repositioning_push

    nominal = plan_repositioning_push(PAPER_PUSH, PAPER_START, (2.0, -1.0),
                                      workspace=(-3.0, 3.0, -3.0, 3.0))
    assert max(abs(seg.curvature) for ph in nominal.phases
               for seg in ph.path.segments) > 0.8 * float(full.k_max)
    robust = delivery_bounds(PAPER_PUSH, friction_range=np.radians((9.6, 14.4)))
    run = run_push(PAPER_PUSH, PAPER_START, (2.0, -1.0), plan_margin=0.2,
                   friction_range=np.radians((9.6, 14.4)))
    assert run.report["bounds"]["k_max"] == pytest.approx(float(robust.k_max), rel=1e-12)
    (phase,) = run.plan.phases
    assert phase.bounds == pytest.approx(tuple(float(k) for k in robust.shrunk(0.2)),
                                         rel=1e-12)


@pytest.mark.slow
def test_the_global_planner_plans_inside_the_held_bounds_by_default(casadi):
    """Without plan_margin the global run plans with the bounds shrunk by
    DEFAULT_PLAN_MARGIN (0.1) and holds the full ones; plan_margin=0 plans at the full
    bounds; the local NMPC, which has no plan, reports 0."""
    full = planning_bounds(PAPER_PUSH)
    run = run_push(PAPER_PUSH, PAPER_START, (2.0, -1.0))
    assert DEFAULT_PLAN_MARGIN == 0.1 and run.report["plan_margin"] == DEFAULT_PLAN_MARGIN
    assert run.success
    (phase,) = run.plan.phases
    assert phase.bounds == pytest.approx(tuple(float(k) for k in full.shrunk(0.1)), rel=1e-12)
    assert max(abs(seg.curvature) for seg in phase.path.segments) <= \
        0.9 * float(full.k_max) * (1 + 1e-12)
    at_bounds = run_push(PAPER_PUSH, PAPER_START, (2.0, -1.0), plan_margin=0)
    assert at_bounds.report["plan_margin"] == 0.0
    assert at_bounds.plan.phases[0].bounds == pytest.approx(
        (float(full.k_min), float(full.k_max)), rel=1e-12)
    local = run_push(PAPER_PUSH, PAPER_START, (2.0, 1.0), planner="local", duration=0.2)
    assert local.report["plan_margin"] == 0.0


@pytest.mark.slow
def test_a_global_runs_violation_is_against_the_true_push(casadi):
    """The bumper's friction 9.6 deg where the planner's is 12: the NMPC holds the 12 deg
    bounds, so against the true push its turns violate the bounds and the box slides
    (the simulator, independently); with the robust bounds over 9.6-14.4 deg nothing
    violates the true push's bounds and nothing slides."""
    low = TruePush(friction_angle=np.radians(9.6))
    nominal = run_push(PAPER_PUSH, PAPER_START, (2.0, 0.0), true_push=low).report
    assert nominal["max_slide"] > 0.01
    assert nominal["max_constraint_violation"] > 1e-3
    robust = run_push(PAPER_PUSH, PAPER_START, (2.0, 0.0), true_push=low,
                      friction_range=np.radians((9.6, 14.4))).report
    assert robust["max_slide"] < 1e-6 and robust["max_constraint_violation"] < 1e-9


def test_a_goal_symmetry_with_a_goal_position_changes_nothing():
    """The symmetry is of a heading: a goal position has none, and delivers as without."""
    pytest.importorskip("casadi")
    goal = (PAPER_START[0] + 0.66 + 0.5, PAPER_START[1])
    plain, symmetric = (run_push(PAPER_PUSH, PAPER_START, goal, **kw)
                        for kw in ({}, {"goal_symmetry": "pi"}))
    assert plain.success and symmetric.success
    assert symmetric.report["time"] == plain.report["time"]
