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
