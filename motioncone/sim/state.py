r"""The state of a simulated push: where the robot and the box are, the contact, the time.

A :class:`SimState` is what a simulation starts from and what it ends in
(:attr:`~motioncone.sim.PushTrajectory.final_state`), and what a controller is given at
every control instant. It holds world poses, so a simulation can be split into pieces,
and a new push phase can start anywhere, with any face of the box on the bumper:

* ``object_W`` is the pose in W of the **box frame** B: origin at the box's centre of
  friction, axes those of O when face 0 is pushed;
* ``face`` counts quarter turns (counter-clockwise) from B to the frame O of the pushed
  face, so ``O = B * Rot(face pi / 2)`` (the same origin: the centre of friction is a
  point of the box). Face 0 is B's ``-x`` face, face 1 its ``-y`` face, face 2 its ``+x``
  face, face 3 its ``+y`` face. The push description of a phase (its ``depth``,
  ``width``, ``d_ro``, ``y_o``) describes the box as seen from its pushed face.

Poses are ``(x, y, theta)``: metres and radians, counter-clockwise positive.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._checks import FloatArray, as_float_array, broadcast_named
from ..poses import QUARTER_TURN, compose, relative_pose
from ..push import PushConfiguration
from .modes import MODES

__all__ = ["UNKNOWN", "SimState", "SimulationError"]

#: The value of :attr:`SimState.mode` and :attr:`SimState.contact` of a state that no
#: simulation has produced yet (they are outputs; a start reads neither).
UNKNOWN = -1


def _face_turn(face: NDArray[np.intp]) -> FloatArray:
    """The pose ``Rot(face pi / 2)`` of O in B."""
    turn = np.zeros((*np.shape(face), 3))
    turn[..., 2] = face * QUARTER_TURN
    return turn


@dataclass(frozen=True)
class SimState:
    """The state of a batch of pushes at one time (frozen).

    Build a start with :meth:`flush` (the robot at a pose, the box on its bumper) or
    :meth:`against` (the box at a pose, the robot behind one of its faces); a
    simulation returns its last state as
    :attr:`~motioncone.sim.PushTrajectory.final_state`. As a start only ``t``,
    ``robot_W``, ``object_W``, ``face`` and ``command`` are read: the mode, contact
    and events are outputs (the contact follows from the poses).

    Parameters
    ----------
    t : float
        Time, seconds.
    robot_W : numpy.ndarray, shape (..., 3)
        Robot pose in W (R's origin and heading).
    object_W : numpy.ndarray, shape (..., 3)
        Pose in W of the box frame B (module docs).
    face : numpy.ndarray of int, shape (...)
        The pushed face, 0 to 3: quarter turns from B to O.
    mode : numpy.ndarray of int8, shape (...)
        The mode of the last step (index into :data:`~motioncone.sim.MODES`), or
        :data:`UNKNOWN` before any step.
    contact : numpy.ndarray of int, shape (...)
        Touching points of the face on the bumper now: 2 (a line), 1 (a point),
        0 (separated), or :data:`UNKNOWN`.
    command : numpy.ndarray, shape (..., 2)
        The command ``(v, omega)`` in force (held until the next control call);
        NaN before any.
    contact_lost, contact_made : numpy.ndarray of bool, shape (...)
        Whether contact was lost (the face left the bumper) or made (re-contact)
        since the previous control call.
    blocked : numpy.ndarray of bool, shape (...)
        Whether a step since the previous control call was undone because it would
        have carried the box into the robot's body.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> s = SimState.flush(push, robot_W=(1.0, 2.0, np.pi / 2))
    >>> s.object_W.round(6).tolist(), s.object_R.round(6).tolist()
    ([1.0, 2.66, 1.570796], [0.66, 0.0, 0.0])
    """

    t: float
    robot_W: FloatArray
    object_W: FloatArray
    face: NDArray[np.intp]
    mode: NDArray[np.int8]
    contact: NDArray[np.intp]
    command: FloatArray
    contact_lost: NDArray[np.bool_]
    contact_made: NDArray[np.bool_]
    blocked: NDArray[np.bool_]

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape."""
        return tuple(self.robot_W.shape[:-1])

    @property
    def pushed_W(self) -> FloatArray:
        """Pose in W of O, the pushed face's frame (shape (..., 3))."""
        return compose(self.object_W, _face_turn(self.face))

    @property
    def object_R(self) -> FloatArray:
        """Pose of O in R: its centre of friction ``(x, y)`` and the relative yaw."""
        return relative_pose(self.robot_W, self.pushed_W)

    @property
    def mode_name(self) -> NDArray[np.str_]:
        """The mode of the last step by name (``"unknown"`` before any step)."""
        names = np.array((*MODES, "unknown"))
        return names[np.where(self.mode == UNKNOWN, len(MODES), self.mode)]

    @property
    def in_contact(self) -> NDArray[np.bool_]:
        """Whether the face touches the bumper now."""
        return np.asarray(self.contact > 0)

    @classmethod
    def flush(cls, push: PushConfiguration, robot_W: ArrayLike = (0.0, 0.0, 0.0), *,
              face: ArrayLike = 0, gap: ArrayLike = 0.0, t: float = 0.0) -> SimState:
        """The robot at ``robot_W`` with the box on its bumper, ``gap`` ahead of it.

        Parameters
        ----------
        push : PushConfiguration
            The push: the box sits at ``(d_ro + gap, y_o)`` in R, relative yaw 0.
        robot_W : array_like, shape (..., 3), optional
            Robot pose in W (default the origin, facing +x).
        face : array_like of int, optional
            The pushed face, 0 to 3 (default 0).
        gap : array_like, optional
            Metres between the face and the bumper, >= 0 (default 0).
        t : float, optional
            Time, seconds (default 0).

        Returns
        -------
        SimState

        Raises
        ------
        ValueError
            For a ``push`` that is not a :class:`~motioncone.PushConfiguration`, a
            pose not of shape (..., 3), a face not in 0..3, a negative gap.

        Examples
        --------
        >>> from motioncone import PushConfiguration
        >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
        >>> SimState.flush(push, face=1).object_W.round(6).tolist()
        [0.66, 0.0, -1.570796]
        """
        rob = _pose("robot_W", robot_W)
        face_, rel = _placement(push, face, gap)
        shape = broadcast_named(robot_W=rob[..., 0], face=face_, push=rel[..., 0])
        pushed = compose(rob, rel)
        box = compose(pushed, -_face_turn(face_))
        return _fresh(t, np.broadcast_to(rob, (*shape, 3)), box, face_, shape)

    @classmethod
    def against(cls, push: PushConfiguration, object_W: ArrayLike, *, face: ArrayLike = 0,
                gap: ArrayLike = 0.0, t: float = 0.0) -> SimState:
        """The box at ``object_W``, the robot behind face ``face``, ``gap`` short of it.

        A new push phase: after one push (or a repositioning), put the bumper on any
        face of the box where it lies.

        Parameters
        ----------
        push : PushConfiguration
            The push of that face (its ``depth``, ``width`` as seen from it).
        object_W : array_like, shape (..., 3)
            Pose in W of the box frame B (e.g. ``final_state.object_W``).
        face : array_like of int, optional
            The face to push, 0 to 3 (default 0).
        gap : array_like, optional
            Metres between the face and the bumper, >= 0 (default 0).
        t : float, optional
            Time, seconds (default 0).

        Returns
        -------
        SimState

        Raises
        ------
        ValueError
            As :meth:`flush`.

        Examples
        --------
        >>> from motioncone import PushConfiguration
        >>> push = PushConfiguration(0.2, 0.5, depth=0.48, width=0.32)
        >>> s = SimState.against(push, (2.0, 0.0, 0.0), face=1)  # push the -y face
        >>> s.robot_W.round(6).tolist(), s.object_R.round(6).tolist()
        ([2.0, -0.5, 1.570796], [0.5, 0.0, 0.0])
        """
        box = _pose("object_W", object_W)
        face_, rel = _placement(push, face, gap)
        shape = broadcast_named(object_W=box[..., 0], face=face_, push=rel[..., 0])
        pushed = compose(box, _face_turn(face_))
        inv = np.stack(np.broadcast_arrays(-rel[..., 0], -rel[..., 1], 0.0 * rel[..., 2]), -1)
        robot = compose(pushed, inv)
        return _fresh(t, robot, np.broadcast_to(box, (*shape, 3)), face_, shape)


def _pose(name: str, value: ArrayLike) -> FloatArray:
    pose = as_float_array(name, value, meaning="pose (x, y, theta), metres and radians")
    if pose.shape[-1:] != (3,):
        raise ValueError(f"{name} must have shape (..., 3) holding (x, y, theta), got "
                         f"shape {pose.shape}")
    return pose


def check_face(value: ArrayLike) -> NDArray[np.intp]:
    """A pushed face: integers 0 to 3 (quarter turns from B to O)."""
    raw = np.asarray(value)
    if raw.dtype.kind not in "iu" or np.any((raw < 0) | (raw > 3)):
        raise ValueError(f"face must be an integer 0 to 3 (quarter turns from the box frame "
                         f"to the pushed face's), got {value!r}")
    return raw.astype(np.intp)


def _placement(push: Any, face: ArrayLike, gap: ArrayLike) -> tuple[NDArray[np.intp], FloatArray]:
    """The face and the pose of O in R, ``(d_ro + gap, y_o, 0)``, of a flush start."""
    if not isinstance(push, PushConfiguration):
        raise ValueError(f"push must be a PushConfiguration, got {type(push).__name__}")
    face_ = check_face(face)
    gap_ = as_float_array("gap", gap, lower=0.0, meaning="metres")
    d, y = np.broadcast_arrays(push.d_ro + gap_, push.y_o)
    return face_, np.stack([d, y, np.zeros_like(d)], axis=-1)


def _fresh(t: float, robot: FloatArray, box: FloatArray, face: NDArray[np.intp],
           shape: tuple[int, ...]) -> SimState:
    """A state no simulation has produced: mode, contact unknown, no command, no event."""
    t_ = as_float_array("t", t, meaning="seconds")
    if t_.ndim != 0:
        raise ValueError(f"t must be a single number of seconds, got {t!r}")
    none = np.zeros(shape, dtype=bool)
    return SimState(float(t_), np.array(robot, dtype=float), np.array(box, dtype=float),
                    np.broadcast_to(face, shape).astype(np.intp),
                    np.full(shape, UNKNOWN, dtype=np.int8), np.full(shape, UNKNOWN, np.intp),
                    np.full((*shape, 2), np.nan), none, none.copy(), none.copy())


class SimulationError(RuntimeError):
    """A simulation failed part-way: when, in which state, and the trajectory so far.

    Parameters
    ----------
    message : str
        What failed, at which time.
    trajectory : PushTrajectory
        The trajectory up to the last state before the failure.
    state : SimState
        That state (the step from it failed).

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> from motioncone.sim import simulate_push
    >>> def broken(state):
    ...     raise KeyError("no map")
    >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> try:
    ...     simulate_push(push, duration=1.0, controller=broken, control_period=0.05)
    ... except SimulationError as err:
    ...     print(err.state.t, err.trajectory.t.shape)
    0.0 (1,)
    """

    def __init__(self, message: str, trajectory: Any, state: SimState) -> None:
        super().__init__(message)
        self.trajectory = trajectory
        self.state = state
