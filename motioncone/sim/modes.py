r"""The contact modes of a box on a bumper, one function per mode family, and the choice.

At every state each touching point of the contact (the two ends of a line contact, or
one point) either sticks, slides along the bumper with its force on a friction-cone edge
opposing the slip, or lets go. The combinations are the mode families:

===================  ======================  =================================  ===========
family               touching points         force unknowns                     constraints
===================  ======================  =================================  ===========
:func:`stick`        both ends               two normal forces, total tangent   no gap rate, no slip
:func:`slide`        both ends               two normal forces (cone edge)      no gap rate
:func:`pivot`        one end (or the point)  normal and tangential force        no gap rate, no slip
:func:`pivot_slide`  one end (or the point)  normal force (cone edge)           no gap rate
:func:`separation`   none                    none (the object stops)            the contact opens
===================  ======================  =================================  ===========

Each family returns, for a batch, the relative twist ``rel = t_obj - t_rob`` of its
solution and its **violation**: how far the solution is from consistent, as the
largest of

* a negative normal force, or a tangential force outside the friction cone, divided by
  the largest force of the solution;
* a slip against the direction the friction assumes, or a closing gap rate at a point
  that lets go, divided by the robot's speed at the contact (the largest speed of O and
  the contact ends under ``t_rob``);
* ``inf`` when the mode's equations have no regular solution.

**The choice is total** (:func:`select_mode`): the first mode in the order of
:data:`MODES` whose violation is at most :data:`MODE_TOL` is taken (a fixed priority,
since quasi-static pushing with Coulomb friction is not always unique); if none is, the
mode with the smallest violation (the nearest to consistent; the earlier one on a tie).
Separation is always a candidate with a finite violation, so every touching state gets
exactly one mode, and nothing raises. Near a mode boundary both neighbours are within
the tolerance (the slip check accepts a zero slip), so the choice there is the earlier
one and the relative twist is continuous across it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from .._checks import FloatArray
from ..contact import force_wrench
from .contact_geometry import Contact
from .mode_solvers import ExactModeSolver, LinearModeSolver

__all__ = [
    "AT_REST",
    "MODES",
    "MODE_TOL",
    "ContactState",
    "pivot",
    "pivot_slide",
    "select_mode",
    "separation",
    "slide",
    "stick",
]

#: Contact modes, in the order they are tried.
MODES = (
    "stick",
    "slide_left",
    "slide_right",
    "pivot",
    "pivot_slide_left",
    "pivot_slide_right",
    "separated",
)
STICK, SLIDE_LEFT, SLIDE_RIGHT, PIVOT, PIVOT_SLIDE_LEFT, PIVOT_SLIDE_RIGHT, SEPARATED = range(7)
#: A mode whose violation (dimensionless: forces relative to the solution's largest force,
#: rates relative to the robot's speed at the contact) is at most this is consistent.
MODE_TOL = 1e-9
#: A pivot whose relative motion is at most this fraction of the robot's speed at the
#: contact is plain sticking.
AT_REST = 1e-9
_TINY = 1e-300  # keeps the scales of a resting robot or a zero force non-zero

ModeSolver = LinearModeSolver | ExactModeSolver
ModeResult = tuple[FloatArray, FloatArray]
Family = Callable[[ModeSolver, "ContactState", np.ndarray], ModeResult]


class ContactState(NamedTuple):
    """What the mode families need, for k configurations.

    Attributes
    ----------
    t_rob : numpy.ndarray, shape (k, 3)
        The robot's twist at O, in O.
    ends : numpy.ndarray, shape (k, 2, 2)
        The touching points in O (a point contact repeats its point).
    normal, tangent : numpy.ndarray, shape (k, 2)
        The contact's inward normal in O and the tangent ``(-n_y, n_x)``.
    mu : numpy.ndarray, shape (k,)
        Bumper friction.
    speed : numpy.ndarray, shape (k,)
        The robot's speed at the contact (scale of the rate violations), m/s.
    line : numpy.ndarray of bool, shape (k,)
        Whether the contact is a line (two ends) rather than a point.
    """

    t_rob: FloatArray
    ends: FloatArray
    normal: FloatArray
    tangent: FloatArray
    mu: FloatArray
    speed: FloatArray
    line: np.ndarray

    def take(self, rows: np.ndarray) -> ContactState:
        """The state of some configurations (an index array)."""
        return ContactState(*(field[rows] for field in self))


def motion_size(t: FloatArray, ends: FloatArray) -> FloatArray:
    """The largest speed of O and of the two ends under twists ``t`` (k, 3), m/s."""
    vx = t[:, None, 0] - t[:, None, 2] * ends[..., 1]
    vy = t[:, None, 1] + t[:, None, 2] * ends[..., 0]
    at_ends = np.hypot(vx, vy).max(axis=1)
    return np.maximum(np.hypot(t[:, 0], t[:, 1]), at_ends)


def _rate(point: FloatArray, direction: FloatArray, rel: FloatArray) -> FloatArray:
    """Relative velocity of the object's point along ``direction``: ``(d, p x d) . rel``."""
    return np.einsum("ki,ki->k", force_wrench(point, direction), rel)


def _force_violation(x: FloatArray, normals: list[FloatArray], tangential: FloatArray | None,
                     mu: FloatArray) -> FloatArray:
    """Negative normal forces and a tangential force outside the cone, over the largest force."""
    scale = np.abs(x).max(axis=1) + _TINY
    worst = np.maximum.reduce([np.maximum(-fn, 0.0) for fn in normals])
    if tangential is not None:
        worst = np.maximum(worst, np.abs(tangential) - mu * sum(normals))
    return worst / scale


def _violation(solved: np.ndarray, *parts: FloatArray) -> FloatArray:
    worst = np.maximum.reduce([np.maximum(p, 0.0) for p in parts])
    return np.where(solved, worst, np.inf)


def stick(solver: ModeSolver, cs: ContactState, rows: np.ndarray) -> ModeResult:
    """Both ends stick: the object moves with the robot (``rel = 0``).

    The tangential forces at the two ends act along the same line (the face), so only
    their total is determined; it must lie in the friction cone of the total normal force.
    """
    p1, p2 = cs.ends[:, 0], cs.ends[:, 1]
    wrenches = [force_wrench(p1, cs.normal), force_wrench(p2, cs.normal),
                force_wrench(p1, cs.tangent)]
    x, _, solved = solver.solve(np.stack(wrenches, -1), np.stack(wrenches, 1), cs.t_rob, rows)
    viol = _violation(solved, _force_violation(x, [x[:, 0], x[:, 1]], x[:, 2], cs.mu))
    return np.zeros_like(cs.t_rob), viol


def slide(solver: ModeSolver, cs: ContactState, rows: np.ndarray, sign: float) -> ModeResult:
    """Both ends slide along ``sign * tangent`` relative to the bumper (left for +1).

    The friction at each end is on the cone edge opposing the slip: ``f_n (n - sign mu
    tangent)``; the two normal forces are the unknowns, the gap rates the constraints.
    """
    p1, p2 = cs.ends[:, 0], cs.ends[:, 1]
    mu = cs.mu[:, None]
    n1, n2 = force_wrench(p1, cs.normal), force_wrench(p2, cs.normal)
    cols = np.stack([n1 - sign * mu * force_wrench(p1, cs.tangent),
                     n2 - sign * mu * force_wrench(p2, cs.tangent)], -1)
    x, rel, solved = solver.solve(cols, np.stack([n1, n2], 1), cs.t_rob, rows)
    slip = sign * _rate(p1, cs.tangent, rel)
    viol = _violation(solved, _force_violation(x, [x[:, 0], x[:, 1]], None, cs.mu),
                      -slip / cs.speed)
    return rel, viol


def _opening(cs: ContactState, other: FloatArray, rel: FloatArray) -> FloatArray:
    """Closing rate of the end that lets go of a line contact, over the robot's speed."""
    return np.where(cs.line, -_rate(other, cs.normal, rel) / cs.speed, 0.0)


def pivot(solver: ModeSolver, cs: ContactState, rows: np.ndarray, end: int) -> ModeResult:
    """The object rotates about one touching point, which sticks (the other end opens)."""
    p, other = cs.ends[:, end], cs.ends[:, 1 - end]
    wrenches = [force_wrench(p, cs.normal), force_wrench(p, cs.tangent)]
    x, rel, solved = solver.solve(np.stack(wrenches, -1), np.stack(wrenches, 1), cs.t_rob, rows)
    viol = _violation(solved, _force_violation(x, [x[:, 0]], x[:, 1], cs.mu),
                      _opening(cs, other, rel))
    return rel, viol


def pivot_slide(solver: ModeSolver, cs: ContactState, rows: np.ndarray, end: int,
                sign: float) -> ModeResult:
    """One touching point slides along ``sign * tangent`` (the other end opens)."""
    p, other = cs.ends[:, end], cs.ends[:, 1 - end]
    w_n = force_wrench(p, cs.normal)
    col = w_n - sign * cs.mu[:, None] * force_wrench(p, cs.tangent)
    x, rel, solved = solver.solve(col[:, :, None], w_n[:, None, :], cs.t_rob, rows)
    slip = sign * _rate(p, cs.tangent, rel)
    viol = _violation(solved, _force_violation(x, [x[:, 0]], None, cs.mu), -slip / cs.speed,
                      _opening(cs, other, rel))
    return rel, viol


def separation(cs: ContactState) -> ModeResult:
    """No force: the object stops (``rel = -t_rob``); every touching point must open."""
    rel = -cs.t_rob
    closing = [-_rate(cs.ends[:, i], cs.normal, rel) / cs.speed for i in (0, 1)]
    return rel, _violation(np.ones(len(rel), dtype=bool), *closing)


def select_mode(solver: ModeSolver, t_rob: FloatArray, contact: Contact,
                mu: FloatArray) -> tuple[np.ndarray, FloatArray, FloatArray]:
    """The contact mode of every configuration of a batch (the rule in the module docs).

    Parameters
    ----------
    solver : LinearModeSolver or ExactModeSolver
        The limit surface's mode equations, for the B configurations.
    t_rob : numpy.ndarray, shape (B, 3)
        The robot's twist at O, in O.
    contact : Contact
        The contact of every configuration.
    mu : numpy.ndarray, shape (B,)
        Bumper friction.

    Returns
    -------
    mode : numpy.ndarray of int8, shape (B,)
        Index into :data:`MODES`.
    rel : numpy.ndarray, shape (B, 3)
        The relative twist ``t_obj - t_rob`` of the mode.
    violation : numpy.ndarray, shape (B,)
        The chosen mode's violation (at most :data:`MODE_TOL` when consistent).
    """
    n = contact.normal_O
    ends = contact.points_O
    line = contact.n_points == 2
    point = contact.n_points == 1
    speed = motion_size(t_rob, ends) + _TINY
    cs = ContactState(t_rob, ends, n, np.stack([-n[:, 1], n[:, 0]], -1), mu, speed, line)
    mode = np.full(len(t_rob), SEPARATED, dtype=np.int8)
    rel = -t_rob
    best = np.where(line | point, np.inf, 0.0)
    resolved = ~(line | point)
    for label, active, family in _candidates(line, point):
        rows = np.flatnonzero(active & ~resolved)
        if rows.size == 0:
            continue
        rel_m, viol = family(solver, cs.take(rows), rows)
        better = viol < best[rows]
        chosen = rows[better]
        mode[chosen], rel[chosen], best[chosen] = label, rel_m[better], viol[better]
        resolved[rows[viol <= MODE_TOL]] = True
    at_rest = (mode == PIVOT) & (motion_size(rel, ends) <= AT_REST * speed)
    mode[at_rest] = STICK
    rel[at_rest] = 0.0
    return mode, rel, best


def _candidates(line: np.ndarray, point: np.ndarray) -> list[tuple[int, np.ndarray, Family]]:
    """The modes in the order they are tried: (label, which rows, family)."""
    def of(family: Callable[..., ModeResult], *args: float) -> Family:
        return lambda solver, cs, rows: family(solver, cs, rows, *args)

    out = [(STICK, line, of(stick)), (SLIDE_LEFT, line, of(slide, 1.0)),
           (SLIDE_RIGHT, line, of(slide, -1.0))]
    for end, active in ((0, line | point), (1, line)):
        out += [(PIVOT, active, of(pivot, end)),
                (PIVOT_SLIDE_LEFT, active, of(pivot_slide, end, 1.0)),
                (PIVOT_SLIDE_RIGHT, active, of(pivot_slide, end, -1.0))]
    out.append((SEPARATED, line | point, lambda solver, cs, rows: separation(cs)))
    return out
