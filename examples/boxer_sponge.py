"""The sponge sheet: the bumper friction that gives k' = -k'' = 0.4 for the Boxer's boxes.

Run: python examples/boxer_sponge.py [--json]

The paper raises the Boxer's curvature bound to k' = -k'' = 0.4 by sticking a sponge
sheet to the box. Which friction angle between bumper and box gives that bound? For the
Boxer (``motioncone.cases.BOXER``: a 0.55 m bumper, its wheel axis assumed 0.375 m
behind it) and each of the paper's Boxer boxes (0.39 x 0.59 m, and 0.32 x 0.48 m of the
room and path experiments) the angle is found by a root search on the ellipsoid's
closed-form bound, and then the bounds at that angle under the exact limit surface of a
uniform rectangle.

Each bound is then checked in the simulator the way the paper's sensitivity experiment
pushes: 0.1 m/s along a circle of curvature k = 0.4 for 4 s, the box's slide on the
bumper measured, at the sponge's friction under both surfaces and at the paper's 12 deg
under the ellipsoid.
About 5 s.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
from scipy.optimize import brentq

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import BOXER, PAPER_BOX, PAPER_FRICTION_ANGLE, PAPER_LARGE_BOX
from motioncone.planning.closed_loop import bumper_slide

TARGET = 0.4
BOXES = {"0.39 x 0.59": PAPER_LARGE_BOX, "0.32 x 0.48": PAPER_BOX}
#: The paper's sensitivity protocol: speed, duration.
SPEED, DURATION = 0.1, 4.0


def k_max(box, angle: float, surface=None) -> float:
    push = BOXER.push(*box, mu=math.tan(math.radians(angle)), limit_surface=surface)
    return float(compute_curvature_bounds(push).k_max)


def slide(box, angle: float, surface=None) -> float:
    push = BOXER.push(*box, mu=math.tan(math.radians(angle)), limit_surface=surface)
    tr = simulate_push(push, v=SPEED, omega=TARGET * SPEED, duration=DURATION, dt=0.05,
                       body=BOXER.body)
    return float(np.max(bumper_slide(tr)))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    args = p.parse_args()
    rows = []
    for name, box in BOXES.items():
        angle = brentq(lambda a, box=box: k_max(box, a) - TARGET, 1.0, 60.0, xtol=1e-10)
        push = BOXER.push(*box, mu=math.tan(math.radians(angle)), limit_surface="exact")
        exact = compute_curvature_bounds(push)
        rows.append(dict(
            box=name, d_ro=float(BOXER.push(*box).d_ro),
            paper_angle_bound=k_max(box, PAPER_FRICTION_ANGLE),
            paper_angle_bound_exact=k_max(box, PAPER_FRICTION_ANGLE, "exact"),
            sponge_angle_deg=float(angle), sponge_mu=math.tan(math.radians(angle)),
            exact_bounds=[float(exact.k_min), float(exact.k_max)],
            slide_at_k04={"sponge, ellipsoid": slide(box, angle),
                          "sponge, exact": slide(box, angle, "exact"),
                          "12 deg, ellipsoid": slide(box, PAPER_FRICTION_ANGLE)}))
    if args.json:
        print(json.dumps(rows, indent=1))
        return
    for r in rows:
        print(f"box {r['box']} (d_ro = {r['d_ro']:.3f} m): at the paper's 12 deg k' = "
              f"{r['paper_angle_bound']:.4f} (exact surface {r['paper_angle_bound_exact']:.4f})")
        print(f"  k' = 0.4 needs theta_mu = {r['sponge_angle_deg']:.3f} deg (mu = "
              f"{r['sponge_mu']:.4f}); there the exact surface gives k in "
              f"[{r['exact_bounds'][0]:.4f}, {r['exact_bounds'][1]:.4f}]")
        print("  slide on the bumper after 4 s at k = 0.4, 0.1 m/s: "
              + ", ".join(f"{k} {v * 1e3:.2f} mm" for k, v in r["slide_at_k04"].items()))
    for r in rows:
        assert r["slide_at_k04"]["sponge, ellipsoid"] < 1e-6
        assert np.isclose(k_max(BOXES[r["box"]], r["sponge_angle_deg"]), TARGET)


if __name__ == "__main__":
    main()
