"""The simulator at the edges: total mode choice, step limits,
a duration that lands on time, re-contact without penetration, a real initial gap; a box
beside or behind the bumper is not touching it."""

import dataclasses

import numpy as np
import pytest

from motioncone import (
    ExactLimitSurface,
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
)
from motioncone.cases import PAPER_MU, PAPER_PUSH
from motioncone.push import bumper_from_contact
from motioncone.sim import MODES, SimState, pursuit_controller, simulate_push, slide_after_arc
from motioncone.sim.contact_geometry import (
    PENETRATION,
    TOUCH_GAP,
    PushGeometry,
    contact_of,
    rotate,
)
from motioncone.sim.modes import MODE_TOL

MU = PAPER_MU
BOX = dict(d_ro=0.66, depth=0.32, width=0.48)


def gaps(tr):
    """How far the BOX's rearmost corner is ahead of the default unbounded bumper at every
    recorded state (metres; < 0: inside it), from the rectangle's corners, not from the
    simulator's contact features (which do not see a box that passed deep through)."""
    a, half_w, d_ro = BOX["depth"] / 2, BOX["width"] / 2, BOX["d_ro"]
    x, y, th = (tr.object_R[..., i, None] for i in range(3))
    cx, cy = np.array([-a, -a, a, a]), np.array([-half_w, half_w, -half_w, half_w])
    return (x + np.cos(th) * cx - np.sin(th) * cy).min(axis=-1) - (d_ro - a)


def separation(pose_R, box, bumper_x, bumper_lo, bumper_hi):
    """Separating-axis test of the box's rectangle against the bumper segment.

    ``box`` is the rectangle ``(x_lo, x_hi, y_lo, y_hi)`` in O; the bumper runs from
    ``(bumper_x, bumper_lo)`` to ``(bumper_x, bumper_hi)`` in R. Returns, per pose, the
    largest gap between the two projections over the axes x and y of R and of O (the
    edge normals of both): > 0 is a lower bound on their distance (disjoint), <= 0 means
    they intersect, by as much as -value.
    """
    x, y, th = pose_R[:, 0, None], pose_R[:, 1, None], pose_R[:, 2, None]
    x_lo, x_hi, y_lo, y_hi = box
    ox, oy = np.array([x_lo, x_lo, x_hi, x_hi]), np.array([y_lo, y_hi, y_lo, y_hi])
    c, s = np.cos(th), np.sin(th)
    rect = np.stack([x + c * ox - s * oy, y + s * ox + c * oy], -1)  # (B, 4, 2) in R
    seg = np.array([[bumper_x, bumper_lo], [bumper_x, bumper_hi]])  # (2, 2) in R
    best = np.full(len(pose_R), -np.inf)
    for axis in (np.array([[1.0, 0.0]]), np.array([[0.0, 1.0]]),
                 np.c_[c, s], np.c_[-s, c]):  # (1 or B, 2)
        p_rect = np.einsum("bkj,bj->bk", rect, np.broadcast_to(axis, (len(pose_R), 2)))
        p_seg = axis @ seg.T  # (1 or B, 2)
        gap = np.maximum(p_rect.min(-1) - p_seg.max(-1), p_seg.min(-1) - p_rect.max(-1))
        best = np.maximum(best, gap)
    return best


@pytest.mark.parametrize("surface, duration, dt, omega", [
    (None, 60.0, 0.01, [2.0, 3.0, -2.0]),
    ("exact", 20.0, 0.05, [6.0, -6.0]),
])
def test_long_spin_slides_to_the_critical_offset_without_error(surface, duration, dt, omega):
    """Spinning in place slides the box along the bumper until mu |y_o| = d_ro, where it
    sticks; the old simulator raised 'no consistent contact mode' in the band past the
    stick/slide boundary (at step 4501 for omega = 2)."""
    tr = simulate_push(PushConfiguration(MU, **BOX, limit_surface=surface),
                       omega=np.array(omega), duration=duration, dt=dt)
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
    tr = simulate_push(PushConfiguration(MU, **BOX, contact=contact),
                       v=0.1, omega=0.1 * k, duration=1.0)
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
    tr = simulate_push(PushConfiguration(MU, **BOX),
                       omega=np.array([500.0, -500.0]), duration=0.2, dt=0.01)
    assert gaps(tr).min() >= -TOUCH_GAP
    assert "separated" not in tr.mode_names.tolist()
    fine = simulate_push(PushConfiguration(MU, **BOX),
                         omega=np.array([500.0, -500.0]), duration=0.2, dt=0.0002)
    np.testing.assert_allclose(tr.object_R[:, -1], fine.object_R[:, -1], atol=2e-3)


def test_the_last_step_lands_on_the_duration():
    v, w = 0.1, 0.2
    tr = simulate_push(PushConfiguration(MU, **BOX), v=v, omega=w, duration=0.7, dt=0.3)
    np.testing.assert_array_equal(tr.t, [0.0, 0.3, 0.6, 0.7])
    assert tr.t[-1] == 0.7 and tr.mode.shape == (3,)
    x, y, th = tr.robot_W[-1]
    np.testing.assert_allclose([x, y, th], [v / w * np.sin(0.14), v / w * (1 - np.cos(0.14)),
                                            0.14], atol=1e-14)
    assert len(simulate_push(PushConfiguration(MU, **BOX), v=v, duration=4.0, dt=0.01).t) == 401


def test_a_reversing_turning_robot_recontacts_without_penetrating():
    """Back off 5 cm, turn in place (the bumper sweeps into a corner), drive on: the old
    simulator left the corner 1.9 mm inside the bumper."""
    def ctrl(state):
        t = state.t
        v = -0.1 if t < 0.5 else (0.0 if t < 1.0 else 0.1)
        w = 0.6 if 0.5 <= t < 1.0 else 0.0
        return np.full(state.shape, v), np.full(state.shape, w)

    tr = simulate_push(PushConfiguration(MU, **BOX),
                       v=np.zeros(1), omega=np.zeros(1), duration=2.5, controller=ctrl)
    assert gaps(tr).min() >= -TOUCH_GAP
    names = tr.mode_names[0].tolist()
    assert names[0] == "separated" and names[-1] == "stick"


def test_a_real_initial_gap():
    """The box starts 1 cm ahead of the bumper: it waits until the robot arrives, then
    rides along; its world position moves by v T - gap."""
    tr = simulate_push(PushConfiguration(MU, **BOX), v=0.1, duration=1.0, gap=0.01)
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


def test_the_simulator_takes_a_push_with_its_footprint():
    """The push is the one argument describing the system: a bare friction coefficient or
    a push without footprint is refused with the parameter named."""
    with pytest.raises(ValueError, match="push must be a PushConfiguration, got float"):
        simulate_push(MU, duration=1.0)
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        slide_after_arc(BOX, k=0.1)
    with pytest.raises(ValueError, match="needs the object's footprint"):
        simulate_push(PushConfiguration(MU, 0.66), duration=1.0)


def test_a_contact_segment_is_the_bumper():
    """Without ``bumper`` the bumper is exactly the contact segment (a face-wide contact:
    unbounded); the box slides off its end and pivots about it."""
    contact, w = (-0.24, 0.0), -0.06  # turning right: the box slides left, off the end
    tr = simulate_push(PushConfiguration(MU, **BOX, contact=contact),
                       v=0.1, omega=w, duration=4.0)
    same = simulate_push(PushConfiguration(MU, **BOX, bumper=bumper_from_contact(contact, 0.0)),
                         v=0.1, omega=w, duration=4.0)
    np.testing.assert_array_equal(tr.object_R, same.object_R)
    assert set(tr.mode_names.tolist()) == {"pivot", "pivot_slide_left"}
    assert abs(tr.object_R[-1, 2]) > 0.5
    wide = simulate_push(PushConfiguration(MU, **BOX, contact=(-0.24, 0.24)),
                         v=0.1, omega=w, duration=4.0)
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
        simulate_push(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                        limit_surface=ExactLimitSurface(legs)),
                      v=0.1, duration=1.0)


def test_a_step_beyond_the_substep_limit_warns():
    """1e5 rad/s for 0.01 s needs 1e4 substeps of 0.1 rad: more than MAX_SUBSTEPS, so the
    step is not resolved, and the simulator says so instead of passing silently."""
    with pytest.warns(RuntimeWarning, match="needed more than MAX_SUBSTEPS"):
        simulate_push(PushConfiguration(MU, **BOX), omega=1e5, duration=0.01, dt=0.01)


# --- a box beside or behind the bumper (the half-plane contact bug) --------------------

#: Box rectangles in O (x_lo, x_hi, y_lo, y_hi) with their bumpers (x, lo, hi) in R: the
#: paper's box on the Husky's bumper, on a bumper narrower than the face, and an
#: off-centre load whose centre of friction is 5 cm from the back and off the face's middle.
GEOMETRIES = {
    "paper": ((-0.16, 0.16, -0.24, 0.24), (0.5, -0.335, 0.335)),
    "narrow_bumper": ((-0.16, 0.16, -0.24, 0.24), (0.5, -0.1, 0.1)),
    "off_centre": ((-0.25, 0.05, -0.1, 0.38), (0.4, -0.2, 0.2)),
}


def geometry(n, box, bumper):
    """The simulator's PushGeometry of ``n`` copies, as the integrator builds it: half
    depth = distance to the face, size = min(2 half depth, twice the farther face end)."""
    (x_lo, _, y_lo, y_hi), (bx, lo, hi) = box, bumper
    a = -x_lo
    size = min(2 * a, 2 * max(abs(y_lo), abs(y_hi)))
    reach = np.hypot(a, max(abs(y_lo), abs(y_hi)))
    return PushGeometry(*(np.full(n, float(v)) for v in (a, y_lo, y_hi, bx, lo, hi, size,
                                                         reach)))


def pose_grid(bumper_x):
    """About 100k poses of O in R around the bumper: beside, behind, ahead, all yaws
    (offsets keep grid points off the exact touching boundaries)."""
    xs = bumper_x + np.linspace(-1.3, 1.0, 47) + 1e-3 * np.sqrt(2)
    ys = np.linspace(-1.2, 1.2, 49) + 1e-3 * np.sqrt(3)
    ths = np.linspace(-np.pi, np.pi, 45, endpoint=False) + 1e-3 * np.sqrt(5)
    ths = np.r_[ths, 0.0]  # and flush
    return np.stack(np.meshgrid(xs, ys, ths, indexing="ij"), -1).reshape(-1, 3)


@pytest.mark.parametrize("name", sorted(GEOMETRIES))
def test_contact_only_where_the_box_meets_the_bumper_segment(name):
    """Against a separating-axis test of the rectangle and the bumper segment: a box
    apart from the bumper never touches and is never 'inside' it (the old half-plane
    tests put every box behind the bumper line, beside or behind the robot, in contact
    or deep inside); a contact or a penetration always has the two meeting."""
    box, bumper = GEOMETRIES[name]
    poses = pose_grid(bumper[0])
    con = contact_of(poses, geometry(len(poses), box, bumper))
    sep = separation(poses, box, *bumper)
    apart = sep > TOUCH_GAP
    # the grid is not vacuous: many apart boxes lie (partly) behind the bumper line
    behind = gaps_to_line(poses, box, bumper[0]) < -0.01
    assert np.count_nonzero(apart & behind) > 10_000
    assert np.count_nonzero(con.n_points > 0) > 100
    assert np.all(con.n_points[apart] == 0)
    assert np.all(con.gap[apart] > TOUCH_GAP)  # nothing to push the box out of
    assert np.all(sep[con.n_points > 0] <= TOUCH_GAP + 1e-12)
    inside = np.isfinite(con.gap) & (con.gap < 0.0)
    assert np.all(sep[inside] <= 1e-12)


def gaps_to_line(poses, box, bumper_x):
    """How far the rectangle's rearmost corner is ahead of the bumper's line (R's x)."""
    x_lo, x_hi, y_lo, y_hi = box
    ox, oy = np.array([x_lo, x_lo, x_hi, x_hi]), np.array([y_lo, y_hi, y_lo, y_hi])
    x, th = poses[:, 0, None], poses[:, 2, None]
    return (x + np.cos(th) * ox - np.sin(th) * oy).min(-1) - bumper_x


def test_the_reported_box_beside_the_robot_stays_put():
    """The reproducer: a box beside the robot, behind the bumper line, turned 35 deg. The
    old simulator put it in contact after one step and moved it by (0.77, -0.54) m."""
    start = dataclasses.replace(SimState.flush(PAPER_PUSH),
                                object_W=np.array([0.0, 0.98, -0.61]))
    tr = simulate_push(PAPER_PUSH, v=0.2, omega=0.204, duration=0.05, dt=0.05, start=start)
    np.testing.assert_allclose(tr.object_W[-1], [0.0, 0.98, -0.61], atol=1e-12)  # rounding
    np.testing.assert_array_equal(tr.contact, [0, 0])
    assert tr.mode_names.tolist() == ["separated"]
    box, bumper = GEOMETRIES["paper"]
    assert np.all(separation(tr.object_R, box, *bumper) > 0.0)


def test_boxes_apart_from_the_bumper_do_not_move_in_the_simulator():
    """A batch of boxes around a robot at the origin: standing still, every box that does
    not meet the bumper stays exactly where it is; driving the reproducer's arc for one
    0.05 s step (the bumper moves under 2 cm), so does every box more than 5 cm away
    (its yaw aside where the robot's heading sweeps through the box's: the separate
    flush snap of test_a_separated_box_keeps_its_yaw_when_the_robot_turns_past_it)."""
    box, bumper = GEOMETRIES["paper"]
    g = np.stack(np.meshgrid(np.linspace(-1.0, 1.3, 16) + 1e-3, np.linspace(-1.2, 1.2, 17),
                             np.linspace(-np.pi, np.pi, 12, endpoint=False) + 1e-3,
                             indexing="ij"), -1).reshape(-1, 3)
    start = SimState.flush(PAPER_PUSH, robot_W=np.zeros((len(g), 3)))
    start = dataclasses.replace(start, object_W=g)
    sep = separation(start.object_R, box, *bumper)
    for (v, w), clear in (((0.0, 0.0), TOUCH_GAP), ((0.2, 0.204), 0.05)):
        tr = simulate_push(PAPER_PUSH, v=v, omega=w, duration=0.05, dt=0.05, start=start)
        far = sep > clear
        assert np.count_nonzero(far) > 2000
        np.testing.assert_allclose(tr.object_W[far, -1, :2], g[far, :2], atol=1e-12)
        swept = (g[:, 2] > 0.0) & (g[:, 2] < w * 0.05)
        assert np.count_nonzero(far & ~swept) > 2000
        np.testing.assert_allclose(tr.object_W[far & ~swept, -1, 2], g[far & ~swept, 2],
                                   atol=1e-12)  # W-R-W rounding
        assert np.all(tr.contact[far] == 0)


def test_a_separated_box_keeps_its_yaw_when_the_robot_turns_past_it():
    """A box 2.8 m away, never touched: the robot turning in place past its heading must
    not rotate it (it turns by 1.3e-4 rad, snapped to the robot's heading mid-step)."""
    start = dataclasses.replace(SimState.flush(PAPER_PUSH),
                                object_W=np.array([-2.0, -2.0, 0.005]))
    tr = simulate_push(PAPER_PUSH, v=0.0, omega=0.2, duration=0.05, dt=0.05, start=start)
    np.testing.assert_array_equal(tr.contact, [0, 0])
    np.testing.assert_allclose(tr.object_W[-1], [-2.0, -2.0, 0.005], atol=1e-12)


def touching_poses():
    """Poses of the paper's box that touch the paper's bumper and do not penetrate it,
    each with its kind and touching point in O: flush (also half off the bumper's end),
    the leading corner on the bumper, a bumper end on the face."""
    (x_lo, _, y_lo, y_hi), (bx, lo, hi) = GEOMETRIES["paper"]
    a = -x_lo
    out = [("line", np.array([bx + a, y, 0.0]), None) for y in (0.0, 0.09, 0.3, -0.5)]
    for th in (0.05, 0.4, 1.2, -0.05, -0.4, -1.2):
        corner = np.array([-a, y_hi if th > 0 else y_lo])
        cx, cy = rotate(th, *corner)
        out += [("corner", np.array([bx - cx, yc - cy, th]), corner)
                for yc in (-0.3, 0.0, 0.3)]
    for th in (0.3, 0.9, -0.3, -0.9):
        for ey in (-0.2, 0.1):
            px, py = rotate(th, -a, ey)
            end = hi if th > 0 else lo
            out.append(("end", np.array([bx - px, end - py, th]), np.array([-a, ey])))
    return out


def test_genuine_contacts_are_still_detected_and_penetration_still_seen():
    """Every touching pose touches (a line flush, a point tilted) with gap 0, at the right
    point; pressed 1 mm into the bumper it is a 1 mm penetration (what the integrator
    pushes out of); 1 mm away it touches nothing; pressed deeper than PENETRATION times
    the box's smaller side (flush, or a corner: the feature stays the same) it is taken
    for a box behind the bumper."""
    box, bumper = GEOMETRIES["paper"]
    cases = touching_poses()
    poses = np.array([p for _, p, _ in cases])
    geo = geometry(len(poses), box, bumper)
    np.testing.assert_allclose(separation(poses, box, *bumper), 0.0, atol=1e-12)
    con = contact_of(poses, geo)
    np.testing.assert_allclose(con.gap, 0.0, atol=1e-12)
    kinds = np.array([k for k, _, _ in cases])
    np.testing.assert_array_equal(con.n_points, np.where(kinds == "line", 2, 1))
    for (kind, _, point), pts, normal in zip(cases, con.points_O, con.normal_O, strict=True):
        if kind != "line":
            np.testing.assert_allclose(pts, [point, point], atol=1e-12)
        if kind == "end":
            np.testing.assert_allclose(normal, [1.0, 0.0], atol=1e-15)
    for depth in (1e-3, -1e-3):
        moved = contact_of(poses - depth * np.c_[con.normal_R, np.zeros(len(poses))], geo)
        np.testing.assert_allclose(moved.gap, -depth, atol=1e-12)
        assert np.all((moved.n_points > 0) == (depth > 0))
    deep = poses[kinds != "end"] - [1.01 * PENETRATION * 0.32, 0.0, 0.0]
    behind = contact_of(deep, geo.take(np.flatnonzero(kinds != "end")))
    assert np.all(behind.gap == np.inf) and np.all(behind.n_points == 0)
