"""The paper's Husky case: curvature bounds, and how short a contact may be.

Run: python examples/paper_case.py
"""

import numpy as np

from motioncone import compute_curvature_bounds, paper_curvature_bounds
from motioncone.cases import PAPER_MU

mu = PAPER_MU
b = compute_curvature_bounds(mu, 0.66, depth=0.32, width=0.48)
k_min, k_max = paper_curvature_bounds(mu, 0.66)
print(f"k'  = {b.k_max:+.5f} 1/m (paper {k_max:+.5f}), set by {b.k_max_limit}")
print(f"k'' = {b.k_min:+.5f} 1/m (paper {k_min:+.5f}), set by {b.k_min_limit}")
print(f"closed form exact iff the contact covers [-{b.closed_form_half_span:.4f}, "
      f"{b.closed_form_half_span:.4f}] m")

# shrink a centred contact: the bounds stay at the closed form down to l*, then tighten
half = np.linspace(0.0, 0.24, 13)
s = compute_curvature_bounds(mu, 0.66, depth=0.32, width=0.48, contact=np.c_[-half, half])
for h, k, r in zip(half, s.k_max, s.regime, strict=True):
    print(f"contact half-length {h:.3f} m: k' = {k:.5f} 1/m  ({r})")
assert s.regime[-1] == "closed_form" and s.regime[0] == "single_curvature"
