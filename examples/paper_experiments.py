"""The paper's experiments (Sec. V) in closed loop against motioncone's simulator.

Run: python examples/paper_experiments.py [--quick] [--no-body]

The stable-pushing NMPC (N = 20, dt = 0.1 s, weights 1, 0.1, 0.1) pushes the paper's
0.32 x 0.48 box (theta_mu = 12 deg, d_ro = 0.66, a 0.67 m bumper) from (-2, 1) facing
+x to each of the six goals at 20 Hz; then the obstacle case, the ablation without the
sticking constraint and the reactive baseline on the same goals. Every number is
measured here by the simulator (success: the box within 0.1 m of its goal).

The simulator is given the Husky's body (``BODY``): the paper's 0.97 x 0.67 m rectangle
centred on the robot's centre (the wheel axis, from which d_ro = 0.66 is measured), so
its front is 0.485 m ahead; the box's face, and so the bumper line, is 0.66 - 0.16 =
0.50 m ahead, so the body behind the bumper line is 0.985 m long and 0.67 m wide
(the bumper's width). The box cannot pass through it. The reactive baseline
repositions around the box (``motioncone.planning.baseline.reactive_push``).
``--no-body`` runs everything without the body (the earlier measurements).

Without flags the script takes ~15 s; ``--quick`` shortens the NMPC runs.
Needs the ``plan`` extra (CasADi); without it the script says so and exits.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import HUSKY_BODY, PAPER_GOALS, PAPER_PUSH, PAPER_START
from motioncone.sim import RobotBody

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import EllipticalObstacle, StablePushingMPC
from motioncone.planning.baseline import (
    BACK_TIME,
    CLEARANCE,
    ORBIT_GAIN,
    ORBIT_MARGIN,
    keep_out_radius,
    reactive_push,
)
from motioncone.planning.closed_loop import (
    MPCController,
    obstacle_clearance,
    push_metrics,
    to_task_frame,
)

PUSH = PAPER_PUSH
START = PAPER_START
GOALS = np.array(PAPER_GOALS)
LABELS = "abcdef"
PERIOD = 0.05  # 20 Hz
#: The Husky behind its bumper line (module docstring); None with --no-body.
BODY: RobotBody | None = HUSKY_BODY


def run(controller, goals, duration):
    tr = simulate_push(PUSH, v=np.zeros(len(goals)), duration=duration, dt=PERIOD,
                       controller=controller, body=BODY)
    rows = push_metrics(tr, goals, start=START, bounds=compute_curvature_bounds(PUSH),
                        records=controller.records)
    for i, r in enumerate(rows):  # what push_metrics does not give: the body, the contact
        lost = np.flatnonzero(tr.contact[i] == 0)
        r["contact_lost"] = float(tr.t[lost[0]]) if lost.size else float("nan")
        r["blocked"] = int(tr.blocked[i].sum())
    return tr, rows


def table(title, labels, goals, rows, extra=None):
    print(f"\n{title}")
    head = (f"{'goal':>12} {'reached':>7} {'final m':>7} {'time s':>6} {'dist m':>6} "
            f"{'slide m':>7} {'1st slip':>8} {'lost at':>7} {'|k|/bnd':>7} {'viol':>7} "
            f"{'fails':>5} {'blocked':>7}")
    print(head + ("" if extra is None else f" {extra[0]:>5}"))
    for i, (lab, g, r) in enumerate(zip(labels, goals, rows, strict=True)):
        line = (f"{lab} ({g[0]:+.0f},{g[1]:+.0f})".rjust(12)
                + f" {str(r['success']):>7} {r['final_distance']:7.3f} {r['time']:6.1f}"
                f" {r['distance']:6.2f} {r['max_slide']:7.3f} {r['first_slip']:8.2f}"
                f" {r['contact_lost']:7.2f} {r['max_k_ratio']:7.3f} {r['max_violation']:7.1e}"
                f" {r['failures']:5d} {r['blocked']:7d}")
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
    level = min(obstacle.disc_level(robot[:, 0], robot[:, 1], mpc.problem.radii[0]).min(),
                obstacle.disc_level(box[:, 0], box[:, 1], mpc.problem.radii[1]).min())
    gap = [float(obstacle_clearance(p[:, :2], r, [obstacle]).min())
           for p, r in ((robot, mpc.problem.radii[0]), (box, mpc.problem.radii[1]))]
    print(f"smallest level of the NMPC's obstacle constraint over the run: {level:.3f} "
          f"(>= 1: the constraint held); the discs' true clearance: robot {gap[0] * 1e3:+.2f} "
          f"mm, box {gap[1] * 1e3:+.2f} mm (the constraint is conservative: an ellipse "
          f"holding the ellipse plus the disc)")
    assert level >= 1 - 1e-6 and min(gap) >= 0, "a disc overlapped the obstacle"


def ablation(duration):
    goals = GOALS[[1, 2, 4]]
    mpc = StablePushingMPC(PUSH, sticking=False)
    ctrl = MPCController(mpc, goals, start=START, period=PERIOD)
    _, rows = run(ctrl, goals, duration)
    table("Ablation: NMPC without the sticking constraint (|k| / bound against the true "
          "bounds)", ["b", "c", "e"], goals, rows)


def reactive(duration):
    body = "no body" if BODY is None else (
        f"body {BODY.length} x {BODY.width} m, keep-out {keep_out_radius(PUSH, BODY):.3f} m")
    print(f"\nReactive baseline (PID on the alignment angle, repositioning; {body}), "
          f"{duration:.0f} s")
    print(f"{'goal':>12} {'reached':>7} {'final m':>7} {'time s':>6} {'dist m':>6} "
          f"{'slid m':>6} {'repos':>5} {'bumps':>5} {'blocked':>7} faces")
    rows = []
    for lab, g in zip(LABELS, GOALS, strict=True):
        res = reactive_push(PUSH, g, duration=duration, start=START, body=BODY,
                            period=PERIOD)
        r = res.metrics()
        rows.append(r)
        print(f"{lab} ({g[0]:+.0f},{g[1]:+.0f})".rjust(12)
              + f" {str(r['success']):>7} {r['final_distance']:7.3f} {r['time']:6.1f}"
              f" {r['distance']:6.2f} {r['slid']:6.2f} {r['repositions']:5d} {r['bumps']:5d}"
              f" {r['blocked_steps']:7d} {','.join(map(str, res.faces))}")
    return rows


def comparison(nmpc, react, horizon):
    """The paper's comparison table (Table II), with what was measured here."""
    def mean(rows, key):
        hit = [r[key] for r in rows[3:] if r["success"]]
        return f"{np.mean(hit):.2f}" if hit else "-"

    n = horizon
    print("\nComparison (the paper's Table II and its text; d, e, f = the paper's three "
          "hardest goals, means over the reached ones):")
    print(f"{'':>10} {'reached a-f':>11} {'reached d,e,f':>13} {'dist m d-f':>10} "
          f"{'time s d-f':>10} {'hyper-par.':>10} {'dec. var./step':>14}")
    for name, rows, hyper, dv in (
            ("NMPC", nmpc, "1 (k'=-k'')", f"7 ({7 * n + 5} / NLP)"),
            ("reactive", react, "5", "0")):
        print(f"{name:>10} {sum(r['success'] for r in rows):>9}/6 "
              f"{sum(r['success'] for r in rows[3:]):>11}/3 {mean(rows, 'distance'):>10} "
              f"{mean(rows, 'time'):>10} {hyper:>10} {dv:>14}")
    print("  (the paper: NMPC 1 hyper-parameter, 7 decision variables, 6.53 m, 13.2 s; "
          "reactive 5, -, 8.53 m, 58.4 s, success 100 %, 60 %, 0 %)")
    print(f"  the reactive baseline's fixed constants (not tuned, not counted): back-off "
          f"{BACK_TIME} s, clearance {CLEARANCE} m, orbit gain {ORBIT_GAIN} 1/m, orbit "
          f"margin {ORBIT_MARGIN} m, heading/arrival tolerances")


def main():
    global BODY
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="shorter NMPC runs")
    p.add_argument("--no-body", action="store_true",
                   help="no robot body in the simulator (the earlier measurements)")
    args = p.parse_args()
    quick = args.quick
    if args.no_body:
        BODY = None
    print(f"robot body: {BODY}")
    nmpc = nmpc_goals(12.0 if quick else 30.0)
    obstacle_case(12.0 if quick else 30.0)
    ablation(6.0 if quick else 20.0)
    react = reactive(90.0)
    comparison(nmpc, react, 20)  # StablePushingMPC's default horizon, the paper's


if __name__ == "__main__":
    main()
