"""Shortest forward stable-pushing paths: the analytic words (Dubins-like arcs and lines
within the curvature bounds) against a brute-force search, known paths, symmetries and
scaling, the object's goal; the lattice search around obstacles, its failures, bad input.
"""

import itertools
import math

import numpy as np
import pytest
from scipy.optimize import least_squares

from motioncone import PushConfiguration, compute_curvature_bounds
from motioncone.cases import PAPER_GOALS, PAPER_MU, PAPER_PUSH, PAPER_START
from motioncone.planning.paths import (
    PathSegment,
    PushPath,
    advance,
    curvature_limits,
    offset_push_path,
    point_word_lengths,
    pose_word_lengths,
    sample_paths,
    shortest_path_to_point,
    shortest_path_to_pose,
    shortest_push_path,
)

ASYM = (-1.0 / 0.7, 1.0 / 1.3)  # right radius 0.7, left radius 1.3


def push_at(d_ro, y_o=0.0):
    """A push placing the object at ``(d_ro, y_o)`` in R (the bounds are given apart)."""
    return PushConfiguration(PAPER_MU, d_ro, y_o=y_o)


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def random_problems(n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield rng.uniform([-1, -1, -np.pi], [1, 1, np.pi]), rng.uniform([-3, -3, -np.pi],
                                                                          [3, 3, np.pi])


# --- brute force over arc sequences ---------------------------------------------------

def arc_end(pose, k, s):
    """The pose after ``s`` metres at curvature ``k`` (a scalar), the arc written out here."""
    x, y, th = (np.asarray(pose, float)[..., i] for i in range(3))
    s = np.asarray(s, float)
    if k == 0.0:
        out = x + s * np.cos(th), y + s * np.sin(th), th + 0.0 * s
    else:
        out = (x + (np.sin(th + k * s) - np.sin(th)) / k,
               y - (np.cos(th + k * s) - np.cos(th)) / k, th + k * s)
    return np.stack(np.broadcast_arrays(*out), axis=-1)


def chord_end(pose, k, s):
    """The arc's end as its chord, ``s sinc(k s / 2)`` long at the mean heading: exact for
    every turn, the straight line included (no 0 / 0)."""
    pose, s = np.asarray(pose, float), np.asarray(s, float)
    th, turn = pose[..., 2], k * s
    chord = s * np.sinc(turn / (2 * np.pi))
    return np.stack([pose[..., 0] + chord * np.cos(th + turn / 2),
                     pose[..., 1] + chord * np.sin(th + turn / 2), th + turn], axis=-1)


def end_of(start, word, lengths, bounds):
    k = {1: bounds[1], 0: 0.0, -1: bounds[0]}
    pose = np.broadcast_to(np.asarray(start, float), lengths.shape[:-1] + (3,))
    for i, s in enumerate(word):
        pose = arc_end(pose, k[s], lengths[..., i])
    return pose


def end_of_one(start, word, lengths, bounds):
    """:func:`end_of` of one sequence of lengths, in scalar arithmetic (the polish's)."""
    k = {1: bounds[1], 0: 0.0, -1: bounds[0]}
    x, y, th = (float(v) for v in start)
    for s, ell in zip(word, lengths, strict=True):
        c = k[s]
        if c == 0.0:
            x, y = x + ell * math.cos(th), y + ell * math.sin(th)
        else:
            x, y = (x + (math.sin(th + c * ell) - math.sin(th)) / c,
                    y - (math.cos(th + c * ell) - math.cos(th)) / c)
            th = th + c * ell
    return x, y, th


def brute_force(start, goal, bounds, n=21, point=False):
    """Shortest path over every word of 2 or 3 segments: a grid of lengths, then polish."""
    radii = {1: 1 / bounds[1], -1: -1 / bounds[0], 0: 0.0}
    reach = np.hypot(*(np.asarray(goal[:2]) - start[:2])) + 4 * max(radii.values())
    size = 2 if point else 3
    best = np.inf
    for word in itertools.product((1, 0, -1), repeat=size):
        tops = [2 * np.pi * radii[s] if s else reach for s in word]
        grids = np.meshgrid(*[np.linspace(0, t, n) for t in tops], indexing="ij")
        lengths = np.stack([g.ravel() for g in grids], axis=-1)
        end = end_of(start, word, lengths, bounds)
        err = np.hypot(*(end[:, :2] - goal[:2]).T)
        if not point:
            err = err + np.abs(wrap(end[:, 2] - goal[2]))
        for i in np.argsort(err)[:3]:

            def residual(x, word=word):
                ex, ey, eth = end_of_one(start, word, x, bounds)
                r = [ex - goal[0], ey - goal[1]]
                return np.array(r if point else r + [float(wrap(eth - goal[2]))])

            sol = least_squares(residual, lengths[i], bounds=(0, np.inf), xtol=1e-14,
                                ftol=1e-14, gtol=1e-14)
            if np.max(np.abs(sol.fun)) < 1e-9:
                best = min(best, sol.x.sum())
    return best


def test_advance_is_the_arc_written_out():
    """The planner's kernel against the arc's closed form and its chord form; the chord
    also where the turn is too small for the closed form (it cancels there)."""
    rng = np.random.default_rng(3)
    poses, s = rng.uniform(-3, 3, (50, 3)), rng.uniform(0, 4, 50)
    for k in (-1.7, -0.3, 0.0, 0.25, 2.0):
        np.testing.assert_allclose(advance(poses, k, s), arc_end(poses, k, s), atol=1e-12)
        np.testing.assert_allclose(advance(poses, k, s), chord_end(poses, k, s), atol=1e-12)
    for k in (2.4e-10, -2.4e-10, 1e-13):  # turns below 1e-9 rad: to rounding
        np.testing.assert_allclose(advance(poses, k, s), chord_end(poses, k, s), rtol=0,
                                   atol=1e-14)


@pytest.mark.parametrize("seed", range(3))
def test_pose_paths_match_a_brute_force_search_over_arc_sequences(seed):
    for start, goal in random_problems(1, seed):
        path = shortest_path_to_pose(start, goal, ASYM)
        assert np.allclose(path.end[:2], goal[:2], atol=1e-7)
        assert abs(wrap(path.end[2] - goal[2])) < 1e-7
        brute = brute_force(start, goal, ASYM)
        assert path.length <= brute + 1e-6  # no arc sequence is shorter
        assert path.length == pytest.approx(brute, abs=1e-6)  # ... and the search finds it


@pytest.mark.parametrize("seed", range(3))
def test_point_paths_match_a_brute_force_search(seed):
    for start, goal in random_problems(2, 10 + seed):
        path = shortest_path_to_point(start, goal[:2], ASYM)
        assert np.allclose(path.end[:2], goal[:2], atol=1e-7)
        brute = brute_force(start, goal[:2], ASYM, n=60, point=True)
        assert path.length == pytest.approx(brute, abs=1e-6)


def test_every_candidate_word_reaches_the_goal():
    for start, goal in random_problems(20, 99):
        words, lengths = pose_word_lengths(start, goal[None], *ASYM)
        for w, seg in zip(words, lengths[:, 0], strict=True):
            if not np.isnan(seg).any():
                end = end_of(start, w, seg[None], ASYM)[0]
                assert np.allclose(end[:2], goal[:2], atol=1e-9), w
                assert abs(wrap(end[2] - goal[2])) < 1e-9, w
        words, lengths = point_word_lengths(start, goal[None, :2], *ASYM)
        for w, seg in zip(words, lengths[:, 0], strict=True):
            if not np.isnan(seg).any():
                assert np.allclose(end_of(start, w, seg[None], ASYM)[0, :2], goal[:2],
                                   atol=1e-9), w


def test_batched_word_lengths_reach_every_goal_and_match_one_start_at_a_time():
    """Many starts, each with its own bounds and goals, in one call (the planner's batch)."""
    rng = np.random.default_rng(5)
    n, m = 4, 7
    starts = rng.uniform(-3, 3, (n, 3))
    goals = rng.uniform(-3, 3, (n, m, 3))
    k_min, k_max = -rng.uniform(0.3, 2.0, (n, 1)), rng.uniform(0.3, 2.0, (n, 1))
    words, batch = pose_word_lengths(starts[:, None, :], goals, k_min, k_max)
    assert batch.shape == (8, n, m, 3)
    for i in range(n):
        bounds = (float(k_min[i, 0]), float(k_max[i, 0]))
        _, alone = pose_word_lengths(starts[i], goals[i], *bounds)
        np.testing.assert_allclose(batch[:, i], alone, rtol=0, atol=1e-12)
        for w, word in enumerate(words):  # independent: integrate the arcs
            ok = ~np.isnan(batch[w, i]).any(-1)
            end = end_of(starts[i], word, batch[w, i][ok], bounds)
            np.testing.assert_allclose(end[:, :2], goals[i][ok, :2], atol=1e-9)
            assert np.all(np.abs(wrap(end[:, 2] - goals[i][ok, 2])) < 1e-9)


def test_sampling_several_paths_at_once_is_sampling_each():
    rng = np.random.default_rng(8)
    paths = [PushPath(tuple(rng.uniform(-2, 2, 3)),
                      tuple(PathSegment(kind, k, float(rng.uniform(0, 3))) for kind, k in
                            list(zip("LSR", (0.5, 0.0, -0.8), strict=True))[: 1 + i % 3]))
             for i in range(5)]
    poses, sizes = sample_paths([p.start for p in paths],
                                [[(g.curvature, g.length) for g in p.segments] for p in paths],
                                0.1)
    parts = np.split(poses, np.cumsum(sizes)[:-1])
    for p, part in zip(paths, parts, strict=True):
        np.testing.assert_array_equal(part, p.sample(0.1))
        np.testing.assert_allclose(part[-1], p.end, atol=1e-12)  # a closed-form end
        assert np.hypot(*np.diff(part[:, :2], axis=0).T).max() <= 0.1 + 1e-12


# --- known Dubins results (symmetric) ------------------------------------------------

@pytest.mark.parametrize("r", [0.5, 1.0, 3.1])
def test_known_dubins_paths(r):
    b = (-1 / r, 1 / r)
    straight = shortest_path_to_pose((0, 0, 0), (5, 0, 0), b)
    assert straight.word == "S" and straight.length == pytest.approx(5)
    quarter = shortest_path_to_pose((0, 0, 0), (r, r, np.pi / 2), b)
    assert quarter.word == "L" and quarter.length == pytest.approx(np.pi * r / 2)
    right = shortest_path_to_pose((0, 0, 0), (r, -r, -np.pi / 2), b)
    assert right.word == "R" and right.length == pytest.approx(np.pi * r / 2)
    # turning back on the spot: the CCC word of length 7 pi r / 3 beats every CSC word
    back = shortest_path_to_pose((0, 0, 0), (0, 0, np.pi), b)
    assert back.word in ("LRL", "RLR") and back.length == pytest.approx(7 * np.pi * r / 3)
    # the goal close ahead, turned back: LRL through the middle circle (closed form)
    ahead = shortest_path_to_pose((0, 0, 0), (r, 0, np.pi), b)
    assert ahead.word in ("LRL", "RLR")
    if r == 1.0:
        assert ahead.length == pytest.approx(brute_force((0, 0, 0), (r, 0, np.pi), b, n=17))


def test_known_point_paths():
    b = (-1.0, 1.0)
    assert shortest_path_to_point((0, 0, 0), (0, 2), b).word == "L"  # on the turning circle
    assert shortest_path_to_point((0, 0, 0), (0, 2), b).length == pytest.approx(np.pi)
    inside = shortest_path_to_point((0, 0, 0), (0, 1), b)  # inside the left circle: CC
    assert inside.word == "RL" and np.allclose(inside.end[:2], (0, 1))
    assert shortest_path_to_point((0, 0, 0), (1, 1), b).length == pytest.approx(np.pi / 2)


# --- symmetries ------------------------------------------------------------------------

def mirror(p):
    p = np.array(p, float)
    p[1] = -p[1]
    if len(p) == 3:
        p[2] = -p[2]
    return p


def test_mirroring_the_problem_and_swapping_the_bounds_mirrors_the_path():
    swapped = (-ASYM[1], -ASYM[0])
    swap = str.maketrans("LR", "RL")
    for start, goal in random_problems(10, 5):
        a = shortest_path_to_pose(start, goal, ASYM)
        b = shortest_path_to_pose(mirror(start), mirror(goal), swapped)
        assert b.length == pytest.approx(a.length, abs=1e-9)
        assert b.word == a.word.translate(swap)
        assert np.allclose(b.sample(0.05), np.array([mirror(q) for q in a.sample(0.05)]))
        c = shortest_push_path(push_at(0.4, 0.1), start, goal[:2], bounds=ASYM)
        d = shortest_push_path(push_at(0.4, -0.1), mirror(start), mirror(goal[:2]),
                               bounds=swapped)
        assert d.length == pytest.approx(c.length, abs=1e-7)


def test_scaling_space_and_curvature_scales_the_length():
    for start, goal in random_problems(5, 6):
        a = shortest_path_to_pose(start, goal, ASYM)
        s2, g2 = start * [2, 2, 1], goal * [2, 2, 1]
        b = shortest_path_to_pose(s2, g2, (ASYM[0] / 2, ASYM[1] / 2))
        assert b.length == pytest.approx(2 * a.length)


def test_the_path_respects_the_curvature_bounds():
    for start, goal in random_problems(10, 7):
        path = shortest_path_to_pose(start, goal, ASYM)
        assert all(ASYM[0] <= s.curvature <= ASYM[1] for s in path.segments)
        pts = path.sample(0.01)
        assert np.all(np.diff(pts[:, 2]) <= ASYM[1] * 0.01 + 1e-12)
        assert np.all(np.diff(pts[:, 2]) >= ASYM[0] * 0.01 - 1e-12)
        assert np.all(np.hypot(*np.diff(pts[:, :2], axis=0).T) <= 0.01 + 1e-12)


# --- object goals ----------------------------------------------------------------------

HUSKY = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48)


@pytest.mark.parametrize("goal", PAPER_GOALS)
def test_paper_goals_put_the_object_on_its_goal(goal):
    path = shortest_push_path(push_at(0.66), (-2, 1, 0), goal, bounds=HUSKY)
    assert np.allclose(path.object_poses(0.05)[-1, :2], goal, atol=1e-7)
    # the heading search is the minimum over a much finer brute grid of final headings
    heads = np.linspace(-np.pi, np.pi, 7201)
    lengths = [shortest_push_path(push_at(0.66), (-2, 1, 0), (*goal, h), bounds=HUSKY).length
               for h in heads[::20]]
    assert path.length <= min(lengths) + 1e-9


def test_object_goal_pose_fixes_the_robot_pose():
    goal = np.array([1.0, -0.5, 0.7])
    path = shortest_push_path(push_at(0.5, -0.1), (0, 0, 0), goal, bounds=ASYM)
    end = path.object_poses(0.1)[-1]
    assert np.allclose(end[:2], goal[:2], atol=1e-8) and abs(wrap(end[2] - goal[2])) < 1e-8


def test_heading_free_object_goal_with_no_offset_is_the_point_problem():
    for start, goal in random_problems(6, 8):
        a = offset_push_path(start, goal[:2], ASYM, (0.0, 0.0))
        b = shortest_path_to_point(start, goal[:2], ASYM)
        assert a.length == pytest.approx(b.length, abs=1e-7)


# --- validation ------------------------------------------------------------------------

def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="bounds"):
        curvature_limits((0.1, 0.5))
    with pytest.raises(ValueError, match="bounds"):
        curvature_limits((-np.inf, 0.5))
    with pytest.raises(ValueError, match="bounds"):
        curvature_limits(compute_curvature_bounds([0.2, 0.3], 0.66))
    with pytest.raises(ValueError, match="start"):
        shortest_path_to_pose((0, 0), (1, 1, 0), ASYM)
    with pytest.raises(ValueError, match="goal"):
        shortest_push_path(push_at(0.4), (0, 0, 0), (1, 1, 0, 0), bounds=ASYM)
    with pytest.raises(ValueError, match="heading_samples"):
        shortest_push_path(push_at(0.4), (0, 0, 0), (1, 1), bounds=ASYM, heading_samples=3)
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        shortest_push_path(0.66, (0, 0, 0), (1, 1), bounds=ASYM)
    with pytest.raises(ValueError, match="step"):
        shortest_path_to_pose((0, 0, 0), (1, 0, 0), ASYM).sample(0.0)
    with pytest.raises(ValueError, match="kind"):
        PathSegment("X", 0.0, 1.0)
    with pytest.raises(ValueError, match="length"):
        PathSegment("S", 0.0, -1.0)
    with pytest.raises(ValueError, match="offset"):
        PushPath((0, 0, 0), (), offset=(1.0,))


# --- hybrid A* around obstacles -----------------------------------------------------------

from motioncone.planning import EllipticalObstacle  # noqa: E402
from motioncone.planning.search import PathSearchResult, plan_push_path  # noqa: E402

UNIT = (-1.0, 1.0)
#: A small robot (footprint 0.5 x 0.4 m about x = -0.05 in R) and box (0.2 x 0.3 m at 0.4).
SMALL_ROBOT = (-0.05, 0.0, 0.25, 0.2)
SMALL = dict(robot=SMALL_ROBOT)
SMALL_PUSH = PushConfiguration(PAPER_MU, 0.4, depth=0.2, width=0.3)
#: The Husky's footprint in R, from the paper's numbers: 0.985 m behind the bumper line at
#: 0.66 - 0.16 = 0.50 m, 0.67 m wide.
HUSKY_FOOTPRINT = (0.50 - 0.985 / 2, 0.0, 0.985 / 2, 0.335)


def assert_valid(result, goal, bounds, obstacles, workspace, robot=SMALL_ROBOT, push=None):
    """The path ends on the goal, holds the bounds, and (shapely, every 1 cm) neither the
    robot's footprint nor the box overlaps an obstacle or leaves the workspace."""
    from tests.true_shapes import overlaps
    push = SMALL_PUSH if push is None else push
    assert result.success and result.path is not None
    path = result.path
    assert all(bounds[0] <= s.curvature <= bounds[1] for s in path.segments)
    robot_poses, box = path.sample(0.01), path.object_poses(0.01)
    assert np.allclose(box[-1, :2], goal[:2], atol=1e-7)
    if len(goal) == 3:
        assert abs(wrap(box[-1, 2] - goal[2])) < 1e-7
    assert overlaps(robot_poses, robot[:2], robot[2:], obstacles, workspace).size == 0
    half = (float(push.depth) / 2, float(push.width) / 2)
    assert overlaps(robot_poses, (float(push.d_ro), 0.0), half, obstacles, workspace).size == 0
    assert path.offset == (float(push.d_ro), 0.0)


def test_without_obstacles_the_search_returns_the_analytic_shortest_path():
    r = plan_push_path(SMALL_PUSH, (0, 0, 0), (3, 2), bounds=UNIT, workspace=(-5, 8, -5, 8),
                       **SMALL)
    assert r.success and r.expansions == 0
    best = shortest_push_path(SMALL_PUSH, (0, 0, 0), (3, 2), bounds=UNIT)
    assert r.path.length == pytest.approx(best.length)


@pytest.mark.parametrize("goal", [(5.0, 0.0), (5.0, 0.0, 0.0), (4.0, 1.5)])
def test_the_search_goes_around_an_obstacle(goal):
    ws, obs = (-1.5, 7, -2.5, 2.5), [EllipticalObstacle(2.5, 0.0, 0.4, 0.9)]
    r = plan_push_path(SMALL_PUSH, (0, 0, 0), goal, bounds=UNIT, workspace=ws, obstacles=obs,
                       **SMALL)
    assert_valid(r, np.array(goal), UNIT, obs, ws)
    assert r.path.length > shortest_push_path(SMALL_PUSH, (0, 0, 0), goal, bounds=UNIT).length


def test_a_blocked_corridor_has_no_path_at_this_resolution():
    # the goal lies behind the robot in a corridor too narrow to turn round in
    r = plan_push_path(SMALL_PUSH, (0, 0, 0), (-2, 0), bounds=UNIT, workspace=(-3, 6, -1, 1),
                       **SMALL)
    assert r.status == "no_plan_at_resolution" and r.path is None and r.expansions > 0


def test_the_nmpc_obstacle_leaves_only_a_loop_in_the_paper_scene():
    # the straight push brings the box onto the ellipse (shapely): the forward paths round
    # it are loops, ~20 m against 3.34 m
    from tests.true_shapes import overlaps
    obs = [EllipticalObstacle(0.2, 1.1, 0.3, 0.2)]
    r = plan_push_path(PAPER_PUSH, (-2, 1, 0), (2, 1), bounds=HUSKY,
                       workspace=(-8, 8, -8, 8), obstacles=obs)
    assert_valid(r, np.array([2.0, 1.0]), (float(HUSKY.k_min), float(HUSKY.k_max)), obs,
                 (-8, 8, -8, 8), robot=HUSKY_FOOTPRINT, push=PAPER_PUSH)
    assert r.path.length > 15.0
    line = PushPath((-2.0, 1.0, 0.0), (PathSegment("S", 0.0, 3.0),))
    assert overlaps(line.sample(0.01), (0.66, 0.0), (0.16, 0.24), obs, None).size > 0


def test_collisions_at_the_ends_and_the_expansion_limit():
    ws, obs = (-1.5, 7, -2.5, 2.5), [EllipticalObstacle(2.5, 0.0, 0.4, 0.6)]
    r = plan_push_path(SMALL_PUSH, (2.5, 0, 0), (5, 0), bounds=UNIT, workspace=ws,
                       obstacles=obs, **SMALL)
    assert r.status == "start_in_collision"
    r = plan_push_path(SMALL_PUSH, (0, 0, 0), (2.5, 0), bounds=UNIT, workspace=ws,
                       obstacles=obs, **SMALL)
    assert r.status == "goal_in_collision"
    r = plan_push_path(SMALL_PUSH, (0, 0, 0), (5, 0), bounds=UNIT, workspace=ws, obstacles=obs,
                       max_expansions=1, **SMALL)
    assert r.status == "expansion_limit" and not r.success


def test_the_push_gives_the_bounds_unless_they_are_given():
    from motioncone.planning import planning_bounds
    own = plan_push_path(PAPER_PUSH, PAPER_START, (2, -1), workspace=(-8, 8, -8, 8))
    given = plan_push_path(PAPER_PUSH, PAPER_START, (2, -1), workspace=(-8, 8, -8, 8),
                           bounds=planning_bounds(PAPER_PUSH))
    assert own.success and own.path == given.path
    assert own.path.offset == (0.66, 0.0)
    k = planning_bounds(PAPER_PUSH)
    assert all(float(k.k_min) <= s.curvature <= float(k.k_max) for s in own.path.segments)
    assert own.path == shortest_push_path(PAPER_PUSH, PAPER_START, (2, -1))


@pytest.mark.parametrize("start, goal, status", [
    ((-4.8, 0.0, 0.0), (2.0, 0.0), "start_outside_workspace"),  # the robot's disc
    ((-4.0, 0.0, 0.0), (4.9, 0.0), "goal_outside_workspace"),  # the box's disc
    ((-4.0, 0.0, np.pi / 2), (2.0, 0.0), "start_in_collision"),
])
def test_an_end_outside_the_workspace_is_said_apart_from_a_collision(start, goal, status):
    obs = [EllipticalObstacle(-4.0, 0.9, 0.3, 0.3)]
    r = plan_push_path(PAPER_PUSH, start, goal, workspace=(-5, 5, -5, 5), obstacles=obs)
    assert r.status == status and not r.success and r.path is None


def test_search_bad_input_names_the_parameter():
    kw = dict(workspace=(-5, 5, -5, 5), **SMALL)
    with pytest.raises(ValueError, match="workspace"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1), bounds=UNIT,
                       **dict(kw, workspace=(1, 0, 0, 1)))
    with pytest.raises(ValueError, match="obstacles"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1), bounds=UNIT, obstacles=[(0, 0, 1, 1)], **kw)
    with pytest.raises(ValueError, match="heading_bins"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1), bounds=UNIT, heading_bins=2.5, **kw)
    with pytest.raises(ValueError, match="robot"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1), bounds=UNIT,
                       **dict(kw, robot=(0, 0, 0.0, 0.2)))
    with pytest.raises(ValueError, match="goal_symmetry"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1, 0), bounds=UNIT, goal_symmetry="pi/2",
                       **kw)
    with pytest.raises(ValueError, match="push must have its footprint"):
        plan_push_path(push_at(0.4), (0, 0, 0), (1, 1), bounds=UNIT, **kw)
    with pytest.raises(ValueError, match="goal"):
        plan_push_path(SMALL_PUSH, (0, 0, 0), (1, 1, 1, 1), bounds=UNIT, **kw)
    with pytest.raises(ValueError, match="status"):
        PathSearchResult("maybe", None, 0, 0.0)
    with pytest.raises(ValueError, match="push must describe one configuration"):
        plan_push_path(PushConfiguration([0.2, 0.3], 0.4), (0, 0, 0), (1, 1), bounds=UNIT,
                       **kw)


def test_searching_on_after_the_first_shot_shortens_the_path():
    # the first shot from the start is a 19 m loop; a detour of 3.5 m exists
    obs = [EllipticalObstacle(0.8, 0.9, 0.3, 0.3)]
    kw = dict(workspace=(-8, 8, -8, 8), obstacles=obs)
    first = plan_push_path(PAPER_PUSH, (-2, 1, 0), (2, 0), bounds=HUSKY, improve_expansions=0,
                           **kw)
    better = plan_push_path(PAPER_PUSH, (-2, 1, 0), (2, 0), bounds=HUSKY, **kw)
    assert first.success and better.success and better.path.length < 0.5 * first.path.length
    assert_valid(better, np.array([2.0, 0.0]), (float(HUSKY.k_min), float(HUSKY.k_max)), obs,
                 kw["workspace"], robot=HUSKY_FOOTPRINT, push=PAPER_PUSH)


# --- the object on the robot ------------------------------------------------------------

def test_the_object_rides_at_its_offset_in_the_robots_frame():
    """``object_poses`` puts the object at ``(d_ro, y_o)`` in R: rotated by the robot's
    heading (written out here), for one pose and for a batch of any shape."""
    from motioncone.planning.paths import object_from_robot

    rng = np.random.default_rng(11)
    poses = rng.uniform([-2, -2, -np.pi], [2, 2, np.pi], (2, 4, 3))
    d, y = 0.66, -0.12
    c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    by_hand = np.stack([poses[..., 0] + d * c - y * s, poses[..., 1] + d * s + y * c,
                        poses[..., 2]], axis=-1)
    np.testing.assert_allclose(object_from_robot(poses, (d, y)), by_hand, atol=1e-15)
    for pose, expected in zip(poses[0], by_hand[0], strict=True):
        np.testing.assert_allclose(object_from_robot(pose, (d, y)), expected, atol=1e-15)
    # facing +y, an object left of the centre line (y_o > 0) lies towards -x
    turned = PushPath((1.0, 2.0, np.pi / 2), (PathSegment("S", 0.0, 1.0),), offset=(0.5, 0.1))
    np.testing.assert_allclose(turned.object_poses(0.5)[0], [0.9, 2.5, np.pi / 2],
                               atol=1e-15)


def test_more_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match=r"start must have shape \(3,\), got shape \(2,\)"):
        shortest_path_to_point((0, 0), (1, 1), ASYM)
    with pytest.raises(ValueError, match=r"goal must have shape \(2,\), got shape \(3,\)"):
        shortest_path_to_point((0, 0, 0), (1, 1, 0), ASYM)
    with pytest.raises(ValueError, match=r"goal must be finite \(object goal \(x, y\[, "
                                         r"theta\]\)\), got nan"):
        shortest_push_path(push_at(0.4), (0, 0, 0), (1, np.nan), bounds=ASYM)
    with pytest.raises(ValueError,
                       match=r"heading_samples must be an integer in 8\.\.100000, got 7"):
        shortest_push_path(push_at(0.4), (0, 0, 0), (1, 1), bounds=ASYM, heading_samples=7)
    # eight samples is the least allowed: the coarse grid is refined, the goal reached
    path = shortest_push_path(push_at(0.4), (0, 0, 0), (1, 1), bounds=ASYM, heading_samples=8)
    assert np.allclose(path.object_poses(0.05)[-1, :2], (1, 1), atol=1e-7)


def test_a_path_keeps_its_start_and_offset_as_floats_and_names_bad_parts():
    path = PushPath(np.array([0, 1, 0]), [PathSegment("S", 0.0, 1.0)],
                    offset=np.array([0.5, 0.1]))
    assert path.start == (0.0, 1.0, 0.0) and path.offset == (0.5, 0.1)
    assert type(path.offset) is tuple and type(path.segments) is tuple
    with pytest.raises(ValueError, match=r"start must be finite \(robot pose \(x, y, theta\)\)"):
        PushPath((0, np.nan, 0), ())
    with pytest.raises(ValueError, match=r"offset must be finite \(\(d_ro, y_o\), metres\)"):
        PushPath((0, 0, 0), (), offset=(np.nan, 0))
    with pytest.raises(ValueError, match=r"^segments must be a sequence of PathSegment "
                                         r"instances, got \(1\.0,\)$"):
        PushPath((0, 0, 0), (1.0,))
    with pytest.raises(ValueError, match=r"goal must be finite \(\(x, y\)\), got nan"):
        shortest_path_to_point((0, 0, 0), (np.nan, 1), ASYM)
    with pytest.raises(ValueError, match=r"^bounds must be finite for a path \(turn radii > 0\), "
                                         r"got \(-inf, 0.5\)$"):
        curvature_limits((-np.inf, 0.5))
    with pytest.raises(ValueError, match=r"^bounds must be .*\(\(k_min, k_max\), 1/m\), got nan"):
        curvature_limits((np.nan, 0.5))


def test_a_goal_on_a_turning_circles_centre_has_only_candidates_that_reach_it():
    """The point goal at the centre of the start's left (right) turning circle: no CC
    candidate turns about that circle (its second circle would have no direction); every
    candidate the kernel returns ends on the goal."""
    for goal, bounds in (((0.0, 1.0), (-1.0, 1.0)), ((0.0, -0.5), (-2.0, 1.0))):
        words, lengths = point_word_lengths(np.zeros(3), np.array([goal]), *bounds)
        reached = 0
        for w, seg in zip(words, lengths[:, 0], strict=True):
            if not np.isnan(seg).any():
                np.testing.assert_allclose(end_of(np.zeros(3), w, seg[None], bounds)[0, :2],
                                           goal, atol=1e-9, err_msg=str(w))
                reached += 1
        assert reached >= 1


def test_sampling_many_paths_with_empty_and_zero_length_pieces_is_sampling_each():
    rng = np.random.default_rng(21)
    starts = [tuple(rng.uniform(-2, 2, 3)) for _ in range(9)]
    pieces = [[(float(rng.choice([0.4, 0.0, -0.4, 1e-12])),
                float(rng.uniform(0, 2)) if rng.random() > 0.2 else 0.0)
               for _ in range(i % 4)] for i in range(9)]
    poses, sizes = sample_paths(starts, pieces, 0.07)
    alone = [sample_paths(s, [p], 0.07) for s, p in zip(starts, pieces, strict=True)]
    np.testing.assert_array_equal(sizes, [int(a[1][0]) for a in alone])
    np.testing.assert_array_equal(poses, np.concatenate([a[0] for a in alone]))
    assert sizes[0] == 1  # a path without pieces is its start
