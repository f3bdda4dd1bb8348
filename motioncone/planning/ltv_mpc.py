r"""A linear time-varying MPC with the contact forces as decision variables.

The stable-pushing baseline the paper compares its NMPC with (its Table II): the
approach of Bertoncelli, Ruggiero and Sabattini (2020), which keeps the box stuck to
the robot by optimising the pusher's contact forces together with the robot's motion,
the friction cones imposed explicitly, and solves a QP per control step about a
reference trajectory. The formulation below is a reconstruction, not a transcription of
that paper's equations: from what the stable-pushing paper says of the baseline (forces
as decision variables, friction cones, a reference trajectory and a linearisation; four
more decision variables per step than the NMPC's seven) and from the mechanics of this
package (``docs/paper_baselines.md`` lists what is reconstructed).

**Model.** The robot state ``x = (x, y, theta, v, omega)`` in W and input
``u = (a, alpha)`` are the NMPC's (:mod:`motioncone.planning.mpc`: the unicycle with
integrators, one RK4 step of ``dt`` per stage). The line contact is represented by its
two ends ``(-depth/2, y_1)`` and ``(-depth/2, y_2)`` in O, each with a normal force
``f_n`` (along +x of O) and a tangential one ``f_t`` (along +y); the four are the
stage's force variables ``f = (f_n1, f_t1, f_n2, f_t2)``. Their wrench on the box is
``w = W f`` (``tau = x f_y - y f_x``). While the contact sticks the box moves with the
robot, its twist in O ``t(v, omega) = (v - omega y_o, omega d_ro, omega)``, and under
quasi-static sliding on the ellipsoidal limit surface the twist is ``H w`` with
``H = diag(1, 1, gamma^2) / s`` (normality; ``s`` sets the force unit, the force scale
in N s/m, and changes no motion). Every stage ``k = 1..N`` therefore holds

.. math::

    t(v_k, \omega_k) = H W f_k, \qquad |f_{t,i}| \le \mu f_{n,i} \; (i = 1, 2),

linear in ``(v_k, omega_k, f_k)``: the twists these constraints admit are exactly the
motion cone of the line contact, so a plan that satisfies them keeps
``k_min v <= omega <= k_max v`` for the ellipsoid's bounds
(:func:`~motioncone.compute_curvature_bounds`) without being given them.

**The QP.** The dynamics are linearised about a reference trajectory ``(xbar, ubar)``
(the previous plan shifted by the control period; at the first solve, rest at the
measured state, re-linearised ``first_iterations`` times)::

    x_{k+1} = F(xbar_k, ubar_k) + A_k (x_k - xbar_k) + B_k (u_k - ubar_k)

and the object's centre ``p_o(x) = p + R(theta) (d_ro, y_o)`` about the same points.
The cost is quadratic,

.. math::

    \sum_{k=1}^{N} q_{track} \lVert p_o^k - r_k \rVert^2 + q_v v_k^2 + q_\omega \omega_k^2
    + q_f \lVert f_k \rVert^2 + q_{goal} \lVert p_o^N - p_{goal} \rVert^2,

with ``r_k`` the reference object positions (a path's points ahead of the box, or, for a
goal, the straight line from the box to the goal travelled at ``reference_speed``), and
the speed and acceleration limits of :class:`~motioncone.planning.limits.RobotLimits` as
bounds. The QP is solved by CasADi's conic interface (qpOASES by default; proxqp, OSQP
or CasADi's own qrqp), whose plugins ship with the CasADi wheel the NMPC already needs,
so the baseline adds no dependency. An answer that violates a constraint by more than
``FEASIBILITY_TOLERANCE`` is a failed solve whatever the solver reports.

CasADi is imported on first use (the ``plan`` extra).
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stdout
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array
from ..push import PushConfiguration
from ..sim import Command, SimState
from .closed_loop import (
    PlanRecord,
    ReferencePath,
    batch_starts,
    receding_step,
    to_task_frame,
)
from .limits import RobotLimits, one_push
from .mpc import MAX_HORIZON, NU, NX, import_casadi, unicycle_step

_IntArray = NDArray[np.intp]

#: The most linearisations (QPs) one solve may make.
MAX_ITERATIONS = 100

__all__ = ["MAX_ITERATIONS", "LTVController", "LTVPushingMPC", "LTVSolution", "QP_SOLVERS"]

#: Number of force variables per stage: normal and tangential at each end of the contact.
NF = 4
#: QP solvers of CasADi's conic interface the MPC can use.
QP_SOLVERS = ("qpoases", "proxqp", "osqp", "qrqp")
#: Iterations of one QP (qrqp's active-set iterations; OSQP gets 40 times as many).
QP_MAX_ITER = 500
#: OSQP's absolute and relative tolerances.
OSQP_TOLERANCE = 1e-5
#: A QP's answer violating a constraint or bound by more than this (in the constraint's
#: units: m/s, rad/s, force units) counts as failed, whatever the solver reports.
FEASIBILITY_TOLERANCE = 1e-4
#: Default speed of a goal's straight-line reference as a fraction of ``v_max``.
REFERENCE_SPEED_FRACTION = 0.8


@dataclass
class LTVSolution:
    """One solve of the LTV MPC.

    Parameters
    ----------
    states : numpy.ndarray, shape (N + 1, 5)
        Planned ``(x, y, theta, v, omega)`` (W frame).
    inputs : numpy.ndarray, shape (N, 2)
        Planned ``(a, alpha)``.
    forces : numpy.ndarray, shape (N, 4)
        Planned contact forces ``(f_n1, f_t1, f_n2, f_t2)`` at stages ``1..N`` (in O,
        units of the force scale).
    success : bool
        Whether every QP of the solve was solved.
    status : str
        The last QP's return status.
    solve_time : float
        Wall time of the solve (all its QPs), seconds.
    iterations : int
        QPs solved (linearisations).
    """

    states: FloatArray
    inputs: FloatArray
    forces: FloatArray
    success: bool
    status: str
    solve_time: float
    iterations: int = 1

    def shifted(self, by: float, dt: float) -> LTVSolution:
        """The plan ``by`` seconds later (stages interpolated, the last held)."""
        return LTVSolution(_shift_rows(self.states, by / dt), _shift_rows(self.inputs, by / dt),
                           _shift_rows(self.forces, by / dt), self.success, self.status, 0.0,
                           self.iterations)


def _shift_rows(rows: FloatArray, by: float) -> FloatArray:
    """Rows of a uniform grid read ``by`` (>= 0) steps later, linearly, the last one held."""
    n = len(rows)
    t = np.minimum(np.arange(n) + by, n - 1)
    i = np.floor(t).astype(int)
    j = np.minimum(i + 1, n - 1)
    f = (t - i)[:, None]
    return (1.0 - f) * rows[i] + f * rows[j]


def _scalar(name: str, value: Any, *, strict: bool = False) -> float:
    """One finite number >= 0 (> 0 when ``strict``), or a ValueError naming it."""
    arr = as_float_array(name, value, lower=0.0, strict=strict)
    if arr.ndim:
        raise ValueError(f"{name} must be one number, got {value!r}")
    return float(arr)


class LTVPushingMPC:
    """The LTV MPC stable-pushing baseline: forces, friction cones, one QP per step.

    Parameters
    ----------
    push : PushConfiguration
        One push (shape ``()``): ``mu``, ``d_ro``, ``y_o``, ``depth``, the contact segment
        and the limit surface's ``gamma`` (an ellipsoid: the footprint's, or the push's
        own when it is one).
    horizon : int, optional
        Stages ``N`` (default 20, as the NMPC).
    dt : float, optional
        Stage length, seconds, > 0 (default 0.1).
    q_goal, q_v, q_omega : float, optional
        Terminal and stage weights, >= 0 (default 1, 0.1, 0.1, the NMPC's).
    q_track : float, optional
        Weight of the reference tracking, 1/m^2, >= 0 (default 10, the NMPC's).
    q_force : float, optional
        Weight of the forces' squares, >= 0 (default 1e-3: it only picks, of the force
        pairs giving the same wrench, the one sharing the tangential load evenly).
    force_scale : float, optional
        ``s`` of ``t = H W f`` with ``H = diag(1, 1, gamma^2) / s``, N s/m, > 0
        (default 1): the unit of the forces; no motion depends on it.
    limits : RobotLimits, optional
        Speed and acceleration limits (default :class:`~motioncone.planning.limits.RobotLimits`).
    solver : {"qpoases", "proxqp", "osqp", "qrqp"}, optional
        The QP solver of CasADi's conic interface (default ``"qpoases"``: an active-set
        method whose answers hold the friction cones to round-off). ``"proxqp"``
        (proximal augmented Lagrangian, tolerance 1e-5) and
        ``"osqp"`` (ADMM, to 1e-5), warm-started, are several times faster; ``"qrqp"``
        (CasADi's own active set) reports successes it has not found. All are measured in
        ``examples/paper_comparison.py``. Whatever a solver reports, an answer that
        violates a constraint by more than ``FEASIBILITY_TOLERANCE`` counts as a
        failed solve.
    first_iterations : int, optional
        Linearisations of the first solve without a previous plan, >= 1 (default 3:
        linearised at rest, the heading does not move the box, so the first QP cannot
        turn).

    Raises
    ------
    ValueError
        For a parameter out of range (the message names it), or a limit surface that is
        not an ellipsoid.
    ImportError
        Without CasADi (the ``plan`` extra).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> mpc = LTVPushingMPC(PAPER_PUSH)
    >>> sol = mpc.solve([0, 0, 0, 0, 0], goal=[3.0, 0.0])
    >>> bool(sol.success), sol.forces.shape
    (True, (20, 4))
    >>> mpc.decision_variables_per_stage
    11
    """

    def __init__(self, push: PushConfiguration, *, horizon: int = 20, dt: float = 0.1,
                 q_goal: float = 1.0, q_v: float = 0.1, q_omega: float = 0.1,
                 q_track: float = 10.0, q_force: float = 1e-3, force_scale: float = 1.0,
                 limits: RobotLimits | None = None, solver: str = "qpoases",
                 first_iterations: int = 3) -> None:
        self.push = one_push(push)
        if not self.push.has_geometry:
            raise ValueError("push must have a footprint (depth and width): the LTV MPC's "
                             "contact forces act on its face, got depth=None")
        if (isinstance(horizon, bool) or not isinstance(horizon, int | np.integer)
                or not 1 <= horizon <= MAX_HORIZON):
            raise ValueError(f"horizon must be an integer in [1, {MAX_HORIZON}], got "
                             f"{horizon!r}")
        if (isinstance(first_iterations, bool) or not isinstance(first_iterations,
                                                                 int | np.integer)
                or not 1 <= first_iterations <= MAX_ITERATIONS):
            raise ValueError(f"first_iterations must be an integer in [1, {MAX_ITERATIONS}], "
                             f"got {first_iterations!r}")
        if not isinstance(solver, str) or solver not in QP_SOLVERS:
            raise ValueError(f"solver must be one of {QP_SOLVERS}, got {solver!r}")
        if limits is not None and not isinstance(limits, RobotLimits):
            raise ValueError(f"limits must be a RobotLimits, got {limits!r}")
        self.horizon, self.first_iterations = int(horizon), int(first_iterations)
        self.dt = _scalar("dt", dt, strict=True)
        self.weights = {name: _scalar(name, value) for name, value in (
            ("q_goal", q_goal), ("q_v", q_v), ("q_omega", q_omega), ("q_track", q_track),
            ("q_force", q_force))}
        self.force_scale = _scalar("force_scale", force_scale, strict=True)
        self.limits = RobotLimits() if limits is None else limits
        self.solver_name = solver
        surface = self.push.surface()
        if getattr(surface, "matrix", None) is None:
            raise ValueError(f"push's limit surface must be an ellipsoid (the LTV MPC's "
                             f"model), got {type(surface).__name__}")
        self.gamma = float(np.asarray(surface.gamma))
        self.mu = float(self.push.mu)
        self.offset = (float(self.push.d_ro), float(self.push.y_o))
        ends = np.asarray(self.push.contact, dtype=float).reshape(2)
        self.contact_ends = (float(ends[0]), float(ends[1]))
        self._ca = import_casadi()
        self._build()

    # ----------------------------------------------------------------- the mechanics
    @property
    def decision_variables_per_stage(self) -> int:
        """State, input and force variables of one stage: 5 + 2 + 4."""
        return NX + NU + NF

    @property
    def decision_variables(self) -> int:
        """Variables of the whole QP: ``5 (N + 1) + 2 N + 4 N``."""
        return NX * (self.horizon + 1) + (NU + NF) * self.horizon

    def wrench_matrix(self) -> FloatArray:
        """``W`` (3, 4): the wrench ``(f_x, f_y, tau)`` in O of ``(f_n1, f_t1, f_n2, f_t2)``."""
        x = -0.5 * float(self.push.depth)
        y1, y2 = self.contact_ends
        # tau = x f_y - y f_x at (x, y_i) with f = (f_n, f_t)
        return np.array([[1.0, 0.0, 1.0, 0.0],
                         [0.0, 1.0, 0.0, 1.0],
                         [-y1, x, -y2, x]])

    def twist_matrix(self) -> FloatArray:
        """``T`` (3, 2): the box's twist in O of the robot's ``(v, omega)`` while it sticks."""
        d, y = self.offset
        return np.array([[1.0, -y], [0.0, d], [0.0, 1.0]])

    def limit_surface_matrix(self) -> FloatArray:
        """``H`` (3, 3) of ``twist = H wrench``: ``diag(1, 1, gamma^2) / force_scale``."""
        return np.diag([1.0, 1.0, self.gamma**2]) / self.force_scale

    def cone_matrix(self) -> FloatArray:
        """``C`` (4, 4) with ``C f <= 0`` the two friction cones ``|f_t| <= mu f_n``."""
        m = self.mu
        return np.array([[-m, 1.0, 0.0, 0.0], [-m, -1.0, 0.0, 0.0],
                         [0.0, 0.0, -m, 1.0], [0.0, 0.0, -m, -1.0]])

    def step(self, state: ArrayLike, inputs: ArrayLike) -> FloatArray:
        """The nonlinear model: the state one stage ``dt`` later (one RK4 step).

        Parameters
        ----------
        state : array_like, shape (5,)
            ``(x, y, theta, v, omega)`` in W.
        inputs : array_like, shape (2,)
            ``(a, alpha)``, held over the stage.

        Returns
        -------
        numpy.ndarray, shape (5,)
            The state ``dt`` later.

        Examples
        --------
        >>> from motioncone.cases import PAPER_PUSH
        >>> LTVPushingMPC(PAPER_PUSH).step([0, 0, 0, 0.5, 0], [0, 0]).round(3).tolist()
        [0.05, 0.0, 0.0, 0.5, 0.0]
        """
        x, u = self._vector("state", state, NX), self._vector("inputs", inputs, NU)
        return np.asarray(self._step(x, u), dtype=float).ravel()

    def linearize(self, state: ArrayLike,
                  inputs: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``A``, ``B`` and ``F(xbar, ubar)`` of the model linearised at a point.

        ``step(x, u) ~ c + A (x - xbar) + B (u - ubar)``.

        Parameters
        ----------
        state : array_like, shape (5,)
            ``xbar``.
        inputs : array_like, shape (2,)
            ``ubar``.

        Returns
        -------
        A : numpy.ndarray, shape (5, 5)
            The Jacobian in the state.
        B : numpy.ndarray, shape (5, 2)
            The Jacobian in the input.
        c : numpy.ndarray, shape (5,)
            ``step(xbar, ubar)``.

        Examples
        --------
        >>> from motioncone.cases import PAPER_PUSH
        >>> A, B, c = LTVPushingMPC(PAPER_PUSH).linearize([0, 0, 0, 0.5, 0], [0, 0])
        >>> round(float(A[1, 2]), 3), round(float(c[0]), 3)
        (0.05, 0.05)
        """
        x, u = self._vector("state", state, NX), self._vector("inputs", inputs, NU)
        a, b, c = self._jac(x, u)
        return (np.asarray(a, float), np.asarray(b, float), np.asarray(c, float).ravel())

    def object_position(self, state: ArrayLike) -> FloatArray:
        """The box's centre in W of robot states ``(..., >= 3)`` while it sticks."""
        s = np.asarray(state, dtype=float)
        d, y = self.offset
        c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
        return np.stack([s[..., 0] + c * d - sn * y, s[..., 1] + sn * d + c * y], -1)

    # ------------------------------------------------------------------- the QP
    def _vector(self, name: str, value: ArrayLike, n: int) -> FloatArray:
        arr = as_float_array(name, value)
        if arr.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},), got shape {arr.shape}")
        return arr

    def _build(self) -> None:
        """The QP's matrices as CasADi functions of the linearisation point and data."""
        ca, n = self._ca, self.horizon
        self._step = unicycle_step(ca, self.dt)
        xs, us = ca.SX.sym("xs", NX), ca.SX.sym("us", NU)
        nxt = self._step(xs, us)
        self._jac = ca.Function("linearised", [xs, us], [ca.jacobian(nxt, xs), ca.jacobian(nxt, us),
                                                  nxt])
        # parameters: x0, xbar (N+1), ubar (N), references (N), goal, q_track on/off
        npar = NX + NX * (n + 1) + NU * n + 2 * n + 2 + 1
        p = ca.SX.sym("p", npar)
        x0 = p[:NX]
        xbar = ca.reshape(p[NX:NX + NX * (n + 1)], NX, n + 1)
        o = NX + NX * (n + 1)
        ubar = ca.reshape(p[o:o + NU * n], NU, n)
        o += NU * n
        refs = ca.reshape(p[o:o + 2 * n], 2, n)
        goal = p[o + 2 * n:o + 2 * n + 2]
        track_on = p[o + 2 * n + 2]
        X = [ca.SX.sym(f"x{k}", NX) for k in range(n + 1)]
        U = [ca.SX.sym(f"u{k}", NU) for k in range(n)]
        F = [ca.SX.sym(f"f{k}", NF) for k in range(n)]  # forces at stages 1..N
        w = ca.vertcat(*self._order(X, U, F))
        HW = self.limit_surface_matrix() @ self.wrench_matrix()
        T, C = self.twist_matrix(), self.cone_matrix()
        g: list[Any] = [X[0] - x0]
        lbg: list[float] = [0.0] * NX
        ubg: list[float] = [0.0] * NX
        q = self.weights
        cost = 0
        d, y = self.offset
        for k in range(n):
            a, b, c = self._jac(xbar[:, k], ubar[:, k])
            g.append(X[k + 1] - (c + a @ (X[k] - xbar[:, k]) + b @ (U[k] - ubar[:, k])))
            lbg += [0.0] * NX
            ubg += [0.0] * NX
            vw = X[k + 1][3:5]
            g.append(ca.mtimes(ca.DM(T), vw) - ca.mtimes(ca.DM(HW), F[k]))
            lbg += [0.0] * 3
            ubg += [0.0] * 3
            g.append(ca.mtimes(ca.DM(C), F[k]))
            lbg += [-np.inf] * NF
            ubg += [0.0] * NF
            # the box's centre, linearised in the heading about xbar
            th = xbar[2, k + 1]
            po_bar = ca.vertcat(xbar[0, k + 1] + ca.cos(th) * d - ca.sin(th) * y,
                                xbar[1, k + 1] + ca.sin(th) * d + ca.cos(th) * y)
            dpo = ca.vertcat(-ca.sin(th) * d - ca.cos(th) * y, ca.cos(th) * d - ca.sin(th) * y)
            po = po_bar + X[k + 1][0:2] - xbar[0:2, k + 1] + dpo * (X[k + 1][2] - th)
            cost += (track_on * q["q_track"] * ca.sumsqr(po - refs[:, k])
                     + q["q_v"] * X[k + 1][3] ** 2 + q["q_omega"] * X[k + 1][4] ** 2
                     + q["q_force"] * ca.sumsqr(F[k]))
            if k == n - 1:
                cost += q["q_goal"] * ca.sumsqr(po - goal)
        gg = ca.vertcat(*g)
        A = ca.jacobian(gg, w)
        H, grad = ca.hessian(cost, w)
        zero = ca.DM.zeros(w.shape)
        lin = ca.substitute(grad, w, zero)
        g0 = ca.substitute(gg, w, zero)
        self._qp_data = ca.Function("qp_data", [p], [H, lin, A, g0])
        self._npar = npar
        self._lbg, self._ubg = np.array(lbg), np.array(ubg)
        self._nw = int(w.shape[0])
        self._lbx, self._ubx = self._box()
        opts: dict[str, Any] = {"error_on_fail": False}
        if self.solver_name == "qrqp":
            opts.update(print_iter=False, print_header=False, print_info=False,
                        max_iter=QP_MAX_ITER)
        elif self.solver_name == "qpoases":
            opts.update(printLevel="none", sparse=True)
        elif self.solver_name == "proxqp":
            opts.update(proxqp={"eps_abs": OSQP_TOLERANCE, "max_iter": QP_MAX_ITER * 40})
        else:
            opts.update(osqp={"verbose": False, "eps_abs": OSQP_TOLERANCE,
                              "eps_rel": OSQP_TOLERANCE, "max_iter": QP_MAX_ITER * 40,
                              "polish": True}, warm_start_primal=True)
        with _quiet():  # qpOASES prints its banner (C stdout) when its memory is made
            self._qp = ca.conic("ltv_mpc", self.solver_name,
                                {"h": H.sparsity(), "a": A.sparsity()}, opts)

    @staticmethod
    def _order(X: list[Any], U: list[Any], F: list[Any]) -> list[Any]:
        """The decision vector in stage order ``x0, u0, x1, f1, u1, ..., xN, fN``."""
        out: list[Any] = [X[0], U[0]]
        for k in range(1, len(X)):
            out += [X[k], F[k - 1]]
            if k < len(U):
                out.append(U[k])
        return out

    def _index(self) -> tuple[_IntArray, _IntArray, _IntArray]:
        """Positions of states (N+1, 5), inputs (N, 2) and forces (N, 4) in the vector."""
        n = self.horizon
        xi, ui, fi = [], [], []
        o = 0
        xi.append(np.arange(o, o + NX))
        o += NX
        ui.append(np.arange(o, o + NU))
        o += NU
        for k in range(1, n + 1):
            xi.append(np.arange(o, o + NX))
            o += NX
            fi.append(np.arange(o, o + NF))
            o += NF
            if k < n:
                ui.append(np.arange(o, o + NU))
                o += NU
        return np.array(xi), np.array(ui), np.array(fi)

    def _box(self) -> tuple[FloatArray, FloatArray]:
        xi, ui, fi = self._index()
        self._xi, self._ui, self._fi = xi, ui, fi
        return self._bounds_of(xi, ui, fi, free_first=True)

    def _bounds_of(self, xi: _IntArray, ui: _IntArray, fi: _IntArray, *,
                   free_first: bool) -> tuple[FloatArray, FloatArray]:
        """Bounds on the decision vector: speeds, accelerations, normal forces >= 0."""
        lo, hi = np.full(self._nw, -np.inf), np.full(self._nw, np.inf)
        lim = self.limits
        lo[xi[:, 3]], hi[xi[:, 3]] = 0.0, lim.v_max
        lo[xi[:, 4]], hi[xi[:, 4]] = -lim.omega_max, lim.omega_max
        lo[ui[:, 0]], hi[ui[:, 0]] = -lim.a_max, lim.a_max
        lo[ui[:, 1]], hi[ui[:, 1]] = -lim.alpha_max, lim.alpha_max
        lo[fi[:, 0]], lo[fi[:, 2]] = 0.0, 0.0
        if free_first:  # the measured stage 0 is fixed by the equality
            lo[xi[0]], hi[xi[0]] = -np.inf, np.inf
        return lo, hi

    def nonlinear_problem(self, state: ArrayLike, goal: ArrayLike, *,
                          stagewise: bool = False) -> dict[str, Any]:
        """The same problem before linearisation: an NLP for ``casadi.nlpsol``.

        The nonlinear dynamics and box position instead of their linearisations, the
        same variables, constraints, bounds and cost, without a reference (only the
        goal). ``examples/paper_comparison.py`` tries IPOPT and fatrop on it.

        Parameters
        ----------
        state : array_like, shape (5,)
            The measured state.
        goal : array_like, shape (2,)
            The box's goal in W.
        stagewise : bool, optional
            False (default): the QP's problem, stage ``k``'s forces with the velocity of
            state ``k`` for ``k = 1..N`` (so the last stage has forces). True: the
            forces of stage ``k`` with state ``k`` for ``k = 0..N-1``, every constraint
            local to one stage and none on the last state, the form a structured
            optimal-control solver (fatrop) accepts; the measured velocity must then
            lie in the motion cone.

        Returns
        -------
        dict
            ``nlp`` (``x``, ``f``, ``g``: CasADi expressions), ``lbg``, ``ubg``, ``lbx``,
            ``ubx``, ``x0`` (rest at ``state``), ``equality`` (per constraint row) and
            ``index`` (the states', inputs' and forces' positions in ``x``).
        """
        ca, n = self._ca, self.horizon
        x0 = self._vector("state", state, NX)
        g_goal = self._vector("goal", goal, 2)
        X = [ca.SX.sym(f"x{k}", NX) for k in range(n + 1)]
        U = [ca.SX.sym(f"u{k}", NU) for k in range(n)]
        F = [ca.SX.sym(f"f{k}", NF) for k in range(n)]
        if stagewise:
            w = ca.vertcat(*[v for k in range(n) for v in (X[k], U[k], F[k])], X[n])
            index = self._stagewise_index()
            lbx, ubx = self._bounds_of(*index, free_first=False)
        else:
            w = ca.vertcat(*self._order(X, U, F))
            index = (self._xi, self._ui, self._fi)
            lbx, ubx = self._lbx.copy(), self._ubx.copy()
        HW = self.limit_surface_matrix() @ self.wrench_matrix()
        T, C = self.twist_matrix(), self.cone_matrix()
        d, y = self.offset
        q = self.weights
        rows: list[Any] = []
        lbg: list[float] = []
        ubg: list[float] = []
        eq: list[bool] = []

        def add(row: Any, lo: float, hi: float, m: int) -> None:
            rows.append(row)
            lbg.extend([lo] * m)
            ubg.extend([hi] * m)
            eq.extend([lo == hi] * m)

        cost = 0
        for k in range(n):  # stage order: dynamics, (x0), contact, cones
            add(X[k + 1] - self._step(X[k], U[k]), 0.0, 0.0, NX)
            if k == 0:
                add(X[0] - x0, 0.0, 0.0, NX)
            moving = X[k] if stagewise else X[k + 1]
            add(ca.mtimes(ca.DM(T), moving[3:5]) - ca.mtimes(ca.DM(HW), F[k]), 0.0, 0.0, 3)
            add(ca.mtimes(ca.DM(C), F[k]), -np.inf, 0.0, NF)
            s = X[k + 1]
            cost += (q["q_v"] * s[3] ** 2 + q["q_omega"] * s[4] ** 2
                     + q["q_force"] * ca.sumsqr(F[k]))
        s = X[n]
        po = ca.vertcat(s[0] + ca.cos(s[2]) * d - ca.sin(s[2]) * y,
                        s[1] + ca.sin(s[2]) * d + ca.cos(s[2]) * y)
        cost += q["q_goal"] * ca.sumsqr(po - g_goal)
        start = np.zeros(self._nw)
        start[index[0].ravel()] = np.tile(np.r_[x0[:3], 0.0, 0.0], n + 1)
        return dict(nlp=dict(x=w, f=cost, g=ca.vertcat(*rows)), lbg=np.array(lbg),
                    ubg=np.array(ubg), lbx=lbx, ubx=ubx, x0=start, equality=eq, index=index)

    def _stagewise_index(self) -> tuple[_IntArray, _IntArray, _IntArray]:
        """Positions of states, inputs and forces in the order ``x0, u0, f0, ..., xN``."""
        n, stage = self.horizon, NX + NU + NF
        base = np.arange(n)[:, None] * stage
        xi = np.vstack([base + np.arange(NX), n * stage + np.arange(NX)[None]])
        return xi, base + NX + np.arange(NU), base + NX + NU + np.arange(NF)

    def solve(self, state: ArrayLike, goal: ArrayLike, reference: ArrayLike | None = None,
              warm: LTVSolution | None = None, iterations: int | None = None) -> LTVSolution:
        """Plan from a robot state: QPs linearised about ``warm`` (or rest), tracking.

        Parameters
        ----------
        state : array_like, shape (5,)
            ``(x, y, theta, v, omega)`` now, in W.
        goal : array_like, shape (2,)
            The box's goal in W, metres.
        reference : array_like, shape (N, 2), optional
            Object positions to track at stages ``1..N``; default none (only the goal).
        warm : LTVSolution, optional
            The trajectory to linearise about (a previous plan, shifted); default rest at
            ``state``.
        iterations : int, optional
            QPs (linearisations, each about the last one's plan): default 1 with
            ``warm``, ``first_iterations`` without.

        Returns
        -------
        LTVSolution
            ``success`` False when a QP failed (its plan is then the last good one, or
            rest).
        """
        x0 = self._vector("state", state, NX)
        g = self._vector("goal", goal, 2)
        if warm is not None and not isinstance(warm, LTVSolution):
            raise ValueError(f"warm must be an LTVSolution (a previous solve's) or None, got "
                             f"{warm!r}")
        n = self.horizon
        if reference is None:
            ref, on = np.zeros((n, 2)), 0.0
        else:
            ref = as_float_array("reference", reference, meaning="object positions, metres")
            if ref.shape != (n, 2):
                raise ValueError(f"reference must have shape ({n}, 2), got shape {ref.shape}")
            on = 1.0
        its = (1 if warm is not None else self.first_iterations) if iterations is None else (
            iterations)
        if (isinstance(its, bool) or not isinstance(its, int | np.integer)
                or not 1 <= its <= MAX_ITERATIONS):
            raise ValueError(f"iterations must be an integer in [1, {MAX_ITERATIONS}], got "
                             f"{iterations!r}")
        if warm is None:
            xbar = np.tile(x0, (n + 1, 1))
            xbar[:, 3:] = 0.0
            xbar[0] = x0
            ubar, fbar = np.zeros((n, NU)), np.zeros((n, NF))
        else:
            xbar, ubar, fbar = warm.states.copy(), warm.inputs.copy(), warm.forces.copy()
            xbar[0] = x0
        start = time.perf_counter()
        ok, status, sol_w, lam = True, "", None, None
        for _ in range(int(its)):
            par = np.concatenate([x0, xbar.ravel(), ubar.ravel(), ref.ravel(), g, [on]])
            H, lin, A, g0 = self._qp_data(par)
            w0 = np.zeros(self._nw)
            w0[self._xi.ravel()] = xbar.ravel()
            w0[self._ui.ravel()] = ubar.ravel()
            w0[self._fi.ravel()] = fbar.ravel()
            args = dict(h=H, g=lin, a=A, lba=self._lbg - np.asarray(g0).ravel(),
                        uba=self._ubg - np.asarray(g0).ravel(), lbx=self._lbx,
                        ubx=self._ubx, x0=w0)
            if lam is not None:
                args.update(lam_a0=lam[0], lam_x0=lam[1])
            out = self._qp(**args)
            stats = self._qp.stats()
            status = str(stats.get("return_status", ""))
            w = np.asarray(out["x"], dtype=float).ravel()
            if not bool(stats.get("success", False)) or not np.all(np.isfinite(w)):
                ok = False
                break
            viol = _violation(w, A, args)
            if viol > FEASIBILITY_TOLERANCE:  # a "solved" QP whose answer is not feasible
                ok, status = False, f"{status} (constraint violation {viol:.2g})"
                break
            sol_w, lam = w, (out["lam_a"], out["lam_x"])
            xbar, ubar, fbar = w[self._xi], w[self._ui], w[self._fi]
        elapsed = time.perf_counter() - start
        return LTVSolution(xbar, ubar, fbar, ok and sol_w is not None, status, elapsed,
                           int(its))


@contextmanager
def _quiet() -> Iterator[None]:
    """Standard output (Python's, which CasADi prints to, and the C library's) silenced."""
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # no real file behind sys.stdout
        fd = 1
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null, redirect_stdout(null):
            os.dup2(null.fileno(), fd)
            yield
    finally:
        _flush_c_stdout()  # what C buffered goes to the null device, not later to fd
        os.dup2(saved, fd)
        os.close(saved)


def _flush_c_stdout() -> None:
    """Flush the C library's buffered output streams, where the C library is found."""
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError, TypeError):  # pragma: no cover - no libc to ask
        pass


def _violation(w: FloatArray, a: Any, args: dict[str, Any]) -> float:
    """The largest violation of ``lba <= A w <= uba`` and ``lbx <= w <= ubx``."""
    aw = np.asarray(a @ w, dtype=float).ravel()
    lba, uba = np.asarray(args["lba"], float), np.asarray(args["uba"], float)
    rows = np.maximum(lba - aw, aw - uba)
    box = np.maximum(args["lbx"] - w, w - args["ubx"])
    return float(max(np.max(rows, initial=0.0), np.max(box, initial=0.0)))


class LTVController:
    """The simulator's controller from an :class:`LTVPushingMPC` (the library's protocol).

    One plan per configuration of the batch, linearised about the previous plan shifted
    by the control period; the command held over a period is the plan's velocity after
    its first acceleration for that period (no projection into any bounds: the friction
    cones of the QP are what keeps the box stuck). A failed QP is not applied: the
    shifted previous plan is used instead, and counted. A configuration whose box is
    within ``tolerance`` of its goal (and, with a reference, at its end) asks to stop.

    Parameters
    ----------
    mpc : LTVPushingMPC
        The planner.
    goals : array_like, shape (B, 2) or (2,), or None
        The box's goal per configuration in the task frame; None (only with a
        ``reference``): the reference's end.
    start : array_like, shape (B, 3) or (3,), optional
        Where the simulator's robot starts in the task frame (default the origin).
    period : float, optional
        Control period, seconds, > 0 (default 0.05).
    tolerance : float, optional
        Delivery distance, metres, >= 0 (default 0.1).
    reference : optional
        One path for every configuration: an array ``(M, 2)`` of object positions, a
        :class:`~motioncone.planning.closed_loop.ReferencePath` or a path with ``object_poses``.
        Default None: a goal's straight line, from where the box is at each step.
    reference_speed : float, optional
        Speed of the reference points ahead of the box, m/s, > 0 (default
        ``0.8 v_max``).

    Examples
    --------
    >>> from motioncone import simulate_push
    >>> from motioncone.cases import PAPER_PUSH
    >>> ctrl = LTVController(LTVPushingMPC(PAPER_PUSH), [1.5, 0.0])
    >>> tr = simulate_push(PAPER_PUSH, v=[0.0], duration=0.5, dt=0.05, controller=ctrl)
    >>> len(ctrl.records[0].solve_times)
    10
    """

    def __init__(self, mpc: LTVPushingMPC, goals: ArrayLike | None, *,
                 start: ArrayLike = (0, 0, 0), period: float = 0.05,
                 tolerance: float = 0.1, reference: Any = None,
                 reference_speed: float | None = None) -> None:
        if not isinstance(mpc, LTVPushingMPC):
            raise ValueError(f"mpc must be an LTVPushingMPC, got {type(mpc).__name__}")
        self.mpc = mpc
        self.reference = None if reference is None else ReferencePath.from_path(reference)
        if goals is None:
            if self.reference is None:
                raise ValueError("goals must be given (shape (B, 2) or (2,)) unless a "
                                 "reference is, got goals=None")
            g = self.reference.end[None]
        else:
            g = as_float_array("goals", goals, meaning="object goals, metres")
            if g.shape[-1:] != (2,) or g.ndim > 2:
                raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
        self.goals = g.reshape(-1, 2)
        self.start = batch_starts(start, len(self.goals))
        self.period = _scalar("period", period, strict=True)
        self.tolerance = _scalar("tolerance", tolerance)
        speed = (REFERENCE_SPEED_FRACTION * mpc.limits.v_max if reference_speed is None
                 else reference_speed)
        self.reference_speed = _scalar("reference_speed", speed, strict=True)
        b = len(self.goals)
        self.records = [PlanRecord() for _ in range(b)]
        self._plans: list[LTVSolution | None] = [None] * b
        self._velocity = np.zeros((b, 2))
        self._progress = np.zeros(b)

    def __call__(self, state: SimState) -> Command:
        """Commands ``(v, omega)`` and ``stop`` (delivered), shape (B,)."""
        t = float(state.t)
        robot = to_task_frame(self.start, np.asarray(state.robot_W, float).reshape(-1, 3))
        obj = to_task_frame(self.start, np.asarray(state.object_W, float).reshape(-1, 3))
        if len(robot) != len(self.goals):
            raise ValueError(f"the batch has {len(robot)} configurations but "
                             f"{len(self.goals)} goals were given")
        for i in range(len(self.goals)):
            rec = self.records[i]
            ref = self._track(i, obj[i, :2])
            at_end = (self.reference is None
                      or self._progress[i] >= self.reference.length - 2 * self.tolerance)
            if (rec.reached is None and at_end
                    and np.hypot(*(obj[i, :2] - self.goals[i])) < self.tolerance):
                rec.reached = rec.stopped = t
            self._velocity[i] = 0.0 if rec.reached is not None else self._command(
                i, robot[i], ref)
            rec.commands.append((t, float(self._velocity[i, 0]), float(self._velocity[i, 1])))
        stop = np.array([r.reached is not None for r in self.records])
        return Command(self._velocity[:, 0].copy(), self._velocity[:, 1].copy(), stop)

    def _track(self, i: int, obj: FloatArray) -> FloatArray:
        """The stage 1..N reference of configuration ``i``."""
        n, dt = self.mpc.horizon, self.mpc.dt
        ahead = self.reference_speed * dt * np.arange(1, n + 1)
        if self.reference is None:  # the straight line from the box to the goal
            gap = self.goals[i] - obj
            dist = float(np.hypot(*gap))
            if dist < 1e-12:
                return np.tile(self.goals[i], (n, 1))
            return obj + np.minimum(ahead, dist)[:, None] * (gap / dist)
        reach = self.mpc.limits.v_max * n * dt
        s = self.reference.progress(obj, since=float(self._progress[i]), window=reach)
        self._progress[i] = s
        self.records[i].progress.append(s)
        return self.reference.at(s + ahead)

    def _command(self, i: int, pose: FloatArray, ref: FloatArray) -> FloatArray:
        state = np.r_[pose, self._velocity[i]]

        def solve(warm: LTVSolution | None) -> LTVSolution:
            return self.mpc.solve(state, self.goals[i], ref, warm)

        self._plans[i], command = receding_step(
            solve, self._plans[i], self._velocity[i], self.records[i], self.mpc.limits,
            self.period, self.mpc.dt)
        return np.array(command)
