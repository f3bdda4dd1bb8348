"""The paper's formulas and the exact condition for them, checked from outside."""

import numpy as np
import pytest

from motioncone import (
    closed_form_half_span,
    closed_form_is_valid,
    compute_curvature_bounds,
    gamma_rectangle,
    paper_curvature_bounds,
)
from tests.helpers import lp_curvature_bounds


def test_centred_object_reduces_to_tan_over_d():
    mu = np.array([0.05, 0.2125, 1.0, 3.0])
    k_min, k_max = paper_curvature_bounds(mu, 0.66)
    np.testing.assert_allclose(k_max, mu / 0.66, rtol=1e-14)
    np.testing.assert_allclose(k_min, -mu / 0.66, rtol=1e-14)


def test_validity_condition_against_the_lp():
    """Where the condition holds the LP reaches the paper's values; just outside it does not."""
    mu, d_ro, depth, width = 0.3, 0.66, 0.32, 0.48
    g = float(gamma_rectangle(depth, width))
    ell = float(closed_form_half_span(mu, d_ro, depth, g))
    p_min, p_max = (float(x) for x in paper_curvature_bounds(mu, d_ro, 0.05))
    for y2, valid in ((ell * 1.01, True), (ell * 0.9, False)):
        contact = (-0.24, y2)
        assert bool(closed_form_is_valid(mu, d_ro, 0.05, depth, contact, g)) is valid
        lo, hi = lp_curvature_bounds(mu, d_ro, 0.05, depth, contact, g)
        assert hi == pytest.approx(p_max, rel=1e-7)
        assert bool(lo == pytest.approx(p_min, rel=1e-7)) is valid


def test_far_offset_invalidates_the_closed_form():
    assert not closed_form_is_valid(0.5, 0.3, 1.0, 0.32, (-0.24, 0.24), 6.0)
    b = compute_curvature_bounds(0.5, 0.3, y_o=1.0, depth=0.32, width=0.48)
    assert b.regime == "unbounded"
