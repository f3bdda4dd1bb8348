"""The shots' coarse pass tests samples in rounds: the verdict of testing every sample.

Candidate paths (arcs and straights of a few metres from random poses) in a workspace
with ellipses, for the box's two footprints (its faces 0 and 1) tested together and at
two sample spacings: a path is free when all its samples are, which
``Scene.paths_free`` of all of ``sample_paths``'s samples says at once. Then long paths
among many small ellipses, sampled 2 m apart, so that some path is blocked at one
sample only, beyond the first round: a round that missed a sample would call it free.
"""

import numpy as np

from motioncone.cases import PAPER_PUSH
from motioncone.planning import EllipticalObstacle
from motioncone.planning.paths import SampleRuns, sample_paths
from motioncone.planning.reposition import face_pushes
from motioncone.planning.search import COARSE_FIRST, _coarse_free, make_scene
from motioncone.planning.world import footprint_of

OBSTACLES = [EllipticalObstacle(0.5, 0.2, 0.4, 0.2, 0.3), EllipticalObstacle(-1.0, -1.2, 0.3, 0.5)]


def _paths(rng, n):
    starts = [(float(rng.uniform(-2, 2)), float(rng.uniform(-2, 2)),
               float(rng.uniform(-np.pi, np.pi))) for _ in range(n)]
    pieces = [[(float(rng.choice([0.32, 0.0, -0.32])), float(rng.uniform(0.0, 2.5)))
               for _ in range(int(rng.integers(1, 4)))] for _ in range(n)]
    return starts, pieces


def test_rounds_along_the_paths_give_the_verdict_of_every_sample():
    rng = np.random.default_rng(5)
    scenes = [make_scene(OBSTACLES, (-3, 3, -3, 3), footprint_of(p), 0.01)
              for p in face_pushes(PAPER_PUSH)[:2]]
    starts, pieces = _paths(rng, 60)
    parts = [(scenes[0], 0, 25), (scenes[1], 25, 60)]
    for steps in ([0.3, 0.3], [0.3, 0.05]):
        got = _coarse_free(starts, pieces, steps, parts)
        want = []
        for (scene, a, b), step in zip(parts, steps, strict=True):
            want += scene.paths_free(*sample_paths(starts[a:b], pieces[a:b], step)).tolist()
        assert got == want
        assert 0 < sum(got) < len(got)  # both verdicts occur


def test_a_path_blocked_at_one_sample_in_a_later_round_is_blocked():
    rng = np.random.default_rng(9)
    dots = [EllipticalObstacle(float(x), float(y), 0.06, 0.06)
            for x, y in rng.uniform(-25, 25, (400, 2))]
    scene = make_scene(dots, (-60, 60, -60, 60), footprint_of(PAPER_PUSH), 0.01)
    starts = [(float(x), float(y), float(t)) for x, y, t in
              zip(*rng.uniform(-5, 5, (2, 300)), rng.uniform(-np.pi, np.pi, 300), strict=True)]
    pieces = [[(float(rng.choice([0.05, 0.0, -0.05])), float(rng.uniform(4, 9)))
               for _ in range(3)] for _ in range(300)]
    poses, sizes = sample_paths(starts, pieces, 2.0)
    hits = [np.flatnonzero(~ok) for ok in
            np.split(scene.free_each(poses), np.cumsum(sizes)[:-1])]
    assert any(h.size == 1 and h[0] >= COARSE_FIRST for h in hits)  # the case in point
    got = _coarse_free(starts, pieces, [2.0], [(scene, 0, len(pieces))])
    assert got == [h.size == 0 for h in hits]


def test_a_range_of_samples_is_that_range_of_all_the_samples():
    rng = np.random.default_rng(6)
    starts, pieces = _paths(rng, 12)
    runs = SampleRuns.of(starts, pieces, 0.2)
    whole = np.split(sample_paths(starts, pieces, 0.2)[0], np.cumsum(runs.sizes)[:-1])
    ids = np.array([0, 3, 4, 9, 11])
    poses, take = runs.part(ids, 5, 17)
    np.testing.assert_array_equal(take, [min(len(whole[i]), 17) - min(len(whole[i]), 5)
                                         for i in ids])
    np.testing.assert_array_equal(poses, np.concatenate([whole[i][5:17] for i in ids]))
