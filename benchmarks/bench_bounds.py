"""Batched curvature bounds against the closed form, an LP and the symbolic expressions.

Run: python benchmarks/bench_bounds.py [--n 1000000] [--lp-sample 300] [--rounds 7]

All timings are taken in one run on the same arrays of random configurations (line
contacts in mixed regimes); the script prints ratios, so the shared machine's noise
affects the methods alike. Peak memory is measured with tracemalloc (NumPy reports its
allocations to it).
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

from motioncone import compute_curvature_bounds, gamma_rectangle
from motioncone.reference import lp_curvature_bounds
from motioncone.symbolic import derive_curvature_bounds, numeric_piecewise_bounds


def configurations(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    depth = rng.uniform(0.1, 0.8, n)
    width = rng.uniform(0.1, 0.8, n)
    y1 = rng.uniform(-0.5, 0.2, n) * width
    y2 = np.minimum(y1 + rng.uniform(0.0, 1.0, n) * width, width / 2)
    return dict(
        mu=rng.uniform(0.05, 1.0, n),
        d_ro=rng.uniform(0.3, 2.0, n),
        y_o=rng.uniform(-0.2, 0.2, n),
        depth=depth,
        width=width,
        contact=np.stack([y1, y2], axis=-1),
    )


def closed_form(c: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(a) the paper's k', k'' as a bare NumPy expression: the floor."""
    theta = np.arctan(c["mu"])
    s, co = np.sin(theta), np.cos(theta)
    return s / (c["y_o"] * s - c["d_ro"] * co), s / (c["y_o"] * s + c["d_ro"] * co)


def general(c: dict[str, np.ndarray]):
    """(b) compute_curvature_bounds with geometry: exact under the ellipsoid."""
    return compute_curvature_bounds(c["mu"], c["d_ro"], y_o=c["y_o"], depth=c["depth"],
                                    width=c["width"], contact=c["contact"])


def timed(fn, *args, repeat: int = 3):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=1_000_000)
    p.add_argument("--lp-sample", type=int, default=300)
    p.add_argument("--rounds", type=int, default=7, help="interleaved timings of (a) and (b)")
    args = p.parse_args()
    n = args.n
    c = configurations(n)
    input_bytes = sum(v.nbytes for v in c.values())

    # (a) and (b) interleaved, the best of each: a burst of load on the shared machine then
    # slows both alike instead of one
    t_a = t_b = np.inf
    for _ in range(args.rounds):
        t, _ = timed(closed_form, c, repeat=1)
        t_a = min(t_a, t)
        t, b = timed(general, c, repeat=1)
        t_b = min(t_b, t)

    sym = derive_curvature_bounds("line")
    gamma = gamma_rectangle(c["depth"], c["width"])

    def symbolic(c):
        return numeric_piecewise_bounds(sym, c["mu"], c["d_ro"], c["y_o"], c["depth"], gamma,
                                        c["contact"][:, 0], c["contact"][:, 1])

    t_d, (d_min, d_max) = timed(symbolic, c)

    m = min(args.lp_sample, n)
    t0 = time.perf_counter()
    lp = [lp_curvature_bounds(c["mu"][i], c["d_ro"][i], c["y_o"][i], c["depth"][i], c["contact"][i],
                 gamma[i]) for i in range(m)]
    t_c_per = (time.perf_counter() - t0) / m
    lp = np.array(lp)

    tracemalloc.start()
    general(c)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    one = {k: v[0] for k, v in c.items()}
    t_scalar = min(timed(general, one, repeat=1)[0] for _ in range(2000))

    f = b.feasible
    agree_lp = np.allclose(lp[:, 1][f[:m]], b.k_max[:m][f[:m]], rtol=1e-6, atol=1e-7)
    agree_sym = np.allclose(d_max[f], b.k_max[f], rtol=1e-10, atol=1e-13)
    regimes = {str(r): int(np.sum(b.regime == r)) for r in np.unique(b.regime)}

    print(f"configurations: {n:,} line contacts; regimes: {regimes}")
    print(f"(a) closed form, bare NumPy     {t_a * 1e3:9.1f} ms   {t_a / n * 1e9:8.1f} ns/config")
    print(f"(b) compute_curvature_bounds    {t_b * 1e3:9.1f} ms   {t_b / n * 1e9:8.1f} ns/config")
    print(f"(c) linprog, {m} sampled        {t_c_per * n * 1e3:9.1f} ms*  {t_c_per * 1e9:8.1f} "
          "ns/config (*scaled)")
    print(f"(d) lambdified symbolic         {t_d * 1e3:9.1f} ms   {t_d / n * 1e9:8.1f} ns/config")
    print(f"ratio (b)/(a): {t_b / t_a:6.2f}   target <= 3       "
          f"{'met' if t_b / t_a <= 3 else 'MISSED'}")
    print(f"ratio (c)/(b): {t_c_per * n / t_b:8.0f}   target >= 1000    "
          f"{'met' if t_c_per * n / t_b >= 1000 else 'MISSED'}")
    print(f"ratio (d)/(b): {t_d / t_b:6.2f}")
    print(f"peak memory of (b): {peak / 2**20:7.1f} MiB = {peak / input_bytes:4.2f} x its inputs "
          f"({input_bytes / 2**20:.1f} MiB)   target < 10x   "
          f"{'met' if peak / input_bytes < 10 else 'MISSED'}")
    print(f"scalar call of (b): {t_scalar * 1e6:7.1f} us   target < 50 us   "
          f"{'met' if t_scalar < 50e-6 else 'MISSED'}")
    print(f"(b) agrees with (c) on the sample: {agree_lp}; with (d) everywhere: {agree_sym}")


if __name__ == "__main__":
    main()
