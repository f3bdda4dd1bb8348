"""Solve time per MPC step, per solver and option set, in a receding-horizon loop.

Run: python benchmarks/bench_plan.py [--steps 100] [--rounds 1] [--no-jit] [--quick]

Target (issue #14 item 8): median <= 2 ms and p95 <= 5 ms per step for N = 20 with the
fastest reliable solver. The loop is the controller's (20 Hz, warm start from the plan
shifted by the period, the shifted plan on a failure) on the paper's six goals from
(-2, 1) facing +x, with the robot moved by its own model (exact arcs), so it times the
solver alone; the closed loop with the simulator is in examples/paper_experiments.py.

Every row runs in lockstep with the others (step k of every row, then step k + 1), so
the load of the shared machine falls on all rows alike; the load average is printed
before and after. Columns: ``solve`` is the solver call alone, ``step`` the whole
``StablePushingMPC.solve`` (argument packing and unpacking included) plus the shift of
the warm start, ``cpu`` the same step in this thread's CPU time (what the step costs
when the process is not descheduled by the other jobs of the machine). Failures are
split into the four goals the local NMPC can reach (a-d) and the two it cannot (e, f:
inside the box's minimum turning circle); ``fallback`` counts the steps the SQP row
handed to fatrop (then counted as failures only if fatrop failed too). ``dev``
is the largest difference of the first planned input (m/s^2, rad/s^2) from a tightly
converged IPOPT solve (tolerance 1e-10, cold) of the same step, on 1 step in 10, per
group of goals: what a looser tolerance costs in what is applied (for the untracked
problem). The tracking rows follow the shortest stable-pushing path to each goal
(``shortest_push_path``, loops included for e and f) as ``MPCController`` does.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from motioncone import PushConfiguration
from motioncone.cases import PAPER_GOALS, PAPER_MU, PAPER_START
from motioncone.planning import StablePushingMPC, shortest_push_path
from motioncone.planning.closed_loop import REFERENCE_SPEED_FRACTION, ReferencePath

#: The paper's push without its bumper (the NMPC's problem does not see the bumper).
PUSH = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
START = np.array([*PAPER_START, 0.0, 0.0])
GOALS = PAPER_GOALS
REACHABLE = 4  # goals a-d; e and f lie inside the box's minimum turning circle
PERIOD = 0.05
TARGET = (2.0, 5.0)  # median, p95, ms


def arc(state, v, w, h):
    """The robot moved by ``h`` seconds of the arc ``(v, w)``."""
    x, y, th = state[:3]
    if abs(w) < 1e-12:
        return np.array([x + v * h * np.cos(th), y + v * h * np.sin(th), th, v, w])
    r = v / w
    return np.array([x + r * (np.sin(th + w * h) - np.sin(th)),
                     y - r * (np.cos(th + w * h) - np.cos(th)), th + w * h, v, w])


def rows(jit, quick):
    """(name, kwargs, warm) of every row; the first is the library's default."""
    out = [("fatrop (default: tol 1e-6)", {}, True),
           ("fatrop, tol 1e-7", dict(tolerance=1e-7), True),
           ("fatrop, tol 1e-8 (fatrop's own)", dict(tolerance=1e-8), True),
           ("fatrop, tol 1e-6, mu_init 1e-3", dict(solver_options=dict(mu_init=1e-3)), True),
           ("fatrop, tol 1e-6, cold start", {}, False),
           ("ipopt, tol 1e-6", dict(solver="ipopt"), True),
           ("ipopt, tol 1e-8", dict(solver="ipopt", tolerance=1e-8), True),
           ("ipopt, tol 1e-6, warm_start_init_point",
            dict(solver="ipopt", solver_options=dict(
                warm_start_init_point="yes", mu_init=1e-3, warm_start_bound_push=1e-6,
                warm_start_mult_bound_push=1e-6)), True),
           ("fatrop, tol 1e-8, plain norm", dict(tolerance=1e-8, smoothing=0.0), True),
           ("sqp (qrqp; fatrop fallback), tol 1e-6", dict(solver="sqp"), True),
           ("fatrop, tracking the shortest path", dict(), "track"),
           ("sqp, tracking the shortest path", dict(solver="sqp"), "track")]
    if quick:
        out = out[:1] + out[5:6]
    if jit:
        out[1:1] = [("fatrop, tol 1e-6, jit -O2", dict(jit=True), True)]
        if not quick:
            out.append(("ipopt, tol 1e-6, jit -O2", dict(solver="ipopt", jit=True), True))
    return out


def step(run, goal, exact, check):
    """One receding-horizon step of one row; returns its record."""
    mpc, state, plan = run["mpc"], run["state"], run["plan"]
    t0, c0 = time.perf_counter(), time.thread_time()
    warm = plan.shifted(PERIOD, mpc.problem.dt) if plan is not None and run["warm"] else None
    sol = mpc.solve(state, goal, warm, track(run, state))
    total, cpu = time.perf_counter() - t0, time.thread_time() - c0
    run["solve"].append(sol.solve_time * 1e3)
    run["step"].append(total * 1e3)
    run["cpu"].append(cpu * 1e3)
    if sol.success:
        run["plan"] = sol
        if check and run.get("path") is None:
            ref = exact.solve(state, goal)
            if ref.success:
                i = int(run["goal"] >= REACHABLE)
                dev = float(np.abs(sol.inputs[0] - ref.inputs[0]).max())
                run["dev"][i] = max(run["dev"][i], dev)
    else:
        run["fails"][run["goal"] >= REACHABLE] += 1
        run["plan"] = warm
    plan = run["plan"]
    a = plan.inputs[0] if plan is not None else np.zeros(2)
    lim = mpc.limits
    v = float(np.clip(state[3] + a[0] * PERIOD, 0.0, lim.v_max))
    w = float(np.clip(state[4] + a[1] * PERIOD, -lim.omega_max, lim.omega_max))
    v, w = (float(c) for c in mpc.bounds.project(v, w))
    run["state"] = arc(state, v, w, PERIOD)


def track(run, state):
    """The controller's tracking reference (``MPCController``'s rule) or None."""
    path = run.get("path")
    if path is None:
        return None
    mpc = run["mpc"]
    prob, speed = mpc.problem, REFERENCE_SPEED_FRACTION * mpc.limits.v_max
    run["s"] = path.progress(mpc.object_position(state), since=run["s"],
                             window=mpc.limits.v_max * prob.horizon * prob.dt)
    return path.at(run["s"] + speed * prob.dt * np.arange(1, prob.horizon + 1))


def measure(specs, steps, rounds):
    """Every row over every goal and step, in lockstep; returns the runs."""
    exact = StablePushingMPC(PUSH, solver="ipopt", tolerance=1e-10)
    runs = []
    for name, kw, warm in specs:
        t0 = time.perf_counter()
        mpc = StablePushingMPC(PUSH, **kw)
        dev = [float("nan")] * 2 if warm == "track" else [0.0, 0.0]  # not measured
        runs.append(dict(name=name, mpc=mpc, warm=warm, build=time.perf_counter() - t0,
                         solve=[], step=[], cpu=[], fails=[0, 0], dev=dev))
    for _ in range(rounds):
        for gi, g in enumerate(GOALS):
            goal = np.array(g, dtype=float)
            for run in runs:
                run.update(state=START.copy(), plan=None, goal=gi, s=0.0, path=None)
                if run["warm"] == "track":  # the global path to the goal, at the bounds
                    run["path"] = ReferencePath.from_path(shortest_push_path(
                        PUSH, START[:3], goal, bounds=run["mpc"].bounds))
            for k in range(steps):
                for run in runs:
                    step(run, goal, exact, check=k % 10 == 5)
    return runs


def report(runs, steps, rounds):
    """The table: one row per solver and option set."""
    n = len(GOALS) * steps * rounds
    print(f"{'solver / options':<42} {'build s':>7} {'median':>7} {'p95':>7} {'max':>7} "
          f"{'step med':>8} {'step p95':>8} {'cpu med':>7} {'cpu p95':>7} {'fail a-d':>9} "
          f"{'fail e-f':>9} {'fallback':>8} {'dev a-d':>8} {'dev e-f':>8} "
          f"{'median/2ms':>10} {'p95/5ms':>8}")
    for r in runs:
        t, s, c = np.array(r["solve"]), np.array(r["step"]), np.array(r["cpu"])
        med, p95 = np.median(t), np.percentile(t, 95)
        print(f"{r['name']:<42} {r['build']:7.2f} {med:7.2f} {p95:7.2f} {t.max():7.2f} "
              f"{np.median(s):8.2f} {np.percentile(s, 95):8.2f} "
              f"{np.median(c):7.2f} {np.percentile(c, 95):7.2f} "
              f"{r['fails'][0]:4d}/{n * REACHABLE // len(GOALS):<4d} "
              f"{r['fails'][1]:4d}/{n * (len(GOALS) - REACHABLE) // len(GOALS):<4d} "
              f"{r['mpc'].fallbacks:8d} {r['dev'][0]:8.1e} {r['dev'][1]:8.1e} "
              f"{med / TARGET[0]:10.2f} {p95 / TARGET[1]:8.2f}")
    print("times in ms; median/2ms and p95/5ms <= 1 meet the target (issue #14 item 8)")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=100, help="steps per goal (20 Hz)")
    p.add_argument("--rounds", type=int, default=1, help="repetitions of the six goals")
    p.add_argument("--no-jit", action="store_true", help="skip the compiled (gcc) rows")
    p.add_argument("--quick", action="store_true", help="only the default fatrop and ipopt")
    a = p.parse_args()
    print(f"N = 20, dt = 0.1 s, six goals x {a.steps} steps at 20 Hz x {a.rounds} round(s); "
          f"{os.cpu_count()} cores, load average before {os.getloadavg()}")
    runs = measure(rows(not a.no_jit, a.quick), a.steps, a.rounds)
    print(f"load average after {os.getloadavg()}")
    report(runs, a.steps, a.rounds)


if __name__ == "__main__":
    main()
