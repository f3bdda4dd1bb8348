"""Unknown loads: the Husky's curvature bounds for a box of unknown contents.

The paper's box (0.32 x 0.48 m, theta_mu = 12 deg, d_ro = 0.66 m) under four levels of
knowledge of its load: uniform (the paper's ellipsoid and the exact surface); every load
with the centre of friction at the box's middle; the centre anywhere in a 10 cm square
about the middle; nothing known. Beside them the worst of 300 random loads centred at the
middle (a sampled lower estimate of the exact worst case) and a four-leg 1:1:3:3 box.
"""

import time

import numpy as np

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU, PAPER_PUSH
from motioncone.loads import compute_unknown_load_bounds

MU = PAPER_MU
BOX = dict(depth=0.32, width=0.48)
SQUARE = [(-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05)]


def sampled_worst(n, rng):
    """The smallest k_max over n random loads (2-4 supports) centred at the box's middle."""
    half = np.array([0.16, 0.24])
    worst = np.inf
    for _ in range(n):
        pts = rng.uniform(-half, half, (3, 2))
        pts = np.vstack([pts, -pts.mean(axis=0) * 3])  # a fourth support re-centres them
        if np.any(np.abs(pts) > half):
            continue
        load = PressureDistribution.point_supports(pts, np.ones(4), **BOX)
        b = compute_curvature_bounds(PushConfiguration.from_pressure(load, MU, 0.66))
        worst = min(worst, float(b.k_max))
    return worst


def main():
    start = time.perf_counter()
    rows = [("uniform, the paper's ellipsoid", compute_curvature_bounds(MU, 0.66, **BOX)),
            ("uniform, exact surface",
             compute_curvature_bounds(MU, 0.66, limit_surface="exact", **BOX)),
            ("any load, centre at the middle", compute_unknown_load_bounds(PAPER_PUSH)),
            ("any load, centre in a 10 cm square",
             compute_unknown_load_bounds(PAPER_PUSH, centre_region=SQUARE)),
            ("any load, nothing known",
             compute_unknown_load_bounds(PAPER_PUSH, centre_region="footprint"))]
    legs = PressureDistribution.point_supports(
        [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3], **BOX)
    push = PushConfiguration.from_pressure(legs, MU, 0.66)
    rows += [("legs 1:1:3:3 (centre 5 cm ahead), exact", compute_curvature_bounds(push)),
             ("any load, centre 5 cm ahead", compute_unknown_load_bounds(push))]
    print(f"{'load':42s} {'k_min':>9s} {'k_max':>9s}  regime")
    for name, b in rows:
        print(f"{name:42s} {float(b.k_min):9.5f} {float(b.k_max):9.5f}  {b.regime}")
    known = rows[2][1]
    print("worst load, centre at the middle:", known.k_max_load.points.round(3).tolist(),
          known.k_max_load.weights.round(3).tolist())
    worst = sampled_worst(300, np.random.default_rng(0))
    print(f"worst k_max of 300 random centred loads: {worst:.5f} (exact any-load: "
          f"{float(known.k_max):.5f})")
    assert float(known.k_max) <= worst  # no sampled load is worse than the exact worst
    assert abs(float(known.k_max) - 0.315767) < 1e-6
    assert float(rows[3][1].k_max) < float(known.k_max) < float(rows[1][1].k_max)
    assert float(rows[4][1].k_max) == 0.0 == float(rows[4][1].k_min)
    assert float(rows[6][1].k_max) <= float(rows[5][1].k_max)
    print(f"({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
