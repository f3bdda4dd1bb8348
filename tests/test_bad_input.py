"""Bad input to compute_curvature_bounds: a ValueError naming the parameter, its value and
what was expected; a contact within rounding of the face edge, float32 and ints accepted.
"""

import numpy as np
import pytest

from motioncone import compute_curvature_bounds

GEOM = dict(depth=0.32, width=0.48)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(mu=-0.1, d_ro=0.66), r"mu must be finite and >= 0.0 .*got -0.1"),
        (dict(mu=np.nan, d_ro=0.66), r"mu must be finite .*got nan"),
        (dict(mu=np.inf, d_ro=0.66), r"mu must be finite .*got inf"),
        (dict(mu=[0.2, -1.0], d_ro=0.66), r"mu must be .*got -1.0 at index \(1,\)"),
        (dict(mu="0.2", d_ro=0.66), r"mu must be a real number"),
        (dict(mu=True, d_ro=0.66), r"mu must be a real number, not a boolean"),
        (dict(mu=0.2, d_ro=0.0), r"d_ro must be finite and > 0.0 .*got 0.0"),
        (dict(mu=0.2, d_ro=-1.0), r"d_ro must be .*got -1.0"),
        (dict(mu=0.2, d_ro=0.66, y_o=np.inf), r"y_o must be finite .*got inf"),
        (dict(mu=0.2, d_ro=0.66, depth=0.0, width=0.48), r"depth must be finite and > 0.0"),
        (dict(mu=0.2, d_ro=0.66, depth=0.32, width=-0.48), r"width must be .*got -0.48"),
        (dict(mu=0.2, d_ro=0.66, depth=0.32), r"depth and width must be given together"),
        (dict(mu=0.2, d_ro=0.66, width=0.32), r"depth and width must be given together"),
        (dict(mu=0.2, d_ro=0.66, contact=(0, 0.1)), r"contact needs the object geometry"),
        (dict(mu=0.2, d_ro=0.66, contact=(0.1, -0.1), **GEOM),
         r"contact must have y_1 <= y_2, got \(0.1, -0.1\)"),
        (dict(mu=0.2, d_ro=0.66, contact=(-0.1, 0.3), **GEOM),
         r"contact must lie on the pushed face.*0.24.*got \(-0.1, 0.3\)"),
        (dict(mu=0.2, d_ro=0.66, contact=(0.0, 0.1, 0.2), **GEOM),
         r"contact must have shape \(\.\.\., 2\)"),
        (dict(mu=0.2, d_ro=0.66, contact=(np.nan, 0.1), **GEOM), r"contact must be finite"),
        (dict(mu=[0.1, 0.2, 0.3], d_ro=[0.5, 0.6]),
         r"do not broadcast.*mu with shape \(3,\), d_ro with shape \(2,\)"),
        (dict(mu=0.2, d_ro=0.66, limit_surface="ellipse", **GEOM),
         r"limit_surface must be None .*'exact' .*or a LimitSurface \(an "
         r"EllipsoidalLimitSurface, an ExactLimitSurface or another model\), got 'ellipse'"),
        (dict(mu=0.2, d_ro=0.66, limit_surface=3.0, **GEOM), r"limit_surface must be None"),
    ],
)
def test_bad_input_names_parameter_value_and_expectation(kwargs, match):
    with pytest.raises(ValueError, match=match):
        compute_curvature_bounds(**kwargs)


def test_contact_within_rounding_of_the_face_edge_is_accepted():
    w = 0.48
    edge = (-w / 2, w / 2 * (1 + 1e-15))
    b = compute_curvature_bounds(0.2, 0.66, depth=0.32, width=w, contact=edge)
    assert b.feasible


def test_float32_and_int_inputs_are_upcast_to_float64():
    b = compute_curvature_bounds(np.float32(0.2), 1, depth=np.float32(0.32), width=0.48)
    assert b.k_max.dtype == np.float64
    ref = compute_curvature_bounds(float(np.float32(0.2)), 1.0, depth=float(np.float32(0.32)),
                                   width=0.48)
    assert float(b.k_max) == float(ref.k_max)
