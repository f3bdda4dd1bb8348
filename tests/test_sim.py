"""The quasi-static simulator against the curvature bounds and against itself."""

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.sim import MODES, SimState, simulate_push, slide_after_arc
from motioncone.sim.contact_geometry import POINT_SEGMENT

MU = PAPER_MU
HUSKY = dict(mu=MU, d_ro=0.66, depth=0.32, width=0.48)
finite = dict(allow_nan=False, allow_infinity=False)


@st.composite
def pushes(draw):
    mu = draw(st.floats(0.05, 1.0, **finite))
    d_ro = draw(st.floats(0.3, 1.5, **finite))
    depth = draw(st.floats(0.1, 0.6, **finite))
    width = draw(st.floats(0.1, 0.8, **finite))
    y_o = draw(st.floats(-0.2, 0.2, **finite))
    half = width / 2
    kind = draw(st.sampled_from(["face", "segment", "point"]))
    if kind == "face":
        contact = None
    elif kind == "point":
        yc = draw(st.floats(-half, half, **finite))
        contact = (yc, yc)
    else:
        a, b = sorted(draw(st.lists(st.floats(-half, half, **finite), min_size=2, max_size=2)))
        contact = (a, b)
    return dict(mu=mu, d_ro=d_ro, depth=depth, width=width, y_o=y_o, contact=contact)


def _bounds(cfg):
    return compute_curvature_bounds(cfg["mu"], cfg["d_ro"], y_o=cfg["y_o"], depth=cfg["depth"],
                                    width=cfg["width"], contact=cfg["contact"])


@given(pushes(), st.floats(0.0, 1.0, **finite))
@settings(max_examples=60, deadline=None)
def test_inside_the_bounds_the_object_sticks(cfg, u):
    b = _bounds(cfg)
    if not b.feasible or not np.isfinite(b.k_min) or not np.isfinite(b.k_max):
        return
    k = float(b.k_min) + u * (float(b.k_max) - float(b.k_min))
    # a sticking box under a constant command is a fixed point: its pose in R does not
    # change by one ulp from step to step (measured over 2 s on every example), so every
    # step after the first repeats the same computation and 0.5 s decides as much as 2 s
    tr = simulate_push(PushConfiguration(**cfg), v=0.1, omega=0.1 * k, duration=0.5)
    assert tr.slid_distance < 1e-9
    assert np.abs(tr.object_R[..., 2]).max() < 1e-9
    assert set(tr.mode_names.tolist()) == {"stick"}


@given(pushes(), st.floats(0.02, 0.5, **finite), st.booleans())
@settings(max_examples=60, deadline=None)
def test_outside_the_bounds_it_slides_the_way_the_mechanics_says(cfg, excess, above):
    b = _bounds(cfg)
    if not b.feasible:
        k = 0.0
    elif above:
        if not np.isfinite(b.k_max):
            return
        k = float(b.k_max) + excess * (1 + abs(float(b.k_max)))
    else:
        if not np.isfinite(b.k_min):
            return
        k = float(b.k_min) - excess * (1 + abs(float(b.k_min)))
    # the smallest slide or turn after 0.5 s is 3e-4 (7e-4 after 1 s): 300x the threshold
    tr = simulate_push(PushConfiguration(**cfg), v=0.1, omega=0.1 * k, duration=0.5)
    first = MODES[tr.mode[0]]
    assert first != "stick"
    assert tr.slid_distance > 1e-6 or np.abs(tr.object_R[-1, 2]) > 1e-6
    if not b.feasible:
        return
    limit = b.k_max_limit if above else b.k_min_limit
    side = "right" if above else "left"  # the object slips outwards of the turn
    if limit == "friction_edge":
        assert first in (f"slide_{side}", f"pivot_slide_{side}")
        # with a face contact, while the contact ends still hold (friction alone would
        # allow k: mu -> infinity), the whole face slides without pivoting
        ends = compute_curvature_bounds(1e6, cfg["d_ro"], y_o=cfg["y_o"], depth=cfg["depth"],
                                        width=cfg["width"], contact=cfg["contact"])
        within_ends = float(ends.k_min) < k < float(ends.k_max)
        if within_ends and cfg["contact"] is None:
            assert first == f"slide_{side}"
    elif limit == "contact_end":
        assert first.startswith("pivot")


def test_step_size_convergence():
    out = []
    for dt in (0.02, 0.01, 0.005):
        out.append(slide_after_arc(PushConfiguration(**HUSKY, contact=(0.0, 0.0)),
                                   k=[0.4, -0.2, 0.0], dt=dt))
    out = np.array(out)
    d1, d2 = np.abs(out[0] - out[1]), np.abs(out[1] - out[2])
    assert np.all(d2 < 1e-3)  # dt = 0.01 is converged to a millimetre
    assert np.all(d2 <= 0.6 * d1 + 1e-12)  # first order: the error halves with dt


def test_sensitivity_claim_of_the_paper():
    k_prime = float(compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48).k_max)
    s = slide_after_arc(PushConfiguration(**HUSKY),
                        k=np.array([0.8, 1.0, 1.2]) * k_prime)
    assert s[0] < 1e-12 and s[1] < 1e-12
    assert 0.0 < s[2] < 0.05  # the paper: within 0.05 m at +20 %


def test_robot_follows_its_arc_and_a_stuck_object_rides_along():
    v, w, T = 0.1, 0.02, 4.0  # k = 0.2, inside the Husky bounds
    tr = simulate_push(PushConfiguration(**HUSKY), v=v, omega=w, duration=T)
    x, y, th = tr.robot_W[-1]
    np.testing.assert_allclose([x, y, th], [v / w * np.sin(w * T), v / w * (1 - np.cos(w * T)),
                                            w * T], atol=1e-12)
    # stuck: the object's world pose is the robot's composed with the initial offset
    ox = x + np.cos(th) * 0.66
    oy = y + np.sin(th) * 0.66
    np.testing.assert_allclose(tr.object_W[-1], [ox, oy, th], atol=1e-12)


def test_batch_equals_loop():
    k = np.array([[-0.5, 0.1], [0.35, 0.0]])
    s = slide_after_arc(PushConfiguration(**HUSKY, contact=(-0.2, 0.05)),
                        k=k, duration=1.0)
    assert s.shape == (2, 2)
    for i in np.ndindex(2, 2):
        one = slide_after_arc(PushConfiguration(**HUSKY, contact=(-0.2, 0.05)),
                              k=k[i], duration=1.0)
        assert float(one) == pytest.approx(float(s[i]), rel=1e-12, abs=1e-15)


def test_controller_is_called_with_poses():
    calls = []

    def ctrl(state):
        calls.append(state.t)
        assert state.robot_W.shape == (3, 3) and state.object_W.shape == (3, 3)
        return np.full(3, 0.1), np.array([0.0, 0.01, -0.01])

    tr = simulate_push(PushConfiguration(**HUSKY),
                       v=np.zeros(3), omega=np.zeros(3), duration=0.5, controller=ctrl)
    assert len(calls) == 50 and tr.slid_distance.max() < 1e-12
    assert tr.robot_W[1, -1, 2] > 0 > tr.robot_W[2, -1, 2]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(duration=-1.0), "duration must be finite and > 0.0"),
        (dict(duration=np.inf), "duration must be finite"),
        (dict(duration=1.0, dt=0.0), "dt must be finite and > 0.0"),
        (dict(duration=1.0, dt=2.0), "dt must not exceed duration"),
        (dict(duration=1.0, gap=-0.01), "gap must be finite and >= 0.0"),
        (dict(duration=[1.0, 2.0]), "duration must be a single number of seconds"),
        (dict(duration=1.0, dt=np.array([0.1, 0.2])), "dt must be a single number of seconds"),
    ],
)
def test_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        simulate_push(PushConfiguration(**HUSKY), v=0.1, **kwargs)


def test_bad_push():
    with pytest.raises(ValueError, match="contact must lie on the pushed face"):
        simulate_push(PushConfiguration(**HUSKY, contact=(0.1, 0.3)), v=0.1, duration=1.0)
    with pytest.raises(ValueError, match="push must be a PushConfiguration, got dict"):
        simulate_push(HUSKY, v=0.1, duration=1.0)


def test_bad_speed():
    with pytest.raises(ValueError, match="speed must be finite"):
        slide_after_arc(PushConfiguration(**HUSKY), k=0.1, speed=np.nan)
    with pytest.raises(ValueError, match="v must be finite"):
        simulate_push(PushConfiguration(**HUSKY), v=np.inf, duration=1.0)


@given(pushes(), st.floats(0.05, 0.95, **finite), st.floats(0.05, 0.4, **finite))
@settings(max_examples=12, deadline=None)
def test_exact_limit_surface_sim_agrees_with_the_exact_bounds(cfg, u, excess):
    b = compute_curvature_bounds(cfg["mu"], cfg["d_ro"], y_o=cfg["y_o"], depth=cfg["depth"],
                                 width=cfg["width"], contact=cfg["contact"],
                                 limit_surface="exact")
    if not b.feasible or not (np.isfinite(b.k_min) and np.isfinite(b.k_max)):
        return
    lo, hi = float(b.k_min), float(b.k_max)
    inside = lo + u * (hi - lo)
    outside = hi + excess * (1 + abs(hi))
    tr = simulate_push(PushConfiguration(**cfg, limit_surface="exact"),
                       v=0.1, omega=0.1 * np.array([inside, outside]), duration=0.5, dt=0.02)
    if hi > lo:  # a point contact's single curvature is not hit by a random u
        assert tr.slid_distance[0] < 1e-9
        c = cfg["contact"]
        if c is not None and c[1] - c[0] <= POINT_SEGMENT * cfg["width"]:
            # the simulator takes so short a segment for a point: it may pivot, by rounding
            assert set(tr.mode_names[0].tolist()) <= {"stick", "pivot"}
            assert np.abs(tr.object_R[0, :, 2]).max() < 1e-8
        else:
            assert set(tr.mode_names[0].tolist()) == {"stick"}
    assert MODES[tr.mode[1, 0]] != "stick"


def test_exact_sim_keyword_equals_the_rectangle_surface_object():
    from motioncone import ExactLimitSurface, PressureDistribution

    ls = ExactLimitSurface(PressureDistribution.uniform_rectangle_of(0.32, 0.48))
    k = np.array([0.4, -0.25])
    a = slide_after_arc(PushConfiguration(**HUSKY, contact=(-0.24, 0.0), limit_surface="exact"),
                        k=k, duration=1.0, dt=0.02)
    b = slide_after_arc(PushConfiguration(**HUSKY, contact=(-0.24, 0.0), limit_surface=ls),
                        k=k, duration=1.0, dt=0.02)
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)
    assert np.all(a > 1e-4)


def test_pursuit_controller_clips_to_the_bounds_and_stops_at_the_goal():
    from motioncone.sim import pursuit_controller

    b = compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48)
    ctrl = pursuit_controller([[0.0, 3.0], [5.0, 0.0]], d_ro=0.66, k_min=b.k_min, k_max=b.k_max)
    push = PushConfiguration(**HUSKY)
    state = dataclasses.replace(SimState.flush(push, robot_W=np.zeros((2, 3))),
                                object_W=np.array([[0.66, 0, 0], [5.0, 0.01, 0]]))
    v, w, stop = ctrl(state)
    assert not np.any(stop)
    assert v[0] == 0.1 and w[0] / v[0] == pytest.approx(float(b.k_max))  # clipped sharp turn
    assert v[1] == 0.0  # the box is within 5 cm of its goal
    with pytest.raises(ValueError, match=r"goals must have shape \(B, 2\)"):
        pursuit_controller([1.0, 2.0, 3.0], d_ro=0.66)


#: The two full-face slides, turning left and right beyond the bounds.
FULL_FACE_K = (0.45, -0.5)


@pytest.fixture(scope="module")
def full_face_slides():
    """Both slides at dt = 0.01 and 0.001, simulated as one batch per step size."""
    v, k = 0.1, np.array(FULL_FACE_K)
    return {dt: simulate_push(PushConfiguration(**HUSKY), v=np.full(2, v), omega=k * v,
                              duration=4.0, dt=dt) for dt in (0.01, 0.001)}


@pytest.mark.parametrize("k", FULL_FACE_K)
def test_full_face_slide_matches_the_analytic_solution(k, full_face_slides):
    """Beyond k' with the whole face in contact the box slides along the bumper with its
    lateral force on the friction-cone edge: under the ellipsoid the force is parallel to the
    velocity of the centre of friction, so v_y = -+mu v_x, i.e. y' = -+mu (v - omega y) - d_ro
    omega (signs for sliding right / left), a linear ODE solved in closed form."""
    v, T, d = 0.1, 4.0, 0.66
    w = k * v
    sgn = 1.0 if k > 0 else -1.0  # slides right (y decreases) when turning left too sharply
    a, c = sgn * MU * w, sgn * MU * v - d * w
    y_exact = c / a * (1 - np.exp(-a * T))
    errors = []
    i = FULL_FACE_K.index(k)
    for dt in (0.01, 0.001):
        tr = full_face_slides[dt]
        assert tr.t[-1] == pytest.approx(T)
        assert set(tr.mode_names[i].tolist()) == {"slide_right" if k > 0 else "slide_left"}
        np.testing.assert_allclose(tr.object_R[i, :, 0], 0.66, atol=1e-12)  # stays flush
        errors.append(abs(tr.object_R[i, -1, 1] / y_exact - 1))
    assert errors[0] < 1e-4 and errors[1] < errors[0] / 8  # first order in dt


def test_a_simulation_too_long_to_record_is_refused_up_front():
    """Steps past MAX_STEPS, or a batch past MAX_RECORD configuration-steps: a ValueError
    naming dt, not hours of stepping or a failed allocation."""
    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    with pytest.raises(ValueError, match=r"dt = 1e-09 s over duration = 1.0 s makes 1e\+09"):
        simulate_push(push, v=0.1, duration=1.0, dt=1e-9)
    with pytest.raises(ValueError, match="MAX_RECORD"):
        simulate_push(push, v=np.full(100_000, 0.1), duration=1.0, dt=1e-3)
    assert len(simulate_push(push, v=0.1, duration=1.0, dt=1e-3).t) == 1001  # fine
