"""Contact wrench cones: the closed-form facets against hulls of the Jacobian's rays."""

import numpy as np
import pytest

from motioncone import face_wrench_cone_facets, face_wrench_cone_rays
from motioncone.contact import wrench_from_force
from motioncone.wrench_cone import wrench_cone_from_contacts


def test_face_facets_describe_the_hull_of_the_face_rays():
    rng = np.random.default_rng(5)
    for _ in range(50):
        mu = rng.uniform(0.01, 2)
        y1 = rng.uniform(-0.3, 0.3)
        y2 = y1 + rng.uniform(0.001, 0.3)
        f = face_wrench_cone_facets(mu, 0.4, (y1, y2))
        r = face_wrench_cone_rays(mu, 0.4, (y1, y2))
        prod = r @ f.T  # (ray, facet)
        assert np.all(prod >= -1e-12)
        assert np.all((np.abs(prod) < 1e-12).sum(axis=0) == 2)  # each facet holds 2 rays
        hull = wrench_cone_from_contacts(mu, [(-0.2, y1), (-0.2, y2)])
        unit = f / np.linalg.norm(f, axis=1, keepdims=True)
        for n in hull.facets:
            assert np.min(np.linalg.norm(unit - n, axis=1)) < 1e-9


def test_distributed_forces_along_the_segment_are_inside_the_cone():
    """The line contact equals its two ends: any force of the friction cone applied
    anywhere on the segment gives a wrench inside the cone of the end points."""
    rng = np.random.default_rng(8)
    mu, depth, y1, y2 = 0.4, 0.32, -0.1, 0.2
    cone = wrench_cone_from_contacts(mu, [(-depth / 2, y1), (-depth / 2, y2)])
    f_n = rng.uniform(0.1, 1.0, 200)
    f_t = rng.uniform(-1, 1, 200) * mu * f_n
    y = rng.uniform(y1, y2, 200)
    w = wrench_from_force(np.c_[f_n, f_t], np.c_[np.full(200, -depth / 2), y])
    assert np.all(cone.contains(w, tol=1e-12))
    # and forces beyond the segment or outside the friction cone are not
    outside = wrench_from_force([1.0, 0.0], [-depth / 2, y2 + 0.05])
    too_steep = wrench_from_force([1.0, 1.1 * mu], [-depth / 2, 0.0])
    assert not cone.contains(outside) and not cone.contains(too_steep)


def test_point_contact_and_zero_friction_cones_are_lower_dimensional():
    assert wrench_cone_from_contacts(0.3, [(-0.16, 0.05)]).dim == 2
    assert wrench_cone_from_contacts(0.0, [(-0.16, -0.1), (-0.16, 0.1)]).dim == 2
    ray = wrench_cone_from_contacts(0.0, [(-0.16, 0.05)])
    assert ray.dim == 1
    np.testing.assert_allclose(ray.rays[0], np.array([1.0, 0.0, -0.05]) / np.hypot(1, 0.05))


def test_two_pads_and_a_side_contact():
    # a bumper with two separate pads, and a contact on the box's left side (normal -y)
    cone = wrench_cone_from_contacts([0.3, 0.3, 0.5], [(-0.16, -0.2), (-0.16, 0.2), (0.0, 0.24)],
                                     [(1.0, 0.0), (1.0, 0.0), (0.0, -1.0)])
    assert cone.dim == 3 and cone.contains([1.0, -1.0, 0.0])  # pushing back and right
    with pytest.raises(ValueError, match=r"points_O must have shape \(n, 2\)"):
        wrench_cone_from_contacts(0.3, [1.0, 2.0, 3.0])


def test_batched_face_rays_are_the_unit_edge_forces_at_the_contact_ends():
    """Each ray is the wrench ``(f_x, f_y, x f_y - y f_x)`` of a unit force ``(1, +-mu)``
    at a contact end ``(-depth/2, y_i)``, for every member of a batch."""
    mu = np.array([[0.0], [0.3]])  # (2, 1) against contacts (3, 2): batch shape (2, 3)
    depth = 0.32
    contact = np.array([(-0.24, 0.24), (-0.01, 0.2), (0.05, 0.05)])
    rays = face_wrench_cone_rays(mu, depth, contact)
    assert rays.shape == (2, 3, 4, 3)
    for i in range(2):
        m = mu[i, 0]
        for j, (y1, y2) in enumerate(contact):
            want = []
            for y in (y1, y2):
                for s in (1.0, -1.0):  # the edge towards +y first
                    fx, fy = np.array([1.0, s * m]) / np.hypot(1.0, m)
                    want.append((fx, fy, -depth / 2 * fy - y * fx))
            np.testing.assert_allclose(rays[i, j], want, rtol=1e-14, atol=1e-16)


@pytest.mark.parametrize("args, message", [
    ((-0.1, 0.32, (-0.1, 0.1)),
     "mu must be finite and >= 0.0 (a Coulomb friction coefficient), got -0.1"),
    ((0.3, 0.0, (-0.1, 0.1)), "depth must be finite and > 0.0 (metres), got 0.0"),
    ((0.3, -0.2, (-0.1, 0.1)), "depth must be finite and > 0.0 (metres), got -0.2"),
    (([0.1, 0.2], [0.3, 0.3, 0.3], (-0.1, 0.1)),
     "parameters do not broadcast together under NumPy rules: mu with shape (2,), "
     "depth with shape (3,), contact with shape ()"),
])
@pytest.mark.parametrize("cone", [face_wrench_cone_facets, face_wrench_cone_rays])
def test_face_cone_bad_input_names_the_parameter(cone, args, message):
    with pytest.raises(ValueError) as err:
        cone(*args)
    assert str(err.value) == message


@pytest.mark.parametrize("args, message", [
    ((-0.1, [(-0.16, 0.0)]),
     "mu must be finite and >= 0.0 (a Coulomb friction coefficient), got -0.1"),
    ((0.3, [(np.nan, 0.0)]), "points_O must be finite (contact points in O), got nan at "
     "index (0, 0)"),
    ((0.3, [(-0.16, 0.0, 0.0), (-0.16, 0.1, 0.0)]),
     "points_O must have shape (n, 2) with n >= 1, got shape (2, 3)"),
])
def test_wrench_cone_from_contacts_bad_input_names_the_parameter(args, message):
    with pytest.raises(ValueError) as err:
        wrench_cone_from_contacts(*args)
    assert str(err.value) == message


def test_wrench_cone_from_contacts_tolerance_merges_a_tiny_segment_into_a_point():
    """A segment far below ``tol`` is the point contact's planar fan; at the default
    tolerance the same segment spans a full-dimensional cone."""
    pts = [(-0.16, 0.05), (-0.16, 0.05 + 1e-7)]
    assert wrench_cone_from_contacts(0.3, pts).dim == 3
    merged = wrench_cone_from_contacts(0.3, pts, tol=1e-3)
    point = wrench_cone_from_contacts(0.3, pts[:1])
    assert merged.dim == point.dim == 2
    # the fan of the point contact: its two edge wrenches lie in the merged cone
    rays = face_wrench_cone_rays(0.3, 0.32, (0.05, 0.05))
    assert np.all(merged.contains(rays, tol=1e-6))
    np.testing.assert_allclose(np.abs(merged.equalities @ point.equalities.T), 1.0, rtol=1e-6)
