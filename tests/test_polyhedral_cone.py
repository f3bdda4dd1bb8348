"""Polyhedral cones: rays and facets convert both ways (membership kept, interior and
duplicate rays dropped, a point contact's fan keeps its equality), the dual of the dual is
the cone, a plane cut agrees with a linear program, nearly parallel rays, bad input.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from motioncone.polyhedral_cone import (
    cone_from_facets,
    cone_from_rays,
    dual_cone,
    intersect_cone_with_plane,
)
from tests.properties.strategies import examples


def in_cone_lp(rays, x):
    """Membership by LP feasibility: x = rays^T lambda, lambda >= 0."""
    res = linprog(np.zeros(len(rays)), A_eq=np.asarray(rays).T, b_eq=x,
                  bounds=[(0, None)] * len(rays), method="highs")
    return res.status == 0


def random_pointed_rays(seed, m):
    rng = np.random.default_rng(seed)
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    r = rng.normal(size=(m, 3))
    r = r - np.outer(r @ axis, axis)  # tangential part only
    return r + 0.8 * axis  # all in the open half-space axis . x > 0: a pointed cone


@given(st.integers(0, 10_000), st.integers(3, 12))
@settings(max_examples=examples(60), deadline=None)
def test_rays_facets_round_trip_and_membership(seed, m):
    rays = random_pointed_rays(seed, m)
    cone = cone_from_rays(rays)
    assert cone.dim == 3 and cone.is_pointed
    # every generator satisfies every facet; each facet is tight on >= 2 extreme rays
    units = rays / np.linalg.norm(rays, axis=1, keepdims=True)
    assert np.all(units @ cone.facets.T >= -1e-9)
    tight = np.abs(cone.rays @ cone.facets.T) < 1e-9
    assert np.all(tight.sum(axis=0) >= 2)
    # rays -> facets -> rays gives the same extreme rays
    back = cone_from_facets(cone.facets)
    assert len(back.rays) == len(cone.rays)
    for r in cone.rays:
        assert np.min(np.linalg.norm(back.rays - r, axis=1)) < 1e-9
    # H-membership agrees with an LP on the generators
    rng = np.random.default_rng(seed + 1)
    for x in rng.normal(size=(20, 3)) + units.mean(axis=0):
        if np.min(np.abs(cone.facets @ x)) < 1e-7:
            continue
        assert bool(cone.contains(x)) == in_cone_lp(rays, x)


def test_interior_and_duplicate_rays_are_removed():
    rays = np.array([[1, 0, 1], [0, 1, 1], [-1, 0, 1], [0, -1, 1], [0, 0, 1], [2, 0, 2]], float)
    cone = cone_from_rays(rays)
    assert len(cone.rays) == 4 and len(cone.facets) == 4


def test_point_contact_fan_keeps_its_equality():
    cone = cone_from_rays([[1.0, 0.3, -0.1], [1.0, -0.3, 0.2]])
    assert cone.dim == 2 and len(cone.equalities) == 1 and len(cone.facets) == 2
    inside = 0.5 * np.array([1.0, 0.3, -0.1]) + 0.5 * np.array([1.0, -0.3, 0.2])
    assert cone.contains(inside)
    # a point just off the plane, but inside the two in-plane facets, is not in the cone
    off = inside + 1e-3 * cone.equalities[0]
    assert np.all(cone.facets @ off >= 0)
    assert not cone.contains(off)


def test_ray_line_plane_and_space():
    ray = cone_from_rays([[0, 0, 2.0]])
    assert ray.dim == 1 and len(ray.facets) == 1 and ray.contains([0, 0, 1]) and not ray.contains(
        [0, 0, -1])
    line = cone_from_rays([[0, 0, 1.0], [0, 0, -1.0]])
    assert len(line.lines) == 1 and line.contains([0, 0, -3])
    half_plane = cone_from_rays([[1, 0, 0], [-1, 0, 0], [0, 1, 0]])
    assert half_plane.dim == 2 and len(half_plane.lines) == 1
    assert half_plane.contains([-5, 1, 0]) and not half_plane.contains([0, -1, 0])
    space = cone_from_rays(np.vstack([np.eye(3), -np.eye(3)]))
    assert space.dim == 3 and len(space.lines) == 3 and space.contains([-1, 2, -3])
    half_space = cone_from_rays(np.vstack([np.eye(3), -np.eye(3)[:2]]))
    assert len(half_space.facets) == 1
    np.testing.assert_allclose(half_space.facets[0], [0, 0, 1])


def test_dual_of_dual_is_the_cone():
    rays = random_pointed_rays(3, 7)
    cone = cone_from_rays(rays)
    again = dual_cone(dual_cone(cone))
    for r in cone.rays:
        assert np.min(np.linalg.norm(again.rays - r, axis=1)) < 1e-9


@given(st.integers(0, 10_000))
@settings(max_examples=examples(40), deadline=None)
def test_plane_cut_matches_lp(seed):
    rays = random_pointed_rays(seed, 6)
    rng = np.random.default_rng(seed)
    n = rng.normal(size=3)
    cone = cone_from_rays(rays)
    cut = intersect_cone_with_plane(cone, n)
    # every generator of the cut is in the cone and on the plane
    for g in cut.rays:
        assert abs(g @ n) < 1e-9 * np.linalg.norm(n)
        assert bool(cone.contains(g, tol=1e-8))
    # extreme points of the cut: maximise/minimise a direction inside the plane by LP
    if cut.dim == 0:
        return
    basis = np.linalg.svd(n[None, :])[2][1:]
    for d in basis:
        # max d.x over cone ∩ plane ∩ {c.x = 1} with c a direction in the cut
        c = cut.rays.sum(axis=0)
        res = linprog(-d @ np.asarray(rays).T, A_eq=np.vstack([n @ rays.T, c @ rays.T]),
                      b_eq=[0.0, 1.0], bounds=[(0, None)] * len(rays), method="highs")
        assert res.status == 0
        best = max(d @ (g / (c @ g)) for g in cut.rays)
        assert -res.fun == pytest.approx(best, rel=1e-7, abs=1e-9)


def test_plane_cut_of_a_fan_is_a_ray_or_origin():
    fan = cone_from_rays([[1.0, 1.0, 0.0], [1.0, -1.0, 0.0]])
    cut = intersect_cone_with_plane(fan, [0, 1, 0])
    assert cut.dim == 1
    np.testing.assert_allclose(cut.rays[0], [1, 0, 0], atol=1e-12)
    miss = intersect_cone_with_plane(fan, [1, 0, 0])
    assert miss.dim == 0


def test_bad_inputs():
    with pytest.raises(ValueError, match=r"rays must have shape \(m, 3\)"):
        cone_from_rays([1, 2, 3])
    with pytest.raises(ValueError, match="normal must be a non-zero"):
        intersect_cone_with_plane(cone_from_rays(np.eye(3)), [0, 0, 0])


@given(st.floats(1e-9, 1e-3), st.integers(0, 1000))
@settings(max_examples=examples(60), deadline=None)
def test_nearly_parallel_rays(angle, seed):
    """A thin cone (rays within `angle` of each other) keeps its rays inside its facets."""
    rng = np.random.default_rng(seed)
    base = np.array([1.0, 0.2, -0.3])
    rays = base + angle * rng.normal(size=(5, 3))
    cone = cone_from_rays(rays)
    units = rays / np.linalg.norm(rays, axis=1, keepdims=True)
    assert len(cone.facets)  # a 3-d thin cone, a fan or a ray: each has facets
    assert np.all(units @ cone.facets.T >= -1e-7)
    assert bool(cone.contains(units.mean(axis=0), tol=1e-6))
    # a facet of a cone this thin is within ~angle of containing -base: membership can only
    # tell them apart with a tolerance below the cone's own size
    assert not bool(cone.contains(-base, tol=1e-3 * angle))
