"""The exact surface's bounds where the stable set is narrower than 1e-14 rad (mu -> 0+).

A push along a one-sided contact that ends on the centre line, ``mu = 1e-15``: the stable
commands are ``psi = atan(k d_ro)`` in about ``[-mu, 0]``, a set of width 1e-15 rad about
``psi = 0``. To first order in ``mu`` the exact surface of a uniform rectangle turns the
twist's velocity at the centre into a parallel force (the coupling of force and torque
vanishes by symmetry), so the friction edge ``|f_y| = mu f_x`` is at ``k = -mu / d_ro``
(with ``y_o = -d_ro``: ``v_y = omega d_ro`` at the centre and ``v_x = v``), and the contact
end on the centre line is reached by the pure push, ``k = 0``: the same as the ellipsoid's
closed-form cut. The mirror image ``y_o -> -y_o``, contact ``-> (-y_2, -y_1)`` negates and
swaps them.
"""

from __future__ import annotations

import numpy as np
import pytest

from motioncone import compute_curvature_bounds
from motioncone.exact_limit_surface import rectangle_wrench_from_twist
from motioncone.motion_cone import robot_twist
from motioncone.wrench_cone import face_facets

MU, D_RO, DEPTH, WIDTH = 1e-15, 1.0, 0.5, 1.0
PUSH = dict(depth=DEPTH, width=WIDTH, limit_surface="exact")
CASES = [(-1.0, (0.0, 0.5)), (1.0, (-0.5, 0.0))]  # a push and its mirror image


def _facets_at(k: float, y_o: float, contact: tuple[float, float]) -> np.ndarray:
    """Facet values of the wrench cone at the exact surface's wrench of the command ``k``."""
    t = robot_twist(np.array([1.0]), np.array([k]), np.array([D_RO]), np.array([y_o]))
    w = rectangle_wrench_from_twist(t, DEPTH / 2, WIDTH / 2)[0]
    facets = face_facets(np.array(MU), np.array(DEPTH / 2), np.array(contact[0]),
                         np.array(contact[1]))
    return np.append(facets @ w, w[0])


@pytest.mark.parametrize("extra", [(), (0.3,), (0.3, 1e-3, 2.0)])
def test_a_push_and_its_mirror_image_have_mirrored_bounds(extra):
    """Whatever else is in the batch: the bounds are those of the first-order analysis."""
    got = []
    for y_o, contact in CASES:
        mu = np.array([MU, *extra])
        b = compute_curvature_bounds(mu, D_RO, y_o=y_o, contact=contact, **PUSH)
        got.append((float(b.k_min[0]), float(b.k_max[0]), str(b.regime[0]),
                    str(b.k_min_limit[0]), str(b.k_max_limit[0])))
    (lo, hi, regime, lim_lo, lim_hi), (m_lo, m_hi, m_regime, m_lim_lo, m_lim_hi) = got
    assert lo == pytest.approx(-MU / D_RO, rel=1e-6) and -1e-30 <= hi <= 0.0
    assert m_hi == pytest.approx(MU / D_RO, rel=1e-6) and 0.0 <= m_lo <= 1e-30
    assert regime == m_regime == "contact_limited"
    assert (lim_lo, lim_hi) == (m_lim_hi, m_lim_lo) == ("friction_edge", "contact_end")


@pytest.mark.parametrize("y_o, contact", CASES)
def test_the_bounds_of_a_tiny_stable_set_stick(y_o, contact):
    b = compute_curvature_bounds(MU, D_RO, y_o=y_o, contact=contact, **PUSH)
    for k in (float(b.k_min), float(b.k_max)):
        assert _facets_at(k, y_o, contact).min() >= 0.0, k


#: Tiny friction with a contact end on the centre line, or within a few ulps of it: the
#: stable set is ``psi = atan(k d_ro)`` in about ``[0, mu]`` or ``[-mu, 0]``, narrower than
#: the rounding of the search's grid of command angles and than the allowance a bound
#: keeps for the rounding of its facets. ``(mu, d_ro, y_o, depth, width, contact)``.
NARROW_SETS = [
    (1e-15, 1.0, -1.0, 1.0, 0.609375, (-0.0003046875, 0.0)),
    (1e-15, 0.66, -1.0, 0.32, 0.48, (-0.24, -5e-324)),
    (1e-15, 0.66, -1.0, 0.32, 0.48, (-1e-30, 0.24)),
    (1e-15, 0.66, 0.0, 0.32, 0.48, (-0.024, -1e-300)),
    (1e-15, 0.66, 1.0, 0.32, 0.48, (-0.0003046875, -1e-30)),
    (1e-15, 0.66, -1.0, 0.32, 0.48, (1e-17, 0.24)),
]


def _row(b, i=None):
    pick = (lambda x: x) if i is None else (lambda x: np.asarray(x)[i])
    return (float(pick(b.k_min)), float(pick(b.k_max)), str(pick(b.regime)),
            str(pick(b.k_min_limit)), str(pick(b.k_max_limit)))


@pytest.mark.parametrize("mu, d_ro, y_o, depth, width, contact", NARROW_SETS)
def test_a_stable_set_narrower_than_the_grid_rounding_keeps_both_edges(
        mu, d_ro, y_o, depth, width, contact):
    """One configuration and a batch (with its mirror image): the contact end bounds one
    side, the friction edge the other, as under the ellipsoid; both bounds stick in
    60-digit arithmetic, and the mirror image has the negated, swapped bounds."""
    from tests.properties.mp_reference import facet_values

    geometry = dict(depth=depth, width=width)
    mirror = (-contact[1], -contact[0])
    one = compute_curvature_bounds(mu, d_ro, y_o=y_o, contact=contact, **geometry,
                                   limit_surface="exact")
    both = compute_curvature_bounds(mu, d_ro, y_o=[y_o, -y_o], contact=[contact, mirror],
                                    **geometry, limit_surface="exact")
    ell = _row(compute_curvature_bounds(mu, d_ro, y_o=y_o, contact=contact, **geometry))
    assert ell[2] == "contact_limited"
    cfg = dict(mu=mu, d_ro=d_ro, y_o=y_o, contact=contact, **geometry)

    def psi(k):
        return np.arctan(k * d_ro)

    for lo, hi, regime, lim_lo, lim_hi in (_row(one), _row(both, 0)):
        assert lo <= hi and regime == "contact_limited"
        assert (lim_lo, lim_hi) == (ell[3], ell[4])
        for k, k_ell, lim in ((lo, ell[0], lim_lo), (hi, ell[1], lim_hi)):
            assert min(facet_values(cfg, k, "exact")) >= 0, k
            # to first order in mu the two surfaces give the same edges; the one on the
            # centre line may sit inside it by the rounding of a torque (about 1e-17)
            tol = 1e-6 * mu if lim == "friction_edge" else 0.05 * mu
            assert abs(psi(k) - psi(k_ell)) <= tol, (k, k_ell)
    m_lo, m_hi, m_regime, m_lim_lo, m_lim_hi = _row(both, 1)
    lo, hi = _row(both, 0)[:2]
    assert abs(psi(m_hi) + psi(lo)) <= 0.05 * mu and abs(psi(m_lo) + psi(hi)) <= 0.05 * mu
    assert m_regime == "contact_limited" and (m_lim_lo, m_lim_hi) == (ell[4], ell[3])
