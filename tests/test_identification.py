"""Limit surfaces identified from data (motioncone.identification).

The data are generated from known distributions by ``ExactLimitSurface.wrench_from_twist``
on random twists, and the fitted surfaces' curvature bounds are compared with the known
ones.

Tolerance of the recovered bounds (``grid_tolerance``): the fit can only place loads on the
grid's cell midpoints. A load at a point between them is represented by loads on its
neighbours with the same total and the same centroid (a non-negative split reproduces the
point's wrench to first order in the offset), so what is left is second order: the
relative error of a wrench, hence of a bound, is of order ``(h / (2 rho))^2`` with ``h`` the
larger cell side and ``rho`` the mean distance of the support from its centre of friction.
The bounds are asserted within ``|k| (h / (2 rho))^2``; measured (16 cells per side on the
0.32 x 0.48 m box, mu = 0.2, d = 0.66 m, 200 twists): uniform 3.0e-5, legs 1.3e-4,
off-centre density 1.8e-5, against tolerances 2.8e-3, 1.3e-3 and 3.6e-3. With 1 % noise the
bounds move by 1.3e-4, 1.2e-4 and 2.4e-4 from the noise-free fit (2.6e-4 at most from the
truth), and the rms radial error reads 0.008, the noise's size.
"""

from __future__ import annotations

import numpy as np
import pytest

from motioncone import (
    EllipsoidalLimitSurface,
    ExactLimitSurface,
    compute_curvature_bounds,
    gamma_rectangle,
)
from motioncone.identification import (
    LimitSurfaceFit,
    fit_ellipsoidal_limit_surface,
    fit_pressure_distribution,
    shift_to_point,
)
from motioncone.pressure import PressureDistribution
from motioncone.push import PushConfiguration

DEPTH, WIDTH = 0.32, 0.48
MU, D_CENTRE = 0.2, 0.66
GRID = 16
SAMPLES = 200
NOISE = 0.01  # 1 % multiplicative noise on every wrench component
#: The ellipsoid fitted to a uniform rectangle's exact surface is no closed form: it
#: measured gamma 6.536 against gamma_rectangle 6.456 (+1.2 %; rms radial error 0.022,
#: rms normality angle 0.16 rad); asserted within 5 %.
ELLIPSOID_GAMMA_RTOL = 0.05
#: Exact recovery (data from the model itself): least squares to rounding.
EXACT_RTOL = 1e-9

DISTRIBUTIONS = {
    "uniform rectangle": lambda: PressureDistribution.uniform_rectangle_of(DEPTH, WIDTH),
    "legs 1:1:3:3": lambda: PressureDistribution.point_supports(
        [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3],
        depth=DEPTH, width=WIDTH),
    "off-centre density": lambda: PressureDistribution.from_density(
        lambda x, y: np.exp(3 * x / DEPTH + 2 * y / WIDTH), DEPTH, WIDTH, resolution=32),
}


def _data(pressure: PressureDistribution, seed: int = 1):
    ls = ExactLimitSurface(pressure)
    t = np.random.default_rng(seed).normal(size=(SAMPLES, 3))
    t[:, 2] /= ls.mean_radius  # centres of rotation spread over the object
    return ls, t, ls.wrench_from_twist(t)


def _bounds(pressure: PressureDistribution) -> np.ndarray:
    b = compute_curvature_bounds(PushConfiguration.from_pressure(pressure, MU, D_CENTRE))
    assert bool(b.feasible)
    return np.array([float(b.k_min), float(b.k_max)])


def grid_tolerance(k: np.ndarray, rho: float, grid: int = GRID) -> np.ndarray:
    """``|k| (h / (2 rho))^2``: the second-order grid error (module docstring)."""
    h = max(DEPTH, WIDTH) / grid
    return np.abs(k) * (h / (2 * rho)) ** 2


@pytest.mark.parametrize("name", list(DISTRIBUTIONS))
def test_fitted_pressure_recovers_the_known_bounds(name):
    pressure = DISTRIBUTIONS[name]()
    ls, t, w = _data(pressure)
    fitted, fit = fit_pressure_distribution(t, w, depth=DEPTH, width=WIDTH, grid=GRID,
                                            origin=ls.centre)
    truth, got = _bounds(pressure), _bounds(fitted)
    tol = grid_tolerance(truth, pressure.mean_radius)
    assert np.all(np.abs(got - truth) <= tol), (name, truth, got, tol)
    assert fit.samples == SAMPLES
    assert fit.force_scale == pytest.approx(1.0, rel=0.02)
    assert fit.rms_radial_error < 0.01
    np.testing.assert_allclose(fitted.centre, pressure.centre, atol=max(DEPTH, WIDTH) / GRID)


@pytest.mark.parametrize("name", list(DISTRIBUTIONS))
def test_one_percent_noise_moves_the_bounds_by_a_bounded_amount(name):
    """Measured shifts (noisy fit - noise-free fit): at most 2.4e-4 (module docstring)."""
    pressure = DISTRIBUTIONS[name]()
    ls, t, w = _data(pressure)
    noisy = w * (1 + NOISE * np.random.default_rng(2).normal(size=w.shape))
    clean, _ = fit_pressure_distribution(t, w, depth=DEPTH, width=WIDTH, origin=ls.centre)
    fitted, fit = fit_pressure_distribution(t, noisy, depth=DEPTH, width=WIDTH,
                                            origin=ls.centre)
    shift = np.abs(_bounds(fitted) - _bounds(clean))
    # the noise averages over 3 * SAMPLES equations: the bounds move far less than 1 %
    assert np.all(shift <= NOISE * np.abs(_bounds(clean))), shift
    # and the fit reports the noise: the radial error is of the noise's size
    assert NOISE / 3 < fit.rms_radial_error < 2 * NOISE


def test_point_supports_on_the_grid_are_recovered_exactly():
    pressure = DISTRIBUTIONS["legs 1:1:3:3"]()
    ls, t, w = _data(pressure)
    fitted, fit = fit_pressure_distribution(t, w, depth=DEPTH, width=WIDTH,
                                            grid=pressure.points, origin=ls.centre)
    np.testing.assert_allclose(fitted.weights, pressure.weights, rtol=EXACT_RTOL)
    np.testing.assert_allclose(_bounds(fitted), _bounds(pressure), rtol=1e-9)
    assert fit.max_radial_error < 1e-6 and fit.max_angle_error < 1e-6


def test_the_data_frame_does_not_matter():
    """Data about the footprint centre instead of the centre of friction: the same loads.

    Exactly so on a grid holding the supports; on the default grid the frame changes the
    least squares' per-sample weights (``|w_k|`` includes the torque about the origin), so
    the two fits agree within the grid tolerance only.
    """
    pressure = DISTRIBUTIONS["legs 1:1:3:3"]()
    ls, t, w = _data(pressure)
    t_f, w_f = shift_to_point(t, w, -ls.centre)
    for grid, tol in ((pressure.points, 1e-9), (GRID, None)):
        a, _ = fit_pressure_distribution(t, w, depth=DEPTH, width=WIDTH, grid=grid,
                                         origin=ls.centre)
        b, _ = fit_pressure_distribution(t_f, w_f, depth=DEPTH, width=WIDTH, grid=grid)
        k = _bounds(a)
        atol = tol if tol is not None else grid_tolerance(k, pressure.mean_radius)
        assert np.all(np.abs(_bounds(b) - k) <= atol)


def test_ellipsoid_of_a_uniform_rectangle_is_close_to_gamma_rectangle():
    ls, t, w = _data(DISTRIBUTIONS["uniform rectangle"]())
    surface, fit = fit_ellipsoidal_limit_surface(t, w)
    g = float(surface.gamma)
    assert abs(g / float(gamma_rectangle(DEPTH, WIDTH)) - 1) < ELLIPSOID_GAMMA_RTOL, g
    assert fit.force_scale == pytest.approx(1.0, rel=0.02)
    # the exact surface is no ellipsoid: the report says by how much
    assert 0.005 < fit.rms_radial_error < 0.05 and 0.05 < fit.rms_angle_error < 0.3


@pytest.mark.parametrize("force_scale", [None, 3.0])
def test_ellipsoid_data_are_recovered_exactly(force_scale):
    true = EllipsoidalLimitSurface(6.0, 1.5, 2.0)
    t = np.random.default_rng(0).normal(size=(30, 3))
    surface, fit = fit_ellipsoidal_limit_surface(t, true.wrench_from_twist(t),
                                                 force_scale=force_scale)
    assert float(surface.gamma) == pytest.approx(6.0, rel=EXACT_RTOL)
    assert fit.force_scale == pytest.approx(3.0, rel=EXACT_RTOL)
    np.testing.assert_allclose(surface.matrix, true.matrix, rtol=EXACT_RTOL)
    assert fit.max_radial_error < 1e-9 and fit.max_angle_error < 1e-9
    assert isinstance(fit, LimitSurfaceFit)


def test_ellipsoid_with_noise_reports_it():
    true = EllipsoidalLimitSurface(6.0)
    t = np.random.default_rng(0).normal(size=(SAMPLES, 3))
    w = true.wrench_from_twist(t) * (1 + NOISE * np.random.default_rng(3).normal(size=t.shape))
    surface, fit = fit_ellipsoidal_limit_surface(t, w)
    assert float(surface.gamma) == pytest.approx(6.0, rel=3 * NOISE / np.sqrt(SAMPLES) * 10)
    assert NOISE / 3 < fit.rms_radial_error < 2 * NOISE


GOOD_T = np.random.default_rng(0).normal(size=(10, 3))
GOOD_W = EllipsoidalLimitSurface(6.0).wrench_from_twist(GOOD_T)
BAD = [
    (dict(twists=GOOD_T[:, :2]), "twists must have shape"),
    (dict(wrenches=GOOD_W[None]), "wrenches must have shape"),
    (dict(twists=np.r_[GOOD_T[:-1], [[np.nan, 0, 0]]]), "twists"),
    (dict(wrenches=np.r_[GOOD_W[:-1], [[np.inf, 0, 0]]]), "wrenches"),
    (dict(twists=np.r_[GOOD_T[:-1], [[0, 0, 0]]]), "twists must be non-zero"),
    (dict(wrenches=np.r_[GOOD_W[:-1], [[0, 0, 0]]]), "wrenches must be non-zero"),
    (dict(twists=GOOD_T[:1], wrenches=GOOD_W[:1]), "at least"),
    (dict(wrenches=GOOD_W[:5]), "must pair up"),
]


@pytest.mark.parametrize("kwargs, match", BAD)
@pytest.mark.parametrize("which", ["ellipsoid", "pressure"])
def test_bad_inputs_raise_value_errors(kwargs, match, which):
    args = {"twists": GOOD_T, "wrenches": GOOD_W, **kwargs}
    with pytest.raises(ValueError, match=match):
        if which == "ellipsoid":
            fit_ellipsoidal_limit_surface(**args)
        else:
            fit_pressure_distribution(**args, depth=DEPTH, width=WIDTH)


@pytest.mark.parametrize("kwargs, match", [
    (dict(depth=-1.0), "depth"), (dict(width=np.ones(2)), "width"), (dict(grid=0), "grid"),
    (dict(grid=np.ones((3, 3))), "grid"), (dict(origin=(0.0, 0.0, 0.0)), "origin"),
    (dict(grid=[(1.0, 1.0)]), "points must lie in the footprint"),
])
def test_bad_pressure_arguments_raise_value_errors(kwargs, match):
    args = {"depth": DEPTH, "width": WIDTH, **kwargs}
    with pytest.raises(ValueError, match=match):
        fit_pressure_distribution(GOOD_T, GOOD_W, **args)


def test_bad_force_scale_and_degenerate_data_raise():
    with pytest.raises(ValueError, match="force_scale"):
        fit_ellipsoidal_limit_surface(GOOD_T, GOOD_W, force_scale=0.0)
    pure_force = GOOD_W * [1.0, 1.0, 0.0]  # no torque in any sample: h_tau undetermined
    with pytest.raises(ValueError, match="h_tau"):
        fit_ellipsoidal_limit_surface(GOOD_T, pure_force)
