"""The paper's cases, written once: its push, robots, boxes, start, goals and workspace.

What the paper's experiments use (the Husky with a flat 0.67 m bumper pushing a 0.32 x
0.48 m box at a friction angle of 12 degrees, from ``(-2, 1)`` facing +x to six goals
inside a motion-capture area; the Boxer and the larger 0.39 x 0.59 m box) is defined
here and nowhere else; the command line's defaults, the examples, the benchmarks and the
tests take it from here.

A :class:`Robot` is a differential-drive robot's rectangle and its flat bumper, in the
robot frame R (origin on the wheel axis, x forward): it makes the robot's
:attr:`~Robot.body` for the simulator, the :attr:`~Robot.footprint` the planner keeps
clear of obstacles and walls, and the :meth:`~Robot.push` of a box flush on its bumper.

Examples
--------
>>> from motioncone import compute_curvature_bounds
>>> round(float(compute_curvature_bounds(PAPER_PUSH).k_max), 5)
0.32206
>>> len(PAPER_GOALS), PAPER_START
(6, (-2.0, 1.0, 0.0))
>>> push = BOXER.push(*PAPER_LARGE_BOX)
>>> round(float(push.d_ro), 3), push.contact.round(3).tolist()
(0.57, [-0.275, 0.275])
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

from .push import PushConfiguration
from .sim.body import RobotBody

__all__ = [
    "BOXER",
    "HUSKY",
    "HUSKY_BODY",
    "MAX_BUMPER_OVERHANG",
    "PAPER_BOX",
    "PAPER_FRICTION_ANGLE",
    "PAPER_GOALS",
    "PAPER_LARGE_BOX",
    "PAPER_MU",
    "PAPER_PUSH",
    "PAPER_START",
    "PAPER_WORKSPACE",
    "ROBOTS",
    "Box",
    "Footprint",
    "Robot",
]

#: The friction cone's half-angle between bumper and box in the paper, degrees.
PAPER_FRICTION_ANGLE = 12.0
#: Its Coulomb coefficient, ``tan(12 deg)``.
PAPER_MU = math.tan(math.radians(PAPER_FRICTION_ANGLE))

#: How far the bumper may reach beyond each side of the robot's rectangle, as a fraction
#: of the robot's width: a bumper whose ends stick out further is refused.
MAX_BUMPER_OVERHANG = 0.5


class Box(NamedTuple):
    """A box's extent, metres: ``depth`` along the push (x of O), ``width`` across the face."""

    depth: float
    width: float


#: The paper's box (the one of :data:`PAPER_PUSH`): 0.32 m deep, 0.48 m wide.
PAPER_BOX = Box(0.32, 0.48)
#: The paper's larger box: 0.39 m deep, 0.59 m wide.
PAPER_LARGE_BOX = Box(0.39, 0.59)


class Footprint(NamedTuple):
    """A rectangle in the robot frame R, aligned with it: its centre and half sizes, metres."""

    x: float
    y: float
    half_length: float
    half_width: float


def _metres(name: str, value: Any, *, positive: bool = True) -> float:
    """A finite number of metres (> 0 if ``positive``), or a ValueError naming it."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number of metres, got {value!r}") from None
    if not math.isfinite(x) or (positive and x <= 0.0):
        raise ValueError(f"{name} must be a {'positive' if positive else 'finite'} number "
                         f"of metres, got {value!r}")
    return x


@dataclass(frozen=True)
class Robot:
    """A differential-drive robot with a flat bumper across its front.

    Lengths in metres, in the robot frame R (origin on the wheel axis, x forward, y to
    the left). The bumper is a segment on the line ``x = axle_to_bumper``; the robot's
    body is the rectangle behind it.

    Parameters
    ----------
    name : str
        What reports call it (e.g. ``"husky"``).
    length : float
        The robot's extent along x, > 0.
    width : float
        Its extent across (y), > 0.
    bumper_width : float
        The bumper's width, > 0; its ends may stick out beyond each side of the
        rectangle by at most :data:`MAX_BUMPER_OVERHANG` of ``width``.
    bumper_offset : float, optional
        y of the bumper's middle (default 0: centred).
    axle_to_bumper : float, optional
        x of the bumper line: how far ahead of the wheel axis it is, in
        ``(0, body_length)`` (default ``body_length / 2``: the axle in the middle).
    body_length : float, optional
        The depth of the body behind the bumper line (default ``length``; the Husky's
        includes its bumper plate).

    Raises
    ------
    ValueError
        For a size that is not a positive finite number, an axle outside the body, or a
        bumper wider than :data:`MAX_BUMPER_OVERHANG` allows; the message names the
        parameter.

    Examples
    --------
    >>> r = Robot("cart", 0.8, 0.5, bumper_width=0.5)
    >>> r.axle_to_bumper, r.footprint
    (0.4, Footprint(x=0.0, y=0.0, half_length=0.4, half_width=0.25))
    >>> Robot("cart", 0.8, 0.5, bumper_width=2.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: bumper_width = 2 with bumper_offset = 0 puts the bumper's ends at y = -1 .. 1 m, ...
    """

    name: str
    length: float
    width: float
    bumper_width: float
    bumper_offset: float = 0.0
    axle_to_bumper: float | None = None
    body_length: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        length = _metres("length", self.length)
        width = _metres("width", self.width)
        bw = _metres("bumper_width", self.bumper_width)
        off = _metres("bumper_offset", self.bumper_offset, positive=False)
        body = length if self.body_length is None else _metres("body_length", self.body_length)
        axle = 0.5 * body if self.axle_to_bumper is None else _metres(
            "axle_to_bumper", self.axle_to_bumper, positive=False)
        if not 0.0 < axle < body:
            raise ValueError(
                f"axle_to_bumper must put the bumper line ahead of the wheel axis and the "
                f"axis inside the body, 0 < axle_to_bumper < body_length = {body:g} m, got "
                f"{self.axle_to_bumper!r}")
        reach = (0.5 + MAX_BUMPER_OVERHANG) * width
        lo, hi = off - 0.5 * bw, off + 0.5 * bw
        if lo < -reach - 1e-12 or hi > reach + 1e-12:
            raise ValueError(
                f"bumper_width = {bw:g} with bumper_offset = {off:g} puts the bumper's ends "
                f"at y = {lo:g} .. {hi:g} m, beyond the robot's sides (+-{0.5 * width:g} m) "
                f"by more than MAX_BUMPER_OVERHANG = {MAX_BUMPER_OVERHANG:g} of its width "
                f"{width:g} m (at most y = {-reach:g} .. {reach:g} m)")
        for name, value in (("length", length), ("width", width), ("bumper_width", bw),
                            ("bumper_offset", off), ("axle_to_bumper", axle),
                            ("body_length", body)):
            object.__setattr__(self, name, value)

    @property
    def bumper(self) -> tuple[float, float]:
        """The bumper's extent ``(y_lo, y_hi)`` across R, metres."""
        return (self.bumper_offset - 0.5 * self.bumper_width,
                self.bumper_offset + 0.5 * self.bumper_width)

    @property
    def body(self) -> RobotBody:
        """The body behind the bumper line, as the simulator blocks the box with it."""
        assert self.body_length is not None  # set by __post_init__
        return RobotBody.rectangle(self.body_length, self.width)

    @property
    def footprint(self) -> Footprint:
        """The rectangle in R the robot covers: its body and its bumper.

        From ``body_length`` behind the bumper line to the line, across the body's width
        or the bumper's, whichever reaches further on each side.
        """
        assert self.body_length is not None and self.axle_to_bumper is not None
        lo, hi = self.bumper
        y_lo, y_hi = min(lo, -0.5 * self.width), max(hi, 0.5 * self.width)
        return Footprint(self.axle_to_bumper - 0.5 * self.body_length, 0.5 * (y_lo + y_hi),
                         0.5 * self.body_length, 0.5 * (y_hi - y_lo))

    @property
    def radius(self) -> float:
        """The radius of the smallest disc about R's origin holding the footprint, metres.

        How far the robot reaches when it turns on the spot.
        """
        x, y, hx, hy = self.footprint
        return math.hypot(abs(x) + hx, abs(y) + hy)

    def push(self, depth: float, width: float, mu: float = PAPER_MU, *, y_o: float = 0.0,
             limit_surface: Any = None) -> PushConfiguration:
        """The push of a box flush on this robot's bumper.

        Parameters
        ----------
        depth, width : float
            The box's extent along the push and across the pushed face, metres.
        mu : float, optional
            The bumper-box friction coefficient (default :data:`PAPER_MU`).
        y_o : float, optional
            y of the box's centre in R (default 0: centred on the wheel axis's line).
        limit_surface : optional
            As :class:`~motioncone.push.PushConfiguration` takes it.

        Returns
        -------
        PushConfiguration
            ``d_ro = axle_to_bumper + depth / 2``, the bumper :attr:`bumper`, the
            contact where it meets the face.

        Raises
        ------
        ValueError
            For a bad size or friction, or a box beside the bumper (no contact).

        Examples
        --------
        >>> p = HUSKY.push(0.32, 0.48)
        >>> float(p.d_ro), p.bumper.tolist() == list(PAPER_PUSH.bumper)
        (0.66, True)
        """
        assert self.axle_to_bumper is not None
        d = _metres("depth", depth)
        return PushConfiguration.from_bumper(
            mu, self.axle_to_bumper + 0.5 * d, depth=d, width=width,
            bumper_width=self.bumper_width, bumper_offset=self.bumper_offset, y_o=y_o,
            limit_surface=limit_surface)


#: The paper's Husky: a 0.97 x 0.67 m footprint (the paper's figure), its body 0.985 m
#: deep behind the bumper line (the chassis and the bumper plate, as the simulator has
#: always used it), a 0.67 m bumper 0.50 m ahead of the wheel axis (the paper's
#: d_ro = 0.66 m less half the 0.32 m box).
HUSKY = Robot("husky", 0.97, 0.67, bumper_width=0.67, axle_to_bumper=0.50, body_length=0.985)
#: The paper's Boxer: a 0.75 x 0.55 m footprint, a 0.55 m bumper across its front. The
#: paper does not give where its wheel axis is: assumed in the middle, 0.375 m behind the
#: bumper line.
BOXER = Robot("boxer", 0.75, 0.55, bumper_width=0.55, axle_to_bumper=0.375)
#: The presets by name (``motioncone push --robot husky|boxer``).
ROBOTS = {robot.name: robot for robot in (HUSKY, BOXER)}

#: The paper's push: friction angle 12 deg, the box's centre of friction d_ro = 0.66 m ahead
#: of the wheel axis, the 0.32 x 0.48 m box, a bumper as wide as the Husky (0.67 m):
#: ``HUSKY.push(*PAPER_BOX)``.
PAPER_PUSH = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48, bumper=(-0.335, 0.335))
#: The Husky's body behind the bumper line in the simulator (``HUSKY.body``): 0.985 m
#: deep, 0.67 m wide.
HUSKY_BODY = HUSKY.body
#: The robot's start in W, ``(x, y, theta)``: metres, radians (facing +x).
PAPER_START = (-2.0, 1.0, 0.0)
#: The six goals of the box's centre in W, metres (the paper's Fig. 6 and Table I).
PAPER_GOALS = ((2.0, 1.0), (2.0, 0.0), (2.0, -1.0), (0.0, 1.0), (0.0, 0.0), (0.0, -1.0))
#: The paper's workspace (its motion-capture area), ``(x_min, x_max, y_min, y_max)`` in W,
#: metres: the 4 m square about the start and the goals with a 1 m margin.
PAPER_WORKSPACE = (-3.0, 3.0, -3.0, 3.0)
