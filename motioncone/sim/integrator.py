"""Time integration of a push: :func:`simulate_push`, its trajectory, the slide of an arc.

Every step resolves the contact mode at the current state
(:func:`~motioncone.sim.modes.select_mode`), holds the mode's relative twist and
advances the relative pose by its exact SE(2) exponential and the robot by its exact
arc, so a sticking step changes the relative pose by round-off only. The step is
**limited, not exact**: a step whose relative motion would turn the object by more than
:data:`MAX_STEP_YAW` or move a point of it by more than :data:`MAX_STEP_TRAVEL` of the
box's smaller side is split into substeps (each re-solving the mode), so a fast spin
cannot carry the box through the bumper. After each (sub)step a touching object is
projected back onto the bumper (the ``O(h^2)`` drift of a sliding corner), an object
that reaches the bumper while separated is stopped on it rather than inside it, and a
tilted object that comes back flush is snapped flush. The scheme is first order in the
mode switches.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any, NamedTuple, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_d_ro, as_float_array, broadcast_named
from ..exact_limit_surface import ExactLimitSurface
from ..limit_surface import gamma_rectangle
from ..motion_cone import robot_twist
from ..push import LimitSurfaceLike, PushConfiguration, as_push, resolve_limit_surface
from .body import BoxExtent, RobotBody, overlaps
from .contact_geometry import (
    FLUSH_YAW,
    Contact,
    PushGeometry,
    contact_of,
    rotate,
    se2_displacement,
)
from .controller import (
    AnyController,
    Controller,
    LegacyController,
    control_instants,
    is_legacy,
    parse_command,
    steps_per_call,
)
from .mode_solvers import ExactModeSolver, LinearModeSolver
from .modes import MODES, SEPARATED, STICK, select_mode
from .state import (
    QUARTER_TURN,
    UNKNOWN,
    SimState,
    SimulationError,
    check_face,
    compose,
    relative_pose,
)

__all__ = [
    "MAX_STEP_TRAVEL",
    "MAX_STEP_YAW",
    "MAX_SUBSTEPS",
    "STEP_ROUNDING",
    "PushTrajectory",
    "SimState",
    "SimulationError",
    "pursuit_controller",
    "simulate_push",
    "slide_after_arc",
]

#: Largest relative rotation of the object per (sub)step, radians.
MAX_STEP_YAW = 0.1
#: Largest relative travel of a point of the object per (sub)step, as a fraction of the
#: box's smaller side.
MAX_STEP_TRAVEL = 0.05
#: A step is split into at most this many substeps (a lower bound on the substep).
MAX_SUBSTEPS = 1000
#: A duration within this fraction of a step of a whole number of steps is that number
#: of steps (the rounding of ``duration / dt``); otherwise the last step is shortened.
STEP_ROUNDING = 1e-9


@dataclass(frozen=True)
class PushTrajectory:
    """A simulated push (batched).

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Times, seconds, from the start's time; ``t[-1]`` is where the simulation
        ended (the start's time plus ``duration``, or the controller's stop).
    object_R : numpy.ndarray, shape (..., T, 3)
        Object pose relative to the robot: centre of friction ``(x, y)`` in R
        and relative yaw.
    robot_W : numpy.ndarray, shape (..., T, 3)
        Robot pose in the world ``(x, y, theta)``.
    object_W : numpy.ndarray, shape (..., T, 3)
        Object pose in the world.
    mode : numpy.ndarray of int8, shape (..., T - 1)
        Contact mode at the start of each step (index into :data:`MODES`).
    violation : numpy.ndarray, shape (..., T - 1)
        How far the chosen mode is from consistent (largest over the step's
        substeps; at most :data:`~motioncone.sim.modes.MODE_TOL` unless no mode
        was consistent, see :func:`~motioncone.sim.modes.select_mode`).
    contact : numpy.ndarray of int, shape (..., T)
        Touching points of the face on the bumper at each state (2, 1 or 0):
        where it drops to 0 contact is lost, where it rises again re-made.
    command : numpy.ndarray, shape (..., T - 1, 2)
        The command ``(v, omega)`` held over each step.
    blocked : numpy.ndarray of bool, shape (..., T - 1)
        Steps undone because they would have carried the box into the robot's
        body (``simulate_push(body=...)``).
    final_state : SimState
        The state at ``t[-1]``: the start of the next piece.
    stopped : bool
        Whether the controller stopped the simulation (before ``duration``).

    Notes
    -----
    ``object_W`` is the pose of the box frame B (:mod:`motioncone.sim.state`),
    ``object_R`` that of the pushed face's frame O in R: the two agree for
    face 0.
    """

    t: FloatArray
    object_R: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    mode: NDArray[np.int8]
    violation: FloatArray
    contact: NDArray[np.intp]
    command: FloatArray
    blocked: NDArray[np.bool_]
    final_state: SimState
    stopped: bool

    @property
    def slid_distance(self) -> FloatArray:
        """Displacement of the object in the robot frame at the end, metres."""
        d = self.object_R[..., -1, :2] - self.object_R[..., 0, :2]
        return np.hypot(d[..., 0], d[..., 1])

    @property
    def mode_names(self) -> NDArray[np.str_]:
        """Mode names of each step."""
        return np.array(MODES)[self.mode]


class _Plant(NamedTuple):
    """The flattened batch a simulation runs on (B configurations)."""

    geometry: PushGeometry
    mu: FloatArray
    solver: LinearModeSolver | ExactModeSolver
    start_R: FloatArray  # (B, 3) the initial relative pose
    v: FloatArray  # (B,) the constant commands (or the batch shape for a controller)
    omega: FloatArray
    shape: tuple[int, ...]  # the broadcast shape of the batch
    box: BoxExtent  # the box rectangle in O, for the robot's body

    def take(self, rows: NDArray[np.intp]) -> tuple[PushGeometry, FloatArray, Any]:
        return self.geometry.take(rows), self.mu[rows], self.solver.take(rows)


def _time_grid(duration: Any, dt: Any, t0: float) -> tuple[FloatArray, float]:
    """Times of the recorded states from ``t0``, and the step.

    Steps of ``dt``, the last shortened to end on ``t0 + duration``.
    """
    values = []
    for name, value in (("duration", duration), ("dt", dt)):
        arr = as_float_array(name, value, lower=0.0, strict=True, meaning="seconds")
        if arr.ndim != 0:
            raise ValueError(f"{name} must be a single number of seconds, got {value!r}")
        values.append(float(arr))
    dur, step = values
    if step > dur:
        raise ValueError(f"dt must not exceed duration = {dur!r}, got {step!r}")
    n_steps = max(1, int(np.ceil(dur / step - STEP_ROUNDING)))
    t = t0 + np.arange(n_steps + 1, dtype=np.float64) * step
    t[-1] = t0 + dur
    return t, step


def _bumper_R(fields: dict[str, Any], face: tuple[FloatArray, FloatArray]) -> FloatArray:
    """The bumper's extent in R: ``bumper``, else the contact segment, else unbounded.

    A contact covering the whole face (the default) says nothing about the bumper's
    ends: the bumper is then unbounded.
    """
    if fields["bumper"] is not None:
        return np.asarray(fields["bumper"], dtype=float)
    contact, y_o = fields["contact"], fields["y_o"]
    covers = (contact[..., 0] <= face[0]) & (contact[..., 1] >= face[1])
    lo = np.where(covers, -np.inf, y_o + contact[..., 0])
    hi = np.where(covers, np.inf, y_o + contact[..., 1])
    return np.stack(np.broadcast_arrays(lo, hi), axis=-1)


def _plant(fields: dict[str, Any], gap: FloatArray, commands: dict[str, FloatArray],
           start_shape: tuple[int, ...]) -> _Plant:
    """Broadcast and flatten a validated push into the arrays the integrator steps."""
    dep, wid = fields["depth"], fields["width"]
    if dep is None:
        raise ValueError("simulate_push needs the object's footprint: pass depth and width")
    surface = resolve_limit_surface(fields["limit_surface"], dep, wid)
    if isinstance(surface, ExactLimitSurface) and surface.pressure is not None:
        face_lo, face_hi = surface.face_O
        face = (np.asarray(face_lo, dtype=float), np.asarray(face_hi, dtype=float))
        gam = np.asarray(surface.gamma, dtype=float)
        box_depth = np.asarray(surface.footprint[0], dtype=float)
    else:
        face = (-0.5 * wid, 0.5 * wid)
        box_depth = dep
        gam = (gamma_rectangle(dep, wid) if isinstance(surface, ExactLimitSurface)
               else np.asarray(surface.gamma, dtype=float))
    bumper = _bumper_R(fields, face)
    named = dict(mu=fields["mu"], d_ro=fields["d_ro"], y_o=fields["y_o"], depth=dep,
                 width=wid, contact=fields["contact"][..., 0], bumper=bumper[..., 0],
                 limit_surface=gam, gap=gap, box_depth=box_depth,
                 start=np.zeros(start_shape), **commands)
    shape = broadcast_named(**named)
    flat = {k: np.broadcast_to(v, shape).ravel().astype(float) for k, v in named.items()}
    half_depth = 0.5 * flat["depth"]
    face_lo, face_hi = (np.broadcast_to(f, shape).ravel().astype(float) for f in face)
    bumper_lo, bumper_hi = (np.broadcast_to(bumper[..., i], shape).ravel().astype(float)
                            for i in (0, 1))
    geometry = PushGeometry(
        half_depth, face_lo, face_hi, flat["d_ro"] - half_depth, bumper_lo, bumper_hi,
        np.minimum(flat["depth"], flat["width"]),
        np.hypot(half_depth, np.maximum(np.abs(face_lo), np.abs(face_hi))))
    gamma2 = flat["limit_surface"] ** 2
    solver: LinearModeSolver | ExactModeSolver
    if isinstance(surface, ExactLimitSurface):
        sides = (half_depth, 0.5 * flat["width"]) if surface.pressure is None else None
        solver = ExactModeSolver(surface, gamma2, sides)
    else:
        solver = LinearModeSolver(gamma2)
    start = np.stack([flat["d_ro"] + flat["gap"], flat["y_o"], np.zeros_like(half_depth)], -1)
    box = BoxExtent(-half_depth, flat["box_depth"] - half_depth, face_lo, face_hi,
                    geometry.bumper_x)
    return _Plant(geometry, flat["mu"], solver, start, flat["v"], flat["omega"], shape, box)


def _move_robot(rob_W: FloatArray, v: FloatArray, omega: FloatArray, h: FloatArray) -> FloatArray:
    """The robot's exact arc over ``h``."""
    dx, dy, dth = se2_displacement(v, np.zeros_like(v), omega, h)
    wx, wy = rotate(rob_W[:, 2], dx, dy)
    return np.stack([rob_W[:, 0] + wx, rob_W[:, 1] + wy, rob_W[:, 2] + dth], -1)


def _move_object(obj_R: FloatArray, rel: FloatArray, h: FloatArray, mode: NDArray[np.int8],
                 geo: PushGeometry) -> FloatArray:
    """The relative pose after holding ``rel`` for ``h``, back on the bumper where it touches."""
    x, y, th = obj_R[:, 0], obj_R[:, 1], obj_R[:, 2]
    dx, dy, dth = se2_displacement(rel[:, 0], rel[:, 1], rel[:, 2], h)
    ddx, ddy = rotate(th, dx, dy)  # the displacement is in O's axes at the start
    th_new = th + dth
    crossed = (np.abs(th) > FLUSH_YAW) & (np.sign(th_new) != np.sign(th))
    # a touching box that turns through flush lands flush; a separated one keeps its yaw
    snap = (mode != SEPARATED) & (crossed | (np.abs(th_new) <= FLUSH_YAW))
    th_new = np.where(snap, 0.0, th_new)
    moved = np.stack([x + ddx, y + ddy, th_new], -1)
    # touching: remove the O(h^2) drift of the gap; separated: never end inside the bumper
    after = contact_of(moved, geo)
    fix = np.isfinite(after.gap) & ((mode != SEPARATED) | (after.gap < 0.0))
    if fix.any():
        moved[fix, :2] -= after.gap[fix, None] * after.normal_R[fix]
    return moved


def _substep(rel: FloatArray, remaining: FloatArray, shortest: FloatArray,
             geo: PushGeometry) -> tuple[FloatArray, bool]:
    """The longest substep within :data:`MAX_STEP_YAW` and :data:`MAX_STEP_TRAVEL`.

    Never shorter than ``shortest`` (the step over :data:`MAX_SUBSTEPS`); the flag says
    whether that floor cut a limit.
    """
    turn = np.abs(rel[:, 2])
    travel = np.hypot(rel[:, 0], rel[:, 1]) + turn * geo.reach
    with np.errstate(divide="ignore"):
        limit = np.minimum(MAX_STEP_YAW / turn, MAX_STEP_TRAVEL * geo.size / travel)
    floored = bool(np.any((limit < shortest) & (shortest < remaining)))
    return np.minimum(remaining, np.maximum(limit, shortest)), floored


def _step(plant: _Plant, obj_R: FloatArray, rob_W: FloatArray, v: FloatArray,
          omega: FloatArray, h: float, contact: Contact) -> tuple[
              FloatArray, FloatArray, NDArray[np.int8], FloatArray]:
    """Advance every configuration by ``h``, in substeps where the motion is fast.

    ``contact`` is the contact at the start (the first substep's).

    Returns the new relative and robot poses, the mode at the start of the step and
    the largest violation of the chosen modes over its substeps.
    """
    n_cfg = len(obj_R)
    remaining = np.full(n_cfg, h)
    shortest = np.full(n_cfg, h / MAX_SUBSTEPS)
    rows = np.arange(n_cfg)
    geo, mu, solver = plant.geometry, plant.mu, plant.solver
    mode = np.zeros(n_cfg, dtype=np.int8)
    violation = np.zeros(n_cfg)
    first = True
    while rows.size:
        if not first:
            geo, mu, solver = plant.take(rows)
        pose = obj_R[rows]
        t_R = robot_twist(v[rows], omega[rows], pose[:, 0], pose[:, 1])  # at O, R axes
        tx, ty = rotate(-pose[:, 2], t_R[:, 0], t_R[:, 1])
        t_rob = np.stack([tx, ty, t_R[:, 2]], -1)
        con = contact if first else contact_of(pose, geo)
        mode_now, rel, viol = select_mode(solver, t_rob, con, mu)
        if first:
            mode, violation = mode_now, viol
        violation[rows] = np.maximum(violation[rows], viol)
        dt_sub, floored = _substep(rel, remaining[rows], shortest[rows], geo)
        if floored:
            warnings.warn(
                f"simulate_push: a step of {h!r} s needed more than MAX_SUBSTEPS = "
                f"{MAX_SUBSTEPS} substeps (relative yaw rate {np.abs(rel[:, 2]).max():.3g} "
                "rad/s); the motion within it is not resolved: reduce dt or the commands",
                RuntimeWarning, stacklevel=6)
        obj_R[rows] = _move_object(pose, rel, dt_sub, mode_now, geo)
        rob_W[rows] = _move_robot(rob_W[rows], v[rows], omega[rows], dt_sub)
        remaining[rows] -= dt_sub
        rows = rows[remaining[rows] > 0.0]
        first = False
    return obj_R, rob_W, mode, violation


def simulate_push(
    mu: ArrayLike | PushConfiguration,
    d_ro: ArrayLike | None = None,
    *,
    y_o: ArrayLike = 0.0,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact: ArrayLike | None = None,
    limit_surface: LimitSurfaceLike = None,
    bumper: ArrayLike | None = None,
    v: ArrayLike = 0.0,
    omega: ArrayLike = 0.0,
    duration: float,
    dt: float = 0.01,
    gap: ArrayLike = 0.0,
    controller: AnyController | None = None,
    start: SimState | None = None,
    control_period: float | None = None,
    body: RobotBody | None = None,
) -> PushTrajectory:
    """Simulate a robot pushing a box with commands ``(v, omega)``.

    Parameters
    ----------
    mu : PushConfiguration or array_like
        The push (then no geometry keywords), or the bumper-object friction
        coefficient of the keyword form.
    d_ro, y_o : array_like
        Object centre (centre of friction) in R, metres: where it sits on the
        bumper (``theta = 0``).
    depth, width : array_like
        The object's extent in O, metres (required).
    contact : array_like, shape (..., 2), optional
        Initial contact segment ``(y_1, y_2)`` in O; without ``bumper`` the
        bumper is exactly this segment, except that a contact covering the whole
        face (the default) leaves the bumper unbounded.
    limit_surface : optional
        ``None`` (the ellipsoid of a uniform footprint), ``"ellipsoid"``,
        ``"exact"`` (that footprint's exact surface, closed form), an
        :class:`~motioncone.EllipsoidalLimitSurface` or an
        :class:`~motioncone.ExactLimitSurface` (any load; its extent in O must be
        ``depth x width``, its pushed face is ``face_O``). Exact surfaces solve each
        mode by root finding (much slower: see ``docs/simulator.md``).
    bumper : array_like, shape (..., 2), optional
        The bumper's extent ``(y_lo, y_hi)`` in R, metres (a push description's
        ``bumper``, e.g. from :meth:`~motioncone.PushConfiguration.from_bumper`).
    v, omega : array_like, optional
        Robot forward speed (m/s) and yaw rate (rad/s), held for the push
        (default 0); with a ``controller`` they only set the batch shape.
    duration : float
        Seconds to simulate, > 0, from the start's time; the last step is
        shortened to end on it.
    dt : float, optional
        Step, seconds (default 0.01); split into substeps where the relative
        motion is fast (:data:`MAX_STEP_YAW`, :data:`MAX_STEP_TRAVEL`).
    gap : array_like, optional
        Initial gap between the face and the bumper, metres, >= 0 (default 0),
        of the default start: the object starts ``gap`` ahead of where it would
        touch, and the robot drives into it.
    controller : callable, optional
        Closed-loop commands, ``controller(state) -> (v, omega)`` or ``(v, omega,
        stop)`` with ``state`` a :class:`SimState` of the batch's shape, called at
        the control instants (:mod:`motioncone.sim.controller`); the old form
        ``controller(t, robot_W, object_W)`` (flat (B, 3) poses) is accepted.
    start : SimState, optional
        Where to start (default: the robot at the origin facing +x, the box on
        its bumper, ``gap`` ahead; :meth:`SimState.flush`,
        :meth:`SimState.against`, or a trajectory's ``final_state``). Its shape
        broadcasts with the push's.
    control_period : float, optional
        Seconds between controller calls, a whole number of steps (default: every
        step); the command is held in between.
    body : RobotBody, optional
        The robot's body behind the bumper (default none): a step that would carry
        the box into it is undone and the state says ``blocked``.

    Returns
    -------
    PushTrajectory
        Poses, modes and contact at every step, batched over the broadcast
        parameters, up to ``duration`` or the controller's stop; its
        ``final_state`` starts the next piece.

    Raises
    ------
    ValueError
        For a ``duration``, ``dt`` or ``control_period`` that is not one positive
        finite number, ``dt > duration``, a period that is not a whole number of
        steps, non-finite commands, a negative ``gap`` or one given with
        ``start``, a missing footprint, any invalid geometry, or a limit surface
        that does not fit it.
    SimulationError
        When the controller or a step fails: it says at which time, and holds
        the trajectory up to there and the state it failed in.

    Examples
    --------
    >>> tr = simulate_push(np.tan(np.radians(12)), 0.66, depth=0.32, width=0.48,
    ...                    v=0.1, omega=0.1 * 0.3, duration=4.0)
    >>> bool(tr.slid_distance < 1e-12), str(tr.mode_names[0])
    (True, 'stick')

    Two pieces give the trajectory of one call:

    >>> one = simulate_push(0.2, 0.66, depth=0.32, width=0.48, v=0.1, omega=0.05,
    ...                     duration=2.0)
    >>> first = simulate_push(0.2, 0.66, depth=0.32, width=0.48, v=0.1, omega=0.05,
    ...                       duration=1.0)
    >>> second = simulate_push(0.2, 0.66, depth=0.32, width=0.48, v=0.1, omega=0.05,
    ...                        duration=1.0, start=first.final_state)
    >>> bool(np.allclose(second.object_W[-1], one.object_W[-1], atol=1e-12))
    True
    """
    t0 = 0.0 if start is None else _check_start(start, gap)
    t, step = _time_grid(duration, dt, t0)
    commands = dict(v=as_float_array("v", v, meaning="forward speed, m/s"),
                    omega=as_float_array("omega", omega, meaning="yaw rate, rad/s"))
    gap_ = as_float_array("gap", gap, lower=0.0, meaning="metres")
    if controller is not None and not callable(controller):
        raise ValueError(f"controller must be callable, got {controller!r}")
    if body is not None and not isinstance(body, RobotBody):
        raise ValueError(f"body must be a RobotBody, got {body!r}")
    fields, _ = as_push(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=contact,
                        limit_surface=limit_surface, bumper=bumper)
    plant = _plant(fields, gap_, commands, () if start is None else start.shape)
    run = _Run(plant, t, step, start, controller, body, steps_per_call(control_period, step))
    run.advance()
    return run.trajectory()


def _check_start(start: Any, gap: ArrayLike) -> float:
    """The start's time; a start must be a SimState, and ``gap`` belongs to it."""
    if not isinstance(start, SimState):
        raise ValueError(f"start must be a SimState, got {type(start).__name__}")
    if np.any(np.asarray(gap) != 0.0):
        raise ValueError(f"gap must be 0 with a start state (give it to SimState.flush or "
                         f"SimState.against), got gap={gap!r}")
    check_face(start.face)
    for name in ("robot_W", "object_W"):
        pose = as_float_array(f"start.{name}", getattr(start, name), meaning="pose")
        if pose.shape[-1:] != (3,):
            raise ValueError(f"start.{name} must have shape (..., 3), got {pose.shape}")
    return float(as_float_array("start.t", start.t, meaning="seconds"))


class _Run:
    """One simulation: the loop over steps, the record, the controller's schedule."""

    def __init__(self, plant: _Plant, t: FloatArray, dt: float, start: SimState | None,
                 controller: AnyController | None, body: RobotBody | None, every: int) -> None:
        self.plant, self.t, self.dt, self.body, self.controller = plant, t, dt, body, controller
        n, n_steps = len(plant.mu), len(t) - 1
        self.obj = np.zeros((n, n_steps + 1, 3))
        self.rob = np.zeros((n, n_steps + 1, 3))
        self.mode = np.zeros((n, n_steps), dtype=np.int8)
        self.violation = np.zeros((n, n_steps))
        self.contact = np.full((n, n_steps + 1), UNKNOWN, dtype=np.intp)
        self.command = np.zeros((n, n_steps, 2))
        self.blocked = np.zeros((n, n_steps), dtype=bool)
        self.obj[:, 0], self.rob[:, 0], self.face, cmd, self.start_mode = _initial(plant, start)
        self.legacy = controller is not None and is_legacy(controller)
        self.calls: np.ndarray | None = None
        if controller is None:
            cmd = np.stack([plant.v, plant.omega], -1)
        else:
            first = bool(np.isnan(cmd).any())
            self.calls = control_instants(float(t[0]), dt, n_steps, every, first)
        self.cmd = np.where(np.isnan(cmd), 0.0, cmd)
        self.steps, self.stopped = 0, False
        self.touching: np.ndarray | None = None
        self.lost, self.made, self.was_blocked = (np.zeros(n, dtype=bool) for _ in range(3))

    def advance(self) -> None:
        """Step until the duration or the controller's stop; a failure says when."""
        for k in range(len(self.t) - 1):
            try:
                if not self._one_step(k):
                    return
            except Exception as err:
                self.steps = k
                state = self.state_at(k)
                raise SimulationError(
                    f"simulate_push failed at t = {float(self.t[k])!r} s (step {k} of "
                    f"{len(self.t) - 1}), in the state {_describe(state)}: "
                    f"{type(err).__name__}: {err}", self.trajectory(), state) from err

    def _see_contact(self, k: int) -> Contact:
        """The contact at state ``k``, recorded, and the events it makes."""
        con = contact_of(self.obj[:, k], self.plant.geometry)
        touching = con.n_points > 0
        self.contact[:, k] = con.n_points
        if self.touching is not None:
            self.lost |= self.touching & ~touching
            self.made |= ~self.touching & touching
        self.touching = touching
        return con

    def _one_step(self, k: int) -> bool:
        """Step ``k`` (calling the controller first at a control instant); False to stop."""
        con = self._see_contact(k)
        if self.calls is not None and self.calls[k] and not self._control(k):
            return False
        obj_R, rob_W = self.obj[:, k].copy(), self.rob[:, k].copy()
        h = float(self.t[k + 1] - self.t[k]) if k == len(self.t) - 2 else self.dt
        v, w = self.cmd[:, 0], self.cmd[:, 1]
        obj_R, rob_W, mode, viol = _step(self.plant, obj_R, rob_W, v, w, h, con)
        if self.body is not None:
            hit = overlaps(self.body, self.plant.box, obj_R)
            if hit.any():  # undo the step: the box may not enter the robot's body
                obj_R[hit], rob_W[hit] = self.obj[hit, k], self.rob[hit, k]
                mode[hit] = np.where(con.n_points[hit] > 0, STICK, SEPARATED)
                viol[hit] = 0.0
                self.blocked[:, k] = hit
                self.was_blocked |= hit
        self.obj[:, k + 1], self.rob[:, k + 1] = obj_R, rob_W
        self.mode[:, k], self.violation[:, k], self.command[:, k] = mode, viol, self.cmd
        self.steps = k + 1
        return True

    def _control(self, k: int) -> bool:
        """Call the controller at state ``k``; False when every configuration stops."""
        state = self.state_at(k)
        if self.legacy:
            legacy = cast(LegacyController, self.controller)
            out = legacy(float(self.t[k]), state.robot_W.reshape(-1, 3),
                         state.object_W.reshape(-1, 3))
            shape: tuple[int, ...] = (len(self.cmd),)
        else:
            out = cast(Controller, self.controller)(state)
            shape = self.plant.shape
        v, w, stop = parse_command(out, shape)
        if stop.all():
            self.stopped = True
            self.cmd = np.zeros_like(self.cmd)
            return False
        self.cmd = np.stack([np.where(stop, 0.0, v), np.where(stop, 0.0, w)], -1)
        self.lost[:], self.made[:], self.was_blocked[:] = False, False, False
        return True

    def state_at(self, k: int) -> SimState:
        """The state at the recorded time ``t[k]`` (the events since the last call)."""
        if self.contact[0, k] == UNKNOWN:
            self._see_contact(k)
        shape = self.plant.shape
        rob = self.rob[:, k]
        box = _box_W(rob, self.obj[:, k], self.face)
        mode = self.start_mode if k == 0 else self.mode[:, k - 1]

        def batch(a: np.ndarray, *tail: int) -> Any:
            return np.array(a).reshape((*shape, *tail))

        return SimState(float(self.t[k]), batch(rob, 3), batch(box, 3), batch(self.face),
                        batch(mode), batch(self.contact[:, k]), batch(self.cmd, 2),
                        batch(self.lost), batch(self.made), batch(self.was_blocked))

    def trajectory(self) -> PushTrajectory:
        """The record up to the last step taken."""
        n = self.steps
        final = self.state_at(n)
        shape = self.plant.shape
        rob, obj = self.rob[:, : n + 1], self.obj[:, : n + 1]
        obj_w = _box_W(rob, obj, self.face[:, None])

        def batch(a: np.ndarray, *tail: int) -> Any:
            return a.reshape((*shape, *a.shape[1:]))

        return PushTrajectory(
            t=self.t[: n + 1], object_R=batch(obj), robot_W=batch(rob), object_W=batch(obj_w),
            mode=batch(self.mode[:, :n]), violation=batch(self.violation[:, :n]),
            contact=batch(self.contact[:, : n + 1]), command=batch(self.command[:, :n]),
            blocked=batch(self.blocked[:, :n]), final_state=final, stopped=self.stopped)


def _describe(state: SimState) -> str:
    """The poses of a state's first configuration, for an error message."""
    def show(a: FloatArray) -> str:
        return np.array2string(np.asarray(a).reshape(-1, 3)[0], precision=4)

    more = f" (first of {int(np.prod(state.shape))})" if state.shape else ""
    return (f"robot_W {show(state.robot_W)}, object_W {show(state.object_W)}, object_R "
            f"{show(state.object_R)}{more}")


def _box_W(rob_W: FloatArray, obj_R: FloatArray, face: NDArray[np.intp]) -> FloatArray:
    """World pose of the box frame B from the robot's pose and O's pose in R."""
    ox, oy = rotate(rob_W[..., 2], obj_R[..., 0], obj_R[..., 1])
    yaw = rob_W[..., 2] + obj_R[..., 2] - face * QUARTER_TURN
    return np.stack([rob_W[..., 0] + ox, rob_W[..., 1] + oy, yaw], -1)


def _initial(plant: _Plant, start: SimState | None) -> tuple[
        FloatArray, FloatArray, NDArray[np.intp], FloatArray, NDArray[np.int8]]:
    """Relative pose, robot pose, face, held command and mode of the start, flat."""
    n = len(plant.mu)
    if start is None:
        return (plant.start_R.copy(), np.zeros((n, 3)), np.zeros(n, dtype=np.intp),
                np.full((n, 2), np.nan), np.full(n, UNKNOWN, dtype=np.int8))
    shape = plant.shape

    def flat(a: Any, *tail: int) -> Any:
        return np.broadcast_to(a, (*shape, *tail)).reshape(n, *tail).copy()

    rob, box = flat(start.robot_W, 3).astype(float), flat(start.object_W, 3).astype(float)
    face = flat(start.face).astype(np.intp)
    turn = np.zeros((n, 3))
    turn[:, 2] = face * QUARTER_TURN
    obj_R = relative_pose(rob, compose(box, turn))
    cmd = flat(np.asarray(start.command, dtype=float), 2)
    return obj_R, rob, face, cmd, flat(start.mode).astype(np.int8)


def slide_after_arc(
    mu: ArrayLike | PushConfiguration,
    d_ro: ArrayLike | None = None,
    *,
    k: ArrayLike,
    speed: float = 0.1,
    duration: float = 4.0,
    dt: float = 0.01,
    y_o: ArrayLike = 0.0,
    depth: ArrayLike | None = None,
    width: ArrayLike | None = None,
    contact: ArrayLike | None = None,
    limit_surface: LimitSurfaceLike = None,
    bumper: ArrayLike | None = None,
) -> FloatArray:
    """Slid distance of the object after pushing along an arc of curvature ``k``.

    The paper's sensitivity experiment (Sec. V-C): the robot drives at
    ``speed`` along an arc of curvature ``k`` for ``duration`` seconds; the
    result is the object's displacement in the robot frame at the end
    (:attr:`PushTrajectory.slid_distance`).

    Parameters
    ----------
    mu : PushConfiguration or array_like
        The push (then no geometry keywords), or the friction coefficient of the
        keyword form.
    d_ro, y_o, depth, width, contact, limit_surface, bumper
        As in :func:`simulate_push`.
    k : array_like
        Curvature(s), 1/m; the result broadcasts over it (and the push).
    speed : float, optional
        Forward speed, m/s (default 0.1).
    duration : float, optional
        Seconds (default 4).
    dt : float, optional
        Integration step, seconds (default 0.01).

    Returns
    -------
    numpy.ndarray
        Slid distance, metres.

    Examples
    --------
    >>> mu = np.tan(np.radians(12))
    >>> s = slide_after_arc(mu, 0.66, depth=0.32, width=0.48, k=[0.0, 0.3, 0.4])
    >>> (s < 1e-12).tolist()
    [True, True, False]
    """
    sp_ = as_float_array("speed", speed, lower=0.0, meaning="m/s")
    k_ = as_float_array("k", k, meaning="curvature, 1/m")
    tr = simulate_push(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=contact,
                       limit_surface=limit_surface, bumper=bumper, v=sp_, omega=k_ * sp_,
                       duration=duration, dt=dt)
    return tr.slid_distance


def pursuit_controller(
    goals: ArrayLike,
    *,
    d_ro: float,
    k_min: ArrayLike = -np.inf,
    k_max: ArrayLike = np.inf,
    speed: float = 0.1,
    tolerance: float = 0.05,
) -> LegacyController:
    """A pure-pursuit controller that carries the box to a goal, within curvature limits.

    At every step it takes the arc whose circle carries the box (a point ``d_ro`` ahead of
    the robot, rigidly attached while it sticks) through the goal -- centre ``(0, 1/k)``
    in R with ``|goal - c| = |box - c|``, i.e. ``k = 2 g_y / (g_x^2 + g_y^2 - d_ro^2)``
    for the goal ``g`` seen from the robot -- clipped to ``|k| <= 1 / d_ro`` (sharper,
    the circle degenerates: a goal ``d_ro`` from the robot asks for a spin in place of
    unbounded rate) and to ``[k_min, k_max]``, and stops when the box is within
    ``tolerance`` of the goal.

    Parameters
    ----------
    goals : array_like, shape (B, 2) or (2,)
        Goal of the box in the world frame, per configuration of the batch.
    d_ro : float
        Distance of the box centre ahead of the wheel axis, metres.
    k_min, k_max : array_like, optional
        Curvature limits, 1/m (default unlimited; infinite values allowed), e.g.
        from :func:`motioncone.compute_curvature_bounds`; ``k_min <= k_max``.
    speed : float, optional
        Forward speed, m/s (default 0.1).
    tolerance : float, optional
        Stopping distance of the box from its goal, metres (default 0.05).

    Returns
    -------
    callable
        ``controller(t, robot_W, object_W) -> (v, omega)`` for :func:`simulate_push`.

    Raises
    ------
    ValueError
        For goals of the wrong shape, a NaN bound (no stable curvature: the
        bounds are infeasible), ``k_min > k_max``, or an invalid number.

    Examples
    --------
    >>> ctrl = pursuit_controller([2.0, 1.0], d_ro=0.66, k_max=0.3)
    >>> v, w = ctrl(0.0, np.zeros((1, 3)), np.array([[0.66, 0.0, 0.0]]))
    >>> float(v[0]), float(w[0] / v[0])
    (0.1, 0.3)
    """
    g = as_float_array("goals", goals, meaning="box goals in the world, metres")
    if g.shape[-1:] != (2,):
        raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
    g = g.reshape(-1, 2)
    lo, hi = (_curvature_limit(name, value) for name, value in (("k_min", k_min),
                                                                ("k_max", k_max)))
    if np.any(lo > hi):
        raise ValueError(f"k_min must not exceed k_max, got k_min={k_min!r}, k_max={k_max!r}")
    sp_ = float(as_float_array("speed", speed, lower=0.0, meaning="m/s"))
    tol = float(as_float_array("tolerance", tolerance, lower=0.0, meaning="metres"))
    d = float(as_d_ro(d_ro))

    def controller(t: float, robot: FloatArray, obj: FloatArray) -> tuple[FloatArray, FloatArray]:
        dx, dy = g[:, 0] - robot[:, 0], g[:, 1] - robot[:, 1]
        c, s = np.cos(robot[:, 2]), np.sin(robot[:, 2])
        gx, gy = c * dx + s * dy, -s * dx + c * dy
        with np.errstate(divide="ignore", invalid="ignore"):
            k_circle = 2.0 * gy / (gx**2 + gy**2 - d**2)
        # beyond |k| = 1/d_ro the circle through box and goal degenerates (at g = d_ro it
        # is a spin in place of unbounded rate): turn no sharper than that
        k_circle = np.where(np.isnan(k_circle), 0.0, np.clip(k_circle, -1.0 / d, 1.0 / d))
        k = np.clip(k_circle, lo, hi)
        v = np.where(np.hypot(g[:, 0] - obj[:, 0], g[:, 1] - obj[:, 1]) < tol, 0.0, sp_)
        return v, k * v

    return controller


def _curvature_limit(name: str, value: ArrayLike) -> FloatArray:
    """A curvature bound, infinite allowed; a NaN means the bounds are infeasible."""
    raw = np.asarray(value)
    if raw.dtype.kind == "f" and np.isnan(raw).any():
        raise ValueError(
            f"{name} is NaN: no stable curvature, the bounds are infeasible (nothing to "
            f"clip to); got {name}={value!r}"
        )
    return as_float_array(name, value, finite=False, meaning="curvature limit, 1/m")
