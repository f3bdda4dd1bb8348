r"""Exact limit surface of a pressure distribution.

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
  the rectangle and a tensor Gauss-Legendre rule is exact to rounding: 10 x 10
  points from 4 (a + b) out, 6 x 6 from 16 (a + b), 4 x 4 from 64 (a + b);
* for any other :class:`~motioncone.pressure.PressureDistribution`, by its
  quadrature rule (see that module for the error). A support point with zero
  velocity contributes nothing (the subgradient choice at a kink of the
  surface).

The contact sticks for a twist iff ``w(t)`` lies in the contact wrench cone;
:func:`motioncone.compute_curvature_bounds` finds the curvatures for which it
does (``limit_surface="exact"`` or an :class:`ExactLimitSurface`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import FloatArray, as_float_array
from .limit_surface import mean_radius_of_half_sides
from .pressure import PressureDistribution

__all__ = [
    "EllipsoidFit",
    "ExactLimitSurface",
    "rectangle_wrench_from_twist",
]

#: Signs of the four corners ``(x_0, x_1) x (y_0, y_1)`` in a rectangle's integral of an
#: antiderivative: ``F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0)``.
_CORNER_SIGNS = np.array([[1.0, -1.0], [-1.0, 1.0]])


def _rect_integrals(
    x0: FloatArray, x1: FloatArray, y0: FloatArray, y1: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``∫ s_x/|s|``, ``∫ s_y/|s|`` and ``∫ |s|`` over the rectangle [x0,x1] x [y0,y1].

    The antiderivatives at the four corners at once (arrays of shape (..., 2, 2), one
    transcendental call per kind): with ``A(p, q) = p^2 asinh(q/|p|)`` (0 at ``p == 0``),
    ``h_x = (y r + A(x, y)) / 2``, ``h_y = (x r + A(y, x)) / 2`` and
    ``g = (2 x y r + x A(x, y) + y A(y, x)) / 6``.
    """
    x = np.stack(np.broadcast_arrays(x0, x1), axis=-1)[..., :, None]  # (..., 2, 1)
    y = np.stack(np.broadcast_arrays(y0, y1), axis=-1)[..., None, :]  # (..., 1, 2)
    x2, y2 = x * x, y * y
    r = np.sqrt(x2 + y2)
    with np.errstate(divide="ignore", invalid="ignore"):
        axy = x2 * np.arcsinh(y / np.abs(x))
        ayx = y2 * np.arcsinh(x / np.abs(y))
    axy = np.where(x == 0, 0.0, axy)
    ayx = np.where(y == 0, 0.0, ayx)
    yr = y * r
    hx = yr + axy
    hy = x * r + ayx
    g = 2.0 * x * yr + x * axy + y * ayx
    total = np.stack([hx, hy, g], axis=-3)  # (..., 3, 2, 2)
    ix, iy, i1 = np.einsum("...kij,ij->k...", total, _CORNER_SIGNS)
    return 0.5 * ix, 0.5 * iy, i1 / 6.0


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

    Raises
    ------
    ValueError
        ``"t_O must be a non-zero twist, got (0, 0, 0)"`` if a twist is zero:
        every wrench of the set the surface bounds dissipates the same power
        (none) under it, so no wrench is singled out.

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
#: Gauss-Legendre points per side of the far-field rule: beyond ``_NEAR (a + b)`` the
#: integrand's nearest complex singularity leaves a Bernstein ellipse of parameter >= 8,
#: and 10 points reach rounding (measured: 1e-15 against 30 points at the switch, for
#: boxes up to 20:1; 12 points changed nothing, 8 left 4e-15).
_GL_POINTS = 10
_GL_X, _GL_W = np.polynomial.legendre.leggauss(_GL_POINTS)
_GL_W2 = _GL_W / 2.0  # weights of the mean over [-1, 1]
#: Farther rotation centres need fewer points: (distance in units of ``a + b``, points
#: per side). Measured against a 40-point rule on boxes up to 20:1 and 2000 directions:
#: 6 points reach 4e-16 from 16 (a + b) on, 4 points 4e-16 from 64 (a + b) on.
_GL_TIERS = ((64.0, 4), (16.0, 6))
_GL_RULES = {n: (x, w / 2.0) for n, (x, w) in
             ((n, np.polynomial.legendre.leggauss(n)) for n in (4, 6, _GL_POINTS))}


#: Twists whose largest component lies outside ``2**-MODERATE .. 2**MODERATE`` are
#: rescaled by a power of two first (:func:`_moderate`).
MODERATE = 400


def _moderate(t: FloatArray) -> FloatArray:
    """``t`` with each twist of extreme size scaled by a power of two to about 1.

    The wrench is homogeneous of degree 0 in the twist, and a power of two scales a
    float exactly, so this changes nothing but the intermediate squares and inverse
    speeds, which would underflow or overflow (a twist of ``1e-183`` squares to 0).
    Components more than ``2**1000`` below the largest may round to 0 on the way down:
    a relative change below ``1e-300``. Twists of moderate size are untouched.
    """
    big = np.maximum(np.maximum(np.abs(t[..., 0]), np.abs(t[..., 1])), np.abs(t[..., 2]))
    extreme = (big < 2.0 ** -MODERATE) | (big > 2.0 ** MODERATE)
    if not extreme.any():
        return t
    _, e = np.frexp(np.where(extreme & (big > 0), big, 1.0))
    return np.ldexp(t, -e[..., None])


def _rectangle_wrench(t: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """:func:`rectangle_wrench_from_twist` without validation (the hot path).

    Closed form about a near rotation centre (where the integrand is singular on or
    close to the rectangle); for a far one the closed form cancels catastrophically, but
    the integrand is analytic on the rectangle and a tensor Gauss-Legendre rule is exact
    to rounding (:data:`_GL_POINTS`). Each branch is evaluated on its own twists only.
    """
    t = _moderate(t)
    shape = t.shape[:-1]
    if not shape == np.shape(a) == np.shape(b):  # (broadcast_to costs more than the work
        shape = np.broadcast_shapes(shape, np.shape(a), np.shape(b))  # for a few twists)
        t, a, b = (np.broadcast_to(t, (*shape, 3)), np.broadcast_to(a, shape),
                   np.broadcast_to(b, shape))
    t = t.reshape(-1, 3)
    a_, b_ = np.reshape(a, -1), np.reshape(b, -1)
    vx, vy, om = t[:, 0], t[:, 1], t[:, 2]
    near = np.abs(om) * _NEAR * (a_ + b_) > np.hypot(vx, vy)
    out = np.empty((len(near), 3))
    if near.all():
        out[:] = _near_wrench(vx, vy, om, a_, b_)
    elif not near.any():
        _far_tiers(out, ~near, vx, vy, om, a_, b_)
    else:
        i = np.flatnonzero(near)
        out[i] = _near_wrench(vx[i], vy[i], om[i], a_[i], b_[i])
        _far_tiers(out, ~near, vx, vy, om, a_, b_)
    return out.reshape(*shape, 3)


def _far_tiers(out: FloatArray, far: NDArray[np.bool_], vx: FloatArray, vy: FloatArray,
               om: FloatArray, a: FloatArray, b: FloatArray) -> None:
    """Fill ``out[far]`` with the Gauss-Legendre rule of each centre's tier (:data:`_GL_TIERS`)."""
    speed = np.hypot(vx, vy)
    left = far.copy()
    for distance, points in _GL_TIERS:
        tier = left & (speed >= distance * np.abs(om) * (a + b))
        if tier.any():
            j = np.flatnonzero(tier)
            out[j] = _far_wrench(vx[j], vy[j], om[j], a[j], b[j], points)
            left &= ~tier
    if left.any():
        j = np.flatnonzero(left)
        out[j] = _far_wrench(vx[j], vy[j], om[j], a[j], b[j])


def _near_wrench(vx: FloatArray, vy: FloatArray, om: FloatArray, a: FloatArray,
                 b: FloatArray) -> FloatArray:
    """The closed form about the rotation centre ``c = (-v_y, v_x) / omega`` (flat arrays)."""
    cx, cy = -vy / om, vx / om
    ix, iy, i1 = _rect_integrals(-a - cx, a - cx, -b - cy, b - cy)
    scale = np.sign(om) / (4.0 * a * b)
    return np.stack([-iy * scale, ix * scale, (i1 + cx * ix + cy * iy) * scale], axis=-1)


def _far_wrench(vx: FloatArray, vy: FloatArray, om: FloatArray, a: FloatArray,
                b: FloatArray, points: int = _GL_POINTS) -> FloatArray:
    """The tensor Gauss-Legendre rule of ``points`` per side (flat arrays).

    At the nodes ``(x_i, y_j)`` the velocity is ``(A_j, B_i) = (v_x - omega y_j, v_y +
    omega x_i)``: one inverse speed per node, then weighted sums along each axis.
    """
    gl_x, gl_w2 = _GL_RULES[points]
    px, py = a[:, None] * gl_x, b[:, None] * gl_x  # (k, n)
    va = vx[:, None] - om[:, None] * py  # A_j
    vb = vy[:, None] + om[:, None] * px  # B_i
    inv = 1.0 / np.sqrt(vb[:, :, None] ** 2 + va[:, None, :] ** 2)  # (k, i, j)
    along_i = inv @ gl_w2  # sum over j: (k, i)
    along_j = gl_w2 @ inv  # sum over i: (k, j)
    wb, wa = vb * along_i, va * along_j
    fx = wa @ gl_w2
    fy = wb @ gl_w2
    tau = (px * wb) @ gl_w2 - (py * wa) @ gl_w2
    return np.stack([fx, fy, tau], axis=-1)


def _corner_terms(x: float, y: float) -> tuple[float, float, float]:
    """The antiderivatives ``h_x``, ``h_y``, ``g`` of :func:`_rect_integrals` at one corner."""
    x2, y2 = x * x, y * y
    r = math.sqrt(x2 + y2)
    axy = 0.0 if x == 0 else x2 * math.asinh(y / abs(x))
    ayx = 0.0 if y == 0 else y2 * math.asinh(x / abs(y))
    yr = y * r
    return yr + axy, x * r + ayx, 2.0 * x * yr + x * axy + y * ayx


def rectangle_wrench_scalar(vx: float, vy: float, om: float, a: float,
                            b: float) -> tuple[float, float, float]:
    """:func:`_rectangle_wrench` of one twist, in Python floats (the scalar hot path).

    Parameters
    ----------
    vx, vy, om : float
        A non-zero twist in O.
    a, b : float
        Half-depth and half-width of the rectangle, metres.

    Returns
    -------
    tuple of float
        ``(f_x, f_y, tau)`` with ``mu_g N = 1``: the same closed form as the batched
        kernel near the centre, but always the 10-point rule in the far field (the
        batched kernel takes 6 or 4 points beyond 16 or 64 (a + b)), and sums that may
        be accumulated in another order (as the batched kernel's own differ with the
        batch size): the two agree to about 1e-13 relative.
    """
    if not abs(om) * _NEAR * (a + b) > math.hypot(vx, vy):
        return _far_wrench_scalar(vx, vy, om, a, b)
    cx, cy = -vy / om, vx / om
    x0, x1, y0, y1 = -a - cx, a - cx, -b - cy, b - cy
    t00, t01, t10, t11 = (_corner_terms(x0, y0), _corner_terms(x0, y1),
                          _corner_terms(x1, y0), _corner_terms(x1, y1))
    ix, iy, i1 = (t00[k] - t01[k] - t10[k] + t11[k] for k in range(3))
    ix, iy, i1 = 0.5 * ix, 0.5 * iy, i1 / 6.0
    scale = math.copysign(1.0, om) / (4.0 * a * b)
    return -iy * scale, ix * scale, (i1 + cx * ix + cy * iy) * scale


def _far_wrench_scalar(vx: float, vy: float, om: float, a: float,
                       b: float) -> tuple[float, float, float]:
    """:func:`_far_wrench` of one twist, on arrays of the :data:`_GL_POINTS` nodes."""
    px, py = a * _GL_X, b * _GL_X
    va, vb = vx - om * py, vy + om * px
    inv = 1.0 / np.sqrt(np.add.outer(vb * vb, va * va))  # (i, j)
    wb, wa = vb * (inv @ _GL_W2), va * (_GL_W2 @ inv)
    fx, fy = float(wa @ _GL_W2), float(wb @ _GL_W2)
    return fx, fy, float((px * wb) @ _GL_W2) - float((py * wa) @ _GL_W2)


def _points_wrench(t: FloatArray, pts: FloatArray, wts: FloatArray) -> FloatArray:
    """Quadrature of the limit-surface wrench over weighted points (in O): the hot path.

    A point that does not move under ``t`` (the centre of rotation sits on it)
    contributes nothing. Its friction force may be any force of at most its
    load: all of them dissipate the same power (none), so the wrenches of maximal
    dissipation ``w . t`` form a disc, and the zero force picks its centre (the
    choice that keeps ``w(-t) = -w(t)``). No division is done at such a point, so
    none warns.
    """
    t = _moderate(t)
    vx = t[..., 0, None] - t[..., 2, None] * pts[:, 1]
    vy = t[..., 1, None] + t[..., 2, None] * pts[:, 0]
    speed = np.hypot(vx, vy)
    inv = np.divide(1.0, speed, out=np.zeros_like(speed), where=speed > 0)
    ux = vx * inv
    uy = vy * inv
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

    It answers what every limit surface answers (:class:`~motioncone.LimitSurface`):
    the wrench of a twist, the twist of a wrench, its ``gamma`` (the paper's
    ellipsoid of the same pressure), ``matrix`` (``None``: no ellipsoid), its
    footprint and its frame.

    Parameters
    ----------
    pressure : PressureDistribution, optional
        The support pressure; a uniform rectangle uses the closed form. Give it,
        or ``depth`` and ``width``.
    mu_g : float, optional
        Object-floor friction coefficient (scale only; default 1).
    normal_force : float, optional
        Object weight ``N`` (scale only; default 1).
    depth, width : array_like, optional
        Instead of ``pressure``: a uniform pressure over a ``depth x width``
        rectangle (closed form), batched: arrays broadcast with the
        configurations of a computation. :meth:`uniform_rectangle` builds it.

    Raises
    ------
    ValueError
        If neither or both of ``pressure`` and ``depth``/``width`` are given, or a
        value is out of range.

    Examples
    --------
    >>> ls = ExactLimitSurface(PressureDistribution.uniform_rectangle_of(0.32, 0.48))
    >>> ls.wrench_from_twist([1.0, 0.0, 0.0]).round(12).tolist()
    [1.0, 0.0, 0.0]
    >>> t = ls.twist_from_wrench(ls.wrench_from_twist([0.3, 0.1, 2.0]))
    >>> (t / t[0] * 0.3).round(8).tolist()
    [0.3, 0.1, 2.0]
    """

    pressure: PressureDistribution | None = None
    mu_g: float = 1.0
    normal_force: float = 1.0
    depth: Any = None
    width: Any = None

    def __post_init__(self) -> None:
        sized = (self.depth is not None, self.width is not None)
        if self.pressure is None:
            if not all(sized):
                raise ValueError(
                    "ExactLimitSurface needs a pressure distribution or both depth and "
                    f"width, got pressure=None, depth={self.depth!r}, width={self.width!r}"
                )
            dep = as_float_array("depth", self.depth, lower=0.0, strict=True, meaning="metres")
            wid = as_float_array("width", self.width, lower=0.0, strict=True, meaning="metres")
            object.__setattr__(self, "depth", dep)
            object.__setattr__(self, "width", wid)
        else:
            if not isinstance(self.pressure, PressureDistribution):
                raise ValueError(
                    "pressure must be a PressureDistribution, got "
                    f"{type(self.pressure).__name__}"
                )
            if any(sized):
                raise ValueError(
                    "ExactLimitSurface takes a pressure distribution or depth and width, "
                    f"not both: got depth={self.depth!r}, width={self.width!r}"
                )
        for name in ("mu_g", "normal_force"):
            value = as_float_array(name, getattr(self, name), lower=0.0, strict=True,
                                   meaning="a scale of the surface")
            if value.ndim != 0:
                raise ValueError(f"{name} must be a single number, got shape {value.shape}")
            object.__setattr__(self, name, float(value))

    @classmethod
    def uniform_rectangle(
        cls, depth: ArrayLike, width: ArrayLike, mu_g: float = 1.0, normal_force: float = 1.0
    ) -> ExactLimitSurface:
        """Uniform pressure on ``depth x width`` footprints, batched (closed form).

        Parameters
        ----------
        depth, width : array_like
            Footprint sides, metres, > 0; arrays broadcast with a computation's
            configurations.
        mu_g, normal_force : float, optional
            Floor friction and weight (scale only).

        Returns
        -------
        ExactLimitSurface
            The surface.
        """
        return cls(None, mu_g, normal_force, depth=depth, width=width)

    @property
    def matrix(self) -> None:
        """``None``: the exact surface is no ellipsoid (see :attr:`gamma` for the paper's)."""
        return None

    @property
    def footprint(self) -> tuple[Any, Any]:
        """``(depth, width)`` of the footprint rectangle, metres (the footprint frame's box)."""
        if self.pressure is None:
            return self.depth, self.width
        return self.pressure.depth, self.pressure.width

    @property
    def centre(self) -> FloatArray:
        """Centre of friction in the footprint frame: where the object frame O sits."""
        return np.zeros(2) if self.pressure is None else self.pressure.centre

    @property
    def extent_O(self) -> tuple[Any, Any]:
        """``(depth, width)`` in O, as :func:`~motioncone.compute_curvature_bounds` takes them.

        ``depth`` is twice the distance from the centre of friction to the pushed
        face, ``width`` twice the farthest face end from the centre line of O
        (both the footprint's for a centred load).
        """
        dep, wid = self.footprint
        cx, cy = (float(c) for c in self.centre)
        return dep + 2.0 * cx, wid + 2.0 * abs(cy)

    @property
    def rectangle_sides(self) -> tuple[Any, Any] | None:
        """``(depth, width)`` of the uniform rectangle it is the closed form of, or ``None``.

        The batched rectangle's own sides, or a uniform-rectangle pressure's; ``None``
        for any other distribution (its wrench is a sum over support points).
        """
        if self.pressure is None:
            return self.depth, self.width
        if self.pressure.uniform_rectangle:
            return self.pressure.depth, self.pressure.width
        return None

    @property
    def face_O(self) -> tuple[Any, Any]:
        """The pushed face's ends ``(y_lo, y_hi)`` in O, metres."""
        _, wid = self.footprint
        cy = float(self.centre[1])
        return -0.5 * wid - cy, 0.5 * wid - cy

    @property
    def mean_radius(self) -> Any:
        """Mean distance of the support from the centre of friction, ``1 / gamma``, metres."""
        if self.pressure is None:
            return mean_radius_of_half_sides(0.5 * self.depth, 0.5 * self.width)
        return self.pressure.mean_radius

    @property
    def gamma(self) -> Any:
        """The paper's ``gamma`` of the distribution (its ellipsoid), 1/m.

        ``inf`` for a load concentrated at the centre of friction.
        """
        if self.pressure is not None:
            return self.pressure.gamma
        return 1.0 / self.mean_radius

    def unit_wrench(self, t_O: FloatArray, half_sides: tuple[Any, Any] | None = None) -> FloatArray:
        """Wrench with ``mu_g N = 1``: the batched kernel (no validation).

        Parameters
        ----------
        t_O : numpy.ndarray, shape (..., 3)
            Non-zero twists.
        half_sides : tuple of numpy.ndarray, optional
            For a batched rectangle, its half-sides already shaped to broadcast
            with ``t_O[..., 0]`` (default: ``depth/2``, ``width/2`` as stored).

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            The wrench.
        """
        if self.pressure is None:
            a, b = half_sides if half_sides is not None else (0.5 * self.depth, 0.5 * self.width)
            return _rectangle_wrench(t_O, a, b)
        p = self.pressure
        if p.uniform_rectangle:
            return _rectangle_wrench(t_O, np.asarray(p.depth / 2), np.asarray(p.width / 2))
        return _points_wrench(t_O, p.points_O, p.weights)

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

        Raises
        ------
        ValueError
            ``"t_O must be a non-zero twist, got (0, 0, 0)"`` if a twist is zero,
            for every distribution: the subdifferential of the dissipation at 0 is
            the whole convex set the surface bounds, so no wrench is singled out.

        Notes
        -----
        Where the centre of rotation sits on a support point (a point support,
        or a sample of a quadrature rule) that point contributes no force (see
        ``_points_wrench``). For a single support at the centre of friction the
        surface is the flat disc ``|f| <= mu_g N``, ``tau = 0``: a translation
        gets the full force along it, a pure rotation the disc's centre, 0.
        """
        t = _vec3("t_O", t_O)
        if np.any((t[..., 0] == 0) & (t[..., 1] == 0) & (t[..., 2] == 0)):
            raise ValueError("t_O must be a non-zero twist, got (0, 0, 0)")
        scale = self.mu_g * self.normal_force
        return scale * self.unit_wrench(t)

    def twist_from_wrench(self, w_O: ArrayLike) -> FloatArray:
        """The twist normal to the surface where it meets the direction of ``w``.

        The surface's support function is the dissipation ``D(t) = w(t) . t``,
        convex and homogeneous, with gradient ``w(t)``; the twist of a wrench
        direction ``w`` minimises ``D`` on the plane ``w . t = 1`` (then ``w(t) =
        lambda w``). Solved by Newton's method in the plane, batched, from the
        paper's ellipsoid's twist.

        Parameters
        ----------
        w_O : array_like, shape (..., 3)
            Non-zero wrench directions in O.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            Twists (up to a positive factor: here ``w . t = 1``).

        Raises
        ------
        ValueError
            For a zero wrench.
        """
        w = _vec3("w_O", w_O)
        norm = np.linalg.norm(w, axis=-1)
        if np.any(norm == 0):
            raise ValueError("w_O must be a non-zero wrench, got (0, 0, 0)")
        flat = (w / norm[..., None]).reshape(-1, 3)
        g2 = np.broadcast_to(self.gamma**2, w.shape[:-1]).reshape(-1)
        g2 = np.where(np.isfinite(g2), g2, 1e12)  # the start only: a point load has inf
        t = twist_from_wrench_direction(lambda tt: self.unit_wrench(tt), flat, g2)
        return (t / norm.reshape(-1)[:, None]).reshape(w.shape)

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

        Raises
        ------
        ValueError
            For a load concentrated at the centre of friction (``gamma = inf``), or
            ``samples`` not a whole number >= 3.
        """
        if not np.isfinite(self.gamma):
            raise ValueError(
                "a load concentrated at the centre of friction has no ellipsoid to fit "
                "(gamma = inf: its limit surface is the flat disc |f| <= mu_g N, tau = 0)"
            )
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) \
                or samples < 3:
            raise ValueError(f"samples must be a whole number of twists >= 3 (an ellipsoid "
                             f"has 2 parameters to fit), got {samples!r}")
        rng = np.random.default_rng(seed)
        t = rng.normal(size=(samples, 3))
        size = max(float(np.max(self.footprint)), 1e-300)
        # spread the rotation centres over the object
        t[:, 2] /= max(float(self.mean_radius), 1e-3 * size)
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


def _vec3(name: str, value: ArrayLike) -> FloatArray:
    arr = as_float_array(name, value)
    if arr.ndim == 0 or arr.shape[-1] != 3:
        raise ValueError(f"{name} must have shape (..., 3), got shape {arr.shape}")
    return arr


def twist_from_wrench_direction(
    unit_wrench: Any, w_dir: FloatArray, gamma2: FloatArray, *, iterations: int = 30
) -> FloatArray:
    """Twists ``t`` with ``w(t)`` along unit wrench directions: the batched kernel.

    Minimises the dissipation ``D(t) = w(t) . t`` on the plane ``w_dir . t = 1`` by
    Newton's method in the plane's coordinates (finite-difference Hessian of ``D``,
    whose gradient is ``w(t)``), from the ellipsoid's twist ``diag(1, 1, gamma^2)
    w_dir``; steps are limited to the size of ``t``.

    Parameters
    ----------
    unit_wrench : callable
        ``unit_wrench(t)`` for twists of shape (k, 3): the surface's wrench.
    w_dir : numpy.ndarray, shape (k, 3)
        Unit wrench directions.
    gamma2 : numpy.ndarray, shape (k,)
        ``gamma^2`` of the starting ellipsoid.
    iterations : int, optional
        Newton iterations at most (default 30; quadratic convergence needs few).

    Returns
    -------
    numpy.ndarray, shape (k, 3)
        The twists, scaled so that ``w_dir . t = 1``. Once every row reaches ``|grad| <=
        1e-11`` (which bounds a twist's error only by 1e-11 over the dissipation's
        curvature, small where the surface is nearly flat) one Newton step more is taken,
        kept in each row where it lowers the gradient (on a 10:1 rectangle it takes the
        direction from up to 5e-8 to about 1e-13 off). Rows where Newton's method does
        not reach it (kinks and flat pieces of the surface) are solved by a
        derivative-free minimisation of the convex dissipation (to about 3e-8).
    """
    k = w_dir.shape[0]
    e = np.where(np.abs(w_dir[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    u1 = np.cross(w_dir, e)
    u1 /= np.linalg.norm(u1, axis=1, keepdims=True)
    u2 = np.cross(w_dir, u1)
    basis = np.stack([u1, u2], axis=-1)  # (k, 3, 2): the plane's directions
    guess = np.stack([w_dir[:, 0], w_dir[:, 1], gamma2 * w_dir[:, 2]], axis=-1)
    guess /= np.einsum("ki,ki->k", guess, w_dir)[:, None]
    z = np.einsum("kij,ki->kj", basis, guess - w_dir)
    converged = np.zeros(k, dtype=bool)
    for _ in range(iterations):
        t = w_dir + np.einsum("kij,kj->ki", basis, z)
        grad = np.einsum("kij,ki->kj", basis, unit_wrench(t))
        gnorm = np.linalg.norm(grad, axis=1)
        converged = gnorm <= 1e-11
        done = bool(converged.all())
        h = 1e-6 * np.linalg.norm(t, axis=1)
        hess = np.empty((k, 2, 2))
        for j in range(2):
            dp = unit_wrench(t + h[:, None] * basis[..., j])
            dm = unit_wrench(t - h[:, None] * basis[..., j])
            hess[:, :, j] = np.einsum("kij,ki->kj", basis, dp - dm) / (2 * h[:, None])
        hess = 0.5 * (hess + hess.transpose(0, 2, 1)) + 1e-12 * np.eye(2)
        step = np.linalg.solve(hess, grad[..., None])[..., 0]
        limit = np.linalg.norm(t, axis=1, keepdims=True)
        size = np.linalg.norm(step, axis=1, keepdims=True)
        moved = z - np.where(size > limit, step * limit / np.maximum(size, 1e-300), step)
        if not done:
            z = moved
            continue
        # one more step: |grad| <= 1e-11 bounds the error only by 1e-11 over the curvature,
        # loose where the surface is nearly flat; kept where it lowers the gradient (at a
        # vertex of a faceted surface the Hessian is near-singular and the step is noise)
        after = np.einsum("kij,ki->kj", basis, unit_wrench(w_dir + np.einsum(
            "kij,kj->ki", basis, moved)))
        better = np.linalg.norm(after, axis=1) <= gnorm
        z = np.where(better[:, None], moved, z)
        break
    for i in np.flatnonzero(~converged):  # rare: a kink or a flat piece of the surface
        z[i] = _minimise_dissipation(unit_wrench, w_dir[i], basis[i], z[i])
    return w_dir + np.einsum("kij,kj->ki", basis, z)


#: Relative accuracy, in the plane's coordinates, of the derivative-free fallback of
#: :func:`twist_from_wrench_direction` where Newton's method does not converge.
FALLBACK_XATOL = 1e-12


def _minimise_dissipation(
    unit_wrench: Any, w_dir: FloatArray, basis: FloatArray, z0: FloatArray
) -> FloatArray:
    """Minimise ``D(t) = w(t) . t`` on ``w_dir . t = 1`` without derivatives (one row).

    Where the surface has a kink (a twist that rotates about a support point: its force
    is set-valued) or a flat piece (point supports), Newton's finite-difference Hessian
    is singular; ``D`` is still convex, and any minimiser is a twist normal to the
    surface at ``w_dir`` (an element of the normal cone).
    """
    from scipy.optimize import minimize

    def dissipation(z: FloatArray) -> float:
        t = w_dir + basis @ z
        return float(unit_wrench(t[None, :])[0] @ t)

    start = np.where(np.isfinite(z0), z0, 0.0)
    size = 1.0 + float(np.abs(start).max())
    res = minimize(dissipation, start, method="Nelder-Mead",
                   options=dict(xatol=FALLBACK_XATOL * size, fatol=1e-15, maxiter=4000))
    return np.asarray(res.x, dtype=float)
