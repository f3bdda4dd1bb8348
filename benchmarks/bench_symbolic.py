"""Time the symbolic derivation of every regime (issue #3 target: under 10 s in all).

Run: python benchmarks/bench_symbolic.py
"""

import time

import sympy as sp

from motioncone.symbolic import derive_curvature_bounds, paper_formulas

t0 = time.perf_counter()
line = derive_curvature_bounds("line")  # closed form, contact-limited, feasibility
t1 = time.perf_counter()
point = derive_curvature_bounds("point")  # the single curvature of a point contact
t2 = time.perf_counter()
k_min, k_max = paper_formulas()
check = sp.simplify(line.k_max - k_max) == 0 and sp.simplify(line.k_min - k_min) == 0
t3 = time.perf_counter()
print(f"line contact (every regime): {t1 - t0:6.2f} s")
print(f"point contact:               {t2 - t1:6.2f} s")
print(f"check against the paper:     {t3 - t2:6.2f} s  (equal: {check})")
total = t3 - t0
verdict = "met" if total < 10 else "MISSED"
print(f"total:                       {total:6.2f} s  target < 10 s: {verdict}")
