"""The delivery's loop is closed on the box, in closed loop in the simulator.

A box off the bumper's centre is measured and steered to its goal; each step starts in the
world the previous one left; repositionings are driven within the robot's limits; a box
knocked off its path is planned for again from where it lies.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("casadi")

from motioncone import PushConfiguration, compute_curvature_bounds  # noqa: E402
from motioncone.cases import PAPER_PUSH, PAPER_WORKSPACE  # noqa: E402
from motioncone.planning.closed_loop import MPCController  # noqa: E402
from motioncone.planning.execute import (  # noqa: E402
    MAX_REPLANS,
    SLIDE_THRESHOLD,
    execute_plan,
    repositioning_controller,
)
from motioncone.planning.limits import RobotLimits  # noqa: E402
from motioncone.planning.mpc import StablePushingMPC  # noqa: E402
from motioncone.planning.plants import TruePush  # noqa: E402
from motioncone.planning.reposition import PushPhase, plan_repositioning_push  # noqa: E402
from motioncone.planning.run import run_push  # noqa: E402
from motioncone.poses import wrap_angle  # noqa: E402
from motioncone.sim import SimState, simulate_push  # noqa: E402

START = np.array([-2.0, 1.0, 0.0])
GOAL = np.array([0.0, 1.0])


def off_centre(y_o: float) -> PushConfiguration:
    """The paper's push with the box ``y_o`` off the bumper's centre."""
    geometry = {k: v for k, v in PAPER_PUSH.geometry.items() if k != "contact"}
    return PushConfiguration(PAPER_PUSH.mu, **dict(geometry, y_o=y_o))


class NMPCPhases:
    """Per push phase, the NMPC of its face tracking the phase's box path."""

    def __init__(self, measure_contact: bool = True) -> None:
        self.measure_contact = measure_contact
        self.controllers: list[MPCController] = []

    def __call__(self, phase: PushPhase, push: PushConfiguration) -> MPCController:
        ctrl = MPCController(StablePushingMPC(push), phase.box_pose[:2], reference=phase.path,
                             tolerance=0.03, period=0.05,
                             measure_contact=self.measure_contact)
        self.controllers.append(ctrl)
        return ctrl


@pytest.fixture(scope="module")
def plan():
    return plan_repositioning_push(PAPER_PUSH, START, GOAL, workspace=PAPER_WORKSPACE)


def final_error(run) -> float:
    """The box's distance from the goal, read from the last simulated state."""
    box = run.trajectory.object_W[0, -1, :2]
    return float(np.hypot(*(box - GOAL)))


_DELIVERIES: dict = {}


def delivery(plan, y_o):
    """The plan executed by the NMPC measuring the contact, the box ``y_o`` off centre, with
    its controllers (once per module: the tests read different parts of one run)."""
    if y_o not in _DELIVERIES:
        phases = NMPCPhases()
        run = execute_plan(PAPER_PUSH, plan, controller=phases, workspace=PAPER_WORKSPACE,
                           replan=False,
                           start=SimState.flush(off_centre(y_o), robot_W=START[None]))
        _DELIVERIES[y_o] = run, phases
    return _DELIVERIES[y_o]


@pytest.mark.parametrize("y_o", [0.06, 0.09, 0.11])
def test_a_box_off_the_bumper_centre_is_delivered_within_3_cm(plan, y_o):
    """The NMPC models the measured contact: the box, not the point ahead of the axle."""
    run, _ = delivery(plan, y_o)
    assert run.success
    assert final_error(run) <= 0.03
    assert run.max_slide < 1e-6


def test_without_measuring_the_contact_the_offset_stays(plan):
    """Modelled at the nominal contact, the box ends about its offset off the goal."""
    run = execute_plan(PAPER_PUSH, plan, controller=NMPCPhases(measure_contact=False),
                       workspace=PAPER_WORKSPACE, replan=False,
                       start=SimState.flush(off_centre(0.09), robot_W=START[None]))
    assert final_error(run) > 0.07


def test_the_bounds_held_are_those_of_the_measured_contact(plan):
    """Each period the controller holds the bounds of the push at the measured y_o."""
    _, phases = delivery(plan, 0.11)
    t, d_ro, y_o, yaw, k_min, k_max = phases.controllers[0].records[0].contacts[-1]
    assert d_ro == pytest.approx(0.66, abs=1e-9)
    assert y_o == pytest.approx(0.11, abs=1e-9)
    # the face [-0.13, 0.35] meets the bumper [-0.335, 0.335] on [-0.24, 0.225] in O
    truth = compute_curvature_bounds(PAPER_PUSH.mu, 0.66, y_o=0.11, depth=0.32, width=0.48,
                                     contact=(-0.24, 0.225))
    assert (k_min, k_max) == pytest.approx((float(truth.k_min), float(truth.k_max)))
    assert (k_min, k_max) != pytest.approx(
        (float(compute_curvature_bounds(PAPER_PUSH).k_min),
         float(compute_curvature_bounds(PAPER_PUSH).k_max)))


def test_mpc_solve_models_the_given_offset():
    """The plan's box positions are the robot's poses carried by the offset passed."""
    mpc = StablePushingMPC(PAPER_PUSH)
    sol = mpc.solve([0, 0, 0, 0, 0], [2.0, 0.5], offset=(0.66, 0.1))
    assert sol.success
    # an object at y_o = 0.1 reaching towards y = 0.5 is planned with its own offset: the
    # robot's final pose carries it there, the nominal model would leave it 0.1 off
    states = sol.states
    modelled = mpc.object_position(states[-1], offset=(0.66, 0.1))
    c, s = np.cos(states[-1, 2]), np.sin(states[-1, 2])
    by_hand = states[-1, :2] + [0.66 * c - 0.1 * s, 0.66 * s + 0.1 * c]
    assert modelled == pytest.approx(by_hand)
    nominal = mpc.solve([0, 0, 0, 0, 0], [2.0, 0.5])
    assert not np.allclose(nominal.states[-1, :2], states[-1, :2], atol=1e-3)


@pytest.fixture(scope="module")
def two_phases():
    """Goal (0, -1): a push, a repositioning to face 3, a push; the box 5 cm off centre."""
    plan = plan_repositioning_push(PAPER_PUSH, START, (0.0, -1.0), workspace=PAPER_WORKSPACE)
    assert [type(s).__name__ for s in plan.steps] == ["PushPhase", "Repositioning",
                                                       "PushPhase"]
    run = execute_plan(PAPER_PUSH, plan, controller=NMPCPhases(), workspace=PAPER_WORKSPACE,
                       replan=False,
                       start=SimState.flush(off_centre(0.05), robot_W=START[None]))
    return plan, run


def test_each_step_starts_where_the_previous_one_left_the_world(two_phases):
    """No re-seating: robot and box of a step's first state are the previous step's last."""
    _, run = two_phases
    first = run.steps[0].trajectory
    assert first.object_R[0, 0, 1] == pytest.approx(0.05)  # the true offset, not 0
    for before, after in zip(run.steps[:-1], run.steps[1:], strict=True):
        a, b = before.trajectory, after.trajectory
        np.testing.assert_array_equal(a.robot_W[0, -1], b.robot_W[0, 0])
        box_a, box_b = a.object_W[0, -1], b.object_W[0, 0]
        np.testing.assert_allclose(box_a[:2], box_b[:2], rtol=0, atol=1e-12)
        assert abs(wrap_angle(box_a[2] - box_b[2])) < 1e-12  # the same yaw, maybe 2 pi on


def test_a_repositioning_is_driven_within_the_robots_limits(two_phases):
    """The drive's speeds and accelerations, read from the simulated poses, keep the limits."""
    _, run = two_phases
    rep = run.steps[1]
    assert rep.kind == "reposition" and rep.min_gap > 0  # the body never touched the box
    tr = rep.trajectory
    lim = RobotLimits()
    period = 0.05
    every = int(round(period / float(tr.t[1] - tr.t[0])))
    poses = tr.robot_W[0, ::every]
    d = np.diff(poses, axis=0)
    v = (np.cos(poses[:-1, 2]) * d[:, 0] + np.sin(poses[:-1, 2]) * d[:, 1]) / period
    w = np.diff(np.unwrap(poses[:, 2])) / period
    assert np.max(np.abs(v)) <= lim.v_max + 1e-3
    assert np.max(np.abs(w)) <= lim.omega_max + 1e-3
    assert np.max(np.abs(np.diff(v))) / period <= lim.a_max + 0.05
    assert np.max(np.abs(np.diff(w))) / period <= lim.alpha_max + 0.05
    # the box stayed where the push left it, but for the docking's nudge (under 2 mm)
    assert np.hypot(*(tr.object_W[0, -1, :2] - tr.object_W[0, 0, :2])) < 2e-3
    assert tr.contact[0, -1] == 2  # docked: the face flush on the bumper
    assert run.success and run.max_slide < 1e-3


def test_repositioning_controller_arrives_at_its_last_pose():
    """Backing off, turning in place: the robot ends on the last pose, at rest."""
    poses = np.array([[0.0, 0.0, 0.0], [-0.5, 0.0, 0.0], [-0.5, 0.0, np.pi / 2],
                      [-0.5, 0.5, np.pi / 2]])
    ctrl = repositioning_controller(poses, docking=False)
    push = PAPER_PUSH
    start = SimState.against(push, (5.0, 5.0, 0.0))  # a box far away: nothing touched
    start = SimState(0.0, np.zeros((1, 3)), start.object_W, start.face, start.mode,
                     start.contact, start.command, start.contact_lost, start.contact_made,
                     start.blocked)
    tr = simulate_push(push, v=np.zeros(1), duration=ctrl.duration + 3.0, dt=0.01,
                       controller=ctrl, start=start, control_period=0.05)
    end = tr.robot_W[0, -1]
    assert tr.stopped
    assert np.hypot(*(end[:2] - poses[-1, :2])) < 0.01
    assert abs(end[2] - poses[-1, 2]) < np.radians(1.0)


def test_a_knocked_box_is_replanned_and_delivered(plan):
    """Knocked 15 cm sideways near the end of the push, the box is planned for again."""
    knock = [(3.0, 0.0, 0.15, 0.0)]
    run = execute_plan(PAPER_PUSH, plan, controller=NMPCPhases(), workspace=PAPER_WORKSPACE,
                       disturbances=knock)
    assert run.replans >= 1
    assert "off its path" in run.steps[0].left_plan
    assert [s.plan_index for s in run.steps][0] == 0
    assert max(s.plan_index for s in run.steps) == run.replans
    assert run.success and final_error(run) <= 0.03
    assert not run.touched and run.max_slide < 1e-3
    # the knock is in the simulated world: the box jumped 15 cm at t = 3 s
    tr = run.trajectory
    jump = np.hypot(*np.diff(tr.object_W[0, :, :2], axis=0).T)
    assert jump.max() == pytest.approx(0.15, abs=1e-3)
    assert tr.t[int(np.argmax(jump)) + 1] == pytest.approx(3.0, abs=0.011)


def test_without_replanning_the_knock_is_not_corrected(plan):
    """The same knock without replanning: the push runs out of room to correct it."""
    run = execute_plan(PAPER_PUSH, plan, controller=NMPCPhases(), workspace=PAPER_WORKSPACE,
                       disturbances=[(3.0, 0.0, 0.15, 0.0)], replan=False)
    assert run.replans == 0
    assert final_error(run) > 0.05


def test_bad_disturbance_and_start_are_rejected(plan):
    with pytest.raises(ValueError, match="disturbances"):
        execute_plan(PAPER_PUSH, plan, disturbances=[(1.0, 0.1)])
    with pytest.raises(ValueError, match="start"):
        execute_plan(PAPER_PUSH, plan, start=SimState.flush(PAPER_PUSH))
    with pytest.raises(ValueError, match="plant"):
        execute_plan(PAPER_PUSH, plan, plant=object())


class LowFriction:
    """A plant whose bumper friction is half the planner's: turns at the bounds slide."""

    name = "sim"

    def run(self, push, start, controller, *, duration, control_period):
        true = PushConfiguration(0.5 * push.mu, **push.geometry)
        return simulate_push(true, v=np.zeros(start.shape), duration=duration, dt=0.01,
                             controller=controller, start=start,
                             control_period=control_period, body=None)


def test_a_slide_on_the_bumper_is_detected_and_replanned():
    """On a plant with less friction than planned the box slides; the slide is measured."""
    plan = plan_repositioning_push(PAPER_PUSH, START, (2.0, -1.0), faces=(0,),
                                   workspace=PAPER_WORKSPACE)
    run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, plant=LowFriction(),
                       max_replans=1)
    assert "slid" in run.steps[0].left_plan
    assert run.replans == 1 and run.steps[-1].plan_index == 1
    # the slide that stopped the step, read from its trajectory: over the 2 cm threshold
    tr = run.steps[0].trajectory
    moved = np.hypot(*(tr.object_R[0, -1, :2] - tr.object_R[0, 0, :2]))
    assert 0.02 < moved < 0.03


def test_a_cut_push_with_no_plan_to_replace_it_carries_on_to_its_end():
    """The box knocked 1.9 m aside, half out of the workspace: no plan from there, so the
    push's own controller (built once) carries on to the end of its path."""
    from motioncone.planning.execute import path_tracking_controller

    plan = plan_repositioning_push(PAPER_PUSH, START, (2.0, 1.0), workspace=PAPER_WORKSPACE)
    built, seen = [], []

    def tracker(phase, push):
        built.append(phase)
        inner = path_tracking_controller(phase.path, phase.bounds, push=push)

        def controller(state):
            seen.append(float(state.t))
            return inner(state)
        return controller

    run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, controller=tracker,
                       disturbances=[(2.0, 0.0, 1.9, 0.0)])
    cut, rest = run.steps
    assert "off its path" in cut.left_plan and not cut.resumed
    assert rest.kind == "push" and rest.resumed and rest.face == cut.face == 0
    assert run.replans == 0 and rest.plan_index == 0 and rest.left_plan == ""
    assert len(built) == 1  # the same controller, not a new one
    # its clock goes on: the rest starts when the cut part ended, no time runs backwards
    assert rest.trajectory.t[0] == pytest.approx(cut.time)
    assert np.all(np.diff(seen) >= 0) and seen[-1] == pytest.approx(cut.time + rest.time,
                                                                      abs=0.06)
    # the rest starts where the cut stopped and the robot ends at the plan's path end
    np.testing.assert_allclose(rest.poses[0], cut.poses[-1], atol=1e-9)
    (phase,) = plan.phases
    assert np.hypot(*(rest.poses[-1, :2] - phase.path.end[:2])) < 0.02
    assert cut.distance + rest.distance == pytest.approx(phase.length, rel=0.02)


def test_once_the_replans_are_used_up_no_push_is_cut():
    """max_replans=0 on a plant with half the friction: the box slides 2 cm and more, but
    with no plan to be made again the push runs on to its path's end, uncut."""
    plan = plan_repositioning_push(PAPER_PUSH, START, (2.0, -1.0), faces=(0,),
                                   workspace=PAPER_WORKSPACE)
    run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, plant=LowFriction(),
                       max_replans=0)
    (step,) = run.steps
    assert step.left_plan == "" and not step.resumed and step.max_slide > SLIDE_THRESHOLD
    (phase,) = plan.phases
    assert np.hypot(*(step.poses[-1, :2] - phase.path.end[:2])) < 0.02


def test_replanning_takes_the_robot_among_the_planners_options():
    """A robot given in the planner's options (as run_push does) is the one re-planned with."""
    from motioncone.cases import HUSKY

    plan = plan_repositioning_push(PAPER_PUSH, START, (0.0, 1.0), workspace=PAPER_WORKSPACE)
    runs = [execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, planner_options=opt,
                         disturbances=[(1.5, 0.0, -0.15, 0.0)])
            for opt in ({}, {"robot": HUSKY})]
    assert runs[0].replans == runs[1].replans >= 1
    assert runs[0].final_distance == runs[1].final_distance


@pytest.mark.slow
def test_goal_c_on_a_lower_friction_plant_is_delivered_by_its_last_uncut_push():
    """True friction 9.6 deg, the nominal 12 deg bounds: each plan made again slides
    again; the last, with no re-plan left, is not cut and delivers."""
    run = run_push(PAPER_PUSH, START, (2.0, -1.0),
                   true_push=TruePush(friction_angle=np.radians(9.6)))
    assert run.report["replans"] == MAX_REPLANS and run.report["pushes_carried_on"] == 0
    assert run.report["max_slide"] > SLIDE_THRESHOLD
    # the plan's one push, then one per re-plan, the last run to its end
    assert run.segments == (("push", 0),) * (MAX_REPLANS + 1)
    assert run.success and run.report["final_distance"] < 0.05


def test_a_repositioning_with_no_way_round_the_box_is_planned_again_before_it_drives():
    """An obstacle the plan did not know stands where the robot would meet face 3: the
    rest is planned again from the measured world, and the run stays clear of it."""
    from motioncone.planning import EllipticalObstacle
    from motioncone.planning.reposition import Repositioning, repositioning_path

    plan = plan_repositioning_push(PAPER_PUSH, START, (0.0, -1.0), workspace=PAPER_WORKSPACE)
    rep = plan.steps[1]
    assert isinstance(rep, Repositioning) and rep.to_face == 3
    obstacle = [EllipticalObstacle(-1.3, 2.2, 0.2, 0.2, 0.0)]
    # the plan's own way runs into it, and no way round the box avoids it
    assert not execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, obstacles=obstacle,
                            replan=False).clear_of_obstacles
    assert repositioning_path(PAPER_PUSH, rep.box, 0, 3, workspace=PAPER_WORKSPACE,
                              obstacles=obstacle) is None
    run = execute_plan(PAPER_PUSH, plan, workspace=PAPER_WORKSPACE, obstacles=obstacle)
    assert run.replans == 1 and run.steps[0].plan_index == 0
    assert all(s.plan_index == 1 for s in run.steps[1:])
    assert run.clear_of_obstacles and run.in_workspace and not run.touched
    assert all(s.replanned for s in run.steps) and run.success
