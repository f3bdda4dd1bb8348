"""The planners test the true shapes: the robot's footprint and the box as rectangles.

Independent truth is shapely 2 (GEOS) on the same shapes (tests/true_shapes.py): discs
as buffered points, ellipses as circumscribing polygons, the footprint and the box as
polygons from their corners.
"""

import numpy as np
import pytest

shapely = pytest.importorskip("shapely", minversion="2.0")

from shapely.geometry import Point  # noqa: E402

from motioncone.cases import PAPER_PUSH, PAPER_START, PAPER_WORKSPACE  # noqa: E402
from motioncone.planning import EllipticalObstacle  # noqa: E402
from motioncone.planning.reposition import (  # noqa: E402
    plan_repositioning_push,
    repositioning_path,
)
from motioncone.planning.search import plan_push_path  # noqa: E402
from motioncone.planning.world import (  # noqa: E402
    GOAL_HEADING_TOL,
    PolygonalObstacle,
    as_obstacles,
    discs_free,
    footprint_of,
    heading_error,
    poses_free,
)
from tests.test_reposition import (  # noqa: E402
    HUSKY_FOOTPRINT,
    assert_pushes_valid,
    assert_repositioning_is_clear,
)
from tests.true_shapes import ellipse_polygon, overlaps  # noqa: E402

ELLIPSE = EllipticalObstacle(0.0, 0.0, 0.5, 0.15, 0.0)


def test_a_disc_overlapping_an_ellipse_is_not_free():
    """The disc of 0.59 m at (0.7707, 0.5233) reaches 31 mm into the 0.5 x 0.15 ellipse:
    the grown-semi-axes test called it free."""
    centre = Point(0.7707, 0.5233)
    inscribed = shapely.affinity.scale(Point(0, 0).buffer(1.0, 1024), 0.5, 0.15)
    assert centre.buffer(0.59, 1024).intersection(inscribed).area > 0  # shapely: overlap
    assert 0.59 - inscribed.exterior.distance(centre) > 0.030
    assert not discs_free(np.array([[0.7707, 0.5233]]), 0.59, [ELLIPSE], None)
    # a disc 1 mm short of touching is free, 1 mm past it is not
    d = inscribed.exterior.distance(centre)  # inscribed: 1e-6 m below the true distance
    assert discs_free(np.array([[0.7707, 0.5233]]), d - 1e-3, [ELLIPSE], None)
    assert not discs_free(np.array([[0.7707, 0.5233]]), d + 1e-3, [ELLIPSE], None)


def test_the_husky_and_its_box_are_tested_as_rectangles():
    """At heading -pi/2 at that point the Husky's footprint overlaps the ellipse (43 mm);
    rotated a quarter turn it is clear; shapely agrees at random poses."""
    fp = footprint_of(PAPER_PUSH)
    assert np.allclose([*fp.robot_centre, *fp.robot_half], HUSKY_FOOTPRINT)
    pose = np.array([[0.7707, 0.5233, -np.pi / 2]])
    assert not poses_free(pose, fp, [ELLIPSE], None, box=False)[0]
    assert overlaps(pose, HUSKY_FOOTPRINT[:2], HUSKY_FOOTPRINT[2:], [ELLIPSE], None).size
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-2, 2, 400), rng.uniform(-2, 2, 400),
                             rng.uniform(-np.pi, np.pi, 400)])
    square = PolygonalObstacle([[0.5, -1.5], [1.2, -1.5], [1.2, -0.8], [0.5, -0.8]])
    obstacles = [ELLIPSE, square]
    ws = (-2.2, 2.2, -2.2, 2.2)
    mine = poses_free(poses, fp, obstacles, ws)
    hits = set(overlaps(poses, HUSKY_FOOTPRINT[:2], HUSKY_FOOTPRINT[2:], obstacles, ws,
                        tol=0.0).tolist())
    hits |= set(overlaps(poses, (0.66, 0.0), (0.16, 0.24), obstacles, ws, tol=0.0).tolist())
    truth = np.ones(len(poses), bool)
    truth[list(hits)] = False
    assert 50 < truth.sum() < 350 and np.array_equal(mine, truth)


def test_a_plan_goes_round_a_polygon_and_ellipses_with_the_true_shapes():
    wall = PolygonalObstacle([[-0.6, -0.2], [-0.2, -0.2], [-0.2, 1.6], [-0.6, 1.6]])
    obstacles = [wall, EllipticalObstacle(1.0, -1.2, 0.3, 0.2, 0.4)]
    p = plan_repositioning_push(PAPER_PUSH, PAPER_START, (1.5, 0.5), workspace=PAPER_WORKSPACE,
                                obstacles=obstacles)
    assert p.success
    assert_pushes_valid(p, obstacles, PAPER_WORKSPACE)
    for rep in p.repositionings:
        assert_repositioning_is_clear(rep, obstacles, PAPER_WORKSPACE)
    # the straight push would have run the box into the polygon
    assert overlaps(np.array([[x, 1.0, 0.0] for x in np.linspace(-2, 1, 300)]), (0.66, 0.0),
                    (0.16, 0.24), [wall], None).size


@pytest.mark.parametrize("gap", [0.35, 1.3])
def test_a_box_facing_a_wall_is_reached_from_its_sides(gap):
    """The box's face 0.35 m from the wall: no room to turn in place beside it; a reverse
    arc after backing off and before the approach reaches the side faces."""
    import motioncone.planning.reposition as reposition
    box = np.array([0.0, 3.0 - gap - 0.16, np.pi / 2])
    for to in (1, 3):
        r = repositioning_path(PAPER_PUSH, box, 0, to, workspace=PAPER_WORKSPACE)
        assert r is not None
        assert_repositioning_is_clear(r, (), PAPER_WORKSPACE)
    saved = reposition.MANOEUVRE_TURNS
    try:
        reposition.MANOEUVRE_TURNS = ()
        plain = repositioning_path(PAPER_PUSH, box, 0, 1, workspace=PAPER_WORKSPACE)
    finally:
        reposition.MANOEUVRE_TURNS = saved
    assert (plain is None) == (gap < 0.5)


def test_a_goal_pose_modulo_pi_takes_the_nearer_heading():
    goal = np.array([0.0, -1.0, np.pi / 2])
    turned = goal + np.array([0.0, 0.0, np.pi])
    as_given = plan_push_path(PAPER_PUSH, PAPER_START, turned, workspace=(-8, 8, -8, 8))
    either = plan_push_path(PAPER_PUSH, PAPER_START, turned, workspace=(-8, 8, -8, 8),
                            goal_symmetry="pi")
    assert as_given.success and either.success
    assert either.path.length <= as_given.path.length
    for r, sym in ((as_given, None), (either, "pi")):
        end = r.path.object_poses(0.01)[-1]
        assert np.allclose(end[:2], goal[:2], atol=1e-7)
        assert heading_error(end[2], turned[2], sym) < 1e-7
    assert heading_error(np.pi / 2 + 0.1, -np.pi / 2, "pi") == pytest.approx(0.1)
    assert heading_error(np.pi / 2 + 0.1, -np.pi / 2) == pytest.approx(np.pi - 0.1)
    assert heading_error(0.3, np.pi / 2, "half_pi") == pytest.approx(0.3)
    assert GOAL_HEADING_TOL == pytest.approx(np.radians(5))


def test_obstacles_from_rows_and_vertices():
    ell, poly = as_obstacles([(0, 1, 0.3, 0.2, 0.0), [[0, 0], [1, 0], [0, 1]]])
    assert isinstance(ell, EllipticalObstacle) and isinstance(poly, PolygonalObstacle)
    with pytest.raises(ValueError, match="counter-clockwise"):
        as_obstacles([[[0, 0], [0, 1], [1, 0]]])
    with pytest.raises(ValueError, match="goal_symmetry"):
        heading_error(0.0, 0.0, "square")


def test_the_circumscribing_ellipse_polygon_contains_the_ellipse():
    e = ellipse_polygon(0.3, -0.2, 0.5, 0.15, 0.7)
    t = np.linspace(0, 2 * np.pi, 2000)
    c, s = np.cos(0.7), np.sin(0.7)
    x, y = 0.5 * np.cos(t), 0.15 * np.sin(t)
    pts = shapely.points(0.3 + c * x - s * y, -0.2 + s * x + c * y)
    assert shapely.covers(e, pts).all()
