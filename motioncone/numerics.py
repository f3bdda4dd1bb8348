"""Bracketed root finding: the library's one kernel, batched and on floats.

:func:`bracket_root` is Chandrupatla's method (inverse quadratic interpolation where
the three last points allow it, else bisection) vectorised over a batch of brackets:
the exact-limit-surface bounds (:mod:`motioncone.exact_bounds`) and the simulator's exact
contact modes use it; :func:`bracket_root_scalar` is the same steps on Python floats
for one configuration (the bounds' scalar path). :func:`bisect_last_true` bisects a
yes/no question (the steady-turn bounds: does the contact stick at ``k``?), where no
function value exists to interpolate.

Why hand-written, and not ``scipy.optimize.elementwise.find_root`` (scipy >= 1.15,
also Chandrupatla's method): ``benchmarks/bench_root_finding.py`` measures both on the
bounds' own workload (the exact surface's facet margin along the command angle,
bracketed from the ellipsoid's bounds, tolerance 1e-13 rad). On this machine (scipy
1.17.1, 2 shared cores) the hand-written kernel took 0.68-0.74 of scipy's time on a
batch (6737 edges of 4096 configurations: 266-279 ms against 377-393 ms) and 0.04 on
one configuration (385-411 us on floats against 9.7-10.4 ms; scipy's per-call
overhead on 0-d arrays). Both margins are kept. Besides, ``find_root`` stops where
``f == 0`` exactly, while the bounds need the stable end of a bracket narrower than
the tolerance (an edge is the last angle that sticks): on a margin that is exactly 0
at points inside the stable set its roots differed from the edges by up to 3e-9 rad.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._checks import FloatArray

__all__ = ["MAX_STEPS", "bisect_last_true", "bracket_root", "bracket_root_scalar"]

#: Steps of the bracketing root search at most (it needs about eight from the
#: ellipsoid's bracket in the bounds). Each step interpolates where Chandrupatla's
#: condition allows it and bisects otherwise.
MAX_STEPS = 100


def bracket_root(fun: Any, inner: FloatArray, outer: FloatArray, f_in: FloatArray,
                 f_out: FloatArray, tol: float,
                 max_steps: int = MAX_STEPS) -> tuple[FloatArray, FloatArray]:
    """Roots of ``fun(x, idx)`` (elements ``idx``) in brackets ``f(inner) >= 0 > f(outer)``.

    A batched kernel (the exact-surface bounds and the simulator's exact modes use it);
    :func:`bracket_root_scalar` is the same method on Python floats.

    Chandrupatla's method (inverse quadratic interpolation where the three points allow
    it, else bisection; steps no smaller than a tenth of the target), vectorised over
    the elements whose bracket is still wider than ``tol`` (only those are evaluated).
    Returns the final ``(inner, outer)``: ``inner`` keeps ``f >= 0``.

    Parameters
    ----------
    fun : callable
        ``fun(x, idx) -> f``: the function at points ``x`` (k,) of the elements ``idx``
        (k,) (indices into the batch).
    inner, outer : numpy.ndarray, shape (n,)
        The brackets' ends, ``f(inner) >= 0 > f(outer)`` (either order on the line).
    f_in, f_out : numpy.ndarray, shape (n,)
        ``f`` there.
    tol : float
        Width of the final brackets.
    max_steps : int, optional
        Steps at most (default :data:`MAX_STEPS`).

    Returns
    -------
    inner, outer : numpy.ndarray, shape (n,)
        The final brackets, ``inner`` on the side where ``f >= 0``.

    Examples
    --------
    >>> r = np.array([0.3, 1.5, 2.0])
    >>> lo, hi = bracket_root(lambda x, i: r[i] - x, np.zeros(3), np.full(3, 4.0), r,
    ...                       r - 4.0, 1e-12)
    >>> bool(np.all(np.abs(lo - r) <= 1e-12)), bool(np.all(r - lo >= 0))
    (True, True)
    """
    a, b, fa, fb = inner.copy(), outer.copy(), f_in.copy(), f_out.copy()  # a: the latest
    c, fc = b.copy(), fb.copy()
    t = np.full(a.shape, 0.5)
    live = np.flatnonzero(np.abs(b - a) > tol)
    for _ in range(max_steps if live.size else 0):
        a_, b_, c_, fa_, fb_, fc_ = a[live], b[live], c[live], fa[live], fb[live], fc[live]
        x = a_ + t[live] * (b_ - a_)
        fx = fun(x, live)
        same = (fx >= 0) == (fa_ >= 0)
        c_, fc_ = np.where(same, a_, b_), np.where(same, fa_, fb_)
        b_, fb_ = np.where(same, b_, a_), np.where(same, fb_, fa_)
        a_, fa_ = x, fx
        a[live], b[live], c[live], fa[live], fb[live], fc[live] = a_, b_, c_, fa_, fb_, fc_
        width = np.abs(b_ - a_)
        keep = width > tol
        live, a_, b_, c_, fa_, fb_, fc_, width = (v[keep] for v in (live, a_, b_, c_, fa_, fb_,
                                                                   fc_, width))
        if not live.size:
            break
        with np.errstate(invalid="ignore", divide="ignore"):
            xi = (a_ - b_) / (c_ - b_)
            phi = (fa_ - fb_) / (fc_ - fb_)
            iqi = (phi * phi < xi) & ((1.0 - phi) ** 2 < 1.0 - xi)
            step = (fa_ / (fb_ - fa_) * fc_ / (fb_ - fc_)
                    + (c_ - a_) / (b_ - a_) * fa_ / (fc_ - fa_) * fb_ / (fc_ - fb_))
        lim = np.minimum(0.1 * tol / width, 0.5)
        t[live] = np.clip(np.where(iqi, step, 0.5), lim, 1.0 - lim)
    a_stable = fa >= 0
    return np.where(a_stable, a, b), np.where(a_stable, b, a)


def bracket_root_scalar(fun: Any, a: float, b: float, fa: float, fb: float, tol: float,
                        max_steps: int = MAX_STEPS) -> tuple[float, float]:
    """:func:`bracket_root` of one element, in Python floats: ``(inner, outer)``.

    ``fun(x) -> f`` of a float; ``f(a) >= 0 > f(b)``. The same steps as the batched
    kernel, without NumPy's per-call overhead (the bounds' scalar path).

    Examples
    --------
    >>> lo, hi = bracket_root_scalar(lambda x: 2.0 - x * x, 0.0, 2.0, 2.0, -2.0, 1e-14)
    >>> abs(lo - 2 ** 0.5) <= 1e-14, lo * lo <= 2.0
    (True, True)
    """
    c, fc, t = b, fb, 0.5
    for _ in range(max_steps if abs(b - a) > tol else 0):
        x = a + t * (b - a)
        fx = fun(x)
        if (fx >= 0) == (fa >= 0):
            c, fc = a, fa
        else:
            c, fc, b, fb = b, fb, a, fa
        a, fa = x, fx
        width = abs(b - a)
        if not width > tol:
            break
        try:
            xi, phi = (a - b) / (c - b), (fa - fb) / (fc - fb)
            iqi = phi * phi < xi and (1.0 - phi) ** 2 < 1.0 - xi
            step = (fa / (fb - fa) * fc / (fb - fc)
                    + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb)) if iqi else 0.5
        except ZeroDivisionError:  # the batched kernel's inf/nan: no interpolation
            step = 0.5
        lim = min(0.1 * tol / width, 0.5)
        t = min(max(step, lim), 1.0 - lim)
    return (a, b) if fa >= 0 else (b, a)


def bisect_last_true(predicate: Any, inner: float, outer: float, tol: float) -> float:
    """The last point where a yes/no ``predicate`` holds, between ``inner`` and ``outer``.

    Bisection of ``[inner, outer]`` (``predicate(inner)`` true, ``predicate(outer)``
    false, either order) until it is at most ``tol`` wide; returns the end where the
    predicate holds. For questions without a function value to interpolate.

    Examples
    --------
    >>> round(bisect_last_true(lambda x: x * x <= 2.0, 0.0, 2.0, 1e-9), 6)
    1.414214
    """
    lo, hi = inner, outer
    while abs(hi - lo) > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if predicate(mid) else (lo, mid)
    return lo
