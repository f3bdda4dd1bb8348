"""The LTV MPC with contact forces: its cones, its linearisation, a push it delivers.

Independent sources: the friction cones and the quasi-static twist written out here from
the conventions (wrench ``tau = x f_y - y f_x`` in O, twist ``(v - omega y_o,
omega d_ro, omega)``, the ellipsoid's normality ``t = diag(1, 1, gamma^2) w``), the
closed-form curvature bounds of the motion cone (``compute_curvature_bounds``), central
finite differences of a unicycle RK4 step written here, and the simulator's own record
of the box on the bumper.
"""

import numpy as np
import pytest

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import HUSKY_BODY, PAPER_PUSH
from motioncone.limit_surface import gamma_rectangle
from motioncone.planning.closed_loop import bumper_slide

from .helpers import unicycle_rk4

casadi = pytest.importorskip("casadi")

from motioncone.planning.ltv_mpc import (  # noqa: E402
    LTVController,
    LTVPushingMPC,
)


@pytest.fixture(scope="module")
def mpc():
    return LTVPushingMPC(PAPER_PUSH)


def test_planned_forces_lie_in_the_friction_cones_and_move_the_box_with_the_robot(mpc):
    sol = mpc.solve([0.0, 0.0, 0.0, 0.0, 0.0], goal=[3.0, -2.0])
    assert sol.success
    mu = float(PAPER_PUSH.mu)
    fn1, ft1, fn2, ft2 = sol.forces.T
    tol = 1e-9
    assert np.all(fn1 >= -tol) and np.all(fn2 >= -tol)
    assert np.all(np.abs(ft1) <= mu * fn1 + tol) and np.all(np.abs(ft2) <= mu * fn2 + tol)
    # the wrench of the two end forces, by the conventions' torque
    x = -0.5 * PAPER_PUSH.depth
    y1, y2 = np.asarray(PAPER_PUSH.contact, float)
    wrench = np.stack([fn1 + fn2, ft1 + ft2, x * ft1 - y1 * fn1 + x * ft2 - y2 * fn2], -1)
    gamma = float(gamma_rectangle(PAPER_PUSH.depth, PAPER_PUSH.width))
    v, w = sol.states[1:, 3], sol.states[1:, 4]
    twist = np.stack([v - w * PAPER_PUSH.y_o, w * PAPER_PUSH.d_ro, w], -1)
    np.testing.assert_allclose(twist, wrench * [1.0, 1.0, gamma**2], atol=1e-9)
    # forces in the cones allow exactly the motion cone: the plan turns at the bound
    b = compute_curvature_bounds(PAPER_PUSH)
    moving = v > 1e-3
    k = w[moving] / v[moving]
    assert np.all(k >= float(b.k_min) - 1e-9) and np.all(k <= float(b.k_max) + 1e-9)
    assert np.isclose(k.min(), float(b.k_min), rtol=1e-6)


def test_linearisation_matches_finite_differences_of_the_model(mpc):
    x = np.array([0.3, -0.2, 0.7, 0.35, -0.12])
    u = np.array([0.2, -0.4])
    A, B, c = mpc.linearize(x, u)
    np.testing.assert_allclose(c, unicycle_rk4(x, u, mpc.dt), atol=1e-12)
    h = 1e-6
    fd_a = np.stack([(unicycle_rk4(x + h * e, u, mpc.dt) - unicycle_rk4(x - h * e, u, mpc.dt))
                     / (2 * h) for e in np.eye(5)], -1)
    fd_b = np.stack([(unicycle_rk4(x, u + h * e, mpc.dt) - unicycle_rk4(x, u - h * e, mpc.dt))
                     / (2 * h) for e in np.eye(2)], -1)
    np.testing.assert_allclose(A, fd_a, atol=1e-8)
    np.testing.assert_allclose(B, fd_b, atol=1e-8)


def test_a_short_closed_loop_push_reaches_its_goal_without_sliding(mpc):
    goal = np.array([1.3, 0.12])  # the box starts at (0.66, 0): a gentle left turn
    ctrl = LTVController(mpc, goal)
    tr = simulate_push(PAPER_PUSH, v=[0.0], duration=3.0, dt=0.05, controller=ctrl,
                       body=HUSKY_BODY)
    rec = ctrl.records[0]
    assert rec.reached is not None and rec.failures == 0
    assert np.hypot(*(tr.object_W[0, -1, :2] - goal)) < 0.1
    assert float(bumper_slide(tr)[0].max()) < 1e-6
    assert np.all(tr.contact[0] > 0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(horizon=0), "horizon"), (dict(dt=-0.1), "dt"), (dict(q_force=-1.0), "q_force"),
    (dict(solver="cplex"), "solver"), (dict(force_scale=0.0), "force_scale"),
    (dict(first_iterations=0), "first_iterations"),
])
def test_bad_parameters_name_themselves(kwargs, match):
    with pytest.raises(ValueError, match=match):
        LTVPushingMPC(PAPER_PUSH, **kwargs)


def test_bad_solve_and_controller_inputs_name_themselves(mpc):
    with pytest.raises(ValueError, match="state"):
        mpc.solve([0.0, 0.0, 0.0], goal=[1.0, 0.0])
    with pytest.raises(ValueError, match="reference"):
        mpc.solve(np.zeros(5), goal=[1.0, 0.0], reference=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="goals"):
        LTVController(mpc, None)
    with pytest.raises(ValueError, match="period"):
        LTVController(mpc, [1.0, 0.0], period=0.0)


def test_relinearised_qps_converge_to_the_nonlinear_problems_solution(mpc):
    """The fixed point of the linearisations is the NLP's stationary point (IPOPT's)."""
    x0, goal = np.zeros(5), np.array([2.5, -1.0])
    prob = mpc.nonlinear_problem(x0, goal)
    nlp = casadi.nlpsol("ltv_nlp_test", "ipopt", prob["nlp"],
                        dict(ipopt=dict(print_level=0, sb="yes", tol=1e-10), print_time=False))
    out = nlp(x0=prob["x0"], lbg=prob["lbg"], ubg=prob["ubg"], lbx=prob["lbx"],
              ubx=prob["ubx"])
    assert nlp.stats()["success"]
    w = np.asarray(out["x"]).ravel()
    xi, _, fi = prob["index"]
    sol = mpc.solve(x0, goal, iterations=12)
    assert sol.success
    np.testing.assert_allclose(sol.states, w[xi], atol=1e-5)
    np.testing.assert_allclose(sol.forces, w[fi], atol=1e-5)
