"""The paper's experiments (Sec. V) in closed loop against motioncone's simulator.

Run: python examples/paper_experiments.py [--quick]

The stable-pushing NMPC (N = 20, dt = 0.1 s, weights 1, 0.1, 0.1) pushes the paper's
0.32 x 0.48 box (theta_mu = 12 deg, d_ro = 0.66, a 0.67 m bumper) from (-2, 1) facing
+x to each of the six goals at 20 Hz; then the obstacle case, the ablation without the
sticking constraint and the reactive baseline on the same goals. Every number is
measured here by the simulator (success: the box within 0.1 m of its goal). ``--quick``
shortens the runs (for the example test); without it the script takes ~30 s.
Needs the ``plan`` extra (CasADi); without it the script says so and exits.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from motioncone import PushConfiguration, compute_curvature_bounds, simulate_push

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import EllipticalObstacle, StablePushingMPC
from motioncone.planning.baseline import ReactivePushController
from motioncone.planning.closed_loop import MPCController, push_metrics, to_task_frame

MU = float(np.tan(np.radians(12.0)))
PUSH = PushConfiguration(MU, 0.66, depth=0.32, width=0.48, bumper=(-0.335, 0.335))
START = (-2.0, 1.0, 0.0)
GOALS = np.array([(2, 1), (2, 0), (2, -1), (0, 1), (0, 0), (0, -1)], dtype=float)
LABELS = "abcdef"
PERIOD = 0.05  # 20 Hz


def run(controller, goals, duration):
    tr = simulate_push(PUSH, v=np.zeros(len(goals)), duration=duration, dt=PERIOD,
                       controller=controller)
    return tr, push_metrics(tr, goals, start=START, bounds=compute_curvature_bounds(PUSH),
                            records=controller.records)


def table(title, labels, goals, rows, extra=None):
    print(f"\n{title}")
    head = (f"{'goal':>12} {'reached':>7} {'final m':>7} {'time s':>6} {'dist m':>6} "
            f"{'slide m':>7} {'1st slip':>8} {'|k|/bnd':>7} {'viol':>7} {'fails':>5}")
    print(head + ("" if extra is None else f" {extra[0]:>5}"))
    for i, (lab, g, r) in enumerate(zip(labels, goals, rows, strict=True)):
        line = (f"{lab} ({g[0]:+.0f},{g[1]:+.0f})".rjust(12)
                + f" {str(r['success']):>7} {r['final_distance']:7.3f} {r['time']:6.1f}"
                f" {r['distance']:6.2f} {r['max_slide']:7.3f} {r['first_slip']:8.2f}"
                f" {r['max_k_ratio']:7.3f} {r['max_violation']:7.1e} {r['failures']:5d}")
        print(line + ("" if extra is None else f" {extra[1][i]:5d}"))


def reachable_in_one_arc(goal, k_max):
    """|k| of the one arc that carries the box (d_ro ahead) from the start to the goal."""
    gx, gy = goal[0] - START[0], goal[1] - START[1]
    return abs(2 * gy / (gx**2 + gy**2 - 0.66**2)) <= k_max


def nmpc_goals(duration):
    mpc = StablePushingMPC(PUSH)
    ctrl = MPCController(mpc, GOALS, start=START, period=PERIOD)
    t0 = time.perf_counter()
    tr, rows = run(ctrl, GOALS, duration)
    table(f"NMPC with the sticking constraint (k in [{float(mpc.bounds.k_min):.4f}, "
          f"{float(mpc.bounds.k_max):.4f}]), {duration:.0f} s ({time.perf_counter() - t0:.1f} s "
          "wall)", LABELS, GOALS, rows)
    times = np.concatenate([r.solve_times for r in ctrl.records]) * 1e3
    print(f"solve time per step (fatrop): median {np.median(times):.2f} ms, p95 "
          f"{np.percentile(times, 95):.2f} ms, max {times.max():.2f} ms over {times.size}")
    for lab, g, r in zip(LABELS, GOALS, rows, strict=True):
        if not r["success"]:
            one = reachable_in_one_arc(g, float(mpc.bounds.k_max))
            print(f"goal {lab} not reached: one sticking arc to it "
                  f"{'exists' if one else 'does not exist (inside the minimum turning circle)'}")
    assert all(r["max_slide"] < 1e-6 for r in rows), "the NMPC slid the box"
    assert all(r["max_k_ratio"] <= 1 + 1e-6 for r in rows)
    return rows


def obstacle_case(duration):
    goal = np.array([[2.0, 1.0]])
    obstacle = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
    mpc = StablePushingMPC(PUSH, obstacles=[obstacle])
    ctrl = MPCController(mpc, goal, start=START, period=PERIOD)
    tr, rows = run(ctrl, goal, duration)
    table(f"NMPC around an obstacle at ({obstacle.x}, {obstacle.y}), semi-axes "
          f"({obstacle.a}, {obstacle.b}); robot disc {mpc.problem.radii[0]} m, box disc "
          f"{mpc.problem.radii[1]:.3f} m", ["obstacle"], goal, rows)
    robot = to_task_frame(START, tr.robot_W[0])
    box = to_task_frame(START, tr.object_W[0])
    clear = min(obstacle.level(robot[:, 0], robot[:, 1], mpc.problem.radii[0]).min(),
                obstacle.level(box[:, 0], box[:, 1], mpc.problem.radii[1]).min())
    print(f"smallest obstacle level of the discs over the run: {clear:.3f} (>= 1: clear)")


def ablation(duration):
    goals = GOALS[[1, 2, 4]]
    mpc = StablePushingMPC(PUSH, sticking=False)
    ctrl = MPCController(mpc, goals, start=START, period=PERIOD)
    _, rows = run(ctrl, goals, duration)
    table("Ablation: NMPC without the sticking constraint (|k| / bound against the true "
          "bounds)", ["b", "c", "e"], goals, rows)


def reactive(duration):
    ctrl = ReactivePushController(GOALS, d_ro=0.66, bumper_half_width=0.335, start=START,
                                  period=PERIOD)
    _, rows = run(ctrl, GOALS, duration)
    table("Reactive baseline (PID on the alignment angle, repositioning; 5 hyper-parameters)",
          LABELS, GOALS, rows, extra=("repos", ctrl.contacts_lost))
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="shorter runs, for the tests")
    quick = p.parse_args().quick
    nmpc = nmpc_goals(12.0 if quick else 30.0)
    obstacle_case(12.0 if quick else 30.0)
    ablation(6.0 if quick else 20.0)
    react = reactive(20.0 if quick else 90.0)
    print("\nGoals d, e, f (the paper's three hardest), mean over the reached ones:")
    for name, rows in (("NMPC", nmpc), ("reactive", react)):
        hit = [r for r in rows[3:] if r["success"]]
        if hit:
            print(f"  {name:>8}: {len(hit)}/3 reached, {np.mean([r['distance'] for r in hit]):.2f}"
                  f" m, {np.mean([r['time'] for r in hit]):.1f} s")
        else:
            print(f"  {name:>8}: 0/3 reached")
    print("  (the paper: NMPC 6.53 m, 13.2 s; reactive 8.53 m, 58.4 s)")


if __name__ == "__main__":
    main()
