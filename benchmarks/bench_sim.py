"""Simulator throughput: 1000 arcs of 400 steps through the batched path.

Run: python benchmarks/bench_sim.py [--arcs 1000]

Target (issue #5): under 2 s. The batch advances in lockstep (a loop over time steps, none
over configurations); a loop of single-arc calls is timed on a sample for the ratio.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone.sim import slide_after_arc

MU = float(np.tan(np.radians(12.0)))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--arcs", type=int, default=1000)
    n = p.parse_args().arcs
    k = np.linspace(-0.6, 0.6, n)
    contact = np.c_[np.full(n, -0.24), np.linspace(-0.05, 0.24, n)]
    t0 = time.perf_counter()
    batched = slide_after_arc(MU, 0.66, depth=0.32, width=0.48, contact=contact, k=k)
    t_batch = time.perf_counter() - t0
    m = min(20, n)
    t0 = time.perf_counter()
    loop = [slide_after_arc(MU, 0.66, depth=0.32, width=0.48, contact=contact[i], k=k[i])
            for i in range(m)]
    t_loop = (time.perf_counter() - t0) / m * n
    same = np.allclose(loop, batched[:m], rtol=1e-12, atol=1e-15)
    print(f"{n} arcs x 400 steps, batched: {t_batch:6.2f} s   target < 2 s   "
          f"{'met' if t_batch < 2 else 'MISSED'}")
    print(f"one arc at a time (scaled from {m}): {t_loop:6.2f} s   ratio {t_loop / t_batch:5.1f}x")
    print(f"batch equals loop: {same}")


if __name__ == "__main__":
    main()
