"""``motioncone validate``: the MuJoCo sweep from the command line.

``motioncone validate`` runs the full sweep (a few minutes) with a progress bar on
stderr and writes ``validation.md`` (the table) and ``validation.png`` (the figure) to
``--output``; ``motioncone validate --quick --json`` runs the three-case sweep (about
30 s of CPU) and prints ``{"cases": [...], "not_measured": ...}``, each case with
``theta_mu`` (degrees), ``d_ro``, ``contact_length``, ``stick_k`` (the largest ``k`` that
stuck), ``slide_k`` (the smallest that slid), ``predicted_k_max`` (exact limit surface)
and its verdict (:func:`motioncone.validation.report.verdict`): ``threshold_k`` and
``threshold_from`` (``zero_slide_k`` when the slides ran, else the brackets' own
estimate), ``error_exact``, ``error_ellipsoid``, ``error_closed_form`` (positive:
unsafe), ``resolution``, ``target`` and ``verdict`` (``met``, ``unsafe`` or
``conservative``). ``not_measured`` says what the quick sweep cannot measure (``null``
for the full sweep).

The command line wires it with :func:`add_validate_parser` and :func:`validate_main`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import sys
from typing import Any, TextIO

from motioncone._terminal import ProgressBar, print_result

__all__ = ["add_validate_parser", "validate_main"]

#: The JSON keys of every case (more may follow).
CASE_KEYS = ("theta_mu", "d_ro", "contact_length", "stick_k", "slide_k", "predicted_k_max",
             "threshold_k", "threshold_from", "zero_slide_k", "error_exact",
             "error_ellipsoid", "error_closed_form", "resolution", "target", "verdict")


def add_validate_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``validate`` to a command line's subparsers.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        What ``ArgumentParser.add_subparsers()`` returned.

    Returns
    -------
    argparse.ArgumentParser
        The ``validate`` parser.

    Examples
    --------
    >>> parser = argparse.ArgumentParser(prog="motioncone")
    >>> p = add_validate_parser(parser.add_subparsers(dest="command"))
    >>> args = parser.parse_args(["validate", "--quick", "--json"])
    >>> args.command, args.quick, args.json, args.output
    ('validate', True, True, None)
    """
    p = subparsers.add_parser(
        "validate",
        help="check the bounds against the MuJoCo physics engine (extra: mujoco)",
        description="Bisect the curvature where the box starts to slide in MuJoCo, for a "
                    "sweep of pushes, and compare it with the predicted bounds (ellipsoid, "
                    "exact limit surface, the paper's closed form) and the slides beyond "
                    "it with motioncone.sim. Needs: pip install \"motioncone[mujoco]\".",
        epilog="Each case's verdict: the exact surface's error against the engine's "
               "threshold (positive: unsafe, the bound admits curvatures at which the "
               "engine's box slides) within the target of 1.5 %: met, unsafe or "
               "conservative; the resolution is the brackets' half-width. In --json "
               "output errors are fractions, curvatures in 1/m, null a number that was "
               "not measured. Exit codes: 0 success, 1 output pipe closed early, 2 bad "
               "options, an --output that cannot be written or a missing extra "
               "('mujoco').",
    )
    p.add_argument("--quick", action="store_true",
                   help="three cases, k_max only, 1%% brackets, no slide runs (about 30 s "
                        "of CPU in MuJoCo, a few minutes in Drake): the threshold from the "
                        "brackets, not the zero-slide k0")
    p.add_argument("--engine", choices=("mujoco", "drake"), default="mujoco",
                   help="the physics engine: MuJoCo (default; extra: mujoco) or Drake "
                        "(extra: drake), the same cases, criterion and report")
    p.add_argument("--json", action="store_true", help='print {"cases": [...]} as JSON')
    p.add_argument("--output", "-o", metavar="DIR", default=None,
                   help="directory for validation.md and validation.png (default: "
                        "./validation without --json; nothing is written with --json "
                        "unless given)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar on stderr (default: when stderr is a terminal)")
    return p


class _Bar:
    """The sweep's bar: cases and sides done, and the one running."""

    def __init__(self, stream: TextIO) -> None:
        self.bar = ProgressBar(stream)

    def __call__(self, done: int, total: int, label: str) -> None:
        self.bar.draw(done, total, f"{done}/{total} {label:<24}")
        if done >= total:
            self.bar.close()


def _number(x: Any) -> float | None:
    return float(x) if x is not None and math.isfinite(float(x)) else None


#: Significant digits of an angle in degrees that JSON shows (``theta_mu`` comes from
#: ``atan(mu)``: 12 degrees reads 12.000000000000002 at full precision).
DEGREE_DIGITS = 12


def _jsonable(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: float(f"{x:.{DEGREE_DIGITS}g}") if k == "theta_mu" and _number(x) is not None
                else _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (str, bool)) or v is None:
        return v
    return _number(v)


def _run(args: argparse.Namespace) -> list[Any]:
    from .sweep import full_cases, quick_cases, run_sweep

    show = sys.stderr.isatty() if args.progress is None else args.progress
    bar = _Bar(sys.stderr) if show else None
    if args.quick:
        return run_sweep(quick_cases(), sides_of=lambda c: ("k_max",), rel_tol=0.01,
                         fractions=(), progress=bar, engine=args.engine)
    return run_sweep(full_cases(), progress=bar, engine=args.engine)


def _write(results: list[Any], out: pathlib.Path) -> list[pathlib.Path]:
    from .report import plot_results, results_table

    out.mkdir(parents=True, exist_ok=True)
    table = out / "validation.md"
    table.write_text(results_table(results))
    written = [table]
    try:
        plot_results(results, out / "validation.png")
        written.append(out / "validation.png")
    except ImportError as exc:  # no plot extra: the table is still useful
        print(f"motioncone: note: no figure ({exc})", file=sys.stderr)
    return written


def _unusable(out: pathlib.Path) -> str:
    """Why ``out`` cannot be the output directory (an empty string when it can)."""
    if out.exists() and not out.is_dir():
        return "it exists and is not a directory"
    parent = out.resolve()
    while not parent.exists():  # the nearest existing ancestor must be a writable folder
        parent = parent.parent
    if not parent.is_dir():
        return f"{parent} is a file, not a directory"
    if not os.access(parent, os.W_OK):
        return f"{parent} is not writable"
    return ""


def validate_main(args: argparse.Namespace) -> int:
    """Run ``motioncone validate`` with parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        From the parser :func:`add_validate_parser` made.

    Returns
    -------
    int
        Exit code: 0, 2 for a missing extra or an error, 1 if stdout closed early.
    """
    output = args.output if args.output is not None or args.json else "validation"
    if output is not None:  # before a sweep of minutes: an output that cannot be made
        problem = _unusable(pathlib.Path(output))
        if problem:
            print(f"motioncone: error: cannot write to --output {output}: {problem}",
                  file=sys.stderr)
            return 2
    try:
        results = _run(args)
        written = [] if output is None else _write(results, pathlib.Path(output))
    except (ImportError, ValueError, OSError) as exc:
        print(f"motioncone: error: {exc}", file=sys.stderr)
        return 2
    from .report import QUICK_LIMITS, results_table, verdict

    if args.json:
        cases = [_jsonable({**r.as_dict(), **verdict(r)}) for r in results]
        quick = not any(r.slides for r in results)
        text = json.dumps({"cases": cases, "not_measured": QUICK_LIMITS if quick else None},
                          indent=2)
    else:
        text = results_table(results).rstrip("\n") + "".join(f"\nwrote {p}" for p in written)
    return print_result(text)
