"""MuJoCo as the plant of a closed loop: a controller drives the robot, the engine the box.

:func:`engine_closed_loop` takes a :class:`~motioncone.sim.Controller` -- the protocol
the simulator takes, ``controller(state) -> Command(v, omega, stop)`` -- and runs it at
its control period on the engine scene of :mod:`~motioncone.validation.scene`: at every
control instant it builds a :class:`~motioncone.sim.SimState` from the engine's measured
poses (:func:`~motioncone.validation.run.engine_state`: the robot, the box, whether the
bumper touches it; the mode unknown), calls the controller, and holds its command
(zero-order hold) while the robot's joints follow the command's exact arc every engine
step; the box is the engine's. The result is a :class:`~motioncone.sim.PushTrajectory`
recorded at the control instants.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from motioncone._checks import FloatArray, as_float_array, as_scalar
from motioncone.poses import QUARTER_TURN, compose, relative_pose, wrap_angle
from motioncone.push import PushConfiguration
from motioncone.sim import Controller, PushTrajectory, SimState
from motioncone.sim.controller import parse_command
from motioncone.sim.state import UNKNOWN

from ._engine import load_mujoco
from .run import (
    MAX_DURATION,
    SETTLE_TIME,
    SupportFriction,
    engine_contact,
    engine_state,
    engine_trajectory,
)
from .scene import EngineSettings, build_scene, check_push

__all__ = ["TELEPORT_TOL", "EngineWorld", "centripetal_acceleration", "engine_closed_loop"]


def advance_pose(pose: FloatArray, v: float, omega: float, h: float) -> FloatArray:
    """The exact arc of a constant ``(v, omega)`` over ``h`` seconds (turns in place too)."""
    dth = omega * h
    chord = v * h * np.sinc(dth / (2.0 * np.pi))
    mid = pose[2] + 0.5 * dth
    return np.array([pose[0] + chord * np.cos(mid), pose[1] + chord * np.sin(mid),
                     pose[2] + dth])


def centripetal_acceleration(robot: ArrayLike, v: float, omega: float,
                             point: ArrayLike) -> FloatArray:
    """Acceleration in W of a point carried rigidly by a robot on the arc ``(v, omega)``.

    ``-omega^2 (p - ICR)`` with the instantaneous centre ``ICR = r + (v / omega) n``
    (``n`` the robot's left normal), written as ``-omega^2 (p - r) + omega v n`` so that
    it holds for ``omega = 0`` (no acceleration) and for turns in place.

    Parameters
    ----------
    robot : array_like, shape (3,)
        The robot's pose ``(x, y, theta)`` in W.
    v, omega : float
        Its held forward speed (m/s) and yaw rate (rad/s).
    point : array_like, shape (2,)
        The point in W.

    Returns
    -------
    numpy.ndarray, shape (2,)
        m/s^2 in W.

    Examples
    --------
    A point 1 m ahead of a robot turning left at 1 m/s on a circle of 1 m:

    >>> centripetal_acceleration((0, 0, 0), 1.0, 1.0, (1.0, 0.0)).tolist()
    [-1.0, 1.0]
    """
    r = as_float_array("robot", robot, meaning="the robot's pose (x, y, theta) in W")
    p = as_float_array("point", point, meaning="a point (x, y) in W, metres")
    if r.shape != (3,) or p.shape != (2,):
        raise ValueError(f"robot must have shape (3,) and point shape (2,), got {r.shape} "
                         f"and {p.shape}")
    v = as_scalar("v", v, meaning="forward speed, m/s")
    omega = as_scalar("omega", omega, meaning="yaw rate, rad/s")
    normal = np.array([-np.sin(r[2]), np.cos(r[2])])
    return np.asarray(-omega**2 * (p - r[:2]) + omega * v * normal, dtype=float)


def _one_configuration(out: Any) -> Any:
    """A reply of one element per quantity (shape ``()`` or ``(1,)``) as scalars."""
    if isinstance(out, tuple):
        return tuple(np.asarray(x).reshape(()) if np.size(x) == 1 else x for x in out)
    return out


def engine_closed_loop(
    push: PushConfiguration, controller: Controller, *, duration: float,
    start_W: ArrayLike = (0.0, 0.0, 0.0), control_period: float = 0.05,
    settings: EngineSettings | None = None, cancel_centripetal: bool = False,
) -> PushTrajectory:
    """Run a closed-loop controller with MuJoCo as the plant.

    Parameters
    ----------
    push : PushConfiguration
        The push (one configuration); the box starts at rest, flush on the bumper.
    controller : Controller
        ``controller(state) -> Command(v, omega, stop)`` (or a 2- or 3-tuple), as
        :func:`~motioncone.sim.simulate_push` takes it: ``state`` is a
        :class:`~motioncone.sim.SimState` of one configuration (batch shape ``()``)
        built from the engine's measurements; it may answer one element per
        quantity in shape ``()`` or ``(1,)`` (a simulator controller of a batch of
        one runs unchanged); the run ends when it asks to stop.
    duration : float
        Seconds at most.
    start_W : array_like, shape (3,), optional
        The robot's start pose in W.
    control_period : float, optional
        Seconds between controller calls, a whole number of engine steps (default
        0.05, the paper's 20 Hz).
    settings : EngineSettings, optional
        The scene's settings.
    cancel_centripetal : bool, optional
        A diagnostic (default False): apply to the box's centre of mass the external
        force ``m a_c`` that gives it the centripetal acceleration of the robot's held
        arc, ``a_c = -omega^2 (c - ICR)`` (:func:`centripetal_acceleration`), so that
        neither bumper nor floor has to. It removes the steady turn's inertia and keeps
        every other dynamic effect (the accelerations between commands, the contact's
        compliance): the engine's turn becomes quasi-static in that one respect.

    Returns
    -------
    PushTrajectory
        One configuration, recorded at the control instants
        (:func:`~motioncone.validation.run.engine_trajectory`): up to ``duration``
        or the controller's stop (``stopped``).

    Raises
    ------
    ValueError
        For a bad duration (one number in ``(0, MAX_DURATION]``), period, start pose,
        push or controller (not callable), or a non-finite command or one of the wrong
        shape.
    """
    if not callable(controller):
        raise ValueError(f"controller must be callable, got {controller!r}")
    if settings is not None and not isinstance(settings, EngineSettings):
        raise ValueError(f"settings must be EngineSettings or None, got {settings!r}")
    settings = EngineSettings() if settings is None else settings
    dt = settings.timestep
    every, n_steps, s0 = control_schedule(duration, control_period, dt, start_W)
    scene = build_scene(push, settings)
    mujoco = load_mujoco()
    data = mujoco.MjData(scene.model)
    box = SupportFriction(scene, mujoco)
    mass = float(scene.model.body_mass[box.body]) if cancel_centripetal else 0.0
    for _ in range(int(round(SETTLE_TIME / dt))):
        data.qpos[:3] = 0.0
        data.qvel[:] = 0.0
        mujoco.mj_step(scene.model, data)
    pose = np.zeros(3)  # the robot in the scene's frame; W = start_W o scene
    rec: dict[str, list[Any]] = {k: [] for k in ("t", "rob", "obj", "touch", "cmd")}
    v = w = 0.0
    held, stopped = np.full(2, np.nan), False
    for i in range(n_steps + 1):
        if i % every == 0:
            obj = np.array(box.pose_O_W(data, scene.centre))
            rob_W, obj_W = compose(s0, pose), compose(s0, obj)
            touch = box.touches_bumper(data)
            before = rec["touch"][-1] if rec["touch"] else None
            for key, value in (("t", i * dt), ("rob", rob_W), ("obj", obj_W), ("touch", touch)):
                rec[key].append(value)
            if i == n_steps:
                break
            state = engine_state(i * dt, rob_W, obj_W, touch, held, before)
            v_, w_, stop = parse_command(_one_configuration(controller(state)), ())
            if stop.all():
                stopped = True
                break
            v, w = float(v_[0]), float(w_[0])
            held = np.array([v, w])
            rec["cmd"].append((v, w))
        _drive(data, box, pose, v, w, mass)
        mujoco.mj_step(scene.model, data)
        pose = advance_pose(pose, v, w, dt)
    return engine_trajectory(rec["t"], rec["rob"], rec["obj"], rec["touch"],
                             np.array(rec["cmd"][: len(rec["t"]) - 1]).reshape(-1, 2),
                             stopped=stopped)


def control_schedule(duration: Any, control_period: Any, dt: float,
              start_W: ArrayLike) -> tuple[int, int, FloatArray]:
    """Engine steps per control period, engine steps in all, the start pose; checked."""
    duration = as_scalar("duration", duration, lower=0.0, strict=True, upper=MAX_DURATION,
                         meaning="seconds")
    control_period = as_scalar("control_period", control_period, lower=0.0, strict=True,
                               upper=duration, meaning="seconds, at most the duration")
    every = int(round(control_period / dt))
    if every < 1 or abs(every * dt - control_period) > 1e-9:
        raise ValueError(f"control_period must be a whole number of {dt} s steps, got "
                         f"{control_period!r}")
    s0 = as_float_array("start_W", start_W, meaning="the robot's start (x, y, theta) in W")
    if s0.shape != (3,):
        raise ValueError(f"start_W must be a finite (x, y, theta), got {start_W!r}")
    return every, int(round(duration / dt)), s0


def _drive(data: Any, box: SupportFriction, pose: FloatArray, v: float, w: float,
           mass: float) -> None:
    """Set the robot's joints and the box's external forces for the next engine step.

    The joints follow the held command; the floor's friction and (with a mass) the
    cancelled centripetal force act on the box.
    """
    data.qpos[:3] = pose
    data.qvel[:3] = (v * np.cos(pose[2]), v * np.sin(pose[2]), w)
    if box.explicit:
        box.apply_floor_friction(data)
    else:
        data.xfrc_applied[box.body] = 0.0
    if mass:
        a_c = centripetal_acceleration(pose, v, w, data.xipos[box.body][:2])
        data.xfrc_applied[box.body, :2] += mass * a_c


class EngineWorld:
    """One MuJoCo scene kept for a whole delivery: runs a controller from any state.

    The scene is built from ``push`` turned to face 0 (``face`` is the face that
    ``push`` pushes: for faces 1 and 3 the footprint's depth and width swap; the bumper
    line and the bumper stay), so the box body's frame is the box frame B. Each
    :meth:`run` starts from the engine's state as the previous run left it, velocities
    included, unless ``start``'s poses differ from it (by more than
    :data:`TELEPORT_TOL`): then they are put into the engine, the box at rest. The
    first run settles the box on the floor at the start's poses for
    :data:`~motioncone.validation.run.SETTLE_TIME`.

    Parameters
    ----------
    push : PushConfiguration
        The (true) push of the first step.
    face : int
        The face ``push`` pushes (0 to 3).
    settings : EngineSettings, optional
        The scene's settings.
    """

    def __init__(self, push: PushConfiguration, face: int = 0,
                 settings: EngineSettings | None = None) -> None:
        push = self._face_zero(push, face)
        self.settings: Any = EngineSettings() if settings is None else settings
        self.scene = build_scene(push, self.settings)
        self.mujoco = load_mujoco()
        self.data: Any = None
        self.box = SupportFriction(self.scene, self.mujoco)
        self.robot = np.zeros(3)  # the robot's pose in W (the scene's frame is W)
        self.held = np.zeros(2)

    @staticmethod
    def _face_zero(push: PushConfiguration, face: Any) -> PushConfiguration:
        """``push`` (checked) turned to face 0: the scene's box frame is then B."""
        if isinstance(face, bool) or not isinstance(face, int | np.integer) or not 0 <= face <= 3:
            raise ValueError(f"face must be an integer 0 to 3, got {face!r}")
        push = check_push(push)
        if face % 2:
            line = float(push.d_ro) - 0.5 * float(push.depth)
            return replace(push, depth=push.width, width=push.depth,
                           d_ro=line + 0.5 * float(push.width), y_o=0.0, contact=None)
        return replace(push, y_o=0.0, contact=None)

    def _started(self) -> bool:
        """Whether the engine holds a state (a run was made)."""
        return self.data is not None

    def _start(self) -> None:
        """The engine's state, before the first run places robot and box."""
        self.data = self.mujoco.MjData(self.scene.model)

    def _step(self, v: float, w: float) -> None:
        """One engine step, the robot at :attr:`robot` holding the command ``(v, w)``."""
        _drive(self.data, self.box, self.robot, v, w, 0.0)
        self.mujoco.mj_step(self.scene.model, self.data)

    def _place(self, robot_W: FloatArray, object_W: FloatArray, settle: bool) -> None:
        """Put the robot and the box (B) at these poses, the box at rest."""
        m, d, sc = self.scene.model, self.data, self.scene
        th = float(object_W[2])
        c, s = np.cos(th), np.sin(th)
        body = object_W[:2] - np.array([c * sc.centre[0] - s * sc.centre[1],
                                        s * sc.centre[0] + c * sc.centre[1]])
        planar = self.settings.planar

        def put() -> None:
            d.qpos[:3] = robot_W
            d.qvel[:] = 0.0
            if planar:
                d.qpos[3] = body[0] - sc.box_start_R[0]
                d.qpos[4] = body[1] - sc.box_start_R[1]
                d.qpos[6] = th
            else:
                d.qpos[3:5] = body
                d.qpos[6:10] = (np.cos(th / 2), 0.0, 0.0, np.sin(th / 2))

        if settle:
            for _ in range(int(round(SETTLE_TIME / self.settings.timestep))):
                put()
                self.mujoco.mj_step(m, d)
        put()
        self.mujoco.mj_forward(m, d)
        self.robot = np.array(robot_W, dtype=float)
        self.held = np.zeros(2)

    def _measure(self) -> tuple[FloatArray, FloatArray, bool]:
        obj = np.array(self.box.pose_O_W(self.data, self.scene.centre))
        return self.robot.copy(), obj, self.box.touches_bumper(self.data)

    def run(self, start: SimState, controller: Controller, *, duration: float,
            control_period: float) -> PushTrajectory:
        """Drive ``controller`` from ``start`` (batch shape ``()`` or ``(1,)``).

        Returns
        -------
        PushTrajectory
            Batch shape ``(1,)``, recorded at the control instants from ``start.t``, the
            start's face throughout; ``mode`` unknown.
        """
        dt = self.settings.timestep
        rob0 = np.asarray(start.robot_W, float).reshape(3)
        obj0 = np.asarray(start.object_W, float).reshape(3)
        face = int(np.asarray(start.face).reshape(-1)[0])
        every, n_steps, _ = control_schedule(duration, control_period, dt, rob0)
        if not self._started():
            self._start()
            self._place(rob0, obj0, settle=True)
        else:
            rob, obj, _ = self._measure()
            moved = max(np.abs(rob - rob0).max(), np.abs(wrap_angle(rob[2] - rob0[2])),
                        np.abs(obj[:2] - obj0[:2]).max(), np.abs(wrap_angle(obj[2] - obj0[2])))
            if moved > TELEPORT_TOL:
                self._place(rob0, obj0, settle=False)
        t0 = float(start.t)
        rec: dict[str, list[Any]] = {k: [] for k in ("t", "rob", "obj", "touch", "cmd")}
        held = np.asarray(start.command, float).reshape(2).copy()
        v, w = (float(x) for x in self.held)
        stopped = False
        heading = float(obj0[2])  # the box's yaw goes on from the start's, as the sim's
        for i in range(n_steps + 1):
            if i % every == 0:
                rob, obj, touch = self._measure()
                obj[2] = heading = heading + float(wrap_angle(obj[2] - heading))
                before = rec["touch"][-1] if rec["touch"] else None
                for key, value in (("t", t0 + i * dt), ("rob", rob), ("obj", obj),
                                   ("touch", touch)):
                    rec[key].append(value)
                if i == n_steps:
                    break
                state = world_state(t0 + i * dt, rob, obj, face, touch, held, before)
                v_, w_, stop = parse_command(controller(state), (1,))
                if stop.all():
                    stopped = True
                    break
                v, w = float(v_[0]), float(w_[0])
                held = np.array([v, w])
                rec["cmd"].append((v, w))
            self._step(v, w)
            self.robot = advance_pose(self.robot, v, w, dt)
        self.held = np.array([v, w])
        return world_trajectory(rec, face, stopped)


#: A run's start whose poses differ from the engine's by more than this (metres or
#: radians) is put into the engine (:class:`EngineWorld`).
TELEPORT_TOL = 1e-9


def world_state(t: float, rob: FloatArray, obj: FloatArray, face: int, touch: bool,
                 held: FloatArray, before: bool | None) -> SimState:
    """The state of batch shape (1,) the controller sees (its face's contact)."""
    one = engine_state(t, rob, obj, touch, held, before)
    rel = relative_pose(rob, compose(obj, np.array([0.0, 0.0, face * QUARTER_TURN])))
    contact = engine_contact(touch, rel)
    return SimState(one.t, rob[None].copy(), obj[None].copy(), np.full(1, face, np.intp),
                    np.full(1, UNKNOWN, np.int8), np.asarray(contact).reshape(1),
                    np.asarray(held, float).reshape(1, 2).copy(),
                    np.asarray(one.contact_lost).reshape(1),
                    np.asarray(one.contact_made).reshape(1), np.zeros(1, bool))


def world_trajectory(rec: dict[str, list[Any]], face: int, stopped: bool) -> PushTrajectory:
    """An :class:`EngineWorld` run as a :class:`~motioncone.sim.PushTrajectory` (batch (1,))."""
    t = np.asarray(rec["t"], float)
    rob, obj = np.asarray(rec["rob"], float), np.asarray(rec["obj"], float)
    touch = np.asarray(rec["touch"], bool)
    n = len(t)
    cmd = np.asarray(rec["cmd"][: n - 1], float).reshape(-1, 2)
    turn = np.zeros((n, 3))
    turn[:, 2] = face * QUARTER_TURN
    rel = relative_pose(rob, compose(obj, turn))
    contact = engine_contact(touch, rel)
    final = world_state(float(t[-1]), rob[-1], obj[-1], face, bool(touch[-1]),
                         cmd[-1] if len(cmd) else np.full(2, np.nan),
                         bool(touch[-2]) if n > 1 else None)
    return PushTrajectory(
        t=t, object_R=rel[None], robot_W=rob[None], object_W=obj[None],
        mode=np.full((1, n - 1), UNKNOWN, np.int8), violation=np.full((1, n - 1), np.nan),
        contact=contact[None], command=cmd[None], blocked=np.zeros((1, n - 1), bool),
        final_state=final, stopped=stopped, face=np.full((1, n), face, np.intp))
