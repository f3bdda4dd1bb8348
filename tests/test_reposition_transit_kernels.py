"""The repositioning's transit tests: the footprint against one box, dense poses, arcs.

The robot's footprint is tested against the box by a one-polygon kernel: its verdicts are
checked against shapely's distances, and against :func:`rectangles_clear_of_polygons`
(whose arithmetic it shares). Several pose sequences made dense in one step must give
each sequence's own dense poses, no footprint point moving more than 2 pad between
neighbours. A manoeuvre's arcs tested at once must give the arc that trying them one by
one, in their order, gives. The way round the box must be the shorter free one of the two
(both tested), and a grid route's graph the COO matrix of its kept edges.
"""

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from motioncone.cases import PAPER_PUSH
from motioncone.planning import reposition
from motioncone.planning.collision import (
    ConvexPolygon,
    clear_of_polygon_rows,
    rectangle_corners,
    rectangles_clear_of_polygons,
)
from motioncone.planning.paths import advance
from motioncone.planning.search import make_scene, sweep_step
from motioncone.planning.world import footprint_of

BOX_HALF = (0.16, 0.24)


def _rectangles(rng, n):
    centres = rng.uniform(-1.2, 1.2, (n, 2))
    headings = rng.uniform(-np.pi, np.pi, n)
    return centres, headings


@pytest.mark.parametrize("clearance", [0.0, 0.01, 0.2])
def test_one_box_kernel_agrees_with_shapely_and_with_the_general_test(clearance):
    rng = np.random.default_rng(3)
    centres, headings = _rectangles(rng, 400)
    half = (0.4925, 0.335)
    box = ConvexPolygon(rectangle_corners(np.array([0.1, -0.2]), 0.7, BOX_HALF))
    got = clear_of_polygon_rows(centres[:, 0].copy(), centres[:, 1].copy(), np.cos(headings),
                                np.sin(headings), half, box, clearance)
    general = rectangles_clear_of_polygons(centres, headings, half, [box], clearance)
    np.testing.assert_array_equal(got, general)
    robots = [Polygon(c) for c in rectangle_corners(centres, headings, half)]
    ref = shapely.distance(robots, Polygon(box.vertices))
    assert got[ref >= clearance + 1e-9].all()
    assert not got[ref < clearance - 1e-9].any()
    assert got.any() and not got.all()  # both verdicts occur


def test_one_box_kernel_far_rectangles_are_clear_without_tests():
    box = ConvexPolygon(rectangle_corners(np.zeros(2), 0.0, BOX_HALF))
    x = np.array([5.0, -5.0])
    ok = clear_of_polygon_rows(x, np.zeros(2), np.ones(2), np.zeros(2), (0.5, 0.3), box, 0.1)
    assert ok.tolist() == [True, True]


@pytest.fixture(scope="module")
def transit():
    prints = footprint_of(PAPER_PUSH)
    _, pad = sweep_step(prints, 0.0, None)
    scene = make_scene([], (-3.0, 3.0, -3.0, 3.0), prints, pad)
    return reposition._transit_of(scene, prints, 0.05, 0.1)


def test_dense_many_gives_each_sequences_dense_poses(transit):
    rng = np.random.default_rng(5)
    groups = [rng.normal(size=(int(k), 3)) * s
              for k, s in zip(rng.integers(1, 6, 40), rng.choice([1e-3, 0.05, 0.5], 40),
                              strict=True)]
    poses, sizes = transit.dense_many(groups)
    own = [transit.dense(g) for g in groups]
    assert sizes.tolist() == [o.shape[0] for o in own]
    np.testing.assert_array_equal(poses, np.vstack(own))
    # within each sequence no footprint point moves more than 1.8 pad between neighbours
    at = np.cumsum(sizes) - sizes
    for start, size, g in zip(at, sizes, groups, strict=True):
        run = poses[start:start + size]
        d = np.diff(run, axis=0)
        move = np.hypot(d[:, 0], d[:, 1]) + transit.reach * np.abs(d[:, 2])
        assert (move <= 1.8 * transit.pad * (1 + 1e-9)).all()
        np.testing.assert_array_equal(run[[0, -1]], g[[0, -1]])


def _one_by_one(robot, back, c, tr, box):
    """The manoeuvre by trying each arc in turn (each turn, left then right)."""
    for turn in reposition.MANOEUVRE_TURNS:
        for side in (1.0, -1.0):
            s = np.linspace(0.0, -turn * reposition.MANOEUVRE_RADIUS,
                            max(2, int(np.ceil(turn * reposition.MANOEUVRE_RADIUS / tr.step))
                                + 1))
            arc = advance(back[-1], side / reposition.MANOEUVRE_RADIUS, s)
            if reposition._turn_free(arc[-1], c, tr) and tr.free(arc, box):
                return np.vstack([back, arc[1:]])
    return None


def test_manoeuvre_arcs_at_once_give_the_arc_of_one_by_one(transit, monkeypatch):
    monkeypatch.setattr(reposition, "_pivot", lambda *a: None)  # the arcs alone
    rng = np.random.default_rng(11)
    chosen = set()
    for _ in range(40):
        # a box near a corner of the workspace, the robot on a random face of it
        box = np.array([rng.uniform(1.2, 1.9), rng.uniform(-1.9, 1.9), rng.uniform(-3, 3)])
        face = int(rng.integers(4))
        robot = reposition.robot_from_box(box, face, transit.scene.footprint.box_centre)
        back = reposition._straight(robot, -reposition._backoff(robot, box[:2],
                                                                  transit.standoff),
                                    transit.step)
        got = reposition._manoeuvre(robot, back, box[:2], transit, box)
        ref = _one_by_one(robot, back, box[:2], transit, box)
        assert (got is None) == (ref is None)
        if ref is not None:
            np.testing.assert_array_equal(got, ref)
            chosen.add(ref.shape[0] - back.shape[0])
        else:
            chosen.add(None)
    assert len(chosen) >= 3  # several different arcs (and no arc) were the answer


def test_one_polygons_gaps_a_vertex_at_a_time_are_the_axis_reductions():
    from motioncone.planning import collision

    rng = np.random.default_rng(7)
    poly = collision._stack((ConvexPolygon(rectangle_corners(np.array([0.1, 0.2]), 0.3,
                                                             BOX_HALF)),))
    n = 500
    h = rng.uniform(-3, 3, n)
    r = collision._Rects((n,), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), np.cos(h),
                         np.sin(h), np.full(n, 0.49), np.full(n, 0.33))
    np.testing.assert_array_equal(collision._gaps_to_one(r, poly),
                                  collision._polygon_gaps(r, poly))


def test_grid_route_graph_is_the_coo_matrix_of_the_kept_edges(monkeypatch):
    from scipy.sparse import coo_matrix

    from motioncone.planning import EllipticalObstacle

    prints = footprint_of(PAPER_PUSH)
    _, pad = sweep_step(prints, 0.0, None)
    scene = make_scene([EllipticalObstacle(0.0, 1.2, 0.5, 0.3)], (-3.0, 3.0, -3.0, 3.0),
                       prints, pad)
    tr = reposition._transit_of(scene, prints, 0.05, 0.1)
    made = []
    build = reposition.csr_matrix

    def checked(arg, shape):
        graph = build(arg, shape=shape)
        made.append(graph)
        return graph

    monkeypatch.setattr(reposition, "csr_matrix", checked)
    centre = np.array([0.0, 0.0])
    route = reposition._grid_route(np.array([-1.5, -1.0]), np.array([1.5, 1.4]), centre, tr)
    assert route is not None and len(made) == 1
    gx, gy, disc_free, _, (rows, cols, wts, _, _) = tr.grid
    free = ((np.hypot(gx - centre[0], gy - centre[1]) >= tr.standoff) & disc_free).ravel()
    keep = free[rows] & free[cols]
    ref = coo_matrix((wts[keep] * tr.resolution, (rows[keep], cols[keep])),
                     shape=made[0].shape).tocsr()
    for name in ("indptr", "indices", "data"):
        np.testing.assert_array_equal(getattr(made[0], name), getattr(ref, name))
    assert not free.all()  # the box's disc and the ellipse are taken out


def _both_ways_then_shorter(box, robot_to, tr, back):
    """The way round the box by testing both ways and keeping the shorter free one.

    Also whether both were free and the second the shorter.
    """
    c = np.asarray(box[:2], float)
    ahead = reposition._leave(robot_to, c, tr, box)
    if ahead is None:
        return None, False
    ahead = ahead[::-1]
    a, b = back[-1, :2], ahead[0, :2]
    routes = [reposition._onto(reposition._round(a, b, c, sense, tr.step), float(back[-1, 2]),
                               float(ahead[0, 2])) for sense in (1, -1)]
    free = [tr.free(r, box) for r in routes]
    lengths = [reposition._length(r[:, :2]) for r in routes]
    best = None
    for r, ok, length in zip(routes, free, lengths, strict=True):
        if ok and (best is None or length < best[1]):
            best = (r, length)
    return None if best is None else best[0], all(free) and lengths[1] < lengths[0]


def test_round_way_is_the_shorter_free_way_round():
    from motioncone.planning import EllipticalObstacle

    prints = footprint_of(PAPER_PUSH)
    _, pad = sweep_step(prints, 0.0, None)
    scene = make_scene([EllipticalObstacle(0.9, 0.0, 0.3, 0.25)], (-3.0, 3.0, -3.0, 3.0),
                       prints, pad)
    tr = reposition._transit_of(scene, prints, 0.05, 0.1)
    rng = np.random.default_rng(4)
    senses, cases = set(), set()
    for _ in range(40):
        box = np.array([rng.uniform(-1.2, -0.2), rng.uniform(-0.8, 0.8), rng.uniform(-3, 3)])
        off = prints.box_centre
        start, goal = rng.choice(4, 2, replace=False)
        robot = reposition.robot_from_box(box, int(start), off)
        robot_to = reposition.robot_from_box(box, int(goal), off)
        back = reposition._leave(robot, box[:2], tr, box)
        ref, second = (None, False) if back is None else _both_ways_then_shorter(
            box, robot_to, tr, back)
        cases.add("both free, the second shorter" if second else "")
        if ref is None:
            continue  # no way off, or none round: the grid route's turn
        got = reposition._round_way(box, robot_to, tr, back)
        assert got is not None
        np.testing.assert_array_equal(got[back.shape[0]: back.shape[0] + ref.shape[0] - 1],
                                      ref[1:])
        senses.add(bool(np.sum(np.diff(ref[:, 2])) > 0))
    assert senses == {True, False}  # both ways round were the answer
    assert "both free, the second shorter" in cases
