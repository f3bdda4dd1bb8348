"""One push along an arc in MuJoCo: the box's slide along the bumper and its yaw.

:func:`run_arc` drives the robot of a :class:`~motioncone.validation.scene.Scene`
along the exact arc of curvature ``k`` at ``speed``: every step its joint positions
and velocities are overwritten with the arc's, the floor friction of every support
point is applied as an explicit kinetic Coulomb force ``-mu_g n w_i N_i v_i / |v_i|``
(``N_i`` the engine's normal force of that support from the previous step, ``w_i`` its
share of the load, ``n`` the number of supports: for a uniform load ``n w_i = 1``),
and the poses of the robot and the box are recorded as a
:class:`~motioncone.sim.PushTrajectory`. The box starts flush on the
bumper with the velocity it would have if stuck, after the box has settled on the
floor (:data:`SETTLE_TIME`, robot and box at rest).

The slide is measured from :data:`REFERENCE_TIME` after the start (the soft bumper
contact takes a few of its time constants to take the push's load: that compression is
no slide), in the robot frame, as :attr:`motioncone.sim.PushTrajectory.slid_distance`
measures it: :func:`sim_slide` applies the same window to :mod:`motioncone.sim`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from motioncone._checks import FloatArray, as_float_array, as_scalar
from motioncone.poses import relative_pose
from motioncone.push import PushConfiguration
from motioncone.sim import PushTrajectory, SimState, simulate_push
from motioncone.sim.state import UNKNOWN

from ._engine import load_mujoco
from .scene import SUPPORT_RADIUS, EngineSettings, Scene, build_scene

__all__ = ["ENGINE_FLUSH_YAW", "REFERENCE_TIME", "SETTLE_TIME", "ArcResult", "SupportFriction",
           "arc_pose", "continuous_heading", "engine_contact", "engine_state",
           "engine_trajectory", "run_arc", "sim_slide"]

#: Seconds the box settles on the floor (robot and box at rest) before the push.
SETTLE_TIME = 0.2
#: Seconds into the push from which the slide is measured (bumper compression first).
REFERENCE_TIME = 0.1
#: The longest run an engine or a simulator of this package is asked for, seconds (an
#: hour: the MuJoCo scene steps every millisecond).
MAX_DURATION = 3600.0
#: A touching box whose face is within this yaw of the bumper's (radians) is recorded as
#: a line contact (2 points), a more tilted one as a point contact (1): the engine's soft
#: contact tells touching, not the contact's shape.
ENGINE_FLUSH_YAW = 0.01


@dataclass(frozen=True)
class ArcResult:
    """What one engine run measured.

    Parameters
    ----------
    trajectory : PushTrajectory
        The recorded states (every ``record_every`` engine steps, and at
        :data:`REFERENCE_TIME`), one configuration: the robot on its arc, the box as the
        engine moved it, O relative to the robot, whether the bumper touched the box
        (:func:`engine_trajectory`); times from the start of the push.
    slid_distance : float
        ``|object_R[-1, :2] - object_R(REFERENCE_TIME)[:2]|``, metres.
    slide : float
        The part of it along the bumper (y in R, signed), metres.
    yaw : float
        Relative yaw at the end minus at the reference time, radians.
    stopped : bool
        Whether the run stopped early because the slide passed ``stop_slide``.
    floor_contacts : int
        The fewest support points touching the floor at a recorded step of the
        push (fewer than all: the box hopped or tipped).
    """

    trajectory: PushTrajectory
    slid_distance: float
    slide: float
    yaw: float
    stopped: bool
    floor_contacts: int = -1

    @property
    def t(self) -> FloatArray:
        """Recorded times, seconds from the start of the push (the trajectory's)."""
        return self.trajectory.t

    @property
    def object_R(self) -> FloatArray:
        """O relative to the robot at the recorded times (the trajectory's), shape (T, 3)."""
        return self.trajectory.object_R


def engine_contact(touching: Any, object_R: FloatArray) -> Any:
    """The contact the engine can tell: 0 apart, 2 touching flush, 1 touching tilted.

    Flush is within :data:`ENGINE_FLUSH_YAW` of the bumper's yaw.
    """
    tilted = np.abs(np.asarray(object_R)[..., 2]) > ENGINE_FLUSH_YAW
    return np.where(np.asarray(touching, dtype=bool), np.where(tilted, 1, 2), 0).astype(np.intp)


def engine_state(t: float, robot_W: FloatArray, object_W: FloatArray, touching: bool,
                 command: FloatArray, was_touching: bool | None = None) -> SimState:
    """A :class:`~motioncone.sim.SimState` from what the engine measured at one instant.

    Parameters
    ----------
    t : float
        Seconds.
    robot_W, object_W : numpy.ndarray, shape (3,)
        The robot's pose and the box frame's (its centre of friction, its yaw) in W.
    touching : bool
        Whether the bumper pushes on the box.
    command : numpy.ndarray, shape (2,)
        The command in force (NaN before any).
    was_touching : bool, optional
        Whether it touched at the previous instant (for the contact events; none
        without it).

    Returns
    -------
    SimState
        One configuration, face 0; the mode is :data:`~motioncone.sim.state.UNKNOWN`
        (the engine does not tell it), nothing is ``blocked`` (the engine's robot has
        no body model), and contact is lost or made where ``touching`` changed since
        ``was_touching``.
    """
    rob, box = np.asarray(robot_W, dtype=float), np.asarray(object_W, dtype=float)
    contact = engine_contact(touching, relative_pose(rob, box))
    before = touching if was_touching is None else was_touching
    return SimState(float(t), rob.copy(), box.copy(), np.zeros((), np.intp),
                    np.full((), UNKNOWN, np.int8), np.asarray(contact),
                    np.asarray(command, dtype=float).copy(), np.asarray(before and not touching),
                    np.asarray(touching and not before), np.asarray(False))


def engine_trajectory(t: Any, robot_W: Any, object_W: Any, touching: Any, command: Any, *,
                      stopped: bool = False) -> PushTrajectory:
    """The :class:`~motioncone.sim.PushTrajectory` of an engine run (one configuration).

    Parameters
    ----------
    t : array_like, shape (T,)
        Seconds.
    robot_W, object_W : array_like, shape (T, 3)
        The robot's pose and the box frame's in W.
    touching : array_like of bool, shape (T,)
        Whether the bumper touched the box.
    command : array_like, shape (T - 1, 2)
        The ``(v, omega)`` held over each recorded step.
    stopped : bool, optional
        Whether the run was stopped early.

    Returns
    -------
    PushTrajectory
        Face 0; ``mode`` :data:`~motioncone.sim.state.UNKNOWN` and ``violation`` NaN
        (the engine has no mode model); ``contact`` as :func:`engine_contact`;
        ``final_state`` the last instant's (:func:`engine_state`).
    """
    t_ = np.asarray(t, dtype=float)
    rob = np.asarray(robot_W, dtype=float)
    box = continuous_heading(np.asarray(object_W, dtype=float), float(rob[0, 2]))
    touch = np.asarray(touching, dtype=bool)
    cmd = np.asarray(command, dtype=float).reshape(-1, 2)
    rel = relative_pose(rob, box)
    n = len(t_)
    final = engine_state(float(t_[-1]), rob[-1], box[-1], bool(touch[-1]),
                         cmd[-1] if len(cmd) else np.full(2, np.nan),
                         bool(touch[-2]) if n > 1 else None)
    return PushTrajectory(
        t=t_, object_R=rel, robot_W=rob, object_W=box,
        mode=np.full(n - 1, UNKNOWN, np.int8), violation=np.full(n - 1, np.nan),
        contact=engine_contact(touch, rel), command=cmd, blocked=np.zeros(n - 1, bool),
        final_state=final, stopped=stopped, face=np.zeros(n, np.intp))


def continuous_heading(poses: FloatArray, reference: float) -> FloatArray:
    """``poses`` ``(T, 3)`` with the heading continuous, starting within pi of ``reference``.

    An engine reports the box's yaw wrapped to ``(-pi, pi]``: it would jump by a turn
    where the box crosses the seam, and start a turn away from a start state's heading
    that is not wrapped (the simulator's and the robot's are continuous).

    Examples
    --------
    >>> p = np.array([[0, 0, 3.1], [0, 0, -3.1], [0, 0, -3.0]])
    >>> continuous_heading(p, -3.2)[:, 2].round(4).tolist()
    [-3.1832, -3.1, -3.0]
    """
    out = np.array(poses, dtype=float)
    turned = np.unwrap(out[:, 2] - reference)
    out[:, 2] = reference + turned - 2 * np.pi * np.round(turned[0] / (2 * np.pi))
    return out


def arc_pose(k: float, speed: float, t: FloatArray | float) -> tuple[Any, Any, Any, Any, Any]:
    """Pose and velocity of the robot after ``t`` seconds on an arc from the origin.

    Parameters
    ----------
    k : float
        Curvature, 1/m.
    speed : float
        Forward speed, m/s.
    t : float or numpy.ndarray
        Time(s), seconds.

    Returns
    -------
    x, y, theta, vx, vy
        World pose and world velocity of R's origin (the yaw rate is ``k speed``).

    Examples
    --------
    >>> x, y, th, vx, vy = arc_pose(1.0, 1.0, np.pi / 2)
    >>> [round(float(a), 12) for a in (x, y, th, vx, vy)]
    [1.0, 1.0, 1.570796326795, 0.0, 1.0]
    """
    s = speed * np.asarray(t, dtype=float)
    th = k * s
    x = s * np.sinc(th / np.pi)
    y = s * 0.5 * th * np.sinc(th / (2.0 * np.pi)) ** 2
    return x, y, th, speed * np.cos(th), speed * np.sin(th)


class SupportFriction:
    """The box of a scene in the engine: its supports' floor friction, its pose, its contact.

    Parameters
    ----------
    scene : Scene
        The scene.
    mujoco : module
        ``mujoco``.
    """

    def __init__(self, scene: Scene, mujoco: Any) -> None:
        m = scene.model
        self.body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "box")
        self.bumper = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "bumper")
        self.first_sphere = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "s0")
        self.n = len(scene.weights)
        self.floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self.load = scene.settings.mu_g * self.n * scene.weights  # mu_g n w_i
        self.planar = scene.settings.planar
        self.q0, self.v0 = 3, 3  # the robot's three joints come first
        self.eps2 = scene.settings.regularisation ** 2
        self.explicit = scene.settings.floor == "explicit"

    def touches_bumper(self, data: Any) -> bool:
        """Whether the bumper pushes on the box (a contact with a normal force)."""
        con = data.contact
        for j in range(data.ncon):
            if self.bumper in con.geom[j] and data.efc_force[con.efc_address[j]] > 0:
                return True
        return False

    def floor_contacts(self, data: Any) -> int:
        """How many support spheres touch the floor (carry a normal force)."""
        return int(np.count_nonzero(self.normal_forces(data) > 0))

    def normal_forces(self, data: Any) -> FloatArray:
        """The engine's normal force on every support sphere (previous solve)."""
        out = np.zeros(self.n)
        ncon = data.ncon
        if ncon == 0:
            return out
        con = data.contact
        geom = con.geom[:ncon]
        mask = (geom[:, 0] == self.floor) | (geom[:, 1] == self.floor)
        sphere = np.where(geom[:, 0] == self.floor, geom[:, 1], geom[:, 0])[mask]
        addr = con.efc_address[:ncon][mask]
        np.add.at(out, sphere - self.first_sphere, data.efc_force[addr])  # normal rows first
        return out

    def apply_floor_friction(self, data: Any) -> None:
        """Set the explicit Coulomb force of the floor on the box (xfrc_applied)."""
        b = self.body
        pos = data.xpos[b]
        p = data.geom_xpos[self.first_sphere:self.first_sphere + self.n].copy()
        p[:, 2] -= SUPPORT_RADIUS  # where the sphere touches the floor
        qv = data.qvel
        if self.planar:
            lin = np.array([qv[self.v0], qv[self.v0 + 1], qv[self.v0 + 2]])
            ang = np.array([0.0, 0.0, qv[self.v0 + 3]])
        else:
            lin = qv[self.v0:self.v0 + 3].copy()
            ang = data.xmat[b].reshape(3, 3) @ qv[self.v0 + 3:self.v0 + 6]
        vel = lin + np.cross(ang, p - pos)
        vel[:, 2] = 0.0
        scale = self.load * self.normal_forces(data) / np.sqrt(
            np.einsum("ij,ij->i", vel, vel) + self.eps2)
        f = -scale[:, None] * vel
        com = data.xipos[b]
        data.xfrc_applied[b, :3] = f.sum(axis=0)
        data.xfrc_applied[b, 3:] = np.cross(p - com, f).sum(axis=0)

    def pose_O_W(self, data: Any, centre: FloatArray) -> tuple[float, float, float]:
        """World pose of O: the centre of friction on the floor, and the box's yaw."""
        rot = data.xmat[self.body].reshape(3, 3)
        o = data.xpos[self.body] + rot @ np.array([centre[0], centre[1], 0.0])
        return float(o[0]), float(o[1]), float(np.arctan2(rot[1, 0], rot[0, 0]))


def _set_robot(data: Any, k: float, speed: float, t: float) -> tuple[float, float, float]:
    x, y, th, vx, vy = arc_pose(k, speed, t)
    data.qpos[:3] = (x, y, th)
    data.qvel[:3] = (vx, vy, k * speed)
    return float(x), float(y), float(th)


def _start(scene: Scene, k: float, speed: float, mujoco: Any) -> tuple[Any, SupportFriction]:
    """A settled box on the floor, flush on the bumper, moving as if stuck."""
    data = mujoco.MjData(scene.model)
    box = SupportFriction(scene, mujoco)
    for _ in range(int(round(SETTLE_TIME / scene.settings.timestep))):
        data.qpos[:3] = 0.0
        data.qvel[:] = 0.0
        mujoco.mj_step(scene.model, data)
    # a rigid motion with the robot: (v - omega y, omega x) at the box body's origin
    omega = k * speed
    bx, by = (float(c) for c in data.xpos[box.body][:2])
    lin = (speed - omega * by, omega * bx)
    data.qvel[:] = 0.0
    if scene.settings.planar:
        data.qvel[3:5] = lin
        data.qvel[6] = omega
    else:
        data.qvel[3:5] = lin
        data.qvel[8] = omega  # the free joint's angular velocity is in the body frame
    _set_robot(data, k, speed, 0.0)
    mujoco.mj_forward(scene.model, data)
    return data, box


def check_run(k: Any, speed: Any, duration: Any, stop_slide: Any
               ) -> tuple[float, float, float, float | None]:
    """``k``, ``speed``, ``duration`` and ``stop_slide`` of an arc, checked, as floats."""
    k = as_scalar("k", k, meaning="curvature of the arc, 1/m")
    speed = as_scalar("speed", speed, lower=0.0, strict=True, meaning="m/s")
    duration = as_scalar("duration", duration, lower=REFERENCE_TIME, strict=True,
                         upper=MAX_DURATION, meaning="seconds, beyond REFERENCE_TIME")
    if stop_slide is not None:
        stop_slide = as_scalar("stop_slide", stop_slide, lower=0.0, strict=True,
                               meaning="metres")
    return k, speed, duration, stop_slide


def run_arc(
    push: PushConfiguration | Scene, k: float, *, speed: float = 0.05, duration: float = 4.0,
    stop_slide: float | None = None, settings: EngineSettings | None = None,
    record_every: int = 10,
) -> ArcResult:
    """Push along an arc of curvature ``k`` in MuJoCo and measure the box's slide.

    Parameters
    ----------
    push : PushConfiguration or Scene
        The push (one configuration), or a scene already built from one.
    k : float
        Curvature of the robot's arc, 1/m.
    speed : float, optional
        Forward speed, m/s (default 0.05: quasi-static; at 0.1 m/s the box's
        inertia shows in the slides).
    duration : float, optional
        Seconds of the push (default 4).
    stop_slide : float, optional
        Stop as soon as the slide passes this many metres (a threshold search only
        needs to know that it slid).
    settings : EngineSettings, optional
        Only with a push (a scene has its own).
    record_every : int, optional
        Record the pose every this many steps (default 10).

    Returns
    -------
    ArcResult
        The recorded trajectory and the slide.

    Raises
    ------
    ValueError
        For a non-finite ``k``, a non-positive ``speed`` or ``duration`` (or one
        shorter than :data:`REFERENCE_TIME` or longer than :data:`MAX_DURATION`), a
        bad ``stop_slide`` or ``record_every``, or a bad push.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> push = PushConfiguration(0.2, 0.66, depth=0.16, width=0.2)
    >>> r = run_arc(push, 0.0, duration=0.5)  # doctest: +SKIP
    >>> r.slid_distance < 1e-4  # doctest: +SKIP
    True
    """
    k, speed, duration, stop_slide = check_run(k, speed, duration, stop_slide)
    check_record_every(record_every)
    scene = push if isinstance(push, Scene) else build_scene(push, settings)
    mujoco = load_mujoco()
    data, box = _start(scene, float(k), float(speed), mujoco)

    def step(i: int) -> None:
        if box.explicit:
            box.apply_floor_friction(data)
        mujoco.mj_step(scene.model, data)

    return drive_arc(
        float(k), float(speed), duration, scene.settings.timestep,
        lambda t: _set_robot(data, float(k), float(speed), t),
        lambda: (box.pose_O_W(data, scene.centre), box.touches_bumper(data),
                 box.floor_contacts(data)),
        step, supports=box.n, stop_slide=stop_slide, record_every=record_every)


def check_record_every(record_every: Any) -> None:
    """A ValueError unless ``record_every`` is a whole number of engine steps >= 1."""
    if (isinstance(record_every, bool) or not isinstance(record_every, int | np.integer)
            or record_every < 1):
        raise ValueError(f"record_every must be an integer >= 1 (engine steps), got "
                         f"{record_every!r}")


def drive_arc(k: float, speed: float, duration: float, dt: float,
              set_robot: Any, measure: Any, step: Any, *, supports: int,
              stop_slide: float | None, record_every: int) -> ArcResult:
    """The arc run of an engine (MuJoCo's :func:`run_arc`, Drake's alike), from the push.

    Parameters
    ----------
    k, speed, duration : float
        The arc (1/m), its speed (m/s) and the push's length (s), checked.
    dt : float
        The engine's step, seconds.
    set_robot : callable
        ``set_robot(t) -> (x, y, theta)``: put the robot on the arc at ``t`` (its pose
        and velocity) and return its pose in W.
    measure : callable
        ``measure() -> (object_W, touching, floor_contacts)``: O's pose in W, whether the
        bumper pushes on the box, how many supports carry load.
    step : callable
        ``step(i)``: advance the engine from step ``i`` to ``i + 1``.
    supports : int
        The box's supports (the most that can touch the floor).
    stop_slide : float or None
        Stop once the slide passes this many metres.
    record_every : int
        Record every this many steps (and at :data:`REFERENCE_TIME` and the end).

    Returns
    -------
    ArcResult
    """
    n_steps = int(round(duration / dt))
    n_ref = int(round(REFERENCE_TIME / dt))
    rec: dict[str, list[Any]] = {name: [] for name in ("t", "rob", "obj", "touch")}
    poses, ref, stopped, touching = [], None, False, supports
    for i in range(n_steps + 1):
        robot = set_robot(i * dt)
        if i % record_every == 0 or i == n_ref or i == n_steps:
            obj_W, touch, floor = measure()
            rec["t"].append(i * dt)
            rec["rob"].append(robot)
            rec["obj"].append(obj_W)
            rec["touch"].append(touch)
            poses.append(relative_pose(np.array(robot), np.array(obj_W)))
            touching = min(touching, floor)
            if i == n_ref:
                ref = poses[-1]
            if stop_slide is not None and ref is not None and np.hypot(
                    *(poses[-1][:2] - ref[:2])) > stop_slide:
                stopped = True
                break
        if i == n_steps:
            break
        step(i)
    obj = np.array(poses)
    ref = obj[-1] if ref is None else ref
    d = obj[-1] - ref
    command = np.tile([float(speed), float(k) * float(speed)], (len(obj) - 1, 1))
    trajectory = engine_trajectory(rec["t"], rec["rob"], rec["obj"], rec["touch"], command,
                                   stopped=stopped)
    return ArcResult(trajectory, float(np.hypot(d[0], d[1])), float(d[1]), float(d[2]),
                     stopped, touching)


def sim_slide(push: PushConfiguration, k: Any, *, speed: float = 0.05,
              duration: float = 4.0, dt: float = 0.01) -> tuple[FloatArray, FloatArray]:
    """The slide :mod:`motioncone.sim` predicts, over the same window as :func:`run_arc`.

    Parameters
    ----------
    push : PushConfiguration
        The push (its limit surface is the simulator's).
    k : array_like
        Curvature(s), 1/m.
    speed, duration : float, optional
        As in :func:`run_arc`.
    dt : float, optional
        The simulator's step (default 0.01 s; :data:`REFERENCE_TIME` must be a
        multiple of it).

    Returns
    -------
    slid_distance, yaw : numpy.ndarray
        Broadcast over ``k``: the displacement of O in R from :data:`REFERENCE_TIME`
        to ``duration``, metres, and the relative yaw over the same window.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> from motioncone.cases import PAPER_MU
    >>> push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> s, yaw = sim_slide(push, [0.3, 0.4])
    >>> (s > 1e-3).tolist()
    [False, True]
    """
    k_ = as_float_array("k", k, meaning="curvatures, 1/m")
    speed = as_scalar("speed", speed, lower=0.0, strict=True, meaning="m/s")
    duration = as_scalar("duration", duration, lower=REFERENCE_TIME, strict=True,
                         upper=MAX_DURATION, meaning="seconds, beyond REFERENCE_TIME")
    dt = as_scalar("dt", dt, lower=0.0, strict=True, upper=REFERENCE_TIME, meaning="seconds")
    if abs(REFERENCE_TIME / dt - round(REFERENCE_TIME / dt)) > 1e-9:
        raise ValueError(f"dt must divide REFERENCE_TIME = {REFERENCE_TIME} s, got {dt!r}")
    tr = simulate_push(push, v=speed, omega=k_ * speed, duration=duration, dt=dt)
    i_ref = int(round(REFERENCE_TIME / dt))
    d = tr.object_R[..., -1, :] - tr.object_R[..., i_ref, :]
    return np.hypot(d[..., 0], d[..., 1]), d[..., 2]
