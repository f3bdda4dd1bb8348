"""Polyhedral convex cones in R^3: rays <-> facets, membership, plane cuts.

Pure geometry: this module knows nothing of friction or robots. A cone is held
in both of its descriptions at once (a :class:`PolyhedralCone`):

* **V-description** -- extreme ``rays`` and a basis of the ``lines`` it
  contains: ``C = cone(rays) + span(lines)``;
* **H-description** -- inward unit ``facets`` normals and ``equalities``:
  ``C = {x : facets @ x >= 0, equalities @ x == 0}``.

Lower-dimensional cones keep their equalities: a 2-D fan in R^3 (the wrench
cone of a point contact) has one equality and two in-plane facets; a ray has
two equalities and one facet. Dropping the equality would silently turn a
plane into a half-space.

Convex hulls use :class:`scipy.spatial.ConvexHull` on the rays' central
projection; the dual description follows from polar duality,
``C* = {y : y . x >= 0 for all x in C}``, whose rays are the facets of ``C``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linprog
from scipy.spatial import ConvexHull

from ._checks import FloatArray, as_float_array

__all__ = [
    "PolyhedralCone",
    "cone_from_facets",
    "cone_from_rays",
    "dual_cone",
    "intersect_cone_with_plane",
]

#: Default ``tol`` of every function here: the relative size (of a unit generator, a
#: singular value relative to the largest, an angle in radians) below which a geometric
#: decision -- parallel, in the plane, rank deficient, not pointed -- is taken.
DEFAULT_TOL = 1e-9
#: Length below which a generator is a zero vector and dropped: relative to the
#: longest generator, absolute (metres or newtons) when none is longer than 1.
ZERO_TOL = 1e-12


def _empty() -> FloatArray:
    return np.zeros((0, 3))


@dataclass(frozen=True)
class PolyhedralCone:
    """A polyhedral convex cone in R^3, in both descriptions.

    Parameters
    ----------
    rays : numpy.ndarray, shape (m, 3)
        Unit extreme rays (of the cone modulo its lines).
    lines : numpy.ndarray, shape (l, 3)
        Orthonormal basis of the lineality space (lines the cone contains).
    facets : numpy.ndarray, shape (f, 3)
        Inward unit facet normals, within the cone's linear span.
    equalities : numpy.ndarray, shape (e, 3)
        Orthonormal basis of the orthogonal complement of the cone's span.

    Examples
    --------
    >>> c = cone_from_rays(np.eye(3))
    >>> c.dim, len(c.facets)
    (3, 3)
    >>> bool(c.contains([1.0, 2.0, 3.0])), bool(c.contains([1.0, -2.0, 3.0]))
    (True, False)
    """

    rays: FloatArray = field(default_factory=_empty)
    lines: FloatArray = field(default_factory=_empty)
    facets: FloatArray = field(default_factory=_empty)
    equalities: FloatArray = field(default_factory=_empty)

    @property
    def dim(self) -> int:
        """Dimension of the cone's linear span (0 to 3)."""
        return 3 - len(self.equalities)

    @property
    def is_pointed(self) -> bool:
        """True if the cone contains no line."""
        return len(self.lines) == 0

    def contains(self, x: ArrayLike, tol: float = 1e-9) -> np.ndarray:
        """Membership test, broadcasting over points.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Points to test.
        tol : float, optional
            Relative tolerance: a constraint may be violated by
            ``tol * |x|``. Default 1e-9.

        Returns
        -------
        numpy.ndarray of bool, shape (...)
            True where ``x`` is in the cone.
        """
        pts = as_float_array("x", x)
        if pts.ndim == 0 or pts.shape[-1] != 3:
            raise ValueError(f"x must have shape (..., 3), got shape {pts.shape}")
        scale = tol * np.linalg.norm(pts, axis=-1)
        ok = np.ones(pts.shape[:-1], dtype=bool)
        if len(self.facets):
            ok &= np.all(pts @ self.facets.T >= -scale[..., None], axis=-1)
        if len(self.equalities):
            ok &= np.all(np.abs(pts @ self.equalities.T) <= scale[..., None], axis=-1)
        return ok


def _normalise(rays: FloatArray, tol: float) -> FloatArray:
    norms = np.linalg.norm(rays, axis=-1)
    big = norms.max(initial=0.0)
    keep = norms > ZERO_TOL * max(big, 1.0)
    return rays[keep] / norms[keep, None]


def _dedupe(units: FloatArray, tol: float) -> FloatArray:
    out: list[FloatArray] = []
    for u in units:
        if not any(np.linalg.norm(u - o) <= tol + ZERO_TOL for o in out):
            out.append(u)
    return np.array(out).reshape(-1, 3)


def _span(units: FloatArray, tol: float) -> tuple[FloatArray, FloatArray]:
    """Orthonormal bases of span(units) and of its orthogonal complement."""
    if len(units) == 0:
        return _empty(), np.eye(3)
    _, s, vt = np.linalg.svd(units)
    rank = int(np.sum(s > tol * max(s[0], 1.0)))
    return vt[:rank], vt[rank:]


def _pointed_direction(units: FloatArray) -> tuple[FloatArray, float]:
    """Direction ``c`` maximising ``min_j c . u_j`` over the unit box (an LP)."""
    # variables (c_x, c_y, c_z, s): maximise s s.t. c.u_j >= s, -1 <= c <= 1, s <= 1
    n = len(units)
    a_ub = np.hstack([-units, np.ones((n, 1))])
    res = linprog(
        c=[0.0, 0.0, 0.0, -1.0],
        A_ub=a_ub,
        b_ub=np.zeros(n),
        bounds=[(-1, 1)] * 3 + [(None, 1)],
        method="highs",
    )
    if res.status != 0:  # pragma: no cover - the LP is always feasible and bounded
        raise RuntimeError(f"pointedness LP failed: {res.message}")
    return np.asarray(res.x[:3]), float(-res.fun)


def _cone_in_plane(units: FloatArray, basis: FloatArray, tol: float) -> PolyhedralCone:
    """Rank-2 cone: a fan in the plane spanned by ``basis`` (2, 3)."""
    normal = np.cross(basis[0], basis[1])
    normal /= np.linalg.norm(normal)
    ang = np.arctan2(units @ basis[1], units @ basis[0])
    order = np.argsort(ang)
    ang = ang[order]
    units = units[order]
    gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * np.pi]]))
    g = int(np.argmax(gaps))
    eq = normal[None, :]
    if gaps[g] > np.pi + tol:
        # pointed fan: from units[g+1] (start) counter-clockwise to units[g] (end)
        start, end = units[(g + 1) % len(units)], units[g]
        facets = np.array([np.cross(normal, start), np.cross(end, normal)])
        facets /= np.linalg.norm(facets, axis=1, keepdims=True)
        rays = _dedupe(np.array([start, end]), tol)
        return PolyhedralCone(rays=rays, facets=facets, equalities=eq)
    if gaps[g] >= np.pi - tol:
        # half-plane bounded by the line through the gap's end rays
        line = units[g]
        inward = np.cross(normal, line)
        inward /= np.linalg.norm(inward)
        if np.sum(units @ inward) < 0:
            inward = -inward
        return PolyhedralCone(
            rays=inward[None, :], lines=line[None, :], facets=inward[None, :], equalities=eq
        )
    return PolyhedralCone(lines=basis.copy(), equalities=eq)


def _facets_by_pairs(units: FloatArray, tol: float) -> FloatArray:
    """Facets of a full-dimensional cone by testing every pair's plane."""
    cand = []
    for i in range(len(units)):
        for j in range(i + 1, len(units)):
            n = np.cross(units[i], units[j])
            norm = np.linalg.norm(n)
            if norm <= tol:
                continue
            n /= norm
            side = units @ n
            if np.all(side >= -tol):
                cand.append(n)
            elif np.all(side <= tol):
                cand.append(-n)
    return _dedupe(np.array(cand).reshape(-1, 3), tol)


def cone_from_rays(rays: ArrayLike, *, tol: float = DEFAULT_TOL) -> PolyhedralCone:
    """Build a cone from generator rays (its conic hull).

    Parameters
    ----------
    rays : array_like, shape (m, 3)
        Generators; zero rows are ignored, duplicates and interior rays are
        removed.
    tol : float, optional
        Relative tolerance of the rank, coplanarity, parallelism and pointedness
        decisions (:data:`DEFAULT_TOL`, 1e-9); generators shorter than
        :data:`ZERO_TOL` times the longest, or than ``ZERO_TOL`` itself when none is
        longer than 1, are dropped.

    Returns
    -------
    PolyhedralCone
        With extreme rays and facets. A pointed full-dimensional cone uses a
        2-D :class:`scipy.spatial.ConvexHull` of the rays' central projection.

    Examples
    --------
    A point contact's wrench cone is a planar fan: one equality is kept.

    >>> c = cone_from_rays([[1.0, 0.2, 0.0], [1.0, -0.2, 0.0]])
    >>> c.dim, len(c.equalities), len(c.facets)
    (2, 1, 2)
    """
    r = as_float_array("rays", rays, allow_empty=True)
    if r.ndim != 2 or r.shape[1] != 3:
        raise ValueError(f"rays must have shape (m, 3), got shape {r.shape}")
    units = _dedupe(_normalise(r, tol), tol)
    basis, complement = _span(units, tol)
    rank = len(basis)
    if rank == 0:
        return PolyhedralCone(equalities=complement)
    if rank == 1:
        e = basis[0]
        signs = units @ e
        if signs.max() > 0 and signs.min() < 0:
            return PolyhedralCone(lines=e[None, :], equalities=complement)
        e = e if signs.max() > 0 else -e
        return PolyhedralCone(rays=e[None, :], facets=e[None, :], equalities=complement)
    if rank == 2:
        return _cone_in_plane(units, basis, tol)
    c, s = _pointed_direction(units)
    if s > tol:
        c = c / np.linalg.norm(c)
        proj = units / (units @ c)[:, None]
        u_axis = np.cross(c, [1.0, 0.0, 0.0] if abs(c[0]) < 0.9 else [0.0, 1.0, 0.0])
        u_axis /= np.linalg.norm(u_axis)
        v_axis = np.cross(c, u_axis)
        pts2 = np.stack([proj @ u_axis, proj @ v_axis], axis=1)
        hull = ConvexHull(pts2)
        verts = hull.vertices  # counter-clockwise in (u_axis, v_axis)
        ext = units[verts]
        nxt = np.roll(ext, -1, axis=0)
        facets = np.cross(ext, nxt)
        facets /= np.linalg.norm(facets, axis=1, keepdims=True)
        # orient inward: towards the mean of the extreme rays (interior of the cone)
        facets *= np.sign(facets @ ext.mean(axis=0))[:, None]
        return PolyhedralCone(rays=ext, facets=facets, equalities=_empty())
    facets = _facets_by_pairs(units, tol)
    if len(facets) == 0:
        return PolyhedralCone(lines=np.eye(3))
    _, lines = _span(facets, tol)
    return PolyhedralCone(rays=units, lines=lines, facets=facets, equalities=_empty())


def dual_cone(cone: PolyhedralCone, *, tol: float = DEFAULT_TOL) -> PolyhedralCone:
    """Polar dual ``C* = {y : y . x >= 0 for all x in C}``.

    Parameters
    ----------
    cone : PolyhedralCone
        The cone ``C``.
    tol : float, optional
        Tolerance passed to :func:`cone_from_rays`, default :data:`DEFAULT_TOL` (1e-9).

    Returns
    -------
    PolyhedralCone
        ``C*``, generated by the facets and the +-equalities of ``C``.

    Examples
    --------
    The non-negative orthant is self-dual.

    >>> d = dual_cone(cone_from_rays(np.eye(3)))
    >>> sorted(d.rays.round(12).tolist())
    [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    """
    gens = np.vstack([cone.facets, cone.equalities, -cone.equalities])
    return cone_from_rays(gens, tol=tol)


def cone_from_facets(
    facets: ArrayLike, equalities: ArrayLike | None = None, *, tol: float = DEFAULT_TOL
) -> PolyhedralCone:
    """Build a cone from its H-description ``{x : F x >= 0, E x == 0}``.

    Parameters
    ----------
    facets : array_like, shape (f, 3)
        Inward normals ``F`` (need not be minimal or unit).
    equalities : array_like, shape (e, 3), optional
        Rows ``E`` of equality constraints.
    tol : float, optional
        Tolerance passed to :func:`cone_from_rays`, default :data:`DEFAULT_TOL` (1e-9).

    Returns
    -------
    PolyhedralCone
        Computed as the dual of ``cone(F, +E, -E)``.

    Examples
    --------
    >>> c = cone_from_facets(np.eye(3))
    >>> len(c.rays)
    3
    """
    f = as_float_array("facets", facets, allow_empty=True).reshape(-1, 3)
    e = (
        _empty()
        if equalities is None
        else as_float_array("equalities", equalities, allow_empty=True).reshape(-1, 3)
    )
    return dual_cone(cone_from_rays(np.vstack([f, e, -e]), tol=tol), tol=tol)


def intersect_cone_with_plane(
    cone: PolyhedralCone, normal: ArrayLike, *, tol: float = DEFAULT_TOL
) -> PolyhedralCone:
    """Intersect a cone with the plane ``normal . x == 0`` through the origin.

    One step of the double-description method: the intersection is generated
    by the generators lying in the plane and, for every pair ``(g_i, g_j)`` on
    opposite sides, by ``s_i g_j - s_j g_i`` with ``s = normal . g``.

    Parameters
    ----------
    cone : PolyhedralCone
        The cone.
    normal : array_like, shape (3,)
        Plane normal, non-zero.
    tol : float, optional
        Relative tolerance for "in the plane", default :data:`DEFAULT_TOL` (1e-9).

    Returns
    -------
    PolyhedralCone
        The intersection (dimension at most 2, plus the plane's equality).

    Examples
    --------
    >>> c = cone_from_rays(np.eye(3))
    >>> cut = intersect_cone_with_plane(c, [1.0, -1.0, 0.0])
    >>> cut.dim, len(cut.rays)
    (2, 2)
    """
    n = as_float_array("normal", normal)
    if n.shape != (3,) or not np.any(n):
        raise ValueError(f"normal must be a non-zero vector of shape (3,), got {n!r}")
    n = n / np.linalg.norm(n)
    gens = np.vstack([cone.rays, cone.lines, -cone.lines])
    s = gens @ n
    zero = np.abs(s) <= tol
    pos = np.where((s > 0) & ~zero)[0]
    neg = np.where((s < 0) & ~zero)[0]
    new = [gens[zero]]
    if len(pos) and len(neg):
        gi = gens[pos][:, None, :]
        gj = gens[neg][None, :, :]
        si = s[pos][:, None, None]
        sj = s[neg][None, :, None]
        new.append((si * gj - sj * gi).reshape(-1, 3))
    pts = np.vstack(new)
    # remove any residual out-of-plane component before the hull
    pts = pts - np.outer(pts @ n, n)
    result = cone_from_rays(pts, tol=tol)
    if result.dim == 3:  # pragma: no cover - cannot happen after projection
        raise RuntimeError("plane cut produced a full-dimensional cone")
    return result
