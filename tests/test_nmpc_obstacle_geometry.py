"""The NMPC's obstacle geometry: discs covering rectangles, discs held clear of ellipses.

Checked against separate formulations: the distance of a point to a rectangle in closed
form, the point-to-ellipse distance of :mod:`motioncone.planning.collision`, and the
exact rectangle-against-ellipse test of :func:`motioncone.planning.world.poses_free`.
"""

import math

import numpy as np
import pytest

from motioncone.cases import PAPER_PUSH
from motioncone.planning.closed_loop import obstacle_clearance
from motioncone.planning.collision import point_ellipse_distances
from motioncone.planning.world import (
    EllipticalObstacle,
    Shapes,
    cover_rectangle,
    footprint_of,
    poses_free,
)


def _to_rectangle(points, centre, half):
    """Distance of points to the rectangle (closed form; 0 inside)."""
    d = np.abs(np.asarray(points) - centre) - half
    return np.hypot(*np.maximum(d, 0.0).T)


@pytest.mark.parametrize("half, excess", [((0.5, 0.3), 0.08), ((0.3, 0.5), 0.05),
                                          ((0.4925, 0.335), 0.08), ((0.16, 0.24), 0.02),
                                          ((1.0, 0.05), 0.03)])
def test_the_discs_cover_the_rectangle_and_reach_out_by_the_excess(half, excess):
    centre = np.array([0.0075, -0.2])
    cover = cover_rectangle(centre, half, excess)
    # every point of the rectangle (a fine grid, its edges and corners included) in a disc
    u = np.linspace(-1.0, 1.0, 201)
    pts = centre + np.stack(np.meshgrid(u * half[0], u * half[1]), -1).reshape(-1, 2)
    near = np.hypot(*(pts[:, None, :] - cover.centres[None]).transpose(2, 0, 1)).min(1)
    assert near.max() <= cover.radius + 1e-12
    # the farthest point of a disc from the rectangle: the excess stated, within the asked
    phi = np.linspace(0.0, 2.0 * np.pi, 4001)
    rim = (cover.centres[:, None, :] + cover.radius
           * np.stack([np.cos(phi), np.sin(phi)], -1)[None]).reshape(-1, 2)
    out = _to_rectangle(rim, centre, half).max()
    assert out == pytest.approx(cover.excess, abs=1e-6)
    assert cover.excess <= excess


def test_a_square_takes_one_disc_or_four():
    """A square of half size h: one disc reaches (sqrt 2 - 1) h out, a 2 x 2 grid half that;
    any 1 x 2 or 2 x 1 grid reaches farther than one disc."""
    h = 0.4
    one, four = (math.sqrt(2) - 1) * h, (math.sqrt(2) - 1) * h / 2
    assert len(cover_rectangle((0, 0), (h, h), one + 1e-9).centres) == 1
    c = cover_rectangle((0, 0), (h, h), one - 1e-6)
    assert len(c.centres) == 4 and c.excess == pytest.approx(four)
    assert c.radius == pytest.approx(h / math.sqrt(2))


def test_bad_covers_name_what_is_wrong():
    with pytest.raises(ValueError, match="excess"):
        cover_rectangle((0, 0), (0.5, 0.3), 0.0)
    with pytest.raises(ValueError, match="excess must be at least"):
        cover_rectangle((0, 0), (5.0, 5.0), 1e-3)
    with pytest.raises(ValueError, match="half"):
        cover_rectangle((0, 0), (0.5, -0.3), 0.05)
    with pytest.raises(ValueError, match="shape"):
        cover_rectangle((0, 0, 0), (0.5, 0.3), 0.05)


@pytest.mark.parametrize("a, b, r", [(0.3, 0.2, 0.59), (0.6, 0.1, 0.2), (0.3, 0.3, 0.25),
                                     (0.2, 0.5, 0.05), (0.4, 0.25, 0.0)])
def test_the_disc_ellipse_holds_every_overlapping_centre_by_its_excess(a, b, r):
    """On the containing ellipse a disc is clear of the obstacle, and the largest gap (the
    excess) is the one stated: the point-to-ellipse distance less r, all round."""
    e = EllipticalObstacle(0.0, 0.0, a, b)
    big_a, big_b, excess = e.disc_axes(r)
    phi = np.linspace(0.0, 2.0 * np.pi, 20001)
    x, y = big_a * np.cos(phi), big_b * np.sin(phi)
    gap = point_ellipse_distances(x[None], y[None], np.array([a]), np.array([b]))[0] - r
    assert gap.min() >= -1e-9  # conservative: touching at most
    assert gap.min() <= 1e-6  # tight: it touches somewhere
    assert gap.max() == pytest.approx(excess, abs=1e-6)
    if a == b:
        assert (big_a, big_b, excess) == pytest.approx((a + r, a + r, 0.0))
    # the grown semi-axes (a + r, b + r) are not conservative off the axes
    if a != b and r > 0:
        grown = point_ellipse_distances(((a + r) * np.cos(phi))[None],
                                        ((b + r) * np.sin(phi))[None],
                                        np.array([a]), np.array([b]))[0] - r
        assert grown.min() < -1e-4


def test_the_disc_level_is_clear_where_it_says_so_for_a_turned_ellipse():
    rng = np.random.default_rng(3)
    e = EllipticalObstacle(0.4, -0.3, 0.5, 0.15, 0.7)
    r = 0.3
    pts = rng.uniform(-1.5, 1.5, (4000, 2)) + [0.4, -0.3]
    level = e.disc_level(pts[:, 0], pts[:, 1], r)
    clear = obstacle_clearance(pts, r, [e])
    assert clear[level >= 1.0].min() >= -1e-9
    # and it gives up no more than its excess
    assert (level[clear >= e.disc_axes(r)[2] + 1e-9] >= 1.0).all()


def _nmpc_rows(mpc, poses):
    """The NMPC's obstacle constraint rows g (<= 0: held) at robot poses, (n, rows)."""
    import casadi as ca

    from motioncone.planning.mpc import _path

    s = ca.SX.sym("s", 5)
    g, _ = _path(ca, s, mpc.problem, mpc.problem.offset, (0.0, 0.0))
    f = ca.Function("g", [s], [ca.vertcat(*g)])
    states = np.hstack([poses, np.zeros((len(poses), 2))])
    return np.asarray(f.map(len(poses))(states.T)).T


def test_the_nmpc_keeps_the_true_rectangles_clear_and_gives_up_only_its_excess():
    """Robot poses round a turned ellipse: where every constraint of the NMPC holds, the
    robot's footprint and the box (exact rectangles) are clear of it; where both are
    farther than the coverings' and the ellipse's excesses, every constraint holds."""
    pytest.importorskip("casadi")
    from motioncone.planning.mpc import StablePushingMPC

    push = PAPER_PUSH
    shapes = footprint_of(push)
    e = EllipticalObstacle(1.0, 0.5, 0.4, 0.2, 0.4)
    mpc = StablePushingMPC(push, obstacles=[e], footprint=shapes, horizon=1,
                           sticking=False, cover_excess=0.05)
    prob = mpc.problem
    assert len(prob.robot_discs) > 1 and len(prob.box_discs) > 1
    rng = np.random.default_rng(7)
    poses = np.column_stack([rng.uniform(-1.0, 2.5, 3000), rng.uniform(-1.2, 2.2, 3000),
                             rng.uniform(-np.pi, np.pi, 3000)])
    held = (_nmpc_rows(mpc, poses) <= 0.0).all(axis=1)
    free = poses_free(poses, shapes, [e], None)
    assert held.any() and (~held).any()
    assert free[held].all()
    margin = 0.05 + max(e.disc_axes(r)[2] for *_, r in prob.robot_discs + prob.box_discs)
    assert held[poses_free(poses, shapes, [e], None, clearance=margin + 1e-9)].all()


def test_a_footprint_or_radii_not_both():
    pytest.importorskip("casadi")
    from motioncone.planning.mpc import StablePushingMPC

    with pytest.raises(ValueError, match="robot_radius"):
        StablePushingMPC(PAPER_PUSH, footprint=footprint_of(PAPER_PUSH), robot_radius=0.5,
                         horizon=1)
    with pytest.raises(ValueError, match="footprint must be a Shapes"):
        StablePushingMPC(PAPER_PUSH, footprint=(0, 0, 1, 1), horizon=1)
    with pytest.raises(ValueError, match="cover_excess"):
        StablePushingMPC(PAPER_PUSH, footprint=footprint_of(PAPER_PUSH), cover_excess=0.0,
                         horizon=1)
    one = StablePushingMPC(PAPER_PUSH, horizon=1)
    assert one.problem.radii == pytest.approx((0.59, 0.5 * math.hypot(0.32, 0.48)))
    assert isinstance(footprint_of(PAPER_PUSH), Shapes)


def test_obstacle_levels_are_the_nlps_own_obstacle_constraints():
    """``obstacle_levels`` below 1 exactly where some obstacle row of the NLP is violated
    (the rows evaluated by CasADi from the built problem), and the least row is 1 - level."""
    pytest.importorskip("casadi")
    from motioncone.planning.mpc import StablePushingMPC

    obstacles = [EllipticalObstacle(1.0, 0.5, 0.4, 0.2, 0.4),
                 EllipticalObstacle(-0.5, 1.5, 0.2, 0.2)]
    mpc = StablePushingMPC(PAPER_PUSH, obstacles=obstacles, footprint=footprint_of(PAPER_PUSH),
                           horizon=1, sticking=False)
    rng = np.random.default_rng(3)
    poses = np.column_stack([rng.uniform(-1.5, 2.5, 2000), rng.uniform(-1.0, 2.5, 2000),
                             rng.uniform(-np.pi, np.pi, 2000)])
    levels = mpc.obstacle_levels(poses)
    rows = _nmpc_rows(mpc, poses)
    assert (levels < 1).any() and (levels >= 1).any()
    np.testing.assert_allclose(1.0 - levels, rows.max(axis=1), rtol=1e-12, atol=1e-12)
    assert mpc.obstacle_levels(poses.reshape(40, 50, 3)).shape == (40, 50)
    assert np.isinf(StablePushingMPC(PAPER_PUSH, horizon=1).obstacle_levels(poses)).all()
    with pytest.raises(ValueError, match="robot_W"):
        mpc.obstacle_levels([0.0, 1.0])


#: A random scene whose second push passes an ellipse nearer than the NMPC's discs allow.
CLOSE_START = (-0.19926436590700725, -1.7470115002070714, 2.933538936438948)
CLOSE_GOAL = (-1.3778721722083058, 1.6966424351586475)
CLOSE_OBSTACLES = [EllipticalObstacle(-1.2881006427505297, -0.5368660983695217,
                                      0.47701485399844035, 0.3524257635022533,
                                      1.6278957914701557),
                   EllipticalObstacle(1.5179793705564943, 0.01852627482356528,
                                      0.18941819542696597, 0.1958988858471738,
                                      2.257059718156557)]


@pytest.mark.slow
def test_a_push_the_nmpcs_discs_refuse_is_tracked_along_its_path_and_delivered():
    """The plan (exactly clear) passes an ellipse closer than the NMPC's covering discs
    reach: that phase is tracked by the path's tracker, the others by the NMPC."""
    pytest.importorskip("casadi")
    from motioncone.planning.execute import execute_plan
    from motioncone.planning.mpc import StablePushingMPC
    from motioncone.planning.reposition import face_pushes, plan_repositioning_push
    from motioncone.planning.run import NMPCPhaseTracking

    workspace = (-3.0, 3.0, -3.0, 3.0)
    plan = plan_repositioning_push(PAPER_PUSH, CLOSE_START, CLOSE_GOAL, workspace=workspace,
                                   obstacles=CLOSE_OBSTACLES)
    pushes = face_pushes(PAPER_PUSH)
    refused = [float(StablePushingMPC(pushes[p.face], obstacles=CLOSE_OBSTACLES, horizon=1,
                                      footprint=footprint_of(pushes[p.face]))
                     .obstacle_levels(p.path.sample(0.02)).min()) < 1 for p in plan.phases]
    assert refused.count(True) == 1
    tracking = NMPCPhaseTracking(plan, CLOSE_OBSTACLES)
    run = execute_plan(PAPER_PUSH, plan, controller=tracking, workspace=workspace,
                       obstacles=CLOSE_OBSTACLES, control_period=0.05)
    assert tracking.path_tracked == 1 and len(tracking.controllers) == len(plan.phases) - 1
    assert run.success and run.clear_of_obstacles and run.in_workspace
