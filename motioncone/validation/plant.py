"""MuJoCo as the plant of a closed loop: a controller drives the robot, the engine the box.

:func:`engine_closed_loop` takes the simulator-style controller
``controller(t, robot_W, object_W) -> (v, omega)`` (flat ``(1, 3)`` poses in, arrays of
shape ``(1,)`` out, as :class:`motioncone.planning.closed_loop.MPCController` answers)
and runs it at its control period on the engine scene of
:mod:`~motioncone.validation.scene`: the command is held (zero-order hold) and the
robot's joints follow its exact arc every engine step; the box is the engine's. The
result carries what the closed-loop metrics need: the poses in W, the slide of O on
the bumper, and whether the box touched the bumper.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from motioncone import steady_turn
from motioncone._checks import FloatArray
from motioncone.push import PushConfiguration

from ._engine import load_mujoco
from .run import SETTLE_TIME, SupportFriction, relative_pose
from .scene import EngineSettings, build_scene

__all__ = ["EngineTrajectory", "centripetal_acceleration", "engine_closed_loop",
           "steady_turn_bounds"]


@dataclass(frozen=True)
class EngineTrajectory:
    """A closed-loop push as the engine ran it (recorded at the control instants).

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Seconds from the start.
    robot_W, object_W : numpy.ndarray, shape (T, 3)
        Poses in W of the robot (R's origin) and of O (the centre of friction, the
        box's yaw).
    object_R : numpy.ndarray, shape (T, 3)
        O relative to the robot.
    touching : numpy.ndarray of bool, shape (T,)
        Whether the bumper touched the box.
    command : numpy.ndarray, shape (T - 1, 2)
        The ``(v, omega)`` held after each instant.
    """

    t: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    object_R: FloatArray
    touching: FloatArray
    command: FloatArray

    @property
    def max_slide(self) -> float:
        """Largest displacement of O in the robot frame from the start, metres.

        It includes the soft bumper contact's compression (x in R, a fraction of a
        millimetre); :attr:`max_slide_along` is the slide along the bumper alone.
        """
        d = self.object_R[:, :2] - self.object_R[0, :2]
        return float(np.hypot(d[:, 0], d[:, 1]).max())

    @property
    def max_slide_along(self) -> float:
        """Largest displacement of O along the bumper (y in R) from the start, metres."""
        return float(np.abs(self.object_R[:, 1] - self.object_R[0, 1]).max())


def _compose(a: FloatArray, b: FloatArray) -> FloatArray:
    c, s = np.cos(a[2]), np.sin(a[2])
    return np.array([a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2]])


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


def steady_turn_bounds(push: PushConfiguration, speed: float, *, mu_g: float,
                       g: float = 9.81, rel_tol: float = 1e-6) -> tuple[float, float]:
    """The curvature bounds of a steady turn at ``speed`` (the floor's friction ``mu_g``).

    :func:`motioncone.steady_turn.steady_turn_bounds` under the engine's name for the
    floor's friction: ``floor_friction=mu_g``; see there for the model.

    Parameters
    ----------
    push : PushConfiguration
        One push with its footprint.
    speed : float
        Forward speed, m/s, >= 0.
    mu_g : float
        The floor's friction coefficient, > 0.
    g : float, optional
        Gravity, m/s^2.
    rel_tol : float, optional
        Bisection tolerance, a fraction of the quasi-static bound.

    Returns
    -------
    k_min, k_max : float
        1/m.

    Raises
    ------
    ValueError
        For a batch, a push without footprint, or a bad ``speed``, ``mu_g`` or ``g``.

    Examples
    --------
    >>> import numpy as np
    >>> push = PushConfiguration(np.tan(np.radians(12)), 0.66, depth=0.32, width=0.48)
    >>> [round(k, 4) for k in steady_turn_bounds(push, 0.5, mu_g=0.5)]
    [-0.2976, 0.2976]
    """
    try:
        return steady_turn.steady_turn_bounds(push, speed, floor_friction=mu_g, g=g,
                                              rel_tol=rel_tol)
    except ValueError as err:
        if "floor_friction" in str(err):
            raise ValueError(str(err).replace("floor_friction", "mu_g", 1)) from None
        raise


def _command(out: Any) -> tuple[float, float]:
    v, w = out[0], out[1]
    v_, w_ = float(np.ravel(v)[0]), float(np.ravel(w)[0])
    if not (np.isfinite(v_) and np.isfinite(w_)):
        raise ValueError(f"the controller returned a non-finite command ({v_}, {w_})")
    return v_, w_


def engine_closed_loop(
    push: PushConfiguration, controller: Callable[..., Any], *, duration: float,
    start_W: ArrayLike = (0.0, 0.0, 0.0), control_period: float = 0.05,
    settings: EngineSettings | None = None, done: Callable[[], bool] | None = None,
    cancel_centripetal: bool = False,
) -> EngineTrajectory:
    """Run a closed-loop controller with MuJoCo as the plant.

    Parameters
    ----------
    push : PushConfiguration
        The push (one configuration); the box starts at rest, flush on the bumper.
    controller : callable
        ``controller(t, robot_W, object_W) -> (v, omega)`` with ``(1, 3)`` poses.
    duration : float
        Seconds at most.
    start_W : array_like, shape (3,), optional
        The robot's start pose in W.
    control_period : float, optional
        Seconds between controller calls, a whole number of engine steps (default
        0.05, the paper's 20 Hz).
    settings : EngineSettings, optional
        The scene's settings.
    done : callable, optional
        ``done() -> bool``, asked after every controller call: stop when True.
    cancel_centripetal : bool, optional
        A diagnostic (default False): apply to the box's centre of mass the external
        force ``m a_c`` that gives it the centripetal acceleration of the robot's held
        arc, ``a_c = -omega^2 (c - ICR)`` (:func:`centripetal_acceleration`), so that
        neither bumper nor floor has to. It removes the steady turn's inertia and keeps
        every other dynamic effect (the accelerations between commands, the contact's
        compliance): the engine's turn becomes quasi-static in that one respect.

    Returns
    -------
    EngineTrajectory
        Poses at the control instants.

    Raises
    ------
    ValueError
        For a bad duration, period, start pose or push, or a non-finite command.
    """
    settings = EngineSettings() if settings is None else settings
    dt = settings.timestep
    every = int(round(control_period / dt))
    if not (np.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    if every < 1 or abs(every * dt - control_period) > 1e-9:
        raise ValueError(f"control_period must be a whole number of {dt} s steps, got "
                         f"{control_period!r}")
    s0 = np.asarray(start_W, dtype=float)
    if s0.shape != (3,) or not np.all(np.isfinite(s0)):
        raise ValueError(f"start_W must be a finite (x, y, theta), got {start_W!r}")
    scene = build_scene(push, settings)
    mujoco = load_mujoco()
    data = mujoco.MjData(scene.model)
    box = SupportFriction(scene, mujoco)
    mass = float(scene.model.body_mass[box.body])
    for _ in range(int(round(SETTLE_TIME / dt))):
        data.qpos[:3] = 0.0
        data.qvel[:] = 0.0
        mujoco.mj_step(scene.model, data)
    pose = np.zeros(3)  # the robot in the scene's frame; W = start_W o scene
    rec: dict[str, list[Any]] = {k: [] for k in ("t", "rob", "obj", "rel", "touch", "cmd")}
    n_steps = int(round(duration / dt))
    v = w = 0.0
    for i in range(n_steps + 1):
        if i % every == 0:
            obj = np.array(box.pose_O_W(data, scene.centre))
            rob_W, obj_W = _compose(s0, pose), _compose(s0, obj)
            rec["t"].append(i * dt)
            rec["rob"].append(rob_W)
            rec["obj"].append(obj_W)
            rec["rel"].append(relative_pose(tuple(pose), tuple(obj)))
            rec["touch"].append(box.touches_bumper(data))
            if i == n_steps:
                break
            v, w = _command(controller(i * dt, rob_W[None, :], obj_W[None, :]))
            rec["cmd"].append((v, w))
            if done is not None and done():
                break
        data.qpos[:3] = pose
        data.qvel[:3] = (v * np.cos(pose[2]), v * np.sin(pose[2]), w)
        if box.explicit:
            box.apply_floor_friction(data)
        else:
            data.xfrc_applied[box.body] = 0.0
        if cancel_centripetal:
            a_c = centripetal_acceleration(pose, v, w, data.xipos[box.body][:2])
            data.xfrc_applied[box.body, :2] += mass * a_c
        mujoco.mj_step(scene.model, data)
        pose = _advance(pose, v, w, dt)
    return EngineTrajectory(np.array(rec["t"]), np.array(rec["rob"]), np.array(rec["obj"]),
                            np.array(rec["rel"]), np.array(rec["touch"], dtype=bool),
                            np.array(rec["cmd"]).reshape(-1, 2))
