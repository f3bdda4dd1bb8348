"""Coulomb friction cones: the half angle is arctan mu, the edges are unit vectors on the
facets, shapes broadcast, a bad mu is a ValueError.
"""

import numpy as np
import pytest

from motioncone.friction_cone import friction_cone_edges, friction_cone_facets, friction_half_angle


def test_half_angle_is_arctan():
    mu = np.array([0.0, 0.2, 1.0, 3.0])
    np.testing.assert_allclose(np.tan(friction_half_angle(mu)), mu, atol=1e-15)


@pytest.mark.parametrize("mu", [0.0, 0.05, 0.2125, 1.0, 10.0])
def test_edges_are_unit_and_on_the_facets(mu):
    edges = friction_cone_edges(mu)
    facets = friction_cone_facets(mu)
    np.testing.assert_allclose(np.linalg.norm(edges, axis=-1), 1.0)
    # each edge lies on one facet and inside the other
    prod = facets @ edges.T  # (facet, edge)
    np.testing.assert_allclose(prod[0, 0], 0.0, atol=1e-14 * (1 + mu))
    np.testing.assert_allclose(prod[1, 1], 0.0, atol=1e-14 * (1 + mu))
    assert prod[0, 1] >= -1e-15 and prod[1, 0] >= -1e-15
    # the tangent-to-normal ratio at the edges is +-mu
    np.testing.assert_allclose(edges[:, 1] / edges[:, 0], [mu, -mu], atol=1e-12)


def test_broadcast_shapes():
    mu = np.full((3, 1, 2), 0.3)
    assert friction_cone_edges(mu).shape == (3, 1, 2, 2, 2)
    assert friction_cone_facets(mu).shape == (3, 1, 2, 2, 2)


@pytest.mark.parametrize("bad", [-0.1, np.nan, np.inf, "a"])
def test_bad_mu(bad):
    with pytest.raises(ValueError, match="mu must be"):
        friction_cone_edges(bad)


@pytest.mark.parametrize("f", [friction_cone_edges, friction_cone_facets, friction_half_angle])
def test_bad_mu_message_names_the_parameter_the_bound_and_the_meaning(f):
    with pytest.raises(ValueError) as err:
        f(-0.1)
    assert str(err.value) == ("mu must be finite and >= 0.0 (a Coulomb friction coefficient), "
                              "got -0.1")
