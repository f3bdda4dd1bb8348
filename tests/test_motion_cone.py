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
