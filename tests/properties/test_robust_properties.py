"""Property tests of the robust bounds: they stick for every parameter value in the box.

The robust interval is [max k_min, min k_max] over the box; it must be contained in the
plain bounds of every configuration in the box (checked at sampled points, independently of
the corner argument the library uses), and collapse to the plain bounds for a box that is a
single point. Boxes are drawn around the hard configurations of the bounds' strategies.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from motioncone import (
    PushConfiguration,
    compute_curvature_bounds,
    compute_robust_curvature_bounds,
)
from tests.properties.strategies import bounds_of, configurations, examples, finite
from tests.properties.test_bounds_properties import _at_least, _same_k

SAMPLES = 20  # sampled configurations per box


def robust_bounds(box):
    """The robust bounds of a box (the one place that knows the parameter names).

    box: mu, y_o as (lo, hi); contact as ((y1_lo, y1_hi), (y2_lo, y2_hi)); d_ro, depth,
    width as numbers.
    """
    nominal = PushConfiguration(box["mu"][0], box["d_ro"], depth=box["depth"],
                                width=box["width"])
    return compute_robust_curvature_bounds(nominal, mu_range=box["mu"], y_o_range=box["y_o"],
                                           contact_range=box["contact"])


@st.composite
def boxes(draw):
    """A box around a drawn configuration: mu in [mu, mu (1 + f)], y_o +- dy, the contact's
    ends moved outwards (y_1 down, y_2 up) within the face, so every sample is a segment."""
    cfg = draw(configurations())
    half = cfg["width"] / 2
    y1, y2 = cfg["contact"]
    f, dy, a, b = (draw(st.one_of(st.just(0.0), st.floats(1e-9, hi, **finite)))
                   for hi in (0.5, 0.2, 1.0, 1.0))
    return dict(mu=(cfg["mu"], cfg["mu"] * (1 + f) + 1e-3 * f),
                y_o=(cfg["y_o"] - dy, cfg["y_o"] + dy), d_ro=cfg["d_ro"], depth=cfg["depth"],
                width=cfg["width"],
                contact=((y1 - a * (y1 + half), y1), (y2, y2 + b * (half - y2))))


def _samples(box, rng):
    """SAMPLES configurations uniform in the box, with its two extreme corners."""
    u = rng.random((SAMPLES, 4))
    u[0], u[1] = 0.0, 1.0

    def within(lo, hi, t):  # lo + t (hi - lo) rounds outside [lo, hi] at t ~ 1: clip
        return np.where(t == 1.0, hi, np.clip(lo + t * (hi - lo), lo, hi))

    (y1_lo, y1_hi), (y2_lo, y2_hi) = box["contact"]
    return (within(*box["mu"], u[:, 0]), within(*box["y_o"], u[:, 1]),
            np.c_[within(y1_lo, y1_hi, u[:, 2]), within(y2_lo, y2_hi, u[:, 3])])


@given(boxes(), st.integers(0, 2**32 - 1))
@settings(max_examples=examples(100), deadline=None)
def test_robust_interval_is_inside_the_bounds_of_every_sample(box, seed):
    r = robust_bounds(box)
    mu, y_o, contact = _samples(box, np.random.default_rng(seed))
    b = compute_curvature_bounds(mu, box["d_ro"], y_o=y_o, depth=box["depth"],
                                 width=box["width"], contact=contact)
    if not r.feasible:
        assert np.isnan(r.k_min) and np.isnan(r.k_max)
        return
    assert float(r.k_min) <= float(r.k_max)
    assert np.all(b.feasible), "robust bounds feasible, but a configuration in the box is not"
    for i in range(SAMPLES):
        # (near the pole a bound's rounding grows with 1 + |y_o k|: _at_least allows that)
        assert _at_least(r.k_min, b.k_min[i], y_o[i]), (i, float(r.k_min), b.k_min[i])
        assert _at_least(-r.k_max, -b.k_max[i], y_o[i]), (i, float(r.k_max), b.k_max[i])
    # and a command inside the robust interval is admitted at every sample
    for k in (float(r.k_min), float(r.k_max)):
        if np.isfinite(k) and abs(k) < 1e9:
            assert np.all(b.admits(1.0, k))


@given(configurations())
@settings(max_examples=examples(150), deadline=None)
def test_a_point_box_gives_the_plain_bounds(cfg):
    y1, y2 = cfg["contact"]
    box = dict(mu=(cfg["mu"], cfg["mu"]), y_o=(cfg["y_o"], cfg["y_o"]), d_ro=cfg["d_ro"],
               depth=cfg["depth"], width=cfg["width"], contact=((y1, y1), (y2, y2)))
    r = robust_bounds(box)
    b = bounds_of(cfg)
    assert bool(r.feasible) == bool(b.feasible)
    assert _same_k(r.k_min, b.k_min, cfg["y_o"], rel=0.0, abs_=0.0)
    assert _same_k(r.k_max, b.k_max, cfg["y_o"], rel=0.0, abs_=0.0)
