"""The robot's body behind the bumper, and whether the box overlaps it.

The simulator models the contact of the pushed face with the bumper only. The body (a
rectangle or a disc whose front touches the bumper line from behind) is an obstacle:
a step that would carry the box into it is undone (the robot is *blocked*), so the box
never passes through the robot, e.g. when it pivots off the end of a short bumper.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .._checks import FloatArray, as_float_array
from .contact_geometry import rotate

__all__ = ["BODY_TOL", "RobotBody"]

#: Overlap, metres, up to which the box and the body only touch (the box flush on a
#: bumper whose line is the body's front).
BODY_TOL = 1e-9


@dataclass(frozen=True)
class RobotBody:
    """The robot's footprint behind the bumper: a rectangle or a disc.

    Parameters
    ----------
    kind : {"rectangle", "disc"}
        The shape.
    length : float
        Rectangle: its extent behind the bumper line (x of R), metres. Disc: its
        diameter.
    width : float
        Rectangle: its extent across the robot (y of R), metres. Disc: its diameter.
    offset : float, optional
        y in R of the shape's middle, metres (default 0).

    Raises
    ------
    ValueError
        For an unknown kind, or a size that is not finite and > 0.

    Examples
    --------
    >>> RobotBody.rectangle(0.99, 0.67).width, RobotBody.disc(0.3).length
    (0.67, 0.6)
    """

    kind: str
    length: float
    width: float
    offset: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in ("rectangle", "disc"):
            raise ValueError(f"kind must be 'rectangle' or 'disc', got {self.kind!r}")
        for name in ("length", "width"):
            value = as_float_array(name, getattr(self, name), lower=0.0, strict=True,
                                   meaning="metres")
            if value.ndim != 0:
                raise ValueError(f"{name} must be a single number of metres, got "
                                 f"{getattr(self, name)!r}")
        if self.kind == "disc" and self.length != self.width:
            raise ValueError(f"a disc has length == width (its diameter), got length="
                             f"{self.length!r}, width={self.width!r}")
        as_float_array("offset", self.offset, meaning="metres")

    @classmethod
    def rectangle(cls, length: float, width: float, offset: float = 0.0) -> RobotBody:
        """A rectangle ``length`` deep behind the bumper line, ``width`` across.

        Parameters
        ----------
        length, width : float
            Metres, > 0.
        offset : float, optional
            y of its middle in R, metres (default 0).

        Returns
        -------
        RobotBody
        """
        return cls("rectangle", length, width, offset)

    @classmethod
    def disc(cls, radius: float, offset: float = 0.0) -> RobotBody:
        """A disc of ``radius`` touching the bumper line from behind.

        Parameters
        ----------
        radius : float
            Metres, > 0.
        offset : float, optional
            y of its centre in R, metres (default 0).

        Returns
        -------
        RobotBody

        Raises
        ------
        ValueError
            For a radius that is not one finite number > 0.
        """
        r = as_float_array("radius", radius, lower=0.0, strict=True, meaning="metres")
        if r.ndim:
            raise ValueError(f"radius must be one number of metres, got {radius!r}")
        return cls("disc", 2.0 * float(r), 2.0 * float(r), offset)


class BoxExtent(NamedTuple):
    """The box rectangle in O and the bumper line, shape (B,) each."""

    x_lo: FloatArray
    x_hi: FloatArray
    y_lo: FloatArray
    y_hi: FloatArray
    bumper_x: FloatArray


def overlaps(body: RobotBody, box: BoxExtent, pose_R: FloatArray) -> np.ndarray:
    """Whether the box (relative pose ``pose_R``, (B, 3)) overlaps the body by > BODY_TOL."""
    x, y, th = pose_R[:, 0], pose_R[:, 1], pose_R[:, 2]
    cx_o, cy_o = 0.5 * (box.x_lo + box.x_hi), 0.5 * (box.y_lo + box.y_hi)
    hx_o, hy_o = 0.5 * (box.x_hi - box.x_lo), 0.5 * (box.y_hi - box.y_lo)
    if body.kind == "disc":
        r = 0.5 * body.length
        # the disc's centre in O, then its distance to the box rectangle
        px, py = rotate(-th, box.bumper_x - r - x, body.offset - y)
        dx = np.maximum(np.abs(px - cx_o) - hx_o, 0.0)
        dy = np.maximum(np.abs(py - cy_o) - hy_o, 0.0)
        return np.asarray(np.hypot(dx, dy) < r - BODY_TOL)
    # separating axes: R's x and y, O's x and y
    hx_b, hy_b = 0.5 * body.length, 0.5 * body.width
    bx, by = box.bumper_x - hx_b, np.full_like(x, body.offset)
    ox, oy = rotate(th, cx_o, cy_o)
    dx, dy = x + ox - bx, y + oy - by  # from the body's centre to the box's, in R
    c, s = np.abs(np.cos(th)), np.abs(np.sin(th))
    sep_rx = np.abs(dx) - (hx_b + c * hx_o + s * hy_o)
    sep_ry = np.abs(dy) - (hy_b + s * hx_o + c * hy_o)
    ux, uy = rotate(-th, dx, dy)  # the same in O
    sep_ox = np.abs(ux) - (hx_o + c * hx_b + s * hy_b)
    sep_oy = np.abs(uy) - (hy_o + s * hx_b + c * hy_b)
    return np.asarray(np.maximum.reduce([sep_rx, sep_ry, sep_ox, sep_oy]) < -BODY_TOL)
