"""The V-route (rays, hulls, plane cut) against the H-route used by compute_curvature_bounds."""

import numpy as np
import pytest

from motioncone import (
    EllipsoidalLimitSurface,
    compute_curvature_bounds,
    face_wrench_cone_facets,
    gamma_rectangle,
    robot_command_from_twist,
    twist_from_robot_command,
)
from motioncone.reference import (
    curvature_interval_from_half_planes,
    curvature_interval_from_robot_rays,
    object_motion_cone,
    robot_half_planes,
    robot_motion_cone_rays,
)
from motioncone.wrench_cone import wrench_cone_from_contacts


def v_route(mu, d_ro, y_o, depth, contact, gamma):
    pts = [(-depth / 2, contact[0]), (-depth / 2, contact[1])]
    w = wrench_cone_from_contacts(mu, pts)
    v = object_motion_cone(w, EllipsoidalLimitSurface(gamma))
    rays = robot_motion_cone_rays(v, d_ro, y_o)
    return curvature_interval_from_robot_rays(rays)


CASES = [
    (0.2126, 0.66, 0.0, 0.32, (-0.24, 0.24)),  # Husky, closed form
    (0.2126, 0.66, 0.1, 0.32, (-0.24, 0.24)),
    (0.5, 0.66, 0.0, 0.32, (-0.01, 0.2)),  # short on one side
    (0.5, 0.4, -0.2, 0.2, (0.01, 0.05)),  # one-sided
    (0.3, 0.66, 0.0, 0.32, (0.02, 0.02)),  # point contact off centre
    (0.3, 0.66, 0.0, 0.32, (0.0, 0.0)),  # point contact at centre
    (0.0, 0.66, 0.0, 0.32, (-0.1, 0.1)),  # zero friction
    (0.3, 0.66, 0.0, 0.32, (0.2, 0.2)),  # infeasible
    (0.5, 0.3, 1.0, 0.32, (-0.24, 0.24)),  # unbounded below
]


@pytest.mark.parametrize("mu,d_ro,y_o,depth,contact", CASES)
def test_v_route_equals_h_route(mu, d_ro, y_o, depth, contact):
    g = float(gamma_rectangle(depth, 0.48))
    lo, hi = v_route(mu, d_ro, y_o, depth, contact, g)
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=0.48, contact=contact)
    if not b.feasible:
        assert np.isnan(lo) and np.isnan(hi)
        return
    for got, want in ((lo, b.k_min), (hi, b.k_max)):
        if np.isinf(want):
            assert got == want
        else:
            assert got == pytest.approx(float(want), rel=1e-9, abs=1e-12)


def test_half_planes_from_generic_matrix_product():
    rng = np.random.default_rng(6)
    facets = rng.normal(size=(7, 4, 3))
    gamma, d_ro, y_o = rng.uniform(1, 10, 7), rng.uniform(0.2, 2, 7), rng.uniform(-1, 1, 7)
    alpha, beta = robot_half_planes(facets, gamma, d_ro, y_o)
    for i in range(7):
        hinv = np.linalg.inv(np.diag([1.0, 1.0, gamma[i] ** 2]))
        b = np.array([-y_o[i], d_ro[i], 1.0])
        np.testing.assert_allclose(alpha[i], facets[i] @ hinv @ [1.0, 0, 0], rtol=1e-13)
        np.testing.assert_allclose(beta[i], facets[i] @ hinv @ b, rtol=1e-12, atol=1e-15)


def test_twist_round_trip_and_plane():
    t = twist_from_robot_command([0.1, 0.0, 0.3], [0.2, 1.0, -0.4], 0.66, 0.05)
    np.testing.assert_allclose(t[:, 1], 0.66 * t[:, 2])
    np.testing.assert_allclose(robot_command_from_twist(t, 0.05), [[0.1, 0.2], [0, 1], [0.3, -0.4]])


def test_curvature_interval_edge_cases():
    assert curvature_interval_from_robot_rays([[0.0, 1.0], [1.0, 0.0]]) == (0.0, np.inf)
    # a cone of reversing motions only: no curvature (NaN never equals NaN: test each)
    assert np.all(np.isnan(curvature_interval_from_robot_rays([[-1.0, 0.0]])))
    lo, hi = curvature_interval_from_robot_rays([[1, 0], [0, 1], [-1, 0], [0, -1]])
    assert lo == -np.inf and hi == np.inf
    k_min, k_max, *_ = curvature_interval_from_half_planes([[-1.0, 1.0]], [[0.0, 1.0]])
    assert k_min[0] > k_max[0]  # beta == 0 > alpha blocks every forward motion


def test_batched_cut_equals_the_facet_half_planes():
    """compute_curvature_bounds (q-space cut) against the generic half-plane route."""
    rng = np.random.default_rng(11)
    n = 20000
    mu = np.where(rng.random(n) < 0.1, 0.0, rng.uniform(0, 2, n))
    d_ro = rng.uniform(0.05, 3, n)
    y_o = np.where(rng.random(n) < 0.2, 0.0, rng.uniform(-3, 3, n))
    depth, width = rng.uniform(0.05, 1, n), rng.uniform(0.05, 1, n)
    c = np.sort(rng.uniform(-0.5, 0.5, (n, 2)) * width[:, None], axis=1)
    point = rng.random(n) < 0.2
    c[point, 1] = c[point, 0]
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=c)
    facets = face_wrench_cone_facets(mu, depth, c)
    alpha, beta = robot_half_planes(facets, gamma_rectangle(depth, width), d_ro, y_o)
    k_min, k_max, arg_min, arg_max = curvature_interval_from_half_planes(alpha, beta)
    feasible = k_min <= k_max
    np.testing.assert_array_equal(b.feasible, feasible)
    f = feasible
    for got, want in ((b.k_min[f], k_min[f]), (b.k_max[f], k_max[f])):
        inf = np.isinf(want)
        np.testing.assert_array_equal(got[inf], want[inf])
        np.testing.assert_allclose(got[~inf], want[~inf], rtol=1e-9, atol=1e-12)
    # which facet sets each bound (ties aside)
    friction = np.array(["friction_edge", "friction_edge", "contact_end", "contact_end"])
    lim = np.where(arg_max >= 0, friction[arg_max], "none")
    finite = f & np.isfinite(k_max)
    other = np.where(arg_max < 2, np.min(np.where(beta[:, 2:] < 0, -alpha[:, 2:] / beta[:, 2:],
                                                   np.inf), axis=1),
                     np.min(np.where(beta[:, :2] < 0, -alpha[:, :2] / beta[:, :2], np.inf),
                            axis=1))
    with np.errstate(invalid="ignore"):  # inf - inf where no other facet bounds k
        clear = finite & (np.abs(other - k_max) > 1e-9 * (1 + np.abs(k_max)))
    np.testing.assert_array_equal(b.k_max_limit[clear], lim[clear])
    assert clear.sum() > n / 2


def test_robot_commands_and_twists_default_to_a_centred_object():
    """``y_o`` defaults to 0: the command ``(v, omega)`` is the twist ``(v, omega d_ro, omega)``."""
    from motioncone.motion_cone import robot_command_from_twist, twist_from_robot_command
    np.testing.assert_array_equal(twist_from_robot_command(0.1, 0.2, 0.66), [0.1, 0.132, 0.2])
    np.testing.assert_array_equal(robot_command_from_twist(np.array([0.1, 0.132, 0.2])),
                                  [0.1, 0.2])


@pytest.mark.parametrize("args, message", [
    (("x", 0.2, 0.66), "v must be a real number or array of them, got 'x'"),
    ((np.nan, 0.2, 0.66), "v must be finite (m/s), got nan"),
    ((0.1, np.nan, 0.66), "omega must be finite (rad/s), got nan"),
    (([1.0, 2.0], [1.0, 2.0, 3.0], 0.66), "v with shape (2,), omega with shape (3,), d_ro "
     "with shape (), y_o with shape ()"),
    ((1.0, [1.0, 2.0, 3.0], [0.5, 0.6]), "v with shape (), omega with shape (3,), d_ro "
     "with shape (2,), y_o with shape ()"),
    ((1.0, 1.0, [0.5, 0.6], [0.0, 0.1, 0.2]), "v with shape (), omega with shape (), d_ro "
     "with shape (2,), y_o with shape (3,)"),
])
def test_twist_from_robot_command_bad_input_names_the_parameter(args, message):
    from motioncone.motion_cone import twist_from_robot_command
    with pytest.raises(ValueError) as err:
        twist_from_robot_command(*args)
    assert message in str(err.value)


@pytest.mark.parametrize("args, message", [
    (("x",), "t_O must be a real number or array of them, got 'x'"),
    ((np.zeros(2),), "t_O must have shape (..., 3), got shape (2,)"),
    ((np.zeros((2, 3)), [0.0, 0.1, 0.2]), "t_O with shape (2,), y_o with shape (3,)"),
])
def test_robot_command_from_twist_bad_input_names_the_parameter(args, message):
    from motioncone.motion_cone import robot_command_from_twist
    with pytest.raises(ValueError) as err:
        robot_command_from_twist(*args)
    assert message in str(err.value)


def test_twist_curvature_computes_single_precision_twists_in_double():
    """A float32 twist gives the double-precision ``k = omega / (v_x + y_o omega)``."""
    from motioncone.motion_cone import twist_curvature
    t32 = np.array([0.09, 0.132, 0.2], dtype=np.float32)
    vx, w = float(t32[0]), float(t32[2])  # the float32 values, exactly, as Python floats
    k = twist_curvature(t32, 0.05)
    assert k.dtype == np.float64
    assert float(k) == w / (vx + 0.05 * w)


def test_twist_curvature_of_a_turn_in_place_and_of_rest_is_quiet():
    """A turn in place has ``k = +-inf`` (the sign of omega), rest has no curvature (NaN):
    answers, without a floating-point warning."""
    import warnings

    from motioncone.motion_cone import twist_curvature
    turns = twist_from_robot_command(0.0, [0.3, -0.3], 0.66, 0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        k = twist_curvature(turns, 0.05)
        rest = twist_curvature(np.zeros(3), 0.05)
    np.testing.assert_array_equal(k, [np.inf, -np.inf])
    assert np.isnan(rest)


def test_nonholonomic_plane_normal_of_a_batch_is_one_normal_per_d_ro():
    """Each row is orthogonal to every twist a robot can give at that ``d_ro``."""
    from motioncone.motion_cone import nonholonomic_plane_normal
    d = np.array([0.3, 0.66, 1.2, 2.5])
    n = nonholonomic_plane_normal(d)
    assert n.shape == (4, 3)
    rng = np.random.default_rng(3)
    v, w, y = rng.normal(size=(3, 5, 1))
    t = twist_from_robot_command(v, w, d, y)  # (5, 4, 3)
    np.testing.assert_allclose(np.einsum("ij,kij->ki", n, t), 0.0, atol=1e-15)
    assert np.all(np.linalg.norm(n, axis=-1) >= 1.0)  # never the zero vector


def test_face_cut_half_span_is_the_closed_form_reach():
    """``l* = mu (depth/2 + rho^2 / d_ro)``, and ``c = rho^2 + d_ro depth/2``."""
    from motioncone.motion_cone import face_motion_cone_cut
    mu, d_ro, depth, rho = 0.2, 0.66, 0.32, 0.155
    cut = face_motion_cone_cut(*map(np.asarray, (mu, d_ro, depth, rho, -0.24, 0.24)))
    assert float(cut.half_span) == pytest.approx(mu * (depth / 2 + rho**2 / d_ro), rel=1e-15)
    assert float(cut.end_scale) == pytest.approx(rho**2 + d_ro * depth / 2, rel=1e-15)


def test_face_cut_ties_are_friction_edges():
    """Where a friction edge and a contact end give the same ``q`` bound, the friction edge
    is reported; one ulp of contact end further out and it is the friction edge alone, one
    ulp further in and the contact end sets the bound."""
    from motioncone.motion_cone import face_motion_cone_cut
    # mu/d_ro = 0.5 and c = rho^2 + d_ro depth/2 = 0.5: a contact end at y = -+0.25 ties (exact)
    mu, d_ro, depth, rho = (np.asarray(x) for x in (0.5, 1.0, 0.5, 0.5))
    y_2 = np.array([np.nextafter(0.25, 0.0), 0.25, np.nextafter(0.25, 1.0)])
    cut = face_motion_cone_cut(mu, d_ro, depth, rho, -y_2, y_2)
    np.testing.assert_array_equal(cut.lo_friction, [False, True, True])
    np.testing.assert_array_equal(cut.hi_friction, [False, True, True])
    np.testing.assert_array_equal(cut.q_hi[1:], 0.5)  # mu / d_ro
    np.testing.assert_array_equal(cut.q_lo[1:], -0.5)
    assert cut.q_hi[0] < 0.5 and cut.q_lo[0] > -0.5  # the contact ends, y / c


def _command_angle_curvatures(psi, toward, d):
    """Both the array and the float route of the command-angle curvature."""
    from motioncone.motion_cone import (
        curvature_of_command_angle,
        curvature_of_command_angle_scalar,
    )
    arr = curvature_of_command_angle(np.asarray(psi), np.asarray(toward), np.asarray(d))
    one = np.array([curvature_of_command_angle_scalar(float(p), float(t), d)
                    for p, t in zip(*np.broadcast_arrays(psi, toward), strict=True)])
    return arr, one


def test_command_angle_curvature_is_infinite_within_the_band_of_a_turn_in_place():
    from motioncone.motion_cone import TURN_IN_PLACE_BAND as band
    edge = np.pi / 2 - band  # the band's boundary belongs to the band
    psi = np.array([np.pi / 2, edge, -np.pi / 2, -edge, np.nextafter(edge, 0.0),
                    -np.nextafter(edge, 0.0)])
    for k in _command_angle_curvatures(psi, 0.0, 0.66):
        np.testing.assert_array_equal(k[:4], [np.inf, np.inf, -np.inf, -np.inf])
        # just outside the band: the finite tan(psi) / d_ro, about 1 / (band d_ro)
        assert np.all(np.isfinite(k[4:]))
        np.testing.assert_allclose(k[4:], np.tan(psi[4:]) / 0.66, rtol=1e-12)


def test_command_angle_curvature_is_tan_over_d_ro_one_ulp_towards_the_target():
    d = 0.66
    psi = np.linspace(-1.5, 1.5, 12)  # steep and gentle turns of both signs
    exact = np.tan(psi) / d
    up_arr, up_one = _command_angle_curvatures(psi, np.inf, d)
    down_arr, down_one = _command_angle_curvatures(psi, -np.inf, d)
    for up, down in ((up_arr, down_arr), (up_one, down_one)):
        np.testing.assert_allclose(up, exact, rtol=1e-15, atol=0.0)
        np.testing.assert_allclose(down, exact, rtol=1e-15, atol=0.0)
        # rounded one ulp each way from the same float: exactly two ulps apart
        np.testing.assert_array_equal(np.nextafter(np.nextafter(down, np.inf), np.inf), up)
    # straight ahead (tan 0 = 0 exactly): one ulp is the smallest subnormal, or nothing
    # when the target is the value itself
    for toward, want in ((1.0, 5e-324), (-1.0, -5e-324), (0.0, 0.0)):
        for k in _command_angle_curvatures(np.array([0.0]), toward, d):
            assert k[0] == want
