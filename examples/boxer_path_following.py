"""The Boxer follows reference waypoints while pushing: the cross-track error.

Run: python examples/boxer_path_following.py [--json] [--plot FILE]

The paper's path-following run: the Boxer (``motioncone.cases.BOXER``) pushes the
0.32 x 0.48 m box with a sponge sheet on it, ``k' = -k'' = 0.4`` (the friction angle
that gives it, 12.08 deg here: ``examples/boxer_sponge.py``), along reference waypoints.
The paper does not publish its waypoints; these are every 0.5 m along a smooth wave
``y = A (1 - cos(2 pi (x - x_0) / L))`` (A = 0.3 m, L = 6 m: curvature at most
``A (2 pi / L)^2 = 0.33`` 1/m, inside the bound), starting tangent at the box.

The NMPC tracks the waypoint polyline (``MPCController`` with ``reference=``) in closed
loop with the simulator (the Boxer's body behind the bumper) at 20 Hz. Measured: the
largest and the RMS distance of the box's centre from the waypoint polyline and from
the smooth wave, the largest slide, the largest |k| / bound. About 2 s.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import BOXER, PAPER_BOX

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import MPCController, ReferencePath, StablePushingMPC
from motioncone.planning.closed_loop import push_metrics

#: The sponge's friction angle: the Boxer's bound 0.4 1/m with this box (boxer_sponge.py).
SPONGE_ANGLE = 12.0791
PUSH = BOXER.push(*PAPER_BOX, mu=math.tan(math.radians(SPONGE_ANGLE)))
AMPLITUDE, WAVELENGTH, SPACING = 0.3, 6.0, 0.5
X0 = float(PUSH.d_ro)  # the box's centre at the start (the robot at the origin)
PERIOD = 0.05


def wave(x: np.ndarray) -> np.ndarray:
    return AMPLITUDE * (1.0 - np.cos(2.0 * np.pi * (x - X0) / WAVELENGTH))


def distance_to_polyline(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Distance of each point (T, 2) to the polyline (M, 2)."""
    a, b = line[:-1], line[1:]
    ab = b - a
    u = np.clip(np.einsum("tij,ij->ti", points[:, None] - a, ab)
                / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    near = a + u[..., None] * ab
    return np.hypot(*np.moveaxis(points[:, None] - near, -1, 0)).min(axis=1)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="draw the paths and the waypoints")
    args = p.parse_args()
    xs = X0 + np.arange(0.0, WAVELENGTH + 1e-9, SPACING)
    waypoints = np.stack([xs, wave(xs)], -1)
    ref = ReferencePath(waypoints)
    bounds = compute_curvature_bounds(PUSH)
    mpc = StablePushingMPC(PUSH, robot_radius=BOXER.radius)
    ctrl = MPCController(mpc, None, reference=ref, period=PERIOD)
    duration = ref.length / ctrl.reference_speed + 5.0
    tr = simulate_push(PUSH, v=[0.0], duration=duration, dt=PERIOD, controller=ctrl,
                       body=BOXER.body)
    row = push_metrics(tr, ref.end, bounds=bounds, records=ctrl.records)[0]
    box = tr.object_W[0, :, :2]
    on_path = box[:, 0] >= X0  # from the start to the end
    xtrack = distance_to_polyline(box[on_path], waypoints)
    dense = np.linspace(X0, xs[-1], 2001)
    smooth = distance_to_polyline(box[on_path], np.stack([dense, wave(dense)], -1))
    out = dict(k_bound=float(bounds.k_max), delivered=bool(row["success"]),
               time=float(row["time"]), max_cross_track=float(xtrack.max()),
               rms_cross_track=float(np.sqrt(np.mean(xtrack**2))),
               max_from_smooth_wave=float(smooth.max()), max_slide=float(row["max_slide"]),
               max_k_ratio=float(row["max_k_ratio"]), waypoints=len(waypoints),
               path_length=ref.length)
    if args.json:
        print(json.dumps(out, indent=1))
        return
    print(f"Boxer, 0.32 x 0.48 box with a sponge (theta_mu = {SPONGE_ANGLE} deg): bounds "
          f"+-{out['k_bound']:.4f} 1/m; {out['waypoints']} waypoints, {ref.length:.2f} m")
    print(f"delivered {out['delivered']} in {out['time']:.1f} s; cross-track error from the "
          f"waypoints: max {out['max_cross_track'] * 1e3:.1f} mm, RMS "
          f"{out['rms_cross_track'] * 1e3:.1f} mm; from the smooth wave: max "
          f"{out['max_from_smooth_wave'] * 1e3:.1f} mm")
    print(f"largest slide {out['max_slide']:.1e} m, largest |k| / bound {out['max_k_ratio']:.3f}")
    assert out["delivered"] and out["max_slide"] < 1e-6
    assert out["max_cross_track"] < 0.05
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.0, 2.4))
        ax.plot(*tr.robot_W[0, :, :2].T, "r-", lw=1, label="robot")
        ax.plot(*box.T, "b-", lw=1.5, label="box")
        ax.plot(*waypoints.T, "go", ms=4, label="waypoints")
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120, bbox_inches="tight")
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
