r"""Exact limit surface of a pressure distribution, and stable pushing under it.

For an object twist ``t = (v_x, v_y, omega)`` (in O, at the centre of friction)
each support point ``r`` slides with ``v(r) = (v_x - omega r_y, v_y + omega r_x)``
and the floor pushes back with ``-mu_g p(r) v/|v|``. The pusher wrench that
balances it quasi-statically is

.. math::

    w(t) = \mu_g \int p(r) \begin{pmatrix} \hat v(r) \\ r \times \hat v(r)
           \end{pmatrix} dA ,

a point on the exact limit surface (Goyal et al. 1991) whose normal is ``t``.
It is evaluated

* for a uniform rectangle, in closed form: about the instantaneous centre
  ``c``, ``∫ (r-c)/|r-c|`` and ``∫ |r-c|`` over a rectangle have elementary
  antiderivatives. For a centre farther than 4 (half-depth + half-width) from
  the middle, where these cancel catastrophically, the integrand is analytic on
  the rectangle and a 12 x 12 Gauss-Legendre rule is exact to rounding;
* for any other :class:`~motioncone.pressure.PressureDistribution`, by its
  quadrature rule (see that module for the error). A support point with zero
  velocity contributes nothing (the subgradient choice at a kink of the
  surface).

The contact sticks for a twist iff ``w(t)`` lies in the contact wrench cone.
:func:`exact_curvature_bounds` finds the interval of robot curvatures for which
it does: batched over configurations, a grid in the command angle
``psi = atan(k)``, a golden-section search for the most stable command, and
bisection to ``1e-13`` rad for each bound.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import FloatArray, as_float_array
from .limit_surface import _mean_radius_half_sides
from .pressure import PressureDistribution

__all__ = [
    "EllipsoidFit",
    "ExactLimitSurface",
    "exact_curvature_bounds",
    "rectangle_wrench_from_twist",
]

def _asinh_ratio(p: FloatArray, q: FloatArray) -> FloatArray:
    """``p^2 asinh(q/|p|)`` with its limit 0 at ``p == 0``."""
    with np.errstate(divide="ignore", invalid="ignore"):
        out = p * p * np.arcsinh(q / np.abs(p))
    return np.where(p == 0, 0.0, out)


def _rect_integrals(
    x0: FloatArray, x1: FloatArray, y0: FloatArray, y1: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``∫ s_x/|s|``, ``∫ s_y/|s|`` and ``∫ |s|`` over the rectangle [x0,x1] x [y0,y1]."""

    def corner(x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        r = np.sqrt(x * x + y * y)
        hx = 0.5 * (y * r + _asinh_ratio(x, y))
        hy = 0.5 * (x * r + _asinh_ratio(y, x))
        g = (2.0 * x * y * r + x * _asinh_ratio(x, y) + y * _asinh_ratio(y, x)) / 6.0
        return hx, hy, g

    c11, c01, c10, c00 = corner(x1, y1), corner(x0, y1), corner(x1, y0), corner(x0, y0)
    return tuple(c11[i] - c01[i] - c10[i] + c00[i] for i in range(3))  # type: ignore[return-value]


def rectangle_wrench_from_twist(
    t_O: ArrayLike, half_depth: ArrayLike, half_width: ArrayLike
) -> FloatArray:
    """Exact limit-surface wrench of a uniform rectangle, in closed form.

    Parameters
    ----------
    t_O : array_like, shape (..., 3)
        Non-zero object twists in O (the rectangle's centre).
    half_depth, half_width : array_like, shape (...)
        Half-sides of the rectangle, metres.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        ``w(t)`` with ``mu_g N = 1``: ``|f| <= 1``, ``|tau| <= mean radius``.

    Examples
    --------
    Pure rotation about the centre gives the torque ``mu_g N / gamma``:

    >>> from motioncone import gamma_rectangle
    >>> w = rectangle_wrench_from_twist([0.0, 0.0, 1.0], 0.16, 0.24)
    >>> bool(np.allclose(w, [0, 0, 1 / gamma_rectangle(0.32, 0.48)]))
    True
    """
    t = as_float_array("t_O", t_O)
    if t.ndim == 0 or t.shape[-1] != 3:
        raise ValueError(f"t_O must have shape (..., 3), got shape {t.shape}")
    a = as_float_array("half_depth", half_depth, lower=0.0, strict=True)
    b = as_float_array("half_width", half_width, lower=0.0, strict=True)
    if np.any((t[..., 0] == 0) & (t[..., 1] == 0) & (t[..., 2] == 0)):
        raise ValueError("t_O must be a non-zero twist, got (0, 0, 0)")
    return _rectangle_wrench(t, a, b)


_NEAR = 4.0  # rotation centres within this many (a + b) of the centre use the closed form
_GL_X, _GL_W = np.polynomial.legendre.leggauss(12)
_GL_UNIT = np.stack(np.meshgrid(_GL_X, _GL_X, indexing="ij"), -1).reshape(-1, 2)
_GL_WEIGHT = (np.outer(_GL_W, _GL_W) / 4.0).ravel()


def _rectangle_wrench(t: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """:func:`rectangle_wrench_from_twist` without validation (the hot path).

    Closed form about a near rotation centre (where the integrand is singular on or
    close to the rectangle); for a far one the closed form cancels catastrophically, but
    the integrand is analytic on the rectangle and a 12 x 12 Gauss-Legendre rule is
    exact to rounding (its error decays like ``(2 _NEAR)^-24``).
    """
    vx, vy, om = t[..., 0], t[..., 1], t[..., 2]
    size = a + b
    near = np.abs(om) * _NEAR * size > np.hypot(vx, vy)
    out = np.empty(np.broadcast_shapes(vx.shape, np.shape(size)) + (3,))
    if np.any(near):
        with np.errstate(divide="ignore", invalid="ignore"):
            cx = np.where(near, -vy / om, 0.0)
            cy = np.where(near, vx / om, 0.0)
            sigma = np.sign(om)
            ix, iy, i1 = _rect_integrals(-a - cx, a - cx, -b - cy, b - cy)
        area = 4.0 * a * b
        out[..., 0] = -sigma * iy / area
        out[..., 1] = sigma * ix / area
        out[..., 2] = sigma * (i1 + cx * ix + cy * iy) / area
    if not np.all(near):
        a_, b_ = np.asarray(a)[..., None], np.asarray(b)[..., None]
        pts_x, pts_y = a_ * _GL_UNIT[:, 0], b_ * _GL_UNIT[:, 1]
        ux = vx[..., None] - om[..., None] * pts_y
        uy = vy[..., None] + om[..., None] * pts_x
        speed = np.hypot(ux, uy)
        ux, uy = ux / speed, uy / speed
        far = np.stack(
            [ux @ _GL_WEIGHT, uy @ _GL_WEIGHT, (pts_x * uy - pts_y * ux) @ _GL_WEIGHT], axis=-1
        )
        out = np.where(near[..., None], out, far) if np.any(near) else far
    return out


def _points_wrench(t: FloatArray, pts: FloatArray, wts: FloatArray) -> FloatArray:
    """Quadrature of the limit-surface wrench over weighted points (in O)."""
    vx = t[..., 0, None] - t[..., 2, None] * pts[:, 1]
    vy = t[..., 1, None] + t[..., 2, None] * pts[:, 0]
    speed = np.hypot(vx, vy)
    with np.errstate(divide="ignore", invalid="ignore"):
        ux = np.where(speed > 0, vx / speed, 0.0)
        uy = np.where(speed > 0, vy / speed, 0.0)
    fx = ux @ wts
    fy = uy @ wts
    tau = (pts[:, 0] * uy - pts[:, 1] * ux) @ wts
    return np.stack([fx, fy, tau], axis=-1)


@dataclass(frozen=True)
class EllipsoidFit:
    """An ellipsoid ``w^T H w = 1`` compared with an exact limit surface.

    Parameters
    ----------
    gamma : float
        The ellipsoid's ``gamma`` (1/m).
    force_scale : float
        Its largest force (``mu_g N`` for the paper's ellipsoid).
    rms_error, max_error : float
        RMS and largest ``|sqrt(w^T H w) - 1|`` over exact-surface wrenches:
        the relative radial distance between the two surfaces.
    """

    gamma: float
    force_scale: float
    rms_error: float
    max_error: float


@dataclass(frozen=True)
class ExactLimitSurface:
    """Exact limit surface of a pressure distribution (object frame at its centre of friction).

    Parameters
    ----------
    pressure : PressureDistribution
        The support pressure; a uniform rectangle uses the closed form.
    mu_g : float, optional
        Object-floor friction coefficient (scale only; default 1).
    normal_force : float, optional
        Object weight ``N`` (scale only; default 1).

    Examples
    --------
    >>> ls = ExactLimitSurface(PressureDistribution.uniform_rectangle_of(0.32, 0.48))
    >>> ls.wrench_from_twist([1.0, 0.0, 0.0]).round(12).tolist()
    [1.0, 0.0, 0.0]
    """

    pressure: PressureDistribution
    mu_g: float = 1.0
    normal_force: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.pressure, PressureDistribution):
            raise ValueError(
                f"pressure must be a PressureDistribution, got {type(self.pressure).__name__}"
            )
        as_float_array("mu_g", self.mu_g, lower=0.0, strict=True)
        as_float_array("normal_force", self.normal_force, lower=0.0, strict=True)

    @property
    def gamma(self) -> float:
        """The paper's ``gamma`` of the distribution (its ellipsoid), 1/m."""
        return self.pressure.gamma

    def wrench_from_twist(self, t_O: ArrayLike) -> FloatArray:
        """The wrench on the exact limit surface whose normal is the twist ``t``.

        Parameters
        ----------
        t_O : array_like, shape (..., 3)
            Non-zero twists in O.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            The balancing pusher wrench, newtons and newton-metres.
        """
        t = as_float_array("t_O", t_O)
        if t.ndim == 0 or t.shape[-1] != 3:
            raise ValueError(f"t_O must have shape (..., 3), got shape {t.shape}")
        scale = self.mu_g * self.normal_force
        return scale * _unit_wrench(self, t)

    def fit_ellipsoid(
        self, samples: int = 2000, seed: int = 0
    ) -> tuple[EllipsoidFit, EllipsoidFit]:
        """The paper's ellipsoid and a least-squares ellipsoid, against this surface.

        Parameters
        ----------
        samples : int, optional
            Random twist directions at which the surface is sampled (default 2000).
        seed : int, optional
            Seed of the twist directions.

        Returns
        -------
        paper, fitted : EllipsoidFit
            The paper's ellipsoid (force scale ``mu_g N``, ``gamma`` of the
            footnote) and the least-squares fit of ``diag(h_f, h_f, h_tau)``
            to ``w^T H w = 1``, each with its error.
        """
        rng = np.random.default_rng(seed)
        t = rng.normal(size=(samples, 3))
        t[:, 2] /= self.pressure.mean_radius  # spread the rotation centres over the object
        w = self.wrench_from_twist(t)
        scale = self.mu_g * self.normal_force
        # least squares in (h_f, h_tau): h_f (fx^2 + fy^2) + h_tau tau^2 = 1
        a = np.c_[w[:, 0] ** 2 + w[:, 1] ** 2, w[:, 2] ** 2]
        (h_f, h_tau), *_ = np.linalg.lstsq(a, np.ones(samples), rcond=None)

        def rate(hf: float, ht: float) -> tuple[float, float]:
            rad = np.sqrt(a @ np.array([hf, ht]))
            err = np.abs(rad - 1.0)
            return float(np.sqrt(np.mean(err**2))), float(err.max())

        g0 = self.gamma
        paper = EllipsoidFit(g0, scale, *rate(1 / scale**2, g0**2 / scale**2))
        fitted = EllipsoidFit(
            float(np.sqrt(h_tau / h_f)), float(1 / np.sqrt(h_f)), *rate(h_f, h_tau)
        )
        return paper, fitted


def _unit_wrench(ls: Any, t: FloatArray, half_sides: tuple[Any, Any] | None = None) -> FloatArray:
    """Wrench with ``mu_g N = 1`` for a surface object or a batch of rectangles."""
    if half_sides is not None:
        return _rectangle_wrench(t, *half_sides)
    p = ls.pressure
    if p.uniform_rectangle:
        return _rectangle_wrench(t, np.asarray(p.depth / 2), np.asarray(p.width / 2))
    return _points_wrench(t, p.points_O, p.weights)


# ----------------------------------------------------------------------------- bounds

_GRID = 65
_TOL = 1e-12


def _constraints(
    w: FloatArray, mu: FloatArray, a: FloatArray, y1: FloatArray, y2: FloatArray, rho: FloatArray,
    point: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Normalised wrench-cone constraints: (min over the facets, which facet is the min).

    Facets as in :func:`motioncone.face_wrench_cone_facets`, each scaled to newtons;
    for a point contact the two contact ends are one equality and count as ``-|m|``.
    """
    fx, fy, tau = w[..., 0], w[..., 1], w[..., 2]
    m1 = -(tau + a * fy + y1 * fx) / rho
    m2 = (tau + a * fy + y2 * fx) / rho
    m1 = np.where(point, -np.abs(m2), m1)
    m2 = np.where(point, -np.abs(m2), m2)
    g = np.stack([mu * fx - fy, mu * fx + fy, m1, m2, fx], axis=-1)
    return g.min(axis=-1), g.argmin(axis=-1)


def exact_curvature_bounds(
    mu: FloatArray,
    d_ro: FloatArray,
    y_o: FloatArray,
    depth: FloatArray,
    y_1: FloatArray,
    y_2: FloatArray,
    limit_surface: ExactLimitSurface | None = None,
    width: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Curvature interval of stable pushing under an exact limit surface (batched).

    Parameters
    ----------
    mu, d_ro, y_o, depth, y_1, y_2 : numpy.ndarray, shape (M,)
        Validated configurations, flattened (as in
        :func:`motioncone.compute_curvature_bounds`).
    limit_surface : ExactLimitSurface, optional
        One surface for every configuration; ``None`` means a uniform
        ``depth x width`` rectangle per configuration (closed form).
    width : numpy.ndarray, shape (M,), optional
        Needed when ``limit_surface`` is ``None``.

    Returns
    -------
    k_min, k_max : numpy.ndarray
        Bounds (NaN where infeasible, +-inf where unbounded).
    feasible : numpy.ndarray of bool
        Whether some motion sticks.
    lim_min, lim_max : numpy.ndarray of int
        0 friction edge, 1 contact end, 2 none.
    """
    m_cfg = mu.shape[0]

    def col(x: Any) -> FloatArray:
        return np.asarray(x, float)[:, None]

    mu_c, d_c, y_c, a_c = col(mu), col(d_ro), col(y_o), col(0.5 * depth)
    y1_c, y2_c = col(y_1), col(y_2)
    point = y1_c == y2_c
    if limit_surface is None:
        half = (a_c, col(0.5 * np.asarray(width)))
        rho = col(_mean_radius_half_sides(0.5 * depth, 0.5 * np.asarray(width)))
    else:
        half = None
        rho = np.full((m_cfg, 1), limit_surface.pressure.mean_radius)

    def h_of(psi: FloatArray) -> tuple[FloatArray, FloatArray]:
        v, om = np.cos(psi), np.sin(psi)
        t = np.stack(np.broadcast_arrays(v - y_c * om, d_c * om, om), axis=-1)
        w = _unit_wrench(limit_surface, t, half)
        return _constraints(w, mu_c, a_c, y1_c, y2_c, rho, point)

    psi_grid = np.linspace(-np.pi / 2, np.pi / 2, _GRID)[None, :]
    h_grid, _ = h_of(psi_grid)
    j = np.argmax(h_grid, axis=1)
    step = psi_grid[0, 1] - psi_grid[0, 0]
    # golden-section search for the most stable command around the best grid point
    lo = psi_grid[0, 0] + np.maximum(j - 1, 0)[:, None] * step
    hi = psi_grid[0, 0] + np.minimum(j + 1, _GRID - 1)[:, None] * step
    r = (np.sqrt(5) - 1) / 2
    x1, x2 = hi - r * (hi - lo), lo + r * (hi - lo)
    f1, f2 = h_of(x1)[0], h_of(x2)[0]
    # refine only where no grid command is clearly stable (narrow intervals, point contacts)
    needs = (h_grid.max(axis=1) <= 1e3 * _TOL) | point[:, 0]
    for _ in range(80 if needs.any() else 0):
        left = f1 > f2  # the maximum lies in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        xn = np.where(left, hi - r * (hi - lo), lo + r * (hi - lo))
        fn = h_of(xn)[0]
        x1, x2 = np.where(left, xn, x2), np.where(left, x1, xn)
        f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
        if np.all(hi - lo < 1e-14):
            break
    best = 0.5 * (lo + hi)
    h_best, _ = h_of(best)
    feasible = (h_best[:, 0] >= -_TOL) | (h_grid.max(axis=1) >= -_TOL)
    best = np.where(h_grid.max(axis=1, keepdims=True) >= h_best, psi_grid[0, j][:, None], best)

    # bisect from the most stable command to the edge of stability, both sides at once
    idx = np.arange(_GRID)[None, :]
    offset = idx * step + psi_grid[0, 0] - best
    below = (offset < 0) & (h_grid < -_TOL)
    above = (offset > 0) & (h_grid < -_TOL)
    k_lo = np.where(below.any(axis=1), _GRID - 1 - np.argmax(below[:, ::-1], axis=1), -1)
    k_hi = np.where(above.any(axis=1), np.argmax(above, axis=1), -1)
    bounded = np.stack([k_lo >= 0, k_hi >= 0], axis=1)
    ends = np.array([[-np.pi / 2, np.pi / 2]])
    grid_pt = psi_grid[0, np.maximum(np.stack([k_lo, k_hi], axis=1), 0)]
    outer = np.where(bounded, grid_pt, ends)
    inner = np.repeat(best, 2, axis=1)
    for _ in range(46):  # from a grid step (0.05 rad) to below 1e-15 rad
        mid = 0.5 * (inner + outer)
        ok = h_of(mid)[0] >= -_TOL
        inner = np.where(ok, mid, inner)
        outer = np.where(ok, outer, mid)
    which = h_of(outer)[1]
    edge = np.where(bounded, inner, ends)
    psi_lo, psi_hi = edge[:, 0], edge[:, 1]
    arg_lo = np.where(bounded[:, 0], which[:, 0], -1)
    arg_hi = np.where(bounded[:, 1], which[:, 1], -1)
    # a point contact: the equality pins one curvature
    pt = point[:, 0]
    psi_lo = np.where(pt, best[:, 0], psi_lo)
    psi_hi = np.where(pt, best[:, 0], psi_hi)

    def k_of(psi: FloatArray) -> FloatArray:
        k = np.tan(psi)
        k = np.where(psi >= np.pi / 2 - 1e-15, np.inf, k)
        return np.where(psi <= -np.pi / 2 + 1e-15, -np.inf, k)

    k_min = np.where(feasible, k_of(psi_lo), np.nan)
    k_max = np.where(feasible, k_of(psi_hi), np.nan)
    code = np.array([0, 0, 1, 1, 0])  # facet -> friction edge / contact end
    lim_min = np.where(arg_lo >= 0, code[np.maximum(arg_lo, 0)], 2)
    lim_max = np.where(arg_hi >= 0, code[np.maximum(arg_hi, 0)], 2)
    lim_min = np.where(pt, 1, lim_min)
    lim_max = np.where(pt, 1, lim_max)
    lim_min = np.where(feasible, lim_min, 2)
    lim_max = np.where(feasible, lim_max, 2)
    return k_min, k_max, feasible, lim_min, lim_max
