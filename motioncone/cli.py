"""Command-line interface: ``motioncone bounds`` and friends.

Exit codes: 0 success (an infeasible configuration is an answer, not an
error); 1 the output pipe closed early (``motioncone bounds | head -1``; quietly);
2 bad options, bad parameter values, a result floating point cannot represent,
or a bare ``motioncone`` (one line on stderr, printed before any result).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from . import __version__
from ._terminal import ProgressBar, print_result
from .bounds import CurvatureBounds, compute_curvature_bounds
from .cases import PAPER_FRICTION_ANGLE, PAPER_GOALS, PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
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
        epilog="Exit codes: 0 success, 1 output pipe closed early, 2 bad options or "
               "values (also a bare 'motioncone').",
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
        epilog=JSON_NULL + " Exit codes: 0 success (also when no motion sticks), 1 output "
               "pipe closed early, 2 bad options or values (or a result floating point cannot "
               "represent, or a --plot file that cannot be written).",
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
    b.add_argument("--depth", type=_real, default=PAPER["depth"], metavar="M",
                   help="object extent along the push (default %(default)s)")
    b.add_argument("--width", type=_real, default=PAPER["width"], metavar="M",
                   help="extent of the pushed face (default %(default)s)")
    b.add_argument("--contact", type=_real, nargs=2, metavar=("Y1", "Y2"),
                   help="contact segment on the face in the object frame (default: whole face)")
    ls = b.add_mutually_exclusive_group()
    ls.add_argument("--limit-surface", choices=("ellipsoid", "exact"), default="ellipsoid",
                    help="the box's limit surface for uniform pressure on the footprint "
                         "(default: the paper's ellipsoid)")
    ls.add_argument("--gamma", type=_real, metavar="1/M",
                    help="ellipsoid with this gamma instead of the footprint's")
    b.add_argument("--load", choices=("known", "unknown"), default="known",
                   help="known: the pressure is uniform on the footprint (default); unknown: "
                        "bounds that hold for every load distribution with its centre of "
                        "friction at the object centre (or in --centre-region)")
    b.add_argument("--centre-region", nargs="+", metavar="X,Y",
                   help="with --load unknown: the vertices x,y (footprint frame, metres) of "
                        "the region the centre of friction lies in, or 'footprint' (nothing "
                        "known)")
    b.add_argument("--closed-form-only", action="store_true",
                   help="ignore depth/width/contact: the paper's closed form only")
    b.add_argument("--json", action="store_true", help="print the result as JSON (null: see below)")
    b.add_argument("--plot", metavar="FILE",
                   help="also write the motion-cone construction figure (panels a-e) to FILE "
                        "(format from the extension: .png, .pdf, .svg); the construction "
                        "is the ellipsoid's, whatever --limit-surface says")
    return parser


def _add_push_parser(sub: Any) -> None:
    """``motioncone push``: the paper's NMPC in closed loop with the simulator."""
    p = sub.add_parser(
        "push",
        help="push the paper's box to a goal without sliding it (extra 'plan')",
        description=(
            "Push the paper's box (theta_mu = 12 deg, d_ro = 0.66 m, 0.32 x 0.48 m, a "
            "0.67 m bumper) from --start to --goal and report what the quasi-static "
            "simulator measured. By default a global plan of pushes from any face and "
            "repositionings round the box, inside --workspace and clear of the obstacles, "
            "each push tracked by the paper's NMPC (the sticking constraint from the "
            "curvature bounds) at 20 Hz; --local: the paper's local NMPC alone."
        ),
        epilog=JSON_NULL + " Exit codes: 0 the run finished (reached or not: see 'success'), "
               "1 the output pipe closed, 2 bad options, a --plot that cannot be written "
               "(checked before the run) or the 'plan' extra missing.",
    )
    p.add_argument("--start", type=_real, nargs=3, metavar=("X", "Y", "THETA"),
                   default=PAPER_START, help="robot start pose in W (default -2 1 0)")
    p.add_argument("--goal", type=_real, nargs=2, metavar=("X", "Y"), default=PAPER_GOALS[0],
                   help="the box's goal in W (default 2 1)")
    p.add_argument("--obstacle", type=_real, nargs=5, action="append", default=[],
                   metavar=("X", "Y", "A", "B", "THETA"),
                   help="an elliptical obstacle (centre, semi-axes, orientation); repeatable")
    p.add_argument("--local", action="store_true",
                   help="the paper's local NMPC alone, pulled by the goal (no global plan, "
                        "no repositioning)")
    p.add_argument("--workspace", type=_real, nargs=4, metavar=("X0", "X1", "Y0", "Y1"),
                   default=PAPER_WORKSPACE,
                   help="the rectangle the global plan keeps robot and box in (default: "
                        "the paper's, -3 3 -3 3)")
    p.add_argument("--duration", type=_real, default=30.0, metavar="S",
                   help="--local: simulated seconds at most (default %(default)s)")
    p.add_argument("--plot", metavar="FILE",
                   help="draw the robot and box paths over time (pushes and repositionings), "
                        "the goal, the obstacles and the workspace to scale (PNG, PDF, SVG: by "
                        "the extension; needs the 'plot' extra)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="a progress bar on stderr (default: when stderr is a terminal)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")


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

    if args.closed_form_only or args.gamma is not None or args.limit_surface != "ellipsoid":
        raise ValueError("--load unknown needs the footprint and sets the limit surface "
                         "itself: drop --closed-form-only, --gamma and --limit-surface")
    region: Any = None
    if args.centre_region == ["footprint"]:
        region = "footprint"
    elif args.centre_region is not None:
        try:
            region = [tuple(float(v) for v in t.split(",")) for t in args.centre_region]
        except ValueError:
            raise ValueError("--centre-region takes vertices x,y (or 'footprint'), got "
                             f"{' '.join(args.centre_region)!r}") from None
    return compute_unknown_load_bounds(push, centre_region=region)


def _bounds_report(args: argparse.Namespace) -> dict[str, Any]:
    mu = _friction(args)
    push: PushConfiguration = _represented(_push, args, mu)
    if args.load == "unknown":
        b: CurvatureBounds = _represented(_unknown_load_bounds, push, args)
    else:
        b = _represented(compute_curvature_bounds, push)
    paper = _represented(paper_curvature_bounds, mu, args.d_ro, args.y_o)
    k_min, k_max = float(b.k_min) + 0.0, float(b.k_max) + 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        r_max, r_min = (float(np.divide(1.0, k)) for k in (k_max, k_min))
    half = float(b.closed_form_half_span)
    checked = not args.closed_form_only
    return {
        "mu": mu,
        "friction_angle_deg": float(np.degrees(np.arctan(mu))),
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
            "feasible": bool(b.feasible), "regime": str(b.regime)}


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
    rows = [
        ("friction", f"mu = {_num(r['mu'])} (theta_mu = {_num(r['friction_angle_deg'], '', 4)} "
                     "deg)"),
        ("object centre in R", f"d_ro = {_num(r['d_ro'], ' m')}, y_o = {_num(r['y_o'], ' m')}"),
    ]
    if r["depth"] is not None:
        y1, y2 = r["contact"]
        rows += [
            ("object", f"depth = {_num(r['depth'], ' m')}, width = {_num(r['width'], ' m')}"),
            ("contact", f"y in [{_num(y1)}, {_num(y2)}] m (length {_num(y2 - y1)} m)"),
            ("limit surface", str(r["limit_surface"])),
        ]
    rows += [
        ("k' (k_max)", _num(r["k_max"], " 1/m") + f"   [{r['k_max_limit']}]"),
        ("k'' (k_min)", _num(r["k_min"], " 1/m") + f"   [{r['k_min_limit']}]"),
        ("turning radius 1/k', 1/k''", _num(r["turning_radius_at_k_max"], " m") + ", "
         + _num(r["turning_radius_at_k_min"], " m")),
        ("feasible", "yes" if r["feasible"] else "no: no motion keeps the contact stuck"),
        ("regime", r["regime"]),
        ("paper's closed form", f"k' = {_num(r['paper_k_max'])}, k'' = {_num(r['paper_k_min'])} "
                                "1/m"),
    ]
    models = r.get("models")
    if models is not None:
        rows += _model_rows(models)
    half = r["closed_form_half_span"]
    if r["depth"] is not None and not math.isnan(half):
        rows.append(("contact the closed form needs",
                     f"y in [{_num(-half, '', 4)}, {_num(half, '', 4)}] m "
                     f"(length {_num(r['closed_form_contact_length'], '', 4)} m)"))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


def _model_rows(models: dict[str, Any]) -> list[tuple[str, str]]:
    """The two models side by side, and how far apart they are."""
    rows = []
    for name in ("exact", "ellipsoid"):
        m = models[name]
        rows.append((f"{name} surface", f"k' = {_num(m['k_max'])}, k'' = {_num(m['k_min'])} "
                                        f"1/m   [{m['regime']}]"))
    diff = models["ellipsoid_vs_exact_percent"]
    pct = [("n/a" if diff[k] is None else f"{diff[k]:+.2f} %") for k in ("k_max", "k_min")]
    rows.append(("ellipsoid vs exact", f"k' {pct[0]}, k'' {pct[1]}"))
    if models["ellipsoid_unsafe"]:
        rows.append(("warning", "the ellipsoid admits curvatures beyond the exact bounds, "
                                "where the exact surface slides: rely on the exact bounds"))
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
    args = parser.parse_args(argv)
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
    try:
        report = _bounds_report(args)
    except ValueError as exc:
        print(f"motioncone: error: {exc}", file=sys.stderr)
        return 2
    if args.plot:  # before anything is printed: an error leaves stdout empty
        try:
            _write_plot(args, report)
        except (OSError, ValueError, ImportError) as exc:  # ImportError: no plot extra
            print(f"motioncone: error: cannot write --plot {args.plot}: {exc}", file=sys.stderr)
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



def _push_main(args: argparse.Namespace) -> int:
    """Run ``motioncone push`` and print its report (text or JSON)."""
    if args.plot:  # before a long run: a plot that cannot be written is an error now
        problem = _unwritable(args.plot)
        if problem:
            print(f"motioncone: error: cannot write --plot {args.plot}: {problem}",
                  file=sys.stderr)
            return 2
    show = sys.stderr.isatty() if args.progress is None else args.progress
    bar = _PushProgress(sys.stderr) if show else None
    try:
        from .planning.run import run_push

        run = run_push(PAPER_PUSH, args.start, args.goal, obstacles=args.obstacle,
                       duration=args.duration, planner="local" if args.local else "global",
                       workspace=args.workspace, progress=bar)
    except (ValueError, ImportError) as exc:
        print(f"motioncone: error: {exc}", file=sys.stderr)
        return 2
    finally:
        if bar is not None:
            bar.close()
    if args.plot:
        try:
            from .plot import plot_push_run, plt

            plt.switch_backend("Agg")
            fig: Any = plot_push_run(run).figure  # the figure plot_push_run made
            fig.savefig(args.plot, dpi=110)
        except (OSError, ValueError, ImportError) as exc:
            print(f"motioncone: error: cannot write --plot {args.plot}: {exc}", file=sys.stderr)
            return 2
    report = run.report
    if args.json:
        text = json.dumps(_jsonable(report), indent=2)
    else:
        width = max(map(len, report))  # the longest key sets the column
        text = "\n".join(f"{k:{width}s}  {v}" for k, v in report.items())
        text += f"\nwrote {args.plot}" if args.plot else ""
    return print_result(text)


#: File types ``--plot`` writes (matplotlib's Agg and vector back ends).
PLOT_TYPES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
              ".webp")


def _unwritable(path: str) -> str:
    """Why ``path`` cannot take a figure (an empty string when it can)."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in PLOT_TYPES:
        return f"the extension {ext or '(none)'!r} is not one of {', '.join(PLOT_TYPES)}"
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
