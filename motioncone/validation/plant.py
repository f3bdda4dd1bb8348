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

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from motioncone._checks import FloatArray
from motioncone.poses import compose
from motioncone.push import PushConfiguration
from motioncone.sim import Controller, PushTrajectory
from motioncone.sim.controller import parse_command

from ._engine import load_mujoco
from .run import SETTLE_TIME, SupportFriction, engine_state, engine_trajectory
from .scene import EngineSettings, build_scene

__all__ = ["centripetal_acceleration", "engine_closed_loop"]


def _advance(pose: FloatArray, v: float, omega: float, h: float) -> FloatArray:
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
    r = np.asarray(robot, dtype=float)
    p = np.asarray(point, dtype=float)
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
        For a bad duration, period, start pose or push, or a non-finite command or
        one of the wrong shape.
    """
    settings = EngineSettings() if settings is None else settings
    dt = settings.timestep
    every, n_steps, s0 = _schedule(duration, control_period, dt, start_W)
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
        pose = _advance(pose, v, w, dt)
    return engine_trajectory(rec["t"], rec["rob"], rec["obj"], rec["touch"],
                             np.array(rec["cmd"][: len(rec["t"]) - 1]).reshape(-1, 2),
                             stopped=stopped)


def _schedule(duration: Any, control_period: Any, dt: float,
              start_W: ArrayLike) -> tuple[int, int, FloatArray]:
    """Engine steps per control period, engine steps in all, the start pose; checked."""
    every = int(round(control_period / dt))
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    if every < 1 or abs(every * dt - control_period) > 1e-9:
        raise ValueError(f"control_period must be a whole number of {dt} s steps, got "
                         f"{control_period!r}")
    s0 = np.asarray(start_W, dtype=float)
    if s0.shape != (3,) or not np.all(np.isfinite(s0)):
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
