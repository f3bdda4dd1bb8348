"""Command-line interface: ``motioncone bounds`` and friends.

Exit codes: 0 success (an infeasible configuration is an answer, not an
error); 2 bad options or bad parameter values (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from . import __version__
from .bounds import compute_curvature_bounds
from .closed_form import paper_curvature_bounds
from .limit_surface import EllipsoidalLimitSurface

__all__ = ["build_parser", "main"]

#: The paper's Husky setup: theta_mu = 12 deg, d_ro = 0.66 m, box 0.32 x 0.48 m.
HUSKY = {"friction_angle": 12.0, "d_ro": 0.66, "y_o": 0.0, "depth": 0.32, "width": 0.48}


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr, exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser.

    Returns
    -------
    argparse.ArgumentParser
        Parser with the ``bounds`` subcommand.
    """
    parser = _Parser(
        prog="motioncone",
        description=(
            "Stable-pushing curvature bounds for a differential-drive robot with a flat "
            "bumper. SI units (metres, 1/m) except --friction-angle, in degrees."
        ),
        epilog="Exit codes: 0 success, 2 bad options or values.",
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
        epilog="Exit codes: 0 success (also when no motion sticks), 2 bad options or values "
               "(or a --plot file that cannot be written).",
    )
    fr = b.add_mutually_exclusive_group()
    fr.add_argument("--mu", type=float, help="pusher-object friction coefficient tan(theta_mu)")
    fr.add_argument(
        "--friction-angle",
        type=float,
        metavar="DEG",
        help=f"friction cone half-angle in degrees (default {HUSKY['friction_angle']})",
    )
    b.add_argument("--d-ro", type=float, default=HUSKY["d_ro"], metavar="M",
                   help="x of the object centre in the robot frame (default %(default)s)")
    b.add_argument("--y-o", type=float, default=HUSKY["y_o"], metavar="M",
                   help="y of the object centre in the robot frame (default %(default)s)")
    b.add_argument("--depth", type=float, default=HUSKY["depth"], metavar="M",
                   help="object extent along the push (default %(default)s)")
    b.add_argument("--width", type=float, default=HUSKY["width"], metavar="M",
                   help="extent of the pushed face (default %(default)s)")
    b.add_argument("--contact", type=float, nargs=2, metavar=("Y1", "Y2"),
                   help="contact segment on the face in the object frame (default: whole face)")
    ls = b.add_mutually_exclusive_group()
    ls.add_argument("--limit-surface", choices=("ellipsoid", "exact"), default="ellipsoid",
                    help="the box's limit surface for uniform pressure on the footprint "
                         "(default: the paper's ellipsoid)")
    ls.add_argument("--gamma", type=float, metavar="1/M",
                    help="ellipsoid with this gamma instead of the footprint's")
    b.add_argument("--closed-form-only", action="store_true",
                   help="ignore depth/width/contact: the paper's closed form only")
    b.add_argument("--json", action="store_true", help="print the result as JSON")
    b.add_argument("--plot", metavar="FILE",
                   help="also write the motion-cone construction figure (panels a-e) to FILE "
                        "(format from the extension: .png, .pdf, .svg); the construction "
                        "is the ellipsoid's, whatever --limit-surface says")
    return parser


def _finite(x: float) -> float | str:
    """JSON-friendly number: +-inf and NaN as strings."""
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def _bounds_report(args: argparse.Namespace) -> dict[str, Any]:
    if args.mu is not None:
        mu = args.mu
    else:
        angle = HUSKY["friction_angle"] if args.friction_angle is None else args.friction_angle
        if not (0.0 <= angle < 90.0):
            raise ValueError(f"--friction-angle must be in [0, 90) degrees, got {angle!r}")
        mu = float(np.tan(np.radians(angle)))
    if args.closed_form_only:
        b = compute_curvature_bounds(mu, args.d_ro, y_o=args.y_o)
    else:
        surface: Any = None
        if args.gamma is not None:
            surface = EllipsoidalLimitSurface(args.gamma)
        elif args.limit_surface == "exact":
            surface = "exact"
        b = compute_curvature_bounds(
            mu, args.d_ro, y_o=args.y_o, depth=args.depth, width=args.width,
            contact=None if args.contact is None else tuple(args.contact),
            limit_surface=surface,
        )
    k_min, k_max = float(b.k_min), float(b.k_max)
    paper_min, paper_max = (float(x) for x in paper_curvature_bounds(mu, args.d_ro, args.y_o))
    half = float(b.closed_form_half_span)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_max, r_min = (float(np.divide(1.0, k)) for k in (k_max, k_min))
    return {
        "mu": mu,
        "friction_angle_deg": float(np.degrees(np.arctan(mu))),
        "d_ro": args.d_ro,
        "y_o": args.y_o,
        "depth": None if args.closed_form_only else args.depth,
        "width": None if args.closed_form_only else args.width,
        "contact": None if args.closed_form_only else (
            list(args.contact) if args.contact else [-args.width / 2, args.width / 2]
        ),
        "limit_surface": None if args.closed_form_only else (
            f"ellipsoid, gamma = {args.gamma}" if args.gamma is not None else args.limit_surface),
        "k_min": k_min,
        "k_max": k_max,
        "feasible": bool(b.feasible),
        "regime": str(b.regime),
        "k_min_limit": str(b.k_min_limit),
        "k_max_limit": str(b.k_max_limit),
        "turning_radius_at_k_max": r_max,
        "turning_radius_at_k_min": r_min,
        "paper_k_min": paper_min,
        "paper_k_max": paper_max,
        "closed_form_half_span": half,
        "closed_form_contact_length": 2 * half,
    }


def _print_table(r: dict[str, Any]) -> None:
    def num(x: float | None, unit: str = "") -> str:
        if x is None:
            return "-"
        if isinstance(x, float) and math.isnan(x):
            return "n/a"
        return f"{x:.5g}{unit}"

    rows = [
        ("friction", f"mu = {r['mu']:.5g} (theta_mu = {r['friction_angle_deg']:.4g} deg)"),
        ("object centre in R", f"d_ro = {r['d_ro']:.5g} m, y_o = {r['y_o']:.5g} m"),
    ]
    if r["depth"] is not None:
        y1, y2 = r["contact"]
        rows += [
            ("object", f"depth = {r['depth']:.5g} m, width = {r['width']:.5g} m"),
            ("contact", f"y in [{y1:.5g}, {y2:.5g}] m (length {y2 - y1:.5g} m)"),
            ("limit surface", str(r["limit_surface"])),
        ]
    rows += [
        ("k' (k_max)", num(r["k_max"], " 1/m") + f"   [{r['k_max_limit']}]"),
        ("k'' (k_min)", num(r["k_min"], " 1/m") + f"   [{r['k_min_limit']}]"),
        ("turning radius 1/k', 1/k''",
         num(r["turning_radius_at_k_max"], " m") + ", " + num(r["turning_radius_at_k_min"], " m")),
        ("feasible", "yes" if r["feasible"] else "no: no motion keeps the contact stuck"),
        ("regime", r["regime"]),
        ("paper's closed form", f"k' = {r['paper_k_max']:.5g}, k'' = {r['paper_k_min']:.5g} 1/m"),
    ]
    if r["depth"] is not None and not math.isnan(r["closed_form_half_span"]):
        rows.append((
            "contact the closed form needs",
            f"y in [-{r['closed_form_half_span']:.4g}, {r['closed_form_half_span']:.4g}] m "
            f"(length {r['closed_form_contact_length']:.4g} m)",
        ))
    width = max(len(k) for k, _ in rows)
    for k, v in rows:
        print(f"{k:<{width}}  {v}")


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
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        report = _bounds_report(args)
    except ValueError as exc:
        print(f"motioncone: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps({k: _finite(v) if isinstance(v, float) else v
                          for k, v in report.items()}, indent=2))
    else:
        _print_table(report)
    if args.plot:
        try:
            _write_plot(args, report)
        except (OSError, ValueError) as exc:
            print(f"motioncone: error: cannot write --plot {args.plot}: {exc}", file=sys.stderr)
            return 2
        if not args.json:
            print(f"wrote {args.plot}")
    return 0


def _write_plot(args: argparse.Namespace, report: dict[str, Any]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from .plot import plot_construction

    surface = None if args.gamma is None else EllipsoidalLimitSurface(args.gamma)
    fig = plot_construction(report["mu"], args.d_ro, y_o=args.y_o, depth=args.depth,
                            width=args.width,
                            contact=None if args.contact is None else tuple(args.contact),
                            limit_surface=surface)
    fig.savefig(args.plot, dpi=110)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
