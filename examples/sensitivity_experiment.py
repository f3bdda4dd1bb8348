"""The paper's sensitivity experiment (Sec. V-C): slid distance against curvature.

Run: python examples/sensitivity_experiment.py [--plot FILE.png]

The robot drives at 0.1 m/s along an arc of curvature k for 4 s, pushing the paper's box
(theta_mu = 12 deg, d_ro = 0.66 m, 0.32 x 0.48 m, centred); the object's displacement in
the robot frame at the end is the slid distance. The paper reports no sliding for k < k'
and less than 0.05 m within +-20 % of k'.
"""

from __future__ import annotations

import argparse

import numpy as np

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.sim import slide_after_arc

MU = PAPER_MU
BOX = dict(mu=MU, d_ro=0.66, depth=0.32, width=0.48)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", metavar="FILE", help="write the slid-distance figure")
    args = p.parse_args()
    k_prime = float(compute_curvature_bounds(**BOX).k_max)
    k = np.linspace(0.0, 0.6, 61)
    s = slide_after_arc(PushConfiguration(**BOX), k=k)
    print(f"k' = {k_prime:.5f} 1/m")
    for kk, ss in zip(k[::6], s[::6], strict=True):
        print(f"k = {kk:.2f} 1/m: slid {ss * 100:6.2f} cm")
    s20 = slide_after_arc(PushConfiguration(**BOX), k=np.array([0.8, 1.2]) * k_prime)
    print(f"at 0.8 k': {s20[0] * 100:.3f} cm, at 1.2 k': {s20[1] * 100:.3f} cm "
          f"(the paper: < 5 cm) -> claim {'holds' if s20.max() < 0.05 else 'FAILS'}")
    assert np.all(s[k < k_prime * (1 - 1e-9)] < 1e-12) and s20.max() < 0.05
    exact = slide_after_arc(PushConfiguration(**BOX, limit_surface="exact"),
                            k=np.array([0.8, 1.2]) * k_prime)
    print(f"exact limit surface: at 0.8 k': {exact[0] * 100:.3f} cm, at 1.2 k': "
          f"{exact[1] * 100:.3f} cm")
    # a front-heavy box (3:1 on the front legs): its centre of friction is 6.5 cm forward
    legs = PressureDistribution.point_supports(
        [(-0.13, -0.22), (-0.13, 0.22), (0.13, -0.22), (0.13, 0.22)], [1, 1, 3, 3],
        depth=0.32, width=0.48)
    cfg = PushConfiguration.from_pressure(legs, MU, 0.66)
    cx = legs.centre[0]
    heavy = slide_after_arc(PushConfiguration(MU, cfg.d_ro, depth=cfg.depth, width=0.48), k=k)
    k_heavy = float(compute_curvature_bounds(MU, cfg.d_ro, depth=cfg.depth, width=0.48).k_max)
    print(f"front-heavy box (centre of friction {cx * 100:.1f} cm forward, ellipsoid): "
          f"k' = {k_heavy:.4f}, slid at 0.32: {np.interp(0.32, k, heavy) * 100:.2f} cm")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 3.2))
        ax.plot(k, s * 100, "C0", label="uniform box")
        ax.plot(k, heavy * 100, "C1--", label="front-heavy box")
        ax.axvline(k_prime, color="grey", ls="--", label=f"k' = {k_prime:.3f}")
        ax.axvspan(0.8 * k_prime, 1.2 * k_prime, color="gold", alpha=0.3, label="+-20 %")
        ax.axhline(5.0, color="k", lw=0.8, ls=":")
        ax.set_xlabel("curvature k [1/m]")
        ax.set_ylabel("slid distance in 4 s [cm]")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
