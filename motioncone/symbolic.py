"""Symbolic derivation of the curvature bounds with sympy.

The derivation mirrors the numeric modules step by step, with symbols instead
of numbers, so a reader can put the two side by side:

1. friction-cone edges ``(cos, +-sin)`` (:mod:`motioncone.friction_cone`);
2. edge wrenches through the contact Jacobian at ``(-depth/2, y_i)``
   (:mod:`motioncone.contact`, :mod:`motioncone.wrench_cone`);
3. twist rays through the ellipsoidal limit surface ``H``
   (:mod:`motioncone.limit_surface`);
4. motion-cone facets as cross products of the rays that span them
   (friction-left: ``u_1^L x u_2^L``; friction-right; contact end ``i``:
   ``u_i^L x u_i^R``);
5. the cone's edges on the nonholonomic plane ``n = (0, 1, -d_ro)``:
   ``facet x n`` (the paper's ``v'`` and ``v''``);
6. the robot map ``(v, omega) = (v_x + y_o omega, omega)`` and
   ``k = omega / v``.

The condition under which an edge is a true edge of the cut (the plane meets
the facet *between* its two rays) gives the validity condition of the closed
form, and the contact-end facets give the bounds where it fails: a complete
piecewise closed form (:func:`derive_curvature_bounds`).

Symbols: ``theta_mu``, ``d_ro``, ``y_o``, ``depth``, ``width``, ``gamma``,
``y_1``, ``y_2`` (``y_c`` for a point contact), plus ``mu_g`` and ``N``, which
cancel.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

try:
    import sympy as sp
except ModuleNotFoundError as exc:  # pragma: no cover - the core install has no sympy
    raise ModuleNotFoundError(
        'motioncone.symbolic needs sympy, which the "symbolic" extra installs: '
        'pip install "motioncone[symbolic]"', name=exc.name) from exc

__all__ = [
    "SYMBOLS",
    "SymbolicBounds",
    "derive_curvature_bounds",
    "numeric_piecewise_bounds",
    "paper_formulas",
]

theta_mu = sp.Symbol("theta_mu", positive=True)
d_ro = sp.Symbol("d_ro", positive=True)
y_o = sp.Symbol("y_o", real=True)
depth = sp.Symbol("depth", positive=True)
width = sp.Symbol("width", positive=True)
gamma = sp.Symbol("gamma", positive=True)
y_1 = sp.Symbol("y_1", real=True)
y_2 = sp.Symbol("y_2", real=True)
y_c = sp.Symbol("y_c", real=True)
mu_g = sp.Symbol("mu_g", positive=True)
N = sp.Symbol("N", positive=True)

#: The symbols of the derivation, by name.
SYMBOLS: dict[str, sp.Symbol] = {
    s.name: s for s in (theta_mu, d_ro, y_o, depth, width, gamma, y_1, y_2, y_c, mu_g, N)
}


def paper_formulas() -> tuple[sp.Expr, sp.Expr]:
    """The paper's printed ``(k'', k')`` as sympy expressions.

    Returns
    -------
    k_min, k_max : sympy.Expr
        ``sin/(y_o sin - d_ro cos)`` and ``sin/(y_o sin + d_ro cos)``.

    Examples
    --------
    >>> k_min, k_max = paper_formulas()
    >>> k_max
    sin(theta_mu)/(d_ro*cos(theta_mu) + y_o*sin(theta_mu))
    """
    s, c = sp.sin(theta_mu), sp.cos(theta_mu)
    return s / (y_o * s - d_ro * c), s / (y_o * s + d_ro * c)


def _jacobian(x: sp.Expr, y: sp.Expr) -> sp.Matrix:
    """Contact Jacobian for the face normal (1, 0): wrench = J (f_n, f_t)."""
    return sp.Matrix([[1, 0], [0, 1], [-y, x]])


def _curvature(t: sp.Matrix) -> sp.Expr:
    """K = omega / v of the robot command that produces twist t (on the plane)."""
    v = t[0] + y_o * t[2]
    return sp.simplify(sp.expand_trig(sp.cancel(t[2] / v)))


def _cut_parameter(u_a: sp.Matrix, u_b: sp.Matrix, n: sp.Matrix) -> sp.Expr:
    """S with n . (u_a + s (u_b - u_a)) = 0: where the plane meets the facet segment."""
    return sp.simplify(-(n.dot(u_a)) / n.dot(u_b - u_a))


@dataclass(frozen=True)
class SymbolicBounds:
    """Result of :func:`derive_curvature_bounds`.

    Parameters
    ----------
    contact : {"line", "point"}
        Which contact was derived.
    k_max, k_min : sympy.Expr
        The friction-edge bounds (the paper's ``k'``, ``k''``) for a line
        contact; the single admissible curvature (both equal) for a point
        contact.
    v_prime, v_double_prime : sympy.Matrix
        Edges of the object motion cone on the nonholonomic plane (the paper's
        ``v'`` and ``v''``), up to a positive or negative factor.
    validity : sympy.Boolean
        Condition under which ``k_max``/``k_min`` are the exact bounds.
    half_span : sympy.Expr
        ``l*``: how far the contact must reach on both sides of the centre.
    k_max_piecewise, k_min_piecewise : sympy.Expr
        The complete piecewise bounds (line contact): friction edge where the
        contact reaches ``l*``, contact end otherwise.
    feasible : sympy.Boolean
        Condition for some forward motion to stick.
    contact_end_k : tuple of sympy.Expr
        Curvature limits set by the contact-end facets (``y_1``, ``y_2``).
    steps : dict
        Intermediate objects (edge wrenches, twist rays, facets) by name.
    """

    contact: str
    k_max: sp.Expr
    k_min: sp.Expr
    v_prime: sp.Matrix
    v_double_prime: sp.Matrix
    validity: Any
    half_span: sp.Expr
    k_max_piecewise: sp.Expr
    k_min_piecewise: sp.Expr
    feasible: Any
    contact_end_k: tuple[sp.Expr, ...]
    steps: dict[str, Any] = field(default_factory=dict)

    def lambdify(self, expr: sp.Expr | Any) -> Callable[..., Any]:
        """NumPy function of one of the expressions.

        Parameters
        ----------
        expr : sympy.Expr or sympy.Boolean
            An expression of this result.

        Returns
        -------
        callable
            ``f(theta_mu, d_ro, y_o, depth, gamma, y_1, y_2)`` for a line
            contact or ``f(theta_mu, d_ro, y_o, depth, gamma, y_c)`` for a
            point contact, broadcasting over arrays.
        """
        args = (
            (theta_mu, d_ro, y_o, depth, gamma, y_1, y_2)
            if self.contact == "line"
            else (theta_mu, d_ro, y_o, depth, gamma, y_c)
        )
        return sp.lambdify(args, expr, modules="numpy")


def _point_contact_bounds(
    u: dict[Any, Any], n_plane: Any, fan_left: Any, steps: dict[str, Any]
) -> SymbolicBounds:
    """Steps 4-6 for a point contact: the plane meets the contact's fan in one edge."""
    edge = fan_left.cross(n_plane)
    k_point = _curvature(edge)
    s_cut = _cut_parameter(u[(1, "L")], u[(1, "R")], n_plane)
    # the plane leaves the fan at its L edge (s = 0) and at its R edge (s = 1)
    lo_hi = [sp.solve(sp.Eq(s_cut, end), y_c)[0] for end in (0, 1)]
    half_span = sp.simplify(sp.factor((lo_hi[1] - lo_hi[0]) / 2))
    probe = {theta_mu: 0.3, d_ro: 0.7, depth: 0.3, gamma: 5.0}
    if half_span.subs(probe) < 0:
        half_span = -half_span
    # the robot must not reverse: v has the sign of the object's v_x along the edge
    forward_ratio = sp.simplify((edge[0] + y_o * edge[2]) / edge[0])
    validity = sp.And(sp.Abs(y_c) <= half_span, forward_ratio >= 0)
    steps["fan_normal"] = fan_left
    return SymbolicBounds(
        contact="point",
        k_max=k_point,
        k_min=k_point,
        v_prime=edge,
        v_double_prime=edge,
        validity=validity,
        half_span=half_span,
        k_max_piecewise=sp.Piecewise((k_point, validity), (sp.nan, True)),
        k_min_piecewise=sp.Piecewise((k_point, validity), (sp.nan, True)),
        feasible=validity,
        contact_end_k=(k_point,),
        steps=steps,
    )


def derive_curvature_bounds(contact: Literal["line", "point"] = "line") -> SymbolicBounds:
    """Derive ``k'`` and ``k''`` (and what lies beyond them) symbolically.

    Parameters
    ----------
    contact : {"line", "point"}
        A contact segment ``[y_1, y_2]`` on the face, or a point ``y_c``.

    Returns
    -------
    SymbolicBounds
        The bounds, edges, validity condition and piecewise forms.

    Raises
    ------
    ValueError
        If ``contact`` is neither ``"line"`` nor ``"point"``.

    Examples
    --------
    >>> r = derive_curvature_bounds("line")
    >>> r.k_max
    sin(theta_mu)/(d_ro*cos(theta_mu) + y_o*sin(theta_mu))
    >>> r.half_span
    depth*tan(theta_mu)/2 + tan(theta_mu)/(d_ro*gamma**2)
    >>> derive_curvature_bounds("point").k_max
    -2*gamma**2*y_c/(d_ro*depth*gamma**2 - 2*gamma**2*y_c*y_o + 2)
    """
    if contact not in ("line", "point"):
        raise ValueError(f"contact must be 'line' or 'point', got {contact!r}")
    s, c = sp.sin(theta_mu), sp.cos(theta_mu)
    # 1. friction-cone edges (normal, tangent): L towards +y, R towards -y
    f_left, f_right = sp.Matrix([c, s]), sp.Matrix([c, -s])
    # 2. edge wrenches at the contact ends (-depth/2, y_i)
    ends = (y_1, y_2) if contact == "line" else (y_c, y_c)
    x_c = -depth / 2
    w = {}
    for i, y in zip((1, 2), ends, strict=True):
        jac = _jacobian(x_c, y)
        w[(i, "L")] = jac * f_left
        w[(i, "R")] = jac * f_right
    # 3. twist rays through the ellipsoidal limit surface (mu_g, N cancel below)
    h = sp.diag(1, 1, gamma**2) / (mu_g * N) ** 2
    u = {k: h * v for k, v in w.items()}
    n_plane = sp.Matrix([0, 1, -d_ro])
    steps: dict[str, Any] = {"edge_wrenches": w, "H": h, "twist_rays": u, "plane_normal": n_plane}

    # the reach l* from where the plane meets a point contact's fan at a friction edge
    fan_left = u[(1, "L")].cross(u[(1, "R")])
    if contact == "point":
        return _point_contact_bounds(u, n_plane, fan_left, steps)

    # 4. motion-cone facets (cross products of the rays spanning them)
    facet_left = u[(1, "L")].cross(u[(2, "L")])
    facet_right = u[(1, "R")].cross(u[(2, "R")])
    facet_end1 = u[(1, "L")].cross(u[(1, "R")])
    facet_end2 = u[(2, "L")].cross(u[(2, "R")])
    steps["facets"] = {
        "friction_left": facet_left,
        "friction_right": facet_right,
        "contact_end_1": facet_end1,
        "contact_end_2": facet_end2,
    }
    # 5. edges on the nonholonomic plane
    v_prime = sp.simplify(facet_left.cross(n_plane) * (mu_g * N) ** 4)
    v_dprime = sp.simplify(facet_right.cross(n_plane) * (mu_g * N) ** 4)
    # 6. robot curvature
    k_max = _curvature(v_prime)
    k_min = _curvature(v_dprime)
    k_end1 = _curvature(facet_end1.cross(n_plane))
    k_end2 = _curvature(facet_end2.cross(n_plane))

    # validity: the plane meets facet_left between u_1^L (s=0) and u_2^L (s=1)
    s_left = _cut_parameter(u[(1, "L")], u[(2, "L")], n_plane)
    y1_star = sp.solve(sp.Eq(s_left, 0), y_1)[0]
    s_right = _cut_parameter(u[(1, "R")], u[(2, "R")], n_plane)
    y2_star = sp.solve(sp.Eq(s_right, 1), y_2)[0]
    half_span = sp.simplify(sp.factor(y2_star))
    if sp.simplify(y1_star + half_span) != 0:  # pragma: no cover - symmetry of the mechanics
        raise RuntimeError("the reach of the closed form is not symmetric")
    forward = sp.Abs(y_o) * sp.tan(theta_mu) < d_ro
    validity = sp.And(y_1 <= -half_span, y_2 >= half_span, forward)
    k_max_pw = sp.Piecewise((k_max, y_1 <= -half_span), (k_end1, True))
    k_min_pw = sp.Piecewise((k_min, y_2 >= half_span), (k_end2, True))
    feasible = sp.And(y_1 <= half_span, y_2 >= -half_span, y_1 <= y_2)
    return SymbolicBounds(
        contact="line",
        k_max=k_max,
        k_min=k_min,
        v_prime=v_prime,
        v_double_prime=v_dprime,
        validity=validity,
        half_span=half_span,
        k_max_piecewise=k_max_pw,
        k_min_piecewise=k_min_pw,
        feasible=feasible,
        contact_end_k=(k_end1, k_end2),
        steps=steps,
    )


def numeric_piecewise_bounds(
    result: SymbolicBounds, mu: Any, d_ro_: Any, y_o_: Any, depth_: Any, gamma_: Any,
    y_1_: Any, y_2_: Any,
) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate a line-contact result's piecewise bounds (NaN where infeasible).

    Parameters
    ----------
    result : SymbolicBounds
        From ``derive_curvature_bounds("line")``.
    mu, d_ro_, y_o_, depth_, gamma_, y_1_, y_2_ : array_like
        Numeric values (``mu = tan(theta_mu)``), broadcasting.

    Returns
    -------
    k_min, k_max : numpy.ndarray
        Bounds from the lambdified piecewise expressions.
    """
    th = np.arctan(np.asarray(mu, dtype=float))
    args = (th, d_ro_, y_o_, depth_, gamma_, y_1_, y_2_)
    hi = np.asarray(result.lambdify(result.k_max_piecewise)(*args), dtype=float)
    lo = np.asarray(result.lambdify(result.k_min_piecewise)(*args), dtype=float)
    ok = np.asarray(result.lambdify(result.feasible)(*args), dtype=bool)
    lo, hi, ok = np.broadcast_arrays(lo, hi, ok)
    return np.where(ok, lo, np.nan), np.where(ok, hi, np.nan)
