"""Fuzz every public callable of the top level with hostile arguments.

Each public callable of ``motioncone.__all__`` (the simulator aside: it is being
rewritten) is called with good arguments in which one or more parameters are replaced
by a value drawn from the whole float range (subnormals, 1e-300, 1e300, -0.0, nan,
+-inf), Python ints up to 10**400, wrong types (strings, None, lists of mixed types,
dicts, complex, bools, ``object()``) and wrong shapes. The call must either

* raise a ``ValueError`` whose message names one of the replaced parameters, or
* return a result that is finite where the docstring says it is (and consistent, for
  curvature bounds: NaN only when infeasible, an infinite bound only when unbounded),

with no warning escaping (every call runs under ``warnings.simplefilter("error")``, so a
NumPy warning raised anywhere counts) and never a ``TypeError``, ``OverflowError``,
``ZeroDivisionError``, ``IndexError`` or an error from deep inside NumPy.

The defects this suite found (huge ints, extreme magnitudes, empty arrays,
unvalidated and misnamed parameters) are fixed; their minimal reproducers stay below as
regression tests. A new defect gets a strict xfail with its reproducer until it is fixed.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import motioncone as mc
from motioncone import (
    CurvatureBounds,
    EllipsoidalLimitSurface,
    ExactLimitSurface,
    PressureDistribution,
    PushConfiguration,
)
from tests.properties.strategies import examples

# --------------------------------------------------------------------------- values

#: Python ints beyond the float range: ``float(x)`` overflows.
HUGE_INT = 2**1024


SPECIAL_FLOATS = [0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1e-300, 1e-60, 1e60, 1e300,
                  1.7976931348623157e308, math.nan, math.inf, -math.inf, -1e-300, -1e300]
SPECIAL_INTS = [0, 1, -1, 2, 10**18, 2**63, 2**64, 10**308, 10**309, 10**400, -10**400]

reals = st.one_of(
    st.floats(),  # the whole range: subnormals, nan, +-inf, -0.0
    st.sampled_from(SPECIAL_FLOATS),
    st.integers(-10**400, 10**400),
    st.sampled_from(SPECIAL_INTS),
    st.floats(-1e3, 1e3),  # ordinary values, where the other checks have teeth
    st.floats(1e-3, 10.0),
    st.floats(width=32).map(np.float32),
    st.integers(-5, 5).map(np.int64),
)
junk = st.one_of(
    st.sampled_from([None, True, False, np.bool_(True), "0.2", "", "nan", b"1", 1j,
                     complex(0.2, 0.0), {}, {"mu": 0.2}, set(), object(), [], (),
                     [0.1, "a"], [0.1, None], [[0.1], [0.2, 0.3]], [1j, 2.0], Ellipsis,
                     np.array(["a", "b"]), np.array([1 + 2j]), np.array([True, False]),
                     np.array([0.1, None], dtype=object), slice(1), print]),
    st.text(max_size=5),
)


@st.composite
def arrays(draw, length=None):
    """Arrays and lists of reals, of a given last-axis length or any shape."""
    shape = draw(st.sampled_from([(0,), (1,), (2,), (3,), (4,), (2, 2), (3, 2), (2, 3),
                                  (3, 1, 2), (1, 2), (2, 1), (0, 2), (2, 0)]))
    if length is not None and draw(st.booleans()):
        shape = shape[:-1] + (length,) if shape else (length,)
    n = int(np.prod(shape))
    elems = draw(st.lists(st.one_of(reals, st.floats(-1.0, 1.0)), min_size=n, max_size=n))
    if any(type(e) is int and abs(e) >= 2**63 for e in elems):
        return elems  # a flat list of big ints (numpy would make an object array)
    arr = np.array(elems, dtype=float if any(isinstance(e, float) for e in elems) else None)
    arr = arr.reshape(shape) if arr.size == n else arr
    return arr.tolist() if draw(st.booleans()) else arr


def anything(length=None):
    """Any hostile value; ``length``: also arrays whose last axis is that long."""
    return st.one_of(reals, junk, arrays(length))


# --------------------------------------------------------------------------- checks

def _finite(x: Any, what: str) -> None:
    arr = np.asarray(x)
    assert arr.dtype.kind == "f", f"{what}: dtype {arr.dtype}"
    assert np.isfinite(arr).all(), f"{what} is not finite: {arr!r}"


def check_bounds(b: Any) -> None:
    """What the CurvatureBounds docstring promises."""
    assert isinstance(b, CurvatureBounds)
    k_lo, k_hi = np.asarray(b.k_min, float), np.asarray(b.k_max, float)
    feas = np.asarray(b.feasible)
    regime = np.asarray(b.regime)
    assert k_lo.shape == k_hi.shape == feas.shape == regime.shape
    assert feas.dtype == bool
    # NaN (both) iff no motion sticks
    assert np.array_equal(np.isnan(k_lo), ~feas) and np.array_equal(np.isnan(k_hi), ~feas)
    assert np.array_equal(regime == "infeasible", ~feas)
    f = feas
    assert (k_lo[f] <= k_hi[f]).all()
    # an infinite bound only when unbounded (or unchecked: the closed form, no geometry)
    inf = f & (np.isinf(k_lo) | np.isinf(k_hi))
    assert np.isin(regime[inf], ["unbounded", "unchecked"]).all(), (k_lo, k_hi, regime)
    assert np.array_equal(regime == "unbounded", inf & (regime != "unchecked"))
    checked = f & (regime != "unchecked")
    assert np.array_equal(regime[checked] == "single_curvature",
                          k_lo[checked] == k_hi[checked])
    # "none" for an infinite or infeasible bound
    for lim, k in ((np.asarray(b.k_min_limit), k_lo), (np.asarray(b.k_max_limit), k_hi)):
        assert np.array_equal(lim == "none", ~f | np.isinf(k)), (lim, k)
    half = np.asarray(b.closed_form_half_span, float)
    assert not np.isinf(half).any() and not (half < 0).any()


def check_push(p: Any) -> None:
    assert isinstance(p, PushConfiguration)
    for name in ("mu", "d_ro", "y_o"):
        _finite(getattr(p, name), name)
    if p.has_geometry:
        for name in ("depth", "width", "contact"):
            _finite(getattr(p, name), name)
        c = np.asarray(p.contact)
        assert (c[..., 0] <= c[..., 1]).all()
        assert (np.abs(c) <= 0.5 * np.asarray(p.width)[..., None] * (1 + 1e-12)).all()
    try:
        b = mc.compute_curvature_bounds(p)
    except ValueError as exc:  # a valid push whose lengths no float can rescale
        assert "span more than" in str(exc), exc
        return
    check_bounds(b)


def check_finite(x: Any) -> None:
    _finite(x, "result")


def check_float(x: Any) -> None:
    """Any float (NaN and inf documented), no more."""
    assert np.asarray(x).dtype.kind == "f"


def check_positive(x: Any) -> None:
    _finite(x, "result")
    assert (np.asarray(x) > 0).all()


def check_bool(x: Any) -> None:
    assert np.asarray(x).dtype == bool


def check_pressure(p: Any) -> None:
    assert isinstance(p, PressureDistribution)
    _finite(p.points, "points")
    _finite(p.weights, "weights")
    assert abs(float(p.weights.sum()) - 1.0) < 1e-9
    _finite(p.centre, "centre")
    assert p.gamma > 0  # inf is documented for a load at the centre of friction


def check_surface_wrench(w: Any) -> None:
    _finite(w, "wrench")


# --------------------------------------------------------------------------- the API

RECT = PressureDistribution.uniform_rectangle_of(0.32, 0.48, resolution=4)
LEGS = PressureDistribution.point_supports([(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)],
                                           [1, 1, 3, 3], depth=0.32, width=0.48)
BOUNDS = {
    "closed_form": mc.compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48),
    "unbounded": mc.compute_curvature_bounds(0.2, 0.66, y_o=5.0, depth=0.32, width=0.48),
    "infeasible": mc.compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48,
                                              contact=(0.24, 0.24)),
    "batch": mc.compute_curvature_bounds([0.0, 0.2, 1.0], 0.66, y_o=[[0.0], [3.0]],
                                         depth=0.32, width=0.48),
}


def _admits(v=0.1, omega=0.01, rtol=1e-12, which="closed_form"):
    return BOUNDS[which].admits(v, omega, rtol=rtol)


def _ccb(mu=0.2, d_ro=0.66, y_o=0.0, depth=0.32, width=0.48, contact=None, limit_surface=None,
         bumper=None):
    return mc.compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width,
                                       contact=contact, limit_surface=limit_surface,
                                       bumper=bumper)


def _ccb_closed(mu=0.2, d_ro=0.66, y_o=0.0):
    return mc.compute_curvature_bounds(mu, d_ro, y_o=y_o)


def _robust(mu_range=(0.15, 0.25), y_o_range=None, contact_range=None, samples=16, seed=0):
    return mc.compute_robust_curvature_bounds(
        PushConfiguration(0.2, 0.66, depth=0.32, width=0.48), mu_range=mu_range,
        y_o_range=y_o_range, contact_range=contact_range, samples=samples, seed=seed)


def _push(mu=0.2, d_ro=0.66, y_o=0.0, depth=0.32, width=0.48, contact=None,
          limit_surface=None, bumper=None):
    return PushConfiguration(mu, d_ro, y_o, depth, width, contact, limit_surface, bumper)


def _from_bumper(mu=0.2, d_ro=0.66, depth=0.32, width=0.48, bumper_width=0.3,
                 bumper_offset=0.05, y_o=0.0, limit_surface=None):
    return PushConfiguration.from_bumper(mu, d_ro, depth=depth, width=width,
                                         bumper_width=bumper_width,
                                         bumper_offset=bumper_offset, y_o=y_o,
                                         limit_surface=limit_surface)


def _from_pressure(pressure=LEGS, mu=0.2, d_centre=0.66, y_centre=0.0, contact=None,
                   bumper=None, mu_g=1.0, normal_force=1.0):
    return PushConfiguration.from_pressure(pressure, mu, d_centre, y_centre, contact=contact,
                                           bumper=bumper, mu_g=mu_g, normal_force=normal_force)


def _ellipsoid(gamma=6.0, mu_g=1.0, normal_force=1.0, t_O=(1.0, 0.1, 0.2),
               w_O=(1.0, 0.0, 0.05)):
    ls = EllipsoidalLimitSurface(gamma, mu_g, normal_force)
    h, w, t = ls.matrix, ls.wrench_from_twist(t_O), ls.twist_from_wrench(w_O)
    for x, name in ((h, "matrix"), (w, "wrench"), (t, "twist"), (ls.max_torque, "max_torque")):
        _finite(x, name)
    # the wrench lies on the surface: w^T H w == 1
    q = np.einsum("...i,...ij,...j->...", w, h, w)
    assert np.allclose(q, 1.0, rtol=1e-9), q
    return ls


def _ellipsoid_rect(depth=0.32, width=0.48, mu_g=1.0, normal_force=1.0):
    ls = EllipsoidalLimitSurface.from_rectangle(depth, width, mu_g, normal_force)
    _finite(ls.matrix, "matrix")
    return ls


def _exact(depth=0.32, width=0.48, mu_g=1.0, normal_force=1.0, t_O=(1.0, 0.1, 2.0)):
    ls = ExactLimitSurface.uniform_rectangle(depth, width, mu_g, normal_force)
    return ls.wrench_from_twist(t_O)


def _exact_pressure(pressure=LEGS, mu_g=1.0, normal_force=1.0, t_O=(1.0, 0.1, 2.0)):
    return ExactLimitSurface(pressure, mu_g, normal_force).wrench_from_twist(t_O)


def _exact_twist(w_O=(1.0, 0.1, 0.05), pressure=RECT):
    return ExactLimitSurface(pressure).twist_from_wrench(w_O)


def _density(density=lambda x, y: 1.0 + x * x, depth=0.32, width=0.48, resolution=4):
    return PressureDistribution.from_density(density, depth, width, resolution)


@dataclass
class Api:
    """A public callable: a wrapper with good defaults, what its result must satisfy, and
    extra hostile values for some parameters."""

    call: Any
    check: Any
    extra: dict[str, Any] = field(default_factory=dict)


PAIR, TRIPLE, POINTS = anything(2), anything(3), anything(2)
SURFACES = st.sampled_from([None, "ellipsoid", "exact", "Exact", EllipsoidalLimitSurface(6.0),
                            EllipsoidalLimitSurface([6.0, 7.0]), ExactLimitSurface(LEGS),
                            ExactLimitSurface(RECT), ExactLimitSurface.uniform_rectangle(1, 1)])
PRESSURES = st.sampled_from([RECT, LEGS, None, "uniform", 0.3, object()])
#: resolution: not 10**3..2**63, which is valid and merely slow (10**8 samples)
RESOLUTIONS = st.one_of(st.integers(-3, 6), st.sampled_from([-2**64, -10**400]),
                        reals.filter(lambda x: not isinstance(x, (int, np.integer))), junk)

API = {
    "compute_curvature_bounds": Api(_ccb, check_bounds, dict(
        contact=PAIR, bumper=PAIR, limit_surface=st.one_of(SURFACES, junk))),
    "compute_curvature_bounds/closed_form": Api(_ccb_closed, check_bounds),
    "compute_robust_curvature_bounds": Api(_robust, check_bounds, dict(
        mu_range=PAIR, y_o_range=PAIR, contact_range=st.one_of(PAIR, anything(2)))),
    "PushConfiguration": Api(_push, check_push, dict(
        contact=PAIR, bumper=PAIR, limit_surface=st.one_of(SURFACES, junk))),
    "PushConfiguration.from_bumper": Api(_from_bumper, check_push, dict(
        limit_surface=st.one_of(SURFACES, junk))),
    "PushConfiguration.from_pressure": Api(_from_pressure, check_push, dict(
        pressure=PRESSURES, contact=PAIR, bumper=PAIR)),
    "contact_from_bumper": Api(
        lambda bumper=(-0.3, 0.1), y_o=0.05, width=0.48: mc.contact_from_bumper(
            bumper, y_o, width), check_finite, dict(bumper=PAIR)),
    "bumper_from_contact": Api(
        lambda contact=(-0.2, 0.05), y_o=0.05: mc.bumper_from_contact(contact, y_o),
        check_finite, dict(contact=PAIR)),
    "paper_curvature_bounds": Api(
        lambda mu=0.2, d_ro=0.66, y_o=0.0: (mc.paper_curvature_bounds(mu, d_ro, y_o),
                                            (mu, d_ro, y_o)), None),
    "closed_form_half_span": Api(
        lambda mu=0.2, d_ro=0.66, depth=0.32, gamma=6.9: mc.closed_form_half_span(
            mu, d_ro, depth, gamma), check_finite),
    "closed_form_is_valid": Api(
        lambda mu=0.2, d_ro=0.66, y_o=0.0, depth=0.32, contact=(-0.24, 0.24), gamma=6.9:
        mc.closed_form_is_valid(mu, d_ro, y_o, depth, contact, gamma), check_bool,
        dict(contact=PAIR)),
    "point_contact_curvature": Api(
        lambda mu=0.2, d_ro=0.66, y_o=0.0, depth=0.32, y_c=0.01, gamma=6.9:
        mc.point_contact_curvature(mu, d_ro, y_o, depth, y_c, gamma), check_float),
    "gamma_rectangle": Api(lambda depth=0.32, width=0.48: mc.gamma_rectangle(depth, width),
                           check_positive),
    "gamma_disc": Api(lambda radius=0.2: mc.gamma_disc(radius), check_positive),
    "gamma_polygon": Api(
        lambda vertices=((0.0, 0.0), (0.3, 0.0), (0.3, 0.2), (0.0, 0.2)):
        mc.gamma_polygon(vertices), check_positive, dict(vertices=POINTS)),
    "gamma_from_points": Api(
        lambda points=((0.0, 0.0), (0.3, 0.0), (0.3, 0.2)), weights=None:
        mc.gamma_from_points(points, weights), check_positive,
        dict(points=POINTS, weights=anything(3))),
    "twist_from_robot_command": Api(
        lambda v=0.1, omega=0.2, d_ro=0.66, y_o=0.05: mc.twist_from_robot_command(
            v, omega, d_ro, y_o), check_finite),
    "robot_command_from_twist": Api(
        lambda t_O=(0.09, 0.132, 0.2), y_o=0.05: mc.robot_command_from_twist(t_O, y_o),
        check_finite, dict(t_O=TRIPLE)),
    "face_wrench_cone_facets": Api(
        lambda mu=0.2, depth=0.32, contact=(-0.1, 0.2): mc.face_wrench_cone_facets(
            mu, depth, contact), check_finite, dict(contact=PAIR)),
    "face_wrench_cone_rays": Api(
        lambda mu=0.2, depth=0.32, contact=(-0.1, 0.2): mc.face_wrench_cone_rays(
            mu, depth, contact), check_finite, dict(contact=PAIR)),
    "contact_jacobian": Api(
        lambda point_O=(-0.16, 0.1), normal_O=(1.0, 0.0): mc.contact_jacobian(
            point_O, normal_O), check_finite, dict(point_O=PAIR, normal_O=PAIR)),
    "EllipsoidalLimitSurface": Api(_ellipsoid, None, dict(t_O=TRIPLE, w_O=TRIPLE)),
    "EllipsoidalLimitSurface.from_rectangle": Api(_ellipsoid_rect, None),
    "ExactLimitSurface.uniform_rectangle": Api(_exact, check_surface_wrench, dict(t_O=TRIPLE)),
    "ExactLimitSurface": Api(_exact_pressure, check_surface_wrench, dict(
        pressure=PRESSURES, t_O=TRIPLE)),
    "ExactLimitSurface.twist_from_wrench": Api(_exact_twist, check_finite, dict(
        w_O=TRIPLE, pressure=st.sampled_from([RECT, LEGS]))),
    "PressureDistribution": Api(
        lambda points=((0.0, 0.0), (0.1, 0.1)), weights=(1.0, 2.0), depth=0.32, width=0.48:
        PressureDistribution(points, weights, depth, width), check_pressure,
        dict(points=POINTS, weights=anything(2))),
    "PressureDistribution.uniform_rectangle_of": Api(
        lambda depth=0.32, width=0.48, resolution=4:
        PressureDistribution.uniform_rectangle_of(depth, width, resolution), check_pressure,
        dict(resolution=RESOLUTIONS)),
    "PressureDistribution.uniform_disc": Api(
        lambda radius=0.2, resolution=4: PressureDistribution.uniform_disc(radius, resolution),
        check_pressure, dict(resolution=RESOLUTIONS)),
    "PressureDistribution.uniform_polygon": Api(
        lambda vertices=((-0.2, -0.1), (0.2, -0.15), (0.1, 0.2)), resolution=4:
        PressureDistribution.uniform_polygon(vertices, resolution), check_pressure,
        dict(vertices=POINTS, resolution=RESOLUTIONS)),
    "PressureDistribution.point_supports": Api(
        lambda points=((-0.1, 0.0), (0.1, 0.1)), loads=(1.0, 3.0), depth=0.32, width=0.48:
        PressureDistribution.point_supports(points, loads, depth=depth, width=width),
        check_pressure, dict(points=POINTS, loads=anything(2))),
    "PressureDistribution.from_density": Api(_density, check_pressure, dict(
        resolution=RESOLUTIONS, density=st.sampled_from([
            lambda x, y: x * 0 + 1.0, lambda x, y: -1.0, lambda x, y: np.nan,
            lambda x, y: "1", lambda x, y: None, lambda x, y: x[:1], lambda x, y: 0.0,
            lambda x, y: np.inf, lambda x, y: 1e300, "density", None, 3.0]))),
    "CurvatureBounds.admits": Api(_admits, check_bool, dict(
        which=st.sampled_from(sorted(BOUNDS)), rtol=st.one_of(reals, junk))),
}


def _params(call) -> list[str]:
    import inspect

    return list(inspect.signature(call).parameters)


def check_paper(result) -> None:
    """Finite where mu |y_o| < d_ro (the docstring's "meaningful only where")."""
    (k_min, k_max), (mu, d_ro, y_o) = result
    mu_ = np.asarray(mu, float)
    inside = mu_ * np.abs(np.asarray(y_o, float)) < np.asarray(d_ro, float)
    for k in (k_min, k_max):
        check_float(k)
        assert np.isfinite(np.broadcast_to(k, inside.shape)[inside]).all(), (k, mu, d_ro, y_o)


CHECKS = {"paper_curvature_bounds": check_paper,
          "EllipsoidalLimitSurface": lambda r: None,
          "EllipsoidalLimitSurface.from_rectangle": lambda r: None}

#: ValueError messages that name another parameter than the one given (defects, see
#: ``test_message_names_the_parameter``): (api, parameter) -> the name used instead.
MISNAMED: dict[tuple[str, str], str] = {}

#: Parameters that must agree (shapes, footprints): a mismatch may be reported under
#: the name of either.
RELATED = {
    "PressureDistribution": [("points", "weights", "depth", "width")],
    "PressureDistribution.point_supports": [("points", "loads", "depth", "width")],
    "gamma_from_points": [("points", "weights")],
}

#: (api, parameter) pairs carved out of the main fuzz: they fail for most hostile values
#: today (defects, each with an xfail test below).
UNVALIDATED: set[tuple[str, str]] = set()

#: (api, parameter) pairs that once went unvalidated: regressions.
ONCE_UNVALIDATED = [
    ('CurvatureBounds.admits', 'rtol'),
    ('ExactLimitSurface', 'mu_g'),
    ('ExactLimitSurface', 'normal_force'),
    ('ExactLimitSurface.uniform_rectangle', 'mu_g'),
    ('ExactLimitSurface.uniform_rectangle', 'normal_force'),
    ('PressureDistribution.from_density', 'density'),
    ('PressureDistribution.from_density', 'depth'),
    ('PressureDistribution.from_density', 'width'),
    ('PressureDistribution.point_supports', 'loads'),
    ('PressureDistribution.point_supports', 'points'),
    ('PressureDistribution.uniform_disc', 'radius'),
    ('PressureDistribution.uniform_rectangle_of', 'depth'),
    ('PressureDistribution.uniform_rectangle_of', 'width'),
]


def call_quietly(call, kwargs):
    """Call with every warning an error; return the result or the ValueError."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return call(**kwargs), None
        except ValueError as exc:
            return None, exc


def run(name: str, kwargs: dict[str, Any]) -> None:
    """Call an API with some parameters replaced and check what comes back."""
    api = API[name]
    result, exc = call_quietly(api.call, kwargs)
    if exc is not None:
        names = set(kwargs) | {MISNAMED[(name, p)] for p in kwargs if (name, p) in MISNAMED}
        names |= {q for p in kwargs for group in RELATED.get(name, ()) if p in group
                  for q in group}
        if name == "CurvatureBounds.admits":
            names.discard("which")
        assert any(n in str(exc) for n in names), (
            f"{name}({kwargs!r}): ValueError does not name {sorted(kwargs)}: {exc}")
        return
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        (CHECKS.get(name) or api.check)(result)


def _fuzzed_params(name: str) -> list[str]:
    """The parameters of an API that the fuzz replaces (not the known-unvalidated ones)."""
    skip = {"which"} if name == "CurvatureBounds.admits" else set()
    return [p for p in _params(API[name].call) if (name, p) not in UNVALIDATED and p not in skip]


def _ndim(value: Any) -> int:
    try:
        return np.ndim(value)
    except ValueError:  # ragged
        return 1


#: Argument combinations carved out of the main fuzz (defects with an xfail test below).
CARVED = {
}


def _draw_kwargs(data, name: str, count: int) -> dict[str, Any]:
    api = API[name]
    params = _fuzzed_params(name)
    chosen = data.draw(st.lists(st.sampled_from(params), min_size=1, max_size=count,
                                unique=True), label="parameters")
    kwargs = {}
    for p in chosen:
        strategy = api.extra.get(p, anything())
        kwargs[p] = data.draw(strategy, label=p)
    return kwargs


#: 20 examples per API (scaled by the hypothesis profile: 50x under "thorough")
FUZZ = settings(max_examples=examples(20), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@pytest.mark.parametrize("name", sorted(API))
@FUZZ
@given(data=st.data())
def test_hostile_parameters(name, data):
    """One parameter replaced (most draws), or up to three at once."""
    count = data.draw(st.sampled_from([1, 1, 2, 3]), label="how many")
    kwargs = _draw_kwargs(data, name, count)
    assume(not CARVED.get(name, lambda kw: False)(kwargs))
    run(name, kwargs)


def test_every_public_callable_is_fuzzed():
    skipped = {"simulate_push", "PushTrajectory"}  # being rewritten (motioncone/sim/)
    not_callables = {"LIMITS", "REGIMES", "__version__", "LimitSurface",
                     "RobustCurvatureBounds", "CurvatureBounds"}
    covered = {n.split("/")[0].split(".")[0] for n in API}
    assert set(mc.__all__) - skipped - not_callables <= covered
    assert "CurvatureBounds.admits" in API


# ------------------------------------------------------------------------ known defects
#
# Each test below states the contract of the fuzz for one defect, on a minimal input, and
# fails today (strict xfail). Fixing the library makes it pass: then drop the xfail and
# the matching carve-out above (known_defect, UNVALIDATED, MISNAMED, CARVED).

def _xfail(reason: str):
    return pytest.mark.xfail(strict=True, reason=reason)


def _cases(failing: dict[str, str]):
    """Every API, xfail (with its reproducer) where ``failing`` lists it."""
    return [pytest.param(n, marks=_xfail(failing[n])) if n in failing else n for n in sorted(API)]


@pytest.mark.parametrize("name", sorted(API))
def test_huge_python_int_is_a_value_error(name):
    """A ValueError naming the parameter."""
    for p in _fuzzed_params(name):
        for v in (10**400, -10**400):
            run(name, {p: v})


#: What each API does today with a finite magnitude outside 1e-60..1e60 (the first failure).
EXTREMES = (5e-324, 1e-300, 1e300, 1.7976931348623157e308, -1e300)


@pytest.mark.parametrize("name", sorted(API))
def test_extreme_magnitudes(name):
    """No silent garbage at extreme scales: a clear ValueError or a result."""
    for p in _fuzzed_params(name):
        for v in EXTREMES:
            run(name, {p: v})




@pytest.mark.parametrize("name", sorted(API))
def test_empty_arrays(name):
    """Fixed: an empty array is a ValueError naming the parameter."""
    for p in _fuzzed_params(name):
        for v in ([], np.zeros((0,)), np.zeros((0, 2))):
            run(name, {p: v})


HOSTILE = (None, "0.2", 1j, object(), [0.1, "a"], np.array([0.2, 0.3]), math.nan, -math.inf,
           10**400, [], 5e-324, 1e300)

@pytest.mark.parametrize("name, param", ONCE_UNVALIDATED)
def test_once_unvalidated_parameters(name, param):
    """Fixed: hostile values of these parameters are ValueErrors that name them."""
    for v in HOSTILE:
        run(name, {param: v})


MISNAMED_CASES = [
    ("PushConfiguration.from_pressure", dict(d_centre=-5.0),
     "from_pressure(legs, 0.2, d_centre=-5) says 'd_ro must be finite and > 0.0': d_centre"),
    ("PushConfiguration.from_bumper", dict(bumper_offset=-984.0),
     "from_bumper(..., bumper_width=0.3, bumper_offset=-984) says 'bumper array([-984.15, "
     "-983.85]) (in R) does not reach the pushed face': names neither bumper_offset nor "
     "bumper_width"),
]


@pytest.mark.parametrize("name, kwargs", [pytest.param(n, kw, id=f"{n}-{sorted(kw)[0]}")
                                          for n, kw, _ in MISNAMED_CASES])
def test_message_names_the_parameter(name, kwargs):
    """Fixed: these messages name the parameter the caller gave."""
    api = API[name]
    _, exc = call_quietly(api.call, kwargs)
    assert exc is not None and all(p in str(exc) for p in kwargs), exc


def test_no_message_names_another_parameter():
    assert not MISNAMED


def test_gamma_from_points_weights_of_more_dimensions():
    """Fixed: weights of more dimensions than the points are a ValueError naming them."""
    run("gamma_from_points", dict(weights=[[1.0], [1.0]]))


@pytest.mark.parametrize("name", ["PressureDistribution.uniform_rectangle_of",
                                  "PressureDistribution.uniform_disc",
                                  "PressureDistribution.uniform_polygon",
                                  "PressureDistribution.from_density"])
def test_resolution_too_large_to_allocate(name):
    run(name, dict(resolution=2**64))
