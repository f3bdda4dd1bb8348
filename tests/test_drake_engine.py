"""The second engine, Drake: the same push, the same measurement, its own contact model.

These checks run where Drake's wheel exists (``pip install ".[drake]"``, Linux and
macOS); elsewhere they are skipped with that reason. Each is one short push: inside the
exact bounds the box stays on the bumper, outside them it slides the way the mechanics
says, and the engine is chosen by name in the sweep and as a plant.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH
from motioncone.sim import simulate_push
from motioncone.validation.drake_engine import DrakeSettings
from motioncone.validation.run import REFERENCE_TIME
from motioncone.validation.sweep import ENGINES, exact_push, quick_cases

pytest.importorskip("pydrake", reason="Drake's wheel is not installed (the 'drake' extra: "
                                      "Linux and macOS only)")

from motioncone.validation.drake_engine import build_drake_scene, run_arc_drake  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
K_EXACT = float(compute_curvature_bounds(exact_push(PAPER_PUSH)).k_max)


@pytest.fixture(scope="module")
def scene():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return build_drake_scene(PAPER_PUSH)


def test_inside_the_bounds_the_box_rides_the_bumper(scene):
    """At 0.8 k' (exact surface) the box stays put on the bumper: under 1 mm in 1.5 s."""
    r = run_arc_drake(scene, 0.8 * K_EXACT, duration=1.5, record_every=100)
    assert r.slid_distance < 1e-3
    assert r.trajectory.contact[-1] == 2  # still touching, flush
    # it went round the arc with the robot: O ahead of the wheel axis by d_ro throughout
    assert np.allclose(r.object_R[:, 0], float(PAPER_PUSH.d_ro), atol=2e-3)


def test_the_bumper_pushes_the_box_at_every_step(scene):
    """Beyond the bound the box slides along the bumper but never leaves it: the face
    contact carries load at every engine step (after the first, which starts from the box
    placed flush with no compression), and O stays d_ro ahead of the wheel axis."""
    r = run_arc_drake(scene, 1.3 * K_EXACT, duration=0.25, record_every=1)
    dt = scene.settings.timestep
    assert len(r.t) == int(round(0.25 / dt)) + 1  # every step recorded
    pushing = r.trajectory.contact[r.t > 1.5 * dt]
    assert np.all(pushing > 0), f"no bumper contact at t = {r.t[r.t > 1.5 * dt][pushing == 0]}"
    # the contact's compression is microns: a box that coasted off would be tens ahead
    assert np.all(np.abs(r.object_R[:, 0] - float(PAPER_PUSH.d_ro)) < 2e-5)


def test_the_face_contact_ends_where_the_push_says():
    """The row of face spheres spans the push's contact: on a short bumper off-centre its
    ends are the bumper's (the contact-limited bound moves about 5 % per millimetre)."""
    from motioncone.validation.sweep import full_cases

    push = {c.name: c for c in full_cases()}["bumper"].push
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = build_drake_scene(push)
    inspector = sc.diagram.GetSubsystemByName("scene_graph").model_inspector()
    ys = [inspector.GetPoseInFrame(g).translation()[1]
          for g in sc.plant.GetCollisionGeometriesForBody(sc.plant.get_body(sc.box.index()))
          if inspector.GetName(g).split("::")[-1].startswith("face")]
    lo, hi = (float(c) for c in np.asarray(push.contact))  # a uniform box: its frame is O's
    assert len(ys) >= (hi - lo) / sc.settings.face_spacing
    assert min(ys) == pytest.approx(lo, abs=1e-12) and max(ys) == pytest.approx(hi, abs=1e-12)
    assert np.diff(np.sort(ys)).max() <= sc.settings.face_spacing + 1e-12


def _recoil(scene, steps=100):
    """The driven robot's velocity error and the push's load per step, straight at 0.05 m/s."""
    from motioncone.validation.drake_engine import _Run

    run = _Run(scene)
    run.place_box()
    plant, dt = scene.plant, scene.settings.timestep
    for _ in range(100):  # settle
        run.set_robot(np.zeros(3), np.zeros(3))
        run.step()
    recoil, load = [], []
    for i in range(steps):  # straight at 0.05 m/s, the box on the bumper
        twist = np.array([0.05, 0.0, 0.0])
        run.set_robot([0.05 * i * dt, 0.0, 0.0], twist)
        run.step()
        recoil.append(np.abs(plant.GetVelocities(run.ctx, scene.robot) - twist).max())
        load.append(-plant.get_generalized_contact_forces_output_port(scene.robot)
                    .Eval(run.ctx)[0])
    return recoil, load


def test_the_bumper_load_does_not_move_the_driven_robot(scene):
    """The robot is driven: within a step the push's load (about mu_g m g = 49 N) changes
    its velocity by impulse / mass, F dt / m, well under the box's slip near the
    threshold (1e-4 m/s): under 1e-6 m/s."""
    recoil, load = _recoil(scene)
    mass, dt = scene.settings.robot_mass, scene.settings.timestep
    assert max(load[50:]) > 0.4 * 9.81 * scene.settings.mass  # the push carries the load
    assert max(recoil[50:]) < 1e-6
    assert recoil[-1] == pytest.approx(load[-1] * dt / mass, rel=0.05)  # Newton


def test_the_robot_has_the_mass_it_is_given():
    """A lighter robot recoils by F dt / m of its own mass (here 1e4 kg: about 5e-6 m/s)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        light = build_drake_scene(PAPER_PUSH, DrakeSettings(robot_mass=1e4))
    recoil, load = _recoil(light, steps=60)
    assert recoil[-1] == pytest.approx(load[-1] * light.settings.timestep / 1e4, rel=0.05)
    assert recoil[-1] > 1e-6


def test_outside_the_bounds_it_slides_the_way_the_simulator_says(scene):
    """At 1.3 k' the box slides along the bumper, to the simulator's side, about as far."""
    k = 1.3 * K_EXACT
    r = run_arc_drake(scene, k, duration=1.5, record_every=100)
    tr = simulate_push(exact_push(PAPER_PUSH), v=0.05, omega=k * 0.05, duration=1.5, dt=0.01)
    i_ref = int(round(REFERENCE_TIME / 0.01))
    sim_y = float(tr.object_R[-1, 1] - tr.object_R[i_ref, 1])
    assert abs(sim_y) > 1e-3 and r.slid_distance > 1e-3
    # the same side along the bumper, within a factor of two of the quasi-static slide
    assert np.sign(r.slide) == np.sign(sim_y)
    assert 0.5 * abs(sim_y) < abs(r.slide) < 2.0 * abs(sim_y)
    # a full face slides along the bumper flush: no turn on it
    assert abs(r.yaw) < 1e-3


def test_the_engine_is_chosen_by_name():
    assert ENGINES == ("mujoco", "drake")
    from motioncone.validation.sweep import engine_arc

    with pytest.raises(ValueError, match="engine must be one of"):
        engine_arc(quick_cases()[0], "bullet")
    with pytest.raises(ValueError, match="stiction_tolerance"):
        DrakeSettings(stiction_tolerance=0.0)
    with pytest.raises(ValueError, match="approximation"):
        DrakeSettings(approximation="magic")
    with pytest.raises(ValueError, match="robot_mass"):
        DrakeSettings(robot_mass=-1.0)


def test_a_controller_runs_on_drake_and_a_second_run_carries_on():
    """DrakeWorld: a straight push at 0.1 m/s moves the box with the robot, and the next
    run starts from the engine's state (no teleport: the box is where the first left it)."""
    from motioncone.sim import Command, SimState
    from motioncone.validation.drake_engine import DrakeWorld

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        world = DrakeWorld(PAPER_PUSH)
    start = SimState.flush(PAPER_PUSH, robot_W=[[0.0, 0.0, 0.0]])
    first = world.run(start, lambda s: Command(0.1, 0.0), duration=0.5, control_period=0.05)
    assert first.robot_W[0, -1, 0] == pytest.approx(0.1 * 0.5, abs=1e-9)  # 0.1 m/s for 0.5 s
    assert np.allclose(first.object_R[0, :, :2], first.object_R[0, 0, :2], atol=2e-3)
    assert first.contact[0, -1] == 2
    second = world.run(first.final_state, lambda s: Command(0.1, 0.0), duration=0.2,
                       control_period=0.05)
    assert np.allclose(second.object_W[0, 0], first.object_W[0, -1], atol=1e-12)
    assert second.object_W[0, -1, 0] > first.object_W[0, -1, 0] + 0.015


def test_the_drake_plant_runs_a_controller_in_drake():
    """``DrakePlant`` keeps a Drake world and pushes the box ahead of the robot."""
    from motioncone.planning.plants import DrakePlant
    from motioncone.sim import Command, SimState
    from motioncone.validation.drake_engine import DrakeWorld

    plant = DrakePlant()
    start = SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tr = plant.run(PAPER_PUSH, start, lambda s: Command(0.1, 0.0), duration=1.0,
                       control_period=0.05)
    assert isinstance(plant.world, DrakeWorld)
    moved = tr.object_W[0, -1, :2] - start.object_W[0, :2]
    assert moved == pytest.approx([0.1, 0.0], abs=3e-3)
