"""The Boxer ablation: the NMPC with and without the sticking constraint, with noise.

Run: python examples/boxer_ablation.py [--full] [--json]

The paper's Boxer (0.75 x 0.55 m, a 0.55 m bumper; its wheel axis assumed in the middle,
``motioncone.cases.BOXER``) pushes the 0.39 x 0.59 m box (theta_mu = 12 deg) from the
origin facing +x to three goals, five seeded trials each, in closed loop at 20 Hz with
the simulator (the Boxer's body behind the bumper) and the real world's imperfections of
``motioncone.planning.plants``: 1 cm and 1 deg of measurement noise on both poses, one
period of latency and 5 % actuation noise. Each trial runs the NMPC with the sticking
constraint and the same seed without it (the paper's ablation).

A trial succeeds when the box is delivered (within 0.1 m of its goal) with stiff
contact: the box slid less than 0.05 m on the bumper (the paper's criterion of stable
pushing). The default run is one trial per goal (~10 s); ``--full`` runs all five.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import BOXER, PAPER_LARGE_BOX

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import MPCController, StablePushingMPC
from motioncone.planning.closed_loop import push_metrics
from motioncone.planning.plants import Noise, RealWorld

PUSH = BOXER.push(*PAPER_LARGE_BOX)
BODY = BOXER.body
#: The box's goals in the robot's start frame, metres (the paper does not give its own):
#: ahead, ahead-left and ahead-right, each one sticking arc away.
GOALS = np.array([[3.0, 0.0], [3.0, 1.5], [3.0, -1.5]])
NOISE = Noise(pose=(0.01, np.radians(1.0)), latency=1, actuation=0.05)
PERIOD = 0.05
DURATION = 14.0
#: The controller stops when it measures the box this close to its goal, metres: closer
#: than the 0.1 m of success, which is judged on the true poses, not the noisy ones.
AIM = 0.05
#: Stiff contact: the box slid less than this on the bumper, metres.
STIFF = 0.05


def trial(seed: int, sticking: bool) -> list[dict]:
    mpc = StablePushingMPC(PUSH, sticking=sticking, robot_radius=BOXER.radius)
    ctrl = MPCController(mpc, GOALS, period=PERIOD, tolerance=AIM)
    world = RealWorld(NOISE, seed)
    tr = simulate_push(PUSH, v=np.zeros(len(GOALS)), duration=DURATION, dt=PERIOD,
                       controller=world.wrap(ctrl), body=BODY)
    rows = push_metrics(tr, GOALS, bounds=compute_curvature_bounds(PUSH),
                        records=ctrl.records)
    for r in rows:
        r["stiff"] = r["max_slide"] < STIFF
        r["trial_success"] = bool(r["success"] and r["stiff"])
    return rows


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--full", action="store_true", help="five trials per goal")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    seeds = range(5) if args.full else range(1)
    b = compute_curvature_bounds(PUSH)
    out: dict = {"bounds": [float(b.k_min), float(b.k_max)], "d_ro": float(PUSH.d_ro),
                 "contact": [float(c) for c in PUSH.contact], "noise": str(NOISE)}
    for sticking in (True, False):
        runs = [trial(s, sticking) for s in seeds]
        per_goal = []
        for g in range(len(GOALS)):
            rows = [run[g] for run in runs]
            per_goal.append(dict(
                goal=GOALS[g].tolist(), trials=len(rows),
                success_rate=float(np.mean([r["trial_success"] for r in rows])),
                delivered=float(np.mean([r["success"] for r in rows])),
                max_slide=[round(r["max_slide"], 4) for r in rows],
                max_k_ratio=float(max(r["max_k_ratio"] for r in rows)),
                time=[round(r["time"], 2) for r in rows]))
        out["with_constraint" if sticking else "without_constraint"] = per_goal
    if args.json:
        print(json.dumps(out, indent=1))
        return
    print(f"Boxer, 0.39 x 0.59 box: d_ro = {PUSH.d_ro:.3f} m, contact {PUSH.contact.tolist()}"
          f" (the bumper), bounds +-{b.k_max:.4f} 1/m; noise {NOISE}; "
          f"{len(seeds)} trial(s) per goal")
    for key in ("with_constraint", "without_constraint"):
        print(f"\n{key.replace('_', ' ')}:")
        print(f"{'goal':>12} {'success':>7} {'delivered':>9} {'|k|/bound':>9}  slide m / time s")
        for r in out[key]:
            print(f"{str(tuple(r['goal'])):>12} {r['success_rate']:7.0%} {r['delivered']:9.0%}"
                  f" {r['max_k_ratio']:9.2f}  {r['max_slide']} / {r['time']}")
    with_c = out["with_constraint"]
    assert all(s < STIFF for r in with_c for s in r["max_slide"]), "the NMPC slid the box"


if __name__ == "__main__":
    main()
