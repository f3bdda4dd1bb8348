"""The trajectory type: saved and read back equal to its arrays, joined in time, drawn."""

import csv
import dataclasses

import numpy as np
import pytest

from motioncone import PushConfiguration
from motioncone.sim import MODES, PushTrajectory, SimState, simulate_push

PUSH = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)


@pytest.fixture(scope="module")
def batch():
    """Two configurations: one sticks, one slides (mode names differ)."""
    return simulate_push(PUSH, v=0.1, omega=0.1 * np.array([0.1, 0.6]), duration=0.3, dt=0.05)


def test_npz_round_trip_equals_the_arrays(batch, tmp_path):
    path = batch.save(tmp_path / "push.npz")
    with np.load(path) as data:
        for name in ("t", "robot_W", "object_W", "object_R", "mode", "violation", "contact",
                     "command", "blocked", "face"):
            np.testing.assert_array_equal(data[name], getattr(batch, name))
        np.testing.assert_array_equal(data["phase"], np.full((2, 7), -1))
        assert bool(data["stopped"]) is False


def test_csv_round_trip_equals_the_arrays(batch, tmp_path):
    path = batch.save(tmp_path / "push.csv")
    with path.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(batch.t)
    np.testing.assert_array_equal([float(r["t"]) for r in rows], batch.t)
    for i in range(2):
        for j, c in enumerate(("robot_x", "robot_y", "robot_theta")):
            np.testing.assert_array_equal([float(r[f"{c}[{i}]"]) for r in rows],
                                          batch.robot_W[i, :, j])
        for j, c in enumerate(("box_x", "box_y", "box_theta")):
            np.testing.assert_array_equal([float(r[f"{c}[{i}]"]) for r in rows],
                                          batch.object_W[i, :, j])
        np.testing.assert_array_equal([float(r[f"v[{i}]"]) for r in rows[:-1]], batch.v[i])
        np.testing.assert_array_equal([float(r[f"omega[{i}]"]) for r in rows[:-1]],
                                      batch.omega[i])
        assert [r[f"mode[{i}]"] for r in rows[:-1]] == [MODES[m] for m in batch.mode[i]]
        assert rows[-1][f"v[{i}]"] == "" and rows[-1][f"mode[{i}]"] == ""
        assert [int(r[f"contact[{i}]"]) for r in rows] == batch.contact[i].tolist()
        assert {r[f"face[{i}]"] for r in rows} == {"0"}
    assert batch.mode_names[1, 0] != "stick"


def test_save_refuses_another_suffix(batch, tmp_path):
    with pytest.raises(ValueError, match=r"path must end in \.npz or \.csv, got .*push\.txt"):
        batch.save(tmp_path / "push.txt")


def test_concatenated_pieces_equal_one_run():
    """Two pieces, the second started from the first's final state, joined: the states,
    steps and commands of one call of the same length, the phases numbered."""
    one = simulate_push(PUSH, v=0.1, omega=0.05, duration=2.0)
    a = simulate_push(PUSH, v=0.1, omega=0.05, duration=0.7)
    b = simulate_push(PUSH, v=0.1, omega=0.05, duration=1.3, start=a.final_state)
    both = PushTrajectory.concatenate([a, b])
    np.testing.assert_allclose(both.t, one.t, atol=1e-12)
    np.testing.assert_allclose(both.object_W, one.object_W, atol=1e-12)
    np.testing.assert_allclose(both.robot_W, one.robot_W, atol=1e-12)
    np.testing.assert_array_equal(both.mode, one.mode)
    np.testing.assert_array_equal(both.command, one.command)
    assert both.phase.tolist() == [0] * len(a.t) + [1] * (len(b.t) - 1)
    assert both.final_state is b.final_state


@pytest.mark.parametrize("face", [0, 1, 2, 3])
def test_the_box_heading_goes_on_from_the_starts_whatever_the_face(face):
    """B's heading in W starts at the start state's own whichever face the run is to push:
    the robot flush on face 0 and backing off to reposition onto ``face`` (the face's own
    push), from headings on either side of the +-pi seam. Not a whole turn away, as O's
    pose in R, wrapped, would make it; and the box stays where it is."""
    from motioncone.planning.reposition import face_pushes

    for heading in (0.0, 0.3, 3.1, -3.1, -1.0):
        flush = SimState.flush(PUSH, robot_W=(0.4, -0.2, heading))
        start = dataclasses.replace(flush, face=np.array(face))
        tr = simulate_push(face_pushes(PUSH)[face], v=-0.1, duration=0.2, start=start)
        assert tr.object_W[0, 2] == pytest.approx(heading, abs=1e-12)
        np.testing.assert_allclose(tr.object_W, np.broadcast_to(flush.object_W,
                                                                tr.object_W.shape), atol=1e-12)


def test_concatenate_leaves_an_unknown_step_between_pieces_apart_in_time():
    a = simulate_push(PUSH, v=0.1, duration=0.5)
    later = SimState.flush(PUSH, robot_W=a.final_state.robot_W, t=2.0)
    b = simulate_push(PUSH, v=0.1, duration=0.5, start=later)
    both = PushTrajectory.concatenate([a, b])
    assert len(both.t) == len(a.t) + len(b.t) and len(both.mode) == len(both.t) - 1
    gap = len(a.t) - 1
    assert both.mode_names[gap] == "unknown" and np.isnan(both.command[gap]).all()
    assert both.phase[len(a.t)] == 1
    with pytest.raises(ValueError, match="piece 1 starts at t = 0.0 s, before the previous"):
        PushTrajectory.concatenate([b, a])
    with pytest.raises(ValueError, match="one batch shape"):
        PushTrajectory.concatenate([a, simulate_push(PUSH, v=[0.1, 0.2], duration=0.5)])
    with pytest.raises(ValueError, match="at least one"):
        PushTrajectory.concatenate([])


def test_plot_draws_the_paths_to_scale():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = simulate_push(PUSH, v=0.1, omega=0.1 * np.array([0.1, 0.6]), duration=2.0)
    ax = tr.plot(box=(0.32, 0.48), every=100)
    assert len(ax.lines) == 4  # robot and box of each configuration
    np.testing.assert_array_equal(ax.lines[0].get_xydata(), tr.robot_W[0, :, :2])
    np.testing.assert_array_equal(ax.lines[1].get_xydata(), tr.object_W[0, :, :2])
    assert len(ax.patches) == 2 * 3 and ax.get_aspect() == 1.0
    plt.close(ax.figure)
