"""The reactive pushing baseline the paper compares against (Krivic and Piater, 2019).

Keep robot, object and goal in a line: while pushing, a PID on the angle between the
robot-to-object and the object-to-goal directions steers the robot at a constant speed;
when the contact is lost (the box's centre beyond the bumper's end, ahead of it by more
than a clearance, or the robot's body stopped by the box) or the angle grows beyond a
threshold, the robot repositions: it backs off, drives to a point behind the object on
the goal line, turns to face along it, and pushes again. It knows nothing of the
sticking constraint, so it slides the box.

With a robot body (``keep_out`` > 0, the radius of the disc about the box's centre that
the robot's centre must stay outside of for its body to clear the box: the robot's
enclosing disc plus the box's, :func:`keep_out_radius`), the drive to the approach point
goes *around* the box: while the straight line to it would bring the robot's centre
within ``keep_out`` of the box's, the robot follows the circle through the approach
point about the box's centre (a heading field, gain ``ORBIT_GAIN``).

:func:`reactive_push` runs it face by face: each push phase is a simulation
(:func:`~motioncone.sim.simulate_push`, which models one face of the box against the
bumper); the controller, called with a :class:`~motioncone.sim.SimState`, stops it when
it starts to reposition; the reposition is a free drive of the robot alone
(:class:`FreeDrive`: the box at rest, the body stopped by the box), and the next phase
starts from the same poses with the face the robot then meets (no teleport). The free
drive stands in for the simulator's separated mode: exact arcs of the robot alone.

Five hyper-parameters (the paper's count): ``speed``, ``kp``, ``ki``, ``kd`` and the
re-alignment threshold ``realign``; no decision variables (nothing is optimised). The
geometry (``d_ro``, ``bumper_half_width``, ``keep_out``) is the robot's, not tuned.
NumPy only (no CasADi).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_float_array, as_scalar
from ..poses import QUARTER_TURN, wrap_angle
from ..push import PushConfiguration
from ..sim import Command, PushTrajectory, RobotBody, SimState, simulate_push
from ..sim.body import BoxExtent, overlaps
from ..sim.contact_geometry import rotate, se2_displacement
from ..sim.modes import MODES
from .closed_loop import PlanRecord, batch_starts, driven_trajectory, to_task_frame

__all__ = ["FreeDrive", "ReactivePushController", "ReactiveRun", "face_push",
           "facing_face", "keep_out_radius", "reactive_push"]

#: Phases of the reactive controller.
PUSH, BACK, APPROACH, ALIGN = range(4)
#: Reversing time before a reposition, seconds; the approach point's clearance behind the
#: bumper's touching position, metres; heading tolerance of the approach and alignment,
#: radians; arrival tolerance, metres (fixed, not tuned: the paper counts five).
BACK_TIME, CLEARANCE, HEADING_TOL, ARRIVE_TOL = 1.5, 0.3, 0.05, 0.05
#: Gain, 1/m, of the heading field that holds the robot on the orbit about the box (its
#: heading turns by atan(gain x radial error) away from the tangent); margin, metres, of
#: the orbit's radius over ``keep_out`` (and of the retreat's hysteresis).
ORBIT_GAIN, ORBIT_MARGIN = 5.0, 0.05


def _segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> float:
    """Distance from point ``p`` to the segment ``a``-``b``."""
    ab = b - a
    s = float(np.clip(np.dot(p - a, ab) / max(float(np.dot(ab, ab)), 1e-300), 0.0, 1.0))
    return float(np.hypot(*(a + s * ab - p)))


def facing_face(robot_heading: float, box_yaw: float) -> int:
    """The face of the box (0 to 3, as ``SimState.face``) a robot heading this way meets.

    Face ``k``'s inward normal points along ``box_yaw + k pi / 2``; the robot meets the
    face whose inward normal is nearest its heading.

    Examples
    --------
    >>> facing_face(0.0, 0.0), facing_face(np.pi / 2, 0.0), facing_face(-0.2, np.pi)
    (0, 1, 2)
    """
    return int(np.round(wrap_angle(robot_heading - box_yaw) / QUARTER_TURN)) % 4


def face_push(push: PushConfiguration, face: int) -> PushConfiguration:
    """The push of face ``face`` of the box of ``push`` (its face 0), same bumper line.

    For a side face (1, 3) depth and width swap, and ``d_ro`` moves so that the bumper
    stays where it is on the robot (``d_ro - depth / 2`` unchanged). For a centred,
    uniform box only (``y_o = 0``, the default limit surface).

    Examples
    --------
    >>> p = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> q = face_push(p, 1)
    >>> float(q.d_ro), float(q.depth), float(q.width)
    (0.74, 0.48, 0.32)
    """
    if face not in (0, 1, 2, 3):
        raise ValueError(f"face must be 0, 1, 2 or 3, got {face!r}")
    if push.depth is None or push.width is None:
        raise ValueError("push must give depth and width (the box's footprint)")
    if face % 2 == 0:
        return push
    depth, width = float(push.width), float(push.depth)
    d_ro = float(push.d_ro) - 0.5 * float(push.depth) + 0.5 * depth
    return PushConfiguration(push.mu, round(d_ro, 12), y_o=push.y_o, depth=depth,
                             width=width, bumper=push.bumper)


@dataclass
class _State:
    phase: int = PUSH
    since: float = 0.0
    integral: float = 0.0
    last_error: float | None = None
    contacts_lost: int = 0
    bumps: int = 0
    retreat: bool = False  # backing away from a box too close to turn beside
    sense: float = 0.0  # the way round the box of the current approach (+1: anticlockwise)


class ReactivePushController:
    """The reactive pushing baseline as a controller for :func:`~motioncone.sim.simulate_push`.

    Called as ``controller(state)`` with a :class:`~motioncone.sim.SimState` (it sees
    the body's ``blocked`` events), it returns ``Command(v, omega, stop)`` and asks to
    stop a configuration that reached its goal or is repositioning
    (:func:`reactive_push` drives the repositioning and starts the next push phase).

    Parameters
    ----------
    goals : array_like, shape (B, 2) or (2,)
        The object's goals in the task frame.
    d_ro : float
        Where the object's centre sits ahead of the robot while it touches, metres.
    bumper_half_width : float
        Half the bumper's width, metres: the box is lost when its centre is beyond it.
    start : array_like, shape (B, 3) or (3,), optional
        The simulator's start in the task frame (default the origin).
    period : float, optional
        Control period, seconds (default 0.05).
    tolerance : float, optional
        Delivery distance, metres (default 0.1).
    speed : float, optional
        Pushing and repositioning speed, m/s (default 0.2).
    kp, ki, kd : float, optional
        PID gains on the alignment angle (defaults 1.0, 0.05, 0.1).
    realign : float, optional
        Alignment angle beyond which the robot repositions, radians (default 0.6).
    omega_max : float, optional
        Largest yaw rate, rad/s (default 1.0).
    keep_out : float, optional
        Radius about the box's centre that the robot's centre stays outside of while it
        repositions, metres (default 0: drive straight to the approach point, through
        the box if it is in the way). The approach circle's radius is the larger of
        ``d_ro + CLEARANCE`` and ``keep_out + ORBIT_MARGIN``.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> ctrl = ReactivePushController([2.0, 0.0], d_ro=0.66, bumper_half_width=0.335)
    >>> v, w, stop = ctrl(SimState.flush(PAPER_PUSH, robot_W=np.zeros((1, 3))))
    >>> float(v[0]), float(w[0]), bool(stop[0])
    (0.2, 0.0, False)
    """

    def __init__(self, goals: ArrayLike, *, d_ro: float, bumper_half_width: float,
                 start: ArrayLike = (0, 0, 0), period: float = 0.05, tolerance: float = 0.1,
                 speed: float = 0.2, kp: float = 1.0, ki: float = 0.05, kd: float = 0.1,
                 realign: float = 0.6, omega_max: float = 1.0, keep_out: float = 0.0) -> None:
        g = as_float_array("goals", goals, meaning="object goals, metres")
        if g.shape[-1:] != (2,):
            raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
        self.goals = g.reshape(-1, 2)
        if g.ndim > 2:
            raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
        self.start = batch_starts(start, len(self.goals))

        def number(name: str, value: float, strict: bool = True) -> float:
            return as_scalar(name, value, lower=0.0, strict=strict)

        self.d_ro, self.period = number("d_ro", d_ro), number("period", period)
        self.bumper_half_width = number("bumper_half_width", bumper_half_width)
        self.speed, self.realign = number("speed", speed), number("realign", realign)
        self.omega_max = number("omega_max", omega_max)
        self.tolerance = number("tolerance", tolerance, False)
        self.keep_out = number("keep_out", keep_out, False)
        self.kp, self.ki, self.kd = (number(n, x, False) for n, x in
                                     (("kp", kp), ("ki", ki), ("kd", kd)))
        self.orbit = max(self.d_ro + CLEARANCE, self.keep_out + ORBIT_MARGIN)
        self.records = [PlanRecord() for _ in self.goals]
        self._states = [_State() for _ in self.goals]

    def __call__(self, state: SimState) -> Command:
        """Commands ``(v, omega)`` and ``stop``, shape (B,), for the batch's current state."""
        t = float(state.t)
        rob_W = np.asarray(state.robot_W, dtype=float).reshape(-1, 3)
        obj_W = np.asarray(state.object_W, dtype=float).reshape(-1, 3)
        blocked = np.asarray(state.blocked).reshape(-1)
        robot, obj = to_task_frame(self.start, rob_W), to_task_frame(self.start, obj_W)
        out = np.zeros((len(self.goals), 2))
        stop = np.zeros(len(self.goals), dtype=bool)
        for i, goal in enumerate(self.goals):
            rec, st = self.records[i], self._states[i]
            if rec.reached is None and np.hypot(*(obj[i, :2] - goal)) < self.tolerance:
                rec.reached = rec.stopped = t
            if blocked[i] and st.phase in (PUSH, APPROACH):  # the body ran into the box
                st.phase, st.since = BACK, t
                st.bumps += 1
            if rec.reached is None:
                out[i] = self._command(t, st, robot[i], obj[i], goal)
            stop[i] = rec.reached is not None or st.phase != PUSH
            rec.commands.append((t, float(out[i, 0]), float(out[i, 1])))
        return Command(out[:, 0].copy(), out[:, 1].copy(), stop)

    @property
    def contacts_lost(self) -> list[int]:
        """How often each configuration lost the box (or re-aligned) and repositioned."""
        return [s.contacts_lost for s in self._states]

    @property
    def bumps(self) -> list[int]:
        """How often each configuration's body ran into the box (then it backed off)."""
        return [s.bumps for s in self._states]

    def _command(self, t: float, st: _State, robot: FloatArray, obj: FloatArray,
                 goal: FloatArray) -> tuple[float, float]:
        """One configuration's command, by phase."""
        to_goal = goal - obj[:2]
        line = float(np.arctan2(to_goal[1], to_goal[0]))
        if st.phase == PUSH:
            return self._push(t, st, robot, obj[:2], line)
        if st.phase == BACK:
            if t - st.since >= BACK_TIME:
                st.phase, st.since, st.sense = APPROACH, t, 0.0
            return -self.speed, 0.0
        if st.phase == APPROACH:
            return self._approach(t, st, robot, obj[:2], line)
        err = float(wrap_angle(line - robot[2]))  # ALIGN: turn in place along the goal line
        if abs(err) < HEADING_TOL:
            st.phase, st.since, st.integral, st.last_error = PUSH, t, 0.0, None
        return 0.0, float(np.clip(2.0 * err, -self.omega_max, self.omega_max))

    def _approach(self, t: float, st: _State, robot: FloatArray, obj: FloatArray,
                  line: float) -> tuple[float, float]:
        """To the point behind the box on the goal line; around the box with a keep-out."""
        target = obj - self.orbit * np.array([np.cos(line), np.sin(line)])
        if self.keep_out > 0.0:
            rel = robot[:2] - obj
            d = float(np.hypot(*rel))
            st.retreat = d < (self.keep_out + ORBIT_MARGIN if st.retreat else self.keep_out)
            if st.retreat:  # too close to turn: straight away from the box
                ahead = -(np.cos(robot[2]) * rel[0] + np.sin(robot[2]) * rel[1])
                return (-self.speed if ahead > 0 else self.speed), 0.0
            if _segment_distance(obj, robot[:2], target) < self.keep_out:
                bearing = float(np.arctan2(rel[1], rel[0]))
                if st.sense == 0.0:  # the shorter way round, kept for the whole approach
                    st.sense = 1.0 if wrap_angle(line + np.pi - bearing) > 0 else -1.0
                # along the circle, turned towards it when off it (a guiding field)
                tilt = float(np.arctan(ORBIT_GAIN * (self.orbit - d)))
                return self._drive_to(robot, bearing + st.sense * (0.5 * np.pi - tilt))
        gap = target - robot[:2]
        if np.hypot(*gap) < ARRIVE_TOL:
            st.phase, st.since = ALIGN, t
            return 0.0, 0.0
        return self._drive_to(robot, float(np.arctan2(gap[1], gap[0])))

    def _drive_to(self, robot: FloatArray, heading: float) -> tuple[float, float]:
        err = float(wrap_angle(heading - robot[2]))
        w = float(np.clip(2.0 * err, -self.omega_max, self.omega_max))
        return (self.speed if abs(err) < 0.3 else 0.0), w

    def _push(self, t: float, st: _State, robot: FloatArray, obj: FloatArray,
              line: float) -> tuple[float, float]:
        c, s = np.cos(robot[2]), np.sin(robot[2])
        rel = obj - robot[:2]
        x_r, y_r = c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]
        err = float(wrap_angle(line - np.arctan2(rel[1], rel[0])))
        lost = abs(y_r) > self.bumper_half_width or x_r > self.orbit + 2 * ARRIVE_TOL
        if lost or abs(err) > self.realign:
            st.phase, st.since = BACK, t
            st.contacts_lost += 1
            return 0.0, 0.0
        st.integral += err * self.period
        deriv = 0.0 if st.last_error is None else (err - st.last_error) / self.period
        st.last_error = err
        w = self.kp * err + self.ki * st.integral + self.kd * deriv
        return self.speed, float(np.clip(w, -self.omega_max, self.omega_max))


def keep_out_radius(push: PushConfiguration, body: RobotBody) -> float:
    """The robot's enclosing disc about its origin plus the box's, metres.

    With the robot's centre outside this distance of the box's centre, the body (behind
    the bumper line ``d_ro - depth / 2``) can turn on the spot without touching the box.

    Examples
    --------
    >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> round(keep_out_radius(push, RobotBody.rectangle(0.985, 0.67)), 4)
    0.8904
    """
    x_b = float(push.d_ro) - 0.5 * float(push.depth)
    if body.kind == "disc":
        r = 0.5 * body.length
        robot = float(np.hypot(x_b - r, body.offset)) + r
    else:
        ys = (body.offset - 0.5 * body.width, body.offset + 0.5 * body.width)
        robot = max(float(np.hypot(x, y)) for x in (x_b, x_b - body.length) for y in ys)
    return robot + 0.5 * float(np.hypot(push.depth, push.width))


@dataclass(frozen=True)
class FreeDrive:
    """The robot driving alone while it repositions (the box at rest, untouched).

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Times, seconds.
    robot_W : numpy.ndarray, shape (T, 3)
        The robot's poses in the simulator's world.
    object_W : numpy.ndarray, shape (3,)
        The box frame's pose (it does not move).
    blocked_steps : int
        Steps undone because the body would have entered the box.
    """

    t: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    blocked_steps: int


@dataclass(frozen=True)
class ReactiveRun:
    """One goal pushed by the reactive baseline: push phases and the drives between.

    Parameters
    ----------
    segments : list of PushTrajectory or FreeDrive
        In order: a push phase (batch shape (1,)), then for each reposition the free
        drive and the next push phase.
    faces : list of int
        The face each push phase pushed.
    controller : ReactivePushController
        The controller (its records, repositions, bumps).
    start : numpy.ndarray, shape (3,)
        The simulator's origin in the task frame.
    """

    segments: list[PushTrajectory | FreeDrive]
    faces: list[int]
    controller: ReactivePushController
    start: FloatArray

    @property
    def pushes(self) -> list[PushTrajectory]:
        """The push phases (simulations)."""
        return [s for s in self.segments if isinstance(s, PushTrajectory)]

    @property
    def trajectory(self) -> PushTrajectory:
        """The run as one trajectory in the simulator's world, batch shape ``(1,)``.

        The push phases and the free drives between them joined in time
        (:meth:`~motioncone.sim.PushTrajectory.concatenate`; ``phase`` numbers the
        segments); a drive's steps are separated, the box at rest.
        """
        pieces: list[PushTrajectory] = []
        for seg in self.segments:
            if isinstance(seg, PushTrajectory):
                pieces.append(seg)
                continue
            before = pieces[-1].final_state
            final = dataclasses.replace(before, t=float(seg.t[-1]),
                                        robot_W=seg.robot_W[-1:].copy(),
                                        contact=np.zeros(1, dtype=np.intp))
            pieces.append(driven_trajectory(seg.t, seg.robot_W, seg.object_W,
                                            int(before.face.reshape(-1)[0]), final))
        return PushTrajectory.concatenate(pieces)

    @property
    def t(self) -> FloatArray:
        """Times of every state, seconds."""
        return self.trajectory.t

    @property
    def robot(self) -> FloatArray:
        """The robot's poses in the task frame, (T, 3)."""
        return to_task_frame(self.start, self.trajectory.robot_W[0])

    @property
    def box(self) -> FloatArray:
        """The box frame's poses in the task frame, (T, 3)."""
        return to_task_frame(self.start, self.trajectory.object_W[0])

    def metrics(self) -> dict[str, Any]:
        """Success, final distance, time, distance, slid, repositions, bumps, phases.

        ``slid`` is how far the box's centre moved on the bumper while it touched
        (summed over the push phases: the relative travel of steps in contact), metres;
        ``blocked_steps`` the steps the body stopped; ``phases`` the push phases.
        """
        ctrl = self.controller
        goal = ctrl.goals[0]
        robot, box = self.robot, self.box
        dist = np.hypot(*(box[:, :2] - goal).T)
        hit = np.flatnonzero(dist < ctrl.tolerance)
        slid, blocked = 0.0, 0
        for seg in self.segments:
            if isinstance(seg, FreeDrive):
                blocked += seg.blocked_steps
                continue
            rel = seg.object_R[0, :, :2]
            touching = seg.mode[0] != MODES.index("separated")
            slid += float(np.hypot(*np.diff(rel, axis=0)[touching].T).sum())
            blocked += int(seg.blocked.sum())
        return dict(
            success=bool(hit.size), final_distance=float(dist[-1]),
            time=float(self.trajectory.t[hit[0]]) if hit.size else float("nan"),
            distance=float(np.hypot(*np.diff(robot[:, :2], axis=0).T).sum()),
            slid=slid, repositions=ctrl.contacts_lost[0], bumps=ctrl.bumps[0],
            phases=len(self.pushes), blocked_steps=blocked)


def _box_in_B(push: PushConfiguration) -> BoxExtent:
    """The box rectangle in its frame B (face 0's O) and the bumper line, for the body."""
    hd, hw = 0.5 * float(push.depth), 0.5 * float(push.width)
    return BoxExtent(*(np.array([a]) for a in (-hd, hd, -hw, hw,
                                               float(push.d_ro) - hd)))


def _free_drive(ctrl: ReactivePushController, state: SimState, box: BoxExtent,
                body: RobotBody | None, t_end: float) -> FreeDrive:
    """Drive the robot alone, period by period, until the controller pushes again.

    The simulator's separated mode without its contact test: exact arcs of the held
    command, the box at rest, a step that would carry the body into the box undone.
    """
    rob = state.robot_W.reshape(3).copy()
    box_W = state.object_W.reshape(3)
    t, h, hit = state.t, ctrl.period, False
    ts, poses, blocked = [t], [rob.copy()], 0
    while t < t_end - 0.5 * h:
        now = dataclasses.replace(state, t=t, robot_W=rob[None].copy(),
                                  contact=np.zeros(1, dtype=np.intp),
                                  blocked=np.array([hit]))
        v, w, stop = (np.asarray(a) for a in ctrl(now))
        if not stop[0] or ctrl.records[0].reached is not None:
            break
        dx, dy, dth = se2_displacement(v[:1], np.zeros(1), w[:1], h)
        c, s = np.cos(rob[2]), np.sin(rob[2])
        new = rob + np.concatenate([c * dx - s * dy, s * dx + c * dy, dth])
        rel = box_W[:2] - new[:2]
        ox, oy = rotate(-new[2], rel[0], rel[1])
        hit = body is not None and bool(
            overlaps(body, box, np.array([[ox, oy, box_W[2] - new[2]]]))[0])
        if hit:
            blocked += 1
        else:
            rob = new
        t += h
        ts.append(t)
        poses.append(rob.copy())
    return FreeDrive(np.array(ts), np.array(poses), box_W.copy(), blocked)


def reactive_push(push: PushConfiguration, goal: ArrayLike, *, duration: float,
                  start: ArrayLike = (0.0, 0.0, 0.0), body: RobotBody | None = None,
                  period: float = 0.05, **options: Any) -> ReactiveRun:
    """Push the box of ``push`` to ``goal`` with the reactive baseline, face by face.

    The first push phase starts flush on face 0 (the simulator's default start, placed
    at ``start`` in the task frame) and is simulated by
    :func:`~motioncone.sim.simulate_push` until the controller repositions. The
    reposition is a free drive (:class:`FreeDrive`: the box at rest, the robot on
    exact arcs, its body stopped by the box); then the next push phase starts from the
    same poses with the face the robot now faces (:func:`facing_face`,
    :func:`face_push`), until the goal is reached or ``duration`` is over.

    Parameters
    ----------
    push : PushConfiguration
        The push of face 0 (a centred, uniform box with a bumper).
    goal : array_like, shape (2,)
        The object's goal in the task frame.
    duration : float
        Seconds in all.
    start : array_like, shape (3,), optional
        The simulator's origin in the task frame (default the origin).
    body : RobotBody, optional
        The robot's body (default none). With one, the controller's ``keep_out``
        defaults to :func:`keep_out_radius`.
    period : float, optional
        Control period and simulation step, seconds (default 0.05).
    **options
        More :class:`ReactivePushController` keywords (gains, ``keep_out``, ...).

    Returns
    -------
    ReactiveRun

    Raises
    ------
    ValueError
        For a push without a bumper, a ``goal`` not of shape (2,), a ``duration`` that
        is not one finite number > 0, a ``body`` that is not a
        :class:`~motioncone.sim.RobotBody`, or a bad controller keyword (the message
        names it).

    Examples
    --------
    >>> push = PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48,
    ...                          bumper=(-0.335, 0.335))
    >>> run = reactive_push(push, (1.0, 0.0), duration=4.0,
    ...                     body=RobotBody.rectangle(0.985, 0.67))
    >>> m = run.metrics()
    >>> m["success"], m["phases"], round(m["time"], 2)
    (True, 1, 1.2)
    """
    if not isinstance(push, PushConfiguration) or push.bumper is None:
        raise ValueError("push must be a PushConfiguration with a bumper, got "
                         f"{push!r}")
    g = as_float_array("goal", goal, meaning="the object's goal (x, y) in the task frame")
    if g.shape != (2,):
        raise ValueError(f"goal must have shape (2,) holding (x, y), got shape {g.shape}")
    dur = as_float_array("duration", duration, lower=0.0, strict=True, meaning="seconds")
    if dur.ndim:
        raise ValueError(f"duration must be one number of seconds, got shape {dur.shape}")
    duration = float(dur)
    if body is not None and not isinstance(body, RobotBody):
        raise ValueError(f"body must be a RobotBody or None, got {body!r}")
    lo, hi = (float(b) for b in np.asarray(push.bumper, dtype=float))
    if body is not None:
        options.setdefault("keep_out", keep_out_radius(push, body))
    ctrl = ReactivePushController(g[None], d_ro=float(push.d_ro),
                                  bumper_half_width=0.5 * (hi - lo), start=start,
                                  period=period, **options)
    segments: list[PushTrajectory | FreeDrive] = []
    faces = [0]
    state: SimState | None = None
    box = _box_in_B(push)
    while (t0 := 0.0 if state is None else state.t) < duration - 0.5 * period:
        tr = simulate_push(face_push(push, faces[-1]), v=np.zeros(1), duration=duration - t0,
                           dt=period, controller=ctrl, start=state, body=body)
        segments.append(tr)
        if not tr.stopped or ctrl.records[0].reached is not None:
            break
        drive = _free_drive(ctrl, tr.final_state, box, body, duration)
        segments.append(drive)
        face = facing_face(float(drive.robot_W[-1, 2]), float(drive.object_W[2]))
        state = dataclasses.replace(tr.final_state, t=float(drive.t[-1]),
                                    robot_W=drive.robot_W[-1:].copy(),
                                    face=np.array([face]))
        faces.append(face)
    return ReactiveRun(segments, faces[:len([s for s in segments
                                               if isinstance(s, PushTrajectory)])],
                       ctrl, ctrl.start[0])
