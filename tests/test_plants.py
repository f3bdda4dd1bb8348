"""Plants (the simulator, MuJoCo) run one controller unchanged; the real world's knobs."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from motioncone.bounds import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH
from motioncone.planning.plants import (
    MujocoPlant,
    Noise,
    Plant,
    RealWorld,
    SimPlant,
    TruePush,
    make_plant,
)
from motioncone.planning.reposition import face_pushes
from motioncone.poses import compose
from motioncone.sim import Command, SimState


def _arc_end(robot, v, omega, t):
    """The robot's pose after ``t`` s on the arc (v, omega), in closed form."""
    x, y, th = robot
    r = v / omega
    return np.array([x + r * (np.sin(th + omega * t) - np.sin(th)),
                     y - r * (np.cos(th + omega * t) - np.cos(th)), th + omega * t])


class Recorder:
    """A controller: a command that changes every call, each one recorded."""

    def __init__(self, v=0.2, k=0.15):
        self.v, self.k, self.sent, self.seen = v, k, [], []

    def __call__(self, state):
        self.seen.append(state)
        v = self.v * (1.0 + 0.01 * len(self.sent))
        self.sent.append((v, self.k * v))
        return Command(v, self.k * v)


def test_plants_follow_the_protocol():
    assert isinstance(SimPlant(), Plant)
    assert isinstance(MujocoPlant(), Plant)  # no engine needed until it runs
    assert make_plant("sim").name == "sim" and make_plant("mujoco").name == "mujoco"


def test_sim_plant_keeps_a_stuck_box_on_the_closed_form_arc():
    """A constant arc inside the bounds: the robot on its exact arc, the box flush ahead."""
    robot0 = np.array([1.0, -0.5, 0.4])
    tr = SimPlant().run(PAPER_PUSH, SimState.flush(PAPER_PUSH, robot_W=robot0[None]),
                        lambda s: Command(0.3, 0.3 * 0.2), duration=2.0, control_period=0.05)
    end = _arc_end(robot0, 0.3, 0.06, 2.0)
    assert np.allclose(tr.robot_W[0, -1], end, atol=1e-9)
    assert np.allclose(tr.object_W[0, -1], compose(end, np.array([0.66, 0.0, 0.0])),
                       atol=1e-9)


def test_sim_plant_true_push_slides_where_the_planner_does_not():
    """A turn at 95 % of the nominal bound sticks with 12 deg but slides at 9.6 deg."""
    k = 0.95 * float(compute_curvature_bounds(PAPER_PUSH).k_max)
    start = SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3)))

    def ctrl(s):
        return Command(0.3, 0.3 * k)

    nominal = SimPlant().run(PAPER_PUSH, start, ctrl, duration=3.0, control_period=0.05)
    true = SimPlant(true_push=TruePush(friction_angle=np.radians(9.6))).run(
        PAPER_PUSH, start, ctrl, duration=3.0, control_period=0.05)
    assert float(nominal.max_slide[0]) < 1e-12
    assert float(true.max_slide[0]) > 1e-3


def test_true_push_changes_friction_and_surface_only():
    true = TruePush(friction_angle=np.radians(9.6), limit_surface="exact").apply(PAPER_PUSH)
    assert float(true.mu) == pytest.approx(np.tan(np.radians(9.6)), abs=1e-15)
    assert float(true.d_ro) == float(PAPER_PUSH.d_ro) and true.limit_surface is not None
    assert TruePush().apply(PAPER_PUSH) is PAPER_PUSH
    with pytest.raises(ValueError, match="friction_angle"):
        TruePush(friction_angle=95.0)  # degrees meant: refused
    with pytest.raises(ValueError, match=r"friction_angle .*angles are radians"):
        TruePush(friction_angle=12.0)
    with pytest.raises(ValueError, match=r"yaw standard deviation .*angles are radians"):
        Noise(pose=(0.01, 2.0))


def test_latency_delays_commands_by_exactly_k_periods():
    for k in (0, 1, 3):
        rec = Recorder()
        tr = SimPlant().run(PAPER_PUSH, SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3))),
                            RealWorld(Noise(latency=k)).wrap(rec), duration=1.0,
                            control_period=0.05)
        driven = tr.command[0, ::5]  # one command per period (dt 0.01)
        sent = np.array(rec.sent)
        assert np.all(driven[:k] == 0.0)
        assert np.allclose(driven[k:], sent[:len(driven) - k], atol=0, rtol=0)


def test_seeded_noise_reproduces_and_has_its_spread():
    state = SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3)))
    noise = Noise(pose=(0.01, np.radians(2.0)))

    def draws(seed, n=2000):
        world = RealWorld(noise, seed)
        return np.array([np.concatenate([m.robot_W[0], m.object_W[0]])
                         for m in (world.measure(state) for _ in range(n))])

    a, b, c = draws(3), draws(3), draws(4)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    err = a - np.concatenate([state.robot_W[0], state.object_W[0]])
    std = err.std(axis=0)
    assert np.allclose(std[[0, 1, 3, 4]], 0.01, rtol=0.1)
    assert np.allclose(std[[2, 5]], np.radians(2.0), rtol=0.1)
    assert np.all(np.abs(err.mean(axis=0)) < 4 * std / np.sqrt(len(err)))


def test_actuation_noise_scales_commands_and_keeps_zero():
    rec = Recorder()
    wrapped = RealWorld(Noise(actuation=0.1), seed=1).wrap(rec)
    state = SimState.flush(PAPER_PUSH)
    out = np.array([wrapped(state)[:2] for _ in range(2000)], dtype=float)
    ratio = out[:, 0] / np.array(rec.sent)[:, 0]
    assert ratio.std() == pytest.approx(0.1, rel=0.1)
    still = RealWorld(Noise(actuation=0.1)).wrap(lambda s: Command(0.0, 0.0))
    assert tuple(float(x) for x in still(state)[:2]) == (0.0, 0.0)


def test_noise_rejects_bad_values():
    with pytest.raises(ValueError, match="latency"):
        Noise(latency=0.5)
    with pytest.raises(ValueError, match="pose"):
        Noise(pose=(0.01,))
    with pytest.raises(ValueError, match="actuation"):
        Noise(actuation=-1.0)
    with pytest.raises(ValueError, match="plant"):
        make_plant("gazebo")


@pytest.fixture(scope="module")
def mujoco():
    return pytest.importorskip("mujoco")


def test_the_same_controller_object_runs_on_both_plants(mujoco):
    """One controller object, unchanged: the simulator and the engine end within 5 mm."""
    robot0 = np.array([0.5, 1.0, -0.3])
    ends = []
    for plant in (SimPlant(), MujocoPlant()):
        rec = Recorder(v=0.2, k=0.1)
        tr = plant.run(PAPER_PUSH, SimState.flush(PAPER_PUSH, robot_W=robot0[None]), rec,
                       duration=2.0, control_period=0.05)
        assert tr.shape == (1,) and tr.final_state.shape == (1,)
        assert all(s.shape == (1,) for s in rec.seen)
        ends.append(tr.object_W[0, -1])
    assert np.allclose(ends[0][:2], ends[1][:2], atol=5e-3)
    assert abs(ends[0][2] - ends[1][2]) < 5e-3


def test_mujoco_plant_starts_anywhere_on_any_face(mujoco):
    """Face 1 of a box lying far from the origin, pushed straight: it moves ahead of the robot."""
    p1 = face_pushes(PAPER_PUSH)[1]
    start = SimState.against(p1, [[-1.0, 2.0, 0.7]], face=1)
    tr = MujocoPlant().run(p1, start, lambda s: Command(0.2, 0.0), duration=2.0,
                           control_period=0.05)
    heading = float(start.robot_W[0, 2])
    expect = start.object_W[0, :2] + 0.4 * np.array([np.cos(heading), np.sin(heading)])
    assert np.allclose(tr.object_W[0, -1, :2], expect, atol=3e-3)
    assert np.all(tr.face == 1) and int(tr.contact[0, -1]) == 2  # flush on face 1
    assert np.allclose(tr.object_R[0, -1], [float(p1.d_ro), 0.0, 0.0], atol=3e-3)


def test_mujoco_plant_is_one_continuous_world(mujoco):
    """Two runs carrying the engine's state equal one run; a moved start is put in."""
    start = SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3)))

    def ctrl(s):
        return Command(0.25, 0.25 * 0.1)

    one = MujocoPlant().run(PAPER_PUSH, start, ctrl, duration=2.0, control_period=0.05)
    plant = MujocoPlant()
    first = plant.run(PAPER_PUSH, start, ctrl, duration=1.0, control_period=0.05)
    second = plant.run(PAPER_PUSH, first.final_state, ctrl, duration=1.0, control_period=0.05)
    assert second.t[0] == pytest.approx(1.0) and second.t[-1] == pytest.approx(2.0)
    assert np.allclose(second.object_W[0, -1], one.object_W[0, -1], atol=1e-9)
    knocked = np.asarray(second.final_state.object_W, float) + [0.0, 0.15, 0.0]
    moved = plant.run(PAPER_PUSH, SimState(**{**second.final_state.__dict__,
                                              "object_W": knocked}),
                      lambda s: Command(0.0, 0.0), duration=0.1, control_period=0.05)
    assert np.allclose(moved.object_W[0, 0], knocked[0], atol=1e-6)
    assert int(moved.contact[0, 0]) == 0  # knocked off the bumper


def test_both_plants_give_one_continuous_box_heading_across_the_seam(mujoco):
    """Pushed on a turn from just below pi to past it, the box's heading goes on smoothly
    from the start's in the simulator and in the engine alike (the engine's yaw comes
    wrapped to (-pi, pi]); the two agree, and so does a start a whole turn along."""
    for turns in (0, -1):
        robot0 = np.array([0.0, 0.0, np.pi - 0.05 + 2 * np.pi * turns])
        start = SimState.flush(PAPER_PUSH, robot_W=robot0[None])
        tracks = []
        for plant in (SimPlant(), MujocoPlant()):
            seen = []

            def ctrl(s, seen=seen):
                seen.append(float(np.asarray(s.object_W).reshape(-1)[2]))
                return Command(0.2, 0.2 * 0.3)

            tr = plant.run(PAPER_PUSH, start, ctrl, duration=2.0, control_period=0.05)
            assert np.abs(np.diff(seen)).max() < 0.05  # the controller sees it smooth too
            th = tr.object_W[0, :, 2]
            assert th[0] == pytest.approx(float(start.object_W[0, 2]), abs=1e-3)
            assert np.abs(np.diff(th)).max() < 0.05 and th[-1] > th[0] + 0.1  # past the seam
            tracks.append(th[-1])
        assert abs(tracks[0] - tracks[1]) < 5e-3


@pytest.mark.parametrize(("name", "module", "extra"), [("mujoco", "mujoco", "motioncone[mujoco]"),
                                                       ("drake", "pydrake", "motioncone[drake]")])
def test_an_engine_plant_without_its_engine_says_which_extra_at_once(monkeypatch, name, module,
                                                                      extra):
    monkeypatch.setitem(sys.modules, module, None)  # as if not installed
    with pytest.raises(ImportError, match=extra.replace("[", r"\[").replace("]", r"\]")):
        make_plant(name)


def test_push_with_a_missing_engine_is_an_option_error_before_any_planning(monkeypatch, capsys):
    from motioncone.cli import main

    monkeypatch.setitem(sys.modules, "pydrake", None)
    # the goal is outside the workspace: planning would fail first (exit 1) if it ran
    assert main(["push", "--plant", "drake", "--goal", "10", "10"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "motioncone[drake]" in err
