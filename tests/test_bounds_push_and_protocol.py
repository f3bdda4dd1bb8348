"""The push as the one form of a configuration, and the LimitSurface protocol as a plug-in.

A push given together with any geometry keyword is refused (naming the keywords), and a
limit-surface model the library does not know works in the bounds through the protocol's
members alone.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from motioncone import (
    ExactLimitSurface,
    LimitSurface,
    PushConfiguration,
    compute_curvature_bounds,
)
from motioncone.cases import PAPER_MU


@pytest.mark.parametrize("extra", [dict(y_o=0.0), dict(y_o=0.05), dict(depth=0.32),
                                   dict(contact=(-0.1, 0.1)), dict(limit_surface="exact"),
                                   dict(bumper=(-0.3, 0.3))])
def test_a_push_with_a_geometry_keyword_is_refused(extra):
    push = PushConfiguration(PAPER_MU, 0.66, y_o=0.05, depth=0.32, width=0.48)
    name = next(iter(extra))
    with pytest.raises(ValueError, match=f"PushConfiguration and {name}"):
        compute_curvature_bounds(push, **extra)


def test_a_push_with_d_ro_is_refused():
    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    with pytest.raises(ValueError, match="PushConfiguration and d_ro"):
        compute_curvature_bounds(push, 0.66)


def test_the_keyword_form_builds_the_same_push():
    push = PushConfiguration(PAPER_MU, 0.66, y_o=0.05, depth=0.32, width=0.48)
    a = compute_curvature_bounds(push)
    b = compute_curvature_bounds(PAPER_MU, 0.66, y_o=0.05, depth=0.32, width=0.48)
    assert (a.k_min, a.k_max, a.regime) == (b.k_min, b.k_max, b.regime)
    moved = compute_curvature_bounds(dataclasses.replace(push, y_o=0.0))
    assert moved.k_max != a.k_max  # y_o matters: the refusal above guards a real value


class EllipsoidByGamma:
    """A third ellipsoid model: nothing but the protocol's members (no library class)."""

    def __init__(self, gamma: float) -> None:
        self.gamma = np.asarray(gamma)
        self.footprint = None
        self.extent_O = None
        self.centre = np.zeros(2)
        self.pressure = None
        self.rectangle_sides = None

    @property
    def matrix(self):
        return np.diag([1.0, 1.0, float(self.gamma) ** 2])

    @property
    def mean_radius(self):
        return 1.0 / self.gamma

    def wrench_from_twist(self, t_O):
        return self.unit_wrench(np.asarray(t_O, dtype=float))

    def twist_from_wrench(self, w_O):
        return np.asarray(w_O, dtype=float) @ self.matrix

    def unit_wrench(self, t_O, half_sides=None):
        w = np.stack([t_O[..., 0], t_O[..., 1], t_O[..., 2] / self.gamma ** 2], axis=-1)
        return w / np.sqrt(np.einsum("...i,...i->...", w, t_O))[..., None]


class PointSum:
    """A third non-ellipsoidal model: the exact surface of point supports, computed here.

    ``unit_wrench`` sums the unit friction forces of the supports (in O), so the bounds
    search it through the protocol without knowing its class.
    """

    def __init__(self, points, weights) -> None:
        self.points = np.asarray(points, dtype=float)
        self.weights = np.asarray(weights, dtype=float) / np.sum(weights)
        self.matrix = None
        self.footprint = None
        self.extent_O = None
        self.centre = np.zeros(2)
        self.pressure = None
        self.rectangle_sides = None
        self.mean_radius = float(self.weights @ np.linalg.norm(self.points, axis=1))
        self.gamma = 1.0 / self.mean_radius

    def unit_wrench(self, t_O, half_sides=None):
        vx, vy, om = (t_O[..., i, None] for i in range(3))
        ux = vx - om * self.points[:, 1]
        uy = vy + om * self.points[:, 0]
        n = np.hypot(ux, uy)
        n = np.where(n > 0, n, 1.0)
        fx, fy = self.weights * ux / n, self.weights * uy / n
        tau = self.points[:, 0] * fy - self.points[:, 1] * fx
        return np.stack([fx.sum(-1), fy.sum(-1), tau.sum(-1)], axis=-1)

    def wrench_from_twist(self, t_O):
        return self.unit_wrench(np.asarray(t_O, dtype=float))

    def twist_from_wrench(self, w_O):
        raise NotImplementedError


def test_a_third_ellipsoid_gives_the_bounds_of_its_gamma():
    surface = EllipsoidByGamma(9.0)
    assert isinstance(surface, LimitSurface)
    mu = np.array([0.05, PAPER_MU, 0.6])
    third = compute_curvature_bounds(mu, 0.66, depth=0.32, width=0.48, contact=(-0.2, 0.1),
                                     limit_surface=surface)
    # the paper's closed form with rho = 1/gamma: the independent route is the cut at 9.0
    from motioncone import EllipsoidalLimitSurface
    own = compute_curvature_bounds(mu, 0.66, depth=0.32, width=0.48, contact=(-0.2, 0.1),
                                   limit_surface=EllipsoidalLimitSurface(9.0))
    np.testing.assert_array_equal(third.k_max, own.k_max)
    np.testing.assert_array_equal(third.k_min, own.k_min)


def test_a_third_non_ellipsoidal_surface_is_searched_through_the_protocol():
    pts = [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2), (0.0, 0.0)]
    surface = PointSum(pts, [1, 1, 1, 1, 2])
    b = compute_curvature_bounds([0.1, PAPER_MU, 0.5], 0.66, depth=0.32, width=0.48,
                                 limit_surface=surface)
    assert b.limit_surface_model == "exact" and bool(np.all(b.feasible))
    # independent route: a dense scan of the command angle with the wrench cone's facets
    psi = np.linspace(-1.2, 1.2, 24001)
    for mu, k_lo, k_hi in zip([0.1, PAPER_MU, 0.5], b.k_min, b.k_max, strict=True):
        k = np.tan(psi) / 0.66
        t = np.stack([np.ones_like(k), k * 0.66, k], axis=-1)  # v = 1, y_o = 0
        w = surface.unit_wrench(t)
        a = 0.16
        sticks = ((mu * w[:, 0] >= np.abs(w[:, 1]))
                  & (w[:, 2] + a * w[:, 1] <= 0.24 * w[:, 0] + 1e-12)
                  & (-(w[:, 2] + a * w[:, 1]) <= 0.24 * w[:, 0] + 1e-12))
        assert k[sticks].min() == pytest.approx(k_lo, abs=2e-4)
        assert k[sticks].max() == pytest.approx(k_hi, abs=2e-4)
    # the same supports as the library's exact surface: the same bounds
    from motioncone import PressureDistribution
    p = PressureDistribution.point_supports(pts, [1, 1, 1, 1, 2], depth=0.32, width=0.48)
    lib = compute_curvature_bounds(PushConfiguration.from_pressure(p, [0.1, PAPER_MU, 0.5], 0.66))
    np.testing.assert_allclose(b.k_max, lib.k_max, rtol=1e-9)
    assert isinstance(ExactLimitSurface(p), LimitSurface)
