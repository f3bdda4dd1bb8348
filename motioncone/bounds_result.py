"""The result of the curvature bounds and its regimes: what every bounds path returns.

:class:`CurvatureBounds` (the interval, whether it is feasible, what sets each bound, the
regime), the names of the regimes (:data:`REGIMES`) and of the limits (:data:`LIMITS`),
and the one rule that names a regime from what sets the bounds (:func:`regime_codes`,
and :func:`regime_code` for one configuration); the ellipsoid's cut, the exact search,
the scalar paths, the robust and the unknown-load bounds all use it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import FloatArray, as_float_array, broadcast_named, scalar_or_array

__all__ = ["LIMITS", "REGIMES", "CurvatureBounds", "bounds_result", "regime_code",
           "regime_codes"]

#: Values of :attr:`CurvatureBounds.regime`.
REGIMES = (
    "closed_form",
    "contact_limited",
    "single_curvature",
    "unbounded",
    "infeasible",
    "unchecked",
)

#: Values of :attr:`CurvatureBounds.k_min_limit` and ``k_max_limit``.
LIMITS = ("friction_edge", "contact_end", "none")

_REGIME_NAMES = np.array(REGIMES)
_LIMIT_NAMES = np.array(LIMITS)
#: Codes into :data:`REGIMES` (the order of its names).
REGIME_CLOSED, REGIME_CONTACT, REGIME_SINGLE, REGIME_UNBOUNDED, REGIME_INFEASIBLE, \
    REGIME_UNCHECKED = range(6)
#: Codes into :data:`LIMITS`, from the most to the least restrictive.
LIMIT_FRICTION, LIMIT_END, LIMIT_NONE = range(3)
#: The limit each facet value of a search over the command angle sets, indexed as the rows
#: of :func:`~motioncone.wrench_cone.face_facets` (two friction edges, two contact ends)
#: followed by ``f_x >= 0`` (a friction edge: the pushing force's own side).
FACET_LIMIT = (LIMIT_FRICTION, LIMIT_FRICTION, LIMIT_END, LIMIT_END, LIMIT_FRICTION)

@dataclass(frozen=True)
class CurvatureBounds:
    """Curvature interval of stable pushing, for one or many configurations.

    Every field has the broadcast shape of the inputs (NumPy scalars for
    scalar inputs).

    Parameters
    ----------
    k_min, k_max : numpy.ndarray
        Bounds on ``k = omega / v`` in 1/m (the paper's ``k''`` and ``k'``).
        The stable commands are ``k_min v <= omega <= k_max v`` with ``v >= 0``.
        ``-inf`` / ``+inf``: unbounded on that side (the robot may turn as
        sharply as it likes, in place included). ``k_min == k_max``: exactly
        one curvature sticks. NaN (both): no motion sticks.
    feasible : numpy.ndarray of bool
        True iff some forward motion (or turn in place) keeps the contact stuck.
    regime_code : numpy.ndarray of int8
        Index into :data:`REGIMES`; the property ``regime`` gives the names:

        * ``"closed_form"`` -- both bounds are set by friction-cone edges: they
          equal the paper's ``k'`` and ``k''``;
        * ``"contact_limited"`` -- at least one bound is set by an end of the
          contact segment: the contact is too short for the closed form and the
          bounds lie strictly inside it;
        * ``"single_curvature"`` -- ``k_min == k_max`` (a point contact within
          reach of the friction cone);
        * ``"unbounded"`` -- one bound is infinite (``mu |y_o| >= d_ro``);
        * ``"infeasible"`` -- no motion sticks;
        * ``"unchecked"`` -- no geometry was given: the bounds come from the
          friction cone alone (the paper's closed form); the contact length and
          the limit surface were not checked.
    k_min_limit_code, k_max_limit_code : numpy.ndarray of int8
        Index into :data:`LIMITS` of the constraint that sets each bound; the
        properties ``k_min_limit`` and ``k_max_limit`` give the names
        (``"none"`` for an infinite or infeasible bound).
    contact_checked : numpy.ndarray of bool
        Whether the contact segment and limit surface entered the computation.
    closed_form_half_span : numpy.ndarray
        ``l*`` in metres: the paper's closed form is exact iff the contact
        covers ``[-l*, l*]`` (and ``mu |y_o| < d_ro``). NaN when unchecked.
    limit_surface_model : str
        Which model of the object's sliding produced the bounds (keyword-only):
        ``"ellipsoid"`` (the paper's, default), ``"exact"`` (an exact limit
        surface), ``"any_load"`` (every load distribution,
        :mod:`motioncone.loads`), or ``"none"`` (no geometry: the friction cone
        alone).
    """

    k_min: Any
    k_max: Any
    feasible: Any
    regime_code: Any
    k_min_limit_code: Any
    k_max_limit_code: Any
    contact_checked: Any
    closed_form_half_span: Any
    limit_surface_model: str = field(default="ellipsoid", kw_only=True)

    @property
    def regime(self) -> Any:
        """Regime name(s), from :data:`REGIMES` (see the class docstring)."""
        return scalar_or_array(_REGIME_NAMES[np.asarray(self.regime_code)])

    @property
    def k_min_limit(self) -> Any:
        """Constraint setting ``k_min``, from :data:`LIMITS`."""
        return scalar_or_array(_LIMIT_NAMES[np.asarray(self.k_min_limit_code)])

    @property
    def k_max_limit(self) -> Any:
        """Constraint setting ``k_max``, from :data:`LIMITS`."""
        return scalar_or_array(_LIMIT_NAMES[np.asarray(self.k_max_limit_code)])

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the configurations."""
        return tuple(np.shape(self.k_min))

    def shrunk(self, margin: float) -> tuple[FloatArray, FloatArray]:
        """The bounds moved inwards by ``margin``, a fraction of the interval's half-width.

        Parameters
        ----------
        margin : float
            In ``[0, 1)``: 0 keeps the bounds, 0.1 gives up a tenth of the
            half-width on each side. A side next to an infinite bound has no
            half-width: there the finite bound moves by ``margin |k|``.

        Returns
        -------
        k_min, k_max : numpy.ndarray
            The shrunk bounds (NaN where infeasible, infinite bounds kept).

        Raises
        ------
        ValueError
            For a margin outside ``[0, 1)``.

        Examples
        --------
        >>> from motioncone import compute_curvature_bounds
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> [round(float(k), 4) for k in b.shrunk(0.1)]
        [-0.2727, 0.2727]
        """
        m = float(as_float_array("margin", margin, lower=0.0, meaning="a fraction in [0, 1)"))
        if m >= 1.0:
            raise ValueError(f"margin must be a fraction in [0, 1), got {margin!r}")
        lo, hi = np.asarray(self.k_min, dtype=float), np.asarray(self.k_max, dtype=float)
        finite = np.isfinite(lo) & np.isfinite(hi)
        with np.errstate(invalid="ignore"):
            half = np.where(finite, 0.5 * (hi - lo), 0.0)
            lo_s = np.where(finite, lo + m * half,
                            np.where(np.isfinite(lo), lo + m * np.abs(lo), lo))
            hi_s = np.where(finite, hi - m * half,
                            np.where(np.isfinite(hi), hi - m * np.abs(hi), hi))
        return lo_s, hi_s

    def project(
        self, v: ArrayLike, omega: ArrayLike, *, margin: float = 0.0
    ) -> tuple[FloatArray, FloatArray]:
        """The nearest stable commands at the same forward speed: clip the curvature.

        ``v' = max(v, 0)`` and ``omega' = clip(omega, k_min' v', k_max' v')`` with the
        bounds shrunk by ``margin`` (:meth:`shrunk`); at ``v' = 0`` a turn in place is
        kept only on a side whose bound is infinite (else ``omega' = 0``); where no
        motion sticks the command is ``(0, 0)``; with no margin a forward command that
        :meth:`admits` accepts is kept as it is. For a planner whose solver holds the
        constraint active: the projected command is admitted (:meth:`admits`).

        Parameters
        ----------
        v, omega : array_like
            Commands (m/s, rad/s); broadcast with the bounds.
        margin : float, optional
            Fraction of the half-width given up on each side (default 0).

        Returns
        -------
        v, omega : numpy.ndarray
            The projected commands.

        Examples
        --------
        >>> from motioncone import compute_curvature_bounds
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> [round(float(x), 4) for x in b.project(0.1, 0.05)]
        [0.1, 0.0303]
        """
        v_ = as_float_array("v", v, meaning="m/s")
        w_ = as_float_array("omega", omega, meaning="rad/s")
        lo, hi = self.shrunk(margin)
        feasible = np.asarray(self.feasible)
        # only turns in place stick where both bounds are the same infinity: keep the
        # command's turn on that side
        ccw_only, cw_only = np.isposinf(lo), np.isneginf(hi)
        v_out = np.where(ccw_only | cw_only, 0.0, np.maximum(v_, 0.0))
        w_ = np.where(ccw_only, np.maximum(w_, 0.0), np.where(cw_only, np.minimum(w_, 0.0), w_))
        with np.errstate(invalid="ignore"):
            w_hi = np.where(np.isinf(hi), np.inf, hi * v_out)  # +inf, or -inf with v' = 0
            w_lo = np.where(np.isinf(lo), -np.inf, lo * v_out)
            w_out = np.minimum(np.maximum(w_, w_lo), w_hi)
        at_rest = v_out == 0
        spin_ok = np.where(w_out > 0, np.isposinf(hi), np.where(w_out < 0, np.isneginf(lo), True))
        w_out = np.where(at_rest & ~spin_ok, 0.0, w_out)
        w_out = np.where(np.isfinite(w_out), w_out, 0.0)  # an empty side at rest: stand still
        v_out = np.where(feasible, v_out, 0.0)
        w_out = np.where(feasible, w_out, 0.0)
        if margin == 0:  # a command admitted (within its slack) moving forward is kept
            w_in = np.asarray(omega, dtype=float)
            keep = self.admits(v_, w_in) & (v_ > 0)
            v_out, w_out = np.where(keep, v_, v_out), np.where(keep, w_in, w_out)
        v_out, w_out = np.broadcast_arrays(v_out, w_out)
        return np.array(v_out), np.array(w_out)

    def admits(self, v: ArrayLike, omega: ArrayLike, *, rtol: float = 1e-12) -> NDArray[np.bool_]:
        """Whether robot commands ``(v, omega)`` keep the contact stuck.

        Parameters
        ----------
        v, omega : array_like
            Forward speed (m/s) and yaw rate (rad/s); broadcast with the bounds.
        rtol : float, optional
            Relative slack on the inequalities, default 1e-12.

        Returns
        -------
        numpy.ndarray of bool
            ``v >= 0 and k_min v <= omega <= k_max v`` (with infinite bounds
            read as no bound); False wherever ``feasible`` is False.

        Examples
        --------
        >>> from motioncone import compute_curvature_bounds
        >>> b = compute_curvature_bounds(0.2, 0.66)
        >>> b.admits(0.1, [0.0, 0.02, 0.05]).tolist()
        [True, True, False]
        """
        v_ = as_float_array("v", v, meaning="m/s")
        w_ = as_float_array("omega", omega, meaning="rad/s")
        rtol_ = as_float_array("rtol", rtol, lower=0.0, upper=1.0, meaning="a relative slack")
        if rtol_.ndim != 0:
            raise ValueError(f"rtol must be a single number, got shape {rtol_.shape}")
        rtol = float(rtol_)
        k_lo, k_hi = np.asarray(self.k_min), np.asarray(self.k_max)
        broadcast_named(v=v_, omega=w_, bounds=k_lo)  # names every shape if they clash
        tol = rtol * (np.abs(v_) + np.abs(w_))
        v_ = np.where((v_ < 0) & (v_ >= -tol), 0.0, v_)  # a hair backwards is at rest
        moving = v_ > 0
        with np.errstate(invalid="ignore", over="ignore"):
            # v > 0: k_min v <= omega <= k_max v (an infinite bound is no bound on its side,
            # and the other infinity admits nothing); never inf * 0
            lim_hi = np.where(np.isfinite(k_hi), k_hi * v_, np.where(k_hi > 0, np.inf, -np.inf))
            lim_lo = np.where(np.isfinite(k_lo), k_lo * v_, np.where(k_lo > 0, np.inf, -np.inf))
            slack_hi = rtol * (np.abs(w_) + np.abs(np.where(np.isfinite(lim_hi), lim_hi, 0.0)))
            slack_lo = rtol * (np.abs(w_) + np.abs(np.where(np.isfinite(lim_lo), lim_lo, 0.0)))
            forward = (w_ <= lim_hi + slack_hi) & (w_ >= lim_lo - slack_lo)
        # v == 0: a turn in place needs the infinite bound on its side; rest always sticks
        spin = np.where(w_ > 0, np.isposinf(k_hi), np.where(w_ < 0, np.isneginf(k_lo), True))
        ok = np.where(moving, forward, (v_ == 0) & spin) & np.asarray(self.feasible)
        return np.asarray(ok)


#: Regime set by the more restrictive of the two limits, indexed by that limit's code:
#: :data:`LIMITS` is ordered from the most to the least restrictive, so the worse of two
#: limits is the larger code -- both friction edges: the closed form; a contact end on
#: either side: contact limited; no limit on a side: unbounded.
_REGIME_OF_WORST_LIMIT = np.array([REGIME_CLOSED, REGIME_CONTACT, REGIME_UNBOUNDED], dtype=np.int8)


def regime_codes(
    lim_min: NDArray[np.int8], lim_max: NDArray[np.int8], k_min: FloatArray,
    k_max: FloatArray, feasible: NDArray[np.bool_],
) -> NDArray[np.int8]:
    """Regime code of each configuration, from what sets each bound: the kernel.

    The one home of the rule (the robust bounds use it too): infeasible where no motion
    sticks; a single curvature where ``k_min == k_max``; else unbounded where a side has
    no limit, contact limited where a contact end sets a side, the closed form where
    friction edges set both (:data:`_REGIME_OF_WORST_LIMIT`).

    Parameters
    ----------
    lim_min, lim_max : numpy.ndarray of int8
        Codes into :data:`LIMITS` of what sets each bound.
    k_min, k_max : numpy.ndarray
        The bounds.
    feasible : numpy.ndarray of bool
        Whether some motion sticks.

    Returns
    -------
    numpy.ndarray of int8
        Codes into :data:`REGIMES`.
    """
    worst = np.maximum(lim_min, lim_max)
    regime = np.array(np.take(_REGIME_OF_WORST_LIMIT, worst))  # fresh, also for 0-d input
    regime[k_min == k_max] = REGIME_SINGLE
    regime[~feasible] = REGIME_INFEASIBLE
    return regime


def regime_code(k_min: float, k_max: float, feasible: bool, lim_min: int, lim_max: int) -> int:
    """:func:`regime_codes` of one configuration, in Python scalars (the same rule and table).

    Examples
    --------
    >>> REGIMES[regime_code(-0.3, 0.3, True, LIMIT_FRICTION, LIMIT_END)]
    'contact_limited'
    """
    if not feasible:
        return REGIME_INFEASIBLE
    if k_min == k_max:
        return REGIME_SINGLE
    return int(_REGIME_OF_WORST_LIMIT[max(lim_min, lim_max)])


def bounds_result(
    k_min: Any, k_max: Any, feasible: Any, regime: Any, lim_min: Any, lim_max: Any,
    checked: Any, half_span: Any,
) -> CurvatureBounds:
    """A :class:`CurvatureBounds` with NumPy scalars for 0-d fields."""
    fields = (k_min, k_max, feasible, regime, lim_min, lim_max, checked, half_span)
    return CurvatureBounds(*(scalar_or_array(np.asarray(v)) for v in fields))


def fit_shape(x: Any, shape: tuple[int, ...]) -> Any:
    """``x`` broadcast to ``shape`` (itself when it already has it: broadcast_to is slow)."""
    return x if getattr(x, "shape", None) == shape else np.broadcast_to(x, shape)
