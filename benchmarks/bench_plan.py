"""Solve time per MPC step, per solver, in a receding-horizon loop on the paper's goals.

Run: python benchmarks/bench_plan.py [--steps 100]

Target (issue #14): median <= 2 ms and p95 <= 5 ms for N = 20 with the fastest reliable
solver. The loop is the controller's (20 Hz, warm start from the plan shifted by the
period, the shifted plan on a failure) with the robot moved by its own model (exact
arcs), so it times the solver alone; the closed loop with the simulator is in
examples/paper_experiments.py. It also counts failures with the paper's plain norm
(smoothing 0) against the smoothed one, and a cold start against the warm one.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone import PushConfiguration
from motioncone.planning import StablePushingMPC

MU = float(np.tan(np.radians(12.0)))
PUSH = PushConfiguration(MU, 0.66, depth=0.32, width=0.48)
START = np.array([-2.0, 1.0, 0.0, 0.0, 0.0])
GOALS = [(2, 1), (2, 0), (2, -1), (0, 1), (0, 0), (0, -1)]
PERIOD = 0.05


def arc(state, v, w, h):
    x, y, th = state[:3]
    if abs(w) < 1e-12:
        return np.array([x + v * h * np.cos(th), y + v * h * np.sin(th), th, v, w])
    r = v / w
    return np.array([x + r * (np.sin(th + w * h) - np.sin(th)),
                     y - r * (np.cos(th + w * h) - np.cos(th)), th + w * h, v, w])


def loop(mpc, goal, steps, warm_start=True):
    state, plan, times, fails = START.copy(), None, [], 0
    for _ in range(steps):
        warm = plan.shifted(PERIOD, mpc.problem.dt) if plan is not None else None
        sol = mpc.solve(state, goal, warm if warm_start else None)
        times.append(sol.solve_time)
        if sol.success:
            plan = sol
        else:
            fails += 1
            plan = warm
        a = plan.inputs[0] if plan is not None else np.zeros(2)
        v = float(np.clip(state[3] + a[0] * PERIOD, 0.0, mpc.limits.v_max))
        w = float(np.clip(state[4] + a[1] * PERIOD, -1.0, 1.0))
        v, w = (float(c) for c in mpc.bounds.project(v, w))
        state = arc(state, v, w, PERIOD)
    return np.array(times) * 1e3, fails


def report(name, mpc, steps, **kw):
    times, fails, t0 = [], 0, time.perf_counter()
    for g in GOALS:
        t, f = loop(mpc, np.array(g, float), steps, **kw)
        times.append(t)
        fails += f
    t = np.concatenate(times)
    print(f"{name:<34} median {np.median(t):6.2f} ms  p95 {np.percentile(t, 95):6.2f} ms  "
          f"max {t.max():7.2f} ms  failures {fails:4d}/{t.size}  "
          f"({time.perf_counter() - t0:.1f} s)")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=100, help="steps per goal (20 Hz)")
    steps = p.parse_args().steps
    print(f"N = 20, dt = 0.1 s, six goals x {steps} steps at 20 Hz")
    for solver in ("fatrop", "ipopt"):
        report(f"{solver}, smoothed norm, warm", StablePushingMPC(PUSH, solver=solver), steps)
        report(f"{solver}, plain norm, warm",
               StablePushingMPC(PUSH, solver=solver, smoothing=0.0), steps)
    report("fatrop, smoothed norm, cold", StablePushingMPC(PUSH), steps, warm_start=False)
    report("ipopt, smoothed norm, cold", StablePushingMPC(PUSH, solver="ipopt"), steps,
           warm_start=False)


if __name__ == "__main__":
    main()
