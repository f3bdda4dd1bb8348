"""Contact kinematics: the torque of a contact force (against the cross product), the
contact Jacobian as the wrench of the rotated force (the paper's torque row has the
opposite sign), the points of a face contact, bad input.
"""

import numpy as np
import pytest

from motioncone import contact_jacobian
from motioncone.contact import edge_wrenches, face_contact_points, wrench_from_force


def test_torque_convention_against_cross_product():
    rng = np.random.default_rng(0)
    p = rng.normal(size=(20, 2))
    f = rng.normal(size=(20, 2))
    w = wrench_from_force(f, p)
    cross = np.cross(np.c_[p, np.zeros(20)], np.c_[f, np.zeros(20)])[:, 2]
    np.testing.assert_allclose(w[:, 2], cross)
    np.testing.assert_allclose(w[:, :2], f)


def test_jacobian_equals_wrench_of_rotated_force():
    rng = np.random.default_rng(1)
    p = rng.normal(size=(10, 2))
    ang = rng.uniform(-np.pi, np.pi, 10)
    n = np.c_[np.cos(ang), np.sin(ang)]
    t = np.c_[-n[:, 1], n[:, 0]]
    fc = rng.normal(size=(10, 2))
    j = contact_jacobian(p, n)
    via_j = np.einsum("nij,nj->ni", j, fc)
    direct = wrench_from_force(fc[:, :1] * n + fc[:, 1:] * t, p)
    np.testing.assert_allclose(via_j, direct, atol=1e-14)


def test_paper_torque_row_has_opposite_sign():
    """CONVENTIONS.md: the paper's J_p,i torque row is d cos + W/2 sin; ours is its negative."""
    theta, d_i, w_o = np.radians(12.0), 0.1, 0.32
    w = edge_wrenches(np.tan(theta), (-w_o / 2, d_i))
    paper_first_column = d_i * np.cos(theta) + 0.5 * w_o * np.sin(theta)
    np.testing.assert_allclose(w[0, 2], -paper_first_column)


def test_face_points():
    pts = face_contact_points([0.2, 0.4], [(-0.1, 0.1), (0.0, 0.0)])
    np.testing.assert_allclose(pts[..., 0], [[-0.1, -0.1], [-0.2, -0.2]])
    np.testing.assert_allclose(pts[1, :, 1], 0.0)


def test_bad_inputs():
    with pytest.raises(ValueError, match="normal_O must be a non-zero"):
        contact_jacobian((0, 0), (0, 0))
    with pytest.raises(ValueError, match=r"point_O must have shape \(\.\.\., 2\)"):
        contact_jacobian((0, 0, 0))
    with pytest.raises(ValueError, match="depth must be"):
        face_contact_points(0.0, (0, 0))
