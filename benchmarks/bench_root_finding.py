"""The library's bracketed root finder against scipy's ``elementwise.find_root``.

Run: python benchmarks/bench_root_finding.py [--n 4096] [--repeat 5]

Both are Chandrupatla's method. The workloads are the exact-limit-surface bounds' own:
the facet margin of the exact surface of a uniform 0.32 x 0.48 m box along the command
angle ``psi = atan(k d_ro)``, bracketed from the ellipsoid's bounds as the bounds bracket
it, solved to the bounds' tolerance (1e-13 rad in ``psi``):

* a batch of ``--n`` configurations (mixed friction, offsets and contacts; both edges),
  :func:`motioncone.numerics.bracket_root` against ``find_root`` on the same function;
* one configuration (the paper's case, the k_max edge):
  :func:`motioncone.numerics.bracket_root_scalar` on Python floats against ``find_root``
  on 0-d arrays.

Each line prints the two times and their ratio, side by side in this one run (the machine
is shared and noisy: absolute times move, ratios less), and the largest difference of the
roots: both must be within the tolerance of the same root.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.optimize.elementwise import find_root

from motioncone import ExactLimitSurface
from motioncone import exact_bounds as B
from motioncone.cases import PAPER_MU
from motioncone.limit_surface import mean_radius_of_half_sides
from motioncone.numerics import bracket_root, bracket_root_scalar
from motioncone.scalar_bounds import _ExactScalar

TOL = B.EXACT_PSI_TOL
HUSKY = dict(depth=0.32, width=0.48)


def best_of(fn, repeat):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def batch_workload(n):
    """The margin of ``n`` exact-surface configurations and their edge brackets."""
    rng = np.random.default_rng(0)
    y1 = rng.uniform(-0.24, -0.02, n)
    cols = [rng.uniform(0.05, 1.0, n), rng.uniform(0.3, 2.0, n), rng.uniform(-0.1, 0.1, n),
            np.full(n, 0.32), y1, rng.uniform(y1 + 0.02, 0.24),
            np.full(n, 0.16), np.full(n, 0.24)]
    case = B._ExactCase(cols, ExactLimitSurface.uniform_rectangle(0.32, 0.48))
    lo_e, hi_e, *_ = B._ellipsoid_guess(case)
    c = 0.5 * (lo_e + hi_e)
    rows = np.arange(n)
    inner, outer = [], []
    for edge in (hi_e, lo_e):  # the ellipsoid's edge: the exact one lies within 15 %
        step = np.maximum(0.5 * np.abs(hi_e - lo_e), B.EXACT_MIN_SPAN) * B.EXACT_BRACKET
        toward = np.sign(edge - c)
        a, b = edge - toward * step, edge + toward * step
        inner.append(a)
        outer.append(b)
    inner, outer = np.concatenate(inner), np.concatenate(outer)
    rows = np.concatenate([rows, rows])
    f_in, f_out = case.margin(inner, rows), case.margin(outer, rows)
    ok = (f_in > 0) & (f_out < 0)  # the brackets the fast search takes
    return case, rows[ok], inner[ok], outer[ok], f_in[ok], f_out[ok]


def scipy_roots(f, inner, outer, args=()):
    """``find_root``'s stable bracket end (``f >= 0``), to the bounds' tolerance in ``psi``.

    ``find_root`` evaluates ``f(x, *args)`` on the still-open brackets only, with ``args``
    compressed alike (an elementwise function).
    """
    res = find_root(f, (inner, outer), args=args,
                    tolerances=dict(xatol=TOL, xrtol=0.0, fatol=0.0, frtol=0.0), maxiter=100)
    xl, xr = res.bracket
    _, fr = res.f_bracket
    return np.where(fr >= 0, xr, xl)  # an end where f == 0 exactly is the root itself


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=4096)
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    case, rows, inner, outer, f_in, f_out = batch_workload(args.n)
    m = rows.size

    def ours():
        return bracket_root(lambda x, i: case.margin(x, rows[i]), inner, outer, f_in, f_out,
                            TOL)[0]

    def theirs():
        return scipy_roots(lambda x, r: case.margin(x, r), inner, outer, (rows,))

    t_ours, t_scipy = best_of(ours, args.repeat), best_of(theirs, args.repeat)
    diff = float(np.max(np.abs(ours() - theirs())))
    print(f"batch of {m} edges     hand-written {t_ours * 1e3:8.2f} ms   "
          f"scipy find_root {t_scipy * 1e3:8.2f} ms   ratio {t_ours / t_scipy:5.2f}   "
          f"max |root difference| {diff:.1e} rad")
    one = _ExactScalar(PAPER_MU, 0.66, 0.0, 0.32, -0.24, 0.24, 0.16, 0.24,
                         float(mean_radius_of_half_sides(np.float64(0.16), np.float64(0.24))))
    lo_e, hi_e, _, _ = one.guess()
    a, b = hi_e - 0.1 * hi_e, hi_e + 0.1 * hi_e
    fa, fb = one.margin(a), one.margin(b)
    single = B._ExactCase([np.array([x]) for x in (PAPER_MU, 0.66, 0.0, 0.32, -0.24, 0.24,
                                                    0.16, 0.24)],
                          ExactLimitSurface.uniform_rectangle(0.32, 0.48))
    calls = 200

    def ours_one():
        return bracket_root_scalar(one.margin, a, b, fa, fb, TOL)[0]

    zero = np.zeros(1, dtype=np.intp)

    def theirs_one():
        return float(scipy_roots(lambda x: single.margin(np.reshape(x, 1), zero).reshape(
            np.shape(x)), np.float64(a), np.float64(b)))

    t1 = best_of(lambda: [ours_one() for _ in range(calls)], args.repeat) / calls
    t2 = best_of(lambda: [theirs_one() for _ in range(calls)], args.repeat) / calls
    print(f"one configuration     hand-written {t1 * 1e6:8.1f} us   "
          f"scipy find_root {t2 * 1e6:8.1f} us   ratio {t1 / t2:5.2f}   "
          f"|root difference| {abs(ours_one() - theirs_one()):.1e} rad")


if __name__ == "__main__":
    main()
