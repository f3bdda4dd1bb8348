"""Simulator throughput: 1000 arcs of 400 steps through the batched path, and the cost
of closing the loop.

Run: python benchmarks/bench_sim.py [--arcs 1000] [--seconds 60]

Target (issue #5): under 2 s. The batch advances in lockstep (a loop over time steps, none
over configurations); a loop of single-arc calls is timed on a sample for the ratio.

Target (issue #18): a closed loop, a 60 s push simulated at 100 Hz with a controller at
20 Hz (given the state, its command held in between), costs at most twice the open-loop
simulation of the same length. Both are timed in turns in one run (best of three), so
the ratio is fair on a shared machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.sim import SimState, simulate_push, slide_after_arc

MU = PAPER_MU
PUSH = PushConfiguration.from_bumper(MU, 0.66, depth=0.32, width=0.48, bumper_width=0.48)


def closed_loop_ratio(seconds: float) -> tuple[float, float]:
    """Best-of-three times of the open and the closed loop of one push, seconds."""
    bounds = compute_curvature_bounds(PUSH)
    goal = np.array([40.0, 20.0])  # out of reach: both run the whole duration

    def controller(state: SimState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        dx, dy = goal - state.robot_W[:2]
        heading = np.arctan2(dy, dx) - state.robot_W[2]
        v, w = bounds.project(0.1, 0.1 * 2.0 * np.sin(heading), margin=0.05)
        return v, w, np.hypot(*(goal - state.object_W[:2])) < 0.01

    times: dict[str, list[float]] = {"open": [], "closed": []}
    for _ in range(3):
        for kind in times:
            t0 = time.perf_counter()
            if kind == "open":
                tr = simulate_push(PUSH, v=0.1, omega=0.02, duration=seconds, dt=0.01)
            else:
                tr = simulate_push(PUSH, duration=seconds, dt=0.01, controller=controller,
                                   control_period=0.05)
            times[kind].append(time.perf_counter() - t0)
            if tr.stopped:
                raise RuntimeError("the closed loop stopped early: the ratio would flatter it")
    return min(times["open"]), min(times["closed"])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--arcs", type=int, default=1000)
    p.add_argument("--seconds", type=float, default=60.0)
    args = p.parse_args()
    n = args.arcs
    k = np.linspace(-0.6, 0.6, n)
    contact = np.c_[np.full(n, -0.24), np.linspace(-0.05, 0.24, n)]
    t0 = time.perf_counter()
    batched = slide_after_arc(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                                contact=contact), k=k)
    t_batch = time.perf_counter() - t0
    m = min(20, n)
    t0 = time.perf_counter()
    loop = [slide_after_arc(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                              contact=contact[i]), k=k[i])
            for i in range(m)]
    t_loop = (time.perf_counter() - t0) / m * n
    same = np.allclose(loop, batched[:m], rtol=1e-12, atol=1e-15)
    print(f"{n} arcs x 400 steps, batched: {t_batch:6.2f} s   target < 2 s   "
          f"{'met' if t_batch < 2 else 'MISSED'}")
    print(f"one arc at a time (scaled from {m}): {t_loop:6.2f} s   ratio {t_loop / t_batch:5.1f}x")
    print(f"batch equals loop: {same}")
    t_open, t_closed = closed_loop_ratio(args.seconds)
    ratio = t_closed / t_open
    print(f"{args.seconds:g} s push at 100 Hz: open loop {t_open:6.2f} s, closed loop (20 Hz "
          f"control) {t_closed:6.2f} s   ratio {ratio:4.2f}   target <= 2   "
          f"{'met' if ratio <= 2 else 'MISSED'}")


if __name__ == "__main__":
    main()
