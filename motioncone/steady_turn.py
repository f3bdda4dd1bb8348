"""Curvature bounds of a steady turn, with the box's centripetal inertia.

The quasi-static bounds (:func:`motioncone.compute_curvature_bounds`) hold as the speed
goes to zero. On an arc of constant ``(v, omega)`` the stuck box's centre of mass circles
the instantaneous centre, and the bumper must supply its centripetal force on top of the
floor's quasi-static wrench: :func:`steady_turn_bounds` is where that sum leaves the
contact's wrench cone. For a contact that straddles the centre line the deficit grows
with ``v^2``, so bounds computed at a speed limit are safe at every lower speed; for one
to one side of it a bound can move out with the speed (the centripetal force helps on
that side): intersected with the quasi-static bounds
(:func:`motioncone.planning.planning_bounds` does) they are safe at every lower speed,
since a curvature's bumper wrench is affine in ``v^2``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import nnls

from ._checks import MAGNITUDE_RANGE, FloatArray, as_float_array
from .bounds import compute_curvature_bounds
from .numerics import bisect_last_true
from .push import PushConfiguration
from .wrench_cone import face_wrench_cone_rays

__all__ = ["steady_turn_bounds"]


def _sticks_in_turn(push: PushConfiguration, rays: FloatArray, surface: Any, k: float,
                    inertia: float) -> bool:
    """Whether the bumper's wrench of a steady turn at ``k`` lies in the contact's cone.

    ``inertia`` is ``speed^2 / (mu_g g)``; wrenches are in units of ``mu_g m g``.
    """
    d_ro, y_o = float(push.d_ro), float(push.y_o)
    t = np.array([1.0 - k * y_o, k * d_ro, k])  # the stuck box's twist in O per unit v
    w = np.asarray(surface.wrench_from_twist(t), dtype=float)
    w = w / float(np.hypot(*np.asarray(surface.wrench_from_twist([1.0, 0.0, 0.0]))[:2]))
    # the centre of mass (over O) circles the ICR, (-d_ro, 1/k - y_o) in O
    w[:2] += inertia * np.array([-k * k * d_ro, k - k * k * y_o])
    res = nnls(rays.T, w)[1]
    return bool(res <= 1e-9 * max(1.0, float(np.linalg.norm(w))))


#: The finest ``rel_tol`` of :func:`steady_turn_bounds`: a bisection cannot resolve a
#: bracket finer than its floats (a few 1e-16 of the bound), so a finer one would never end.
MIN_REL_TOL = 1e-12


def _check(push: PushConfiguration, speed: Any, floor_friction: Any, g: Any,
           rel_tol: Any) -> tuple[float, float, float, float]:
    """Validated ``speed``, ``floor_friction``, ``g`` and ``rel_tol``, as floats.

    Raises ValueError for a push without footprint, or a number out of its range.
    """
    if not isinstance(push, PushConfiguration) or push.shape != () or not push.has_geometry:
        raise ValueError(f"push must be one PushConfiguration with its footprint, got {push!r}")
    out = []
    for name, value, strict, upper, meaning in (
            ("speed", speed, False, None, "forward speed, m/s"),
            ("floor_friction", floor_friction, True, None, "the floor's friction mu_g"),
            ("g", g, True, None, "gravity, m/s^2"),
            ("rel_tol", rel_tol, False, 0.5, "a fraction of the quasi-static bound")):
        arr = as_float_array(name, value, lower=MIN_REL_TOL if name == "rel_tol" else 0.0,
                             strict=strict, upper=upper, meaning=meaning)
        if arr.ndim:
            raise ValueError(f"{name} must be one number ({meaning}), got shape {arr.shape}")
        out.append(float(arr))
    return out[0], out[1], out[2], out[3]


def steady_turn_bounds(push: PushConfiguration, speed: float, *, floor_friction: float,
                       g: float = 9.81, rel_tol: float = 1e-6) -> tuple[float, float]:
    """The curvature bounds of a steady turn at ``speed``: quasi-static plus centripetal.

    While the box sticks on an arc of constant ``(v, omega)`` its centre of mass (taken
    over O, the centre of friction) circles the instantaneous centre at ``omega``: the
    bumper must supply the floor's quasi-static wrench (the limit surface's, for the
    stuck twist) *plus* ``m omega^2 (ICR - c)``. The bound is where that sum leaves the
    contact's wrench cone. Relative to the floor friction ``mu_g m g`` the extra force is
    ``v^2 k / (mu_g g)`` across the push, so the floor's friction ``mu_g`` enters, unlike
    the quasi-static bounds; for a full-face contact the bound falls by a fraction of
    about ``v^2 |k'| / (mu mu_g g)`` (the force relative to the bumper's friction):
    ``k'(v) ~ k'(0) (1 - v^2 |k'| / (mu mu_g g))``. The search
    starts straight ahead where that sticks, else in the middle of the quasi-static
    bounds or across them (a contact to one side of the centre line, whose bounds have
    one sign).

    Parameters
    ----------
    push : PushConfiguration
        One push with its footprint (its limit surface, the paper's ellipsoid by
        default, gives the floor's wrench).
    speed : float
        Forward speed, m/s, >= 0 (0: the quasi-static bounds).
    floor_friction : float
        The floor's friction coefficient ``mu_g``, > 0.
    g : float, optional
        Gravity, m/s^2.
    rel_tol : float, optional
        Bisection tolerance, a fraction of the quasi-static bound, in
        ``[MIN_REL_TOL, 0.5]`` (default 1e-6; :data:`MIN_REL_TOL` is 1e-12).

    Returns
    -------
    k_min, k_max : float
        1/m; NaN when nothing sticks (not straight ahead, nor at any of the points of
        the quasi-static bounds tried: :func:`_sticking_start`), +-inf when a side is
        unbounded up to 100 times the quasi-static bound's distance from that start.

    Raises
    ------
    ValueError
        For a batch, a push without footprint, or a bad ``speed``, ``floor_friction``,
        ``g`` or ``rel_tol`` (the message names it): each one real number (NumPy
        scalars too), finite, ``speed >= 0``, ``floor_friction > 0``, ``g > 0``.

    Examples
    --------
    >>> from motioncone.cases import PAPER_MU
    >>> push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    >>> [round(k, 4) for k in steady_turn_bounds(push, 0.0, floor_friction=0.5)]
    [-0.3221, 0.3221]
    >>> [round(k, 4) for k in steady_turn_bounds(push, 0.5, floor_friction=0.5)]
    [-0.2976, 0.2976]
    """
    speed, floor_friction, g, rel_tol = _check(push, speed, floor_friction, g, rel_tol)
    surface = push.surface()
    rays = np.asarray(face_wrench_cone_rays(push.mu, push.depth, push.contact), dtype=float)
    inertia = speed**2 / (floor_friction * g)
    if not inertia <= MAGNITUDE_RANGE[1]:
        raise ValueError(f"speed and floor_friction must keep speed^2 / (floor_friction g) "
                         f"within {MAGNITUDE_RANGE[1]:g} (a centripetal force a float "
                         f"can hold), got speed={speed!r}, floor_friction={floor_friction!r}")
    qs = compute_curvature_bounds(push)
    q_lo, q_hi = float(qs.k_min), float(qs.k_max)
    k0 = _sticking_start(push, rays, surface, inertia, q_lo, q_hi, bool(qs.feasible))
    if k0 is None:
        return float("nan"), float("nan")
    out = []
    for side, k_qs in ((-1.0, q_lo), (1.0, q_hi)):
        # outwards from k0, in steps of the quasi-static bound's distance from it
        reach = abs(k_qs - k0)
        scale = reach if np.isfinite(reach) and reach > 0 else 1.0
        lo, hi = 0.0, scale
        while _sticks_in_turn(push, rays, surface, k0 + side * hi, inertia):
            lo, hi = hi, 2.0 * hi
            if hi > 100.0 * scale:
                break
        if hi > 100.0 * scale:
            out.append(side * float("inf"))
            continue
        edge = bisect_last_true(
            lambda t, s=side: _sticks_in_turn(push, rays, surface, k0 + s * t, inertia), lo,
            hi, rel_tol * scale)
        out.append(k0 + side * edge)
    return out[0], out[1]


#: Where in the quasi-static bounds a start is looked for (the middle first): at speed the
#: sticking interval of a one-sided contact shrinks and moves, and may miss the middle.
START_FRACTIONS = (0.5, *(f for f in np.linspace(0.0, 1.0, 33)[1:-1].tolist() if f != 0.5))


def _sticking_start(push: PushConfiguration, rays: FloatArray, surface: Any, inertia: float,
                    q_lo: float, q_hi: float, feasible: bool) -> float | None:
    """A curvature that sticks in the turn to search outwards from, or None.

    Straight ahead (0) where the quasi-static bounds hold it (the bounds of a contact
    that straddles the centre line: the search is then the one from 0), else the middle
    of the quasi-static bounds or, failing that, 30 more points across them
    (:data:`START_FRACTIONS`; a contact to one side of the centre line: its bounds are
    of one sign), else none: nothing sticks there (to that sampling).
    """
    if not feasible or not q_lo <= q_hi:
        return None
    candidates = [0.0] if q_lo <= 0.0 <= q_hi else []
    if np.isfinite(q_lo) and np.isfinite(q_hi):  # the middle first, then across
        candidates += [q_lo + f * (q_hi - q_lo) for f in START_FRACTIONS]
    elif np.isfinite(q_lo) or np.isfinite(q_hi):  # one side unbounded: a step in from the other
        end = q_lo if np.isfinite(q_lo) else q_hi
        candidates.append(end + (1.0 if np.isfinite(q_lo) else -1.0) * max(abs(end), 1.0))
    for k in candidates:
        if _sticks_in_turn(push, rays, surface, k, inertia):
            return k
    return None
