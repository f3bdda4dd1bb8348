"""The paper's success-rate metric: deliveries under noise, latency and a friction mismatch.

Run: python benchmarks/success_rate.py [--seeds 5] [--plant sim|mujoco] [--goals a b c d e f]
     [--levels none 1cm 2cm] [--mismatch 0 -20] [--robust] [--plan-margin F] [--json]
     [--quick]

Every cell runs ``run_push`` (the global planner, the NMPC tracking each push, replanning
on) on the paper's case (``PAPER_PUSH`` from ``PAPER_START``) for N seeds x the goals,
with one noise level and one friction mismatch:

* noise levels (:class:`motioncone.planning.plants.Noise`): ``none``; ``1cm``: 1 cm and
  1 deg of measurement noise (standard deviations) on the robot's and the box's poses and
  one control period (50 ms) of latency; ``2cm``: 2 cm, 2 deg and two periods;
* friction mismatch: the true bumper friction angle ``0`` or ``-20`` % off the planner's
  12 deg (9.6 deg);
* ``--robust``: the planner and the NMPC hold the robust bounds over the friction angle's
  range 12 deg -20 % / +20 % (``run_push(friction_range=np.radians((9.6, 14.4)))``) instead of the
  nominal bounds;
* ``--plan-margin F``: ``run_push(plan_margin=F)``, the planner's bounds shrunk by F of
  each face's half-width (the trackers hold the full ones).

Noise ``none`` is deterministic: it runs one seed. A run succeeds when the box ends
within 0.1 m of its goal. Columns: success rate, the largest slide of the box on the
bumper over the cell's runs, the median final error and the median time of the
delivered runs. ``--quick`` runs two deliveries (goal a, no noise and 1 cm), for the
tests; ``--json`` prints the rows as JSON, ``--progress`` each run as a JSON line on
stderr.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import Any

import numpy as np

from motioncone.cases import PAPER_FRICTION_ANGLE, PAPER_GOALS, PAPER_PUSH, PAPER_START
from motioncone.planning.plants import Noise, TruePush
from motioncone.planning.run import run_push

#: The noise levels by name.
LEVELS = {
    "none": Noise(),
    "1cm": Noise(pose=(0.01, np.radians(1.0)), latency=1),
    "2cm": Noise(pose=(0.02, np.radians(2.0)), latency=2),
}
#: The paper's goals by letter.
GOALS = dict(zip("abcdef", PAPER_GOALS, strict=True))


def cell(goals: list[str], level: str, mismatch: float, seeds: int, plant: str,
         robust: bool, progress: bool = False, plan_margin: float | None = None
         ) -> dict[str, Any]:
    """One row: the runs of every goal and seed at one noise level and friction mismatch."""
    angle = PAPER_FRICTION_ANGLE * (1.0 + mismatch / 100.0)
    true = TruePush(friction_angle=np.radians(angle)) if mismatch else None
    rng = (np.radians((0.8 * PAPER_FRICTION_ANGLE, 1.2 * PAPER_FRICTION_ANGLE)) if robust
           else None)
    noise = LEVELS[level]
    runs = []
    for letter in goals:
        for seed in range(1 if noise.none else seeds):
            t0 = time.perf_counter()
            rep = run_push(PAPER_PUSH, PAPER_START, GOALS[letter], plant=plant,
                           noise=None if noise.none else noise, true_push=true, seed=seed,
                           friction_range=rng,
                           **({} if plan_margin is None else {"plan_margin": plan_margin})
                           ).report
            runs.append(dict(goal=letter, seed=seed, success=bool(rep["success"]),
                             max_slide=float(rep["max_slide"]),
                             final_distance=float(rep["final_distance"]),
                             time=float(rep["time"]), replans=int(rep["replans"]),
                             wall=time.perf_counter() - t0))
            if progress:
                print(json.dumps(dict(level=level, mismatch=mismatch, robust=robust,
                                      **runs[-1])), file=sys.stderr, flush=True)
    ok = [r for r in runs if r["success"]]
    return dict(
        plant=plant, level=level, mismatch=mismatch, robust=robust,
        plan_margin=float(rep["plan_margin"]), runs=len(runs),
        success_rate=len(ok) / len(runs), max_slide=max(r["max_slide"] for r in runs),
        median_final_error=float(np.median([r["final_distance"] for r in runs])),
        median_time=float(np.median([r["time"] for r in ok])) if ok else math.nan,
        replans=sum(r["replans"] for r in runs), failed=[
            f"{r['goal']}{r['seed']}" for r in runs if not r["success"]],
        wall=sum(r["wall"] for r in runs))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--plant", choices=("sim", "mujoco"), default="sim")
    ap.add_argument("--goals", nargs="+", choices=sorted(GOALS), default=sorted(GOALS))
    ap.add_argument("--levels", nargs="+", choices=sorted(LEVELS), default=list(LEVELS))
    ap.add_argument("--mismatch", nargs="+", type=float, default=[0.0, -20.0])
    ap.add_argument("--robust", action="store_true")
    ap.add_argument("--plan-margin", type=float, default=None,
                    help="run_push's plan_margin (default: run_push's own)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--progress", action="store_true", help="each run as a JSON line on stderr")
    args = ap.parse_args(argv)
    if args.quick:
        args.goals, args.levels, args.mismatch, args.seeds = ["a"], ["none", "1cm"], [0.0], 1
    rows = [cell(args.goals, level, m, args.seeds, args.plant, args.robust, args.progress,
                 args.plan_margin)
            for m in args.mismatch for level in args.levels]
    if args.json:
        json.dump(rows, sys.stdout, indent=1)
        print()
        return 0
    print(f"plant {args.plant}, goals {' '.join(args.goals)}, {args.seeds} seeds"
          f"{', robust bounds' if args.robust else ''}, plan margin {rows[0]['plan_margin']:g}")
    print("| noise | friction | runs | success | max slide mm | median final error cm "
          "| median time s | replans |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['level']} | {r['mismatch']:+.0f} % | {r['runs']} | "
              f"{100 * r['success_rate']:.0f} % | {1e3 * r['max_slide']:.1f} | "
              f"{1e2 * r['median_final_error']:.1f} | {r['median_time']:.1f} | "
              f"{r['replans']} |" + (f" failed: {' '.join(r['failed'])}" if r["failed"] else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
