"""Property tests of the unknown-load bounds.

For a drawn footprint, friction, offset and centre of friction, the any-load interval must
lie inside the exact-surface bounds of every sampled load with that centre -- legs,
densities and point supports, each mixed with one point support that moves its centre to
the drawn one -- and be attained: its own worst loads, evaluated with an
ExactLimitSurface, have bounds within 1e-6 of it. LOADS_PER_DRAW x the examples gives
over a thousand loads.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds
from motioncone.loads import compute_unknown_load_bounds
from tests.properties.strategies import examples, finite

LOADS_PER_DRAW = 110
#: containment slack: both searches stop within about 1e-13 rad of a root
RTOL = 1e-9


def _recentred(points, weights, centre, half):
    """The load mixed with one support on the ray from its centre through ``centre``.

    ``(1 - t) p + t delta_q`` with ``q`` where that ray leaves the footprint, so the
    mixture's centre is ``centre`` (the load itself if its centre is already there).
    """
    m = weights @ points / weights.sum()
    d = centre - m
    if np.allclose(d, 0.0, atol=1e-12):
        return points, weights
    with np.errstate(divide="ignore"):
        s = np.min(np.where(d != 0, (np.sign(d) * half - m) / d, np.inf))  # q = m + s d
    t = 1.0 / s
    q = m + s * d
    w = weights / weights.sum()
    return np.vstack([points, q]), np.r_[(1 - t) * w, t]


def _sample_loads(rng, depth, width, centre, n):
    half = np.array([depth, width]) / 2
    for i in range(n):
        kind = i % 3
        if kind == 0:  # legs
            k = int(rng.integers(1, 6))
            pts = rng.uniform(-half, half, (k, 2))
            w = rng.uniform(0.1, 1.0, k)
        elif kind == 1:  # a smooth density on a coarse grid
            g = 8
            x, y = np.meshgrid(*(np.linspace(-h, h, g) * (1 - 0.5 / g) for h in half))
            pts = np.c_[x.ravel(), y.ravel()]
            a, b, c = rng.normal(size=3)
            w = np.exp(a * pts[:, 0] / half[0] + b * pts[:, 1] / half[1] + c * x.ravel() ** 2)
        else:  # point supports on the boundary (the kind the worst loads are)
            k = int(rng.integers(2, 4))
            pts = rng.uniform(-half, half, (k, 2))
            side = rng.integers(0, 2, k)
            pts[np.arange(k), side] = np.sign(pts[np.arange(k), side]) * half[side]
            w = rng.uniform(0.1, 1.0, k)
        pts, w = _recentred(pts, w, centre, half)
        yield PressureDistribution.point_supports(np.clip(pts, -half, half), w,
                                                  depth=depth, width=width)


@st.composite
def pushes(draw):
    depth = draw(st.floats(0.2, 0.6, **finite))
    width = draw(st.floats(0.2, 0.8, **finite))
    u = draw(st.tuples(st.floats(-0.8, 0.8, **finite), st.floats(-0.8, 0.8, **finite)))
    return dict(mu=draw(st.floats(0.1, 0.8, **finite)), depth=depth, width=width,
                d_centre=depth / 2 + draw(st.floats(0.2, 1.0, **finite)),
                y_centre=draw(st.floats(-0.2, 0.2, **finite)),
                centre=np.array([u[0] * depth / 2, u[1] * width / 2]),
                seed=draw(st.integers(0, 2**31)))


def _within(b, e):
    slack = RTOL * max(abs(float(b.k_min)), abs(float(b.k_max)), 1e-300)
    return bool(e.k_min <= b.k_min + slack and b.k_max <= e.k_max + slack)


@settings(max_examples=examples(10), deadline=None)
@given(pushes())
def test_inside_the_bounds_of_every_sampled_load_and_attained(p):
    push = PushConfiguration(p["mu"], p["d_centre"], p["y_centre"], p["depth"], p["width"])
    b = compute_unknown_load_bounds(push, centre_region=[tuple(p["centre"])])
    place = dict(d_centre=p["d_centre"], y_centre=p["y_centre"])
    rng = np.random.default_rng(p["seed"])
    for load in _sample_loads(rng, p["depth"], p["width"], p["centre"], LOADS_PER_DRAW):
        assert np.allclose(load.centre, p["centre"], atol=1e-9)
        e = compute_curvature_bounds(PushConfiguration.from_pressure(load, p["mu"], **place))
        assert _within(b, e), (load.points.tolist(), load.weights.tolist())
    if not b.feasible:
        return
    for k, load in ((b.k_min, b.k_min_load), (b.k_max, b.k_max_load)):
        if load is None:
            continue
        e = compute_curvature_bounds(PushConfiguration.from_pressure(load, p["mu"], **place))
        own = e.k_min if k < 0 else e.k_max
        assert abs(float(own) - float(k)) <= 1e-6 * max(abs(float(k)), 1e-3)
