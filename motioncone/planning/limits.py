"""What a planner holds the robot to: its speed limits and the sticking bounds (NumPy only).

:class:`RobotLimits` bounds the robot's speeds and accelerations (the NMPC's box
constraints); :func:`planning_bounds` gives the curvature bounds a planner keeps the
robot's path in (the search, the repositioning planner and the NMPC take them from here).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .._checks import as_float_array
from ..bounds import CurvatureBounds, compute_curvature_bounds
from ..push import PushConfiguration
from ..steady_turn import steady_turn_bounds

__all__ = ["RobotLimits", "one_push", "planning_bounds"]


@dataclass(frozen=True)
class RobotLimits:
    """Speed and acceleration limits of the robot (a Husky-sized base).

    Parameters
    ----------
    v_max : float
        Largest forward speed, m/s (default 0.5; ``v >= 0`` always).
    omega_max : float
        Largest yaw rate magnitude, rad/s (default 1.0).
    a_max : float
        Largest linear acceleration magnitude, m/s^2 (default 0.5).
    alpha_max : float
        Largest angular acceleration magnitude, rad/s^2 (default 1.0).

    Examples
    --------
    >>> RobotLimits(v_max=0.3).v_max
    0.3
    """

    v_max: float = 0.5
    omega_max: float = 1.0
    a_max: float = 0.5
    alpha_max: float = 1.0

    def __post_init__(self) -> None:
        for name in ("v_max", "omega_max", "a_max", "alpha_max"):
            value = as_float_array(name, getattr(self, name), lower=0.0, strict=True)
            if value.ndim:
                raise ValueError(f"{name} must be one number, got {getattr(self, name)!r}")
            object.__setattr__(self, name, float(value))



def one_push(push: object) -> PushConfiguration:
    """``push`` when it is one :class:`~motioncone.PushConfiguration` (shape ``()``).

    Raises
    ------
    ValueError
        For anything else (a batch, the push's keywords, ...).

    Examples
    --------
    >>> from motioncone.cases import PAPER_PUSH
    >>> one_push(PAPER_PUSH) is PAPER_PUSH
    True
    """
    if not isinstance(push, PushConfiguration):
        raise ValueError(f"push must be a PushConfiguration, got {type(push).__name__}")
    if push.shape != ():
        raise ValueError(f"push must describe one configuration, got shape {push.shape}")
    return push


def planning_bounds(push: PushConfiguration, *, speed: float | None = None,
                    floor_friction: float | None = None) -> CurvatureBounds:
    """The bounds a planner holds: under the exact limit surface when the contact is short.

    With the default limit surface (``None``, the paper's ellipsoid) and a contact too
    short for the closed form (regime ``"contact_limited"`` or ``"single_curvature"``),
    the bounds are recomputed under the exact surface of the same uniform footprint
    (``limit_surface="exact"``), which is where the ellipsoid errs; otherwise they are
    the push's own bounds.

    These are quasi-static. Given ``speed`` and ``floor_friction`` (both or neither),
    they are instead the bounds of a steady turn at ``speed`` under the same surface
    (:func:`motioncone.steady_turn.steady_turn_bounds`): the bumper also supplies the
    box's centripetal force, which narrows the bounds by about
    ``v^2 |k'| / (mu mu_g g)`` for a full face (7.6 % at 0.5 m/s, ``mu_g = 0.5``),
    intersected with the quasi-static bounds: then they are safe at every speed up to
    ``speed`` (the bumper's wrench at a curvature is affine in ``v^2``, so a curvature
    that sticks at rest and at ``speed`` sticks at every speed between; for a contact to
    one side of the centre line a bound can move *out* with the speed, and the
    intersection keeps it). Their ``regime`` and limit fields stay the quasi-static
    bounds'.

    Parameters
    ----------
    push : PushConfiguration
        One push (shape ``()``), with its footprint.
    speed : float, optional
        The fastest forward speed planned, m/s, >= 0 (with ``floor_friction``).
    floor_friction : float, optional
        The floor's friction coefficient ``mu_g``, > 0 (with ``speed``).

    Returns
    -------
    CurvatureBounds
        Scalar bounds.

    Raises
    ------
    ValueError
        For a batch, a push without footprint, a bad ``speed`` or ``floor_friction``, or
        one of the two without the other. Bounds where nothing sticks are an answer:
        ``feasible`` False (the planners then say ``unsteerable``).

    Examples
    --------
    >>> from motioncone.cases import PAPER_MU
    >>> p = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> round(float(planning_bounds(p).k_max), 4)
    0.3221
    >>> round(float(planning_bounds(p, speed=0.5, floor_friction=0.5).k_max), 4)
    0.2976
    """
    one_push(push)
    if not push.has_geometry:
        raise ValueError("push needs its footprint (depth and width) for planning bounds")
    if (speed is None) != (floor_friction is None):
        missing = "floor_friction" if floor_friction is None else "speed"
        raise ValueError(f"{missing} is missing: steady-turn bounds need both speed and "
                         f"floor_friction, got speed={speed!r}, "
                         f"floor_friction={floor_friction!r}")
    b = compute_curvature_bounds(push)
    if push.limit_surface is None and str(b.regime) in ("contact_limited", "single_curvature"):
        push = replace(push, limit_surface="exact")
        b = compute_curvature_bounds(push)
    if speed is not None and floor_friction is not None:
        # with the quasi-static bounds: safe at every speed up to ``speed`` (a curvature's
        # bumper wrench is affine in v^2, so one that sticks at 0 and at speed sticks
        # between; for a contact to one side of the centre line a turn's bound can move
        # out with the speed, and the intersection keeps the slower turns safe)
        k_min, k_max = steady_turn_bounds(push, speed, floor_friction=floor_friction)
        k_min, k_max = max(k_min, float(b.k_min)), min(k_max, float(b.k_max))
        b = replace(b, k_min=np.float64(k_min), k_max=np.float64(k_max),
                    feasible=np.bool_(bool(b.feasible) and not np.isnan(k_max)
                                      and k_min <= k_max))
    return b


def sticking_bounds(push: PushConfiguration, **turn: float) -> CurvatureBounds:
    """:func:`planning_bounds` where something must stick: a ValueError naming ``push`` else.

    For the callers that hold a sticking constraint (the NMPC, a shortest path, the
    bounds at a measured contact) rather than answer that nothing sticks.
    """
    b = planning_bounds(push, **turn)
    if not bool(b.feasible):
        raise ValueError(f"push admits no sticking motion (bounds {b.k_min}, {b.k_max}"
                         + ("" if "speed" not in turn else f" at speed {turn['speed']!r}")
                         + ")")
    return b
