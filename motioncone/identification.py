r"""A limit surface identified from data: measured twists and friction wrenches.

A force-torque sensor on a pushed box records, for each slide, the object's
twist ``t_k = (v_x, v_y, omega)`` and the pusher wrench ``w_k = (f_x, f_y, tau)``
that balanced floor friction (both in one body frame). Two surfaces are fitted:

* the paper's **ellipsoid** ``w^T H w = 1``, ``H = diag(h_f, h_f, h_tau)``, so
  ``gamma^2 = h_tau / h_f`` (:func:`fit_ellipsoidal_limit_surface`), by linear
  least squares on the two conditions a sample gives: it lies on the surface,
  ``h_f (f_x^2 + f_y^2) + h_tau tau^2 = 1``, and the twist is normal there,
  ``t_k \times H w_k = 0`` (each row made dimensionless);
* a **pressure distribution**, the more expressive convex surface
  (:func:`fit_pressure_distribution`): the exact surface of non-negative loads
  ``p_i`` on a grid of support points ``r_i`` is linear in ``p``,

  .. math::

      w(t) = \sum_i p_i \begin{pmatrix} \hat v_i(t) \\ r_i \times \hat v_i(t)
             \end{pmatrix}, \qquad v_i(t) = (v_x - \omega r_{i,y},\; v_y + \omega r_{i,x}),

  so ``p`` is a non-negative least-squares solution (``scipy.optimize.nnls``) of
  ``w(t_k) = w_k``. Every such surface is convex (a sum of the convex surfaces of
  point supports), and its :class:`~motioncone.ExactLimitSurface` plugs in
  everywhere: ``compute_curvature_bounds(PushConfiguration.from_pressure(p, ...))``.

Both return a :class:`LimitSurfaceFit`: the radial error ``|w_k| / |w_S(ŵ_k)| - 1``
(``w_S(ŵ)`` the surface point in the direction of ``w_k``) and the angle between
``t_k`` and the surface normal at ``w_k``, so a user sees how well the model
explains the measurements.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import nnls

from ._checks import FloatArray, as_float_array
from .exact_limit_surface import ExactLimitSurface
from .limit_surface import EllipsoidalLimitSurface
from .pressure import PressureDistribution

__all__ = [
    "LimitSurfaceFit",
    "fit_ellipsoidal_limit_surface",
    "fit_pressure_distribution",
]

#: Fewest samples for an ellipsoid: two unknowns ``h_f``, ``h_tau``.
MIN_ELLIPSOID_SAMPLES = 2
#: Fewest samples for a pressure distribution (each gives three equations).
MIN_PRESSURE_SAMPLES = 3
#: Default support grid of :func:`fit_pressure_distribution`: cells per side.
DEFAULT_GRID = 16
#: Fitted loads below this fraction of the largest are dropped (nnls round-off).
WEIGHT_RTOL = 1e-9


@dataclass(frozen=True)
class LimitSurfaceFit:
    """How well a fitted limit surface explains the measured pairs.

    Parameters
    ----------
    rms_radial_error, max_radial_error : float
        RMS and largest ``| |w_k| / |w_S(ŵ_k)| - 1 |``: the relative distance of
        each measured wrench from the surface along its own direction.
    rms_angle_error, max_angle_error : float
        RMS and largest angle (radians) between the measured twist ``t_k`` and
        the surface's normal at the direction of ``w_k`` (normality).
    samples : int
        Number of measured pairs.
    force_scale : float
        The fitted largest friction force ``mu_g N`` (newtons): ``1/sqrt(h_f)``
        for the ellipsoid, the total fitted load for a pressure distribution.

    Examples
    --------
    >>> LimitSurfaceFit(0.0, 0.0, 0.0, 0.0, 10, 1.0).samples
    10
    """

    rms_radial_error: float
    max_radial_error: float
    rms_angle_error: float
    max_angle_error: float
    samples: int
    force_scale: float


def _pairs(twists: ArrayLike, wrenches: ArrayLike, minimum: int) -> tuple[FloatArray, FloatArray]:
    """Validated ``(n, 3)`` twists and wrenches, ``n >= minimum``, none zero."""
    out = []
    for name, value in (("twists", twists), ("wrenches", wrenches)):
        arr = as_float_array(name, value, meaning="measured samples")
        if arr.ndim != 2 or arr.shape[1] != 3:
            raise ValueError(f"{name} must have shape (n, 3), got shape {arr.shape}")
        if len(arr) < minimum:
            raise ValueError(f"{name} must hold at least {minimum} samples, got {len(arr)}")
        zero = ~arr.any(axis=1)
        if zero.any():
            raise ValueError(
                f"{name} must be non-zero, got (0, 0, 0) at sample {int(np.argmax(zero))}"
            )
        out.append(arr)
    t, w = out
    if t.shape != w.shape:
        raise ValueError(
            f"twists and wrenches must pair up, got shapes {t.shape} and {w.shape}"
        )
    return t, w


def _angle(a: FloatArray, b: FloatArray) -> FloatArray:
    """Angle between the rows of ``a`` and ``b``, radians (stable near 0 and pi)."""
    cross = np.linalg.norm(np.cross(a, b), axis=-1)
    return np.arctan2(cross, np.einsum("ij,ij->i", a, b))


def _report(radial: FloatArray, angle: FloatArray, force_scale: float) -> LimitSurfaceFit:
    err = np.abs(radial)
    return LimitSurfaceFit(
        float(np.sqrt(np.mean(err**2))), float(err.max()),
        float(np.sqrt(np.mean(angle**2))), float(angle.max()), len(err), float(force_scale),
    )


def fit_ellipsoidal_limit_surface(
    twists: ArrayLike, wrenches: ArrayLike, *, force_scale: float | None = None
) -> tuple[EllipsoidalLimitSurface, LimitSurfaceFit]:
    r"""Least-squares ellipsoid ``H = diag(h_f, h_f, h_tau)`` of measured pairs.

    Rows of the linear system in ``h = (h_f, h_tau)``: on the surface,
    ``h_f (f_x^2 + f_y^2) + h_tau tau^2 = 1``; normality, the three components
    of ``t̂_k \times (h_f f_x, h_f f_y, h_tau tau / gamma_0)`` (the twist's
    rotation scaled by ``1/gamma_0`` so that force and torque rows weigh alike,
    ``gamma_0`` from the surface rows alone), divided by their norm at the
    surface-only ``h`` so that each is the sine of an angle.

    Parameters
    ----------
    twists, wrenches : array_like, shape (n, 3)
        Measured object twists ``(v_x, v_y, omega)`` and the friction wrenches
        ``(f_x, f_y, tau)`` balancing them, in the frame at the centre of
        friction (the ellipsoid's centre), ``n >= 2``, none zero.
    force_scale : float, optional
        ``mu_g N`` if known (then ``h_f = 1 / force_scale^2`` and only
        ``h_tau`` is fitted); default: fitted.

    Returns
    -------
    surface : EllipsoidalLimitSurface
        With the fitted ``gamma = sqrt(h_tau / h_f)`` and ``mu_g N = 1/sqrt(h_f)``
        (as ``mu_g = 1``, ``normal_force = mu_g N``).
    fit : LimitSurfaceFit
        Radial error ``sqrt(w^T H w) - 1`` and the angle between ``t_k`` and
        ``H w_k``.

    Raises
    ------
    ValueError
        Naming ``twists``, ``wrenches`` or ``force_scale``: a wrong shape, a
        non-finite or zero sample, too few samples, or data no ellipsoid with
        ``h_f, h_tau > 0`` fits.

    Examples
    --------
    >>> true = EllipsoidalLimitSurface(6.0, normal_force=2.0)
    >>> t = np.random.default_rng(0).normal(size=(20, 3))
    >>> ls, fit = fit_ellipsoidal_limit_surface(t, true.wrench_from_twist(t))
    >>> round(float(ls.gamma), 9), round(fit.force_scale, 9), fit.max_radial_error < 1e-12
    (6.0, 2.0, True)
    """
    t, w = _pairs(twists, wrenches, 1 if force_scale is not None else MIN_ELLIPSOID_SAMPLES)
    a_s = np.c_[w[:, 0] ** 2 + w[:, 1] ** 2, w[:, 2] ** 2]
    fixed = None
    if force_scale is not None:
        fs = as_float_array("force_scale", force_scale, lower=0.0, strict=True, meaning="newtons")
        if fs.ndim != 0:
            raise ValueError(f"force_scale must be a single number, got shape {fs.shape}")
        fixed = 1.0 / float(fs) ** 2
    h0 = _solve_h(a_s, np.ones(len(w)), fixed)
    g0 = np.sqrt(h0[1] / h0[0])
    t_s = t * np.array([1.0, 1.0, 1.0 / g0])
    t_s /= np.linalg.norm(t_s, axis=1, keepdims=True)
    cols = []
    for hw in (np.c_[w[:, :2], np.zeros(len(w))], np.c_[np.zeros((len(w), 2)), w[:, 2] / g0]):
        cols.append(np.cross(t_s, hw))  # (n, 3): the part linear in h_f, then in h_tau
    a_n = np.stack(cols, axis=-1)  # (n, 3, 2)
    norm0 = np.linalg.norm(w * np.array([h0[0], h0[0], h0[1] / g0]), axis=1)
    a_n = (a_n / norm0[:, None, None]).reshape(-1, 2)
    h = _solve_h(np.r_[a_s, a_n], np.r_[np.ones(len(w)), np.zeros(len(a_n))], fixed)
    surface = EllipsoidalLimitSurface(np.sqrt(h[1] / h[0]), 1.0, 1.0 / np.sqrt(h[0]))
    radial = np.sqrt(a_s @ h) - 1.0
    return surface, _report(radial, _angle(t, w * np.array([h[0], h[0], h[1]])), h[0] ** -0.5)


def _solve_h(a: FloatArray, b: FloatArray, fixed_h_f: float | None) -> FloatArray:
    """Least squares for ``(h_f, h_tau)`` (``h_f`` given if ``fixed_h_f``); both > 0."""
    if fixed_h_f is None:
        h, *_ = np.linalg.lstsq(a, b, rcond=None)
    else:
        col = a[:, 1]
        rhs = b - fixed_h_f * a[:, 0]
        denom = float(col @ col)
        h = np.array([fixed_h_f, float(col @ rhs) / denom if denom > 0 else 0.0])
    if not (np.isfinite(h).all() and (h > 0).all()):
        raise ValueError(
            "wrenches must determine an ellipsoid with h_f, h_tau > 0, got "
            f"h_f = {h[0]:.3g}, h_tau = {h[1]:.3g} (too few distinct samples, no torque "
            "in any of them, or data of another shape)"
        )
    return np.asarray(h, dtype=float)


def _support_grid(grid: Any, depth: float, width: float) -> FloatArray:
    """Support points: ``grid x grid`` cell midpoints of the footprint, or given points."""
    if isinstance(grid, (int, np.integer)) and not isinstance(grid, bool):
        if grid < 1:
            raise ValueError(f"grid must be a positive number of cells per side, got {grid}")
        x = -depth / 2 + (np.arange(grid) + 0.5) * depth / grid
        y = -width / 2 + (np.arange(grid) + 0.5) * width / grid
        return np.stack(np.meshgrid(x, y, indexing="ij"), -1).reshape(-1, 2)
    pts = as_float_array("grid", grid, meaning="support points, metres")
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) == 0:
        raise ValueError(
            f"grid must be a number of cells per side or points of shape (m, 2), got "
            f"shape {pts.shape}"
        )
    return pts


def _side(name: str, value: Any) -> float:
    arr = as_float_array(name, value, lower=0.0, strict=True, meaning="metres")
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a single number of metres, got shape {arr.shape}")
    return float(arr)


def fit_pressure_distribution(
    twists: ArrayLike,
    wrenches: ArrayLike,
    *,
    depth: float,
    width: float,
    grid: Any = DEFAULT_GRID,
    origin: ArrayLike = (0.0, 0.0),
) -> tuple[PressureDistribution, LimitSurfaceFit]:
    """Non-negative loads on a support grid whose exact surface fits measured pairs.

    Solves ``min ||A p - w||, p >= 0`` (``scipy.optimize.nnls``), ``A`` the
    linear map of the module docstring evaluated at the measured twists, each
    sample's three rows divided by ``|w_k|`` (relative errors weigh alike).

    Parameters
    ----------
    twists, wrenches : array_like, shape (n, 3)
        Measured object twists and friction wrenches, both about ``origin``
        (twist's velocity at that point, wrench's torque about it), ``n >= 3``,
        none zero.
    depth, width : float
        The footprint rectangle (centred at the footprint frame's origin), metres.
    grid : int or array_like, shape (m, 2), optional
        Cells per side of the midpoint grid of candidate supports (default 16),
        or the candidate points themselves (footprint frame, inside it).
    origin : array_like, shape (2,), optional
        The footprint-frame point about which the data are expressed (default
        the footprint's centre; a fitted centre of friction need not be there).

    Returns
    -------
    pressure : PressureDistribution
        The fitted loads (normalised; zero loads dropped), in the footprint frame.
    fit : LimitSurfaceFit
        Errors of its exact surface, with the data moved to its centre of
        friction (the frame O in which the surface is used).

    Raises
    ------
    ValueError
        Naming the parameter: a wrong shape, non-finite or zero sample, too few
        samples, a bad grid or footprint, or data that no load fits (all zero).

    Examples
    --------
    >>> legs = PressureDistribution.point_supports(
    ...     [(-0.1, -0.2), (-0.1, 0.2), (0.1, -0.2), (0.1, 0.2)], [1, 1, 3, 3],
    ...     depth=0.32, width=0.48)
    >>> ls = ExactLimitSurface(legs)
    >>> t = np.random.default_rng(0).normal(size=(50, 3)) * [1, 1, 6]
    >>> p, fit = fit_pressure_distribution(t, ls.wrench_from_twist(t), depth=0.32,
    ...     width=0.48, grid=legs.points, origin=ls.centre)
    >>> p.weights.round(6).tolist(), fit.max_radial_error < 1e-6
    ([0.125, 0.125, 0.375, 0.375], True)
    """
    t, w = _pairs(twists, wrenches, MIN_PRESSURE_SAMPLES)
    dep, wid = _side("depth", depth), _side("width", width)
    pts = _support_grid(grid, dep, wid)
    o = as_float_array("origin", origin, meaning="a point of the footprint frame, metres")
    if o.shape != (2,):
        raise ValueError(f"origin must have shape (2,), got shape {o.shape}")
    r = pts - o
    a = _support_wrenches(t, r)  # (n, 3, m)
    scale = np.linalg.norm(w, axis=1)[:, None]
    loads, _ = nnls((a / scale[..., None]).reshape(-1, len(r)), (w / scale).ravel())
    keep = loads > WEIGHT_RTOL * loads.max() if loads.any() else loads > 0
    if not keep.any():
        raise ValueError("wrenches must be fitted by some non-negative load, got all loads 0")
    pressure = PressureDistribution(pts[keep], loads[keep], dep, wid)
    t_c, w_c = shift_to_point(t, w, pressure.centre - o)
    return pressure, _exact_report(ExactLimitSurface(pressure), t_c, w_c, float(loads.sum()))


def shift_to_point(t: FloatArray, w: FloatArray, c: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Twists and wrenches about a frame's origin, re-expressed about the point ``c`` of it.

    The velocity at ``c`` is ``v + omega x c``, the torque about it ``tau - c x f``:
    the kernel (no validation) that moves data to the centre of friction.

    Parameters
    ----------
    t, w : numpy.ndarray, shape (..., 3)
        Twists and wrenches about the origin.
    c : numpy.ndarray, shape (2,)
        The new reference point, in the same frame.

    Returns
    -------
    t_c, w_c : numpy.ndarray, shape (..., 3)
        The same twists and wrenches about ``c``.

    Examples
    --------
    >>> t_c, w_c = shift_to_point(np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0]),
    ...                           np.array([0.0, 1.0]))
    >>> t_c.tolist(), w_c.tolist()
    ([-1.0, 0.0, 1.0], [1.0, 0.0, 1.0])
    """
    t_c = t.copy()
    t_c[..., 0] -= t[..., 2] * c[1]
    t_c[..., 1] += t[..., 2] * c[0]
    w_c = w.copy()
    w_c[..., 2] -= c[0] * w[..., 1] - c[1] * w[..., 0]
    return t_c, w_c


def _support_wrenches(t: FloatArray, r: FloatArray) -> FloatArray:
    """Wrench of a unit load at each point ``r`` under each twist: shape ``(n, 3, m)``."""
    vx = t[:, 0, None] - t[:, 2, None] * r[:, 1]
    vy = t[:, 1, None] + t[:, 2, None] * r[:, 0]
    speed = np.hypot(vx, vy)
    inv = np.divide(1.0, speed, out=np.zeros_like(speed), where=speed > 0)
    ux, uy = vx * inv, vy * inv
    return np.stack([ux, uy, r[:, 0] * uy - r[:, 1] * ux], axis=1)


def _exact_report(
    surface: ExactLimitSurface, t: FloatArray, w: FloatArray, total: float
) -> LimitSurfaceFit:
    """Radial and normality errors of a fitted surface (unit force scale, loads ``total``)."""
    normal = surface.twist_from_wrench(w)  # normal at the direction of w_k
    on_surface = total * surface.unit_wrench(normal)  # the surface point along w_k
    radial = np.linalg.norm(w, axis=1) / np.linalg.norm(on_surface, axis=1) - 1.0
    return _report(radial, _angle(t, normal), total)
