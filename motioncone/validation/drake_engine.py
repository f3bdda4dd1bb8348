"""The same pushes in Drake: a second, independent physics engine (extra ``drake``).

A push described by a :class:`~motioncone.PushConfiguration` is built as a Drake
``MultibodyPlant`` (:func:`build_drake_scene`): a robot on a planar joint whose pose and
velocity are set to the arc's every step (kinematically driven, as in MuJoCo), a flat
bumper plate, and a free box resting on a grid of small support spheres on a half-space
floor. Unlike the MuJoCo scene, whose floor friction is an explicit Coulomb force per
support (:mod:`motioncone.validation.run`), every friction force here is the engine's
own: Drake's compliant point contact with its regularised Coulomb friction, solved by its
discrete contact solver. The settings that matter (measured on the paper's case):

* the discrete contact approximation ``"lagged"``: SAP and ``"similar"`` let a box that
  sticks creep along the bumper (a false slide well inside the bounds);
* a stiction tolerance of ``1e-5`` m/s or lower: Drake's default ``1e-4`` lets a stuck
  box creep about a millimetre in four seconds near the threshold;
* the bumper low on the box: pushing at height ``h`` moves the centre of friction by
  about ``mu_g h`` forwards, away from the robot (the box's pitch moment shifts its load);
* Drake's friction combination rule ``2 mu_1 mu_2 / (mu_1 + mu_2)``: the bumper and the
  box's side carry the same coefficient, so the pair gets the push's ``mu``;
* a heavy robot (``robot_mass``, default 1e6 kg): the robot's pose and velocity are set
  before every step, but within the step it is a body of the contact problem, and the
  bumper's load moves it. At 1e3 kg that recoil (about 5e-5 m/s per step under the push's
  50 N) is of the order of the box's slip near the threshold, and a box pushed at 1.1 k'
  slid 2.8 mm in 4 s instead of 4.9 mm, the number depending on the step and on the face
  spheres' spacing; from 1e5 kg on the slide changes by about 2 % (4.84 to 4.94 mm up to 1e7 kg).

:func:`run_arc_drake` drives one arc and measures the slide exactly as
:func:`~motioncone.validation.run_arc` does (the same
:class:`~motioncone.validation.ArcResult`, the same window from
:data:`~motioncone.validation.run.REFERENCE_TIME`), so
the sweep (:func:`~motioncone.validation.run_case` with ``engine="drake"``) and the report
are shared. ``import motioncone.validation`` works without Drake; building a scene raises
an :class:`ImportError` naming the extra (``pip install "motioncone[drake]"``; Drake has
wheels for Linux and macOS).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from motioncone._checks import FloatArray, as_float_array, as_scalar
from motioncone.push import PushConfiguration

from .plant import EngineWorld
from .run import SETTLE_TIME, ArcResult, arc_pose, check_record_every, check_run, drive_arc
from .scene import box_geometry, check_push

__all__ = ["BUMPER_HALF_THICKNESS", "DRAKE_SUPPORT_RADIUS", "FACE_SPHERE_RADIUS", "DrakeScene",
           "DrakeSettings", "DrakeWorld", "build_drake_scene", "face_contact", "load_drake",
           "run_arc_drake"]

#: Radius of a support sphere, metres.
DRAKE_SUPPORT_RADIUS = 0.004
#: Radius of the contact spheres on the box's pushed face, metres.
FACE_SPHERE_RADIUS = 0.002
#: Half thickness of the bumper plate, metres.
BUMPER_HALF_THICKNESS = 0.01


def _drake(module: str, *names: str) -> tuple[Any, ...]:
    """Names of ``pydrake.<module>``, untyped (its generated stubs reject correct calls)."""
    mod = importlib.import_module(f"pydrake.{module}")
    return tuple(getattr(mod, n) for n in names)


def load_drake() -> Any:
    """``pydrake``, or an :class:`ImportError` that names the extra to install."""
    try:
        return importlib.import_module("pydrake")
    except ImportError as err:  # pragma: no cover - depends on the environment
        raise ImportError('the Drake engine needs pydrake: pip install "motioncone[drake]" '
                          "(wheels for Linux and macOS)") from err


@dataclass(frozen=True)
class DrakeSettings:
    """Physical and numerical settings of the Drake scene (SI units).

    Parameters
    ----------
    timestep : float
        The discrete plant's step, seconds (default 1 ms).
    mu_g : float
        Box-floor Coulomb friction (default 0.5, as in the MuJoCo scene).
    mass, height : float
        The box's mass, kg (default 10), and height, metres (default 0.3).
    push_height : float
        Height of the bumper's middle above the floor, metres (default 0.02: low, so the
        box's pitch moment hardly moves its centre of friction).
    grid : float
        Support-grid spacing, metres (default 0.04).
    face_spacing : float
        Largest spacing of the contact spheres along the box's pushed face, metres
        (default 0.005): they span the contact (:func:`face_contact`), the first and the
        last at its ends.
    approximation : {"lagged", "sap", "similar", "tamsi"}
        Drake's discrete contact approximation (default ``"lagged"``).
    stiction_tolerance : float
        Drake's regularised friction: the slip speed below which friction is viscous,
        m/s (default 1e-5).
    penetration_allowance : float
        Passed to Drake's ``set_penetration_allowance``, metres (default 1e-4). With the
        ``"lagged"`` approximation it does not change the point contacts' stiffness
        (5e5 N/m per contact, measured at 1e-4 and 1e-5: 2 um under the box's weight on
        96 supports).
    robot_mass : float
        Mass of the kinematically driven robot, kg (default 1e6: heavy enough that the
        bumper's load does not move it within a step).
    """

    timestep: float = 1e-3
    mu_g: float = 0.5
    mass: float = 10.0
    height: float = 0.3
    push_height: float = 0.02
    grid: float = 0.04
    face_spacing: float = 0.005
    approximation: str = "lagged"
    stiction_tolerance: float = 1e-5
    penetration_allowance: float = 1e-4
    robot_mass: float = 1e6

    def __post_init__(self) -> None:
        for name in ("timestep", "mu_g", "mass", "height", "push_height", "grid",
                     "face_spacing", "stiction_tolerance", "penetration_allowance",
                     "robot_mass"):
            value = getattr(self, name)
            if isinstance(value, np.ndarray):
                raise ValueError(f"{name} must be one positive finite number, got {value!r}")
            object.__setattr__(self, name, as_scalar(name, value, lower=0.0, strict=True))
        if not isinstance(self.approximation, str) or self.approximation not in (
                "lagged", "sap", "similar", "tamsi"):
            raise ValueError(f"approximation must be 'lagged', 'sap', 'similar' or 'tamsi', "
                             f"got {self.approximation!r}")
        if self.push_height >= self.height:
            raise ValueError(f"push_height must be below the box's height {self.height!r}, "
                             f"got {self.push_height!r}")


@dataclass(frozen=True)
class DrakeScene:
    """A built Drake scene: the diagram and what the runner needs to drive and read it.

    Parameters
    ----------
    diagram, plant : Drake systems
        The diagram (plant and scene graph) and its ``MultibodyPlant``.
    robot, box : Drake indices
        The robot's model instance and the box's body.
    bumper : Drake geometry id
        The bumper plate.
    push : PushConfiguration
        The push it was built from.
    settings : DrakeSettings
        Its settings.
    points : numpy.ndarray, shape (n, 2)
        The support points in the footprint frame.
    centre : numpy.ndarray, shape (2,)
        O in the footprint frame (the load's centre of friction).
    box_R : numpy.ndarray, shape (2,)
        The footprint frame's origin in R at the start.
    """

    diagram: Any
    plant: Any
    robot: Any
    box: Any
    bumper: Any
    push: PushConfiguration
    settings: DrakeSettings
    points: FloatArray
    centre: FloatArray
    box_R: FloatArray


def build_drake_scene(push: PushConfiguration,
                      settings: DrakeSettings | None = None) -> DrakeScene:
    """The Drake scene of one push: robot at the origin facing +x, box flush on the bumper.

    Parameters
    ----------
    push : PushConfiguration
        One configuration with a footprint; a push made by
        :meth:`~motioncone.PushConfiguration.from_pressure` gets its load's footprint,
        its supports where the load is and its centre of mass at the load's centre.
    settings : DrakeSettings, optional
        Physical and numerical settings (default ``DrakeSettings()``).

    Returns
    -------
    DrakeScene

    Raises
    ------
    ValueError
        For a push that is not a :class:`~motioncone.PushConfiguration`, holds a batch
        or has no footprint; for settings that are not :class:`DrakeSettings`.
    ImportError
        Without Drake (``pip install "motioncone[drake]"``).
    """
    push = check_push(push)
    settings = DrakeSettings() if settings is None else settings
    if not isinstance(settings, DrakeSettings):
        raise ValueError(f"settings must be a DrakeSettings, got {type(settings).__name__}")
    load_drake()
    Box, HalfSpace, Sphere = _drake("geometry", "Box", "HalfSpace", "Sphere")
    (RigidTransform,) = _drake("math", "RigidTransform")
    AddMultibodyPlantSceneGraph, ContactModel, CoulombFriction, DiscreteContactApproximation = (
        _drake("multibody.plant", "AddMultibodyPlantSceneGraph", "ContactModel",
               "CoulombFriction", "DiscreteContactApproximation"))
    PlanarJoint, SpatialInertia, UnitInertia = _drake(
        "multibody.tree", "PlanarJoint", "SpatialInertia", "UnitInertia")
    (DiagramBuilder,) = _drake("systems.framework", "DiagramBuilder")

    depth, width, centre, points, _, box_R, bumper = box_geometry(push, settings.grid)

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, settings.timestep)
    plant.set_contact_model(ContactModel.kPoint)
    plant.set_discrete_contact_approximation(getattr(
        DiscreteContactApproximation, "k" + settings.approximation.capitalize()))
    plant.set_stiction_tolerance(settings.stiction_tolerance)
    plant.set_penetration_allowance(settings.penetration_allowance)
    mu, mu_g = float(push.mu), float(settings.mu_g)
    floor = CoulombFriction(mu_g, mu_g)
    plant.RegisterCollisionGeometry(plant.world_body(), HalfSpace.MakePose(
        np.array([0.0, 0.0, 1.0]), np.zeros(3)), HalfSpace(), "floor", floor)

    # the robot: a heavy body on a planar joint, its pose set every step
    robot = plant.AddModelInstance("robot")
    body = plant.AddRigidBody("robot", robot, SpatialInertia(
        settings.robot_mass, np.zeros(3), UnitInertia.SolidBox(1.0, 1.0, 0.2)))
    plant.AddJoint(PlanarJoint("robot_xy", plant.world_frame(), body.body_frame(),
                               np.zeros(3)))
    face_x = float(box_R[0]) - 0.5 * depth
    # the bumper: a flat plate; the box's face touches it through a row of small spheres
    # (box-box point contact in Drake is one point, a point contact: a line of points on
    # the face makes the line contact, and the flat plate gives each its normal)
    t = BUMPER_HALF_THICKNESS
    half_h = max(0.005, min(0.04, settings.push_height - 0.004))
    bumper_id = plant.RegisterCollisionGeometry(
        body, RigidTransform([face_x - t, 0.5 * (bumper[0] + bumper[1]),
                              settings.push_height]),
        Box(2 * t, bumper[1] - bumper[0], 2 * half_h), "bumper", CoulombFriction(mu, mu))

    # the box: a free body, its centre of mass over the load's centre
    box_instance = plant.AddModelInstance("box")
    r = DRAKE_SUPPORT_RADIUS
    h = settings.height
    com_B = np.array([centre[0], centre[1], 0.0])
    inertia = UnitInertia.SolidBox(depth, width, h).ShiftFromCenterOfMass(-com_B)
    box = plant.AddRigidBody("box", box_instance, SpatialInertia(
        settings.mass, com_B, inertia))
    # the spheres span the contact, the first and the last at its ends (where the face and
    # the plate overlap at the start): a contact-limited bound moves by about 5 % per
    # millimetre of its end
    lo, hi = face_contact(width, box_R, bumper)
    n_f = max(2, int(np.ceil((hi - lo) / settings.face_spacing)) + 1)
    rf = FACE_SPHERE_RADIUS
    z_push = settings.push_height - DRAKE_SUPPORT_RADIUS - 0.5 * h  # in the box's frame
    for j, y in enumerate(np.linspace(lo, hi, n_f)):
        plant.RegisterCollisionGeometry(
            box, RigidTransform([-0.5 * depth + rf, float(y), z_push]), Sphere(rf),
            f"face{j}", CoulombFriction(mu, mu))
    for i, p in enumerate(points):
        plant.RegisterCollisionGeometry(
            box, RigidTransform([p[0], p[1], -0.5 * h]), Sphere(r), f"s{i}", floor)
    plant.Finalize()
    diagram = builder.Build()
    return DrakeScene(diagram, plant, robot, box, bumper_id, push, settings, points, centre,
                      box_R)


def face_contact(width: float, box_R: FloatArray, bumper: tuple[float, float]
                 ) -> tuple[float, float]:
    """The contact segment on the box's face at the start, in the footprint frame.

    Parameters
    ----------
    width : float
        The face's width, metres (the footprint frame's y from ``-width / 2``).
    box_R : numpy.ndarray, shape (2,)
        The footprint frame's origin in R.
    bumper : (float, float)
        The bumper's ends in R.

    Returns
    -------
    (float, float)
        Where face and bumper overlap, ``lo < hi``.

    Raises
    ------
    ValueError
        For a width that is not a positive finite number, a bumper whose ends are not
        finite and increasing, or a bumper that does not overlap the face.

    Examples
    --------
    >>> face_contact(0.48, np.array([0.5, 0.0]), (0.04, 0.16))
    (0.04, 0.16)
    >>> face_contact(0.48, np.array([0.5, 0.1]), (-1.0, 1.0))
    (-0.24, 0.24)
    """
    width = as_scalar("width", width, lower=0.0, strict=True)
    ends = as_float_array("bumper", bumper, meaning="its ends in R, metres")
    if ends.shape != (2,) or not ends[0] < ends[1]:
        raise ValueError(f"bumper must be its two ends in R, lower first, got {bumper!r}")
    y0 = float(box_R[1])
    lo = max(-0.5 * width, float(bumper[0]) - y0)
    hi = min(0.5 * width, float(bumper[1]) - y0)
    if not hi > lo:
        raise ValueError(f"bumper must overlap the box's face: the bumper {bumper!r} in R, "
                         f"the face from {y0 - 0.5 * width!r} to {y0 + 0.5 * width!r}")
    return lo, hi


class _Run:
    """A simulator of a scene, the box settled flush on the bumper."""

    def __init__(self, scene: DrakeScene) -> None:
        (Simulator,) = _drake("systems.analysis", "Simulator")

        self.scene = scene
        self.sim = Simulator(scene.diagram)
        self.root = self.sim.get_mutable_context()
        self.ctx = scene.plant.GetMyMutableContextFromRoot(self.root)
        self.robot_body = scene.plant.GetBodyByName("robot").index()
        self.steps = 0  # the plant's discrete updates so far

    def place_box(self) -> None:
        (RigidTransform,) = _drake("math", "RigidTransform")

        s = self.scene
        z = DRAKE_SUPPORT_RADIUS + 0.5 * s.settings.height
        x, y = (float(c) for c in s.box_R)
        s.plant.SetFreeBodyPose(self.ctx, s.box, RigidTransform([x, y, z]))

    def set_robot(self, pose: Any, twist: Any) -> None:
        s = self.scene
        s.plant.SetPositions(self.ctx, s.robot, np.asarray(pose, dtype=float))
        s.plant.SetVelocities(self.ctx, s.robot, np.asarray(twist, dtype=float))

    def box_pose(self) -> tuple[float, float, float]:
        """O in W: the centre of friction on the floor, and the box's yaw."""
        s = self.scene
        X = s.plant.EvalBodyPoseInWorld(self.ctx, s.box)
        rot = X.rotation().matrix()
        o = X.translation() + rot @ np.array([s.centre[0], s.centre[1], 0.0])
        return float(o[0]), float(o[1]), float(np.arctan2(rot[1, 0], rot[0, 0]))

    def touches_bumper(self) -> bool:
        """Whether a bumper sphere pushes on the box (a contact with a force)."""
        s = self.scene
        results = s.plant.get_contact_results_output_port().Eval(self.ctx)
        robot = self.robot_body
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            if robot in (info.bodyA_index(), info.bodyB_index()) and np.linalg.norm(
                    info.contact_force()) > 0:
                return True
        return False

    def floor_contacts(self) -> int:
        s = self.scene
        results = s.plant.get_contact_results_output_port().Eval(self.ctx)
        world = s.plant.world_body().index()
        return sum(1 for i in range(results.num_point_pair_contacts())
                   if world in (results.point_pair_contact_info(i).bodyA_index(),
                                results.point_pair_contact_info(i).bodyB_index()))

    def step(self) -> None:
        """One discrete update of the plant: exactly one, whatever the clock's rounding.

        The plant updates at the multiples of its step; the simulator is advanced to the
        middle between two of them. Advancing to ``t0 + (i + 1) dt`` instead lands a
        rounding error before or after an update instant, and the simulator then does
        two updates in one call and none in another: in between, the state is a step
        ahead of the robot's pose set for it, the bumper 50 um behind the box at
        0.05 m/s, far more than the contact's compression, and the box coasts off it.
        """
        self.steps += 1
        self.sim.AdvanceTo((self.steps - 0.5) * self.scene.settings.timestep)
        done = self.sim.get_num_discrete_updates() + self.sim.get_num_unrestricted_updates()
        if done != self.steps:  # pragma: no cover - the clock above rules it out
            raise RuntimeError(f"the Drake plant made {done} discrete updates in "
                               f"{self.steps} steps")


def run_arc_drake(
    push: PushConfiguration | DrakeScene, k: float, *, speed: float = 0.05,
    duration: float = 4.0, stop_slide: float | None = None,
    settings: DrakeSettings | None = None, record_every: int = 10,
) -> ArcResult:
    """Push along an arc of curvature ``k`` in Drake and measure the box's slide.

    The same run as :func:`~motioncone.validation.run_arc` (the robot on the exact arc,
    the box settled flush on the bumper and then moving as if stuck, the slide measured
    from :data:`~motioncone.validation.run.REFERENCE_TIME`), in the other engine.

    Parameters
    ----------
    push : PushConfiguration or DrakeScene
        The push (one configuration), or a scene already built from one.
    k : float
        Curvature of the robot's arc, 1/m.
    speed : float, optional
        Forward speed, m/s (default 0.05).
    duration : float, optional
        Seconds of the push (default 4).
    stop_slide : float, optional
        Stop as soon as the slide passes this many metres.
    settings : DrakeSettings, optional
        Only with a push (a scene has its own).
    record_every : int, optional
        Record the pose every this many steps (default 10).

    Returns
    -------
    ArcResult

    Raises
    ------
    ValueError
        As :func:`~motioncone.validation.run_arc`.
    ImportError
        Without Drake.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> push = PushConfiguration(0.2, 0.66, depth=0.16, width=0.2)
    >>> r = run_arc_drake(push, 0.0, duration=0.5)  # doctest: +SKIP
    >>> r.slid_distance < 1e-4  # doctest: +SKIP
    True
    """
    k, speed, duration, stop_slide = check_run(k, speed, duration, stop_slide)
    check_record_every(record_every)
    if isinstance(push, DrakeScene):
        if settings is not None:
            raise ValueError("settings must be None with a DrakeScene (it has its own)")
        scene = push
    else:
        scene = build_drake_scene(push, settings)
    dt = scene.settings.timestep
    run = _Run(scene)
    run.place_box()
    # settle: robot and box at rest
    run.set_robot(np.zeros(3), np.zeros(3))
    n_settle = int(round(SETTLE_TIME / dt))
    for _ in range(n_settle):
        run.set_robot(np.zeros(3), np.zeros(3))
        run.step()
    # the box moving with the robot, as if stuck
    (SpatialVelocity,) = _drake("multibody.math", "SpatialVelocity")

    omega = k * speed
    X = scene.plant.EvalBodyPoseInWorld(run.ctx, scene.box)
    bx, by = (float(c) for c in X.translation()[:2])
    scene.plant.SetFreeBodySpatialVelocity(
        run.ctx, scene.box, SpatialVelocity(np.array([0.0, 0.0, omega]),
                                            np.array([speed - omega * by, omega * bx, 0.0])))

    def on_arc(t: float) -> tuple[float, float, float]:
        x, y, th, vx, vy = arc_pose(k, speed, t)
        run.set_robot((x, y, th), (float(vx), float(vy), omega))
        return float(x), float(y), float(th)

    return drive_arc(
        k, speed, duration, dt, on_arc,
        lambda: (run.box_pose(), run.touches_bumper(), run.floor_contacts()),
        lambda i: run.step(), supports=len(scene.points),
        stop_slide=stop_slide, record_every=record_every)


class DrakeWorld(EngineWorld):
    """One Drake scene kept for a whole delivery: runs a controller from any state.

    :class:`motioncone.validation.plant.EngineWorld` with Drake as the engine: the same
    :meth:`run` and contract (the scene is built from ``push`` turned to face 0, each run
    carries on from the engine's state unless ``start``'s poses differ from it by more
    than :data:`~motioncone.validation.plant.TELEPORT_TOL`, the first run settles the box
    at the start's poses), so a controller of the simulator runs on it unchanged.

    Parameters
    ----------
    push : PushConfiguration
        The (true) push of the first step.
    face : int
        The face ``push`` pushes (0 to 3).
    settings : DrakeSettings, optional
        The scene's settings.
    """

    def __init__(self, push: PushConfiguration, face: int = 0,
                 settings: DrakeSettings | None = None) -> None:
        push = self._face_zero(push, face)
        self.settings = DrakeSettings() if settings is None else settings
        self.drake_scene = build_drake_scene(push, self.settings)
        self.engine: _Run | None = None
        self.robot = np.zeros(3)
        self.held = np.zeros(2)

    def _started(self) -> bool:
        return self.engine is not None

    def _start(self) -> None:
        self.engine = _Run(self.drake_scene)

    def _step(self, v: float, w: float) -> None:
        assert self.engine is not None
        th = float(self.robot[2])
        self.engine.set_robot(self.robot, (v * np.cos(th), v * np.sin(th), w))
        self.engine.step()

    def _place(self, robot_W: FloatArray, object_W: FloatArray, settle: bool) -> None:
        RigidTransform, RotationMatrix = _drake("math", "RigidTransform", "RotationMatrix")
        (SpatialVelocity,) = _drake("multibody.math", "SpatialVelocity")

        run, sc = self.engine, self.drake_scene
        assert run is not None
        th = float(object_W[2])
        c, s = np.cos(th), np.sin(th)
        body = object_W[:2] - np.array([c * sc.centre[0] - s * sc.centre[1],
                                        s * sc.centre[0] + c * sc.centre[1]])
        z = DRAKE_SUPPORT_RADIUS + 0.5 * sc.settings.height

        def put() -> None:
            run.set_robot(robot_W, np.zeros(3))
            sc.plant.SetFreeBodyPose(run.ctx, sc.box, RigidTransform(
                RotationMatrix.MakeZRotation(th), [body[0], body[1], z]))
            sc.plant.SetFreeBodySpatialVelocity(run.ctx, sc.box,
                                                SpatialVelocity(np.zeros(3), np.zeros(3)))

        put()
        self.robot = np.array(robot_W, dtype=float)
        if settle:  # robot and box at rest
            for _ in range(int(round(SETTLE_TIME / self.settings.timestep))):
                self._step(0.0, 0.0)
        self.held = np.zeros(2)

    def _measure(self) -> tuple[FloatArray, FloatArray, bool]:
        assert self.engine is not None
        return (self.robot.copy(), np.array(self.engine.box_pose()),
                self.engine.touches_bumper())
