"""The model of a simulated push: its arrays, broadcast and flattened for the integrator.

:func:`model_from_push` reads a :class:`~motioncone.PushConfiguration` (its friction,
placement, footprint, contact, bumper and limit surface) and builds the batch the
integrator steps: the bumper and face geometry (:class:`PushGeometry`), the mode solver
(a linear system per mode where the limit surface is an ellipsoid, ``surface.matrix``
given; root finding otherwise), the default start and the box's rectangle. It asks the
limit surface only through the :class:`~motioncone.limit_surface.LimitSurface` protocol:
a surface with a ``pressure`` has its footprint (and centre of friction) from it, any
other the push's ``depth x width``.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .._checks import FloatArray, broadcast_named
from ..push import PushConfiguration
from .body import BoxExtent
from .contact_geometry import PushGeometry
from .mode_solvers import ExactModeSolver, LinearModeSolver

__all__ = ["PushModel", "model_from_push"]


class PushModel(NamedTuple):
    """The flattened batch a simulation runs on (B configurations)."""

    geometry: PushGeometry
    mu: FloatArray
    solver: LinearModeSolver | ExactModeSolver
    start_R: FloatArray  # (B, 3) the initial relative pose
    v: FloatArray  # (B,) the constant commands (or the batch shape for a controller)
    omega: FloatArray
    shape: tuple[int, ...]  # the broadcast shape of the batch
    box: BoxExtent  # the box rectangle in O, for the robot's body

    def take(self, rows: NDArray[np.intp]) -> tuple[PushGeometry, FloatArray, Any]:
        """The geometry, friction and solver of some configurations."""
        return self.geometry.take(rows), self.mu[rows], self.solver.take(rows)


def _bumper_R(push: PushConfiguration, face: tuple[FloatArray, FloatArray]) -> FloatArray:
    """The bumper's extent in R: ``bumper``, else the contact segment, else unbounded.

    A contact covering the whole face (the default) says nothing about the bumper's
    ends: the bumper is then unbounded.
    """
    if push.bumper is not None:
        return np.asarray(push.bumper, dtype=float)
    contact, y_o = push.contact, push.y_o
    covers = (contact[..., 0] <= face[0]) & (contact[..., 1] >= face[1])
    lo = np.where(covers, -np.inf, y_o + contact[..., 0])
    hi = np.where(covers, np.inf, y_o + contact[..., 1])
    return np.stack(np.broadcast_arrays(lo, hi), axis=-1)


def _face_and_depth(surface: Any, dep: FloatArray, wid: FloatArray) -> tuple[
        tuple[FloatArray, FloatArray], FloatArray]:
    """The pushed face's ends in O and the box's depth: the load's footprint, else the push's."""
    if surface.pressure is None:
        return (-0.5 * wid, 0.5 * wid), dep
    f_depth, f_width = surface.footprint
    cy = float(surface.centre[1])
    face = (np.asarray(-0.5 * f_width - cy, dtype=float),
            np.asarray(0.5 * f_width - cy, dtype=float))
    return face, np.asarray(f_depth, dtype=float)


def model_from_push(push: PushConfiguration, gap: FloatArray, commands: dict[str, FloatArray],
                    start_shape: tuple[int, ...]) -> PushModel:
    """Broadcast and flatten a push into the arrays the integrator steps.

    Parameters
    ----------
    push : PushConfiguration
        With its footprint (``depth``, ``width``).
    gap : numpy.ndarray
        The default start's gap, metres.
    commands : dict
        ``v`` and ``omega`` (validated arrays).
    start_shape : tuple of int
        The start state's batch shape (``()`` without one).

    Returns
    -------
    PushModel

    Raises
    ------
    ValueError
        For a push that is not a :class:`~motioncone.PushConfiguration` or has no
        footprint.
    """
    if not isinstance(push, PushConfiguration):
        raise ValueError(f"push must be a PushConfiguration, got {type(push).__name__}")
    dep, wid = push.depth, push.width
    if dep is None:
        raise ValueError("simulate_push needs the object's footprint: the push has no depth "
                         "and width")
    surface = push.surface()
    face, box_depth = _face_and_depth(surface, dep, wid)
    gam = np.asarray(surface.gamma, dtype=float)
    bumper = _bumper_R(push, face)
    named = dict(mu=push.mu, d_ro=push.d_ro, y_o=push.y_o, depth=dep, width=wid,
                 contact=push.contact[..., 0], bumper=bumper[..., 0], limit_surface=gam,
                 gap=gap, box_depth=box_depth, start=np.zeros(start_shape), **commands)
    shape = broadcast_named(**named)
    flat = {k: np.broadcast_to(v, shape).ravel().astype(float) for k, v in named.items()}
    half_depth = 0.5 * flat["depth"]
    face_lo, face_hi = (np.broadcast_to(f, shape).ravel().astype(float) for f in face)
    bumper_lo, bumper_hi = (np.broadcast_to(bumper[..., i], shape).ravel().astype(float)
                            for i in (0, 1))
    geometry = PushGeometry(
        half_depth, face_lo, face_hi, flat["d_ro"] - half_depth, bumper_lo, bumper_hi,
        np.minimum(flat["depth"], flat["width"]),
        np.hypot(half_depth, np.maximum(np.abs(face_lo), np.abs(face_hi))))
    gamma2 = flat["limit_surface"] ** 2
    solver: LinearModeSolver | ExactModeSolver
    if surface.matrix is None:  # no ellipsoid: each mode by root finding
        sides = (half_depth, 0.5 * flat["width"]) if surface.pressure is None else None
        solver = ExactModeSolver(surface, gamma2, sides)
    else:
        solver = LinearModeSolver(gamma2)
    start = np.stack([flat["d_ro"] + flat["gap"], flat["y_o"], np.zeros_like(half_depth)], -1)
    box = BoxExtent(-half_depth, flat["box_depth"] - half_depth, face_lo, face_hi,
                    geometry.bumper_x)
    return PushModel(geometry, flat["mu"], solver, start, flat["v"], flat["omega"], shape, box)
