"""Robustness of the closed loop: the true push differs from the one the planner assumes.

Run: python examples/robust_pushing.py [--quick] [--plot FILE]

The paper's NMPC (N = 20, dt = 0.1 s, 20 Hz) pushes the paper's box from (-2, 1) facing
+x to the goals it reaches (a-d of ``examples/paper_experiments.py``), while the
simulator is given the TRUE push:

(i)  friction: the true friction angle is 12 deg * 0.8 = 9.6 deg, the planner assumes
     12 deg. Robust bounds: ``compute_robust_curvature_bounds`` over 12 deg +-20 %.
(ii) load: the true box stands on four legs at (+-0.13, +-0.22) with loads 1, 1 (near
     the bumper) and 3, 3 (far side), a 3:1 front-heavy load placed by
     ``PushConfiguration.from_pressure``; the planner assumes the uniform box. Robust
     bounds: ``compute_unknown_load_bounds`` of the nominal push (every load centred
     like the uniform box; the true load's centre of friction is 6.5 cm further ahead,
     so these bounds are not guaranteed for it), and the same with the centre known
     only to lie in the 16 cm square about the box's middle (which holds the true one).

Each case runs with the planner holding the nominal bounds, then the robust ones
passed as ``bounds=`` to ``StablePushingMPC``. Success (the box's geometric centre
within 0.1 m of the goal), time, the largest slide of the box on the bumper and the first
time it was not stuck are all measured by the simulator on the true push; ``|k|/true``
is the largest curvature driven while touching, over the true push's bounds.

Every run gives the simulator the Husky's body behind the bumper (0.985 x 0.67 m, as in
``examples/paper_experiments.py``); the box stays on the bumper, so it never reaches it.

``--plot FILE`` also runs the six goals and the obstacle case on the nominal push and
draws the robot's and the box's paths to scale (matplotlib; ~20 s more). Without flags
the script takes about 15 s; ``--quick`` shortens the runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time

import numpy as np

from motioncone import (
    PushConfiguration,
    compute_curvature_bounds,
    compute_robust_curvature_bounds,
    simulate_push,
)
from motioncone.cases import (
    HUSKY_BODY,
    PAPER_FRICTION_ANGLE,
    PAPER_GOALS,
    PAPER_PUSH,
    PAPER_START,
)
from motioncone.loads import compute_unknown_load_bounds
from motioncone.pressure import PressureDistribution

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import EllipticalObstacle, StablePushingMPC
from motioncone.planning.closed_loop import MPCController, push_metrics, to_task_frame
from motioncone.planning.collision import rectangle_corners

DEG = PAPER_FRICTION_ANGLE
BUMPER = (-0.335, 0.335)
BOX = dict(depth=0.32, width=0.48)
START = PAPER_START
ALL_GOALS = np.array(PAPER_GOALS)
LABELS = "abcdef"
REACHED = [0, 1, 2, 3]  # goals a-d: e and f lie inside the minimum turning circle
PERIOD = 0.05  # 20 Hz
HUSKY = HUSKY_BODY  # the robot behind its bumper line


def mu_of(deg):
    return float(np.tan(np.radians(deg)))


NOMINAL = PAPER_PUSH  # the paper's box on the Husky's bumper
TRUE_FRICTION = PushConfiguration(mu_of(0.8 * DEG), 0.66, **BOX, bumper=BUMPER)
LEGS = PressureDistribution.point_supports(
    [(-0.13, -0.22), (-0.13, 0.22), (0.13, -0.22), (0.13, 0.22)], [1, 1, 3, 3], **BOX)
TRUE_LOAD = PushConfiguration.from_pressure(LEGS, mu_of(DEG), 0.66, bumper=BUMPER)


#: A region the centre of friction is known to lie in: the 16 cm square about the box's
#: middle (the 3:1 load's centre is 6.5 cm ahead of it).
SQUARE = [(-0.08, -0.08), (0.08, -0.08), (0.08, 0.08), (-0.08, 0.08)]


class CentreController:
    """Feeds the MPC controller the box's geometric centre instead of its centre of friction.

    The simulator's ``object_W`` is the centre of friction, which for the front-heavy load
    lies ``offset`` ahead of the box's middle (along the box's x axis).
    """

    def __init__(self, inner, offset):
        self.inner, self.offset = inner, float(offset)
        self.records = inner.records

    def __call__(self, state):
        return self.inner(dataclasses.replace(
            state, object_W=geometric_centre(state.object_W, self.offset)))


def geometric_centre(object_W, offset):
    o = np.array(object_W, dtype=float, copy=True)
    o[..., 0] -= offset * np.cos(o[..., 2])
    o[..., 1] -= offset * np.sin(o[..., 2])
    return o


def closed_loop(true_push, mpc, goals, duration, offset=0.0):
    ctrl = MPCController(mpc, goals, start=START, period=PERIOD)
    wrapped = CentreController(ctrl, offset) if offset else ctrl
    tr = simulate_push(true_push, v=np.zeros(len(goals)), duration=duration, dt=PERIOD,
                       controller=wrapped, body=HUSKY)
    assert not tr.blocked.any(), "the box ran into the robot's body"
    if offset:
        tr = dataclasses.replace(tr, object_W=geometric_centre(tr.object_W, offset))
    rows = push_metrics(tr, goals, start=START, bounds=compute_curvature_bounds(true_push),
                        records=ctrl.records)
    return tr, rows


def robustness(duration):
    goals = ALL_GOALS[REACHED]
    lo, hi = mu_of(0.8 * DEG), mu_of(1.2 * DEG)
    cases = [
        ("(i) friction 9.6 deg, planner 12 deg", TRUE_FRICTION, 0.0, [
            ("nominal", None),
            ("robust +-20%", compute_robust_curvature_bounds(NOMINAL, mu_range=(lo, hi)))]),
        ("(ii) 3:1 front-heavy load, planner uniform", TRUE_LOAD,
         float(TRUE_LOAD.d_ro) - 0.66, [
             ("nominal", None),
             ("unknown-load", compute_unknown_load_bounds(NOMINAL)),
             ("centre +-8 cm", compute_unknown_load_bounds(NOMINAL, centre_region=SQUARE))]),
    ]
    results = []
    for title, true_push, offset, variants in cases:
        tb = compute_curvature_bounds(true_push)
        print(f"\n{title}: true bounds [{float(tb.k_min):+.4f}, {float(tb.k_max):+.4f}] 1/m, "
              f"{duration:.0f} s runs")
        print(f"{'planner bounds':>26} {'goal':>10} {'reached':>7} {'final m':>7} "
              f"{'time s':>6} {'slide m':>7} {'1st slip':>8} {'|k|/true':>8} {'fails':>5}")
        for name, bounds in variants:
            mpc = StablePushingMPC(NOMINAL, bounds=bounds)
            t0 = time.perf_counter()
            _, rows = closed_loop(true_push, mpc, goals, duration, offset)
            wall = time.perf_counter() - t0
            k = float(mpc.bounds.k_max)
            for j, (g, r) in enumerate(zip(goals, rows, strict=True)):
                lab = f"{name} (+-{k:.4f})" if j == 0 else ""
                print(f"{lab:>26} {LABELS[REACHED[j]]} ({g[0]:+.0f},{g[1]:+.0f})".ljust(37)
                      + f" {str(r['success']):>7} {r['final_distance']:7.3f} {r['time']:6.1f}"
                      f" {r['max_slide']:7.3f} {r['first_slip']:8.2f} {r['max_k_ratio']:8.3f}"
                      f" {r['failures']:5d}")
            print(f"{'':>26} ({wall:.1f} s wall)")
            results.append((title, name, rows))
    return results


def plot(path, duration):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Ellipse, Polygon

    mpc = StablePushingMPC(NOMINAL)
    tr, rows = closed_loop(NOMINAL, mpc, ALL_GOALS, duration)
    obstacle = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
    omp = StablePushingMPC(NOMINAL, obstacles=[obstacle])
    tro, rowso = closed_loop(NOMINAL, omp, ALL_GOALS[:1], duration)

    def box_corners(pose):
        return rectangle_corners(pose[:2], pose[2], (BOX["depth"] / 2, BOX["width"] / 2))

    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    panels = [(axes[0], tr, ALL_GOALS, rows, LABELS, "The six goals (nominal push)"),
              (axes[1], tro, ALL_GOALS[:1], rowso, "a", "Obstacle case, goal (2, 1)")]
    for ax, traj, goals, rr, labels, title in panels:
        for i, g in enumerate(goals):
            col = colours[i % len(colours)]
            rob = to_task_frame(START, traj.robot_W[i])
            box = to_task_frame(START, traj.object_W[i])
            ax.plot(rob[:, 0], rob[:, 1], "--", color=col, lw=1)
            ax.plot(box[:, 0], box[:, 1], "-", color=col, lw=1.8)
            end = len(box) - 1
            ax.add_patch(Polygon(box_corners(box[end]), closed=True, fill=False,
                                 ec=col, lw=1))
            ax.plot(*g, marker="*", ms=12, color=col, ls="none")
            status = "reached" if rr[i]["success"] else f"{rr[i]['final_distance']:.2f} m left"
            ax.annotate(f"{labels[i]} ({status})", g, xytext=(6, 6),
                        textcoords="offset points", fontsize=8, color=col)
        ax.add_patch(Polygon(box_corners(to_task_frame(START, traj.object_W[0, 0])),
                             closed=True, fill=False, ec="k", lw=1))
        ax.plot(*START[:2], "ks", ms=5)
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlabel(r"$x$ in W [m]")
        ax.set_ylabel(r"$y$ in W [m]")
        ax.grid(alpha=0.3)
    ax = axes[1]
    ax.add_patch(Ellipse((obstacle.x, obstacle.y), 2 * obstacle.a, 2 * obstacle.b,
                         angle=np.degrees(obstacle.theta), fc="0.6", ec="k"))
    for r, ls in zip(omp.problem.radii, (":", "-."), strict=True):
        ax.add_patch(Ellipse((obstacle.x, obstacle.y), 2 * (obstacle.a + r),
                             2 * (obstacle.b + r), angle=np.degrees(obstacle.theta),
                             fill=False, ec="0.4", ls=ls, lw=0.8))
    for a in axes:
        a.set_xlim(-2.6, 2.6)
        a.set_ylim(-1.8, 2.2)
    axes[0].plot([], [], "k--", lw=1, label="robot (wheel axis)")
    axes[0].plot([], [], "k-", lw=1.8, label="box centre")
    axes[0].legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"\nwrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="shorter runs")
    p.add_argument("--plot", metavar="FILE", help="draw the six goals and the obstacle case")
    args = p.parse_args()
    t0 = time.perf_counter()
    results = robustness(12.0 if args.quick else 16.0)
    for title, name, rows in results:
        if name.startswith("robust") or name.startswith("centre"):  # guaranteed for the truth
            assert all(r["max_slide"] < 1e-6 for r in rows), f"{title}, {name}: the box slid"
    if args.plot:
        plot(args.plot, 30.0)
    print(f"\ntotal {time.perf_counter() - t0:.1f} s wall")


if __name__ == "__main__":
    main()
