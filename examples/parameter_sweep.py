"""A parameter sweep: k'' over friction angle and robot-object distance, in one call.

Run: python examples/parameter_sweep.py

Every argument of compute_curvature_bounds broadcasts, so a grid is one call. The table
shows k'' (the right-turn bound) for the paper's box with a contact that covers only
[-0.24, 0.03] m of the face, next to the full face's, and marks where the short contact no
longer reaches l* and the closed form fails.
"""

from __future__ import annotations

import numpy as np

from motioncone import compute_curvature_bounds

angles = np.array([5.0, 10.0, 12.0, 20.0, 30.0, 40.0])
d_ro = np.array([0.25, 0.5, 0.66, 1.0, 2.0])
mu = np.tan(np.radians(angles))[:, None]  # rows: friction angle, columns: d_ro
full = compute_curvature_bounds(mu, d_ro, depth=0.32, width=0.48)
short = compute_curvature_bounds(mu, d_ro, depth=0.32, width=0.48, contact=(-0.24, 0.03))
assert full.shape == short.shape == (len(angles), len(d_ro))

print("k_min of the short contact (and the full face's) [1/m]; * = the closed form fails")
print("theta_mu \\ d_ro " + "".join(f"{d:>16.2f}" for d in d_ro))
for i, ang in enumerate(angles):
    cells = []
    for j in range(len(d_ro)):
        mark = "*" if short.regime[i, j] != "closed_form" else " "
        cells.append(f"{short.k_min[i, j]:7.3f}{mark}({full.k_min[i, j]:6.3f})")
    print(f"{ang:>8.0f} deg     " + "".join(f"{c:>16s}" for c in cells))
# the short contact is never looser than the full face, and fails exactly beyond l*
assert np.all(short.k_min >= full.k_min - 1e-12)
np.testing.assert_array_equal(short.regime == "closed_form",
                              short.closed_form_half_span <= 0.03)
