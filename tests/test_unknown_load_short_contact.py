"""With nothing known about the load, only the straight push sticks, and only on a full face.

``compute_unknown_load_bounds(..., centre_region="footprint")`` must stick for every
load of the footprint. Independent source: the argument of the unknown-loads page,
written out here for the loads it names, a single point support at a front corner. A
point load's floor friction acts at the point against the point's velocity, so the
contact force must act along the line through the point in the direction of its
velocity; it sticks iff that force pushes (``f_x > 0``), lies in the bumper's friction
cone and its line crosses the contact segment. On a left turn the front-right corner's
line passes to the right of the face (and on a right turn the front-left corner's to
its left): no left turn sticks for the one, no right turn for the other, so at most the
straight push sticks for both. The straight push moves a load of centre line
``y = c_y`` along that line: it sticks for every load iff the contact covers every
``c_y`` of the footprint. With the whole face it does, so the answer is exactly the
straight push for any friction; with a shorter contact the front-right corner's line
misses it, and nothing sticks for every load.

The hand-written test is also checked against ``compute_curvature_bounds`` of the same
one-point loads, so the library's own bounds of those loads agree with it.
"""

import numpy as np
import pytest

from motioncone import PressureDistribution, PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.loads import compute_unknown_load_bounds

DEPTH, WIDTH = 0.32, 0.48
#: The footprint's centre in R (the paper's Husky push).
D_CENTRE = 0.66
FULL = (-WIDTH / 2, WIDTH / 2)
SHORT = (-0.2, WIDTH / 2)  # misses the centre lines y < -0.2
FRONT_RIGHT, FRONT_LEFT = (DEPTH / 2, -WIDTH / 2), (DEPTH / 2, WIDTH / 2)
#: Curvatures sampled, 1/m: a grid with the straight push on it exactly.
K = np.r_[np.linspace(-3.0, 3.0, 601), 0.0]
#: Samples this near a bound of compute_curvature_bounds are not compared with it.
NEAR = 1e-6
#: Slack of the hand-written test at a segment's end (the straight push meets the
#: corner's end of the full face exactly).
SLACK = 1e-12


def point_load_sticks(k, point, mu, contact):
    """Whether a single point support at ``point`` (footprint frame) sticks at curvature k.

    The robot drives forwards at curvature ``k``; the point, at ``(D_CENTRE + x, y)`` in
    R, moves along ``(1 - k y, k (D_CENTRE + x))``. The contact force is that direction
    through the point; the face is the line ``x = D_CENTRE - DEPTH / 2`` of R.
    """
    px, py = D_CENTRE + point[0], point[1]
    face_x = D_CENTRE - DEPTH / 2
    dx, dy = 1.0 - k * py, k * px
    with np.errstate(divide="ignore", invalid="ignore"):
        hit = py + (face_x - px) * dy / dx
    return ((dx > 0) & (np.abs(dy) <= mu * dx)
            & (hit >= contact[0] - SLACK) & (hit <= contact[1] + SLACK))


def library_point_load_interval(point, mu, contact):
    """``compute_curvature_bounds`` of the one-point load, as a membership test on K."""
    load = PressureDistribution.point_supports([point], [1.0], depth=DEPTH, width=WIDTH)
    b = compute_curvature_bounds(PushConfiguration.from_pressure(load, mu, D_CENTRE,
                                                                 contact=contact))
    if not bool(b.feasible):
        return np.zeros(K.shape, bool), np.ones(K.shape, bool)
    lo, hi = float(b.k_min), float(b.k_max)
    inside = (K >= lo) & (K <= hi)
    far = (np.abs(K - lo) > NEAR) & (np.abs(K - hi) > NEAR)
    return inside, far


MUS = [0.05, 0.2, PAPER_MU, 0.8, 2.0]
MU_IDS = [f"mu={mu:.4g}" for mu in MUS]


@pytest.mark.parametrize("mu", MUS, ids=MU_IDS)
@pytest.mark.parametrize("contact", [FULL, SHORT], ids=["full_face", "short_contact"])
def test_the_corner_loads_leave_at_most_the_straight_push(mu, contact):
    right = point_load_sticks(K, FRONT_RIGHT, mu, contact)
    left = point_load_sticks(K, FRONT_LEFT, mu, contact)
    assert not right[K > 0].any()  # a left turn slides the front-right corner
    assert not left[K < 0].any()  # a right turn slides the front-left corner
    both = K[right & left]
    if contact == FULL:
        assert both.tolist() == [0.0, 0.0]  # the grid's 0 and the exact 0
    else:
        assert both.size == 0  # the front-right corner's centre line misses the contact
    # the library's bounds of the same one-point loads agree with the hand-written test
    for point, hand in ((FRONT_RIGHT, right), (FRONT_LEFT, left)):
        inside, far = library_point_load_interval(point, mu, contact)
        assert np.array_equal(inside[far], hand[far])


@pytest.mark.parametrize("mu", MUS, ids=MU_IDS)
def test_nothing_known_gives_the_straight_push_only_on_a_full_face(mu):
    full = compute_unknown_load_bounds(
        PushConfiguration(mu, D_CENTRE, depth=DEPTH, width=WIDTH),
        centre_region="footprint")
    assert (float(full.k_min), float(full.k_max)) == (0.0, 0.0)
    assert full.regime == "single_curvature"
    # every centre line of the footprint crosses the full face: the straight push
    # sticks for a point load anywhere on it
    x, y = np.meshgrid(np.linspace(-DEPTH / 2, DEPTH / 2, 5), np.linspace(*FULL, 9))
    assert point_load_sticks(0.0, (x.ravel(), y.ravel()), mu, FULL).all()


@pytest.mark.parametrize("mu", MUS, ids=MU_IDS)
def test_nothing_known_with_a_shorter_contact_is_infeasible(mu):
    short = compute_unknown_load_bounds(
        PushConfiguration(mu, D_CENTRE, depth=DEPTH, width=WIDTH, contact=SHORT),
        centre_region="footprint")
    assert not bool(short.feasible)
    assert short.regime == "infeasible"
    assert np.isnan(float(short.k_min)) and np.isnan(float(short.k_max))
