"""Point versus line contact: one curvature (or none) against a cone of curvatures.

Run: python examples/point_vs_line_contact.py
"""

import numpy as np

from motioncone import compute_curvature_bounds
from motioncone.cases import PAPER_MU

mu, d_ro, depth, width = PAPER_MU, 0.66, 0.32, 0.48
y_c = np.linspace(-0.08, 0.08, 9)
point = compute_curvature_bounds(mu, d_ro, depth=depth, width=width, contact=np.c_[y_c, y_c])
print("point contact at y_c:")
for y, lo, feas in zip(y_c, point.k_min, point.feasible, strict=True):
    text = f"k = {lo:+.4f} 1/m only" if feas else "no stable motion"
    print(f"  y_c = {y:+.3f} m: {text}")
assert np.all(point.k_min[point.feasible] == point.k_max[point.feasible])

line = compute_curvature_bounds(mu, d_ro, depth=depth, width=width)
print(f"line contact over the whole face: {line.k_min:+.4f} <= k <= {line.k_max:+.4f} 1/m")
