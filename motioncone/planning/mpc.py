r"""The paper's stable-pushing NMPC (its Sec. IV), built with CasADi.

The robot state is ``x = (x, y, theta, v, omega)`` in the world frame W, the input the
accelerations ``u = (a, alpha)``; the model is the unicycle with integrators,
discretised by one RK4 step of ``dt`` per stage (multiple shooting: every stage's state
is a decision variable, tied to the last by an equality). The problem is

.. math::

    \min \sum_{t=0}^{N-1} q_v v_t^2 + q_\omega \omega_t^2
    + q_{goal} \sqrt{\lVert p_o^N - p_{goal} \rVert^2 + \varepsilon^2}
    + q_{track} \sum_{k=1}^{N} \lVert p_o^k - r_k \rVert^2

subject to ``v >= 0``, ``k_min v <= omega <= k_max v`` (the sticking constraint of a
:class:`~motioncone.CurvatureBounds`, optionally shrunk by ``margin``), speed and
acceleration limits (:class:`RobotLimits`) and, for every elliptical obstacle, every
disc modelling the robot and the object clear of it. The discs are one about the wheel
axis and one about the object's centre (``robot_radius``, ``object_radius``) or, given
a ``footprint`` (:class:`~motioncone.planning.world.Shapes`), discs covering the robot's
rectangle and the box's (:func:`~motioncone.planning.world.cover_rectangle`: every point
of a rectangle in some disc, no disc point more than ``cover_excess`` outside it). A
disc is held clear of an ellipse by keeping its centre outside an ellipse that contains
the ellipse plus the disc
(:meth:`~motioncone.planning.world.EllipticalObstacle.disc_level`): conservative, by
at most :meth:`~motioncone.planning.world.EllipticalObstacle.disc_axes`' excess (0 for
a circle, 3.5 mm for the paper's robot disc round a 0.3 x 0.2 m ellipse). A closed
loop's report says how close each disc came
(:func:`~motioncone.planning.closed_loop.obstacle_clearance`).
``p_o = p_r + R(theta) (d_ro, y_o)`` is the object's centre while the contact sticks.
The contact ``(d_ro, y_o)`` and the bounds ``(k_min, k_max)`` are parameters of the NLP,
not constants: :meth:`StablePushingMPC.solve` takes the measured ones
(``offset``, ``k_range``) at every solve, so a closed loop models the box where it
really sits on the bumper (:class:`~motioncone.planning.MPCController`); by default they
are the push's. The smoothed norm (``eps = smoothing``) replaces the paper's Euclidean norm,
whose gradient is undefined at the goal. The tracking term is on only when a reference
``r_1..r_N`` of object positions is passed to :meth:`StablePushingMPC.solve` (its weight
is a parameter of the NLP: without a reference it is 0 and the problem is the paper's).

CasADi is imported on first use (the ``plan`` extra):
``pip install "motioncone[plan]"``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array
from ..bounds import CurvatureBounds
from ..push import PushConfiguration
from .limits import RobotLimits, one_push, sticking_bounds
from .paths import hold_unbounded_side
from .world import ConvexPolygon, EllipticalObstacle, Shapes, cover_rectangle

__all__ = ["COVER_EXCESS", "MPCSolution", "StablePushingMPC", "enclosing_ellipse",
           "import_casadi"]

#: Metres: the default ``cover_excess`` of :class:`StablePushingMPC`, the farthest a disc
#: covering the robot's or the box's rectangle reaches outside it (6 discs each for the
#: Husky's 0.985 x 0.67 m body and a 1.0 x 0.6 m box; 4 for the paper's 0.32 x 0.48 m box).
COVER_EXCESS = 0.08

#: The most steps :func:`enclosing_ellipse` takes.
ELLIPSE_STEPS = 2000

#: The longest horizon an MPC is built with (stages; the paper's is 20).
MAX_HORIZON = 1000
#: Number of state and input components.
NX, NU = 5, 2
#: Solvers the MPC can use: fatrop (structure-exploiting interior point), IPOPT, and
#: CasADi's SQP method (``sqpmethod``, exact Hessian, QPs by ``qrqp`` unless
#: ``solver_options`` names another ``qpsol``).
SOLVERS = ("fatrop", "ipopt", "sqp")
#: SQP iterations before a step is handed to fatrop (warm-started steps take 1-4).
SQP_MAX_ITER = 10
#: Active-set iterations of one QP (qrqp) before the QP is given up.
QP_MAX_ITER = 100
#: fatrop's return flags (``stats()["fatrop"]["return_flag"]``), by index.
FATROP_FLAGS = ("success", "max_iter_exceeded", "stop_at_acceptable_point",
                "local_infeasibility", "line_search_failed", "error_in_step_computation",
                "unknown")
#: The fatrop flags taken as converged: optimal, or acceptable (the KKT error below
#: fatrop's ``tol_acceptable``, 1e-6, for 15 iterations in a row: IPOPT's
#: ``Solved_To_Acceptable_Level``, which CasADi counts as a success).
FATROP_CONVERGED = (0, 2)


def import_casadi() -> Any:
    """CasADi, or one clear error naming the extra that installs it.

    Returns
    -------
    module
        The ``casadi`` module.

    Raises
    ------
    ImportError
        When CasADi is not installed.

    Examples
    --------
    >>> ca = import_casadi()  # doctest: +SKIP
    """
    try:
        import casadi
    except ImportError as err:  # pragma: no cover - exercised where the extra is absent
        raise ImportError(
            "motioncone.planning's MPC needs CasADi: pip install \"motioncone[plan]\""
        ) from err
    return casadi


@dataclass
class MPCSolution:
    """One solve of the MPC: the plan, what the solver said, and its warm start.

    Parameters
    ----------
    states : numpy.ndarray, shape (N + 1, 5)
        Planned ``(x, y, theta, v, omega)`` at every stage (W frame).
    inputs : numpy.ndarray, shape (N, 2)
        Planned ``(a, alpha)``.
    success : bool
        Whether the solver converged.
    status : str
        The solver's return status.
    solve_time : float
        Wall time of the solve, seconds.
    warm : dict
        Primal and dual values (``x``, ``lam_x``, ``lam_g``) for the next warm start.
    """

    states: FloatArray
    inputs: FloatArray
    success: bool
    status: str
    solve_time: float
    warm: dict[str, FloatArray] = field(repr=False)

    def shifted(self, by: float, dt: float) -> MPCSolution:
        """The plan ``by`` seconds later: stages interpolated, the last one held."""
        states = _shift_rows(self.states, by / dt)
        inputs = _shift_rows(self.inputs, by / dt)
        warm = dict(self.warm, x=_pack(states, inputs))
        return MPCSolution(states, inputs, self.success, self.status, 0.0, warm)


def _shift_rows(rows: FloatArray, by: float) -> FloatArray:
    """Rows of a uniform grid read ``by`` (>= 0) steps later, linearly, the last one held.

    The same as ``np.interp`` column by column (the grid is uniform, so one index and one
    fraction serve every row).
    """
    n = len(rows)
    t = np.minimum(np.arange(n) + by, n - 1)
    i = np.minimum(np.floor(t).astype(int), n - 1)
    j = np.minimum(i + 1, n - 1)
    f = (t - i)[:, None]
    return (1.0 - f) * rows[i] + f * rows[j]


def _pack(states: FloatArray, inputs: FloatArray) -> FloatArray:
    """The decision vector in stage order ``x0, u0, x1, u1, ..., xN``."""
    return np.concatenate([np.hstack([states[:-1], inputs]).ravel(), states[-1]])


def _unpack(w: FloatArray, n: int) -> tuple[FloatArray, FloatArray]:
    """States (N + 1, 5) and inputs (N, 2) from the decision vector."""
    stage = NX + NU
    body = w[: n * stage].reshape(n, stage)
    states = np.vstack([body[:, :NX], w[n * stage:][None, :]])
    return states, body[:, NX:].copy()


def unicycle_step(ca: Any, dt: float) -> Any:
    """One RK4 step of the unicycle with integrators, as a CasADi function.

    Parameters
    ----------
    ca : module
        ``casadi`` (:func:`import_casadi`).
    dt : float
        The step, seconds.

    Returns
    -------
    casadi.Function
        ``(x, u) -> x'``: the state ``(x, y, theta, v, omega)`` one step on under the
        accelerations ``u = (a, alpha)`` (the NMPC's and the LTV MPC's model).
    """
    x, u = ca.SX.sym("x", NX), ca.SX.sym("u", NU)

    def f(s: Any) -> Any:
        return ca.vertcat(s[3] * ca.cos(s[2]), s[3] * ca.sin(s[2]), s[4], u[0], u[1])

    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return ca.Function("step", [x, u], [x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)])


@dataclass(frozen=True)
class _Problem:
    """What the NLP is made of (the fields :class:`StablePushingMPC` validated)."""

    horizon: int
    dt: float
    weights: tuple[float, float, float]  # q_goal, q_v, q_omega
    k_range: tuple[float, float]  # the (shrunk) bounds the plan holds, +-inf for none
    offset: tuple[float, float]  # (d_ro, y_o): the object's centre in R
    obstacles: tuple[EllipticalObstacle, ...]
    robot_discs: tuple[tuple[float, float, float], ...]  # (x, y, r): in R, about the axis
    box_discs: tuple[tuple[float, float, float], ...]  # (x, y, r): in R, about the box centre
    smoothing: float
    q_track: float = 0.0  # weight of the reference tracking term when a reference is given

    @property
    def radii(self) -> tuple[float, float]:
        """Radii of the discs about the wheel axis and the box's centre holding the discs."""
        return tuple(max(float(np.hypot(x, y)) + r for x, y, r in discs)  # type: ignore
                     for discs in (self.robot_discs, self.box_discs))


def _path(ca: Any, s: Any, prob: _Problem, offset: Any,
          k_par: Any) -> tuple[list[Any], list[float]]:
    """Path constraints ``g <= 0`` of one state: sticking, then obstacles.

    ``offset`` and ``k_par`` are the NLP's parameters ``(d_ro, y_o)`` and
    ``(k_min, k_max)``; a bound infinite in ``prob.k_range`` has no constraint.
    """
    g: list[Any] = []
    k_lo, k_hi = prob.k_range
    if np.isfinite(k_lo):
        g.append(k_par[0] * s[3] - s[4])
    if np.isfinite(k_hi):
        g.append(s[4] - k_par[1] * s[3])
    for obs in prob.obstacles:
        for discs, base in ((prob.robot_discs, (0.0, 0.0)), (prob.box_discs, offset)):
            for x, y, r in discs:
                c = _object_position(ca, s, (base[0] + x, base[1] + y))
                g.append(1.0 - obs.disc_level(c[0], c[1], r))
    return g, [0.0] * len(g)


def _object_position(ca: Any, s: Any, offset: Any) -> Any:
    """``p_r + R(theta) (d_ro, y_o)``."""
    d, y = offset[0], offset[1]
    c, sn = ca.cos(s[2]), ca.sin(s[2])
    return ca.vertcat(s[0] + c * d - sn * y, s[1] + sn * d + c * y)


def _build_nlp(ca: Any, prob: _Problem) -> tuple[dict[str, Any], dict[str, Any]]:
    """The NLP in fatrop's stage order: per stage, dynamics, then (stage 0) x0, then path.

    Returns the problem (``x``, ``p``, ``f``, ``g``) and its constraint data
    (``lbg``, ``ubg``, ``equality``). The parameter is
    ``(x0, goal, w, r_1, ..., r_N, d_ro, y_o, k_min, k_max)``: ``w`` weighs the tracking
    of the reference object positions ``r_k`` (0: off); ``(d_ro, y_o)`` places the object
    in R and ``(k_min, k_max)`` are the sticking bounds held.
    """
    n = prob.horizon
    step = unicycle_step(ca, prob.dt)
    p = ca.SX.sym("p", NX + 3 + 2 * n + 4)
    offset = p[NX + 3 + 2 * n: NX + 5 + 2 * n]
    k_par = p[NX + 5 + 2 * n: NX + 7 + 2 * n]
    xs = [ca.SX.sym(f"x{k}", NX) for k in range(n + 1)]
    us = [ca.SX.sym(f"u{k}", NU) for k in range(n)]
    g: list[Any] = []
    lbg: list[float] = []
    ubg: list[float] = []
    eq: list[bool] = []

    def add(rows: list[Any], lo: list[float], hi: list[float], is_eq: bool) -> None:
        g.extend(rows)
        lbg.extend(lo)
        ubg.extend(hi)
        eq.extend([is_eq] * len(rows))

    q_goal, q_v, q_w = prob.weights
    cost = 0
    for k in range(n + 1):
        if k < n:
            gap = xs[k + 1] - step(xs[k], us[k])
            add([gap[i] for i in range(NX)], [0.0] * NX, [0.0] * NX, True)
            cost += q_v * xs[k][3] ** 2 + q_w * xs[k][4] ** 2
        if k == 0:
            init = xs[0] - p[:NX]
            add([init[i] for i in range(NX)], [0.0] * NX, [0.0] * NX, True)
        else:  # the first state is measured: no path constraint on it
            rows, hi = _path(ca, xs[k], prob, offset, k_par)
            add(rows, [-np.inf] * len(rows), hi, False)
            ref = p[NX + 3 + 2 * (k - 1): NX + 5 + 2 * (k - 1)]
            cost += p[NX + 2] * ca.sumsqr(_object_position(ca, xs[k], offset) - ref)
    err = _object_position(ca, xs[n], offset) - p[NX:NX + 2]
    cost += q_goal * ca.sqrt(ca.sumsqr(err) + prob.smoothing**2)
    w = ca.vertcat(*[v for k in range(n) for v in (xs[k], us[k])], xs[n])
    return (dict(x=w, p=p, f=cost, g=ca.vertcat(*g)),
            dict(lbg=np.array(lbg), ubg=np.array(ubg), equality=eq))


class StablePushingMPC:
    """The paper's stable-pushing NMPC: push the object's centre to a goal, sticking.

    Parameters
    ----------
    push : PushConfiguration
        One push (shape ``()``) with its footprint: ``d_ro`` and ``y_o`` place the
        object, and, unless ``bounds`` is given, :func:`planning_bounds` gives the
        sticking constraint.
    bounds : CurvatureBounds, optional
        Scalar bounds to hold instead (e.g. robust bounds' ``k_min``/``k_max``).
    horizon : int, optional
        Number of stages ``N`` (default 20, the paper's), at most :data:`MAX_HORIZON`.
    dt : float, optional
        Stage length, seconds (default 0.1, the paper's).
    q_goal, q_v, q_omega : float, optional
        Terminal and stage weights (default 1, 0.1, 0.1, the paper's).
    limits : RobotLimits, optional
        Speed and acceleration limits (default :class:`RobotLimits`).
    obstacles : sequence of EllipticalObstacle or PolygonalObstacle, optional
        Known obstacles in W; a convex polygon is held as its least-area enclosing
        ellipse (:func:`enclosing_ellipse`: conservative).
    robot_radius, object_radius : float, optional
        Without a ``footprint``: radii of the discs about the wheel axis and the object's
        centre bounding robot and object, metres (default 0.59, half the Husky's
        0.97 x 0.67 diagonal, and half the footprint's diagonal).
    footprint : Shapes, optional
        The robot's and the box's rectangles in R
        (:func:`~motioncone.planning.world.footprint_of`): each is modelled by the discs
        of :func:`~motioncone.planning.world.cover_rectangle` (the box's about its
        modelled centre), not by one disc; not with ``robot_radius`` or
        ``object_radius``.
    cover_excess : float, optional
        With a ``footprint``: how far, metres, > 0, the covering discs may reach outside
        a rectangle (default :data:`COVER_EXCESS`).
    margin : float, optional
        Fraction of the bounds' half-width given up on each side
        (``CurvatureBounds.shrunk``), in ``[0, 1)``; default 0.
    sticking : bool, optional
        Hold the sticking constraint (default True; False is the paper's ablation).
    smoothing : float, optional
        ``eps`` of the terminal cost ``sqrt(|e|^2 + eps^2)``, metres, >= 0 (default
        0.01; 0 is the paper's plain norm, whose gradient is undefined at the goal).
    solver : {"fatrop", "ipopt", "sqp"}, optional
        The NLP solver (default ``"fatrop"``: the fastest reliable one measured,
        ``benchmarks/bench_plan.py``). ``"sqp"`` is CasADi's SQP method with the
        active-set QP solver qrqp: a warm-started step takes 1-4 iterations and about a
        third of fatrop's time, but a step it does not converge on within
        ``SQP_MAX_ITER`` iterations costs far more and is handed to fatrop (counted in
        :attr:`fallbacks`): about 4 % of the steps when tracking paths, some of them
        taking hundreds of milliseconds, which is why it is not the default.
    q_track : float, optional
        Weight of the reference tracking term ``q_track sum_k |p_o^k - r_k|^2``, 1/m^2,
        >= 0, used when :meth:`solve` is given a reference (default 10). The goal's pull
        on the last stage has magnitude at most ``q_goal``; spread over the ``N``
        tracked stages it moves them by about ``q_goal / (2 N q_track)``, 2.5 mm with the
        defaults, well below the delivery tolerance, while the problem stays well scaled
        (the tracking Hessian ``2 q_track`` against the stage weights ``2 q_v``).
    tolerance : float, optional
        The solver's convergence tolerance on the (scaled) KKT error, > 0 (default 1e-6:
        fatrop's own 1e-8 spent its last iterations stalling at about 1e-8 on goals the
        NMPC cannot reach, and is far below what a 20 Hz receding horizon uses).
    jit : bool, optional
        Compile the problem's functions with the C compiler (CasADi ``jit``, gcc, -O2):
        about 30 % faster solves for about 3 s more construction (default False).
    solver_options : dict, optional
        Options for the solver itself, added to (and overriding) the defaults, e.g.
        ``{"mu_init": 1e-3}`` for fatrop or ``{"warm_start_init_point": "yes"}`` for
        IPOPT.
    floor_friction : float, optional
        The floor's friction coefficient ``mu_g``, > 0. When given (and ``bounds`` is
        not), the bounds are the steady turn's at ``limits.v_max``,
        ``planning_bounds(push, speed=limits.v_max, floor_friction=floor_friction)``:
        room for the box's centripetal inertia, safe at every lower speed. Default
        None: the quasi-static :func:`planning_bounds`.

    Raises
    ------
    ValueError
        For a parameter out of range (the message names it); with ``sticking``, for
        ``bounds`` that admit no sticking motion (an infeasible push's NaN bounds, or
        ``k_min > k_max``).
    ImportError
        When CasADi (the ``plan`` extra) is missing.

    Examples
    --------
    >>> mpc = StablePushingMPC(PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48))
    >>> sol = mpc.solve([0, 0, 0, 0, 0], goal=[3.0, 0.0])  # doctest: +SKIP
    >>> bool(sol.success), bool(sol.states[-1, 3] > 0)  # doctest: +SKIP
    (True, True)
    """

    def __init__(
        self, push: PushConfiguration, *, bounds: CurvatureBounds | None = None,
        horizon: int = 20, dt: float = 0.1, q_goal: float = 1.0, q_v: float = 0.1,
        q_omega: float = 0.1, limits: RobotLimits | None = None,
        obstacles: tuple[EllipticalObstacle, ...] | list[EllipticalObstacle] = (),
        robot_radius: float | None = None, object_radius: float | None = None,
        footprint: Shapes | None = None, cover_excess: float = COVER_EXCESS,
        margin: float = 0.0, sticking: bool = True, smoothing: float = 0.01,
        solver: str = "fatrop", q_track: float = 10.0, tolerance: float = 1e-6,
        jit: bool = False, solver_options: dict[str, Any] | None = None,
        floor_friction: float | None = None,
    ) -> None:
        one_push(push)
        if floor_friction is not None:
            _positive("floor_friction", floor_friction, True)
        self.floor_friction = None if floor_friction is None else float(floor_friction)
        if limits is not None and not isinstance(limits, RobotLimits):
            raise ValueError(f"limits must be a RobotLimits, got {limits!r}")
        lim = RobotLimits() if limits is None else limits
        own_bounds = bounds is None
        if bounds is None:  # the steady turn's at v_max when the floor's friction is known
            bounds = sticking_bounds(push, **({} if floor_friction is None else dict(
                speed=lim.v_max, floor_friction=floor_friction)))
        self.bounds = bounds
        if not isinstance(self.bounds, CurvatureBounds) or self.bounds.shape != ():
            raise ValueError(f"bounds must be scalar CurvatureBounds, got {bounds!r}")
        if sticking:
            _check_sticking_bounds(self.bounds)
        if (isinstance(horizon, bool) or not isinstance(horizon, int | np.integer)
                or not 1 <= horizon <= MAX_HORIZON):
            raise ValueError(f"horizon must be an integer in 1..{MAX_HORIZON}, got "
                             f"{horizon!r}")
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
        nums = {name: _positive(name, value, strict) for name, value, strict in (
            ("dt", dt, True), ("q_goal", q_goal, False), ("q_v", q_v, False),
            ("q_omega", q_omega, False), ("smoothing", smoothing, False),
            ("q_track", q_track, False), ("tolerance", tolerance, True))}
        robot_discs, box_discs = _discs(push, robot_radius, object_radius, footprint,
                                        cover_excess)
        if isinstance(obstacles, EllipticalObstacle | ConvexPolygon) or not hasattr(
                obstacles, "__iter__"):
            raise ValueError(f"obstacles must be a sequence of EllipticalObstacle or "
                             f"PolygonalObstacle, got {obstacles!r}")
        obstacles = tuple(enclosing_ellipse(o) if isinstance(o, ConvexPolygon) else o
                          for o in obstacles)
        for obs in obstacles:
            if not isinstance(obs, EllipticalObstacle):
                raise ValueError(f"obstacles must be EllipticalObstacle or PolygonalObstacle, "
                                 f"got {obs!r}")
        k_lo, k_hi = (float(k) for k in self.bounds.shrunk(_positive("margin", margin, False)))
        self.margin, self.sticking, self.solver_name = float(margin), bool(sticking), solver
        self.limits = lim
        self.problem = _Problem(
            int(horizon), nums["dt"], (nums["q_goal"], nums["q_v"], nums["q_omega"]),
            (k_lo, k_hi) if sticking else (-np.inf, np.inf),
            (float(push.d_ro), float(push.y_o)), obstacles, robot_discs, box_discs,
            nums["smoothing"], nums["q_track"])
        self.tolerance, self.jit = nums["tolerance"], bool(jit)
        if solver_options is not None and not isinstance(solver_options, dict):
            raise ValueError(f"solver_options must be a dict, got {solver_options!r}")
        self._solver, self._data = _make_solver(self.problem, solver, self.tolerance,
                                                self.jit, solver_options or {})
        #: With ``solver="sqp"``: fatrop, for the steps SQP does not converge on.
        self._fallback = (_make_solver(self.problem, "fatrop", self.tolerance, self.jit)[0]
                          if solver == "sqp" else None)
        #: Solves SQP handed to the fallback (``solver="sqp"`` only).
        self.fallbacks = 0
        self._lbx, self._ubx = _box(self.problem.horizon, self.limits)
        #: The push the MPC was built for (its nominal contact).
        self.push = push
        #: Whether the bounds are the push's own (:func:`planning_bounds`), not given.
        self.own_bounds = own_bounds
        n = self.problem.horizon
        self._p = np.zeros(NX + 3 + 2 * n + 4)
        self._p[NX + 3 + 2 * n:] = [*self.problem.offset, k_lo, k_hi]

    def obstacle_levels(self, robot_W: ArrayLike) -> FloatArray:
        """How far robot poses are inside the NLP's obstacle constraints (>= 1: clear).

        For poses ``(..., 3)`` in W with the object at the push's contact, the least
        :meth:`~motioncone.planning.world.EllipticalObstacle.disc_level` over every
        obstacle and every disc modelling the robot and the object: the constraint the
        NLP holds is ``>= 1``, so a pose below 1 is one the MPC will not drive through
        (its model is conservative: the discs reach up to ``cover_excess`` outside the
        rectangles they cover). ``inf`` without obstacles.

        Examples
        --------
        >>> from motioncone.cases import PAPER_PUSH
        >>> from motioncone.planning.world import EllipticalObstacle
        >>> mpc = StablePushingMPC(PAPER_PUSH, obstacles=[EllipticalObstacle(3, 0, 0.2, 0.2)])
        >>> levels = mpc.obstacle_levels([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
        >>> bool(levels[0] >= 1), bool(levels[1] < 1)
        (True, True)
        """
        poses = as_float_array("robot_W", robot_W, meaning="robot poses (x, y, theta) in W")
        if poses.shape[-1:] != (3,):
            raise ValueError(f"robot_W must have shape (..., 3), got shape {poses.shape}")
        prob = self.problem
        least = np.full(poses.shape[:-1], np.inf)
        c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
        for discs, base in ((prob.robot_discs, (0.0, 0.0)), (prob.box_discs, prob.offset)):
            for x, y, r in discs:
                px = poses[..., 0] + c * (base[0] + x) - s * (base[1] + y)
                py = poses[..., 1] + s * (base[0] + x) + c * (base[1] + y)
                for obs in prob.obstacles:
                    least = np.minimum(least, obs.disc_level(px, py, r))
        return least

    def object_position(self, state: ArrayLike,
                        offset: ArrayLike | None = None) -> FloatArray:
        """The object's centre in W of robot states ``(..., >= 3)`` while it sticks.

        ``offset`` is ``(d_ro, y_o)`` in R (default the push's).
        """
        s = np.asarray(state, dtype=float)
        d, y = self.problem.offset if offset is None else np.asarray(offset, float)
        c, sn = np.cos(s[..., 2]), np.sin(s[..., 2])
        return np.stack([s[..., 0] + c * d - sn * y, s[..., 1] + sn * d + c * y], -1)

    def solve(self, state: ArrayLike, goal: ArrayLike, warm: MPCSolution | None = None,
              reference: ArrayLike | None = None, *, offset: ArrayLike | None = None,
              k_range: ArrayLike | None = None) -> MPCSolution:
        """Plan from a robot state towards an object goal, optionally tracking a reference.

        Parameters
        ----------
        state : array_like, shape (5,)
            ``(x, y, theta, v, omega)`` now, in W.
        goal : array_like, shape (2,)
            The object's goal in W, metres.
        warm : MPCSolution, optional
            A previous solution (shifted, :meth:`MPCSolution.shifted`) to start from;
            default: rest at the current state.
        reference : array_like, shape (N, 2), optional
            Object positions in W to track at stages ``1..N`` (weight ``q_track``);
            default None: no tracking term, the paper's problem.
        offset : array_like, shape (2,), optional
            ``(d_ro, y_o)``: where the object's centre sits in R now (measured), metres;
            default the push's.
        k_range : array_like, shape (2,), optional
            ``(k_min, k_max)`` to hold at this solve, 1/m (the bounds of the measured
            contact, shrunk by ``margin`` as the MPC's own are); default the MPC's.
            An infinite side (the contact sticks at any turn that way) is held at
            :data:`~motioncone.planning.paths.UNBOUNDED_SIDE_CURVATURE` or the largest
            finite turn of these and the MPC's bounds. Ignored without the sticking
            constraint.

        Returns
        -------
        MPCSolution
            The plan; ``success`` False when the solver did not converge.
        """
        x0 = as_float_array("state", state, meaning="(x, y, theta, v, omega)")
        g = as_float_array("goal", goal, meaning="object goal in W, metres")
        if x0.shape != (NX,) or g.shape != (2,):
            raise ValueError(f"state must have shape (5,) and goal (2,), got {x0.shape}, "
                             f"{g.shape}")
        if warm is not None and not isinstance(warm, MPCSolution):
            raise ValueError(f"warm must be an MPCSolution (a previous solve's) or None, got "
                             f"{warm!r}")
        n = self.problem.horizon
        p = self._p.copy()
        p[:NX], p[NX:NX + 2] = x0, g
        if reference is not None:
            r = as_float_array("reference", reference, meaning="object positions, metres")
            if r.shape != (n, 2):
                raise ValueError(f"reference must have shape ({n}, 2) (one object position "
                                 f"per stage 1..N), got shape {r.shape}")
            p[NX + 2], p[NX + 3:NX + 3 + 2 * n] = self.problem.q_track, r.ravel()
        if offset is not None:
            o = as_float_array("offset", offset, meaning="(d_ro, y_o), metres")
            if o.shape != (2,):
                raise ValueError(f"offset must have shape (2,) holding (d_ro, y_o), got "
                                 f"shape {o.shape}")
            p[NX + 3 + 2 * n:NX + 5 + 2 * n] = o
        if k_range is not None:
            k = as_float_array("k_range", k_range, finite=False, meaning="(k_min, k_max), 1/m")
            if k.shape != (2,) or not k[0] <= 0.0 <= k[1]:
                raise ValueError(f"k_range must be (k_min, k_max) with k_min <= 0 <= k_max, "
                                 f"got {k_range!r}")
            p[NX + 5 + 2 * n:] = hold_unbounded_side(k, self.problem.k_range)
        args = dict(p=p, lbx=self._lbx, ubx=self._ubx, lbg=self._data["lbg"],
                    ubg=self._data["ubg"])
        if warm is None:
            rest = np.tile(np.r_[x0[:3], 0.0, 0.0], (n + 1, 1))
            args["x0"] = _pack(rest, np.zeros((n, NU)))
        else:
            args.update(x0=warm.warm["x"], lam_x0=warm.warm["lam_x"],
                        lam_g0=warm.warm["lam_g"])
        start = time.perf_counter()
        out = self._solver(**args)
        ok, status = _converged(self._solver.stats(), self.solver_name)
        if not ok and self._fallback is not None:
            self.fallbacks += 1
            out = self._fallback(**args)
            ok, again = _converged(self._fallback.stats(), "fatrop")
            status = f"sqp: {status}; fatrop fallback: {again}"
        elapsed = time.perf_counter() - start
        w = np.asarray(out["x"], dtype=float).ravel()
        states, inputs = _unpack(w, n)
        warm_out = {k: np.asarray(out[k], dtype=float).ravel() for k in ("lam_x", "lam_g")}
        return MPCSolution(states, inputs, ok and bool(np.all(np.isfinite(w))), status,
                           elapsed, dict(warm_out, x=w))


def enclosing_ellipse(polygon: ConvexPolygon, *, tolerance: float = 1e-12
                      ) -> EllipticalObstacle:
    """The least-area ellipse holding a convex polygon: the NMPC's model of a polygon.

    The NMPC's obstacle constraints are ellipses; a convex polygon obstacle (e.g. a
    :class:`~motioncone.planning.world.PolygonalObstacle`) is held by the ellipse of
    least area that contains its vertices, hence the whole polygon: conservative, by the
    area between the two (a square's is its circumscribed circle, 57 % larger; a
    triangle's its Steiner circumellipse, 2.4 times its area). Khachiyan's algorithm with
    away steps, until no vertex's lifted distance is more than ``tolerance`` off its
    optimum or after :data:`ELLIPSE_STEPS` steps (nearly coincident vertices converge
    slowly; the area is then within about 0.01 % of the least), then scaled so that every
    vertex is inside to round-off: it always holds the polygon.

    Parameters
    ----------
    polygon : ConvexPolygon
        With ``vertices`` of shape (m, 2), m >= 3.
    tolerance : float, optional
        Optimality of the vertex weights (default 1e-12), > 0.

    Returns
    -------
    EllipticalObstacle

    Raises
    ------
    ValueError
        For a polygon without ``vertices`` of shape (m, 2), m >= 3, not finite, or of no
        area.

    Examples
    --------
    >>> from motioncone.planning.world import PolygonalObstacle
    >>> e = enclosing_ellipse(PolygonalObstacle([[0, 0], [2, 0], [2, 2], [0, 2]]))
    >>> round(e.x, 9), round(e.y, 9), round(e.a, 9), round(e.b, 9)
    (1.0, 1.0, 1.414213562, 1.414213562)
    """
    pts = np.asarray(getattr(polygon, "vertices", None), dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3 or not np.all(np.isfinite(pts)):
        raise ValueError(f"polygon must have finite vertices of shape (m, 2), m >= 3, got "
                         f"{polygon!r}")
    tol = _positive("tolerance", tolerance, True)
    n = len(pts)
    q = np.vstack([pts.T, np.ones(n)])  # lifted to 3-d: the ellipse is a cone's section
    u = np.full(n, 1.0 / n)
    for _ in range(ELLIPSE_STEPS):  # Khachiyan's steps with Todd and Yildirim's away steps
        try:
            m = np.einsum("ij,ji->i", q.T, np.linalg.solve((q * u) @ q.T, q))
        except np.linalg.LinAlgError:
            raise ValueError(f"polygon must have an area, got {polygon!r}") from None
        j = int(np.argmax(m))
        held = np.flatnonzero(u > 0)
        k = int(held[np.argmin(m[held])])
        if max(m[j] - 3.0, 3.0 - m[k]) <= tol:
            break
        if m[j] - 3.0 >= 3.0 - m[k]:  # towards the vertex farthest out
            i, step = j, (m[j] - 3.0) / (3.0 * (m[j] - 1.0))
        else:  # away from the held vertex farthest in
            i, step = k, -u[k] / (1.0 - u[k])
            if m[k] > 1.0:
                step = max((m[k] - 3.0) / (3.0 * (m[k] - 1.0)), step)
        u = (1.0 - step) * u
        u[i] += step
        u[u < 0.0] = 0.0
    centre = pts.T @ u
    scatter = (pts.T * u) @ pts - np.outer(centre, centre)
    shape = np.linalg.inv(scatter) / 2.0  # (p - c)^T shape (p - c) <= 1
    d = pts - centre
    shape /= max(float(np.einsum("ij,jk,ik->i", d, shape, d).max()), 1e-300) * (1 + 1e-12)
    w, v = np.linalg.eigh(shape)
    if not np.all(w > 0):
        raise ValueError(f"polygon must have an area, got {polygon!r}")
    return EllipticalObstacle(float(centre[0]), float(centre[1]), float(1.0 / np.sqrt(w[0])),
                              float(1.0 / np.sqrt(w[1])),
                              float(np.arctan2(v[1, 0], v[0, 0])))


def _converged(stats: dict[str, Any], solver: str) -> tuple[bool, str]:
    """Whether a solve converged (fatrop: optimal or acceptable), and its status."""
    if solver == "fatrop" and "fatrop" in stats:
        flag = int(stats["fatrop"].get("return_flag", len(FATROP_FLAGS) - 1))
        name = FATROP_FLAGS[flag] if 0 <= flag < len(FATROP_FLAGS) else str(flag)
        return flag in FATROP_CONVERGED, name
    return bool(stats.get("success", False)), str(stats.get("return_status", ""))


def _check_sticking_bounds(bounds: CurvatureBounds) -> None:
    """Raise ValueError unless ``bounds`` admit a sticking motion: ``k_min <= k_max``.

    A NaN bound (an infeasible push: nothing sticks) would otherwise drop the sticking
    constraint from the NLP, which keeps only finite bounds; an infinite bound is a side
    without a constraint (an unbounded push).
    """
    lo, hi = float(bounds.k_min), float(bounds.k_max)
    if not (bool(np.all(bounds.feasible)) and lo <= hi):
        raise ValueError(f"bounds must admit a sticking motion (k_min <= k_max, feasible) to "
                         f"hold the sticking constraint, got k_min={lo!r}, k_max={hi!r} "
                         f"(regime {str(bounds.regime)!r}); pass sticking=False for none")


Discs = tuple[tuple[float, float, float], ...]


def _discs(push: PushConfiguration, robot_radius: float | None, object_radius: float | None,
           footprint: Shapes | None, cover_excess: float) -> tuple[Discs, Discs]:
    """The robot's discs ``(x, y, r)`` about the wheel axis and the box's about its centre."""
    if footprint is None:
        rob = 0.59 if robot_radius is None else _positive("robot_radius", robot_radius,
                                                          False)
        box = (0.5 * float(np.hypot(push.depth, push.width)) if object_radius is None
               else _positive("object_radius", object_radius, False))
        return ((0.0, 0.0, rob),), ((0.0, 0.0, box),)
    if not isinstance(footprint, Shapes):
        raise ValueError(f"footprint must be a Shapes (robot and box rectangles in R), got "
                         f"{footprint!r}")
    if robot_radius is not None or object_radius is not None:
        raise ValueError(f"robot_radius and object_radius model the robot and the box by "
                         f"one disc each: give them or a footprint, not both (got "
                         f"robot_radius={robot_radius!r}, object_radius={object_radius!r})")
    tol = _positive("cover_excess", cover_excess, True)
    out = []
    for centre, half in ((footprint.robot_centre, footprint.robot_half),
                         ((0.0, 0.0), footprint.box_half)):
        cover = cover_rectangle(centre, half, tol)
        out.append(tuple((float(x), float(y), cover.radius) for x, y in cover.centres))
    return out[0], out[1]


def _positive(name: str, value: Any, strict: bool) -> float:
    """One finite number >= 0 (> 0 when ``strict``)."""
    arr = as_float_array(name, value, lower=0.0, strict=strict)
    if arr.ndim:
        raise ValueError(f"{name} must be one number, got {value!r}")
    return float(arr)


def _make_solver(prob: _Problem, solver: str, tolerance: float = 1e-6, jit: bool = False,
                 extra: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
    """The CasADi solver of the problem and its constraint data."""
    ca = import_casadi()
    nlp, data = _build_nlp(ca, prob)
    opts: dict[str, Any] = dict(expand=True, print_time=False)
    if jit:
        opts.update(jit=True, compiler="shell", jit_cleanup=True,
                    jit_options=dict(flags=["-O2"], verbose=False))
    if solver == "fatrop":
        opts.update(structure_detection="auto", equality=data["equality"],
                    fatrop={**dict(print_level=0, max_iter=200, tolerance=tolerance),
                            **(extra or {})})
    elif solver == "ipopt":
        opts.update(ipopt={**dict(print_level=0, sb="yes", max_iter=200, tol=tolerance),
                           **(extra or {})})
    else:
        opts.update(qpsol="qrqp", max_iter=SQP_MAX_ITER, tol_pr=tolerance, tol_du=tolerance,
                    print_header=False, print_iteration=False, print_status=False,
                    qpsol_options=dict(print_iter=False, print_header=False,
                                       error_on_fail=False, max_iter=QP_MAX_ITER))
        if extra and "qpsol" in extra and "qpsol_options" not in extra:
            opts["qpsol_options"] = dict(error_on_fail=False)
        opts.update(extra or {})
    name = "sqpmethod" if solver == "sqp" else solver
    return ca.nlpsol("stable_pushing_mpc", name, nlp, opts), data


def _box(n: int, limits: RobotLimits) -> tuple[FloatArray, FloatArray]:
    """Simple bounds on the decision vector: ``0 <= v <= v_max``, rates and accelerations."""
    stage = NX + NU
    lo = np.full(n * stage + NX, -np.inf)
    hi = np.full(n * stage + NX, np.inf)
    for k in range(n + 1):
        o = k * stage
        lo[o + 3], hi[o + 3] = 0.0, limits.v_max
        lo[o + 4], hi[o + 4] = -limits.omega_max, limits.omega_max
        if k < n:
            lo[o + 5], hi[o + 5] = -limits.a_max, limits.a_max
            lo[o + 6], hi[o + 6] = -limits.alpha_max, limits.alpha_max
    return lo, hi
