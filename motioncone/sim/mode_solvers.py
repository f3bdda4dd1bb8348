"""The equations of one contact mode, solved for a batch: ellipsoid or exact limit surface.

A mode with ``m`` force unknowns ``x`` gives the total contact wrench ``w = C x``
(``C``, shape (3, m): the wrench of each unknown) and ``m`` kinematic constraints
``K rel = 0`` on the relative twist ``rel = t_obj - t_rob`` (``K``, shape (m, 3): no
gap rate, no slip at the touching points). The limit surface closes the system:

* :class:`LinearModeSolver`, the ellipsoid: ``t_obj = H w`` with ``H`` diagonal, so
  ``K (H C x - t_rob) = 0`` is an ``m x m`` linear system;
* :class:`ExactModeSolver`, an exact surface ``w = W(t_obj)``: the relative twist
  ranges over the ``(3 - m)``-dimensional null space of ``K`` and ``W(t_rob + rel)``
  must lie in the span of ``C``, solved by root finding (``m = 2``) or through the
  twist of a known wrench direction (``m = 1``,
  :func:`~motioncone.exact_limit_surface.twist_from_wrench_direction`).

Both answer ``solve(cols, cons, t_rob) -> (x, rel, solved)`` for ``k`` rows and
``take(rows)`` for a subset of the batch.
"""

from __future__ import annotations

import numpy as np

from .._checks import FloatArray
from ..exact_limit_surface import twist_from_wrench_direction
from ..limit_surface import LimitSurface
from ..numerics import bracket_root

__all__ = ["PIVOT_SCAN_SPAN", "SINGULAR_RTOL", "ExactModeSolver", "LinearModeSolver"]

#: A mode system ``A x = b`` counts as singular when ``|det A| <= SINGULAR_RTOL * max|A|^m``
#: (the two ends of a line contact merging, a force column along a constraint).
SINGULAR_RTOL = 1e-14
#: The exact one-unknown modes (sliding line, pivot) scan the relative twist out to this
#: many robot-twist sizes (a pivot about a near corner can need a fast relative rotation).
PIVOT_SCAN_SPAN = 1e4
_SCAN_POINTS = 41  # samples of the scan, uniform in asinh(z / |t_rob|)
#: Width, in ``u = asinh(z / |t_rob|)``, of the final bracket of a one-unknown mode's root:
#: a few ulps of ``|u| <= asinh(PIVOT_SCAN_SPAN) ~ 9.9`` (the bisection it replaces ran to
#: the resolution of a double too).
ROOT_TOL = 8e-15

Solved = tuple[FloatArray, FloatArray, np.ndarray]


class LinearModeSolver:
    """Mode equations under the ellipsoid ``H = diag(1, 1, gamma^2)`` (up to scale).

    Parameters
    ----------
    gamma2 : numpy.ndarray, shape (B,)
        ``gamma^2`` of every configuration.
    """

    def __init__(self, gamma2: FloatArray) -> None:
        self.gamma2 = gamma2

    def take(self, rows: np.ndarray) -> LinearModeSolver:
        """The solver of some configurations of the batch."""
        return LinearModeSolver(self.gamma2[rows])

    def solve(self, cols: FloatArray, cons: FloatArray, t_rob: FloatArray,
              rows: np.ndarray) -> Solved:
        """Solve ``cons (H cols x - t_rob) = 0`` for the configurations ``rows``.

        Parameters
        ----------
        cols : numpy.ndarray, shape (k, 3, m)
            Wrench of each force unknown.
        cons : numpy.ndarray, shape (k, m, 3)
            Kinematic constraints on the relative twist.
        t_rob : numpy.ndarray, shape (k, 3)
            The robot's twist at O, in O.
        rows : numpy.ndarray of int, shape (k,)
            Which configurations of the batch.

        Returns
        -------
        x : numpy.ndarray, shape (k, m)
            Force unknowns (NaN where the system is singular).
        rel : numpy.ndarray, shape (k, 3)
            Relative twist ``t_obj - t_rob``.
        solved : numpy.ndarray of bool, shape (k,)
            Whether the system was regular.
        """
        m = cols.shape[2]
        if m == 3:  # all of rel constrained: rel = 0 and w = H^-1 t_rob (conditioned as cols)
            return self._all_constrained(cols, t_rob, rows)
        twist_cols = cols.copy()
        twist_cols[:, 2, :] *= self.gamma2[rows, None]  # H cols, up to the scale of H
        a = cons @ twist_cols  # (k, m, m)
        rhs = cons @ t_rob[:, :, None]  # (k, m, 1)
        size = np.maximum(1.0, np.abs(a).max(axis=(1, 2))) ** m
        solved = np.abs(np.linalg.det(a)) > SINGULAR_RTOL * size
        a[~solved] = np.eye(m)
        x = np.linalg.solve(a, rhs)
        rel = (twist_cols @ x)[..., 0] - t_rob
        x = x[..., 0]
        x[~solved] = np.nan
        return x, rel, solved


    def _all_constrained(self, cols: FloatArray, t_rob: FloatArray, rows: np.ndarray) -> Solved:
        """Decompose the wrench ``H^-1 t_rob`` of the robot's twist in the three columns."""
        w = t_rob.copy()
        w[:, 2] /= self.gamma2[rows]
        size = np.maximum(1.0, np.abs(cols).max(axis=(1, 2))) ** 3
        solved = np.abs(np.linalg.det(cols)) > SINGULAR_RTOL * size
        regular = np.where(solved[:, None, None], cols, np.eye(3))
        x = np.linalg.solve(regular, w[..., None])[..., 0]
        x[~solved] = np.nan
        return x, np.zeros_like(t_rob), solved


class ExactModeSolver:
    """Mode equations under an exact limit surface.

    Parameters
    ----------
    surface : LimitSurface
        The surface (its ``unit_wrench`` kernel).
    gamma2 : numpy.ndarray, shape (B,)
        ``gamma^2`` of the paper's ellipsoid of every configuration (the start of
        the dissipation minimisation).
    half_sides : tuple of numpy.ndarray, shape (B,) each, optional
        For a batched uniform rectangle (``surface.pressure is None``): the
        half-sides of every configuration's footprint.
    """

    def __init__(self, surface: LimitSurface, gamma2: FloatArray,
                 half_sides: tuple[FloatArray, FloatArray] | None = None) -> None:
        self.surface = surface
        self.gamma2 = gamma2
        self.half_sides = half_sides

    def take(self, rows: np.ndarray) -> ExactModeSolver:
        """The solver of some configurations of the batch."""
        sides = None if self.half_sides is None else (self.half_sides[0][rows],
                                                      self.half_sides[1][rows])
        return ExactModeSolver(self.surface, self.gamma2[rows], sides)

    def wrench(self, t: FloatArray, rows: np.ndarray) -> FloatArray:
        """``W(t)`` (``mu_g N = 1``) of twists ``t`` (k, ..., 3) of configurations ``rows``."""
        if self.half_sides is None:
            return self.surface.unit_wrench(t)
        extra = (1,) * (t.ndim - 2)
        a, b = (side[rows].reshape(-1, *extra) for side in self.half_sides)
        return self.surface.unit_wrench(t, (a, b))

    def solve(self, cols: FloatArray, cons: FloatArray, t_rob: FloatArray,
              rows: np.ndarray) -> Solved:
        """Solve the mode for the configurations ``rows`` (as :meth:`LinearModeSolver.solve`).

        ``solved`` is False where the root finding found no root or did not converge.
        """
        m = cols.shape[2]
        if m == 3:  # all of rel constrained: rel = 0, decompose W(t_rob)
            x = np.linalg.solve(cols, self.wrench(t_rob, rows)[..., None])[..., 0]
            return x.astype(float), np.zeros_like(t_rob), np.ones(len(rows), dtype=bool)
        if m == 2:
            return self._one_unknown(cols, cons, t_rob, rows)
        return self._known_direction(cols[..., 0], cons[:, 0], t_rob, rows)

    def _one_unknown(self, cols: FloatArray, cons: FloatArray, t_rob: FloatArray,
                     rows: np.ndarray) -> Solved:
        """Two force unknowns: one unknown ``z`` along the constraints' null space.

        ``rel = z b`` with ``b = cons_0 x cons_1``; ``z`` is the root of
        ``n . W(t_rob + z b)`` with ``n = cols_0 x cols_1``, found by a scan in
        ``asinh(z)`` over ``|z| <= PIVOT_SCAN_SPAN |t_rob|`` and Chandrupatla's method
        in the first bracket (:func:`~motioncone.numerics.bracket_root`).
        """
        k = len(rows)
        line = np.cross(cons[:, 0], cons[:, 1])
        line /= np.linalg.norm(line, axis=1, keepdims=True)
        span_normal = np.cross(cols[..., 0], cols[..., 1])
        scale = np.linalg.norm(t_rob, axis=1)

        def residual(u: FloatArray) -> FloatArray:
            z = scale[:, None] * np.sinh(u)
            w = self.wrench(t_rob[:, None, :] + z[..., None] * line[:, None, :], rows)
            return np.einsum("ki,kji->kj", span_normal, w)

        u = np.linspace(-np.arcsinh(PIVOT_SCAN_SPAN), np.arcsinh(PIVOT_SCAN_SPAN), _SCAN_POINTS)
        r = residual(np.broadcast_to(u, (k, len(u))))
        change = np.signbit(r[:, :-1]) != np.signbit(r[:, 1:])
        solved = change.any(axis=1)
        j = np.argmax(change, axis=1)
        i = np.arange(k)
        orient = np.where(np.signbit(r[i, j]), -1.0, 1.0)  # the residual, >= 0 at u[j]

        def oriented(x: FloatArray, idx: np.ndarray) -> FloatArray:
            z = scale[idx] * np.sinh(x)
            w = self.wrench(t_rob[idx] + z[:, None] * line[idx], rows[idx])
            return orient[idx] * np.einsum("ki,ki->k", span_normal[idx], w)

        lo, hi = bracket_root(oriented, u[j], u[j + 1], orient * r[i, j],
                              orient * r[i, j + 1], ROOT_TOL)
        rel = (scale * np.sinh(0.5 * (lo + hi)))[:, None] * line
        w = self.wrench(t_rob + rel, rows)
        # the coefficients of w in the two columns (normal equations)
        x = np.linalg.solve(np.einsum("kim,kin->kmn", cols, cols),
                            np.einsum("kim,ki->km", cols, w)[..., None])[..., 0]
        return x, rel, solved

    def _known_direction(self, col: FloatArray, con: FloatArray, t_rob: FloatArray,
                         rows: np.ndarray) -> Solved:
        """One force unknown: the wrench direction ``col`` is known.

        The object twist is then ``lambda t*`` with ``t*`` that direction's twist
        (:func:`~motioncone.exact_limit_surface.twist_from_wrench_direction`);
        ``t_rob + rel = lambda t*`` with ``con . rel = 0`` is linear in
        ``(rel, lambda)``, and ``lambda > 0`` is required.
        """
        col_dir = col / np.linalg.norm(col, axis=1, keepdims=True)

        def unit_wrench(t: FloatArray) -> FloatArray:
            return self.wrench(t, rows)

        t_star = twist_from_wrench_direction(unit_wrench, col_dir, self.gamma2[rows])
        converged = np.isfinite(t_star).all(axis=1)
        t_star[~converged] = col_dir[~converged]  # any regular value; the row is not solved
        # two directions spanning the null space of con, then [n1 n2 -t*] (s1, s2, lambda)
        # = -t_rob
        con_dir = con / np.linalg.norm(con, axis=1, keepdims=True)
        e = np.where(np.abs(con_dir[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]),
                     np.array([0.0, 1.0, 0.0]))
        n1 = np.cross(con_dir, e)
        n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
        n2 = np.cross(con_dir, n1)
        sol = np.linalg.solve(np.stack([n1, n2, -t_star], axis=-1), -t_rob[..., None])[..., 0]
        rel = sol[:, :1] * n1 + sol[:, 1:2] * n2
        w = self.wrench(t_star, rows)
        x = (np.einsum("ki,ki->k", w, col) / np.einsum("ki,ki->k", col, col))[:, None]
        return x, rel, converged & (sol[:, 2] > 0)

