"""Unknown loads: bounds for every pressure distribution of a footprint.

The any-load interval is checked against independent routes: scipy's linear program for
the worst-load problem, an interior grid (the worst load lies on the boundary), a finer
boundary sample (convergence), the exact-surface bounds of its own worst loads
(attained) and of the uniform box (contained), and a scan in the command angle (one
interval).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from motioncone import (
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
)
from motioncone import loads as L
from motioncone.cases import PAPER_MU
from motioncone.loads import compute_unknown_load_bounds

MU = PAPER_MU
HUSKY = dict(depth=0.32, width=0.48)
SQUARE = [(-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05)]


def _loads(mu, d_ro, *, centre_region=None, **geometry):
    """The any-load bounds of the push ``(mu, d_ro, **geometry)``."""
    return compute_unknown_load_bounds(PushConfiguration(mu, d_ro, **geometry),
                                       centre_region=centre_region)


def _exact_bounds(load, d_centre=0.66, y_centre=0.0, mu=MU):
    return compute_curvature_bounds(PushConfiguration.from_pressure(load, mu, d_centre, y_centre))


def test_husky_numbers():
    uniform = compute_curvature_bounds(MU, 0.66, limit_surface="exact", **HUSKY)
    known = _loads(MU, 0.66, **HUSKY)
    region = _loads(MU, 0.66, centre_region=SQUARE, **HUSKY)
    nothing = _loads(MU, 0.66, centre_region="footprint", **HUSKY)
    assert float(known.k_max) == pytest.approx(0.315767227501, rel=1e-9)
    assert float(known.k_min) == pytest.approx(-float(known.k_max), rel=1e-9)
    assert float(region.k_max) == pytest.approx(0.290668668761, rel=1e-9)
    assert (float(nothing.k_min), float(nothing.k_max)) == (0.0, 0.0)
    assert nothing.regime == "single_curvature"
    assert float(region.k_max) < float(known.k_max) < float(uniform.k_max)
    # the worst load of the known centre: two diagonal corners, half the load each
    load = known.k_max_load
    assert load.points.round(9).tolist() == [[-0.16, -0.24], [0.16, 0.24]]
    assert load.weights == pytest.approx([0.5, 0.5], abs=1e-9)
    # the region's worst centre is its front-left corner
    assert region.k_max_load.centre == pytest.approx([0.05, 0.05], abs=1e-9)


@pytest.mark.parametrize("kwargs", [
    dict(),
    dict(centre_region=SQUARE),
    dict(contact=(-0.1, 0.2)),
    dict(y_o=0.1),
])
def test_the_worst_loads_attain_the_bounds(kwargs):
    b = _loads(MU, 0.66, **HUSKY, **kwargs)
    for k, load in ((b.k_min, b.k_min_load), (b.k_max, b.k_max_load)):
        # the keyword form's footprint frame is O: its contact is the same segment
        push = PushConfiguration.from_pressure(load, MU, *b.footprint_centre,
                                               contact=kwargs.get("contact"))
        e = compute_curvature_bounds(push)
        own = e.k_min if k < 0 else e.k_max
        assert float(own) == pytest.approx(float(k), rel=1e-6)
        assert _inside(b, e)


#: Relative slack of containment: both searches stop within about 1e-13 rad of a root.
RTOL = 1e-9


def _inside(b, e):
    """The interval of ``b`` lies in that of ``e`` (to RTOL)."""
    slack = RTOL * max(abs(float(b.k_min)), abs(float(b.k_max)))
    return bool(e.k_min <= b.k_min + slack and b.k_max <= e.k_max + slack)


def test_contained_in_the_uniform_box_and_a_point_load():
    b = _loads(MU, 0.66, **HUSKY)
    for load in (PressureDistribution.uniform_rectangle_of(0.32, 0.48),
                 PressureDistribution.point_supports([(0.0, 0.0)], [1.0], **HUSKY)):
        e = _exact_bounds(load)
        assert _inside(b, e)


def test_simplex_matches_scipy_linprog():
    rng = np.random.default_rng(1)
    for trial in range(40):
        n, m = int(rng.integers(8, 200)), int(rng.integers(1, 5))
        cfg = L._Config(MU, 0.66, 0.0, 0.32, 0.48, -0.24, 0.24)
        pts = L._boundary(cfg, rng.uniform(0, 1.6, n))
        pts = np.vstack([pts, [[-0.16, -0.24], [0.16, -0.24], [0.16, 0.24], [-0.16, 0.24]]])
        region = rng.uniform([-0.16, -0.24], [0.16, 0.24], (m, 2))
        g = rng.normal(size=len(pts))
        value, x = L._worst_load(g, pts, region)
        a = np.zeros((4, len(pts) + m))
        a[0, :len(pts)] = 1
        a[1, len(pts):] = 1
        a[2:, :len(pts)] = pts.T
        a[2:, len(pts):] = -region.T
        ref = linprog(np.r_[g, np.zeros(m)], A_eq=a, b_eq=[1, 1, 0, 0], bounds=(0, None))
        assert value == pytest.approx(ref.fun, abs=1e-10), trial
        assert np.count_nonzero(x > 1e-12) <= 4
        hull = x @ pts
        assert np.min(np.abs(region - hull).sum(axis=1)) >= 0  # centre is a real point
        assert x.sum() == pytest.approx(1.0)


def test_the_worst_load_lies_on_the_boundary():
    """Loads on an interior grid are no worse than the boundary's (the ray argument)."""
    b = _loads(MU, 0.66, **HUSKY)
    cfg = L._Config(MU, 0.66, 0.0, 0.32, 0.48, -0.24, 0.24)
    x, y = np.meshgrid(np.linspace(-0.16, 0.16, 17), np.linspace(-0.24, 0.24, 25))
    grid = np.c_[x.ravel(), y.ravel()]
    fine = L._boundary(cfg, np.linspace(0, 1.6, 3201))
    for psi in np.arctan(0.66 * np.array([float(b.k_max), 0.2, -0.3, 1.0])):
        g = L._facet_values(cfg, grid, psi)
        ours = L._facet_values(cfg, fine, psi)
        for f in range(5):
            ref = linprog(g[:, f], A_eq=np.vstack([np.ones(len(grid)), grid.T]),
                          b_eq=[1, 0, 0], bounds=(0, None))
            value, _ = L._worst_load(ours[:, f], fine, np.zeros((1, 2)))
            assert value <= ref.fun + 1e-9, (psi, f)
        assert psi != np.arctan(0.66 * float(b.k_max)) or min(
            linprog(g[:, f], A_eq=np.vstack([np.ones(len(grid)), grid.T]), b_eq=[1, 0, 0],
                    bounds=(0, None)).fun for f in range(5)) >= -1e-12


def test_the_boundary_sample_has_converged(monkeypatch):
    base = _loads(MU, 0.66, centre_region=SQUARE, **HUSKY)
    monkeypatch.setattr(L, "BOUNDARY_POINTS", 2 * L.BOUNDARY_POINTS + 1)
    monkeypatch.setattr(L, "ZOOM_ROUNDS", L.ZOOM_ROUNDS + 1)
    fine = _loads(MU, 0.66, centre_region=SQUARE, **HUSKY)
    assert float(fine.k_max) == pytest.approx(float(base.k_max), rel=1e-10)
    assert float(fine.k_min) == pytest.approx(float(base.k_min), rel=1e-10)


@pytest.mark.parametrize("kwargs", [dict(), dict(centre_region=SQUARE), dict(y_o=0.15),
                                    dict(contact=(0.05, 0.24))])
def test_the_stable_set_is_one_interval(kwargs):
    b = _loads(MU, 0.66, **HUSKY, **kwargs)
    cfg = L._Config(MU, 0.66, kwargs.get("y_o", 0.0), 0.32, 0.48,
                    *kwargs.get("contact", (-0.24, 0.24)))
    region = L._centre_region(kwargs.get("centre_region"), 0.32, 0.48, np.zeros(2))
    pts = L._boundary(cfg, L._base_sample(cfg))
    psi = np.linspace(-np.pi / 2 + 1e-6, np.pi / 2 - 1e-6, 181)
    stable = np.array([L._margin(cfg, pts, region, p)[0] >= 0 for p in psi])
    runs = np.count_nonzero(np.diff(stable.astype(int)) == 1) + int(stable[0])
    assert runs <= 1
    k = np.tan(psi) / 0.66
    if stable.any():
        assert k[stable].min() >= float(b.k_min) - 1e-9
        assert k[stable].max() <= float(b.k_max) + 1e-9


def test_thin_contacts_and_frictionless_bumpers():
    centre = _loads(MU, 0.66, contact=(0.0, 0.0), **HUSKY)
    assert (float(centre.k_min), float(centre.k_max), bool(centre.feasible)) == (0.0, 0.0, True)
    off = _loads(MU, 0.66, contact=(0.1, 0.1), **HUSKY)
    assert not off.feasible and off.regime == "infeasible"
    smooth = _loads(0.0, 0.66, **HUSKY)
    assert (float(smooth.k_min), float(smooth.k_max)) == (0.0, 0.0)


def test_a_contact_beside_the_centre_line():
    """The straight push slides; turning towards the contact may still stick."""
    b = _loads(MU, 0.66, contact=(0.02, 0.24), **HUSKY)
    e = compute_curvature_bounds(MU, 0.66, contact=(0.02, 0.24), limit_surface="exact", **HUSKY)
    if b.feasible:
        assert _inside(b, e)
    assert not bool(e.admits(1.0, 0.0))


def test_push_form_with_a_pressure_uses_its_footprint_and_centre():
    legs = PressureDistribution.point_supports(
        [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3], **HUSKY)
    push = PushConfiguration.from_pressure(legs, MU, 0.66)
    b = compute_unknown_load_bounds(push)
    # the keyword form with a one-vertex region: d_ro locates the footprint's middle
    same = _loads(MU, 0.66, **HUSKY, centre_region=[(0.05, 0.0)])
    assert b.footprint_centre == pytest.approx([0.66, 0.0])
    assert float(same.k_max) == pytest.approx(float(b.k_max), rel=1e-9)
    e = compute_curvature_bounds(push)
    assert _inside(b, e)
    assert float(b.k_max) < float(e.k_max)


def test_a_one_vertex_region_is_a_known_centre():
    known = _loads(MU, 0.66, **HUSKY)
    one = _loads(MU, 0.66, centre_region=[(0.0, 0.0)], **HUSKY)
    assert float(one.k_max) == float(known.k_max)


def test_batch_equals_loop():
    mu = np.array([[0.15], [0.3]])
    d = np.array([0.5, 0.66, 1.0])
    b = _loads(mu, d, **HUSKY)
    assert b.shape == (2, 3) and b.k_max_load.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            one = _loads(float(mu[i, 0]), float(d[j]), **HUSKY)
            assert float(b.k_max[i, j]) == float(one.k_max)
            assert float(b.k_min[i, j]) == float(one.k_min)
    assert _loads([MU], 0.66, **HUSKY).shape == (1,)


def test_planner_interface():
    b = _loads(MU, 0.66, **HUSKY)
    assert b.admits(1.0, 0.3).tolist() is True
    assert b.admits(1.0, 0.32).tolist() is False
    v, w = b.project(1.0, 0.5)
    assert float(w) == pytest.approx(float(b.k_max))


@pytest.mark.parametrize("kwargs, match", [
    (dict(centre_region="anywhere"), "centre_region must be None"),
    (dict(centre_region=[(0.2, 0.0)]), "centre_region must lie in the footprint"),
    (dict(centre_region=[0.0, 0.0]), r"centre_region must have shape \(m, 2\)"),
    (dict(centre_region=[(np.nan, 0.0)]), "centre_region"),
])
def test_bad_regions(kwargs, match):
    with pytest.raises(ValueError, match=match):
        _loads(MU, 0.66, **HUSKY, **kwargs)


def test_bad_geometry():
    with pytest.raises(ValueError, match="need the object's footprint"):
        _loads(MU, 0.66)
    with pytest.raises(ValueError, match="d_ro must put the robot's wheel axis behind"):
        _loads(MU, 0.1, **HUSKY)
    with pytest.raises(ValueError, match="mu"):
        compute_unknown_load_bounds(PushConfiguration(-1.0, 0.66, **HUSKY))
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        compute_unknown_load_bounds(MU)
