"""Exact-limit-surface bounds: one configuration, and a batch without a Python loop.

Run: python benchmarks/bench_exact.py [--n 2000]

Targets (issue #4): one configuration under 50 ms; batches evaluated without a Python
loop over configurations (chunks of EXACT_CHUNK configurations are processed together).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds


def best_of(fn, repeat=5):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=2000)
    n = p.parse_args().n
    mu = np.tan(np.radians(12.0))
    cases = {
        "full face": (-0.24, 0.24),
        "short contact": (-0.24, 0.02),
        "point contact": (0.02, 0.02),
    }
    for name, contact in cases.items():
        t = best_of(lambda c=contact: compute_curvature_bounds(
            mu, 0.66, depth=0.32, width=0.48, contact=c, limit_surface="exact"))
        print(f"one configuration, {name:14s} {t * 1e3:7.2f} ms   target < 50 ms   "
              f"{'met' if t < 0.05 else 'MISSED'}")
    legs = PushConfiguration.from_pressure(PressureDistribution.point_supports(
        [(-0.14, -0.22), (-0.14, 0.22), (0.14, -0.22), (0.14, 0.22)], [1, 1, 3, 3],
        depth=0.32, width=0.48), mu, 0.66)
    t = best_of(lambda: compute_curvature_bounds(legs))
    print(f"one configuration, four legs     {t * 1e3:7.2f} ms")
    rng = np.random.default_rng(0)
    y1 = rng.uniform(-0.24, 0.0, n)
    args = dict(d_ro=rng.uniform(0.3, 2.0, n), y_o=rng.uniform(-0.1, 0.1, n), depth=0.32,
                width=0.48, contact=np.c_[y1, rng.uniform(y1, 0.24)], limit_surface="exact")
    m = rng.uniform(0.05, 1.0, n)
    t = best_of(lambda: compute_curvature_bounds(m, **args), repeat=1)
    print(f"batch of {n} configurations       {t:7.2f} s = {t / n * 1e3:.2f} ms per configuration")


if __name__ == "__main__":
    main()
