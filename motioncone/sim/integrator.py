"""Time integration of a push: :func:`simulate_push`.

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

The model (the push's arrays) is built by :mod:`~motioncone.sim.model`, the record is a
:class:`~motioncone.sim.trajectory.PushTrajectory`, the controller's protocol and
schedule are :mod:`~motioncone.sim.controller`'s.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array
from ..motion_cone import robot_twist
from ..poses import QUARTER_TURN, compose, relative_pose
from ..push import PushConfiguration
from .body import RobotBody, overlaps
from .contact_geometry import (
    FLUSH_YAW,
    Contact,
    PushGeometry,
    contact_of,
    rotate,
    se2_displacement,
)
from .controller import Controller, control_instants, parse_command, steps_per_call
from .model import PushModel, model_from_push
from .modes import SEPARATED, STICK, select_mode
from .state import UNKNOWN, SimState, SimulationError, check_face
from .trajectory import PushTrajectory

__all__ = [
    "MAX_STEP_TRAVEL",
    "MAX_STEP_YAW",
    "MAX_SUBSTEPS",
    "STEP_ROUNDING",
    "simulate_push",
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
#: The most steps one simulation records, and the most configuration-steps (each about
#: 80 bytes of record): ``duration / dt`` or the batch beyond these is refused, not run.
MAX_STEPS = 2_000_000
MAX_RECORD = 50_000_000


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
    steps = np.ceil(dur / step - STEP_ROUNDING)
    if not steps <= MAX_STEPS:
        raise ValueError(f"dt = {step!r} s over duration = {dur!r} s makes {steps:.3g} steps, "
                         f"more than MAX_STEPS = {MAX_STEPS}: expected a larger dt or a "
                         "shorter duration")
    n_steps = max(1, int(steps))
    t = t0 + np.arange(n_steps + 1, dtype=np.float64) * step
    t[-1] = t0 + dur
    return t, step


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


def _step(model: PushModel, obj_R: FloatArray, rob_W: FloatArray, v: FloatArray,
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
    geo, mu, solver = model.geometry, model.mu, model.solver
    mode = np.zeros(n_cfg, dtype=np.int8)
    violation = np.zeros(n_cfg)
    first = True
    while rows.size:
        if not first:
            geo, mu, solver = model.take(rows)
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
    push: PushConfiguration,
    *,
    v: ArrayLike = 0.0,
    omega: ArrayLike = 0.0,
    duration: float,
    dt: float = 0.01,
    gap: ArrayLike = 0.0,
    controller: Controller | None = None,
    start: SimState | None = None,
    control_period: float | None = None,
    body: RobotBody | None = None,
) -> PushTrajectory:
    """Simulate a robot pushing a box with commands ``(v, omega)``.

    Parameters
    ----------
    push : PushConfiguration
        The push, with its footprint (``depth``, ``width``): the object centre
        (centre of friction) at ``(d_ro, y_o)`` in R, the contact segment (without
        a ``bumper`` the bumper is exactly this segment, except that a contact
        covering the whole face, the default, leaves the bumper unbounded), the
        bumper, and the limit surface: an ellipsoid (``surface.matrix`` given)
        solves each mode by a linear system, any other surface (``"exact"``, an
        :class:`~motioncone.ExactLimitSurface` of any load, its pushed face that of
        its footprint) by root finding (much slower: see ``docs/simulator.md``).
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
    controller : Controller, optional
        Closed-loop commands, ``controller(state) -> Command(v, omega, stop)`` (or
        a 2- or 3-tuple) with ``state`` a :class:`SimState` of the batch's shape,
        called at the control instants (:mod:`motioncone.sim.controller`).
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
        the box into it is undone and the state says ``blocked`` (the trajectory's
        ``blocked``; the step's mode is the contact's at rest, ``stick`` while
        touching, since nothing moved).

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
        ``start``, a ``push`` that is not a :class:`~motioncone.PushConfiguration`
        or has no footprint.
    SimulationError
        When the controller or a step fails: it says at which time, and holds
        the trajectory up to there and the state it failed in.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> from motioncone.cases import PAPER_MU
    >>> push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> tr = simulate_push(push, v=0.1, omega=0.1 * 0.3, duration=4.0)
    >>> bool(tr.slid_distance < 1e-12), str(tr.mode_names[0])
    (True, 'stick')

    Two pieces give the trajectory of one call:

    >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> one = simulate_push(push, v=0.1, omega=0.05, duration=2.0)
    >>> first = simulate_push(push, v=0.1, omega=0.05, duration=1.0)
    >>> second = simulate_push(push, v=0.1, omega=0.05, duration=1.0,
    ...                        start=first.final_state)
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
    model = model_from_push(push, gap_, commands, () if start is None else start.shape)
    if len(model.mu) * (len(t) - 1) > MAX_RECORD:
        raise ValueError(f"{len(model.mu)} configurations x {len(t) - 1} steps of dt = "
                         f"{step!r} s is more than MAX_RECORD = {MAX_RECORD} configuration-"
                         "steps to record: expected a larger dt, a shorter duration or a "
                         "smaller batch")
    run = _Run(model, t, step, start, controller, body, steps_per_call(control_period, step))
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

    def __init__(self, model: PushModel, t: FloatArray, dt: float, start: SimState | None,
                 controller: Controller | None, body: RobotBody | None, every: int) -> None:
        self.model, self.t, self.dt, self.body, self.controller = model, t, dt, body, controller
        n, n_steps = len(model.mu), len(t) - 1
        self.obj = np.zeros((n, n_steps + 1, 3))
        self.rob = np.zeros((n, n_steps + 1, 3))
        self.mode = np.zeros((n, n_steps), dtype=np.int8)
        self.violation = np.zeros((n, n_steps))
        self.contact = np.full((n, n_steps + 1), UNKNOWN, dtype=np.intp)
        self.command = np.zeros((n, n_steps, 2))
        self.blocked = np.zeros((n, n_steps), dtype=bool)
        self.obj[:, 0], self.rob[:, 0], self.face, cmd, self.start_mode = _initial(model, start)
        # B's heading goes on from the start's own (not a turn away from it): a whole number
        # of turns taken off where O's relative pose came back wrapped (a face's quarter turns)
        self.turns = np.zeros(n)
        if start is not None:
            given = np.broadcast_to(np.asarray(start.object_W, float)[..., 2],
                                    model.shape).reshape(n)
            made = _box_W(self.rob[:, 0], self.obj[:, 0], self.face)[:, 2]
            self.turns = 2 * np.pi * np.round((given - made) / (2 * np.pi))
        self.calls: np.ndarray | None = None
        if controller is None:
            cmd = np.stack([model.v, model.omega], -1)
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
        con = contact_of(self.obj[:, k], self.model.geometry)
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
        obj_R, rob_W, mode, viol = _step(self.model, obj_R, rob_W, v, w, h, con)
        if self.body is not None:
            hit = overlaps(self.body, self.model.box, obj_R)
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
        if self.controller is None:  # no control instants without a controller
            return True
        v, w, stop = parse_command(self.controller(state), self.model.shape)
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
        shape = self.model.shape
        rob = self.rob[:, k]
        box = _box_W(rob, self.obj[:, k], self.face, self.turns)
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
        shape = self.model.shape
        rob, obj = self.rob[:, : n + 1], self.obj[:, : n + 1]
        obj_w = _box_W(rob, obj, self.face[:, None], self.turns[:, None])

        def batch(a: np.ndarray, *tail: int) -> Any:
            return a.reshape((*shape, *a.shape[1:]))

        return PushTrajectory(
            t=self.t[: n + 1], object_R=batch(obj), robot_W=batch(rob), object_W=batch(obj_w),
            mode=batch(self.mode[:, :n]), violation=batch(self.violation[:, :n]),
            contact=batch(self.contact[:, : n + 1]), command=batch(self.command[:, :n]),
            blocked=batch(self.blocked[:, :n]), final_state=final, stopped=self.stopped,
            face=batch(np.repeat(self.face[:, None], n + 1, axis=1)))


def _describe(state: SimState) -> str:
    """The poses of a state's first configuration, for an error message."""
    def show(a: FloatArray) -> str:
        return np.array2string(np.asarray(a).reshape(-1, 3)[0], precision=4)

    more = f" (first of {int(np.prod(state.shape))})" if state.shape else ""
    return (f"robot_W {show(state.robot_W)}, object_W {show(state.object_W)}, object_R "
            f"{show(state.object_R)}{more}")


def _box_W(rob_W: FloatArray, obj_R: FloatArray, face: NDArray[np.intp],
           turns: FloatArray | float = 0.0) -> FloatArray:
    """World pose of the box frame B from the robot's pose and O's pose in R.

    ``turns``: whole turns (radians) added to B's heading, so that it goes on from the
    start's.
    """
    ox, oy = rotate(rob_W[..., 2], obj_R[..., 0], obj_R[..., 1])
    yaw = rob_W[..., 2] + obj_R[..., 2] - face * QUARTER_TURN + turns
    return np.stack([rob_W[..., 0] + ox, rob_W[..., 1] + oy, yaw], -1)


def _initial(model: PushModel, start: SimState | None) -> tuple[
        FloatArray, FloatArray, NDArray[np.intp], FloatArray, NDArray[np.int8]]:
    """Relative pose, robot pose, face, held command and mode of the start, flat."""
    n = len(model.mu)
    if start is None:
        return (model.start_R.copy(), np.zeros((n, 3)), np.zeros(n, dtype=np.intp),
                np.full((n, 2), np.nan), np.full(n, UNKNOWN, dtype=np.int8))
    shape = model.shape

    def flat(a: Any, *tail: int) -> Any:
        return np.broadcast_to(a, (*shape, *tail)).reshape(n, *tail).copy()

    rob, box = flat(start.robot_W, 3).astype(float), flat(start.object_W, 3).astype(float)
    face = flat(start.face).astype(np.intp)
    turn = np.zeros((n, 3))
    turn[:, 2] = face * QUARTER_TURN
    obj_R = relative_pose(rob, compose(box, turn))
    cmd = flat(np.asarray(start.command, dtype=float), 2)
    return obj_R, rob, face, cmd, flat(start.mode).astype(np.int8)


