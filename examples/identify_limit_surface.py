"""Identify a box's limit surface from measured twists and wrenches, then bound the push.

Data are generated from known load distributions (the exact limit surface on random
twists, with 1 % multiplicative noise on the wrenches, as a force-torque sensor would
give); a pressure distribution on a 16 x 16 grid and the paper's ellipsoid are fitted,
and the curvature bounds of the fitted surface are printed beside the true ones.
"""

import numpy as np

from motioncone import ExactLimitSurface, compute_curvature_bounds, gamma_rectangle
from motioncone.cases import PAPER_MU
from motioncone.identification import (
    fit_ellipsoidal_limit_surface,
    fit_pressure_distribution,
    shift_to_point,
)
from motioncone.pressure import PressureDistribution
from motioncone.push import PushConfiguration

DEPTH, WIDTH, MU, D_CENTRE = 0.32, 0.48, PAPER_MU, 0.66
NOISE, SAMPLES = 0.01, 200
#: The bounds of the fitted surface are asserted within this of the truth (the test's
#: grid tolerance |k| (h / 2 rho)^2 is 1.3e-3 to 2.8e-3 here, plus the noise's share).
RECOVERY_ATOL = 3e-3

boxes = {
    "uniform box": PressureDistribution.uniform_rectangle_of(DEPTH, WIDTH),
    "legs 1:1:3:3": PressureDistribution.point_supports(
        [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3],
        depth=DEPTH, width=WIDTH),
    "front-left heavy": PressureDistribution.from_density(
        lambda x, y: np.exp(3 * x / DEPTH + 2 * y / WIDTH), DEPTH, WIDTH, resolution=32),
}


def bounds(pressure):
    b = compute_curvature_bounds(PushConfiguration.from_pressure(pressure, MU, D_CENTRE))
    return np.array([float(b.k_min), float(b.k_max)])


rng = np.random.default_rng(0)
print(f"{'box':18s} {'true [k_min, k_max]':>20s} {'fitted':>20s} {'rms radial':>10s}")
for name, pressure in boxes.items():
    ls = ExactLimitSurface(pressure)
    t = rng.normal(size=(SAMPLES, 3))
    t[:, 2] /= ls.mean_radius
    w = ls.wrench_from_twist(t) * (1 + NOISE * rng.normal(size=(SAMPLES, 3)))
    # the sensor's frame: the footprint centre (the fit finds the centre of friction)
    t_f, w_f = shift_to_point(t, w, -ls.centre)
    fitted, fit = fit_pressure_distribution(t_f, w_f, depth=DEPTH, width=WIDTH)
    truth, got = bounds(pressure), bounds(fitted)
    print(f"{name:18s} [{truth[0]:+.4f}, {truth[1]:+.4f}]   [{got[0]:+.4f}, {got[1]:+.4f}]"
          f" {fit.rms_radial_error:10.4f}   centre {fitted.centre.round(3)} "
          f"(true {pressure.centre.round(3)})")
    assert np.all(np.abs(got - truth) <= RECOVERY_ATOL), (name, truth, got)
    if name == "uniform box":
        ell, efit = fit_ellipsoidal_limit_surface(t, w)
        print(f"{'':18s} fitted ellipsoid gamma {float(ell.gamma):.3f} 1/m vs "
              f"gamma_rectangle {float(gamma_rectangle(DEPTH, WIDTH)):.3f} "
              f"(rms radial {efit.rms_radial_error:.3f}, "
              f"rms normality angle {efit.rms_angle_error:.3f} rad)")
