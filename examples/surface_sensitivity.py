"""The sensitivity experiment across surfaces (the paper's Fig. 8a): slide against k.

Run: python examples/surface_sensitivity.py [--plot FILE.png] [--json]

The paper pushes boxes with three surfaces against the Husky's bumper (cardboard, a foam
sheet, a sponge sheet) at 0.1 m/s along arcs of curvature k for 4 s and measures how far
the box slid, with the planner's bound k' = 0.32 (cardboard, theta_mu = 12 deg) and its
+-20 % band marked. The paper gives the friction angle of cardboard only; the foam's and
the sponge's here (16 and 20 deg) are assumptions, chosen between cardboard's and a
sponge's stickier contact, and every number for them is conditional on that choice.

For each surface: its own bound k' (the paper's push: d_ro = 0.66, the 0.32 x 0.48 box,
a 0.67 m bumper), the slide at 0.8 k', k' and 1.2 k' of cardboard's bound, and the
curvature where the slide reaches the paper's 5 cm, under the ellipsoidal and the exact
limit surface. (The rearranged contents of Fig. 8b: ``examples/load_sensitivity.py``.)
About 1 s.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from motioncone import compute_curvature_bounds
from motioncone.cases import PAPER_FRICTION_ANGLE, PAPER_PUSH
from motioncone.sim import slide_after_arc

#: Friction angles, degrees: cardboard's is the paper's; foam's and sponge's assumed.
SURFACES = {"cardboard": PAPER_FRICTION_ANGLE, "foam (assumed)": 16.0,
            "sponge (assumed)": 20.0}
#: The paper's criterion of stable pushing: slid less than this in 4 s, metres.
LIMIT = 0.05


def push_at(angle: float, surface=None):
    from dataclasses import replace

    return replace(PAPER_PUSH, mu=math.tan(math.radians(angle)), limit_surface=surface)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", metavar="FILE", help="write the slid-distance figure")
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    k_plan = float(compute_curvature_bounds(PAPER_PUSH).k_max)  # cardboard's: 0.322
    ks = np.linspace(0.0, 1.0, 101)
    band = np.array([0.8, 1.0, 1.2]) * k_plan
    rows, curves = [], {}
    for name, angle in SURFACES.items():
        push = push_at(angle)
        own = float(compute_curvature_bounds(push).k_max)
        slide = slide_after_arc(push, k=ks, dt=0.05)
        curves[name] = slide
        at_band = slide_after_arc(push, k=band, dt=0.05)
        exact = slide_after_arc(push_at(angle, "exact"), k=band, dt=0.05)
        over = np.flatnonzero(slide >= LIMIT)
        rows.append(dict(surface=name, angle_deg=angle, own_k_max=own,
                         slide_at_band=dict(zip(("0.8k'", "k'", "1.2k'"), at_band.tolist(),
                                                strict=True)),
                         slide_at_band_exact=dict(zip(("0.8k'", "k'", "1.2k'"),
                                                      exact.tolist(), strict=True)),
                         k_at_5cm=float(ks[over[0]]) if over.size else None))
    if args.json:
        print(json.dumps(dict(k_plan=k_plan, rows=rows), indent=1))
    else:
        print(f"the planner's bound (cardboard, {PAPER_FRICTION_ANGLE} deg): k' = {k_plan:.4f}"
              f" 1/m; the +-20 % band [{band[0]:.3f}, {band[2]:.3f}]")
        print(f"{'surface':>17} {'deg':>5} {'own k':>6}  slide at 0.8k' / k' / 1.2k' "
              f"(ellipsoid; exact) mm   k at 5 cm")
        for r in rows:
            e, x = r["slide_at_band"], r["slide_at_band_exact"]
            print(f"{r['surface']:>17} {r['angle_deg']:5.1f} {r['own_k_max']:6.3f}  "
                  + " / ".join(f"{v * 1e3:.2f}" for v in e.values()) + "; "
                  + " / ".join(f"{v * 1e3:.2f}" for v in x.values())
                  + f"   {r['k_at_5cm'] if r['k_at_5cm'] is not None else '> 1'}")
    for r in rows:  # below cardboard's bound nothing slides, whatever the surface
        assert r["slide_at_band"]["0.8k'"] < 1e-9
        assert max(r["slide_at_band"].values()) < LIMIT
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5.2, 3.3))
        for (name, slide), style in zip(curves.items(), ("C0-", "C1--", "C2-."), strict=True):
            ax.plot(ks, slide * 100, style, label=f"{name}, {SURFACES[name]:.0f} deg")
        ax.axvline(k_plan, color="grey", ls="--", label=f"k' = {k_plan:.2f}")
        ax.axvspan(band[0], band[2], color="gold", alpha=0.3, label="+-20 %")
        ax.axhline(LIMIT * 100, color="k", lw=0.8, ls=":")
        ax.set_xlabel("curvature k [1/m]")
        ax.set_ylabel("slid distance in 4 s [cm]")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
