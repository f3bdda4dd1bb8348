"""The one trajectory type of a push: :class:`PushTrajectory`.

The simulator (:func:`~motioncone.sim.simulate_push`), the MuJoCo engine
(:func:`motioncone.validation.engine_closed_loop`, :func:`motioncone.validation.run_arc`)
and the runs built on them return it: the times, the world poses of the robot and the
box, the box in the robot frame, the contact, the commands and modes, batched over the
configurations of a run (axes ``(..., T)``: the batch first, time next; one
configuration has no batch axes). A run of several phases is one trajectory:
:meth:`PushTrajectory.concatenate` joins pieces in time and numbers them in ``phase``.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._checks import FloatArray
from .modes import MODES
from .state import UNKNOWN, SimState

__all__ = ["PushTrajectory"]

_UNKNOWN_NAME = "unknown"


@dataclass(frozen=True)
class PushTrajectory:
    """A push over time (batched): what the simulator or the engine recorded.

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Times, seconds, from the start's time; ``t[-1]`` is where the run ended (the
        start's time plus ``duration``, or the controller's stop).
    object_R : numpy.ndarray, shape (..., T, 3)
        Pose of O (the pushed face's frame, origin at the centre of friction)
        relative to the robot: ``(x, y)`` in R, metres, and the relative yaw, radians.
    robot_W : numpy.ndarray, shape (..., T, 3)
        Robot pose in the world ``(x, y, theta)``.
    object_W : numpy.ndarray, shape (..., T, 3)
        Pose in the world of the box frame B (:mod:`motioncone.sim.state`).
    mode : numpy.ndarray of int8, shape (..., T - 1)
        Contact mode of each step (index into :data:`~motioncone.sim.MODES`, the mode
        at the step's start), or :data:`~motioncone.sim.state.UNKNOWN` (-1) where the
        plant cannot tell it (the engine).
    violation : numpy.ndarray, shape (..., T - 1)
        How far the chosen mode is from consistent (largest over the step's
        substeps; at most :data:`~motioncone.sim.modes.MODE_TOL` unless no mode was
        consistent, see :func:`~motioncone.sim.modes.select_mode`); NaN where there
        is no mode model (the engine).
    contact : numpy.ndarray of int, shape (..., T)
        Touching points of the face on the bumper at each state (2, 1 or 0): where
        it drops to 0 contact is lost, where it rises again re-made.
    command : numpy.ndarray, shape (..., T - 1, 2)
        The command ``(v, omega)`` held over each step (m/s, rad/s).
    blocked : numpy.ndarray of bool, shape (..., T - 1)
        Steps undone because they would have carried the box into the robot's body
        (``simulate_push(body=...)``): the robot and the box stood still over them and
        their ``mode`` is the contact's at rest (``stick`` while touching), so only
        ``blocked`` tells a blocked run from a clean stick
        (:func:`motioncone.planning.push_metrics` counts them: ``blocked_steps``).
    final_state : SimState
        The state at ``t[-1]``: the start of the next piece.
    stopped : bool
        Whether the controller stopped the run (before ``duration``).
    face : numpy.ndarray of int, shape (..., T)
        The pushed face at each state, 0 to 3 (quarter turns from B to O).
    phase : numpy.ndarray of int, shape (..., T), optional
        Which phase of a multi-phase run each state belongs to (``None`` for one
        piece; :meth:`concatenate` numbers the pieces).

    Notes
    -----
    ``object_W`` is the pose of the box frame B, ``object_R`` that of the pushed
    face's frame O in R: the two agree for face 0. A step ``k`` goes from ``t[k]``
    to ``t[k + 1]``: the simulator records every step of ``dt``, the engine every
    control period.
    """

    t: FloatArray
    object_R: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    mode: NDArray[np.int8]
    violation: FloatArray
    contact: NDArray[np.intp]
    command: FloatArray
    blocked: NDArray[np.bool_]
    final_state: SimState
    stopped: bool
    face: NDArray[np.intp]
    phase: NDArray[np.intp] | None = None

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape (``()`` for one configuration)."""
        return tuple(self.robot_W.shape[:-2])

    @property
    def v(self) -> FloatArray:
        """Forward speed held over each step, m/s, shape (..., T - 1)."""
        return self.command[..., 0]

    @property
    def omega(self) -> FloatArray:
        """Yaw rate held over each step, rad/s, shape (..., T - 1)."""
        return self.command[..., 1]

    @property
    def slid_distance(self) -> FloatArray:
        """Displacement of the object in the robot frame at the end, metres."""
        d = self.object_R[..., -1, :2] - self.object_R[..., 0, :2]
        return np.hypot(d[..., 0], d[..., 1])

    @property
    def max_slide(self) -> FloatArray:
        """Largest displacement of the object in the robot frame from the start, metres.

        On the engine it includes the soft bumper contact's compression (x in R, a
        fraction of a millimetre); :attr:`max_slide_along` is the slide along the
        bumper alone.
        """
        d = self.object_R[..., :2] - self.object_R[..., :1, :2]
        return np.hypot(d[..., 0], d[..., 1]).max(axis=-1)

    @property
    def max_slide_along(self) -> FloatArray:
        """Largest displacement of the object along the bumper (y in R) from the start, m."""
        return np.abs(self.object_R[..., 1] - self.object_R[..., :1, 1]).max(axis=-1)

    @property
    def mode_names(self) -> NDArray[np.str_]:
        """Mode names of each step (``"unknown"`` where the plant cannot tell)."""
        names = np.array((*MODES, _UNKNOWN_NAME))
        return names[np.where(self.mode == UNKNOWN, len(MODES), self.mode)]

    @classmethod
    def concatenate(cls, pieces: Sequence[PushTrajectory]) -> PushTrajectory:
        """Join trajectories in time: the phases of a multi-phase run as one.

        Each piece starts where (or after) the previous one ends: a piece that
        starts at the previous one's last time (``start=previous.final_state``)
        shares that state, which is kept once; a later start leaves a step between
        the two with an unknown mode and a NaN command (a motion no piece recorded,
        e.g. a repositioning).

        Parameters
        ----------
        pieces : sequence of PushTrajectory
            In time order, of one batch shape.

        Returns
        -------
        PushTrajectory
            ``phase`` numbers the pieces from 0 (a piece with its own phases keeps
            them, shifted past the previous piece's); ``final_state`` and
            ``stopped`` are the last piece's.

        Raises
        ------
        ValueError
            For no pieces, pieces of different batch shapes, or a piece that starts
            before the previous one ends.

        Examples
        --------
        >>> from motioncone import PushConfiguration
        >>> from motioncone.sim import simulate_push
        >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
        >>> a = simulate_push(push, v=0.1, duration=1.0)
        >>> b = simulate_push(push, v=0.1, omega=0.05, duration=1.0, start=a.final_state)
        >>> both = PushTrajectory.concatenate([a, b])
        >>> both.t.shape, float(both.t[-1]), both.phase[[0, 100, 101]].tolist()
        ((201,), 2.0, [0, 0, 1])
        """
        pieces = list(pieces)
        if not pieces:
            raise ValueError("concatenate needs at least one PushTrajectory, got none")
        for p in pieces:
            if not isinstance(p, PushTrajectory):
                raise ValueError(f"pieces must be PushTrajectory objects, got "
                                 f"{type(p).__name__}")
            if p.shape != pieces[0].shape:
                raise ValueError(f"pieces must share one batch shape, got {pieces[0].shape} "
                                 f"and {p.shape}")
        parts: dict[str, list[Any]] = {k: [] for k in _PER_STATE + _PER_STEP + ("phase",)}
        offset = 0
        for i, p in enumerate(pieces):
            phase = _phase_of(p) + offset
            offset = int(phase.max()) + 1
            skip = 0
            if i:
                end = float(pieces[i - 1].t[-1])
                if float(p.t[0]) < end - 1e-12 * max(1.0, abs(end)):
                    raise ValueError(f"piece {i} starts at t = {float(p.t[0])!r} s, before "
                                     f"the previous one ends (t = {end!r} s)")
                if float(p.t[0]) <= end + 1e-12 * max(1.0, abs(end)):
                    skip = 1  # the shared state
                else:
                    _gap_step(parts, p.shape)
            parts["t"].append(p.t[skip:])
            for name in _PER_STATE[1:]:
                parts[name].append(getattr(p, name)[..., skip:, :] if name in _POSES
                                   else getattr(p, name)[..., skip:])
            parts["phase"].append(phase[..., skip:])
            for name in _PER_STEP:
                parts[name].append(getattr(p, name))
        joined: dict[str, Any] = {
            name: np.concatenate(parts[name], axis=_time_axis(name, pieces[0].shape))
            for name in parts}
        return replace(pieces[-1], **joined)

    def save(self, path: str | Path, **extra: Any) -> Path:
        """Write the trajectory to ``path``: ``.npz`` (every array) or ``.csv`` (a table).

        The ``.npz`` holds the fields under their names (``t``, ``robot_W``,
        ``object_W``, ``object_R``, ``mode``, ``violation``, ``contact``,
        ``command``, ``blocked``, ``face``, ``phase`` (-1 without phases),
        ``stopped``); ``numpy.load`` reads them back.

        The ``.csv`` has one row per recorded state and the columns ``t`` (seconds),
        then for each configuration ``i`` of the batch (``[i]`` a flat index, or
        ``[i,j]`` for a 2-D batch; no suffix for one configuration):
        ``robot_x``, ``robot_y`` (metres) and ``robot_theta`` (radians) -- the robot
        in W; ``box_x``, ``box_y``, ``box_theta`` -- the box frame B in W; ``v``
        (m/s) and ``omega`` (rad/s) -- the command held from this state to the next;
        ``mode`` -- that step's mode name; ``contact`` -- touching points now;
        ``face`` -- the pushed face, 0 to 3; ``phase`` -- the phase index (-1
        without phases). The last row has no step: its ``v``, ``omega`` are empty,
        its ``mode`` is empty. Headings are continuous along the trajectory, not
        wrapped to ``(-pi, pi]``: the box's starts at its start state's own and
        turns only with the box.

        Parameters
        ----------
        path : str or pathlib.Path
            Ends in ``.npz`` or ``.csv``.
        **extra
            More arrays an ``.npz`` holds beside the trajectory's (e.g. the scene of a
            run); a ``.csv`` takes none.

        Returns
        -------
        pathlib.Path
            The path written.

        Raises
        ------
        ValueError
            For another suffix, or ``extra`` with a ``.csv``.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from motioncone import PushConfiguration
        >>> from motioncone.sim import simulate_push
        >>> tr = simulate_push(PushConfiguration(0.2, 0.66, depth=0.32, width=0.48),
        ...                    v=0.1, duration=0.05)
        >>> with tempfile.TemporaryDirectory() as d:
        ...     p = tr.save(pathlib.Path(d) / "push.csv")
        ...     print(p.read_text().splitlines()[0])
        t,robot_x,robot_y,robot_theta,box_x,box_y,box_theta,v,omega,mode,contact,face,phase
        """
        out = Path(path)
        suffix = out.suffix.lower()
        if suffix == ".npz":
            arrays = {name: getattr(self, name) for name in _PER_STATE + _PER_STEP}
            arrays["face"] = self.face
            arrays["phase"] = _phase_or_minus_one(self)
            np.savez(out, **arrays, stopped=np.array(self.stopped), **extra)
        elif suffix == ".csv":
            if extra:
                raise ValueError(f"a .csv holds the trajectory only, got extra arrays "
                                 f"{sorted(extra)!r}")
            self._write_csv(out)
        else:
            raise ValueError(f"path must end in .npz or .csv, got {str(path)!r}")
        return out

    def _write_csv(self, out: Path) -> None:
        """The table of :meth:`save`."""
        n_t = len(self.t)
        index = list(np.ndindex(*self.shape))
        tag = (lambda i: "") if not self.shape else (lambda i: "[" + ",".join(map(str, i)) + "]")
        header = ["t"]
        for i in index:
            header += [f"{c}{tag(i)}" for c in _CSV_COLUMNS]
        phase = _phase_or_minus_one(self)
        names = self.mode_names
        with out.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(header)
            for k in range(n_t):
                row: list[Any] = [repr(float(self.t[k]))]
                for i in index:
                    rob, box = self.robot_W[i][k], self.object_W[i][k]
                    step = k < n_t - 1
                    row += [repr(float(x)) for x in (*rob, *box)]
                    row += ([repr(float(x)) for x in self.command[i][k]] if step else ["", ""])
                    row += [str(names[i][k]) if step else "", int(self.contact[i][k]),
                            int(self.face[i][k]), int(phase[i][k])]
                writer.writerow(row)

    def plot(self, ax: Any = None, *, box: tuple[float, float] | None = None,
             every: int | None = None) -> Any:
        """Draw the paths of the robot and the box in the world plane, to scale.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw (default a new figure's axes).
        box : tuple of float, optional
            ``(depth, width)`` of the box as seen from face 0, metres: its outline is
            drawn at the start, the end and every ``every`` states.
        every : int, optional
            States between drawn box outlines (default: start and end only).

        Returns
        -------
        matplotlib.axes.Axes

        Raises
        ------
        ImportError
            Without matplotlib (``pip install "motioncone[plot]"``).

        Examples
        --------
        >>> import matplotlib
        >>> matplotlib.use("Agg")
        >>> from motioncone import PushConfiguration
        >>> from motioncone.sim import simulate_push
        >>> tr = simulate_push(PushConfiguration(0.2, 0.66, depth=0.32, width=0.48),
        ...                    v=0.1, omega=0.02, duration=2.0)
        >>> len(tr.plot(box=(0.32, 0.48)).lines)
        2
        """
        try:
            import matplotlib.pyplot as plt
            from matplotlib.patches import Polygon
        except ImportError as err:  # pragma: no cover - matplotlib is in the test extra
            raise ImportError('PushTrajectory.plot needs matplotlib: pip install '
                              '"motioncone[plot]"') from err
        if ax is None:
            _, ax = plt.subplots()
        rob = self.robot_W.reshape(-1, len(self.t), 3)
        obj = self.object_W.reshape(-1, len(self.t), 3)
        for b in range(len(rob)):
            ax.plot(rob[b, :, 0], rob[b, :, 1], color="C0", lw=1.0,
                    label="robot" if b == 0 else None)
            ax.plot(obj[b, :, 0], obj[b, :, 1], color="C1", lw=1.0,
                    label="box" if b == 0 else None)
            if box is not None:
                ks = sorted({0, len(self.t) - 1, *(range(0, len(self.t), every) if every
                                                   else ())})
                for k in ks:
                    ax.add_patch(Polygon(_outline(obj[b, k], box), closed=True, fill=False,
                                         ec="C1", lw=0.6))
        ax.set_aspect("equal")
        ax.set_xlabel(r"$x$ in W [m]")
        ax.set_ylabel(r"$y$ in W [m]")
        ax.legend(loc="best")
        return ax


_POSES = ("object_R", "robot_W", "object_W")
_PER_STATE = ("t", *_POSES, "contact", "face")
_PER_STEP = ("mode", "violation", "command", "blocked")
_CSV_COLUMNS = ("robot_x", "robot_y", "robot_theta", "box_x", "box_y", "box_theta", "v",
                "omega", "mode", "contact", "face", "phase")


def _time_axis(name: str, shape: tuple[int, ...]) -> int:
    """The time axis of a field: after the batch axes."""
    return 0 if name == "t" else len(shape)


def _phase_of(p: PushTrajectory) -> NDArray[np.intp]:
    return (np.zeros((*p.shape, len(p.t)), dtype=np.intp) if p.phase is None
            else np.asarray(p.phase, dtype=np.intp))


def _phase_or_minus_one(p: PushTrajectory) -> NDArray[np.intp]:
    return (np.full((*p.shape, len(p.t)), -1, dtype=np.intp) if p.phase is None
            else np.asarray(p.phase, dtype=np.intp))


def _gap_step(parts: dict[str, list[Any]], shape: tuple[int, ...]) -> None:
    """A step no piece recorded: unknown mode, NaN command."""
    parts["mode"].append(np.full((*shape, 1), UNKNOWN, dtype=np.int8))
    parts["violation"].append(np.full((*shape, 1), np.nan))
    parts["command"].append(np.full((*shape, 1, 2), np.nan))
    parts["blocked"].append(np.zeros((*shape, 1), dtype=bool))


def _outline(pose: FloatArray, box: tuple[float, float]) -> FloatArray:
    """Corners in W of a ``depth x width`` box centred on the pose of B."""
    hx, hy = 0.5 * box[0], 0.5 * box[1]
    corners = np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return pose[:2] + corners @ np.array([[c, s], [-s, c]])
