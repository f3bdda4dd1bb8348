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

The second half of the module (``PERIPHERY``) does the same for every public callable of
``motioncone.planning``, ``motioncone.loads``, ``motioncone.identification``,
``motioncone.steady_turn`` and ``motioncone.validation``, one parameter at a time over a
fixed hostile set (NaN, inf, huge and tiny numbers, NumPy scalars, empty and wrongly
shaped arrays, inverted intervals, zero-size workspaces, obstacles on the start or the
goal), and each call there runs under a time limit of ``PER_CALL_SECONDS``: a hang is a
failure. The limit is ``tests.helpers.call_within``, a SIGALRM timer (the tests run in
the main thread of their process, xdist workers being processes) whose exception is no
``Exception``, so no handler in the library swallows it.

The defects this suite found (huge ints, extreme magnitudes, empty arrays,
unvalidated and misnamed parameters) are fixed; their minimal reproducers stay below as
regression tests. A new defect gets a strict xfail with its reproducer until it is fixed.
"""

from __future__ import annotations

import importlib.util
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
        assert "span more than" in str(exc) or (  # or, on a pressure's surface, not rescaled
            "cannot be used with a limit surface of a pressure distribution" in str(exc)
            and ": lengths outside" in str(exc)), exc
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


def test_point_supports_with_no_load_name_the_loads():
    """All loads zero: the error names ``loads`` (the parameter), not the class's field."""
    run("PressureDistribution.point_supports", dict(loads=np.array([0.0, 0.0])))


def test_gamma_from_points_with_all_but_a_subnormal_weight_at_the_centre():
    """The mean radius rounds to a subnormal and gamma to inf: the same error as radius 0."""
    run("gamma_from_points", dict(weights=np.array([0.0, 1.0, 2.22507386e-311])))


@pytest.mark.parametrize("name", ["EllipsoidalLimitSurface",
                                  "EllipsoidalLimitSurface.from_rectangle"])
@pytest.mark.parametrize("force", [1.9e-98, 1.16e77])
def test_an_ellipsoid_whose_force_scale_squares_out_of_range(name, force):
    """mu_g and N each in range, their product's square under- or overflowing."""
    run(name, dict(mu_g=force, normal_force=force))


def test_a_disc_whose_footprint_side_is_out_of_range_names_its_radius():
    """Radius 5e99 is in range, its footprint's side 2R = 1e100 just beyond."""
    run("PressureDistribution.uniform_disc", dict(radius=5.000000000000001e99))


def test_a_pressure_push_beyond_the_length_range_names_the_length():
    """d_centre = 1e60 (a hair beyond): a valid push whose pressure surface is not rescaled."""
    uniform = PressureDistribution.uniform_rectangle_of(0.32, 0.48)
    push = PushConfiguration.from_pressure(uniform, 0.2, 1.0000000000000001e60)
    with pytest.raises(ValueError, match=r"^d_ro = 1\.0000000000000001e\+60 m: lengths outside"):
        mc.compute_curvature_bounds(push)
    check_push(push)
    batch = PushConfiguration.from_pressure(uniform, 0.2, [0.5, 2e60])
    with pytest.raises(ValueError, match=r"^d_ro \(largest 2e\+60 m\): lengths outside"):
        mc.compute_curvature_bounds(batch)
    check_push(batch)


def test_a_centre_of_friction_a_hair_ahead_of_the_axle_names_d_centre():
    """d_centre = 5e-168: d_ro out of range, said of the parameter given."""
    uniform = PressureDistribution.uniform_rectangle_of(0.32, 0.48)  # its centre at 0
    run("PushConfiguration.from_pressure", dict(d_centre=5.02853492697329e-168,
                                                pressure=uniform))


def test_a_push_batched_in_y_o_alone_at_zero():
    """y_o = [0.] with every other parameter scalar: bounds of shape (1,)."""
    run("PushConfiguration", dict(y_o=np.array([0.0])))


@pytest.mark.parametrize("name", ["PressureDistribution.uniform_rectangle_of",
                                  "PressureDistribution.uniform_disc",
                                  "PressureDistribution.uniform_polygon",
                                  "PressureDistribution.from_density"])
def test_resolution_too_large_to_allocate(name):
    run(name, dict(resolution=2**64))


# ================================================================ the periphery
#
# Every public callable of motioncone.planning, motioncone.loads, motioncone.identification,
# motioncone.steady_turn and motioncone.validation, called with good, small arguments (tiny
# searches, runs of a fraction of a second) in which one parameter at a time is replaced
# by each value of a fixed hostile set: NaN, +-inf, huge and tiny numbers, negative ones,
# NumPy scalars of bad values, empty and wrongly shaped arrays, junk, and per parameter
# the intervals turned inside out, zero-size workspaces and obstacles on the start or the
# goal. The call must raise a ValueError naming the parameter (or one it must agree
# with) or return a result that passes the API's check (a documented status), with every
# warning an error, and within PER_CALL_SECONDS: a hang is a failure. The limit is a
# SIGALRM timer (``tests.helpers.call_within``): the test runs in the main thread of its process
# (xdist workers are processes), and the alarm raises ``CallTimedOut``, which is no
# ``Exception``, so no ``except Exception`` in the library swallows it.

from motioncone import identification, loads, steady_turn  # noqa: E402
from motioncone import planning as pl  # noqa: E402
from motioncone.cases import PAPER_PUSH  # noqa: E402
from motioncone.outcome import Status  # noqa: E402
from motioncone.planning import closed_loop  # noqa: E402
from motioncone.planning.world import PolygonalObstacle  # noqa: E402
from motioncone.sim import simulate_push  # noqa: E402
from tests.helpers import CallTimedOut, call_within  # noqa: E402

#: Seconds a fuzzed call may take; the slowest good call here takes about 0.3 s.
PER_CALL_SECONDS = 5.0


def test_call_within_stops_a_hang():
    import time

    with pytest.raises(CallTimedOut), call_within(0.05):
        while True:
            time.sleep(0.01)


HOSTILE_NUMBERS = (math.nan, math.inf, -math.inf, 1e300, -1e300, 5e-324, -1.0,
                   np.float32("nan"), np.int64(-3), 10**400)
HOSTILE_SHAPES = ([], np.zeros((0, 2)), np.zeros((2, 2, 2)), np.arange(7.0))
HOSTILE_JUNK = (None, "a", object())
HOSTILE_VALUES = HOSTILE_NUMBERS + HOSTILE_SHAPES + HOSTILE_JUNK

#: Poses and places of the small planning scene: the robot at the origin, the box's goal
#: 1.2 m ahead and 0.3 m aside, inside a 5 x 4 m workspace.
START, GOAL, WORKSPACE = (0.0, 0.0, 0.0), (1.2, 0.3), (-1.5, 3.5, -2.0, 2.0)
ON_START = pl.EllipticalObstacle(0.2, 0.0, 0.2, 0.2)  # on the robot (and the box)
ON_GOAL = pl.EllipticalObstacle(GOAL[0], GOAL[1], 0.2, 0.2)
SQUARE_ON_START = PolygonalObstacle([(-0.2, -0.2), (0.4, -0.2), (0.4, 0.2), (-0.2, 0.2)])
WORKSPACES = (WORKSPACE[::-1], (0.0, 0.0, 0.0, 0.0), (1.0, 1.0, -2.0, 2.0),
              (3.5, -1.5, -2.0, 2.0), (-1.5, 3.5), (-1e300, 1e300, -1e300, 1e300))
OBSTACLES = ([ON_START], [ON_GOAL], [SQUARE_ON_START], [(0.2, 0.0, 0.2, 0.2, 0.0)],
             [(0.2, 0.0, -0.2, 0.2, 0.0)], [(math.nan, 0.0, 0.2, 0.2, 0.0)], [object()],
             ON_START, [[0.2, 0.0]])
INTERVALS = ((0.25, 0.17), (math.nan, 0.17), (0.0, 0.0), (-0.1, 0.17), (0.17, 1.6), (0.17,),
             (9.6, 14.4))
BOUND_PAIRS = ((0.3, -0.3), (math.nan, math.nan), (math.nan, 0.3), (-math.inf, math.nan),
               (0.3,), BOUNDS["infeasible"], BOUNDS["batch"])
POSES = ((0.0, 0.0), (math.nan, 0.0, 0.0), (0.0, 0.0, math.inf), np.zeros((3, 3)),
         np.zeros((1, 3)))
POINTS_2 = ((0.0,), (math.nan, 0.0), (math.inf, 0.0), np.zeros((3, 3)), (1e300, 1e300))

INFEASIBLE_PUSH = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48, contact=(0.24, 0.24))
BAD_PUSHES = (None, "push", PushConfiguration([0.2, 0.3], 0.66, depth=0.32, width=0.48),
              PushConfiguration(0.2, 0.66), INFEASIBLE_PUSH)


BUMPED = PushConfiguration(0.2126, 0.66, depth=0.32, width=0.48, bumper=(-0.335, 0.335))


def _mpc(**kw):
    kw.setdefault("horizon", 3)
    return pl.StablePushingMPC(kw.pop("push", PAPER_PUSH), **kw)


MPC = _mpc()
LTV = pl.LTVPushingMPC(PAPER_PUSH, horizon=3, first_iterations=1)
STRAIGHT = pl.PushPath((0.0, 0.0, 0.0), (pl.PathSegment("S", 0.0, 0.3),), offset=(0.66, 0.0))
SHORT_RUN = simulate_push(PAPER_PUSH, v=[0.2], duration=0.3)
PLAN = pl.plan_repositioning_push(PAPER_PUSH, START, (1.0, 0.0), workspace=WORKSPACE,
                                  max_expansions=2000)  # one push phase
ARC = 0.5 * float(mc.compute_curvature_bounds(PAPER_PUSH).k_max)


def _twists_and_wrenches(n=12, seed=0):
    rng = np.random.default_rng(seed)
    t = rng.normal(size=(n, 3))
    return t, EllipsoidalLimitSurface(6.9).wrench_from_twist(t)


TWISTS, WRENCHES = _twists_and_wrenches()


def check_status(r: Any) -> None:
    """A search, plan or run: a documented Status."""
    assert isinstance(r.status, Status), r


def check_pair(r: Any) -> None:
    """Two floats: both NaN (nothing sticks) or ``k_min <= k_max``."""
    lo, hi = (float(x) for x in r)
    assert (math.isnan(lo) and math.isnan(hi)) or lo <= hi, r


def check_metrics(rows: Any) -> None:
    assert isinstance(rows, list) and rows and all(isinstance(r, dict) for r in rows)
    for r in rows:
        assert r["blocked_steps"] >= 0 and math.isfinite(r["final_distance"]), r


def check_any(r: Any) -> None:
    """Any result (a controller, a record): the call's contract is the absence of errors."""


def _engine(name):
    """A validation callable (MuJoCo imported on first use)."""
    def call(*args, **kw):
        import motioncone.validation as v

        return getattr(v, name)(*args, **kw)
    return call


def _unknown_loads(push=PAPER_PUSH, centre_region=None):
    b = loads.compute_unknown_load_bounds(push, centre_region=centre_region)
    check_bounds(b)
    return b


def _run_case(side="k_max", rel_tol=0.0025, fractions=(1.1,), duration=4.0):
    import motioncone.validation as v

    return v.run_case(v.quick_cases()[0], side, rel_tol=rel_tol, fractions=fractions,
                      duration=duration)


def _run_sweep(cases=None, rel_tol=0.0025, fractions=(1.1,)):
    import motioncone.validation as v

    return v.run_sweep(v.quick_cases()[:1] if cases is None else cases, rel_tol=rel_tol,
                       fractions=fractions)


@dataclass
class Periphery:
    """A callable of the periphery: good defaults (keywords), what its result must satisfy,
    extra hostile values per parameter, and whether a good call is too slow to make
    (then every hostile value must be a ValueError)."""

    call: Any
    check: Any = check_any
    extra: dict[str, Any] = field(default_factory=dict)
    must_refuse: bool = False


PERIPHERY: dict[str, Periphery] = {
    # ---- steady_turn
    "steady_turn_bounds": Periphery(
        lambda push=PAPER_PUSH, speed=0.5, floor_friction=0.5, g=9.81, rel_tol=1e-6:
        steady_turn.steady_turn_bounds(push, speed, floor_friction=floor_friction, g=g,
                                       rel_tol=rel_tol), check_pair,
        dict(push=BAD_PUSHES, rel_tol=(0.0, 1e-300, 2.0))),
    # ---- loads
    "compute_unknown_load_bounds": Periphery(_unknown_loads, check_any, dict(
        push=BAD_PUSHES, centre_region=("footprint", "x", [(0.0, 0.0)], [(0.0, 0.0, 0.0)],
                                        [(math.nan, 0.0)], [(5.0, 0.0)]))),
    # ---- identification
    "fit_ellipsoidal_limit_surface": Periphery(
        lambda twists=TWISTS, wrenches=WRENCHES, force_scale=None:
        identification.fit_ellipsoidal_limit_surface(twists, wrenches,
                                                     force_scale=force_scale),
        extra=dict(twists=(TWISTS[:5], np.zeros((12, 3))), wrenches=(WRENCHES[:5],))),
    "fit_pressure_distribution": Periphery(
        lambda twists=TWISTS, wrenches=WRENCHES, depth=0.32, width=0.48, grid=4,
        origin=(0.0, 0.0): identification.fit_pressure_distribution(
            twists, wrenches, depth=depth, width=width, grid=grid, origin=origin),
        extra=dict(grid=(0, -4, 2.5, (4, 0), (4,)), twists=(TWISTS[:5],))),
    # ---- planning: world, limits, paths
    "EllipticalObstacle": Periphery(
        lambda x=0.0, y=1.0, a=0.3, b=0.2, theta=0.0: pl.EllipticalObstacle(x, y, a, b, theta)),
    "RobotLimits": Periphery(
        lambda v_max=0.5, omega_max=1.0, a_max=0.5, alpha_max=1.0:
        pl.RobotLimits(v_max, omega_max, a_max, alpha_max)),
    "planning_bounds": Periphery(
        lambda push=PAPER_PUSH, speed=None, floor_friction=None:
        pl.planning_bounds(push, speed=speed, floor_friction=floor_friction), check_bounds,
        dict(push=BAD_PUSHES)),
    "face_pushes": Periphery(lambda push=PAPER_PUSH: pl.face_pushes(push),
                             extra=dict(push=BAD_PUSHES)),
    "curvature_limits": Periphery(lambda bounds=(-0.3, 0.3): pl.curvature_limits(bounds),
                                  check_pair, dict(bounds=BOUND_PAIRS)),
    "PathSegment": Periphery(
        lambda kind="L", curvature=0.3, length=1.0: pl.PathSegment(kind, curvature, length),
        extra=dict(kind=("Q", "", 1))),
    "PushPath": Periphery(
        lambda start=(0.0, 0.0, 0.0), segments=STRAIGHT.segments,
        offset=(0.66, 0.0): pl.PushPath(start, segments, offset),
        extra=dict(start=POSES, segments=((1.0,), ("S",)))),
    "shortest_path_to_point": Periphery(
        lambda start=START, goal=GOAL, bounds=(-0.3, 0.3):
        pl.shortest_path_to_point(start, goal, bounds),
        extra=dict(start=POSES, goal=POINTS_2, bounds=BOUND_PAIRS)),
    "shortest_path_to_pose": Periphery(
        lambda start=START, goal=(2.0, 1.0, 0.0), bounds=(-0.3, 0.3):
        pl.shortest_path_to_pose(start, goal, bounds),
        extra=dict(start=POSES, goal=POSES, bounds=BOUND_PAIRS)),
    "shortest_push_path": Periphery(
        lambda push=PAPER_PUSH, start=START, goal=GOAL, bounds=None, heading_samples=16:
        pl.shortest_push_path(push, start, goal, bounds=bounds,
                              heading_samples=heading_samples),
        extra=dict(push=BAD_PUSHES, start=POSES, goal=POINTS_2, bounds=BOUND_PAIRS,
                   heading_samples=(7, 8.5, 10**9))),
    # ---- planning: searches and plans
    "plan_push_path": Periphery(
        lambda push=PAPER_PUSH, start=START, goal=GOAL, workspace=WORKSPACE, obstacles=(),
        bounds=None, step=0.4, xy_resolution=0.2, heading_bins=24, max_expansions=200:
        pl.plan_push_path(push, start, goal, workspace=workspace, obstacles=obstacles,
                          bounds=bounds, step=step, xy_resolution=xy_resolution,
                          heading_bins=heading_bins, max_expansions=max_expansions),
        check_status, dict(push=BAD_PUSHES, start=POSES, goal=POINTS_2, workspace=WORKSPACES,
                           obstacles=OBSTACLES, bounds=BOUND_PAIRS,
                           heading_bins=(0, 2.5), max_expansions=(0, 2.5))),
    "plan_repositioning_push": Periphery(
        lambda push=PAPER_PUSH, start=START, goal=GOAL, workspace=WORKSPACE, obstacles=(),
        faces=(0, 1, 2, 3), start_face=0, clearance=0.05, max_expansions=200:
        pl.plan_repositioning_push(push, start, goal, workspace=workspace,
                                   obstacles=obstacles, faces=faces, start_face=start_face,
                                   clearance=clearance, max_expansions=max_expansions),
        check_status, dict(push=BAD_PUSHES, start=POSES, goal=POINTS_2, workspace=WORKSPACES,
                           obstacles=OBSTACLES, faces=((), (4,), (0, 0), (1.5,)),
                           start_face=(4, 1.5, -1))),
    "repositioning_path": Periphery(
        lambda push=PAPER_PUSH, box=(0.66, 0.0, 0.0), from_face=0, to_face=1,
        workspace=WORKSPACE, obstacles=(), clearance=0.05, transit_resolution=0.1:
        pl.repositioning_path(push, box, from_face, to_face, workspace=workspace,
                              obstacles=obstacles, clearance=clearance,
                              transit_resolution=transit_resolution),
        extra=dict(push=BAD_PUSHES, box=POSES, from_face=(4, 1.5), to_face=(4, 1.5, 0),
                   workspace=WORKSPACES, obstacles=OBSTACLES)),
    # ---- planning: the NMPC, its controller, the runs and their metrics
    "StablePushingMPC": Periphery(
        lambda push=PAPER_PUSH, bounds=None, horizon=3, dt=0.1, margin=0.0,
        obstacles=(), robot_radius=0.59, object_radius=None, floor_friction=None,
        limits=None: _mpc(push=push, bounds=bounds, horizon=horizon, dt=dt, margin=margin,
                          obstacles=obstacles, robot_radius=robot_radius,
                          object_radius=object_radius, floor_friction=floor_friction,
                          limits=limits),
        extra=dict(push=BAD_PUSHES, bounds=(BOUNDS["infeasible"], BOUNDS["batch"], (-0.3, 0.3)),
                   horizon=(0, 2.5), margin=(1.0, (0.1, 0.2)), obstacles=OBSTACLES[:1] + (
                       [object()], ON_START), limits=((1, 2),))),
    "StablePushingMPC.solve": Periphery(
        lambda state=(0.0, 0.0, 0.0, 0.0, 0.0), goal=(2.0, 0.0), reference=None, offset=None,
        k_range=None: MPC.solve(state, goal, None, reference, offset=offset, k_range=k_range),
        extra=dict(state=POSES, goal=POINTS_2, k_range=BOUND_PAIRS[:5],
                   reference=(np.zeros((2, 2)),))),
    "LTVPushingMPC": Periphery(
        lambda push=PAPER_PUSH, horizon=3, dt=0.1, q_goal=1.0, q_force=1e-3,
        solver="qpoases", first_iterations=1: pl.LTVPushingMPC(
            push, horizon=horizon, dt=dt, q_goal=q_goal, q_force=q_force, solver=solver,
            first_iterations=first_iterations),
        extra=dict(push=BAD_PUSHES, horizon=(0, 2.5), solver=("magic", 3),
                   first_iterations=(0, 1.5))),
    "LTVPushingMPC.solve": Periphery(
        lambda state=(0.0, 0.0, 0.0, 0.0, 0.0), goal=(2.0, 0.0), reference=None,
        iterations=1: LTV.solve(state, goal, reference, iterations=iterations),
        extra=dict(state=POSES, goal=POINTS_2, reference=(np.zeros((2, 2)),),
                   iterations=(0, 1.5))),
    "LTVController": Periphery(
        lambda goals=(2.0, 0.0), start=(0, 0, 0), period=0.05, tolerance=0.1:
        pl.LTVController(LTV, goals, start=start, period=period, tolerance=tolerance),
        extra=dict(goals=POINTS_2, start=POSES)),
    "MPCController": Periphery(
        lambda goals=(2.0, 0.0), start=(0, 0, 0), period=0.05, tolerance=0.1, reference=None,
        reference_speed=None: pl.MPCController(MPC, goals, start=start, period=period,
                                               tolerance=tolerance, reference=reference,
                                               reference_speed=reference_speed),
        extra=dict(goals=POINTS_2, start=POSES, reference=(np.zeros((1, 2)), [(0, 0)]))),
    "ReactivePushController": Periphery(
        lambda goals=(2.0, 0.0), d_ro=0.66, bumper_half_width=0.335, start=(0, 0, 0),
        period=0.05, speed=0.2, kp=1.0: pl.ReactivePushController(
            goals, d_ro=d_ro, bumper_half_width=bumper_half_width, start=start,
            period=period, speed=speed, kp=kp),
        extra=dict(goals=POINTS_2, start=POSES)),
    "ReferencePath": Periphery(lambda points=((0.0, 0.0), (1.0, 0.0)): pl.ReferencePath(points),
                               extra=dict(points=((0.0, 0.0), [(0.0, 0.0), (0.0, 0.0)]))),
    "to_task_frame": Periphery(
        lambda start=(-2.0, 1.0, 0.0), pose=(0.66, 0.0, 0.0): pl.to_task_frame(start, pose),
        check_finite, dict(start=POSES, pose=POSES)),
    "obstacle_clearance": Periphery(
        lambda points=((1.0, 0.0),), radius=0.1, obstacles=(ON_START,):
        closed_loop.obstacle_clearance(points, radius, obstacles), check_float,
        dict(points=POINTS_2, obstacles=OBSTACLES)),
    "path_tracking_controller": Periphery(
        lambda path=STRAIGHT, bounds=(-0.3, 0.3), speed=0.5, period=0.05, gains=(4.0, 2.0),
        step=0.005, push=None: pl.path_tracking_controller(
            path, bounds, speed=speed, period=period, gains=gains, step=step, push=push),
        extra=dict(bounds=BOUND_PAIRS + (mc.compute_curvature_bounds(PAPER_PUSH),),
                   path=(None, (0, 0, 0)), gains=((1.0,), (-1.0, 1.0)), push=BAD_PUSHES[:2])),
    "push_metrics": Periphery(
        lambda traj=SHORT_RUN, goals=(1.0, 0.0), start=(0, 0, 0), bounds=None, tolerance=0.1,
        obstacles=(), radii=None: pl.push_metrics(traj, goals, start=start, bounds=bounds,
                                                 tolerance=tolerance, obstacles=obstacles,
                                                 radii=radii), check_metrics,
        dict(traj=(None, simulate_push(PAPER_PUSH, v=0.2, duration=0.1)), goals=POINTS_2,
             start=POSES, obstacles=OBSTACLES, radii=((0.5,), (-1.0, 0.2)))),
    "reactive_push": Periphery(
        lambda push=BUMPED, goal=(1.0, 0.0), duration=0.3, start=(0.0, 0.0, 0.0), body=None,
        period=0.05: pl.reactive_push(push, goal, duration=duration, start=start, body=body,
                                      period=period),
        extra=dict(push=BAD_PUSHES + (PushConfiguration(0.2, 0.66, depth=0.32, width=0.48),),
                   goal=POINTS_2 + ((),), start=POSES, body=("rectangle", (0.9, 0.6)))),
    "execute_plan": Periphery(
        lambda push=PAPER_PUSH, plan=PLAN, workspace=WORKSPACE, obstacles=(), dt=0.01,
        control_period=0.05, push_speed=0.5, tolerance=0.1: pl.execute_plan(
            push, plan, workspace=workspace, obstacles=obstacles, dt=dt,
            control_period=control_period, push_speed=push_speed, tolerance=tolerance,
            replan=False), check_status,
        dict(push=BAD_PUSHES, plan=(None, "plan"), workspace=WORKSPACES[:3],
             obstacles=OBSTACLES)),
    "run_push": Periphery(
        lambda push=PAPER_PUSH, start=START, goal=(1.5, 0.0), obstacles=(), duration=0.1,
        planner="local", friction_range=None, floor_friction=None, speed=None, seed=0:
        pl.run_push(push, start, goal, obstacles=obstacles, duration=duration,
                    planner=planner, friction_range=friction_range,
                    floor_friction=floor_friction, speed=speed, seed=seed), check_status,
        dict(push=BAD_PUSHES, start=POSES, goal=POINTS_2, obstacles=OBSTACLES[:2],
             friction_range=INTERVALS, planner=("both", None), seed=(-1, 1.5))),
    # ---- validation (MuJoCo imported on first use)
    "EngineSettings": Periphery(
        lambda timestep=0.001, mu_g=0.5, mass=10.0, height=0.3, push_height=0.1, grid=0.02,
        impratio=100.0, solref=(0.01, 1.0), noslip_iterations=0:
        _engine("EngineSettings")(timestep=timestep, mu_g=mu_g, mass=mass, height=height,
                                  push_height=push_height, grid=grid, impratio=impratio,
                                  solref=solref, noslip_iterations=noslip_iterations),
        extra=dict(push_height=(0.5,), noslip_iterations=(2.5,), solref=((0.01,),))),
    "build_scene": Periphery(lambda push=PAPER_PUSH: _engine("build_scene")(push),
                             extra=dict(push=BAD_PUSHES)),
    "support_grid": Periphery(
        lambda depth=0.32, width=0.48, pressure=None, spacing=0.04:
        _engine("support_grid")(depth, width, pressure, spacing),
        extra=dict(pressure=("uniform", 0.3), spacing=(1e-9,))),
    "centripetal_acceleration": Periphery(
        lambda robot=(0.0, 0.0, 0.0), v=0.1, omega=0.05, point=(0.66, 0.0):
        _engine("centripetal_acceleration")(robot, v, omega, point), check_finite,
        dict(robot=POSES, point=POINTS_2)),
    "predictions": Periphery(lambda push=PAPER_PUSH: _engine("predictions")(push),
                             extra=dict(push=BAD_PUSHES)),
    "sim_slide": Periphery(
        lambda push=PAPER_PUSH, k=ARC, speed=0.05, duration=0.2, dt=0.01:
        _engine("sim_slide")(push, k, speed=speed, duration=duration, dt=dt),
        extra=dict(push=BAD_PUSHES)),
    "run_arc": Periphery(
        lambda push=PAPER_PUSH, k=ARC, speed=0.05, duration=0.12, stop_slide=None,
        record_every=10: _engine("run_arc")(push, k, speed=speed, duration=duration,
                                            stop_slide=stop_slide, record_every=record_every),
        extra=dict(push=BAD_PUSHES, record_every=(0, 2.5))),
    "engine_closed_loop": Periphery(
        lambda push=PAPER_PUSH, controller=lambda s: (0.05, 0.0), duration=0.02,
        start_W=(0.0, 0.0, 0.0), control_period=0.01:
        _engine("engine_closed_loop")(push, controller, duration=duration, start_W=start_W,
                                      control_period=control_period),
        extra=dict(push=BAD_PUSHES, controller=(None, 3.0), start_W=POSES)),
    "EngineWorld": Periphery(
        lambda push=PAPER_PUSH, face=0: _engine("EngineWorld")(push, face),
        extra=dict(push=BAD_PUSHES, face=(4, 1.5, -1))),
    "DrakeSettings": Periphery(
        lambda timestep=0.001, mu_g=0.5, grid=0.04, face_spacing=0.005,
        stiction_tolerance=1e-5, approximation="lagged", robot_mass=1e6:
        _engine("DrakeSettings")(
            timestep=timestep, mu_g=mu_g, grid=grid, face_spacing=face_spacing,
            stiction_tolerance=stiction_tolerance, approximation=approximation,
            robot_mass=robot_mass),
        extra=dict(approximation=("magic", 3))),
    "engine_arc": Periphery(
        lambda engine="mujoco": _engine("engine_arc")(_engine("quick_cases")()[0], engine),
        extra=dict(engine=("bullet", 3, None))),
    "Case": Periphery(
        lambda name="c", push=PAPER_PUSH, speed=0.05: _engine("Case")(name, push, speed=speed),
        extra=dict(push=BAD_PUSHES[:4], name=(1,))),
    "run_case": Periphery(_run_case, must_refuse=True, extra=dict(
        side=("k", None), fractions=((math.nan,), (-1.0,), "a"))),
    "run_sweep": Periphery(_run_sweep, must_refuse=True, extra=dict(
        cases=(None, [None], "case"), fractions=((math.nan,), (-1.0,), "a"))),
}

#: The callables that need Drake's wheel (the drake extra): fuzzed where it is installed.
NEEDS_DRAKE = {"build_drake_scene", "run_arc_drake", "DrakeWorld"}
if importlib.util.find_spec("pydrake") is not None:
    PERIPHERY.update({
        "build_drake_scene": Periphery(
            lambda push=PAPER_PUSH: _engine("build_drake_scene")(push),
            extra=dict(push=BAD_PUSHES)),
        "run_arc_drake": Periphery(
            lambda push=PAPER_PUSH, k=ARC, speed=0.05, duration=0.12, stop_slide=None:
            _engine("run_arc_drake")(push, k, speed=speed, duration=duration,
                                     stop_slide=stop_slide), extra=dict(push=BAD_PUSHES)),
        "DrakeWorld": Periphery(
            lambda push=PAPER_PUSH, face=0: _engine("DrakeWorld")(push, face),
            extra=dict(push=BAD_PUSHES, face=(4, 1.5, -1))),
    })

#: Values a parameter accepts that the hostile sets hold (a valid choice, not a defect).
VALID_CHOICES = {
    ("run_case", "fractions"): ([],),
    ("run_sweep", "fractions"): ([],),
    ("run_sweep", "cases"): (None, []),
}

#: Parameters that must agree: a mismatch may be reported under the name of either.
RELATED_PERIPHERY = {
    "fit_ellipsoidal_limit_surface": ("twists", "wrenches"),
    "fit_pressure_distribution": ("twists", "wrenches"),
    "push_metrics": ("traj", "goals", "start"),
    "to_task_frame": ("start", "pose"),
    "ReferencePath": ("points", "reference"),
    "plan_push_path": ("start", "goal", "workspace", "obstacles"),
    "plan_repositioning_push": ("start", "goal", "workspace", "obstacles"),
}


def _defaults(call) -> dict[str, Any]:
    import inspect

    return {n: p.default for n, p in inspect.signature(call).parameters.items()}


def _periphery_cases() -> list[tuple[str, str, Any]]:
    out = []
    for name, api in PERIPHERY.items():
        for param in _defaults(api.call):
            values = HOSTILE_VALUES + tuple(api.extra.get(param, ()))
            skip = VALID_CHOICES.get((name, param), ())
            out += [(name, param, v) for v in values
                    if not any(v is s or (isinstance(v, list) and v == s) for s in skip)]
    return out


def run_periphery(name: str, kwargs: dict[str, Any]) -> None:
    """Call a periphery API with ``kwargs`` replaced; check what comes back."""
    api = PERIPHERY[name]
    with warnings.catch_warnings(), call_within(PER_CALL_SECONDS):
        warnings.simplefilter("error")
        try:
            result = api.call(**kwargs)
        except ValueError as exc:
            names = set(kwargs) | set(RELATED_PERIPHERY.get(name, ()) if set(kwargs) & set(
                RELATED_PERIPHERY.get(name, ())) else ())
            assert any(n in str(exc) for n in names), (
                f"{name}({kwargs!r}): the ValueError does not name {sorted(kwargs)}: {exc}")
            return
        assert not api.must_refuse, f"{name}({kwargs!r}) accepted a hostile value"
        api.check(result)


@pytest.mark.parametrize("name", sorted(PERIPHERY))
def test_periphery_hostile_parameters(name):
    """Every hostile value of every parameter: a ValueError naming it, or a checked result."""
    cases = [c for c in _periphery_cases() if c[0] == name]
    assert cases
    for _, param, value in cases:
        run_periphery(name, {param: value})


@pytest.mark.parametrize("name", sorted(n for n, a in PERIPHERY.items() if not a.must_refuse))
def test_periphery_good_call_and_numpy_scalars(name):
    """The defaults work, and so do they as NumPy scalars (np.int64 for an int, np.float32
    for a float it holds exactly, else np.float64)."""
    api = PERIPHERY[name]
    run_periphery(name, {})
    for param, default in _defaults(api.call).items():
        if isinstance(default, bool) or not isinstance(default, (int, float)):
            continue
        exact32 = isinstance(default, float) and float(np.float32(default)) == default
        kinds = [np.int64] if isinstance(default, int) else [
            np.float32 if exact32 else np.float64]
        for kind in kinds:
            value = kind(default)
            with warnings.catch_warnings(), call_within(PER_CALL_SECONDS):
                warnings.simplefilter("error")
                api.check(api.call(**{param: value}))


#: Public names of the periphery that are records the library builds (their fields are
#: results, not inputs) or take no argument.
RECORDS = {"MPCSolution", "PlanRecord", "PathSearchResult", "PushPlan", "PushPhase",
           "Repositioning", "StepResult", "PlanExecution", "PushRun", "ReactiveRun",
           "import_casadi", "NMPCPhaseTracking", "UnknownLoadBounds", "LimitSurfaceFit",
           "ArcResult", "CaseResult", "Scene", "Threshold", "full_cases",
           "quick_cases", "shift_to_point", "LTVSolution", "IdentifiabilityWarning",
           "DrakeScene", "ENGINES"}


def test_every_public_callable_of_the_periphery_is_fuzzed():
    import motioncone.validation as v

    public = (set(pl.__all__) | set(loads.__all__) | set(identification.__all__)
              | set(steady_turn.__all__) | set(v.__all__) | {"obstacle_clearance"})
    covered = {n.split(".")[0] for n in PERIPHERY}
    if importlib.util.find_spec("pydrake") is None:
        covered |= NEEDS_DRAKE  # not installed: nothing to call
    assert public - RECORDS <= covered, sorted(public - RECORDS - covered)
