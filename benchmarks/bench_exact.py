"""The exact limit surface against the ellipsoid: bounds (one and a batch) and the simulator.

Run: python benchmarks/bench_exact.py [--n 4000] [--arcs 1000] [--repeat 5]

Targets (issue #12), each a ratio measured side by side in this one run (the machines are
shared and noisy: absolute times move, ratios less):

* exact bounds, batched, per configuration <= 1 x one scalar ellipsoidal call;
* exact bounds, one configuration <= 20 x one scalar ellipsoidal call;
* exact-surface simulator <= 10 x the ellipsoidal simulator (issue #5's benchmark: 1000
  arcs x 400 steps).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.sim import slide_after_arc

MU = PAPER_MU
HUSKY = dict(depth=0.32, width=0.48)


def best_of(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def per_call(fn, repeat, calls=200):
    """Best over ``repeat`` runs of the mean of ``calls`` calls."""
    return best_of(lambda: [fn() for _ in range(calls)], repeat) / calls


def verdict(ratio, target):
    return f"{ratio:7.2f}x   target <= {target:g}x   {'met' if ratio <= target else 'MISSED'}"


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=4000)
    p.add_argument("--arcs", type=int, default=1000)
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    n, rep = args.n, args.repeat
    t_ell = per_call(lambda: compute_curvature_bounds(MU, 0.66, **HUSKY), rep)
    print(f"ellipsoid, one scalar call            {t_ell * 1e6:8.1f} us")
    worst = 0.0
    for name, contact in {"full face": (-0.24, 0.24), "short contact": (-0.24, 0.02),
                          "point contact": (0.02, 0.02)}.items():
        t = per_call(lambda c=contact: compute_curvature_bounds(
            MU, 0.66, **HUSKY, contact=c, limit_surface="exact"), rep, calls=20)
        worst = max(worst, t)
        print(f"exact, one configuration, {name:13s}{t * 1e6:8.1f} us")
    legs = PushConfiguration.from_pressure(PressureDistribution.point_supports(
        [(-0.14, -0.22), (-0.14, 0.22), (0.14, -0.22), (0.14, 0.22)], [1, 1, 3, 3], **HUSKY),
        MU, 0.66)
    t = per_call(lambda: compute_curvature_bounds(legs), rep, calls=20)
    print(f"exact, one configuration, four legs  {t * 1e6:8.1f} us")
    rng = np.random.default_rng(0)
    y1 = rng.uniform(-0.24, 0.0, n)
    batch = dict(d_ro=rng.uniform(0.3, 2.0, n), y_o=rng.uniform(-0.1, 0.1, n), **HUSKY,
                 contact=np.c_[y1, rng.uniform(y1, 0.24)], limit_surface="exact")
    mu = rng.uniform(0.05, 1.0, n)
    t_batch = best_of(lambda: compute_curvature_bounds(mu, **batch), max(1, rep // 2)) / n
    print(f"exact, batch of {n} (mixed regimes)  {t_batch * 1e6:8.1f} us per configuration")
    print(f"(1) exact batched per configuration / ellipsoid scalar call: "
          f"{verdict(t_batch / t_ell, 1)}")
    print(f"(2) exact one configuration (worst) / ellipsoid scalar call: "
          f"{verdict(worst / t_ell, 20)}")
    arcs = args.arcs
    k = np.linspace(-0.6, 0.6, arcs)
    contact = np.c_[np.full(arcs, -0.24), np.linspace(-0.05, 0.24, arcs)]
    sims = {}
    for surface in (None, "exact"):
        t0 = time.perf_counter()
        push = PushConfiguration(MU, 0.66, **HUSKY, contact=contact, limit_surface=surface)
        slide_after_arc(push, k=k)
        sims[surface] = time.perf_counter() - t0
    print(f"simulator, {arcs} arcs x 400 steps: ellipsoid {sims[None]:6.2f} s, "
          f"exact {sims['exact']:6.2f} s")
    print(f"(3) exact simulator / ellipsoidal simulator:                 "
          f"{verdict(sims['exact'] / sims[None], 10)}")


if __name__ == "__main__":
    main()
