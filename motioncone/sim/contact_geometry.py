"""Where the box touches the bumper: SE(2) steps and the contact points, normal and gap.

The relative pose of the object is its centre of friction ``(x, y)`` in R and its yaw
``theta`` relative to the robot. The bumper is the line ``x = bumper_x`` of R between
``bumper_lo <= y <= bumper_hi``; the pushed face is ``x_O = -half_depth`` of O between
``face_lo <= y_O <= face_hi`` (symmetric about O for a centred load, not for an
off-centre one). Flush (``|theta| <= FLUSH_YAW``) the contact is the segment the face
shares with the bumper, given by its two ends; tilted, it is one point: the face corner
nearest the bumper when it lies on the bumper, else a bumper end when it lies on the face.

A feature lies on a segment when it is within the segment's span and at most
:data:`TOUCH_GAP` ahead of it or at most :data:`PENETRATION` times the box's smaller side
behind it (penetrating: a step ended inside the bumper). Deeper, the box is beside or
behind the bumper, not on it: nothing faces the bumper (gap ``inf``). Within that depth
the bumper point paired with the feature lies inside the box's rectangle, so a negative
gap always means the bumper segment and the box overlap. A tilted face corner counts only
while the face looks back at the robot (``cos(theta) > 0``): turned further, the box's
other sides are nearer the bumper than the face.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._checks import FloatArray

__all__ = [
    "FLUSH_YAW",
    "PENETRATION",
    "POINT_SEGMENT",
    "SMALL_ANGLE",
    "TOUCH_GAP",
    "Contact",
    "PushGeometry",
    "contact_of",
    "rotate",
    "se2_displacement",
]

#: Relative yaw, radians, at or below which the face counts as flush on the bumper.
FLUSH_YAW = 1e-9
#: A shared segment shorter than this fraction of the face is a point contact (its two
#: ends would make the mode systems singular).
POINT_SEGMENT = 1e-9
#: Gap, metres, at or below which a contact feature touches the bumper.
TOUCH_GAP = 1e-9
#: How far behind the segment it touches a feature may lie, as a fraction of the box's
#: smaller side (``PushGeometry.size``), and still count as penetrating it; deeper, the
#: box is beside or behind the bumper. A substep moves the box by a few percent of its
#: size (``MAX_STEP_TRAVEL`` in the integrator), so a real penetration is far shallower.
#: Half the smaller side is at most the box's depth and its width, which keeps the
#: bumper point paired with the feature inside the box.
PENETRATION = 0.5
#: Rotation angle, radians, below which the SE(2) exponential uses its Taylor series.
SMALL_ANGLE = 1e-8


class PushGeometry(NamedTuple):
    """The box and the bumper of every configuration of a batch, each of shape (B,).

    Attributes
    ----------
    half_depth : numpy.ndarray
        Distance from O to the pushed face (the face is ``x_O = -half_depth``).
    face_lo, face_hi : numpy.ndarray
        The pushed face's ends in O (y), metres.
    bumper_x : numpy.ndarray
        x of the bumper line in R, metres.
    bumper_lo, bumper_hi : numpy.ndarray
        The bumper's ends in R (y), metres; ``-inf``, ``inf`` for an unbounded one.
    size : numpy.ndarray
        The box's smaller side, metres (scales the step limit).
    reach : numpy.ndarray
        Distance from O to the pushed face's farther corner, metres (how fast a
        rotation moves the face).
    """

    half_depth: FloatArray
    face_lo: FloatArray
    face_hi: FloatArray
    bumper_x: FloatArray
    bumper_lo: FloatArray
    bumper_hi: FloatArray
    size: FloatArray
    reach: FloatArray

    def take(self, rows: np.ndarray) -> PushGeometry:
        """The geometry of some configurations (an index array)."""
        return PushGeometry(*(field[rows] for field in self))


class Contact(NamedTuple):
    """The contact of every configuration of a batch (B configurations).

    Attributes
    ----------
    points_O : numpy.ndarray, shape (B, 2, 2)
        The touching points in O: the two ends of a line contact, a point twice.
    normal_O : numpy.ndarray, shape (B, 2)
        The contact's inward normal (from the bumper into the object) in O.
    n_points : numpy.ndarray of int, shape (B,)
        2 for a line contact, 1 for a point contact, 0 when nothing touches.
    gap : numpy.ndarray, shape (B,)
        Distance of the nearest face feature from the bumper along ``normal_R``,
        metres: negative when penetrating, ``inf`` when no feature faces the bumper.
    normal_R : numpy.ndarray, shape (B, 2)
        The direction in R along which ``gap`` is measured.
    """

    points_O: FloatArray
    normal_O: FloatArray
    n_points: np.ndarray
    gap: FloatArray
    normal_R: FloatArray


def rotate(theta: FloatArray, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``(x, y)`` rotated by ``theta`` (counter-clockwise), arrays broadcasting together."""
    c, s = np.cos(theta), np.sin(theta)
    return c * x - s * y, s * x + c * y


def se2_displacement(
    vx: FloatArray, vy: FloatArray, omega: FloatArray, h: FloatArray | float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Displacement, in the body's own axes at the start, of a twist held for ``h``.

    The exponential of SE(2): ``(a vx - b vy, b vx + a vy) h`` and ``phi = omega h``
    with ``a = sin(phi) / phi``, ``b = (1 - cos(phi)) / phi``.
    """
    phi = omega * h
    small = np.abs(phi) < SMALL_ANGLE
    safe = np.where(small, 1.0, phi)
    a = np.where(small, 1.0 - phi**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
    return (a * vx - b * vy) * h, (b * vx + a * vy) * h, phi


def contact_of(pose_R: FloatArray, geo: PushGeometry) -> Contact:
    """The contact of a batch of relative poses.

    Parameters
    ----------
    pose_R : numpy.ndarray, shape (B, 3)
        Object pose in R: centre of friction ``(x, y)`` and relative yaw.
    geo : PushGeometry
        Box and bumper, shape (B,) each.

    Returns
    -------
    Contact
        Points and normal in O, how many touch (gap at most :data:`TOUCH_GAP`),
        the gap and its direction in R. A feature more than :data:`PENETRATION` times
        ``geo.size`` behind the bumper (or a bumper end that far behind the face) does
        not face it: the box is beside or behind the bumper, gap ``inf``, nothing touches.

    Examples
    --------
    The paper's box flush on a 0.67 m bumper touches along its whole face; the same box
    beside the robot, behind the bumper line, touches nothing:

    >>> geo = PushGeometry(*(np.array([v]) for v in (0.16, -0.24, 0.24, 0.5, -0.335,
    ...                                              0.335, 0.32, 0.288)))
    >>> on = contact_of(np.array([[0.66, 0.0, 0.0]]), geo)
    >>> int(on.n_points[0]), float(on.gap[0])
    (2, 0.0)
    >>> beside = contact_of(np.array([[0.0, 0.5, 0.0]]), geo)
    >>> int(beside.n_points[0]), float(beside.gap[0])
    (0, inf)
    """
    x, y, th = pose_R[:, 0], pose_R[:, 1], pose_R[:, 2]
    n_cfg = x.shape[0]
    a = geo.half_depth
    pts = np.zeros((n_cfg, 2, 2))
    normal = np.zeros((n_cfg, 2))
    normal[:, 0] = 1.0
    n_points = np.zeros(n_cfg, dtype=np.intp)
    normal_r = np.zeros((n_cfg, 2))
    normal_r[:, 0] = 1.0
    flush = np.abs(th) <= FLUSH_YAW
    deepest = -PENETRATION * geo.size  # the most negative gap that is still a contact
    # flush: the segment the face x_O = -a shares with the bumper, unless behind it
    y1 = np.maximum(geo.face_lo, geo.bumper_lo - y)
    y2 = np.minimum(geo.face_hi, geo.bumper_hi - y)
    face_gap = x - a - geo.bumper_x
    line = flush & (y1 <= y2) & (face_gap >= deepest)
    pts[:, 0, 0] = pts[:, 1, 0] = -a
    pts[:, 0, 1], pts[:, 1, 1] = y1, y2
    face_width = geo.face_hi - geo.face_lo
    n_points[line] = np.where(y2[line] - y1[line] > POINT_SEGMENT * face_width[line], 2, 1)
    gap = np.where(line, face_gap, np.inf)
    tilted = ~flush
    if tilted.any():
        _tilted_contact(x, y, th, geo, tilted, pts, normal, n_points, gap, normal_r)
    n_points[gap > TOUCH_GAP] = 0
    return Contact(pts, normal, n_points, gap, normal_r)


def _tilted_contact(
    x: FloatArray, y: FloatArray, th: FloatArray, geo: PushGeometry, tilted: np.ndarray,
    pts: FloatArray, normal: FloatArray, n_points: np.ndarray, gap: FloatArray,
    normal_r: FloatArray,
) -> None:
    """Fill in the point contact of tilted objects (in place).

    The leading corner counts when it lies within the bumper's span, facing it, no
    deeper than the penetration limit; else the bumper end it passed, when that lies
    within the face's span, no deeper behind it.
    """
    a = geo.half_depth
    deepest = -PENETRATION * geo.size
    c, s = np.cos(th), np.sin(th)  # once: rotate() would take them three times
    corner_yo = np.where(s > 0, geo.face_hi, geo.face_lo)  # the leading corner
    corner_x, corner_y = x + (c * -a - s * corner_yo), y + (s * -a + c * corner_yo)
    corner_gap = corner_x - geo.bumper_x
    in_span = tilted & (corner_y >= geo.bumper_lo) & (corner_y <= geo.bumper_hi)
    on_bumper = in_span & (c > 0.0) & (corner_gap >= deepest)
    pts[on_bumper, 0, 0] = pts[on_bumper, 1, 0] = -a[on_bumper]
    pts[on_bumper, 0, 1] = pts[on_bumper, 1, 1] = corner_yo[on_bumper]
    # the bumper's normal (1, 0) of R, in O
    normal[on_bumper, 0], normal[on_bumper, 1] = c[on_bumper], -s[on_bumper]
    n_points[on_bumper] = 1
    gap[on_bumper] = corner_gap[on_bumper]
    # else a bumper end inside the face's span touches the face (normal +x of O)
    end_y = np.where(corner_y > geo.bumper_hi, geo.bumper_hi, geo.bumper_lo)
    with np.errstate(invalid="ignore"):  # an unbounded bumper has no end: NaN, never on the face
        dx, dy = geo.bumper_x - x, end_y - y
        ex, ey = c * dx + s * dy, -s * dx + c * dy  # rotated by -th, into O
    end_gap = -a - ex
    on_face = (tilted & ~in_span & (ey >= geo.face_lo) & (ey <= geo.face_hi)
               & (end_gap >= deepest))
    pts[on_face, 0, 0] = pts[on_face, 1, 0] = ex[on_face]
    pts[on_face, 0, 1] = pts[on_face, 1, 1] = ey[on_face]
    n_points[on_face] = 1
    gap[on_face] = end_gap[on_face]
    normal_r[on_face, 0], normal_r[on_face, 1] = c[on_face], s[on_face]
