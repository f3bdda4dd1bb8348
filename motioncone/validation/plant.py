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

from motioncone._checks import FloatArray
from motioncone.push import PushConfiguration

from ._engine import load_mujoco
from .run import SETTLE_TIME, SupportFriction, relative_pose
from .scene import EngineSettings, build_scene

__all__ = ["EngineTrajectory", "engine_closed_loop"]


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
        mujoco.mj_step(scene.model, data)
        pose = _advance(pose, v, w, dt)
    return EngineTrajectory(np.array(rec["t"]), np.array(rec["rob"]), np.array(rec["obj"]),
                            np.array(rec["rel"]), np.array(rec["touch"], dtype=bool),
                            np.array(rec["cmd"]).reshape(-1, 2))
