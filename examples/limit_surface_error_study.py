"""How wrong is the paper's closed form? Ellipsoid versus exact limit surface.

Run: python examples/limit_surface_error_study.py [--markdown] [--fits]

For full-face contacts, over friction angles 5-40 deg, d_ro from just behind the object
to 2 m, three box aspects and five load distributions, compare

* the paper's k' as a user of the paper would apply it (geometric centre of the box),
* the ellipsoidal bound in the frame of the centre of friction (the paper's gamma),
* the bound under the exact limit surface of the load distribution.

An overestimate means the robot is told a turn is safe when the box would slide.
"""

from __future__ import annotations

import argparse

import numpy as np

from motioncone import (
    EllipsoidalLimitSurface,
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
    paper_curvature_bounds,
)

ANGLES_DEG = (5, 12, 20, 30, 40)
ASPECTS = ((0.32, 0.48), (0.48, 0.32), (0.2, 0.8))  # (depth, width)
GAP = 0.05  # "just behind the object": the wheel axis 5 cm behind the pushed face


def loads(depth: float, width: float) -> dict[str, PressureDistribution]:
    """The load distributions of the study, for a box of this footprint."""
    x, y = 0.4 * depth, 0.45 * width
    legs = [(-x, -y), (-x, y), (x, -y), (x, y)]
    sigma = 0.25 * min(depth, width)
    return {
        "uniform": PressureDistribution.uniform_rectangle_of(depth, width),
        "4 equal legs": PressureDistribution.point_supports(legs, [1, 1, 1, 1], depth=depth,
                                                            width=width),
        "front-heavy 3:1": PressureDistribution.point_supports(legs, [1, 1, 3, 3], depth=depth,
                                                               width=width),
        "left-heavy 3:1": PressureDistribution.point_supports(legs, [1, 3, 1, 3], depth=depth,
                                                              width=width),
        "centre-heavy": PressureDistribution.from_density(
            lambda px, py: np.exp(-(px**2 + py**2) / (2 * sigma**2)), depth, width),
    }


def study_rows() -> list[dict]:
    """One row per (load, aspect, friction angle, d_ro): the three k' and k''."""
    rows = []
    for depth, width in ASPECTS:
        for name, dist in loads(depth, width).items():
            for d_centre in (depth / 2 + GAP, 0.66, 2.0):
                cfg = PushConfiguration.from_pressure(dist, 0.0, d_centre).geometry
                ell_cfg = {**cfg, "limit_surface": EllipsoidalLimitSurface(dist.gamma)}
                mu = np.tan(np.radians(ANGLES_DEG))
                exact = compute_curvature_bounds(mu, **cfg)
                ell = compute_curvature_bounds(mu, **ell_cfg)
                p_min, p_max = paper_curvature_bounds(mu, d_centre)
                for i, ang in enumerate(ANGLES_DEG):
                    rows.append(dict(
                        load=name, depth=depth, width=width, d_ro=d_centre, angle=ang,
                        paper_k_max=float(p_max[i]), paper_k_min=float(p_min[i]),
                        ellipsoid_k_max=float(ell.k_max[i]), ellipsoid_k_min=float(ell.k_min[i]),
                        exact_k_max=float(exact.k_max[i]), exact_k_min=float(exact.k_min[i]),
                    ))
    return rows


def overestimate(row: dict, of: str = "paper") -> float:
    """Worst relative overestimate of an interval (paper's or ellipsoid's) against the exact."""
    up = row[f"{of}_k_max"] / row["exact_k_max"] - 1.0
    down = row[f"{of}_k_min"] / row["exact_k_min"] - 1.0
    return 100.0 * max(up, down)


def summary(rows: list[dict]) -> list[dict]:
    """Per load and aspect: the worst overestimate and where it happens."""
    out = []
    for (load, depth, width) in dict.fromkeys((r["load"], r["depth"], r["width"]) for r in rows):
        group = [r for r in rows if (r["load"], r["depth"], r["width"]) == (load, depth, width)]
        worst = max(group, key=overestimate)
        husky = [r for r in group if r["angle"] == 12 and r["d_ro"] == 0.66][0]
        out.append(dict(load=load, depth=depth, width=width, worst=overestimate(worst),
                        worst_angle=worst["angle"], worst_d_ro=worst["d_ro"],
                        least=min(overestimate(r) for r in group),
                        at_12deg_066=overestimate(husky),
                        ellipsoid_worst=max(overestimate(r, "ellipsoid") for r in group)))
    return out


def markdown_table(rows: list[dict]) -> str:
    """The summary as a Markdown table (what docs/limit_surfaces.md shows)."""
    lines = [
        "| load | box (depth x width) | paper: worst | at (theta_mu, d_ro) "
        "| paper: least | paper: 12 deg, 0.66 m | ellipsoid: worst |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for s in summary(rows):
        lines.append(
            f"| {s['load']} | {s['depth']:.2f} x {s['width']:.2f} m | {s['worst']:+.2f} % "
            f"| ({s['worst_angle']} deg, {s['worst_d_ro']:.2f} m) | {s['least']:+.2f} % "
            f"| {s['at_12deg_066']:+.2f} % | {s['ellipsoid_worst']:+.2f} % |"
        )
    return "\n".join(lines)


def fit_table() -> str:
    """The paper's ellipsoid and a least-squares one against each exact limit surface."""
    from motioncone import ExactLimitSurface

    lines = [
        "| load (0.32 x 0.48 m box) | paper's gamma | its RMS / max error | fitted gamma "
        "| fitted force scale | its RMS / max error |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for name, dist in loads(0.32, 0.48).items():
        paper, fitted = ExactLimitSurface(dist).fit_ellipsoid()
        lines.append(
            f"| {name} | {paper.gamma:.3f} 1/m | {paper.rms_error * 100:.2f} % / "
            f"{paper.max_error * 100:.2f} % | {fitted.gamma:.3f} 1/m | {fitted.force_scale:.3f} "
            f"| {fitted.rms_error * 100:.2f} % / {fitted.max_error * 100:.2f} % |"
        )
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--markdown", action="store_true", help="print only the summary table")
    p.add_argument("--fits", action="store_true", help="print only the ellipsoid-fit table")
    args = p.parse_args()
    if args.fits:
        print(fit_table())
        return
    rows = study_rows()
    table = markdown_table(rows)
    if args.markdown:
        print(table)
        return
    print(f"{len(rows)} configurations (full-face contact)")
    print(table)
    uniform = [overestimate(r) for r in rows if r["load"] == "uniform"]
    print(f"uniform pressure: the closed form overestimates by {min(uniform):.3f} % "
          f"to {max(uniform):.2f} %")
    print(fit_table())


if __name__ == "__main__":
    main()
