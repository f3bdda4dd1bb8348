"""A pure-pursuit controller that carries the box to a goal within curvature limits.

:func:`pursuit_controller` returns a :class:`~motioncone.sim.controller.Controller`:
given a :class:`~motioncone.sim.state.SimState`, it answers a
:class:`~motioncone.sim.controller.Command`, so it drives the simulator, the MuJoCo
engine and a robot alike.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._checks import FloatArray, as_d_ro, as_float_array
from .controller import Command, Controller
from .state import SimState

__all__ = ["pursuit_controller"]


def pursuit_controller(
    goals: ArrayLike,
    *,
    d_ro: float,
    k_min: ArrayLike = -np.inf,
    k_max: ArrayLike = np.inf,
    speed: float = 0.1,
    tolerance: float = 0.05,
) -> Controller:
    """A pure-pursuit controller that carries the box to a goal, within curvature limits.

    At every step it takes the arc whose circle carries the box (a point ``d_ro`` ahead of
    the robot, rigidly attached while it sticks) through the goal -- centre ``(0, 1/k)``
    in R with ``|goal - c| = |box - c|``, i.e. ``k = 2 g_y / (g_x^2 + g_y^2 - d_ro^2)``
    for the goal ``g`` seen from the robot -- clipped to ``|k| <= 1 / d_ro`` (sharper,
    the circle degenerates: a goal ``d_ro`` from the robot asks for a spin in place of
    unbounded rate) and to ``[k_min, k_max]``, and stops when the box is within
    ``tolerance`` of the goal.

    Parameters
    ----------
    goals : array_like, shape (B, 2) or (2,)
        Goal of the box in the world frame, per configuration of the batch.
    d_ro : float
        Distance of the box centre ahead of the wheel axis, metres.
    k_min, k_max : array_like, optional
        Curvature limits, 1/m (default unlimited; infinite values allowed), e.g.
        from :func:`motioncone.compute_curvature_bounds`; ``k_min <= k_max``.
    speed : float, optional
        Forward speed, m/s (default 0.1).
    tolerance : float, optional
        Stopping distance of the box from its goal, metres (default 0.05).

    Returns
    -------
    Controller
        ``controller(state) -> Command(v, omega)`` (:mod:`motioncone.sim.controller`);
        ``v`` and ``omega`` have the state's batch shape (or ``(B,)`` where the goals
        are ``B`` and the state one configuration). Within ``tolerance`` of its goal a
        configuration is held at rest (``v = 0``).

    Raises
    ------
    ValueError
        For goals of the wrong shape, a NaN bound (no stable curvature: the
        bounds are infeasible), ``k_min > k_max``, or an invalid number.

    Examples
    --------
    >>> from motioncone import PushConfiguration
    >>> from motioncone.sim import SimState
    >>> push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    >>> ctrl = pursuit_controller([2.0, 1.0], d_ro=0.66, k_max=0.3)
    >>> v, w, stop = ctrl(SimState.flush(push))
    >>> float(v), float(w / v), bool(stop)
    (0.1, 0.3, False)
    """
    g = as_float_array("goals", goals, meaning="box goals in the world, metres")
    if g.shape[-1:] != (2,):
        raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
    g = g.reshape(-1, 2)
    lo, hi = (_curvature_limit(name, value) for name, value in (("k_min", k_min),
                                                                ("k_max", k_max)))
    if np.any(lo > hi):
        raise ValueError(f"k_min must not exceed k_max, got k_min={k_min!r}, k_max={k_max!r}")
    sp_ = float(as_float_array("speed", speed, lower=0.0, meaning="m/s"))
    tol = float(as_float_array("tolerance", tolerance, lower=0.0, meaning="metres"))
    d = float(as_d_ro(d_ro))

    def controller(state: SimState) -> Command:
        robot = np.asarray(state.robot_W).reshape(-1, 3)
        obj = np.asarray(state.object_W).reshape(-1, 3)
        dx, dy = g[:, 0] - robot[:, 0], g[:, 1] - robot[:, 1]
        c, s = np.cos(robot[:, 2]), np.sin(robot[:, 2])
        gx, gy = c * dx + s * dy, -s * dx + c * dy
        with np.errstate(divide="ignore", invalid="ignore"):
            k_circle = 2.0 * gy / (gx**2 + gy**2 - d**2)
        # beyond |k| = 1/d_ro the circle through box and goal degenerates (at g = d_ro it
        # is a spin in place of unbounded rate): turn no sharper than that
        k_circle = np.where(np.isnan(k_circle), 0.0, np.clip(k_circle, -1.0 / d, 1.0 / d))
        k = np.clip(k_circle, lo, hi)
        v = np.where(np.hypot(g[:, 0] - obj[:, 0], g[:, 1] - obj[:, 1]) < tol, 0.0, sp_)
        if v.size == int(np.prod(state.shape)):
            v, k = v.reshape(state.shape), np.broadcast_to(k, v.shape).reshape(state.shape)
        return Command(v, k * v)

    return controller


def _curvature_limit(name: str, value: ArrayLike) -> FloatArray:
    """A curvature bound, infinite allowed; a NaN means the bounds are infeasible."""
    raw = np.asarray(value)
    if raw.dtype.kind == "f" and np.isnan(raw).any():
        raise ValueError(
            f"{name} is NaN: no stable curvature, the bounds are infeasible (nothing to "
            f"clip to); got {name}={value!r}"
        )
    return as_float_array(name, value, finite=False, meaning="curvature limit, 1/m")
