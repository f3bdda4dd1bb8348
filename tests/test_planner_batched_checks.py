"""The planners' batched collision tests: several faces' poses in one test, a pivot's turns
in blocks.

Independent truth is shapely 2 (GEOS) on the same shapes (tests/true_shapes.py): the
footprint and the box as polygons from their corners, ellipses as circumscribing polygons
(within 2e-5 m of the ellipse here), and, for a pivot, the full sweep of every turn.
"""

import numpy as np
import pytest

shapely = pytest.importorskip("shapely", minversion="2.0")

from motioncone.cases import PAPER_PUSH  # noqa: E402
from motioncone.planning import EllipticalObstacle  # noqa: E402
from motioncone.planning.reposition import (  # noqa: E402
    PIVOT_BLOCK,
    _first_blocked,
    _transit_of,
    face_pushes,
)
from motioncone.planning.search import free_groups, make_scene  # noqa: E402
from motioncone.planning.world import PolygonalObstacle, footprint_of  # noqa: E402
from tests.true_shapes import obstacle_shape, rectangles  # noqa: E402

WORKSPACE = (-3.0, 3.0, -3.0, 3.0)
OBSTACLES = [EllipticalObstacle(0.4, 0.6, 0.45, 0.2, 0.7),
             EllipticalObstacle(-1.6, -0.9, 0.3, 0.5, -0.3),
             PolygonalObstacle([[1.2, -2.0], [2.2, -1.6], [1.5, -0.9]])]
PAD = 0.05
#: Metres about the clearance where shapely's answer (circumscribing polygons) is not used.
BAND = 1e-4


def true_margins(poses, centre, half):
    """Per pose: the rectangle's least distance to an obstacle and to a wall, metres
    (negative: overlapping, outside)."""
    rects = rectangles(poses, centre, half)
    dist = np.min([shapely.distance(rects, obstacle_shape(o)) for o in OBSTACLES], axis=0)
    dist[np.any([shapely.intersects(rects, obstacle_shape(o)) for o in OBSTACLES],
                axis=0)] = -1.0
    xy = shapely.get_coordinates(rects).reshape(-1, 5, 2)[:, :4]
    x0, x1, y0, y1 = WORKSPACE
    wall = np.min([xy[..., 0] - x0, x1 - xy[..., 0], xy[..., 1] - y0, y1 - xy[..., 1]],
                  axis=0).min(axis=1)
    return dist, wall


def test_the_faces_tested_at_once_are_the_true_shapes():
    """Four faces' footprints (the box seen from each side), with and without the box,
    in one batch: each pose's answer is shapely's, and the one its scene gives alone."""
    rng = np.random.default_rng(7)
    prints = [footprint_of(p) for p in face_pushes(PAPER_PUSH)]
    scenes = [make_scene(OBSTACLES, WORKSPACE, f, PAD) for f in prints]
    parts = []
    for n, scene in enumerate(scenes):
        poses = np.column_stack([rng.uniform(-2.6, 2.6, (2, 60)).T,
                                 rng.uniform(-np.pi, np.pi, 60)])
        parts.append((scene, poses.reshape(2, 30, 3) if n == 1 else poses, n != 3))
    got = free_groups(parts)
    checked = 0
    for (scene, poses, box), free, f in zip(parts, got, prints, strict=True):
        assert free.shape == poses.shape[:-1]
        assert np.array_equal(free, scene.free_each(poses, box=box))
        bodies = [(f.robot_centre, f.robot_half)] + ([(f.box_centre, f.box_half)] if box
                                                      else [])
        margins = [true_margins(poses, c, h) for c, h in bodies]
        dist = np.min([m[0] for m in margins], axis=0)
        wall = np.min([m[1] for m in margins], axis=0)
        truth = (dist >= PAD) & (wall >= PAD)
        sure = (np.abs(dist - PAD) > BAND) & (np.abs(wall - PAD) > BAND)
        assert np.array_equal(free.ravel()[sure], truth[sure])
        checked += int(sure.sum())
        assert 0 < truth.sum() < truth.size  # some free, some not
    assert checked > 200


@pytest.mark.parametrize("heading", [0.0, 0.4])
def test_a_pivots_turns_stop_where_the_full_sweep_first_collides(heading):
    """Near a wall and an ellipse, with the box behind: the first blocked heading of each
    turn in place (either way) is the full sweep's first collision, and shapely finds the
    footprint clear of walls, obstacles and box up to it and not at it."""
    pushes = face_pushes(PAPER_PUSH)
    f = footprint_of(pushes[0])
    scene = make_scene(OBSTACLES[:1], WORKSPACE, f, 0.01)
    tr = _transit_of(scene, f, 0.05, 0.1)
    box = np.array([2.2, 0.3, heading])
    robot = box - np.array([0.66 * np.cos(heading), 0.66 * np.sin(heading), 0.0])
    back = np.linspace(0.0, 0.4, 9)[1:]
    line = robot + back[:, None] * -np.array([np.cos(heading), np.sin(heading), 0.0])
    angles = np.linspace(0.0, 5.9, 600)  # blocked in the first block and in later ones
    first = _first_blocked(line, angles, tr, box)
    for way, sign in enumerate((1.0, -1.0)):
        sweep = np.concatenate([np.repeat(line[:, None, :2], angles.size, axis=1),
                                (line[:, 2:3] + sign * angles)[..., None]], -1)
        ok = tr.free_each(sweep.reshape(-1, 3), box).reshape(line.shape[0], angles.size)
        full = np.where(ok.all(axis=1), angles.size, np.argmin(ok, axis=1))
        assert np.array_equal(first[:, way], full)
        box_shape = rectangles(box[None], (0.0, 0.0), f.box_half)[0]
        for i, k in enumerate(full):
            poses = sweep[i, : min(k + 1, angles.size)]
            dist, wall = true_margins(poses, f.robot_centre, f.robot_half)
            gap = shapely.distance(rectangles(poses, f.robot_centre, f.robot_half), box_shape)
            least = np.minimum(np.minimum(dist, wall), gap)
            assert (least[:k] >= 0.01 - BAND).all()
            if k < angles.size:
                assert least[k] < 0.01 + BAND
    assert (first == angles.size).any()
    assert ((first > PIVOT_BLOCK) & (first < angles.size)).any()
