"""Every finite bound sticks in exact arithmetic: a 60-digit check of its facets.

On the shared strategies (``tests/properties/strategies.py``: point and one-sided
contacts, contact ends at the closed form's reach, the pole, tiny and zero friction),
each finite bound ``k`` is checked against the wrench-cone facets evaluated in 60-digit
arithmetic on the float inputs (``tests/properties/mp_reference.py``): all must be >= 0 at
the command ``(1, k)``. Sets pinned by an equality (point contacts, ``mu = 0``, segments
shorter than 1e-9 of the face) are left out: a float meets an equality only where its
root is representable. The ellipsoid's bounds are moved inwards by a rigorous error
bound, so they must stick everywhere except where the stable interval is narrower than
its own rounding (then the bounds are as computed: ``k_min == k_max``, or an interval a
few ulps wide whose facets cross); the exact surface's keep a margin of ten times the
measured error of its float facets, except in sets narrower than 1e-10 rad of
``atan(k d_ro)``, which that margin does not fit in. Bounds beyond ``1e10 / d_ro`` (at
the pole) are left out too: a facet nearly parallel to the friction edge there has a
slope in ``k`` below the rounding of the mean radius, so no float certificate exists.
"""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.properties.mp_reference import facet_values, pinned
from tests.properties.strategies import batch, bounds_of, configurations, examples

#: An interval this many ulps wide (or less) may be narrower than its rounding.
NARROW_ULPS = 64
#: So may one at most this wide in ``psi = atan(k d_ro)``: the exact surface's float
#: facets resolve about 1e-13 of ``mu_g N``, and a set this thin has less room than its
#: allowance (tiny friction with a contact end on or near the centre line makes such sets;
#: one measured 1.1e-12 rad wide has a bound 3.8e-13 outside).
NARROW_PSI = 1e-10


def _narrow(lo: float, hi: float, d: float) -> bool:
    return (hi - lo <= NARROW_ULPS * math.ulp(max(abs(lo), abs(hi)))
            or math.atan(hi * d) - math.atan(lo * d) <= NARROW_PSI)


#: Near the pole (``mu |y_o| -> d_ro``) a bound beyond this many ``1 / d_ro`` may sit where
#: a facet's slope in ``k`` is below the rounding of the mean radius: no float
#: certificate exists, and the bound is left as computed (documented).
POLE_K = 1e10


def _uncertifiable(k: float, cfg: dict) -> bool:
    return abs(k) * cfg["d_ro"] > POLE_K


def _check(cfg: dict, surface: str) -> None:
    b = bounds_of(cfg, surface)
    _check_bounds(cfg, surface, b.feasible, float(b.k_min), float(b.k_max), str(b.regime))


def _check_bounds(cfg: dict, surface: str, feasible: bool, lo: float, hi: float,
                  regime: str) -> None:
    if pinned(cfg, surface):
        return
    if not feasible or (math.isfinite(lo) and math.isfinite(hi) and _narrow(lo, hi, cfg["d_ro"])):
        return
    for k in (lo, hi):
        if math.isfinite(k) and not _uncertifiable(k, cfg):
            g = facet_values(cfg, k, surface)
            assert min(g) >= 0, (k, [float(x) for x in g], regime)


@given(configurations())
@settings(max_examples=examples(300), deadline=None)
def test_every_finite_ellipsoid_bound_sticks_exactly(cfg):
    _check(cfg, "ellipsoid")


@given(configurations())
@settings(max_examples=examples(100), deadline=None)
def test_every_finite_exact_surface_bound_sticks_exactly(cfg):
    _check(cfg, "exact")


@given(st.lists(configurations(), min_size=2, max_size=8))
@settings(max_examples=examples(100), deadline=None)
def test_every_finite_batched_ellipsoid_bound_sticks_exactly(cfgs):
    """The batched path (several configurations in one call) certifies its own way."""
    b = bounds_of(batch(cfgs))
    for i, cfg in enumerate(cfgs):
        _check_bounds(cfg, "ellipsoid", bool(b.feasible[i]), float(b.k_min[i]),
                      float(b.k_max[i]), str(b.regime[i]))
