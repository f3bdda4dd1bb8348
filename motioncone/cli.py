"""Command-line interface: ``motioncone bounds`` and friends.

Exit codes: 0 success (an infeasible configuration is an answer, not an
error); 1 the output could not be written: the pipe closed early
(``motioncone bounds | true``; quietly) or stdout failed (a full disk: one line on stderr);
2 bad options, bad parameter values, a result floating point cannot represent,
or a bare ``motioncone`` (one line on stderr, printed before any result).
``motioncone push``: 0 delivered, 1 not delivered (the report, and one line on stderr
naming the reason with a hint), 2 as above; a closed pipe keeps the run's code
(:data:`PUSH_EXIT_CODES`).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NamedTuple, NoReturn

import numpy as np

from . import __version__
from ._checks import FloatArray
from ._terminal import ProgressBar, print_result
from .bounds import CurvatureBounds, compute_curvature_bounds
from .cases import (
    BOXER,
    HUSKY,
    PAPER_BOX,
    PAPER_FRICTION_ANGLE,
    PAPER_GOALS,
    PAPER_LARGE_BOX,
    PAPER_PUSH,
    PAPER_START,
    PAPER_WORKSPACE,
    ROBOTS,
    Robot,
)
from .closed_form import paper_curvature_bounds
from .limit_surface import EllipsoidalLimitSurface
from .push import PushConfiguration

__all__ = ["build_parser", "main"]

#: The bounds command's defaults: the paper's push (:data:`motioncone.cases.PAPER_PUSH`).
PAPER = {"friction_angle": PAPER_FRICTION_ANGLE, "d_ro": float(PAPER_PUSH.d_ro),
         "y_o": float(PAPER_PUSH.y_o), "depth": float(PAPER_PUSH.depth),
         "width": float(PAPER_PUSH.width)}


def _real(text: str) -> float:
    """An option's number; a finite-looking value too large for a float is an error."""
    value = float(text)  # argparse turns a ValueError into "invalid _real value"
    if math.isinf(value) and "inf" not in text.lower():
        raise argparse.ArgumentTypeError(f"{text[:20]}{'...' if len(text) > 20 else ''} is too "
                                         "large for a floating-point number")
    return value


_real.__name__ = "float"  # argparse names the type in "invalid float value: 'abc'"

#: NumPy's scalar reprs (``np.float64(0.16)``), which an error message shows as the number.
_NUMPY_REPR = re.compile(r"\bnp\.(?:float|int|uint|complex)\d*\(([^()]*)\)|\bnp\.(True|False)_")


def _plain(exc: BaseException | str) -> str:
    """An error's message for the terminal: numbers as numbers, not NumPy reprs."""
    return _NUMPY_REPR.sub(lambda m: m.group(1) or m.group(2), str(exc))


#: One vertex ``x,y`` of ``--centre-region`` (either may be negative).
_VERTEX = re.compile(r"^[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?,"
                     r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")


def _glue_vertices(argv: Sequence[str]) -> list[str]:
    """``--centre-region`` and the vertices after it as one token, negative ones included.

    argparse reads ``-0.05,0.05`` as an option; here the vertices that follow
    ``--centre-region`` (or ``--centre-region=X,Y``) become one ``--centre-region=...``
    token whose value :func:`_centre_region` splits again.
    """
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if token == "--":
            return out + list(argv[i:])
        name, eq, first = token.partition("=")
        if name != "--centre-region":
            out.append(token)
            i += 1
            continue
        values = [first] if eq else []
        i += 1
        while i < len(argv) and _VERTEX.match(argv[i]):
            values.append(argv[i])
            i += 1
        out.append(f"--centre-region={' '.join(values)}" if values else token)
    return out

#: What ``null`` means in ``--json`` output (RFC 8259 JSON has no infinity or NaN).
JSON_NULL = (
    "In --json output null stands for a number JSON cannot hold: an infinite bound (no limit "
    "on that side: k_min = -inf, k_max = +inf, a turning radius at k = 0) or an undefined one "
    "(NaN: no motion sticks, see 'feasible')."
)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser.

    Returns
    -------
    argparse.ArgumentParser
        Parser with the ``bounds``, ``push`` and ``validate`` subcommands.
    """
    parser = _Parser(
        prog="motioncone",
        description=(
            "Stable-pushing curvature bounds for a differential-drive robot with a flat "
            "bumper. SI units (metres, 1/m) except --friction-angle, in degrees."
        ),
        epilog="Exit codes: 0 success, 1 output pipe closed early (push: the box not "
               "delivered), 2 bad options or values (also a bare 'motioncone').",
    )
    parser.add_argument("--version", action="version", version=f"motioncone {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    b = sub.add_parser(
        "bounds",
        help="curvature bounds k'' <= omega/v <= k' (default: the paper's Husky case)",
        description=(
            "Compute k'' <= omega/v <= k' for stable pushing. With no options: the paper's "
            "Husky case (theta_mu = 12 deg, d_ro = 0.66 m, box 0.32 x 0.48 m, full-face "
            "contact)."
        ),
        epilog="Given the footprint (--depth, --width), the text leads with the safe bounds, "
               "those of the exact limit surface of a uniform load, the ellipsoid's beside "
               "them with the signed difference, marked unsafe where the ellipsoid admits "
               "curvatures beyond the exact bounds; --json keeps the chosen surface's "
               "bounds as k_min, k_max and both under 'models'. " + JSON_NULL
               + " Exit codes: 0 success (also when no motion sticks), 1 the output could "
               "not be written (the pipe closed early, or a full disk), 2 bad options or "
               "values, options that do "
               "not apply (--centre-region without --load unknown, --plot with it, a "
               "footprint or --plot with --closed-form-only), a result floating point cannot "
               "represent, or a --plot file that cannot be written.",
    )
    _add_push_parser(sub)
    from .validation.command import add_validate_parser  # mujoco is imported on use only

    add_validate_parser(sub)
    fr = b.add_mutually_exclusive_group()
    fr.add_argument("--mu", type=_real, help="pusher-object friction coefficient tan(theta_mu)")
    fr.add_argument(
        "--friction-angle",
        type=_real,
        metavar="DEG",
        help=f"friction cone half-angle in degrees (default {PAPER['friction_angle']})",
    )
    b.add_argument("--d-ro", type=_real, default=PAPER["d_ro"], metavar="M",
                   help="x of the object centre in the robot frame (default %(default)s)")
    b.add_argument("--y-o", type=_real, default=PAPER["y_o"], metavar="M",
                   help="y of the object centre in the robot frame (default %(default)s)")
    b.add_argument("--depth", type=_real, metavar="M",
                   help=f"object extent along the push (default {PAPER['depth']})")
    b.add_argument("--width", type=_real, metavar="M",
                   help=f"extent of the pushed face (default {PAPER['width']})")
    b.add_argument("--contact", type=_real, nargs=2, metavar=("Y1", "Y2"),
                   help="contact segment on the face in the object frame (default: whole face)")
    ls = b.add_mutually_exclusive_group()
    ls.add_argument("--limit-surface", choices=("ellipsoid", "exact"),
                    help="the box's limit surface for uniform pressure on the footprint "
                         "(default: the paper's ellipsoid)")
    ls.add_argument("--gamma", type=_real, metavar="1/M",
                    help="ellipsoid with this gamma instead of the footprint's")
    b.add_argument("--load", choices=("known", "unknown"), default="known",
                   help="known: the pressure is uniform on the footprint (default); unknown: "
                        "bounds that hold for every load distribution with its centre of "
                        "friction at the object centre (or in --centre-region)")
    b.add_argument("--centre-region", nargs="+", metavar="X,Y",
                   help="with --load unknown: the vertices x,y (footprint frame, metres; "
                        "negative ones too: --centre-region -0.05,-0.05 0.05,-0.05 0.05,0.05) "
                        "of the region the centre of friction lies in, or 'footprint' "
                        "(nothing known)")
    b.add_argument("--closed-form-only", action="store_true",
                   help="the paper's closed form only, of friction, d_ro and y_o (no footprint: "
                        "--depth, --width, --contact, --gamma, --limit-surface and --plot do "
                        "not apply)")
    b.add_argument("--json", action="store_true", help="print the result as JSON (null: see below)")
    b.add_argument("--plot", metavar="FILE",
                   help="also write the motion-cone construction figure (panels a-e) to FILE "
                        "(format from the extension: .png, .pdf, .svg); the construction "
                        "is the ellipsoid's, whatever --limit-surface says")
    return parser


#: ``motioncone push``'s exit codes.
PUSH_EXIT_CODES = (
    "Exit codes: 0 delivered (also when the box starts at its goal); 1 not delivered (no "
    "plan, or the run ended short of the goal: the report is printed and one line on "
    "stderr says why, with a hint); 2 bad options or values, options that do not apply "
    "to the chosen planner, a --plot, --save or --animate file that cannot be written "
    "(checked before the run; FFmpeg for an .mp4) or a missing extra (plan, mujoco, "
    "plot). A closed output pipe does not change the code."
)

#: What ``motioncone push --help`` ends with.
PUSH_EPILOG = (
    "Units: metres, seconds, radians (degrees with --degrees for the THETA of --start, "
    "--goal and --obstacle; --friction-angle, --true-friction-angle, --friction-range and "
    "the DEG of --pose-noise always in degrees). Poses are in the world frame W; a goal "
    "is the box's centre, with THETA the box's heading. The text report gives each number "
    "with its unit (3 significant figures); --json keeps SI units and full precision, "
    "null standing for a number JSON cannot hold (not a number: e.g. 'time' of a push "
    "not delivered). --save FILE writes the run's trajectory (.npz: every array; .csv: "
    "t, robot_x, robot_y, robot_theta, box_x, box_y, box_theta, v, omega, mode, contact, "
    "face, phase; headings continuous along the run, from the start's, not wrapped). "
    "The report: robot_distance is the robot's path length, "
    "box_distance_to_goal the box's distance from its goal at the end, robot_touched_box "
    "whether the robot's footprint touched the box while repositioning, faces_pushed the "
    "box's faces in the order pushed, max_slide the box's largest slide along the bumper. "
    + PUSH_EXIT_CODES
)

#: A slide of the box on the bumper, metres, that the not-delivered line mentions.
SLIDE_REPORTED = 1e-6

#: ``--goal-symmetry``'s choices and what each means to the planner.
GOAL_SYMMETRIES = {"none": None, "pi": "pi", "half_pi": "half_pi"}


class _PushHelp(argparse.HelpFormatter):
    """Help that shows an option's own usage string (``--goal X Y [THETA]``)."""

    def _format_args(self, action: argparse.Action, default_metavar: str) -> str:
        usage = getattr(action, "usage", None)
        return usage if usage else super()._format_args(action, default_metavar)


class _Numbers(argparse.Action):
    """A list of numbers, checked for its count when the options are read."""

    def __init__(self, *args: Any, usage: str = "", counts: tuple[int, ...] = (),
                 **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.usage, self.counts = usage, counts

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        if self.counts and len(values) not in self.counts:
            parser.error(f"argument {option_string}: expected {self.usage}, got "
                         f"{len(values)} numbers")
        if self.default is not None and isinstance(self.default, list):
            items = list(getattr(namespace, self.dest) or [])
            items.append(list(values))
            setattr(namespace, self.dest, items)
        else:
            setattr(namespace, self.dest, list(values))


def _robot(text: str) -> Robot:
    """``--robot``: a preset's name or ``LENGTH,WIDTH`` (metres)."""
    name = text.strip().lower()
    if name in ROBOTS:
        return ROBOTS[name]
    parts = name.split(",")
    try:
        length, width = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected {' or '.join(ROBOTS)} or LENGTH,WIDTH in metres, got {text!r}") from None
    try:  # a bumper as wide as the robot, the wheel axis in its middle
        return Robot(f"{length:g} x {width:g} m", length, width, bumper_width=width)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


_robot.__name__ = "robot"


def _add_push_parser(sub: Any) -> None:
    """``motioncone push``: a delivery of a box by a robot in closed loop with a plant."""
    from .planning.run import CONTROL_PERIOD

    p = sub.add_parser(
        "push",
        help="push a box to a goal without sliding it (extra: plan)",
        formatter_class=_PushHelp,
        description=(
            "Push a box (default: the paper's, 0.32 x 0.48 m at theta_mu = 12 deg) with a "
            "differential-drive robot and its flat bumper (default: the Husky, 0.67 m "
            "bumper) from --start to --goal, and report what the plant measured. By default "
            "a global plan of pushes from any face and repositionings round the box, inside "
            "--workspace and clear of the obstacles (the robot's footprint and the box as "
            "the rectangles they are), each push tracked by the paper's NMPC (the sticking "
            "constraint from the curvature bounds) at 20 Hz; --local: the paper's local "
            "NMPC alone, pulled by the goal."
        ),
        epilog=PUSH_EPILOG,
    )
    _add_push_geometry(p.add_argument_group("the push and the robot"))
    _add_push_scene(p.add_argument_group("the scene"))
    m = p.add_argument_group("the planner")
    m.add_argument("--local", action="store_true",
                   help="the paper's local NMPC alone, pulled by the goal (no global plan, "
                        "no repositioning, no workspace, no goal heading; a polygon is held "
                        "as its least-area enclosing ellipse)")
    m.add_argument("--duration", type=_real, metavar="S",
                   help="--local only: simulated seconds at most (default 30)")
    m.add_argument("--no-replan", action="store_true",
                   help="global plan only: do not plan again when the measured box leaves the "
                        "plan (by default it does, and the report counts the replans)")
    _add_push_world(p.add_argument_group("the real world"), CONTROL_PERIOD)
    o = p.add_argument_group("output")
    o.add_argument("--json", action="store_true", help="print the report as JSON")
    o.add_argument("--save", metavar="FILE",
                   help="write the run's trajectory to FILE, .npz or .csv (columns below)")
    o.add_argument("--plot", metavar="FILE",
                   help="draw the robot and box paths over time (pushes and repositionings), "
                        "the goal, the obstacles and the workspace to scale (PNG, PDF, SVG: by "
                        "the extension; extra: plot)")
    o.add_argument("--animate", metavar="FILE",
                   help="write the run in motion to FILE: .gif (Pillow, with matplotlib) or "
                        ".mp4 (FFmpeg on the PATH); at most 150 frames at 80 dpi, the robot, "
                        "bumper, box, contact, path, obstacles, workspace, time and slide "
                        "(extra: plot)")
    o.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="a progress bar on stderr (default: when stderr is a terminal)")


def _add_push_geometry(g: Any) -> None:
    """``motioncone push``'s box, friction and robot."""
    g.add_argument("--friction-angle", type=_real, metavar="DEG",
                   help="bumper-box friction cone half-angle, degrees, in [0, 90) (default "
                        f"{PAPER_FRICTION_ANGLE:g})")
    g.add_argument("--depth", type=_real, metavar="M",
                   help=f"the box's extent along the push, metres (default {PAPER_BOX.depth}; "
                        f"the paper's larger box: {PAPER_LARGE_BOX.depth})")
    g.add_argument("--width", type=_real, metavar="M",
                   help=f"the box's extent across the pushed face, metres (default "
                        f"{PAPER_BOX.width}; the larger box: {PAPER_LARGE_BOX.width})")
    g.add_argument("--d-ro", type=_real, metavar="M",
                   help="x of the box's centre ahead of the wheel axis, metres (default: the "
                        "box flush on the robot's bumper, the robot's axle-to-bumper distance "
                        "+ depth/2; given, it moves the bumper line to d_ro - depth/2)")
    g.add_argument("--bumper-width", type=_real, metavar="M",
                   help="the bumper's width, metres (default: the robot's)")
    g.add_argument("--bumper-offset", type=_real, metavar="M",
                   help="y of the bumper's middle in the robot frame, metres, left positive "
                        "(default: the robot's, 0)")
    g.add_argument("--robot", type=_robot, default=HUSKY, metavar="husky|boxer|LENGTH,WIDTH",
                   help=f"the robot: the Husky ({HUSKY.length:g} x {HUSKY.width:g} m, a "
                        f"{HUSKY.bumper_width:g} m bumper {HUSKY.axle_to_bumper:g} m ahead "
                        f"of the wheel axis; default), the Boxer ({BOXER.length:g} x "
                        f"{BOXER.width:g} m, a {BOXER.bumper_width:g} m bumper, the axis "
                        "assumed in its middle) or a rectangle LENGTH,WIDTH metres (a bumper "
                        "as wide, the axis in its middle)")


def _add_push_scene(s: Any) -> None:
    """``motioncone push``'s start, goal, obstacles and workspace."""
    s.add_argument("--start", type=_real, nargs=3, metavar=("X", "Y", "THETA"),
                   help="the robot's start pose in W: X, Y in metres, THETA in radians "
                        "(degrees with --degrees; default -2 1 0)")
    s.add_argument("--goal", type=_real, nargs="+", action=_Numbers, usage="X Y [THETA]",
                   counts=(2, 3),
                   help="the box's goal in W: its centre X, Y in metres, and optionally its "
                        "heading THETA in radians (degrees with --degrees; default 2 1, no "
                        "heading)")
    s.add_argument("--degrees", action="store_true",
                   help="every THETA (of --start, --goal, --obstacle) in degrees")
    s.add_argument("--plan-margin", type=_real, metavar="F",
                   help="global plan: plan with every face's curvature bounds shrunk by "
                        "this fraction of their half-width, track with the full bounds "
                        "(room for the tracker to correct; default 0.1; 0 plans at the "
                        "full bounds)")
    s.add_argument("--goal-symmetry", choices=tuple(GOAL_SYMMETRIES),
                   help="with a goal heading: the box's headings that count as the goal's: "
                        "none (the heading as given; the default), pi (modulo pi: opposite "
                        "faces alike) or half_pi (modulo pi/2: a square box)")
    s.add_argument("--obstacle", type=_real, nargs=5, action="append", default=[],
                   metavar=("X", "Y", "A", "B", "THETA"),
                   help="an elliptical obstacle: centre X, Y and semi-axes A, B in metres, "
                        "orientation THETA in radians (degrees with --degrees); repeatable")
    s.add_argument("--obstacle-polygon", type=_real, nargs="+", action=_Numbers, default=[],
                   usage="X1 Y1 X2 Y2 X3 Y3 ...",
                   help="a convex polygonal obstacle: its corners in W, metres, in either "
                        "order round it (clockwise ones are reversed); the NMPC holds it as "
                        "its least-area enclosing ellipse; repeatable")
    s.add_argument("--workspace", type=_real, nargs=4, metavar=("X0", "X1", "Y0", "Y1"),
                   help="global plan: the rectangle robot and box stay in, metres (default "
                        "the paper's, -3 3 -3 3)")


def _add_push_world(w: Any, period: float) -> None:
    """``motioncone push``'s plant, noises, true push and what is uncertain."""
    w.add_argument("--plant", choices=("sim", "mujoco", "drake"), default="sim",
                   help="what runs the robot and the box: the quasi-static simulator "
                        "(default), the MuJoCo engine (extra: mujoco) or Drake (extra: "
                        "drake)")
    w.add_argument("--pose-noise", type=_real, nargs=2, metavar=("M", "DEG"),
                   help="standard deviations of the measured robot and box poses: metres on "
                        "x and y, degrees on the heading")
    w.add_argument("--latency", type=_real, metavar="S",
                   help="seconds from a measurement to its command reaching the robot, a "
                        f"whole number of {period:g} s control periods (default 0)")
    w.add_argument("--actuation-noise", type=_real, metavar="F",
                   help="relative standard deviation of each command reaching the robot: v "
                        "and omega each scaled by 1 + N(0, F) (default 0)")
    w.add_argument("--seed", type=int, metavar="N",
                   help="the seed of the noises' generator (default 0)")
    w.add_argument("--true-friction-angle", type=_real, metavar="DEG",
                   help="the true bumper-box friction angle, degrees, in (0, 90) (default: "
                        "--friction-angle, what the planner assumes)")
    w.add_argument("--box-offset", type=_real, metavar="M",
                   help="the true box's offset along the bumper at the start, metres, left "
                        "positive (default 0: where the planner puts it)")
    w.add_argument("--friction-range", type=_real, nargs=2, metavar=("LO", "HI"),
                   help="the friction angle is only known to lie in [LO, HI] degrees: "
                        "bounds that stick over the whole range (robust bounds)")
    w.add_argument("--floor-friction", type=_real, metavar="MU",
                   help="the floor-box friction coefficient: bounds that stick at the speed "
                        "limit with the box's inertia (steady-turn bounds); also the engine's "
                        "floor with --plant mujoco or drake")
    w.add_argument("--speed", type=_real, metavar="M/S",
                   help="the robot's top speed while pushing (the NMPC's limit), m/s (default "
                        "0.5); with --floor-friction also the speed of the steady-turn bounds")



class _PushOptions(NamedTuple):
    """What ``motioncone push``'s options ask for: run_push's arguments, and the robot."""

    push: PushConfiguration
    start: tuple[float, float, float]
    goal: tuple[float, ...]
    keywords: dict[str, Any]
    robot: Robot


def _angle(value: float, degrees: bool, option: str = "THETA") -> float:
    """A THETA in radians; beyond +-2 pi without --degrees it was meant in degrees."""
    if not math.isfinite(value):
        raise ValueError(f"{option}'s THETA must be a finite angle, got {value:g}")
    if not degrees and abs(value) > 2 * math.pi:
        raise ValueError(f"{option}'s THETA is in radians, and {value:g} is more than a "
                         f"turn (2 pi = 6.283): give it in radians, or add --degrees")
    return math.radians(value) if degrees else value


def _polygon(numbers: list[float]) -> FloatArray:
    """``--obstacle-polygon``'s corners, counter-clockwise; a ValueError if not convex."""
    shown = " ".join(f"{x:g}" for x in numbers)
    if len(numbers) % 2 or len(numbers) < 6:
        raise ValueError(f"--obstacle-polygon takes the x y of 3 corners or more, got "
                         f"{len(numbers)} numbers: {shown}")
    v = np.asarray(numbers, float).reshape(-1, 2)
    x, y = v[:, 0], v[:, 1]
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    scale = max(float(np.ptp(v, axis=0).max()), 1e-300)
    if not abs(area) > 1e-12 * scale * scale:
        raise ValueError(f"--obstacle-polygon {shown}: the corners must make a convex "
                         "polygon, and these enclose no area")
    if area < 0:  # clockwise: the planner takes them counter-clockwise
        v = v[::-1].copy()
    edges = np.roll(v, -1, axis=0) - v
    nxt = np.roll(edges, -1, axis=0)
    cross = edges[:, 0] * nxt[:, 1] - edges[:, 1] * nxt[:, 0]
    turn = np.arctan2(cross, np.sum(edges * nxt, axis=1))
    if np.any(cross < -1e-9 * scale * scale) or abs(float(turn.sum()) - 2 * np.pi) > 1e-6:
        raise ValueError(f"--obstacle-polygon {shown}: the corners must make a convex polygon "
                         "(split a concave obstacle into convex ones)")
    return v


def _robot_and_push(args: argparse.Namespace) -> tuple[Robot, PushConfiguration, float]:
    """The robot with the options' bumper, the push of the box on it, and mu."""
    angle = PAPER_FRICTION_ANGLE if args.friction_angle is None else args.friction_angle
    if not 0.0 <= angle < 90.0:
        raise ValueError(f"--friction-angle must be in [0, 90) degrees, got {angle:g}")
    mu = math.tan(math.radians(angle))
    depth = PAPER_BOX.depth if args.depth is None else args.depth
    width = PAPER_BOX.width if args.width is None else args.width
    for option, value in (("--depth", depth), ("--width", width)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{option} must be a positive number of metres, got {value:g}")
    robot: Robot = args.robot
    changes: dict[str, Any] = {}
    if args.bumper_width is not None:
        changes["bumper_width"] = args.bumper_width
    if args.bumper_offset is not None:
        changes["bumper_offset"] = args.bumper_offset
    if args.d_ro is not None:
        line = args.d_ro - 0.5 * depth
        body = float(robot.body_length or robot.length)
        if not (math.isfinite(line) and 0.0 < line < body):
            where = ("behind the wheel axis" if line <= 0 else
                     f"beyond the robot's {body:g} m body")
            raise ValueError(
                f"--d-ro {args.d_ro:g} with --depth {depth:g} puts the box's face (the bumper "
                f"line) at x = {line:g} m, {where}: expected d_ro between "
                f"{0.5 * depth:g} and {body + 0.5 * depth:g} m")
        changes["axle_to_bumper"] = line
    if changes:
        try:
            robot = dataclasses.replace(robot, **changes)
        except ValueError as exc:
            given = ", ".join(f"--{k.replace('_', '-')} {v:g}" for k, v in changes.items()
                              if k != "axle_to_bumper")
            raise ValueError(f"{given or '--d-ro'}: {exc}") from None
    try:
        push = robot.push(depth, width, mu)
    except ValueError as exc:
        raise ValueError(f"the box {depth:g} x {width:g} m on the {robot.name}'s bumper: "
                         f"{exc}") from None
    return robot, push, mu


def _push_options(args: argparse.Namespace) -> _PushOptions:
    """Check ``motioncone push``'s options; a ValueError (one line) names the bad one."""
    global_plan = not args.local
    if global_plan and args.duration is not None:
        raise ValueError("--duration applies to --local only: a global plan's push phases "
                         "take their path's length at the tracker's speed plus 5 s")
    if args.local:
        for option, given in (("--workspace", args.workspace is not None),
                              ("a goal heading (--goal X Y THETA)",
                               args.goal is not None and len(args.goal) == 3)):
            if given:
                raise ValueError(f"{option} needs the global planner: the local NMPC does not "
                                 "honour it (drop --local)")
    if args.goal_symmetry is not None and (args.goal is None or len(args.goal) != 3):
        raise ValueError("--goal-symmetry needs a goal heading: --goal X Y THETA")
    if args.seed is not None and args.pose_noise is None and args.actuation_noise is None:
        raise ValueError("--seed seeds the noises: give --pose-noise M DEG or "
                         "--actuation-noise F too")
    if args.local and args.no_replan:
        raise ValueError("--no-replan needs the global planner: the local NMPC has no plan "
                         "to make again (drop --local)")
    robot, push, mu = _robot_and_push(args)
    deg = args.degrees
    sx, sy, st = PAPER_START if args.start is None else args.start
    start = (sx, sy, _angle(st, deg, "--start"))
    goal: tuple[float, ...] = tuple(PAPER_GOALS[0]) if args.goal is None else tuple(args.goal)
    if len(goal) == 3:
        goal = (goal[0], goal[1], _angle(goal[2], deg, "--goal"))
    for row in args.obstacle:
        if not all(map(math.isfinite, row)) or min(row[2], row[3]) <= 0.0:
            raise ValueError(f"--obstacle {' '.join(f'{v:g}' for v in row)}: expected X Y A B "
                             "THETA, finite, with semi-axes A and B > 0 metres")
    obstacles: list[Any] = [(x, y, a, b, _angle(th, deg, "--obstacle"))
                            for x, y, a, b, th in args.obstacle]
    obstacles += [_polygon(v) for v in args.obstacle_polygon]
    kw: dict[str, Any] = {"obstacles": obstacles, "planner": "local" if args.local else "global"}
    if args.duration is not None:
        kw["duration"] = args.duration
    if args.workspace is not None:
        x0, x1, y0, y1 = args.workspace
        if not (all(map(math.isfinite, args.workspace)) and x0 < x1 and y0 < y1):
            raise ValueError(f"--workspace {x0:g} {x1:g} {y0:g} {y1:g}: expected X0 X1 Y0 Y1, "
                             "finite, with X0 < X1 and Y0 < Y1")
        kw["workspace"] = tuple(args.workspace)
    if robot != HUSKY:
        kw["robot"] = robot
    if args.goal_symmetry is not None:
        kw["goal_symmetry"] = GOAL_SYMMETRIES[args.goal_symmetry]
    if args.no_replan:
        kw["replan"] = False
    if args.plan_margin is not None:
        if args.local:
            raise ValueError("--plan-margin needs the global planner: the local NMPC has no "
                             "plan (drop --local)")
        if not (math.isfinite(args.plan_margin) and 0.0 <= args.plan_margin < 1.0):
            raise ValueError(f"--plan-margin must be a fraction in [0, 1), got "
                             f"{args.plan_margin:g}")
        kw["plan_margin"] = args.plan_margin
    kw.update(_real_world(args))
    return _PushOptions(push, start, goal, kw, robot)


def _real_world(args: argparse.Namespace) -> dict[str, Any]:
    """run_push's keywords of the real world's options (only those given)."""
    kw: dict[str, Any] = {}
    if args.plant != "sim":
        kw["plant"] = args.plant
    if args.speed is not None:
        if not (math.isfinite(args.speed) and args.speed > 0):
            raise ValueError(f"--speed must be a positive number of m/s, got {args.speed:g}")
        kw["speed"] = args.speed
    if args.floor_friction is not None:
        if not (math.isfinite(args.floor_friction) and args.floor_friction > 0):
            raise ValueError(f"--floor-friction must be a friction coefficient > 0, got "
                             f"{args.floor_friction:g}")
        kw["floor_friction"] = args.floor_friction
    if args.friction_range is not None:
        lo, hi = args.friction_range
        if not 0.0 < lo <= hi < 90.0:
            raise ValueError(f"--friction-range must be LO <= HI in (0, 90) degrees, got "
                             f"{lo:g} {hi:g}")
        kw["friction_range"] = (math.radians(lo), math.radians(hi))
    if args.pose_noise is not None or args.latency is not None \
            or args.actuation_noise is not None:
        m, deg = (0.0, 0.0) if args.pose_noise is None else args.pose_noise
        if not (m >= 0 and deg >= 0 and math.isfinite(m) and math.isfinite(deg)):
            raise ValueError(f"--pose-noise takes standard deviations >= 0, metres and "
                             f"degrees, got {m:g} {deg:g}")
        from .planning.run import CONTROL_PERIOD

        latency = 0.0 if args.latency is None else args.latency
        periods = latency / CONTROL_PERIOD
        if not (math.isfinite(periods) and periods >= 0
                and abs(periods - round(periods)) <= 1e-6):
            raise ValueError(f"--latency must be a whole number of {CONTROL_PERIOD:g} s "
                             f"control periods >= 0, got {latency:g} s")
        act = 0.0 if args.actuation_noise is None else args.actuation_noise
        if not (math.isfinite(act) and act >= 0):
            raise ValueError(f"--actuation-noise must be a relative standard deviation >= 0, "
                             f"got {act:g}")
        from .planning.plants import Noise

        kw["noise"] = Noise(pose=(m, math.radians(deg)), latency=round(periods),
                            actuation=act)
        if args.seed is not None:
            kw["seed"] = args.seed
    if args.true_friction_angle is not None or args.box_offset is not None:
        true = args.true_friction_angle
        if true is not None and not 0.0 < true < 90.0:
            raise ValueError(f"--true-friction-angle must be in (0, 90) degrees, got {true:g}")
        offset = 0.0 if args.box_offset is None else args.box_offset
        if not math.isfinite(offset):
            raise ValueError(f"--box-offset must be a number of metres, got {offset:g}")
        from .planning.plants import TruePush

        kw["true_push"] = TruePush(friction_angle=None if true is None
                                   else math.radians(true), box_offset=offset)
    return kw


def _show_workspace(ws: Any) -> str:
    return " ".join(f"{float(v):g}" for v in ws)


def _why_not_delivered(run: Any, options: _PushOptions) -> str:
    """The one stderr line of a push that was not delivered: the reason and a hint."""
    report, status = run.report, str(run.status)
    ws = _show_workspace(options.keywords.get("workspace", PAPER_WORKSPACE))
    goal = " ".join(f"{v:g}" for v in options.goal)
    reasons = {
        "no_plan_at_resolution": f"no plan inside the workspace {ws} at the planner's "
                                 "resolution: try --workspace, another --start or fewer "
                                 "obstacles",
        "expansion_limit": "the planner stopped at its expansion limit without a plan: try "
                           "another --start or a nearer --goal",
        "start_in_collision": "the robot or the box at the start overlaps an obstacle: move "
                              "--start or the obstacle",
        "goal_in_collision": f"the box at its goal {goal} overlaps an obstacle: move --goal "
                             "or the obstacle",
        "start_outside_workspace": f"the robot or the box at the start is not inside the "
                                   f"workspace {ws}: try --workspace or another --start",
        "goal_outside_workspace": f"the box at its goal {goal} is not inside the workspace "
                                  f"{ws}: try --workspace",
        "unsteerable": "the push sticks on no curvature on one side of straight (bounds "
                       f"{_bounds_text(report.get('bounds'))}): nothing can steer the box; "
                       "try more --friction-angle or a wider contact",
    }
    if status in reasons:
        return reasons[status]
    from .planning.run import TOLERANCE

    left = report.get("final_distance")
    where = (f"the box ended {_sig(left)} m from its goal (delivered within "
             f"{TOLERANCE:g} m)" if isinstance(left, float) and math.isfinite(left)
             else f"status {status}")
    heading = report.get("goal_heading_error")
    if isinstance(heading, float) and math.isfinite(heading) and len(options.goal) == 3:
        where += f", its heading {_sig(math.degrees(heading))} deg off"
    slide = report.get("max_slide")
    slid = isinstance(slide, float) and slide > SLIDE_REPORTED
    if slid:
        where += f" after sliding {_sig(slide)} m on the bumper"
    if slid:
        hint = "try --friction-range LO HI (bounds robust to the friction) or a lower --speed"
    elif options.keywords.get("planner") == "local":
        hint = "try a longer --duration or the global planner (drop --local)"
    else:
        hint = "see the report, or draw the run with --plot FILE"
    return f"not delivered: {where}: {hint}"


def _bounds_text(bounds: Any) -> str:
    """A report's ``bounds`` as ``k_min .. k_max 1/m``."""
    if not isinstance(bounds, dict):
        return "n/a"
    return f"{_sig(float(bounds['k_min']))} .. {_sig(float(bounds['k_max']))} 1/m"


def _sig(x: float, digits: int = 3) -> str:
    """``x`` to ``digits`` significant figures, never ``-0``."""
    return f"{x + 0.0:.{digits}g}"


#: The push report's keys that ``motioncone push`` names more explicitly (text and JSON):
#: ``PushRun.report``'s key -> the command's.
REPORT_NAMES = {
    "distance": "robot_distance",
    "final_distance": "box_distance_to_goal",
    "touched_box": "robot_touched_box",
    "faces": "faces_pushed",
}

#: The unit of each number of the push report, as the text report prints it (the JSON
#: keeps SI units: seconds, metres, radians, 1/m).
REPORT_UNITS = {
    "time": "s", "distance": "m", "robot_distance": "m", "final_distance": "m",
    "box_distance_to_goal": "m", "max_constraint_violation": "rad/s", "max_slide": "m",
    "solve_time_median": "s", "planning_time": "s", "goal_heading_error": "rad",
    "k_min": "1/m", "k_max": "1/m", "length": "m", "width": "m", "bumper_width": "m",
    "bumper_offset": "m", "axle_to_bumper": "m", "body_length": "m", "depth": "m",
    "plan_margin": "of each face's half-width",
}
#: Report keys that count things (printed as integers, no unit).
REPORT_COUNTS = {"solver_failures", "repositionings", "repositionings_not_replanned",
                 "replans", "faces_pushed", "pushes_carried_on",
                 "phases_path_tracked"}
#: Below this a length (metres) or a rate is floating-point rounding: printed as 0.
ROUNDING = 1e-12


def _value_text(key: str, value: Any) -> str:
    """One value of the report for the text table: a number with its unit."""
    if isinstance(value, dict):
        return ", ".join(f"{k} = {_value_text(k, v)}" for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return ", ".join(_value_text(key, v) for v in value) if value else "none"
    if value is None:
        return "n/a"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, str):
        return value
    if isinstance(value, (int, np.integer)) or key in REPORT_COUNTS:
        return f"{int(value)}" if math.isfinite(float(value)) else "n/a"
    x = float(value)
    if math.isnan(x):
        return "n/a"
    unit = REPORT_UNITS.get(key, "")
    if unit in ("m", "rad/s") and abs(x) < ROUNDING:
        return f"0 {unit}"
    if unit == "s" and 0 < abs(x) < 1:
        return f"{_sig(1000 * x)} ms"
    if unit == "rad":
        return f"{_sig(x)} rad ({_sig(math.degrees(x))} deg)"
    return f"{_sig(x)} {unit}".rstrip()


def _named(report: dict[str, Any]) -> dict[str, Any]:
    """The report under the command's names (:data:`REPORT_NAMES`), in its order."""
    return {REPORT_NAMES.get(k, k): v for k, v in report.items()}


def _push_text(report: dict[str, Any]) -> str:
    """The text report: one row per key, its value with its unit."""
    width = max(map(len, report))  # the longest key sets the column
    return "\n".join(f"{k:{width}s}  {_value_text(k, v)}" for k, v in report.items())


def _push_main(args: argparse.Namespace) -> int:
    """Run ``motioncone push``, print its report (text or JSON); the exit code."""
    try:
        options = _push_options(args)
    except (ValueError, ImportError) as exc:
        print(f"motioncone: error: {_plain(exc)}", file=sys.stderr)
        return 2
    for option, path, types in (("--plot", args.plot, PLOT_TYPES),
                                ("--save", args.save, SAVE_TYPES),
                                ("--animate", args.animate, ANIMATION_TYPES)):
        problem = _unwritable(path, types) if path is not None else ""
        if not problem and option == "--animate" and path:
            problem = _no_writer(path)
        if problem:  # before a long run: a file that cannot be written is an error now
            print(f"motioncone: error: cannot write {option} {path}: {problem}",
                  file=sys.stderr)
            return 2
    show = sys.stderr.isatty() if args.progress is None else args.progress
    bar = _PushProgress(sys.stderr) if show else None
    try:
        from .planning.run import run_push

        run = run_push(options.push, options.start, options.goal, **options.keywords,
                       progress=bar)
    except (ValueError, ImportError) as exc:
        if bar is not None:
            bar.close()
        print(f"motioncone: error: {_plain(exc)}", file=sys.stderr)
        return 2
    if bar is not None:
        bar.close()
    for option, path, write in (("--save", args.save, _save_run),
                                ("--plot", args.plot, _plot_run),
                                ("--animate", args.animate, _animate_run)):
        if path:
            try:
                write(run, path, options)
            except (OSError, ValueError, ImportError, RuntimeError) as exc:
                print(f"motioncone: error: cannot write {option} {path}: {_plain(exc)}",
                      file=sys.stderr)
                return 2
    report = _named(run.report)
    if args.json:
        text = json.dumps(_jsonable(report), indent=2)
    else:
        text = _push_text(report)
        text += "".join(f"\nwrote {path}" for path in (args.save, args.plot, args.animate)
                        if path)
    code = 0 if run.success else 1
    if code:
        print(f"motioncone: {_why_not_delivered(run, options)}", file=sys.stderr)
    print_result(text)  # a closed pipe: quietly, the run's code
    return code


def _save_run(run: Any, path: str, options: _PushOptions) -> None:
    """``--save``: the run's trajectory (:meth:`PushRun.save` where there is one)."""
    save = getattr(run, "save", None) or run.trajectory.save
    save(path)


def _plot_run(run: Any, path: str, options: _PushOptions) -> None:
    """``--plot``: the run to scale, with the robot's body."""
    from .plot import plot_push_run, plt

    plt.switch_backend("Agg")
    robot = options.robot
    fig: Any = plot_push_run(run, robot_length=float(robot.body_length or robot.length),
                             robot_width=robot.width).figure
    fig.savefig(path, dpi=110)


def _animate_run(run: Any, path: str, options: _PushOptions) -> None:
    """``--animate``: the run in motion (:func:`motioncone.animation.animate_push_run`)."""
    from .animation import animate_push_run
    from .plot import plt

    plt.switch_backend("Agg")
    robot = options.robot
    anim = animate_push_run(run, path, robot_length=float(robot.body_length or robot.length),
                            robot_width=robot.width)
    plt.close(anim.figure)


def _no_writer(path: str) -> str:
    """Why an animation cannot be written to ``path`` (no matplotlib, no FFmpeg), or ''."""
    try:
        from .animation import writer_for

        writer_for(path)
    except (ImportError, ValueError, RuntimeError) as exc:
        return str(exc)
    return ""


def _json_number(x: float) -> float | None:
    """A number for RFC 8259 JSON: +-inf and NaN as ``null`` (see :data:`JSON_NULL`)."""
    return None if not math.isfinite(x) else x + 0.0  # + 0.0: no -0


def _friction(args: argparse.Namespace) -> float:
    if args.mu is not None:
        return float(args.mu)
    angle = PAPER["friction_angle"] if args.friction_angle is None else args.friction_angle
    if not (0.0 <= angle < 90.0):
        raise ValueError(f"--friction-angle must be in [0, 90) degrees, got {angle!r}")
    return float(np.tan(np.radians(angle)))


def _push(args: argparse.Namespace, mu: float) -> PushConfiguration:
    """The push the options describe (validated: a bad value is a ValueError)."""
    if args.closed_form_only:
        return PushConfiguration(mu, args.d_ro, args.y_o)
    surface: Any = None
    if args.gamma is not None:
        surface = EllipsoidalLimitSurface(args.gamma)
    elif args.limit_surface == "exact":
        surface = "exact"
    contact = None if args.contact is None else tuple(args.contact)
    return PushConfiguration(mu, args.d_ro, args.y_o, args.depth, args.width, contact, surface)


def _represented(compute: Any, *values: Any) -> Any:
    """``compute(*values)`` with numpy's RuntimeWarnings turned into a clear ValueError."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            return compute(*values)
        except RuntimeWarning as exc:
            raise ValueError(
                f"the result cannot be represented in floating point at these scales ({exc}); "
                "give lengths in metres of ordinary size"
            ) from None


def _unknown_load_bounds(push: PushConfiguration, args: argparse.Namespace) -> CurvatureBounds:
    """``--load unknown``: bounds for every load distribution (:mod:`motioncone.loads`)."""
    from .loads import compute_unknown_load_bounds

    return compute_unknown_load_bounds(push, centre_region=_centre_region(args.centre_region))


def _centre_region(given: list[str] | None) -> Any:
    """``--centre-region``'s vertices (or ``"footprint"``, or None when not given)."""
    if given is None:
        return None
    tokens = " ".join(given).split()
    if tokens == ["footprint"]:
        return "footprint"
    try:
        region = [tuple(float(v) for v in t.split(",")) for t in tokens]
    except ValueError:
        region = []
    if not region or any(len(v) != 2 for v in region):
        raise ValueError("--centre-region takes vertices X,Y in metres (or 'footprint'), got "
                         f"{' '.join(tokens)!r}")
    return region


def _footprint_defaults(args: argparse.Namespace) -> dict[str, bool]:
    """Which footprint options were given; the others set to their defaults in ``args``.

    Called once, on the parsed arguments (the parser leaves these None when not given).
    """
    given = {"--depth": args.depth is not None, "--width": args.width is not None,
             "--limit-surface": args.limit_surface is not None}
    args.depth = PAPER["depth"] if args.depth is None else args.depth
    args.width = PAPER["width"] if args.width is None else args.width
    args.limit_surface = args.limit_surface or "ellipsoid"
    return given


def _bounds_options(args: argparse.Namespace, given_footprint: dict[str, bool]) -> None:
    """Options that do not apply to the others given: a ValueError naming them.

    An option counts as given when it is on the command line, even at its default value
    (``given_footprint``: :func:`_footprint_defaults`).
    """
    if args.centre_region is not None and args.load != "unknown":
        raise ValueError("--centre-region bounds the centre of friction of an unknown load: "
                         "give --load unknown too")
    if args.plot and args.load == "unknown":
        raise ValueError("--plot draws the ellipsoid's construction of a uniform load, not "
                         "the bounds of every load: drop --plot or --load unknown")
    if args.load == "unknown" and (args.closed_form_only or args.gamma is not None
                                   or given_footprint["--limit-surface"]):
        raise ValueError("--load unknown needs the footprint and sets the limit surface "
                         "itself: drop --closed-form-only, --gamma and --limit-surface")
    if args.closed_form_only:
        given = [o for o, v in (("--depth", given_footprint["--depth"]),
                                ("--width", given_footprint["--width"]),
                                ("--contact", args.contact is not None),
                                ("--gamma", args.gamma is not None),
                                ("--limit-surface", given_footprint["--limit-surface"]),
                                ("--plot", bool(args.plot))) if v]
        if given:
            raise ValueError(f"--closed-form-only takes no footprint: drop {', '.join(given)}")


def _bounds_report(args: argparse.Namespace, given: dict[str, bool]) -> dict[str, Any]:
    _bounds_options(args, given)
    mu = _friction(args)
    push: PushConfiguration = _represented(_push, args, mu)
    if args.load == "unknown":
        b: CurvatureBounds = _represented(_unknown_load_bounds, push, args)
    else:
        b = _represented(compute_curvature_bounds, push)
    paper = _represented(paper_curvature_bounds, mu, args.d_ro, args.y_o)
    k_min, k_max = float(b.k_min) + 0.0, float(b.k_max) + 0.0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # 1/k of k ~ 0: inf
        r_max, r_min = (float(np.divide(1.0, k)) for k in (k_max, k_min))
    half = float(b.closed_form_half_span)
    checked = not args.closed_form_only
    return {
        "mu": mu,
        "friction_angle_deg": float(f"{math.degrees(math.atan(mu)):.12g}"),  # from mu
        "d_ro": args.d_ro,
        "y_o": args.y_o,
        "depth": args.depth if checked else None,
        "width": args.width if checked else None,
        "contact": [float(y) for y in push.contact] if checked else None,
        "limit_surface": (("any load distribution" + (" (centre of friction in a region)"
                                                       if args.centre_region else
                                                       " (centre of friction at O)"))
                          if args.load == "unknown" else
                          f"ellipsoid, gamma = {args.gamma}" if args.gamma is not None
                          else args.limit_surface) if checked else None,
        "k_min": k_min,
        "k_max": k_max,
        "feasible": bool(b.feasible),
        "regime": str(b.regime),
        "k_min_limit": str(b.k_min_limit),
        "k_max_limit": str(b.k_max_limit),
        "turning_radius_at_k_max": r_max,
        "turning_radius_at_k_min": r_min,
        "paper_k_min": float(paper[0]) + 0.0,
        "paper_k_max": float(paper[1]) + 0.0,
        "closed_form_half_span": half,
        "closed_form_contact_length": 2 * half,
        "load": args.load,
        "models": _both_models(push, b, args) if checked and args.load == "known" else None,
    }


#: Relative to the exact interval's size (``|k_max| + |k_min|``): below this a bound is
#: read as 0 for the per-cent difference, and the ellipsoid's excess over the exact
#: bounds as none (the inward rounding of the bounds is an ulp or so).
MODEL_RTOL = 1e-9


def _model_bounds(b: CurvatureBounds) -> dict[str, Any]:
    return {"k_min": float(b.k_min) + 0.0, "k_max": float(b.k_max) + 0.0,
            "feasible": bool(b.feasible), "regime": str(b.regime),
            "k_min_limit": str(b.k_min_limit), "k_max_limit": str(b.k_max_limit)}


def _both_models(push: PushConfiguration, b: CurvatureBounds,
                 args: argparse.Namespace) -> dict[str, Any]:
    """The bounds under the ellipsoid and under the exact surface of the footprint.

    ``ellipsoid_vs_exact``: ``ellipsoid / exact - 1`` of each bound, in per cent (None
    where either is infinite, zero or NaN); ``ellipsoid_unsafe``: whether the ellipsoid
    admits a curvature at which, under the exact surface, the contact slides.
    """
    fields = dict(mu=push.mu, d_ro=push.d_ro, y_o=push.y_o, depth=push.depth,
                  width=push.width, contact=push.contact)
    if args.limit_surface == "exact":
        exact, ell = b, _represented(lambda: compute_curvature_bounds(
            **fields, limit_surface=None if args.gamma is None else push.limit_surface))
    else:
        ell = b
        exact = _represented(lambda: compute_curvature_bounds(**fields, limit_surface="exact"))
    e, x = _model_bounds(ell), _model_bounds(exact)
    size = abs(x["k_max"]) + abs(x["k_min"])
    tol = MODEL_RTOL * size if math.isfinite(size) else 0.0
    diff = {}
    for k in ("k_min", "k_max"):
        ok = math.isfinite(e[k]) and math.isfinite(x[k]) and abs(x[k]) > tol
        diff[k] = 100.0 * (e[k] / x[k] - 1.0) if ok else None
    unsafe = e["feasible"] and (not x["feasible"] or e["k_max"] > x["k_max"] + tol
                                or e["k_min"] < x["k_min"] - tol)
    return {"ellipsoid": e, "exact": x, "ellipsoid_vs_exact_percent": diff,
            "ellipsoid_unsafe": bool(unsafe)}


def _num(x: float | None, unit: str = "", digits: int = 5) -> str:
    """A number for the table: ``n/a`` for NaN, never ``-0``."""
    if x is None:
        return "-"
    if math.isnan(x):
        return "n/a"
    return f"{x + 0.0:.{digits}g}{unit}"


def _table(r: dict[str, Any]) -> str:
    """The text report: the safe bounds first (the exact surface, given a footprint)."""
    rows = [
        ("friction", f"mu = {_num(r['mu'])} (theta_mu = {_num(r['friction_angle_deg'], '', 4)} "
                     "deg)"),
        ("object centre in R", f"d_ro = {_num(r['d_ro'], ' m')}, y_o = {_num(r['y_o'], ' m')}"),
    ]
    models = r.get("models")
    if r["depth"] is not None:
        y1, y2 = r["contact"]
        rows += [
            ("object", f"depth = {_num(r['depth'], ' m')}, width = {_num(r['width'], ' m')}"),
            ("contact", f"y in [{_num(y1, ' m')}, {_num(y2, ' m')}] (length "
                        f"{_num(y2 - y1, ' m')})"),
        ]
    lead = r
    if models is not None:
        lead = models["exact"]
        rows.append(("limit surface", "exact, of uniform pressure on the footprint (the safe "
                                      "bounds)"))
    elif r["depth"] is not None:
        rows.append(("limit surface", str(r["limit_surface"])))
    rows += [
        ("k' (k_max)", _num(lead["k_max"], " 1/m") + f"   [{lead['k_max_limit']}]"),
        ("k'' (k_min)", _num(lead["k_min"], " 1/m") + f"   [{lead['k_min_limit']}]"),
    ]
    with np.errstate(divide="ignore", over="ignore"):  # 1/k of k ~ 0: inf
        radii = [float(np.divide(1.0, lead[k])) for k in ("k_max", "k_min")]
    rows += [
        ("turning radius 1/k', 1/k''", f"{_num(radii[0], ' m')}, {_num(radii[1], ' m')}"),
        ("feasible", "yes" if lead["feasible"] else "no: no motion keeps the contact stuck"),
        ("regime", lead["regime"]),
    ]
    if models is not None:
        rows += _model_rows(models, r["limit_surface"])
    rows.append(("paper's closed form", f"k' = {_num(r['paper_k_max'], ' 1/m')}, k'' = "
                                        f"{_num(r['paper_k_min'], ' 1/m')}"))
    half = r["closed_form_half_span"]
    if r["depth"] is not None and not math.isnan(half):
        rows.append(("contact the closed form needs",
                     f"y in [{_num(-half, ' m', 4)}, {_num(half, ' m', 4)}] "
                     f"(length {_num(r['closed_form_contact_length'], ' m', 4)})"))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


def _model_rows(models: dict[str, Any], surface: Any) -> list[tuple[str, str]]:
    """The paper's ellipsoid beside the exact bounds: its values and signed differences."""
    e, x = models["ellipsoid"], models["exact"]
    label = (str(surface).replace("ellipsoid, gamma = ", "ellipsoid (gamma = ") + " 1/m)"
             if str(surface).startswith("ellipsoid, gamma") else "paper's ellipsoid")
    rows = []
    for key, sym, unsafe_sign in (("k_max", "k'", 1.0), ("k_min", "k''", -1.0)):
        text = _num(e[key], " 1/m")
        if math.isfinite(e[key]) and math.isfinite(x[key]):
            delta = e[key] - x[key] + 0.0
            side = ("beyond the exact bound, unsafe" if unsafe_sign * delta > 0
                    else "inside the exact bound" if delta else "the exact bound")
            pct = f", {100 * delta / abs(x[key]):+.2f} %" if x[key] else ""
            text += f"   ({delta:+#.2g} 1/m{pct}: {side})" if delta else f"   ({side})"
        rows.append((f"{sym}, {label}", text))
    if models["ellipsoid_unsafe"]:
        rows.append(("note", "the ellipsoid admits curvatures at which the exact surface "
                             "slides: the exact bounds above are the safe ones"))
    return rows


def _jsonable(v: Any) -> Any:
    """Floats as RFC 8259 numbers (:func:`_json_number`), also inside nested results."""
    if isinstance(v, float):
        return _json_number(v)
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    return v


def _render(args: argparse.Namespace, report: dict[str, Any]) -> str:
    if args.json:
        return json.dumps(_jsonable(report), indent=2)
    return _table(report) + (f"\nwrote {args.plot}" if args.plot else "")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit code.
    """
    parser = build_parser()
    args = parser.parse_args(_glue_vertices(sys.argv[1:] if argv is None else argv))
    if args.command is None:
        parser.print_usage(sys.stderr)
        print("motioncone: error: a command is required (try 'motioncone bounds')",
              file=sys.stderr)
        return 2
    if args.command == "push":
        return _push_main(args)
    if args.command == "validate":
        from .validation.command import validate_main

        return validate_main(args)
    given = _footprint_defaults(args)  # before anything reads depth, width, surface
    if args.plot is not None and (problem := _unwritable(args.plot)):
        print(f"motioncone: error: cannot write --plot {args.plot}: {problem}",
              file=sys.stderr)
        return 2
    try:
        report = _bounds_report(args, given)
    except ValueError as exc:
        print(f"motioncone: error: {_as_options(_plain(exc))}", file=sys.stderr)
        return 2
    if args.plot:  # before anything is printed: an error leaves stdout empty
        try:
            _write_plot(args, report)
        except (OSError, ValueError, ImportError) as exc:  # ImportError: no plot extra
            print(f"motioncone: error: cannot write --plot {args.plot}: {_plain(exc)}",
                  file=sys.stderr)
            return 2
    return print_result(_render(args, report))


def _write_plot(args: argparse.Namespace, report: dict[str, Any]) -> None:
    from .plot import plot_construction, plt  # without matplotlib: one clear message

    plt.switch_backend("Agg")

    surface = None if args.gamma is None else EllipsoidalLimitSurface(args.gamma)
    push = PushConfiguration(report["mu"], args.d_ro, args.y_o, args.depth, args.width,
                             None if args.contact is None else tuple(args.contact), surface)
    fig = plot_construction(push)
    fig.savefig(args.plot, dpi=110)



#: File types ``--plot`` writes (matplotlib's Agg and vector back ends).
PLOT_TYPES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
              ".webp")


#: File types ``motioncone push --save`` writes (:meth:`motioncone.PushTrajectory.save`).
SAVE_TYPES = (".npz", ".csv")

#: File types ``motioncone push --animate`` writes (Pillow, FFmpeg).
ANIMATION_TYPES = (".gif", ".mp4")


#: ``motioncone bounds``' options named as the library's parameters in its errors.
BOUNDS_OPTIONS = ("mu", "d_ro", "y_o", "depth", "width", "contact", "gamma", "centre_region")


def _as_options(message: str) -> str:
    """A library error about ``d_ro`` (etc.) as one about ``--d-ro``: the option given."""
    return re.sub(rf"^({'|'.join(BOUNDS_OPTIONS)})\b",
                  lambda m: "--" + m.group(1).replace("_", "-"), message)


def _unwritable(path: str, types: tuple[str, ...] = PLOT_TYPES) -> str:
    """Why ``path`` cannot take a file of one of ``types`` (an empty string when it can)."""
    if not path or path.endswith(("/", os.sep)) or os.path.isdir(path):
        return "expected a file name, got a directory or nothing"
    ext = os.path.splitext(path)[1].lower()
    if ext not in types:
        return f"the extension {ext or '(none)'!r} is not one of {', '.join(types)}"
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        return f"no such directory {folder!r}"
    if not os.access(folder, os.W_OK):
        return f"the directory {folder!r} is not writable"
    return ""


class _PushProgress:
    """``motioncone push``'s bar: the fraction of the run done, in whole per cent."""

    def __init__(self, stream: Any) -> None:
        self.bar = ProgressBar(stream, "pushing ")

    def __call__(self, fraction: float) -> None:
        percent = int(100 * min(max(fraction, 0.0), 1.0))
        self.bar.draw(percent, 100, f"{percent:3d}%")

    def close(self) -> None:
        self.bar.close()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
