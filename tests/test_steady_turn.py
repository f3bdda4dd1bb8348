"""The steady turn's bounds (:mod:`motioncone.steady_turn`) and the planner's option."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.limit_surface import gamma_rectangle
from motioncone.planning import RobotLimits, StablePushingMPC, planning_bounds
from motioncone.steady_turn import steady_turn_bounds
from tests.properties.strategies import examples

PAPER = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
SHORT = PushConfiguration(np.tan(np.radians(20)), 0.5, y_o=0.05, depth=0.32, width=0.48,
                          contact=(-0.1, 0.05))


@pytest.mark.parametrize("push", [
    PAPER,
    PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48,
                      limit_surface="exact"),
    SHORT,
    PushConfiguration(np.tan(np.radians(20)), 0.5, y_o=0.05, depth=0.32, width=0.48,
                      contact=(-0.1, 0.05), limit_surface="exact"),
])
def test_at_rest_the_steady_turn_is_the_quasi_static_push(push):
    # a separate formulation (cone membership of the stuck twist's wrench, bisected)
    # against compute_curvature_bounds' closed forms and exact-surface solver
    b = compute_curvature_bounds(push)
    k_min, k_max = steady_turn_bounds(push, 0.0, floor_friction=0.5)
    assert k_min == pytest.approx(float(b.k_min), rel=1e-5)
    assert k_max == pytest.approx(float(b.k_max), rel=1e-5)


@pytest.mark.parametrize("push", [PAPER, SHORT])
def test_the_bounds_narrow_monotonically_with_speed(push):
    # what makes bounds at v_max safe at every lower speed
    speeds = np.linspace(0.0, 1.0, 11)
    ks = np.array([steady_turn_bounds(push, v, floor_friction=0.5) for v in speeds])
    assert np.all(np.diff(ks[:, 1]) < 0) and np.all(np.diff(ks[:, 0]) > 0)
    assert np.all(ks[:, 0] < 0) and np.all(ks[:, 1] > 0)
    # the same bounds as planning_bounds gives at each speed (SHORT: the exact surface)
    for v, (lo, hi) in zip(speeds[1::3], ks[1::3], strict=True):
        b = planning_bounds(push, speed=float(v), floor_friction=0.5)
        surf = "exact" if push is SHORT else "ellipsoid"
        assert b.limit_surface_model == surf
        if push is PAPER:
            assert (float(b.k_min), float(b.k_max)) == pytest.approx((lo, hi), rel=1e-5)


def test_the_small_speed_deficit_is_quadratic_with_the_full_face_coefficient():
    # full face, y_o = 0, ellipsoid: the bound solves the friction edge
    # f(k, s) = k d / n + s k - mu (1 / n - s k^2 d) = 0, s = v^2 / (mu_g g), n the
    # ellipsoid's normalisation; at s = 0, k' = mu / d. Implicit differentiation gives
    # dk/ds = -k' (1 + mu^2) n' / d, i.e. the relative deficit
    # v^2 k' / (mu mu_g g) * (1 + mu^2) n'.
    mu, d = float(PAPER.mu), float(PAPER.d_ro)
    k0 = mu / d
    n0 = np.sqrt(1 + (k0 * d) ** 2 + (k0 / float(gamma_rectangle(0.32, 0.48))) ** 2)
    for mu_g in (0.5, 0.2):
        for v in (0.01, 0.02, 0.05):
            deficit = 1 - steady_turn_bounds(PAPER, v, floor_friction=mu_g,
                                             rel_tol=1e-11)[1] / k0
            rough = v * v * k0 / (mu * mu_g * 9.81)  # docs/validation.md's "about"
            s = v * v / (mu_g * 9.81)
            # the next order is O(s) (measured -1.8 s); 5e-4 for the bisection and NNLS
            assert abs(deficit / (rough * (1 + mu * mu) * n0) - 1) < 2.5 * s + 5e-4
            # the rough form alone is 7 % low for the paper's box, (1 + mu^2) n' = 1.07
            assert deficit / rough == pytest.approx(1.07, abs=0.01)


@pytest.mark.parametrize(("kw", "match"), [
    ({"speed": -0.1, "floor_friction": 0.5}, r"speed must be finite and >= 0"),
    ({"speed": float("nan"), "floor_friction": 0.5}, r"speed must be finite and >= 0"),
    ({"speed": 0.5, "floor_friction": 0.0}, r"floor_friction must be finite and > 0"),
    ({"speed": 0.5, "floor_friction": float("nan")}, r"floor_friction must be finite and > 0"),
    ({"speed": 0.5, "floor_friction": -0.5}, r"floor_friction must be finite and > 0"),
    ({"speed": 0.5}, "floor_friction is missing"),
    ({"floor_friction": 0.5}, "speed is missing"),
])
def test_planning_bounds_rejects_bad_or_half_given_speed_options(kw, match):
    with pytest.raises(ValueError, match=match):
        planning_bounds(PAPER, **kw)
    with pytest.raises(ValueError, match=r"speed must be finite and >= 0"):
        steady_turn_bounds(PAPER, -1.0, floor_friction=0.5)


def test_at_high_speed_the_bounds_close_towards_straight_pushing():
    # at k = 0 there is no centripetal force: a straight push sticks at every speed, and
    # the bounds narrow towards it (about mu / s with s = v^2 / (mu_g g) = 408 here)
    k_min, k_max = steady_turn_bounds(PAPER, 20.0, floor_friction=0.1)
    assert -0.01 * float(PAPER.mu) / 0.66 < k_min < 0 < k_max < 0.01 * float(PAPER.mu) / 0.66
    assert bool(planning_bounds(PAPER, speed=20.0, floor_friction=0.1).feasible)


def test_the_mpc_holds_the_steady_turn_bounds_at_its_speed_limit():
    pytest.importorskip("casadi")
    limits = RobotLimits(v_max=0.3)
    mpc = StablePushingMPC(PAPER, limits=limits, floor_friction=0.5)
    k_min, k_max = steady_turn_bounds(PAPER, 0.3, floor_friction=0.5)
    assert (float(mpc.bounds.k_min), float(mpc.bounds.k_max)) == pytest.approx((k_min, k_max))
    assert mpc.problem.k_range == pytest.approx((k_min, k_max))
    assert k_max < float(planning_bounds(PAPER).k_max)
    assert mpc.floor_friction == 0.5
    assert float(StablePushingMPC(PAPER).bounds.k_max) == pytest.approx(0.3221, abs=1e-4)
    explicit = compute_curvature_bounds(PAPER)
    assert StablePushingMPC(PAPER, bounds=explicit, floor_friction=0.5).bounds is explicit
    for bad in (-0.5, float("nan"), 0.0):
        with pytest.raises(ValueError, match="floor_friction"):
            StablePushingMPC(PAPER, floor_friction=bad)


@pytest.mark.mujoco
def test_the_nmpc_with_the_floor_friction_only_creeps_on_goal_c_in_the_engine():
    # docs/validation.md, "Why the turns slide": goal c from (-2, 1, 0) at 0.5 m/s slides
    # 13.13 mm along the bumper with the quasi-static bound, 4.32 mm with margin 0.05
    # (short of the 7.6 % deficit); every variant that leaves the deficit's room (the
    # steady-turn margin 0.076, margins 0.1 and 0.2, the centripetal force cancelled)
    # slides 1.67-1.79 mm, the engine's creep. 2 mm: above that creep level, well below
    # the nearest insufficient variant. Measured with floor_friction=0.5: 1.71 mm.
    pytest.importorskip("mujoco")
    pytest.importorskip("casadi")
    from motioncone.planning.closed_loop import MPCController
    from motioncone.validation.plant import engine_closed_loop
    from motioncone.validation.scene import EngineSettings

    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48,
                             bumper=(-0.335, 0.335))  # examples/engine_validation.py's
    mu_g = EngineSettings().mu_g
    assert mu_g == 0.5  # the floor the measurements were made on
    mpc = StablePushingMPC(push, floor_friction=mu_g)
    ctrl = MPCController(mpc, [(2, -1)], start=(-2.0, 1.0, 0.0), period=0.05)
    et = engine_closed_loop(push, ctrl, duration=8.0 / mpc.limits.v_max)
    assert ctrl.records[0].reached is not None
    along = np.abs(et.object_R[:, 1] - et.object_R[0, 1]).max()
    assert along < 2.0e-3, along


#: Contacts to one side of the centre line (bounds of one sign), one ending on it.
ONE_SIDED = [(0.01, 0.24), (-0.24, -0.01), (0.0, 0.24)]


@pytest.mark.parametrize("contact", ONE_SIDED)
def test_at_rest_a_one_sided_contact_turns_as_its_quasi_static_bounds(contact):
    """The nnls wrench-cone test at speed 0 against the bounds machinery: the same
    interval (to the bisection's tolerance), finite where the quasi-static one is."""
    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48, contact=contact)
    qs = compute_curvature_bounds(push)
    lo, hi = steady_turn_bounds(push, 0.0, floor_friction=0.5)
    scale = max(abs(float(qs.k_min)), abs(float(qs.k_max)))
    assert lo == pytest.approx(float(qs.k_min), abs=1e-5 * scale)
    assert hi == pytest.approx(float(qs.k_max), abs=1e-5 * scale)


@pytest.mark.parametrize("contact", ONE_SIDED)
def test_planning_bounds_at_a_speed_stick_at_every_lower_speed(contact):
    """For a one-sided contact the turn's bound moves out with the speed on one side;
    planning_bounds intersects it with the quasi-static ones, and both of its ends then
    stick at every speed from rest to the limit (the wrench is affine in v^2)."""
    from motioncone.steady_turn import _sticks_in_turn
    from motioncone.wrench_cone import face_wrench_cone_rays

    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48, contact=contact)
    qs = planning_bounds(push)
    b = planning_bounds(push, speed=0.5, floor_friction=0.5)
    assert float(qs.k_min) <= float(b.k_min) <= float(b.k_max) <= float(qs.k_max)
    exact = replace(push, limit_surface="exact")  # the surface planning_bounds uses here
    rays = np.asarray(face_wrench_cone_rays(push.mu, push.depth, push.contact), float)
    surface = exact.surface()
    for v in np.linspace(0.0, 0.5, 6):
        inertia = v * v / (0.5 * 9.81)
        for k in (float(b.k_min), float(b.k_max)):
            k_in = k + np.sign(float(b.k_min) + float(b.k_max) - 2 * k) * 1e-6  # just inside
            assert _sticks_in_turn(push, rays, surface, k_in, inertia), (v, k)
    if 0.0 not in contact:  # wholly to one side: the turn alone moves a bound out
        raw = steady_turn_bounds(exact, 0.5, floor_friction=0.5)
        assert raw[0] < float(qs.k_min) - 1e-3 or raw[1] > float(qs.k_max) + 1e-3


def test_a_fast_turn_of_a_one_sided_contact_still_finds_where_it_sticks():
    """At 1.5 m/s the sticking interval of a one-sided contact has moved off the middle
    of the quasi-static bounds: found by the scan, every end checked by the nnls test
    (and one step beyond each end does not stick)."""
    from motioncone.steady_turn import _sticks_in_turn
    from motioncone.wrench_cone import face_wrench_cone_rays

    push = PushConfiguration(np.tan(np.radians(9.6)), 0.66, depth=0.32, width=0.48,
                             contact=(0.01, 0.24), limit_surface="exact")
    lo, hi = steady_turn_bounds(push, 1.5, floor_friction=0.5)
    qs = compute_curvature_bounds(push)
    assert np.isfinite(lo) and np.isfinite(hi) and lo < hi
    assert 0.5 * (float(qs.k_min) + float(qs.k_max)) < lo  # the middle does not stick
    rays = np.asarray(face_wrench_cone_rays(push.mu, push.depth, push.contact), float)
    inertia = 1.5 ** 2 / (0.5 * 9.81)
    stick = [_sticks_in_turn(push, rays, push.surface(), k, inertia)
             for k in (lo, hi, lo - 1e-3, hi + 1e-3)]
    assert stick == [True, True, False, False]


@settings(max_examples=examples(12), deadline=None)
@given(lo=st.floats(-0.24, 0.2), length=st.floats(0.03, 0.48), angle=st.floats(5.0, 30.0),
       speed=st.floats(0.1, 1.2))
def test_any_contact_at_rest_and_held_at_speed(lo, length, angle, speed):
    """Any contact segment of the face (straddling the centre line or to one side): at rest
    the steady turn is the quasi-static push; planning_bounds at a speed lie inside the
    quasi-static bounds and both ends stick at rest, halfway and at the speed."""
    from motioncone.steady_turn import _sticks_in_turn
    from motioncone.wrench_cone import face_wrench_cone_rays

    hi = min(lo + length, 0.24)
    push = PushConfiguration(np.tan(np.radians(angle)), 0.66, depth=0.32, width=0.48,
                             contact=(lo, hi), limit_surface="exact")
    qs = compute_curvature_bounds(push)
    assume(bool(qs.feasible) and np.isfinite(float(qs.k_min)) and np.isfinite(float(qs.k_max))
           and float(qs.k_max) - float(qs.k_min) > 1e-3)
    rest = steady_turn_bounds(push, 0.0, floor_friction=0.5)
    scale = max(abs(float(qs.k_min)), abs(float(qs.k_max)))
    assert rest[0] == pytest.approx(float(qs.k_min), abs=1e-5 * scale)
    assert rest[1] == pytest.approx(float(qs.k_max), abs=1e-5 * scale)
    b = planning_bounds(push, speed=speed, floor_friction=0.5)
    if not bool(b.feasible):
        return
    assert float(qs.k_min) <= float(b.k_min) <= float(b.k_max) <= float(qs.k_max)
    rays = np.asarray(face_wrench_cone_rays(push.mu, push.depth, push.contact), float)
    inward = 1e-6 * scale
    for v in (0.0, 0.5 * speed, speed):
        inertia = v * v / (0.5 * 9.81)
        for k in (float(b.k_min) + inward, float(b.k_max) - inward):
            assert _sticks_in_turn(push, rays, push.surface(), k, inertia), (v, k)
