r"""Quasi-static simulation of a differential-drive robot pushing a box with a flat bumper.

The state is the object's pose relative to the robot -- its centre of friction
``(x, y)`` in R and its relative yaw ``theta`` -- and the robot's pose in the
world. The input is the robot command ``(v, omega)``. Every step resolves the
contact mode exactly under quasi-static mechanics, with Coulomb friction at the
contact and the ellipsoidal limit surface ``t = H w`` (the object's twist is
``H`` times the total contact wrench; its magnitude is fixed by the contact
constraints) or, on request, the exact limit surface (each mode then solved by
root finding, :func:`_exact_mode_solve`):

* **mode enumeration.** With the object face flush on the bumper the contact is
  the segment shared by face and bumper, i.e. its two end points; with the
  object tilted it is one point (an object corner on the bumper, or a bumper
  end on the object's face). For each end point the contact either sticks
  (no relative velocity), slides along the bumper (force on a friction-cone
  edge, opposing the slip) or separates (no force). Each combination is a
  square linear system in the contact forces (``t_obj = H sum J_i f_i`` and
  the kinematic constraints of the touching points); it is solved, and kept if
  it is consistent: normal forces >= 0, sticking forces inside the friction
  cone, sliding in the direction the friction opposes, separating points
  moving apart. Modes are tried in the order of :data:`MODES` and the first
  consistent one is taken (a fixed priority, since quasi-static pushing with
  Coulomb friction is not always unique); if the object loses the bumper it
  stops (zero twist).
* **integration.** The relative twist found is held for the step and the
  relative pose is advanced by the exact exponential of that twist, the robot
  by its exact arc: a sticking step changes the relative pose by round-off
  only. A tilting object that comes back flush is snapped flush. The step is
  first-order accurate in the mode switches; ``dt = 0.01 s`` (the default)
  gives slid distances converged to about 1 mm over the paper's 4 s pushes
  (``tests/test_sim.py`` halves it and compares).

Everything is batched: a batch of configurations advances in lockstep, with no
Python loop over configurations (one loop over time steps).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._checks import FloatArray, as_float_array, broadcast_named, check_contact
from .exact_limit_surface import ExactLimitSurface, _rectangle_wrench
from .limit_surface import EllipsoidalLimitSurface, gamma_rectangle

__all__ = ["MODES", "PushTrajectory", "pursuit_controller", "simulate_push", "slid_distance"]

#: Contact modes, in the order they are tried.
MODES = (
    "stick",
    "slide_left",
    "slide_right",
    "pivot",
    "pivot_slide_left",
    "pivot_slide_right",
    "separated",
)
_STICK, _SLIDE_L, _SLIDE_R, _PIVOT, _PIVOT_L, _PIVOT_R, _SEP = range(7)
_FLUSH_TOL = 1e-9  # rad: a relative yaw this small counts as flush
_TOL = 1e-9


@dataclass(frozen=True)
class PushTrajectory:
    """A simulated push (batched).

    Parameters
    ----------
    t : numpy.ndarray, shape (T,)
        Times, seconds.
    object_R : numpy.ndarray, shape (..., T, 3)
        Object pose relative to the robot: centre of friction ``(x, y)`` in R
        and relative yaw.
    robot_W : numpy.ndarray, shape (..., T, 3)
        Robot pose in the world ``(x, y, theta)``.
    object_W : numpy.ndarray, shape (..., T, 3)
        Object pose in the world.
    mode : numpy.ndarray of int8, shape (..., T - 1)
        Contact mode of each step (index into :data:`MODES`).
    """

    t: FloatArray
    object_R: FloatArray
    robot_W: FloatArray
    object_W: FloatArray
    mode: NDArray[np.int8]

    @property
    def slid_distance(self) -> FloatArray:
        """Displacement of the object in the robot frame at the end, metres."""
        d = self.object_R[..., -1, :2] - self.object_R[..., 0, :2]
        return np.hypot(d[..., 0], d[..., 1])

    @property
    def mode_names(self) -> NDArray[np.str_]:
        """Mode names of each step."""
        return np.array(MODES)[self.mode]


def _rot(theta: FloatArray, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    c, s = np.cos(theta), np.sin(theta)
    return c * x - s * y, s * x + c * y


def _exp_se2(
    vx: FloatArray, vy: FloatArray, om: FloatArray, dt: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Displacement (in the body's own axes) of a constant twist held for ``dt``."""
    phi = om * dt
    small = np.abs(phi) < 1e-8
    safe = np.where(small, 1.0, phi)
    a = np.where(small, 1.0 - phi**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, phi / 2.0, (1.0 - np.cos(safe)) / safe)
    return (a * vx - b * vy) * dt, (b * vx + a * vy) * dt, phi


def _solve_modes(
    t_rob: FloatArray,
    pts: FloatArray,
    normal: FloatArray,
    n_pts: NDArray[np.intp],
    mu: FloatArray,
    g2: FloatArray,
    wrench_fn: Any = None,
) -> tuple[NDArray[np.int8], FloatArray, NDArray[np.bool_]]:
    """Contact mode and relative twist for each configuration of a batch.

    ``t_rob`` (B, 3): the robot's twist at O in O axes; ``pts`` (B, 2, 2): contact
    points in O (two ends of a line contact, or the point twice); ``normal`` (B, 2):
    inward normal in O; ``n_pts`` (B,): 2 line contact, 1 point contact, 0 none.
    Returns the mode (B,), the relative twist ``t_obj - t_rob`` (B, 3), and whether
    a consistent mode was found (else the contact would have to penetrate).

    ``wrench_fn(t, idx)`` -- the exact limit surface, the wrench of twists ``t``
    (k, ..., 3) of the configurations ``idx`` (k,) -- switches from the linear solve of
    the ellipsoid (``t_obj = H w``) to :func:`_exact_mode_solve`.
    """
    b_sz = t_rob.shape[0]
    n = normal
    tau = np.stack([-n[:, 1], n[:, 0]], axis=-1)
    hdiag = np.stack([np.ones(b_sz), np.ones(b_sz), g2], axis=-1)  # H up to scale

    def rows(p: FloatArray, d: FloatArray) -> FloatArray:
        """``(d, p x d)`` (B, 3) for a direction d at p.

        It is the wrench of a unit force along d at p, and equally the row whose
        product with a twist is the velocity component ``d . v(p)``.
        """
        return np.stack([d[:, 0], d[:, 1], p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0]], axis=-1)

    wrench_cols = rows

    best_mode = np.full(b_sz, _SEP, dtype=np.int8)
    best_rel = -t_rob.copy()  # separated: the object stops
    found = n_pts == 0

    def consider(mode: int, active: NDArray[np.bool_], cols: list[FloatArray],
                 cons: list[FloatArray], checks: Any) -> None:
        """Solve ``cons_k . (H sum_j cols_j x_j - t_rob) = 0`` for x; keep if ``checks``."""
        nonlocal found
        todo = active & ~found
        if not todo.any():
            return
        m = len(cols)
        if wrench_fn is not None:
            idx = np.flatnonzero(todo)
            xs, rels, oks = _exact_mode_solve(
                np.stack(cols, axis=-1)[idx], np.stack(cons, axis=1)[idx], t_rob[idx], g2[idx],
                lambda t, sub: wrench_fn(t, idx[sub]))
            x = np.zeros((b_sz, m))
            rel = np.zeros((b_sz, 3))
            sel = np.zeros(b_sz, dtype=bool)
            x[idx], rel[idx], sel[idx] = xs, rels, oks
            ok = sel & checks(x, rel)
            best_mode[ok] = mode
            best_rel[ok] = rel[ok]
            found = found | ok
            return
        c = np.stack(cols, axis=-1)  # (B, 3, m): twist per unit of each unknown
        c = hdiag[:, :, None] * c
        a = np.stack([np.einsum("bi,bij->bj", k, c) for k in cons], axis=1)  # (B, m, m)
        rhs = np.stack([np.einsum("bi,bi->b", k, t_rob) for k in cons], axis=1)
        det_ok = np.abs(np.linalg.det(a)) > 1e-14 * np.maximum(1.0, np.abs(a).max(axis=(1, 2))) ** m
        sel = todo & det_ok
        if not sel.any():
            return
        x = np.zeros((b_sz, m))
        x[sel] = np.linalg.solve(a[sel], rhs[sel][..., None])[..., 0]
        t_obj = np.einsum("bij,bj->bi", c, x)
        rel = t_obj - t_rob
        ok = sel & checks(x, rel)
        best_mode[ok] = mode
        best_rel[ok] = rel[ok]
        found = found | ok

    def slip(p: FloatArray, rel: FloatArray) -> FloatArray:
        return np.einsum("bi,bi->b", rows(p, tau), rel)

    def gap_rate(p: FloatArray, rel: FloatArray) -> FloatArray:
        return np.einsum("bi,bi->b", rows(p, n), rel)

    p1, p2 = pts[:, 0], pts[:, 1]
    line = n_pts == 2
    point = n_pts == 1
    scale = np.abs(t_rob).max(axis=1) + 1e-300
    tol = _TOL * scale
    # --- line contact, both ends touching -----------------------------------------
    w_n1, w_t1 = wrench_cols(p1, n), wrench_cols(p1, tau)
    w_n2, w_t2 = wrench_cols(p2, n), wrench_cols(p2, tau)
    g1, g2_, u1 = rows(p1, n), rows(p2, n), rows(p1, tau)

    def stick_ok(x: FloatArray, rel: FloatArray) -> NDArray[np.bool_]:
        fn1, fn2, ft = x.T
        fs = np.abs(x).max(axis=1) * 1e-9 + 1e-300
        return (fn1 >= -fs) & (fn2 >= -fs) & (np.abs(ft) <= mu * (fn1 + fn2) + fs)

    # sticking: the tangential forces of the two ends act along the same line, so only
    # their sum is determined (and must lie in the friction cone of the total)
    consider(_STICK, line, [w_n1, w_n2, w_t1], [g1, g2_, u1], stick_ok)
    for mode, sgn in ((_SLIDE_L, 1.0), (_SLIDE_R, -1.0)):
        # object slips along +tau (sgn 1) relative to the bumper: friction along -tau
        c1 = w_n1 - sgn * mu[:, None] * w_t1
        c2 = w_n2 - sgn * mu[:, None] * w_t2

        def slide_ok(x: FloatArray, rel: FloatArray, sgn: float = sgn) -> NDArray[np.bool_]:
            fs = np.abs(x).max(axis=1) * 1e-9 + 1e-300
            return (x[:, 0] >= -fs) & (x[:, 1] >= -fs) & (sgn * slip(p1, rel) > tol)

        consider(mode, line, [c1, c2], [g1, g2_], slide_ok)
    # --- one end touching: a point contact (tilted object, or pivoting off a line) ---
    for which in (0, 1):
        p = pts[:, which]
        other = pts[:, 1 - which]
        active = line | (point & (which == 0))
        w_n, w_t = wrench_cols(p, n), wrench_cols(p, tau)
        g, u = rows(p, n), rows(p, tau)

        def opens(rel: FloatArray, other: FloatArray = other) -> NDArray[np.bool_]:
            return ~line | (gap_rate(other, rel) > tol)

        def pivot_ok(x: FloatArray, rel: FloatArray, opens: Any = opens) -> NDArray[np.bool_]:
            fs = np.abs(x).max(axis=1) * 1e-9 + 1e-300
            return (x[:, 0] >= -fs) & (np.abs(x[:, 1]) <= mu * x[:, 0] + fs) & opens(rel)

        consider(_PIVOT, active, [w_n, w_t], [g, u], pivot_ok)
        for mode, sgn in ((_PIVOT_L, 1.0), (_PIVOT_R, -1.0)):
            cc = w_n - sgn * mu[:, None] * w_t

            def pslide_ok(x: FloatArray, rel: FloatArray, sgn: float = sgn, p: FloatArray = p,
                          opens: Any = opens) -> NDArray[np.bool_]:
                fs = np.abs(x).max(axis=1) * 1e-9 + 1e-300
                return (x[:, 0] >= -fs) & (sgn * slip(p, rel) > tol) & opens(rel)

            consider(mode, active, [cc], [g], pslide_ok)
    # a point contact that sticks with no relative rotation is plain sticking
    at_rest = (best_mode == _PIVOT) & (np.abs(best_rel).max(axis=1) <= tol)
    best_mode[at_rest] = _STICK
    best_rel[at_rest] = 0.0
    # --- separation: the object stops; the contact must open at the touching points
    opening = (gap_rate(p1, -t_rob) >= -tol) & (gap_rate(p2, -t_rob) >= -tol)
    consistent = found | opening
    return best_mode, best_rel, consistent


def _exact_mode_solve(
    cols: FloatArray, cons: FloatArray, t_rob: FloatArray, g2: FloatArray, wrench: Any,
) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:
    """One contact mode under an exact limit surface, for k configurations.

    ``cols`` (k, 3, m): the wrenches of the mode's force unknowns; ``cons`` (k, m, 3): the
    kinematic constraints on the relative twist. The relative twist ranges over the null
    space of ``cons`` (dimension 3 - m) and the object's wrench ``W(t_rob + rel)`` must
    lie in the span of ``cols``: 3 - m equations in 3 - m unknowns.

    * m = 3 (line sticking): ``rel = 0``; decompose ``W(t_rob)``.
    * m = 2 (sliding line, pivot): one unknown ``z`` along ``b = cons_0 x cons_1``; the
      root of ``n . W(t_rob + z b)`` (``n = cols_0 x cols_1``) by a scan in
      ``asinh(z)`` over ``|z| <= 1e4 |t_rob|`` and bisection.
    * m = 1 (pivot and slide): the wrench direction is the single column, so the twist
      direction is its preimage ``t*``, the minimiser of the dissipation ``D(t) = W(t).t``
      on ``{col . t = 1}`` (Newton; ``grad D = W``), and ``t_rob + rel = lambda t*`` is
      linear in ``(rel, lambda)``.

    Returns the force coefficients (k, m) (up to a positive factor), the relative twist
    (k, 3) and whether the mode's equations were solved.
    """
    k, _, m = cols.shape
    sub_all = np.arange(k)
    scale = np.linalg.norm(t_rob, axis=1)
    if m == 3:
        w = wrench(t_rob, sub_all)
        x = np.linalg.solve(cols, w[..., None])[..., 0]
        return x, np.zeros((k, 3)), np.ones(k, dtype=bool)
    if m == 2:
        b = np.cross(cons[:, 0], cons[:, 1])
        b /= np.linalg.norm(b, axis=1, keepdims=True)
        nrm = np.cross(cols[..., 0], cols[..., 1])
        # scan z = scale sinh(u) from -1e4 to 1e4 robot-twist sizes (a pivot about a near
        # corner can need a fast relative rotation), then bisect the bracket in u
        u = np.linspace(-np.arcsinh(1e4), np.arcsinh(1e4), 41)

        def residual(uu: FloatArray) -> FloatArray:
            z = scale[:, None] * np.sinh(uu)
            w = wrench(t_rob[:, None, :] + z[..., None] * b[:, None, :], sub_all)
            return np.einsum("ki,kji->kj", nrm, w)

        r = residual(np.broadcast_to(u, (k, len(u))))
        change = np.signbit(r[:, :-1]) != np.signbit(r[:, 1:])
        solved = change.any(axis=1)
        j = np.argmax(change, axis=1)
        lo, hi = u[j], u[j + 1]
        r_lo = r[sub_all, j]
        for _ in range(52):
            mid = 0.5 * (lo + hi)
            r_mid = residual(mid[:, None])[:, 0]
            same = np.signbit(r_mid) == np.signbit(r_lo)
            lo, r_lo = np.where(same, mid, lo), np.where(same, r_mid, r_lo)
            hi = np.where(same, hi, mid)
        z = scale * np.sinh(0.5 * (lo + hi))
        rel = z[:, None] * b
        w = wrench(t_rob + rel, sub_all)
        x = _lstsq2(cols, w)
        return x, rel, solved
    # m == 1
    col = cols[..., 0]
    cn = col / np.linalg.norm(col, axis=1, keepdims=True)
    e = np.where(np.abs(cn[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    u1 = np.cross(cn, e)
    u1 /= np.linalg.norm(u1, axis=1, keepdims=True)
    u2 = np.cross(cn, u1)
    t0 = cn
    guess = np.stack([cn[:, 0], cn[:, 1], g2 * cn[:, 2]], axis=-1)  # the ellipsoid's preimage
    guess /= np.einsum("ki,ki->k", guess, cn)[:, None]
    z = np.stack([np.einsum("ki,ki->k", guess - t0, u1), np.einsum("ki,ki->k", guess - t0, u2)],
                 axis=-1)
    basis = np.stack([u1, u2], axis=-1)  # (k, 3, 2)
    converged = np.zeros(k, dtype=bool)
    for _ in range(30):
        t = t0 + np.einsum("kij,kj->ki", basis, z)
        g = np.einsum("kij,ki->kj", basis, wrench(t, sub_all))
        h = 1e-6 * np.linalg.norm(t, axis=1)
        hess = np.empty((k, 2, 2))
        for a_ in range(2):
            dp = wrench(t + h[:, None] * basis[..., a_], sub_all)
            dm = wrench(t - h[:, None] * basis[..., a_], sub_all)
            hess[:, :, a_] = np.einsum("kij,ki->kj", basis, dp - dm) / (2 * h[:, None])
        hess = 0.5 * (hess + hess.transpose(0, 2, 1)) + 1e-12 * np.eye(2)
        step = np.linalg.solve(hess, g[..., None])[..., 0]
        limit = np.linalg.norm(t, axis=1, keepdims=True)
        norm = np.linalg.norm(step, axis=1, keepdims=True)
        step = np.where(norm > limit, step * limit / np.maximum(norm, 1e-300), step)
        z = z - step
        converged = np.linalg.norm(g, axis=1) <= 1e-11
        if converged.all():
            break
    t_star = t0 + np.einsum("kij,kj->ki", basis, z)
    # t_rob + rel = lambda t_star with rel in the null space of cons[:, 0]
    c0 = cons[:, 0]
    c0n = c0 / np.linalg.norm(c0, axis=1, keepdims=True)
    e = np.where(np.abs(c0n[:, :1]) < 0.9, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    n1 = np.cross(c0, e)
    n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
    n2 = np.cross(c0, n1)
    n2 /= np.linalg.norm(n2, axis=1, keepdims=True)
    a_mat = np.stack([n1, n2, -t_star], axis=-1)
    sol = np.linalg.solve(a_mat, -t_rob[..., None])[..., 0]
    rel = sol[:, :1] * n1 + sol[:, 1:2] * n2
    lam = sol[:, 2]
    w = wrench(t_star, sub_all)
    x = (np.einsum("ki,ki->k", w, col) / np.einsum("ki,ki->k", col, col))[:, None]
    return x, rel, converged & (lam > 0)


def _lstsq2(cols: FloatArray, w: FloatArray) -> FloatArray:
    """Coefficients of w (k, 3) in the two columns (k, 3, 2), by the normal equations."""
    ata = np.einsum("kim,kin->kmn", cols, cols)
    atb = np.einsum("kim,ki->km", cols, w)
    return np.linalg.solve(ata, atb[..., None])[..., 0]


def _contact_geometry(
    x: FloatArray, y: FloatArray, th: FloatArray, a: FloatArray, half_w: FloatArray,
    bumper_x: FloatArray, b_lo: FloatArray, b_hi: FloatArray, with_normal_r: bool = False,
) -> Any:
    """Contact points (B, 2, 2) and normal (B, 2) in O, how many touch, and the gap.

    With ``with_normal_r`` also the direction (B, 2) in R along which the gap is
    measured (to push a drifting object back onto the bumper).
    """
    b_sz = x.shape[0]
    pts = np.zeros((b_sz, 2, 2))
    normal = np.zeros((b_sz, 2))
    n_pts = np.zeros(b_sz, dtype=np.intp)
    flush = np.abs(th) <= _FLUSH_TOL
    # flush: the face x_O = -a, the segment it shares with the bumper
    y1 = np.maximum(-half_w, b_lo - y)
    y2 = np.minimum(half_w, b_hi - y)
    face_x = x - a  # x of the face in R when flush
    gap_flush = face_x - bumper_x
    line = flush & (y1 <= y2)
    pts[line, 0] = np.stack([-a[line], y1[line]], axis=-1)
    pts[line, 1] = np.stack([-a[line], y2[line]], axis=-1)
    normal[line] = (1.0, 0.0)
    # a segment shorter than a millionth of the face is a point (its two ends would make
    # the mode systems singular)
    n_pts[line] = np.where(y2[line] - y1[line] > 1e-6 * half_w[line], 2, 1)
    # tilted: the face corner nearest the bumper, or a bumper end on the face
    c = np.where(np.sin(th) > 0, 1.0, -1.0)  # which corner (y_O = c * half_w) leads
    cx, cy = _rot(th, -a, c * half_w)
    corner_x, corner_y = x + cx, y + cy
    gap_tilt = corner_x - bumper_x
    tilted = ~flush
    on_bumper = tilted & (corner_y >= b_lo) & (corner_y <= b_hi)
    pts[on_bumper, 0] = np.stack([-a[on_bumper], (c * half_w)[on_bumper]], axis=-1)
    pts[on_bumper, 1] = pts[on_bumper, 0]
    nx, ny = _rot(-th, np.ones(b_sz), np.zeros(b_sz))
    normal[on_bumper] = np.stack([nx, ny], axis=-1)[on_bumper]
    n_pts[on_bumper] = 1
    # a bumper end inside the face's span: it touches the face (normal +x of O)
    end_y = np.where(corner_y > b_hi, b_hi, b_lo)
    with np.errstate(invalid="ignore"):  # an infinite bumper has no end: NaN, never on the face
        ex, ey = _rot(-th, bumper_x - x, end_y - y)
    on_face = tilted & ~on_bumper & (np.abs(ey) <= half_w)
    pts[on_face, 0] = np.stack([ex[on_face], ey[on_face]], axis=-1)
    pts[on_face, 1] = pts[on_face, 0]
    normal[on_face] = (1.0, 0.0)
    n_pts[on_face] = 1
    gap_face = -a - ex  # how far the bumper end is behind the face (x_O = -a)
    gap = np.where(flush, gap_flush, np.where(on_bumper, gap_tilt, gap_face))
    n_pts[~line & ~on_bumper & ~on_face] = 0
    if not with_normal_r:
        return pts, normal, n_pts, gap
    fx, fy = _rot(th, np.ones(b_sz), np.zeros(b_sz))  # the face normal in R
    n_r = np.where(on_face[:, None], np.stack([fx, fy], -1), np.array([1.0, 0.0]))
    return pts, normal, n_pts, gap, n_r


def simulate_push(
    v: ArrayLike,
    omega: ArrayLike,
    *,
    mu: ArrayLike,
    d_ro: ArrayLike,
    depth: ArrayLike,
    width: ArrayLike,
    y_o: ArrayLike = 0.0,
    contact: ArrayLike | None = None,
    duration: float,
    dt: float = 0.01,
    limit_surface: EllipsoidalLimitSurface | ExactLimitSurface | str | None = None,
    gap: ArrayLike = 0.0,
    controller: Any = None,
) -> PushTrajectory:
    """Simulate a robot pushing a box with commands ``(v, omega)``.

    Parameters
    ----------
    v, omega : array_like
        Robot forward speed (m/s) and yaw rate (rad/s), held for the push.
    mu : array_like
        Bumper-object friction coefficient.
    d_ro, y_o : array_like
        Initial object centre (centre of friction) in R, metres; the object
        starts flush on the bumper (``theta = 0``).
    depth, width : array_like
        Box footprint, metres (uniform pressure unless ``limit_surface``).
    contact : array_like, shape (..., 2), optional
        The bumper's extent, as the initial contact segment ``(y_1, y_2)`` in
        O. Default: a bumper wider than anything the box can slide over.
    duration : float
        Seconds, > 0.
    dt : float, optional
        Step, seconds (default 0.01).
    limit_surface : EllipsoidalLimitSurface, ExactLimitSurface or "exact", optional
        Default: the ellipsoid of a uniform ``depth x width`` footprint.
        ``"exact"``: that footprint's exact limit surface (closed form); an
        :class:`~motioncone.ExactLimitSurface`: any distribution (its object
        frame must be the box centre). Exact surfaces solve each mode by root
        finding (much slower: see ``docs/simulator.md``).
    gap : array_like, optional
        Initial gap between face and bumper, metres; must be 0 (within 1e-9):
        the object has to touch the bumper at the start.
    controller : callable, optional
        Closed-loop commands: ``controller(t, robot_W, object_W) -> (v, omega)``
        called every step with the batch's poses (arrays of shape (B, 3)) and
        returning arrays of shape (B,); ``v`` and ``omega`` then only set the
        batch shape (pass zeros).

    Returns
    -------
    PushTrajectory
        Poses and modes at every step, batched over the broadcast parameters.

    Raises
    ------
    ValueError
        For a non-positive or non-finite ``duration`` or ``dt``, non-finite
        commands, a non-zero ``gap``, or any invalid geometry.

    Examples
    --------
    >>> tr = simulate_push(0.1, 0.1 * 0.3, mu=np.tan(np.radians(12)), d_ro=0.66,
    ...                    depth=0.32, width=0.48, duration=4.0)
    >>> bool(tr.slid_distance < 1e-12), str(tr.mode_names[0])
    (True, 'stick')
    """
    dur = float(as_float_array("duration", duration, lower=0.0, strict=True, meaning="seconds"))
    step = float(as_float_array("dt", dt, lower=0.0, strict=True, meaning="seconds"))
    if step > dur:
        raise ValueError(f"dt must not exceed duration = {dur!r}, got {step!r}")
    v_ = as_float_array("v", v, meaning="forward speed, m/s")
    w_ = as_float_array("omega", omega, meaning="yaw rate, rad/s")
    mu_ = as_float_array("mu", mu, lower=0.0, meaning="a Coulomb friction coefficient")
    d = as_float_array("d_ro", d_ro, lower=0.0, strict=True, meaning="metres")
    y = as_float_array("y_o", y_o, meaning="metres")
    dep = as_float_array("depth", depth, lower=0.0, strict=True, meaning="metres")
    wid = as_float_array("width", width, lower=0.0, strict=True, meaning="metres")
    g0 = as_float_array("gap", gap, meaning="metres")
    if np.any(np.abs(g0) > 1e-9):
        raise ValueError(
            "gap must be 0: the object has to touch the bumper at the start, got "
            f"{float(np.max(np.abs(g0)))!r} m"
        )
    if contact is None:
        y1 = np.full(wid.shape, -np.inf)
        y2 = np.full(wid.shape, np.inf)
    else:
        y1, y2 = check_contact(contact, wid)
    exact = isinstance(limit_surface, ExactLimitSurface) or (
        isinstance(limit_surface, str) and limit_surface == "exact")
    if limit_surface is None or (isinstance(limit_surface, str) and limit_surface == "exact"):
        gam = gamma_rectangle(dep, wid)
    elif isinstance(limit_surface, EllipsoidalLimitSurface):
        gam = np.asarray(limit_surface.gamma)
    elif isinstance(limit_surface, ExactLimitSurface):
        gam = np.asarray(limit_surface.gamma)
    else:
        raise ValueError(
            "limit_surface must be None, 'exact', an EllipsoidalLimitSurface or an "
            f"ExactLimitSurface, got {limit_surface!r}"
        )
    shape = broadcast_named(v=v_, omega=w_, mu=mu_, d_ro=d, y_o=y, depth=dep, width=wid,
                            contact=y1, limit_surface=gam)
    flat: list[FloatArray] = [np.broadcast_to(a_, shape).ravel().astype(float) for a_ in
                              (v_, w_, mu_, d, y, dep, wid, y1, y2, gam)]
    v_, w_, mu_, d, y, dep, wid, y1, y2, gam = flat
    b_sz = v_.shape[0]
    n_steps = int(round(dur / step))
    a = 0.5 * dep
    half_w = 0.5 * wid
    bumper_x = d - a
    b_lo, b_hi = y + y1, y + y2  # the bumper's extent in R (infinite by default)
    g2 = gam**2
    wrench_fn = None
    if exact:
        if isinstance(limit_surface, ExactLimitSurface):
            surface = limit_surface

            def wrench_fn(t: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
                return surface.wrench_from_twist(t) / (surface.mu_g * surface.normal_force)
        else:
            def wrench_fn(t: FloatArray, idx: NDArray[np.intp]) -> FloatArray:
                extra = (1,) * (t.ndim - 2)
                return _rectangle_wrench(t, a[idx].reshape(-1, *extra),
                                         half_w[idx].reshape(-1, *extra))

    obj = np.zeros((b_sz, n_steps + 1, 3))
    rob = np.zeros((b_sz, n_steps + 1, 3))
    modes = np.zeros((b_sz, n_steps), dtype=np.int8)
    x, yy, th = d.copy(), y.copy(), np.zeros(b_sz)
    rx, ry, rth = np.zeros(b_sz), np.zeros(b_sz), np.zeros(b_sz)
    obj[:, 0] = np.stack([x, yy, th], -1)
    for k in range(n_steps):
        if controller is not None:
            ox_, oy_ = _rot(rth, x, yy)
            cmd_v, cmd_w = controller(k * step, np.stack([rx, ry, rth], -1),
                                      np.stack([rx + ox_, ry + oy_, rth + th], -1))
            v_ = np.broadcast_to(as_float_array("v", cmd_v), (b_sz,)).astype(float)
            w_ = np.broadcast_to(as_float_array("omega", cmd_w), (b_sz,)).astype(float)
        pts, normal, n_pts, gap_now = _contact_geometry(x, yy, th, a, half_w, bumper_x, b_lo,
                                                        b_hi)
        n_pts = np.where(gap_now > 1e-9, 0, n_pts)
        # robot twist at O, in O axes
        vrx, vry = v_ - w_ * yy, w_ * x
        tx, ty = _rot(-th, vrx, vry)
        t_rob = np.stack([tx, ty, w_], axis=-1)
        mode, rel, consistent = _solve_modes(t_rob, pts, normal, n_pts, mu_, g2, wrench_fn)
        if not consistent.all():  # pragma: no cover - would be a bug in the mode set
            i = int(np.argmin(consistent))
            raise RuntimeError(f"no consistent contact mode at step {k} for configuration {i}")
        modes[:, k] = mode
        # relative motion in R: rotate the relative twist's displacement into R axes
        dx, dy, dth = _exp_se2(rel[:, 0], rel[:, 1], rel[:, 2], step)
        # the relative twist is relative to the rotating robot frame: compose with the
        # robot's own rotation over the step (exact for constant twists)
        ddx, ddy = _rot(th, dx, dy)
        x, yy, th_new = x + ddx, yy + ddy, th + dth
        # a tilted object that comes back flush is snapped flush
        crossed = (np.abs(th) > _FLUSH_TOL) & (np.sign(th_new) != np.sign(th))
        th = np.where(crossed | (np.abs(th_new) <= _FLUSH_TOL), 0.0, th_new)
        # keep touching objects on the bumper: remove the O(dt^2) drift of the gap
        touching = mode != _SEP
        if touching.any():
            _, _, n_new, gap_new, n_r = _contact_geometry(x, yy, th, a, half_w, bumper_x,
                                                          b_lo, b_hi, with_normal_r=True)
            fix = touching & (n_new > 0)
            x = np.where(fix, x - gap_new * n_r[:, 0], x)
            yy = np.where(fix, yy - gap_new * n_r[:, 1], yy)
        # the robot's exact arc
        ex, ey, eth = _exp_se2(v_, np.zeros(b_sz), w_, step)
        wx, wy = _rot(rth, ex, ey)
        rx, ry, rth = rx + wx, ry + wy, rth + eth
        obj[:, k + 1] = np.stack([x, yy, th], -1)
        rob[:, k + 1] = np.stack([rx, ry, rth], -1)
    ox, oy = _rot(rob[..., 2], obj[..., 0], obj[..., 1])
    obj_w = np.stack([rob[..., 0] + ox, rob[..., 1] + oy, rob[..., 2] + obj[..., 2]], -1)
    t = np.arange(n_steps + 1, dtype=np.float64) * step
    return PushTrajectory(
        t=t,
        object_R=obj.reshape(*shape, n_steps + 1, 3),
        robot_W=rob.reshape(*shape, n_steps + 1, 3),
        object_W=obj_w.reshape(*shape, n_steps + 1, 3),
        mode=modes.reshape(*shape, n_steps),
    )


def pursuit_controller(
    goals: ArrayLike,
    *,
    d_ro: float,
    k_min: ArrayLike = -np.inf,
    k_max: ArrayLike = np.inf,
    speed: float = 0.1,
    tolerance: float = 0.05,
) -> Any:
    """A pure-pursuit controller that carries the box to a goal, within curvature limits.

    At every step it takes the arc whose circle carries the box (a point ``d_ro`` ahead of
    the robot, rigidly attached while it sticks) through the goal -- centre ``(0, 1/k)``
    in R with ``|goal - c| = |box - c|``, i.e. ``k = 2 g_y / (g_x^2 + g_y^2 - d_ro^2)``
    for the goal ``g`` seen from the robot -- clipped to ``[k_min, k_max]``, and stops
    when the box is within ``tolerance`` of the goal.

    Parameters
    ----------
    goals : array_like, shape (B, 2) or (2,)
        Goal of the box in the world frame, per configuration of the batch.
    d_ro : float
        Distance of the box centre ahead of the wheel axis, metres.
    k_min, k_max : array_like, optional
        Curvature limits (default unlimited); e.g. from
        :func:`motioncone.compute_curvature_bounds`.
    speed : float, optional
        Forward speed, m/s (default 0.1).
    tolerance : float, optional
        Stopping distance of the box from its goal, metres (default 0.05).

    Returns
    -------
    callable
        ``controller(t, robot_W, object_W) -> (v, omega)`` for :func:`simulate_push`.

    Examples
    --------
    >>> ctrl = pursuit_controller([2.0, 1.0], d_ro=0.66, k_max=0.3)
    >>> v, w = ctrl(0.0, np.zeros((1, 3)), np.array([[0.66, 0.0, 0.0]]))
    >>> float(v[0]), float(w[0] / v[0])
    (0.1, 0.3)
    """
    g = as_float_array("goals", goals, meaning="box goals in the world, metres")
    if g.shape[-1:] != (2,):
        raise ValueError(f"goals must have shape (B, 2) or (2,), got shape {g.shape}")
    g = g.reshape(-1, 2)
    lo = as_float_array("k_min", k_min, finite=False)
    hi = as_float_array("k_max", k_max, finite=False)
    sp_ = float(as_float_array("speed", speed, lower=0.0, meaning="m/s"))
    tol = float(as_float_array("tolerance", tolerance, lower=0.0, meaning="metres"))
    d = float(as_float_array("d_ro", d_ro, lower=0.0, strict=True, meaning="metres"))

    def controller(t: float, robot: FloatArray, obj: FloatArray) -> tuple[FloatArray, FloatArray]:
        dx, dy = g[:, 0] - robot[:, 0], g[:, 1] - robot[:, 1]
        c, s = np.cos(robot[:, 2]), np.sin(robot[:, 2])
        gx, gy = c * dx + s * dy, -s * dx + c * dy
        k = np.clip(2.0 * gy / np.maximum(gx**2 + gy**2 - d**2, 1e-6), lo, hi)
        v = np.where(np.hypot(g[:, 0] - obj[:, 0], g[:, 1] - obj[:, 1]) < tol, 0.0, sp_)
        return v, k * v

    return controller


def slid_distance(
    k: ArrayLike,
    *,
    mu: ArrayLike,
    d_ro: ArrayLike,
    depth: ArrayLike,
    width: ArrayLike,
    y_o: ArrayLike = 0.0,
    contact: ArrayLike | None = None,
    speed: float = 0.1,
    duration: float = 4.0,
    limit_surface: EllipsoidalLimitSurface | ExactLimitSurface | str | None = None,
    dt: float = 0.01,
) -> FloatArray:
    """Slid distance of the object after pushing along an arc of curvature ``k``.

    The paper's sensitivity experiment (Sec. V-C): the robot drives at
    ``speed`` along an arc of curvature ``k`` for ``duration`` seconds; the
    result is the object's displacement in the robot frame at the end.

    Parameters
    ----------
    k : array_like
        Curvature(s), 1/m; the result broadcasts over it (and the others).
    mu, d_ro, depth, width, y_o, contact, limit_surface
        As in :func:`simulate_push`.
    speed : float, optional
        Forward speed, m/s (default 0.1).
    duration : float, optional
        Seconds (default 4).
    dt : float, optional
        Integration step, seconds (default 0.01).

    Returns
    -------
    numpy.ndarray
        Slid distance, metres.

    Examples
    --------
    >>> mu = np.tan(np.radians(12))
    >>> s = slid_distance([0.0, 0.3, 0.4], mu=mu, d_ro=0.66, depth=0.32, width=0.48)
    >>> (s < 1e-12).tolist()
    [True, True, False]
    """
    sp_ = as_float_array("speed", speed, lower=0.0, meaning="m/s")
    k_ = as_float_array("k", k, meaning="curvature, 1/m")
    tr = simulate_push(sp_, k_ * sp_, mu=mu, d_ro=d_ro, depth=depth, width=width, y_o=y_o,
                       contact=contact, duration=duration, dt=dt, limit_surface=limit_surface)
    return tr.slid_distance
