"""The simulator at the edges (issue #11, defects 1 and 5): total mode choice, step limits,
a duration that lands on time, re-contact without penetration, a real initial gap."""

import numpy as np
import pytest

from motioncone import (
    ExactLimitSurface,
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
)
from motioncone.push import bumper_from_contact
from motioncone.sim import MODES, pursuit_controller, simulate_push, slide_after_arc
from motioncone.sim.contact_geometry import TOUCH_GAP, PushGeometry, contact_of
from motioncone.sim.modes import MODE_TOL

MU = float(np.tan(np.radians(12.0)))
BOX = dict(d_ro=0.66, depth=0.32, width=0.48)


def gaps(tr):
    """Gap of the nearest face feature of the BOX at every recorded state (metres; < 0:
    inside the bumper), for the default unbounded bumper."""
    poses = tr.object_R.reshape(-1, 3)
    n = len(poses)
    a, half_w, d_ro = BOX["depth"] / 2, BOX["width"] / 2, BOX["d_ro"]
    geo = PushGeometry(*(np.full(n, value) for value in (
        a, -half_w, half_w, d_ro - a, -np.inf, np.inf, 2 * a, np.hypot(a, half_w))))
    return contact_of(poses, geo).gap.reshape(tr.object_R.shape[:-1])


@pytest.mark.parametrize("surface, duration, dt, omega", [
    (None, 60.0, 0.01, [2.0, 3.0, -2.0]),
    ("exact", 20.0, 0.05, [6.0, -6.0]),
])
def test_long_spin_slides_to_the_critical_offset_without_error(surface, duration, dt, omega):
    """Spinning in place slides the box along the bumper until mu |y_o| = d_ro, where it
    sticks; the old simulator raised 'no consistent contact mode' in the band past the
    stick/slide boundary (at step 4501 for omega = 2)."""
    tr = simulate_push(MU, **BOX, omega=np.array(omega), duration=duration, dt=dt,
                       limit_surface=surface)
    assert np.all(tr.violation <= MODE_TOL)
    y_end = tr.object_R[:, -1, 1]
    np.testing.assert_allclose(np.abs(y_end), 0.66 / MU, rtol=2e-3)
    assert np.all(np.sign(y_end) == -np.sign(omega))
    assert set(tr.mode_names[:, -1].tolist()) == {"stick"}
    # no jump: the box moves along the bumper at most at the bumper's own speed
    step = np.abs(np.diff(tr.object_R[..., 1], axis=-1))
    speed = np.abs(np.array(omega))[:, None] * (0.66 + 0.24 + 0.66 / MU)
    assert np.all(step <= speed * dt)


@pytest.mark.parametrize("contact", [None, (-0.24, 0.05)])
@pytest.mark.parametrize("bound", ["k_max", "k_min"])
def test_curvature_sweep_across_the_boundary(contact, bound):
    """k = k'(1 + eps), eps in +-[1e-12, 1e-6]: stick inside; outside the predicted slide,
    or, in the tie band (eps below 1e-8), either; the slide grows with eps, no jump."""
    b = compute_curvature_bounds(MU, **BOX, contact=contact)
    k_b = float(getattr(b, bound))
    eps = np.logspace(-12, -6, 13)
    k = k_b * np.concatenate([1 - eps[::-1], 1 + eps])
    tr = simulate_push(MU, **BOX, contact=contact, v=0.1, omega=0.1 * k, duration=1.0)
    first = tr.mode_names[:, 0]
    inside, outside = slice(0, 13), slice(13, 26)
    assert set(first[inside].tolist()) == {"stick"}
    assert np.all(tr.slid_distance[inside] == 0.0)
    side = "right" if bound == "k_max" else "left"
    expected = {f"slide_{side}", f"pivot_slide_{side}"}
    clear = eps >= 1e-8
    assert set(first[outside][clear].tolist()) <= expected
    assert set(first[outside][~clear].tolist()) <= expected | {"stick"}
    slid = tr.slid_distance[outside]
    assert np.all(np.diff(slid) >= 0.0) and np.all(slid <= 0.1 * eps)


def test_a_fast_spin_does_not_pass_through_the_bumper():
    """At omega dt = 5 rad per step the old box passed through the bumper (a corner
    1.5 m behind it); substeps keep every state on or ahead of it."""
    tr = simulate_push(MU, **BOX, omega=np.array([500.0, -500.0]), duration=0.2, dt=0.01)
    assert gaps(tr).min() >= -TOUCH_GAP
    assert "separated" not in tr.mode_names.tolist()
    fine = simulate_push(MU, **BOX, omega=np.array([500.0, -500.0]), duration=0.2, dt=0.0002)
    np.testing.assert_allclose(tr.object_R[:, -1], fine.object_R[:, -1], atol=2e-3)


def test_the_last_step_lands_on_the_duration():
    v, w = 0.1, 0.2
    tr = simulate_push(MU, **BOX, v=v, omega=w, duration=0.7, dt=0.3)
    np.testing.assert_array_equal(tr.t, [0.0, 0.3, 0.6, 0.7])
    assert tr.t[-1] == 0.7 and tr.mode.shape == (3,)
    x, y, th = tr.robot_W[-1]
    np.testing.assert_allclose([x, y, th], [v / w * np.sin(0.14), v / w * (1 - np.cos(0.14)),
                                            0.14], atol=1e-14)
    assert len(simulate_push(MU, **BOX, v=v, duration=4.0, dt=0.01).t) == 401


def test_a_reversing_turning_robot_recontacts_without_penetrating():
    """Back off 5 cm, turn in place (the bumper sweeps into a corner), drive on: the old
    simulator left the corner 1.9 mm inside the bumper."""
    def ctrl(t, robot, obj):
        v = -0.1 if t < 0.5 else (0.0 if t < 1.0 else 0.1)
        w = 0.6 if 0.5 <= t < 1.0 else 0.0
        return np.full(len(robot), v), np.full(len(robot), w)

    tr = simulate_push(MU, **BOX, v=np.zeros(1), omega=np.zeros(1), duration=2.5,
                       controller=ctrl)
    assert gaps(tr).min() >= -TOUCH_GAP
    names = tr.mode_names[0].tolist()
    assert names[0] == "separated" and names[-1] == "stick"


def test_a_real_initial_gap():
    """The box starts 1 cm ahead of the bumper: it waits until the robot arrives, then
    rides along; its world position moves by v T - gap."""
    tr = simulate_push(MU, **BOX, v=0.1, duration=1.0, gap=0.01)
    assert tr.mode_names[0] == "separated" and tr.mode_names[-1] == "stick"
    np.testing.assert_allclose(tr.object_W[0, 0], 0.67)
    np.testing.assert_allclose(tr.object_W[-1, 0], 0.67 + 0.1 - 0.01, atol=1e-12)
    np.testing.assert_allclose(tr.object_R[-1], [0.66, 0.0, 0.0], atol=1e-12)
    assert gaps(tr).min() >= -TOUCH_GAP


def test_pursuit_controller_says_when_the_bounds_are_infeasible():
    b = compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, -0.1))
    assert not b.feasible
    with pytest.raises(ValueError, match="k_min is NaN: no stable curvature, the bounds are "
                                         "infeasible"):
        pursuit_controller([1.0, 0.0], d_ro=0.66, k_min=b.k_min, k_max=b.k_max)
    with pytest.raises(ValueError, match="k_min must not exceed k_max"):
        pursuit_controller([1.0, 0.0], d_ro=0.66, k_min=0.3, k_max=0.1)


def test_a_push_description_equals_the_keyword_form():
    push = PushConfiguration(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.05))
    k = np.array([0.4, -0.2])
    a = slide_after_arc(push, k=k, duration=1.0)
    b = slide_after_arc(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.05), k=k,
                        duration=1.0)
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="not both"):
        simulate_push(push, depth=0.32, width=0.48, duration=1.0)
    with pytest.raises(ValueError, match="needs the object's footprint"):
        simulate_push(MU, 0.66, duration=1.0)


def test_a_contact_segment_is_the_bumper():
    """Without ``bumper`` the bumper is exactly the contact segment (a face-wide contact:
    unbounded); the box slides off its end and pivots about it."""
    contact, w = (-0.24, 0.0), -0.06  # turning right: the box slides left, off the end
    tr = simulate_push(MU, **BOX, contact=contact, v=0.1, omega=w, duration=4.0)
    same = simulate_push(MU, **BOX, bumper=bumper_from_contact(contact, 0.0), v=0.1,
                         omega=w, duration=4.0)
    np.testing.assert_array_equal(tr.object_R, same.object_R)
    assert set(tr.mode_names.tolist()) == {"pivot", "pivot_slide_left"}
    assert abs(tr.object_R[-1, 2]) > 0.5
    wide = simulate_push(MU, **BOX, contact=(-0.24, 0.24), v=0.1, omega=w, duration=4.0)
    assert set(wide.mode_names.tolist()) == {"slide_left"}


def test_an_off_centre_load_is_simulated_with_its_own_face():
    """A front-and-left-heavy load: its frame is not the box's centre. Placed by its
    footprint (PushConfiguration.from_pressure) the simulator uses the face in O
    (face_O) and agrees with the exact bounds; given with the box's centre it is refused."""
    legs = PressureDistribution.point_supports(
        [(-0.13, -0.22), (-0.13, 0.22), (0.13, -0.22), (0.13, 0.22)], [1, 2, 3, 6],
        depth=0.32, width=0.48)
    push = PushConfiguration.from_pressure(legs, MU, 0.66)
    b = compute_curvature_bounds(push)
    lo, hi = float(b.k_min), float(b.k_max)
    k = np.array([0.5 * (lo + hi), hi + 0.2 * (1 + abs(hi)), lo - 0.2 * (1 + abs(lo))])
    tr = simulate_push(push, v=0.1, omega=0.1 * k, duration=0.5, dt=0.05)
    assert set(tr.mode_names[0].tolist()) == {"stick"}
    assert MODES[tr.mode[1, 0]] != "stick" and MODES[tr.mode[2, 0]] != "stick"
    with pytest.raises(ValueError, match="depth"):
        simulate_push(MU, 0.66, depth=0.32, width=0.48, v=0.1, duration=1.0,
                      limit_surface=ExactLimitSurface(legs))


def test_a_step_beyond_the_substep_limit_warns():
    """1e5 rad/s for 0.01 s needs 1e4 substeps of 0.1 rad: more than MAX_SUBSTEPS, so the
    step is not resolved, and the simulator says so instead of passing silently."""
    with pytest.warns(RuntimeWarning, match="needed more than MAX_SUBSTEPS"):
        simulate_push(MU, **BOX, omega=1e5, duration=0.01, dt=0.01)
