"""Where a plan runs: the plant interface, its plants, the real world's knobs.

The quasi-static simulator, MuJoCo and Drake as plants (NumPy only at import; an
engine is imported when its plant is made).

A **plant** is anything with a ``name`` and ``run(push, start, controller, *, duration,
control_period) -> PushTrajectory`` (:class:`Plant`): it drives the controller (the one
protocol of :mod:`motioncone.sim.controller`, ``controller(state) -> Command``) in
closed loop from ``start`` -- the robot and the box anywhere, any face, the box on the
bumper or not -- until the controller asks to stop or ``duration`` passes, and returns
what happened; the trajectory's ``final_state`` is the true world the next step starts
from. ``push`` is the planner's push of the step; a plant may simulate another one, the
**true push** (:class:`TruePush`: another friction, another limit surface).

* :class:`SimPlant`: :func:`motioncone.sim.simulate_push` with the robot's body.
* :class:`MujocoPlant`: the MuJoCo scene of :mod:`motioncone.validation` (extra
  ``mujoco``), one scene kept across calls, so a delivery of several pushes and
  repositionings is one continuous world (a state that differs from the engine's last
  one, e.g. a knock, is put into it).
* :class:`DrakePlant`: the same in Drake (extra ``drake``,
  :mod:`motioncone.validation.drake_engine`).

**The real world's knobs** (:class:`Noise`) act on the controller, not on the plant, so
they work on every plant: :class:`RealWorld` wraps any controller so that it sees the
poses with Gaussian measurement noise, its commands reach the robot a whole number of
control periods late (latency) and scaled by a random factor (actuation noise), all
from one seeded generator: the same seed gives the same run.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, replace
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .._checks import DEGREES_LIKELY, as_float_array, degrees_hint
from ..cases import HUSKY_BODY
from ..push import PushConfiguration
from ..sim import Command, Controller, PushTrajectory, RobotBody, SimState, simulate_push

__all__ = ["PLANTS", "DrakePlant", "MujocoPlant", "Noise", "Plant", "RealWorld", "SimPlant",
           "TruePush", "make_plant"]

#: The plants :func:`make_plant` (and ``run_push(plant=...)``) knows by name.
PLANTS = ("sim", "mujoco", "drake")


@runtime_checkable
class Plant(Protocol):
    """What runs a step of a plan: the simulator, the engine, or a user's robot."""

    name: str

    def run(self, push: PushConfiguration, start: SimState, controller: Controller, *,
            duration: float, control_period: float) -> PushTrajectory:
        """Drive ``controller`` from ``start`` until it stops or ``duration`` passes."""
        ...


@dataclass(frozen=True)
class TruePush:
    """How the true push differs from the planner's.

    Parameters
    ----------
    friction_angle : float, optional
        The true bumper-box friction angle, radians, in (0, pi / 2) (default: the
        planner's friction).
    box_offset : float, optional
        The true box's offset along the bumper at the start, metres (default 0): the
        box sits ``box_offset`` to the left of where the planner puts it (``y`` in the
        robot frame). :func:`~motioncone.planning.run.run_push` starts the world with it;
        the plants take the world as given.
    limit_surface : optional
        The true limit surface (anything :class:`~motioncone.PushConfiguration` takes:
        ``"exact"``, a :class:`~motioncone.limit_surface.LimitSurface`; default the
        planner's), the same for every face.

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> true = TruePush(friction_angle=np.radians(9.6)).apply(PAPER_PUSH)
    >>> round(float(true.mu), 4), float(true.d_ro)
    (0.1691, 0.66)
    """

    friction_angle: float | None = None
    box_offset: float = 0.0
    limit_surface: Any = None

    def __post_init__(self) -> None:
        if self.friction_angle is not None:
            a = float(as_float_array("friction_angle", self.friction_angle, meaning="radians"))
            if not 0.0 < a < np.pi / 2:
                raise ValueError(f"friction_angle must be in (0, pi / 2) radians, got "
                                 f"{self.friction_angle!r}{degrees_hint(a)}")
            object.__setattr__(self, "friction_angle", a)
        object.__setattr__(self, "box_offset", float(as_float_array(
            "box_offset", self.box_offset, meaning="metres along the bumper")))

    def apply(self, push: PushConfiguration) -> PushConfiguration:
        """The true push of the planner's ``push`` (its friction and limit surface)."""
        changes: dict[str, Any] = {}
        if self.friction_angle is not None:
            changes["mu"] = float(np.tan(self.friction_angle))
        if self.limit_surface is not None:
            changes["limit_surface"] = self.limit_surface
        return replace(push, **changes) if changes else push


class SimPlant:
    """The quasi-static simulator as a plant: each ``run`` is one :func:`simulate_push`.

    Parameters
    ----------
    body : RobotBody or None, optional
        The robot's body behind the bumper (default :data:`motioncone.cases.HUSKY_BODY`).
    dt : float, optional
        The simulator's step, seconds (default 0.01).
    true_push : TruePush, optional
        The true push (default the planner's).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> from motioncone.sim import Command
    >>> plant = SimPlant()
    >>> tr = plant.run(PAPER_PUSH, SimState.flush(PAPER_PUSH, robot_W=[[0, 0, 0]]),
    ...                lambda s: Command(0.2, 0.0), duration=1.0, control_period=0.05)
    >>> tr.object_W[0, -1].round(3).tolist()
    [0.86, 0.0, 0.0]
    """

    name = "sim"

    def __init__(self, body: RobotBody | None = HUSKY_BODY, dt: float = 0.01,
                 true_push: TruePush | None = None) -> None:
        if body is not None and not isinstance(body, RobotBody):
            raise ValueError(f"body must be a RobotBody or None, got {body!r}")
        if true_push is not None and not isinstance(true_push, TruePush):
            raise ValueError(f"true_push must be a TruePush, got {true_push!r}")
        self.body, self.dt, self.true_push = body, dt, true_push

    def run(self, push: PushConfiguration, start: SimState, controller: Controller, *,
            duration: float, control_period: float) -> PushTrajectory:
        """Drive ``controller`` from ``start`` for ``duration`` s at most (module docs)."""
        true = push if self.true_push is None else self.true_push.apply(push)
        return simulate_push(true, v=np.zeros(start.shape), duration=duration, dt=self.dt,
                             controller=controller, start=start,
                             control_period=control_period, body=self.body)


class MujocoPlant:
    """MuJoCo as a plant: one engine scene for a whole delivery (extra ``mujoco``).

    The scene (:func:`motioncone.validation.build_scene`: a kinematically driven robot
    with the push's bumper, the box on its support grid with explicit Coulomb floor
    friction) is built at the first ``run`` from that step's push (turned to face 0: a
    uniform box of its footprint) and kept: every later ``run`` carries on from the
    engine's state, velocities included, unless ``start`` says otherwise (the box or
    the robot moved between runs by more than 1e-9, e.g. a knock), in which case the
    poses of ``start`` are put into the engine. The robot has no body here (only the
    bumper touches the box). See
    :class:`motioncone.validation.plant.EngineWorld`.

    Parameters
    ----------
    settings : motioncone.validation.EngineSettings, optional
        The scene's settings (its ``mu_g`` is the floor's friction).
    true_push : TruePush, optional
        The true push (its friction is the bumper's in the scene; its limit surface's
        load, if any, the box's support weights).

    Raises
    ------
    ImportError
        When MuJoCo is not installed (the message names the extra).
    """

    name = "mujoco"

    def __init__(self, settings: Any = None, true_push: TruePush | None = None) -> None:
        if true_push is not None and not isinstance(true_push, TruePush):
            raise ValueError(f"true_push must be a TruePush, got {true_push!r}")
        self._load_engine()  # a missing extra is said now, before anything is planned
        self.settings, self.true_push = settings, true_push
        self.world: Any = None

    @staticmethod
    def _load_engine() -> None:
        """Import the engine: an ImportError naming the extra when it is not installed."""
        from motioncone.validation._engine import load_mujoco

        load_mujoco()

    def run(self, push: PushConfiguration, start: SimState, controller: Controller, *,
            duration: float, control_period: float) -> PushTrajectory:
        """Drive ``controller`` from ``start`` for ``duration`` s at most (class docs)."""
        true = push if self.true_push is None else self.true_push.apply(push)
        if self.world is None:
            self.world = self._new_world(true, int(np.asarray(start.face).reshape(-1)[0]))
        return self.world.run(start, controller, duration=duration,
                              control_period=control_period)

    def _new_world(self, push: PushConfiguration, face: int) -> Any:
        """The engine's world of the first step's (true) push on ``face``."""
        from motioncone.validation.plant import EngineWorld

        return EngineWorld(push, face, self.settings)


class DrakePlant(MujocoPlant):
    """Drake as a plant: one engine scene for a whole delivery (extra ``drake``).

    The same contract as :class:`MujocoPlant` in the other engine
    (:class:`motioncone.validation.drake_engine.DrakeWorld`: Drake's own point contact
    and Coulomb friction everywhere, the bumper a row of contact points).

    Parameters
    ----------
    settings : motioncone.validation.DrakeSettings, optional
        The scene's settings (its ``mu_g`` is the floor's friction).
    true_push : TruePush, optional
        The true push.

    Raises
    ------
    ImportError
        When Drake is not installed (the message names the extra).
    """

    name = "drake"

    @staticmethod
    def _load_engine() -> None:
        """Import Drake: an ImportError naming the extra when it is not installed."""
        from motioncone.validation.drake_engine import load_drake

        load_drake()

    def _new_world(self, push: PushConfiguration, face: int) -> Any:
        """Drake's world of the first step's (true) push on ``face``."""
        from motioncone.validation.drake_engine import DrakeWorld

        return DrakeWorld(push, face, self.settings)


def make_plant(plant: Any, *, body: RobotBody | None = HUSKY_BODY,
               true_push: TruePush | None = None, floor_friction: float | None = None) -> Any:
    """A plant by name (``"sim"``, ``"mujoco"``, ``"drake"``) or an object with ``run``.

    Raises
    ------
    ValueError
        For an unknown name or an object without ``run``.
    ImportError
        For ``"mujoco"`` or ``"drake"`` when that engine is not installed (the message
        names the extra), at once rather than at the first run.
    """
    if isinstance(plant, str):
        if plant == "sim":
            return SimPlant(body=body, true_push=true_push)
        if plant == "mujoco":
            settings = None
            if floor_friction is not None:
                from motioncone.validation.scene import EngineSettings
                settings = EngineSettings(mu_g=float(floor_friction))
            return MujocoPlant(settings=settings, true_push=true_push)
        if plant == "drake":
            from motioncone.validation.drake_engine import DrakeSettings
            drake_settings = (None if floor_friction is None else
                              DrakeSettings(mu_g=float(floor_friction)))
            return DrakePlant(settings=drake_settings, true_push=true_push)
        raise ValueError(f"plant must be one of {PLANTS} or an object with run(...), got "
                         f"{plant!r}")
    if not callable(getattr(plant, "run", None)):
        raise ValueError(f"plant must be one of {PLANTS} or an object with run(push, start, "
                         f"controller, *, duration, control_period), got {plant!r}")
    return plant


@dataclass(frozen=True)
class Noise:
    """The real world's imperfections a controller meets (module docs).

    Parameters
    ----------
    pose : (float, float), optional
        Standard deviations of the measurement noise on the robot's and the box's
        poses: metres on ``x`` and ``y`` each, radians on the yaw (default none).
    latency : int, optional
        Whole control periods between a measurement and the command computed from it
        reaching the robot (default 0); the robot holds still until the first arrives.
    actuation : float, optional
        Standard deviation of the relative error of each command reaching the robot:
        ``v`` and ``omega`` are each scaled by ``1 + N(0, actuation)`` (default 0).

    Examples
    --------
    >>> Noise(pose=(0.01, 0.02), latency=1)
    Noise(pose=(0.01, 0.02), latency=1, actuation=0.0)
    """

    pose: tuple[float, float] = (0.0, 0.0)
    latency: int = 0
    actuation: float = 0.0

    def __post_init__(self) -> None:
        pose = as_float_array("pose", self.pose, lower=0.0,
                              meaning="(metres, radians) standard deviations")
        if pose.shape != (2,):
            raise ValueError(f"pose must be (metres, radians), got {self.pose!r}")
        if pose[1] >= DEGREES_LIKELY:
            raise ValueError(f"pose's yaw standard deviation must be < {DEGREES_LIKELY} "
                             f"radians, got {self.pose!r}{degrees_hint(pose[1])}")
        object.__setattr__(self, "pose", (float(pose[0]), float(pose[1])))
        if isinstance(self.latency, bool) or not isinstance(self.latency, (int, np.integer)) \
                or self.latency < 0:
            raise ValueError(f"latency must be a whole number of control periods >= 0, got "
                             f"{self.latency!r}")
        object.__setattr__(self, "latency", int(self.latency))
        object.__setattr__(self, "actuation", float(as_float_array(
            "actuation", self.actuation, lower=0.0, meaning="relative standard deviation")))

    @property
    def none(self) -> bool:
        """Whether there is nothing to add."""
        return self.pose == (0.0, 0.0) and self.latency == 0 and self.actuation == 0.0


class RealWorld:
    """Seeded noise and latency round any controller (module docs).

    ``RealWorld(noise, seed).wrap(controller)`` is a controller: it measures (adds the
    pose noise to the state's ``robot_W`` and ``object_W``), asks ``controller``, and
    sends the command it got ``latency`` calls ago (zero before), scaled by the
    actuation noise. A request to stop takes effect at once (it ends the run; it is
    not a motion). Every wrapped controller draws from the one generator, so a whole
    delivery is reproduced by its seed.

    Parameters
    ----------
    noise : Noise
    seed : int, optional
        The generator's seed (default 0).

    Examples
    --------
    >>> late = RealWorld(Noise(latency=2)).wrap(lambda s: Command(0.3, 0.1))
    >>> from motioncone.cases import PAPER_PUSH
    >>> s = SimState.flush(PAPER_PUSH)
    >>> [tuple(float(x) for x in late(s)[:2]) for _ in range(3)]
    [(0.0, 0.0), (0.0, 0.0), (0.3, 0.1)]
    """

    def __init__(self, noise: Noise, seed: int = 0) -> None:
        if not isinstance(noise, Noise):
            raise ValueError(f"noise must be a Noise, got {noise!r}")
        self.noise = noise
        self.rng = np.random.default_rng(seed)

    def measure(self, state: SimState) -> SimState:
        """The state as measured: Gaussian noise on the robot's and the box's poses."""
        m, rad = self.noise.pose
        if m == 0.0 and rad == 0.0:
            return state
        scale = np.array([m, m, rad])
        rob = np.asarray(state.robot_W, float)
        box = np.asarray(state.object_W, float)
        return replace(state, robot_W=rob + scale * self.rng.standard_normal(rob.shape),
                       object_W=box + scale * self.rng.standard_normal(box.shape))

    def wrap(self, controller: Controller) -> _Noisy:
        """``controller`` in this world (class docs)."""
        return _Noisy(self, controller)


class _Noisy:
    """A controller seen through a :class:`RealWorld`."""

    def __init__(self, world: RealWorld, inner: Controller) -> None:
        self.world, self.inner = world, inner
        self.queue: deque[tuple[Any, Any]] = deque()

    def __getattr__(self, name: str) -> Any:  # the inner controller's records, etc.
        return getattr(self.inner, name)

    def __call__(self, state: SimState) -> Command:
        out = self.inner(self.world.measure(state))
        v, w = np.asarray(out[0], float), np.asarray(out[1], float)
        stop = out[2] if len(out) == 3 else False
        noise = self.world.noise
        self.queue.append((v, w))
        if len(self.queue) > noise.latency:
            v, w = self.queue.popleft()
        else:
            v, w = np.zeros_like(v), np.zeros_like(w)
        if noise.actuation:
            v = v * (1.0 + noise.actuation * self.world.rng.standard_normal(v.shape))
            w = w * (1.0 + noise.actuation * self.world.rng.standard_normal(w.shape))
        return Command(v, w, stop)
