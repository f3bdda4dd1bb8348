"""The pictures of motioncone.plot for the paper's Husky case.

Run: python examples/pictures.py [--out DIR]

Writes the scene, the motion-cone construction (panels a-e), the robot's wedge, the map of
k' over (mu, d_ro) with the closed form's validity boundary, and the stable arcs for several
curvature limits.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from motioncone import PushConfiguration, compute_curvature_bounds  # noqa: E402
from motioncone.cases import PAPER_MU, PAPER_PUSH  # noqa: E402
from motioncone.plot import (  # noqa: E402
    plot_construction,
    plot_curvature_map,
    plot_robot_cone,
    plot_scene,
    plot_stable_arcs,
)

MU = PAPER_MU


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default=".", help="directory for the PNG files")
    out = Path(p.parse_args().out)
    out.mkdir(parents=True, exist_ok=True)
    figs = {
        "scene": plot_scene(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                              contact=(-0.2, 0.24))).figure,
        "construction": plot_construction(PushConfiguration(MU, 0.66, depth=0.32, width=0.48)),
        "robot_cone": plot_robot_cone(compute_curvature_bounds(PAPER_PUSH)).figure,
        "curvature_map": plot_curvature_map(np.linspace(0.05, 1.0, 60), np.linspace(0.2, 2.0, 50),
                                            depth=0.32, width=0.48, contact=(-0.1, 0.24)).figure,
        "stable_arcs": plot_stable_arcs(PushConfiguration(1.0, 0.66, depth=0.32, width=0.48),
                                        k_limits=[0.2, 0.32, 0.6, 1.2], goal=(2.5, 1.5),
                                        duration=40.0).figure,
    }
    for name, fig in figs.items():
        path = out / f"{name}.png"
        fig.savefig(path, dpi=100)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
