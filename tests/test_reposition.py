"""Push plans with repositionings and their execution in the simulator."""

import numpy as np
import pytest

from motioncone import compute_curvature_bounds
from motioncone.cases import PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.planning import EllipticalObstacle
from motioncone.planning.execute import execute_plan, path_tracking_controller
from motioncone.planning.paths import PathSegment, PushPath, shortest_push_path
from motioncone.planning.reposition import (
    PushPhase,
    PushPlan,
    Repositioning,
    face_pushes,
    plan_repositioning_push,
    repositioning_path,
    robot_from_box,
)
from motioncone.planning.search import (
    ShotGoal,
    bounded_shot,
    coarse_passed,
    make_scene,
    placed,
    plan_push_path,
    shot_tables,
)
from motioncone.planning.world import footprint_of
from motioncone.sim import SimState

from .true_shapes import densified, overlaps, rectangles

START = PAPER_START
SQUARE = PAPER_WORKSPACE  # the goals' and start's 4 m square plus 1 m
OBSTACLE = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
#: The Husky's footprint in R (centre, half sizes): 0.985 m behind the bumper line at 0.50 m.
HUSKY_FOOTPRINT = (0.50 - 0.985 / 2, 0.0, 0.985 / 2, 0.335)
BOUNDS = compute_curvature_bounds(PAPER_PUSH)


_PLANS: dict = {}


def plan(goal, **kw):
    """The plan from START to ``goal``; a plan is immutable, so each one is searched once
    per module and shared by the tests that ask the same question."""
    kw.setdefault("workspace", SQUARE)
    if not kw.get("obstacles", True):
        del kw["obstacles"]  # no obstacles: the default
    key = repr((tuple(goal), sorted(kw.items())))
    if key not in _PLANS:
        _PLANS[key] = plan_repositioning_push(PAPER_PUSH, START, goal, **kw)
    return _PLANS[key]


_RUNS: dict = {}


def executed(goal, obstacles=()):
    """``plan(goal)`` executed in the simulator with the default controller (shared)."""
    key = repr((tuple(goal), tuple(obstacles)))
    if key not in _RUNS:
        _RUNS[key] = execute_plan(PAPER_PUSH, plan(goal, obstacles=list(obstacles)),
                                  workspace=SQUARE, obstacles=list(obstacles))
    return _RUNS[key]


# --- independent geometric checks ------------------------------------------------------

def footprint_points(pose, n=25):
    """Points filling the Husky's footprint: 0.985 m behind the bumper line (x = 0.5)."""
    u, v = np.meshgrid(np.linspace(0.5 - 0.985, 0.5, n), np.linspace(-0.335, 0.335, n))
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.stack([pose[0] + c * u.ravel() - s * v.ravel(),
                     pose[1] + s * u.ravel() + c * v.ravel()], -1)


def inside_box(points, box, half=(0.16, 0.24)):
    c, s = np.cos(box[2]), np.sin(box[2])
    d = points - box[:2]
    x, y = c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]
    return (np.abs(x) < half[0] - 1e-9) & (np.abs(y) < half[1] - 1e-9)


def assert_repositioning_is_clear(rep, obstacles, workspace):
    """shapely: the footprint never overlaps the box, an obstacle or a wall."""
    import shapely

    poses = densified(rep.poses)
    box = rep.box
    assert overlaps(poses, HUSKY_FOOTPRINT[:2], HUSKY_FOOTPRINT[2:], obstacles,
                    workspace).size == 0
    box_shape = rectangles(box[None], (0.0, 0.0), (0.16, 0.24))[0]
    inter = shapely.area(shapely.intersection(
        rectangles(poses, HUSKY_FOOTPRINT[:2], HUSKY_FOOTPRINT[2:]), box_shape))
    assert inter.max() < 1e-9
    # it leaves one face and arrives at the other, flush
    for end, face in ((rep.poses[0], rep.from_face), (rep.poses[-1], rep.to_face)):
        flush = SimState.against(face_pushes(PAPER_PUSH)[face], box, face=face).robot_W
        assert np.allclose(end[:2], flush[:2], atol=1e-9)
        assert np.isclose(np.remainder(end[2] - flush[2] + np.pi, 2 * np.pi) - np.pi, 0,
                          atol=1e-9)


def assert_pushes_valid(p, obstacles, workspace):
    """Bounds held; shapely: neither footprint nor box overlaps an obstacle or a wall."""
    pushes = face_pushes(PAPER_PUSH)
    for ph in p.phases:
        assert all(ph.bounds[0] - 1e-12 <= g.curvature <= ph.bounds[1] + 1e-12
                   for g in ph.path.segments)
        rob = ph.path.sample(0.01)
        push = pushes[ph.face]
        assert overlaps(rob, HUSKY_FOOTPRINT[:2], HUSKY_FOOTPRINT[2:], obstacles,
                        workspace).size == 0
        assert overlaps(rob, (float(push.d_ro), 0.0), (float(push.depth) / 2,
                                                        float(push.width) / 2),
                        obstacles, workspace).size == 0


# --- faces -------------------------------------------------------------------------------

def test_face_pushes_see_the_box_turned_and_match_the_simulators_placement():
    pushes = face_pushes(PAPER_PUSH)
    side = pushes[1]
    assert (float(side.depth), float(side.width), float(side.d_ro)) == (0.48, 0.32, 0.74)
    assert pushes[0] is PAPER_PUSH and pushes[2] is PAPER_PUSH and pushes[3] is side
    # the bumper line is 0.5 m ahead of the wheel axis from every face
    for p in pushes:
        assert float(p.d_ro) - 0.5 * float(p.depth) == pytest.approx(0.5)
    box = np.array([1.0, -0.5, 0.3])
    for k, p in enumerate(pushes):
        expected = SimState.against(p, box, face=k).robot_W
        got = robot_from_box(box, k, (float(p.d_ro), float(p.y_o)))
        assert np.allclose(got, expected)


# --- plans -------------------------------------------------------------------------------

@pytest.mark.parametrize("goal", [(2, 1), (2, 0), (2, -1), (0, 1)])
def test_forward_reachable_goals_are_one_shortest_push(goal):
    p = plan(goal)
    assert p.success and len(p.steps) == 1 and p.phases[0].face == 0
    best = shortest_push_path(PAPER_PUSH, START, goal, bounds=BOUNDS)
    assert p.distance == pytest.approx(best.length, abs=1e-6)
    assert np.allclose(p.box_poses(0.01)[-1, :2], goal, atol=1e-7)


@pytest.mark.parametrize("goal", [(0, 0), (0, -1)])
def test_a_goal_unreachable_forward_is_reached_with_a_repositioning(goal):
    forward = plan_push_path(PAPER_PUSH, START, goal, bounds=BOUNDS, workspace=SQUARE)
    assert forward.status == "no_plan_at_resolution"
    assert plan(goal, faces=(0,)).status == "no_plan_at_resolution"
    p = plan(goal)
    assert p.success and len(p.repositionings) >= 1
    assert np.allclose(p.box_poses(0.01)[-1, :2], goal, atol=1e-7)
    assert_pushes_valid(p, (), SQUARE)
    for rep in p.repositionings:
        assert_repositioning_is_clear(rep, (), SQUARE)
    # the cost is the robot's distance plus one reposition_cost (1 m) per repositioning
    assert p.cost == pytest.approx(p.distance + len(p.repositionings))
    # the time: pushes at 0.5 m/s, repositionings at 0.5 m/s or 1 rad/s per piece
    assert p.time == pytest.approx(p.push_distance / 0.5 + sum(
        r.duration(0.5, 1.0) for r in p.repositionings))
    # the steps alternate and join: each push starts where the box was left
    for a, b in zip(p.steps[:-1], p.steps[1:], strict=True):
        assert isinstance(a, PushPhase) != isinstance(b, PushPhase)
        if isinstance(a, PushPhase):
            assert np.allclose(a.box_pose, b.box)
        else:
            assert np.allclose(a.poses[-1, :2], b.path.start[:2], atol=1e-9)


def test_the_obstacle_case_goes_round_the_obstacle_with_repositionings():
    p = plan((2, 1), obstacles=[OBSTACLE])
    assert p.success and len(p.repositionings) >= 1
    assert_pushes_valid(p, [OBSTACLE], SQUARE)
    for rep in p.repositionings:
        assert_repositioning_is_clear(rep, [OBSTACLE], SQUARE)


def test_a_higher_repositioning_cost_never_buys_more_repositionings():
    cheap, dear = plan((0, 0), reposition_cost=0.0), plan((0, 0), reposition_cost=3.0)
    assert len(dear.repositionings) <= len(cheap.repositionings)
    assert cheap.cost <= dear.cost


def test_no_plan_is_reported_for_an_impossible_case():
    # a corridor too narrow to turn in or to drive round the box: the goal is behind
    kw = dict(workspace=(-3, 6, -0.45, 0.45))
    push = face_pushes(PAPER_PUSH)
    p = plan_repositioning_push(push, (0, 0, 0), (-2, 0), **kw)
    assert p.status == "no_plan_at_resolution" and not p.success and p.steps == ()
    assert p.cost == np.inf and p.expansions > 0
    assert repositioning_path(PAPER_PUSH, (0.66, 0, 0), 0, 2, workspace=kw["workspace"]) is None
    # undecided is not "no plan": the obstacle case needs a repositioning first (its
    # planner expands far more than 5 nodes), so 5 expansions stop it short
    p = plan_repositioning_push(PAPER_PUSH, START, (2, 1), workspace=SQUARE,
                                obstacles=[OBSTACLE], max_expansions=5)
    assert p.status == "expansion_limit" and not p.success and p.expansions == 5


def test_collisions_at_the_ends():
    assert plan((2, 1), obstacles=[EllipticalObstacle(-2, 1, 0.2, 0.2)]).status == \
        "start_in_collision"
    assert plan((1, -1), obstacles=[EllipticalObstacle(1, -1, 0.2, 0.2)]).status == \
        "goal_in_collision"


def test_repositioning_to_the_opposite_face_is_a_half_circle():
    # back off to the standoff circle, half a turn round it, approach: closed form
    r = repositioning_path(PAPER_PUSH, (0, 0, 0), 0, 2, workspace=SQUARE)
    # the robot's reach (its footprint's farthest corner from the wheel axis), the box's
    # half diagonal and the clearance
    standoff = np.hypot(0.5, 0.335) + np.hypot(0.16, 0.24) + 0.05
    exact = 2 * (standoff - 0.66) + np.pi * standoff
    assert r.length == pytest.approx(exact, rel=1e-4)
    assert r.length <= exact
    assert_repositioning_is_clear(r, (), SQUARE)
    # the turns in place: a quarter turn onto the circle and one off it, and the half turn
    assert r.rotation == pytest.approx(2 * np.pi, abs=1e-6)


def test_a_blocked_way_round_takes_the_other_or_the_grid():
    # an obstacle on the short way forces the long way round (or a grid detour)
    box = np.array([0.0, 0.0, 0.0])
    short = repositioning_path(PAPER_PUSH, box, 0, 1, workspace=SQUARE)
    obs = [EllipticalObstacle(-0.9, -0.9, 0.2, 0.2)]
    long = repositioning_path(PAPER_PUSH, box, 0, 1, workspace=SQUARE, obstacles=obs)
    assert long is not None and long.length > short.length
    assert_repositioning_is_clear(long, obs, SQUARE)
    # both ways round blocked near the circle, a way further out exists: the grid finds it
    obs = [EllipticalObstacle(-0.7, 1.0, 0.15, 0.15), EllipticalObstacle(0.2, -1.05, 0.15, 0.15)]
    grid = repositioning_path(PAPER_PUSH, box, 0, 2, workspace=SQUARE, obstacles=obs)
    assert grid is not None and np.hypot(*grid.poses[:, :2].T).max() > 1.2
    assert_repositioning_is_clear(grid, obs, SQUARE)


# --- execution in the simulator --------------------------------------------------------

def test_the_execution_check_sees_what_the_plan_did_not():
    p = plan((2, 1))  # a straight push along y = 1, planned without obstacles
    on_path = EllipticalObstacle(0.0, 1.0, 0.2, 0.2)
    run = execute_plan(PAPER_PUSH, p, workspace=SQUARE, obstacles=[on_path])
    assert run.success and not run.clear_of_obstacles and run.in_workspace
    away = execute_plan(PAPER_PUSH, p, workspace=SQUARE,
                        obstacles=[EllipticalObstacle(0.0, -2.0, 0.2, 0.2)])
    assert away.clear_of_obstacles
    # the robot's footprint (0.67 m wide) about y = 1 leaves a workspace starting at
    # y = 0.7 (by 3.5 cm); the box (0.48 m wide) stays inside it
    narrow = execute_plan(PAPER_PUSH, p, workspace=(-3.0, 3.0, 0.7, 3.0))
    assert narrow.success and not narrow.in_workspace and narrow.clear_of_obstacles


@pytest.mark.parametrize("goal,obstacles", [((0, 0), ()), ((0, -1), ()),
                                            ((2, 1), (OBSTACLE,))])
def test_the_executed_plan_reaches_the_goal_without_sliding(goal, obstacles):
    p = plan(goal, obstacles=list(obstacles))
    run = executed(goal, obstacles)
    assert run.success and run.final_distance < 0.02 and run.status == "delivered"
    assert run.max_slide < 1e-3 and run.max_violation < 1e-3
    assert not run.touched and run.in_workspace and run.clear_of_obstacles
    assert run.distance == pytest.approx(p.distance, abs=0.1)
    # one time line: each step where the last ended, the box still while repositioning
    tr = run.trajectory
    assert tr.shape == (1,) and np.all(np.diff(tr.t) >= 0)
    assert tr.t[-1] == pytest.approx(run.time, abs=1e-9)
    assert tr.phase[0].tolist() == sorted(tr.phase[0].tolist())
    assert set(tr.phase[0].tolist()) == set(range(len(run.steps)))
    np.testing.assert_allclose(tr.object_W[0, -1], run.steps[-1].box_W, atol=1e-12)
    for i, s in enumerate(run.steps):
        if s.kind == "reposition":
            box = tr.object_W[0, tr.phase[0] == i]
            assert np.ptp(box[:, :2], axis=0).max() < 2e-3  # docking nudges it by ~1 mm
    assert [s.kind for s in run.steps] == ["push" if isinstance(s, PushPhase) else
                                           "reposition" for s in p.steps]
    # the simulator's box ends each push where the plan said, to the tracking error
    for s, res in zip(p.steps, run.steps, strict=True):
        if isinstance(s, PushPhase):
            # from the raw trajectory, not from end_error (the same formula as the code)
            assert np.hypot(*(res.trajectory.object_W[0, -1, :2] - s.box_pose[:2])) < 0.02
            ratio = np.abs(res.trajectory.command[0, :, 1]) / np.maximum(
                res.trajectory.command[0, :, 0], 1e-12)
            assert ratio.max() <= max(abs(b) for b in s.bounds) + 1e-9


def test_a_controller_passed_in_is_used():
    calls = []

    def factory(phase, push):
        calls.append((phase.face, float(push.d_ro)))
        return path_tracking_controller(phase.path, phase.bounds, speed=0.25)

    p = plan((0, -1))
    run = execute_plan(PAPER_PUSH, p, controller=factory)
    assert [c[0] for c in calls] == [ph.face for ph in p.phases]
    assert calls[-1][1] == pytest.approx(0.74)
    assert run.success
    fast = executed((0, -1))  # the default controller; the workspace is only checked
    push_time = sum(s.time for s in run.steps if s.kind == "push")
    assert push_time > 1.8 * sum(s.time for s in fast.steps if s.kind == "push")


def test_the_tracking_controller_stays_in_its_bounds_off_the_path():
    path = PushPath((0.0, 0.0, 0.0), (PathSegment("S", 0.0, 2.0),))
    ctrl = path_tracking_controller(path, (-0.2, 0.3))
    for y in (-0.5, 0.5):
        v, w, stop = ctrl(SimState.flush(PAPER_PUSH, robot_W=(0.1, y, 0.0)))
        assert float(v) == 0.5 and not bool(stop)
        assert float(w / v) == pytest.approx(0.3 if y < 0 else -0.2)


# --- bad input -------------------------------------------------------------------------

def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="start"):
        plan_repositioning_push(PAPER_PUSH, (0, 0), (1, 1), workspace=SQUARE)
    with pytest.raises(ValueError, match="goal"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1, 1, 1), workspace=SQUARE)
    with pytest.raises(ValueError, match="push"):
        plan_repositioning_push([PAPER_PUSH] * 3, START, (1, 1), workspace=SQUARE)
    with pytest.raises(ValueError, match="faces"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1), workspace=SQUARE, faces=(0, 4))
    with pytest.raises(ValueError, match="start_face"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1), workspace=SQUARE, faces=(1, 2))
    with pytest.raises(ValueError, match="bounds"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1), workspace=SQUARE, bounds=[1])
    with pytest.raises(ValueError, match="reposition_cost"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1), workspace=SQUARE, reposition_cost=-1)
    with pytest.raises(ValueError, match="workspace"):
        plan_repositioning_push(PAPER_PUSH, START, (1, 1), workspace=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="limit surface"):
        face_pushes(PAPER_PUSH.__class__(0.2, 0.66, depth=0.32, width=0.48,
                                         limit_surface="exact"))
    with pytest.raises(ValueError, match="status"):
        PushPlan("maybe", (), (0.0, 0.0), 0.0, 0.0, 0, 0.0)
    with pytest.raises(ValueError, match="plan"):
        execute_plan(PAPER_PUSH, plan((0, 0), workspace=(-3, 6, -0.5, 0.5)))
    with pytest.raises(ValueError, match="controller"):
        execute_plan(PAPER_PUSH, plan((2, 1)), controller=3)
    with pytest.raises(ValueError, match="box"):
        repositioning_path(PAPER_PUSH, (0, 0), 0, 1, workspace=SQUARE)
    # a 3-4-5 drive and a turn in place of 1 rad: length 5 m, rotation 1 rad
    rep = Repositioning(0, 1, np.array([[0, 0, 0], [3, 4, 0], [3, 4, 1.0]]), np.zeros(3))
    assert rep.length == pytest.approx(5.0) and rep.rotation == pytest.approx(1.0)


@pytest.mark.parametrize("goal", [(2.0, 0.0, -0.3), (0.0, 0.0, 0.0)])
def test_a_goal_pose_puts_the_box_frame_on_it(goal):
    p = plan(goal)
    assert p.success
    end = p.box_poses(0.01)[-1]
    assert np.allclose(end[:2], goal[:2], atol=1e-7)
    assert np.isclose(np.remainder(end[2] - goal[2] + np.pi, 2 * np.pi) - np.pi, 0.0,
                      atol=1e-7)


def test_batched_shots_are_the_shots_one_at_a_time():
    """The planner shoots a whole expansion at once: faces with their own bounds and goals."""
    pushes = face_pushes(PAPER_PUSH)
    goals, scenes, poses = [], [], []
    for n, (face, xy) in enumerate(zip((0, 1, 2, 3, 1), ((-1.6, 0.3), (-1.2, -0.9), (1.5, 0.2),
                                                          (0.3, -1.6), (-0.4, 1.7)),
                                       strict=True)):
        off = (float(pushes[face].d_ro), float(pushes[face].y_o))
        scene = make_scene([OBSTACLE] if n % 2 else [], SQUARE,
                           footprint_of(pushes[face]), 0.01)
        k = (-0.3 - 0.1 * (face % 2), 0.3 + 0.1 * (face % 2))
        heads = np.linspace(-np.pi, np.pi, 36, endpoint=False)
        goals.append(placed(ShotGoal(np.array([0.0, 0.0]), k, heads, 4, 0.05), scene))
        scenes.append(scene)
        towards = np.arctan2(-xy[1], -xy[0]) + 0.2  # roughly at the goal: some shots free
        poses.append(robot_from_box(np.array([*xy, towards - face * np.pi / 2]), face, off))
    poses = np.array(poses)
    tables = coarse_passed(poses, shot_tables(poses, goals), goals, scenes)
    found = 0
    for pose, goal, scene, table in zip(poses, goals, scenes, tables, strict=True):
        for budget in (np.inf, 6.0):
            alone = bounded_shot(pose, goal, scene, budget)
            batch = bounded_shot(pose, goal, scene, budget, table)
            assert batch[1] == pytest.approx(alone[1], abs=1e-12)
            assert (batch[0] is None) == (alone[0] is None)
            if alone[0] is not None:
                assert batch[0].word == alone[0].word
                assert batch[0].length == pytest.approx(alone[0].length, abs=1e-12)
                found += 1  # independent: the box ends on its goal
                np.testing.assert_allclose(batch[0].object_poses(1.0)[-1, :2], goal.goal,
                                           atol=1e-9)
    assert found >= 2


@pytest.mark.parametrize("sense", [1, -1])
@pytest.mark.parametrize("rb", [0.94, 1.45, 2.2])
def test_a_way_round_the_box_heads_where_it_goes(sense, rb):
    """The poses round the box (a spiral where the radius changes) head along the
    direction of travel: the chord to the next pose, to within the curvature's turn over
    a step, so a differential drive can follow them."""
    from motioncone.planning.reposition import _round

    centre = np.array([-1.977, -1.205])
    a = centre + 1.45 * np.array([np.cos(0.3), np.sin(0.3)])
    b = centre + rb * np.array([np.cos(0.3 + sense * 1.6), np.sin(0.3 + sense * 1.6)])
    poses = _round(a, b, centre, sense, 0.01)
    assert poses[0, :2] == pytest.approx(a) and poses[-1, :2] == pytest.approx(b)
    chord = np.diff(poses[:, :2], axis=0)
    travel = np.arctan2(chord[:, 1], chord[:, 0])
    mid = 0.5 * (poses[:-1, 2] + poses[1:, 2])  # the heading halfway along each chord
    assert np.abs(np.angle(np.exp(1j * (mid - travel)))).max() < 1e-4


TIGHT = (-3.0, 3.0, -2.0, 2.0)  # the goals' 4 m x 2 m bounding box plus 1 m


@pytest.mark.parametrize(("goal", "faces"), [((0, 0), [0, 2]), ((0, -1), [0, 3])])
def test_a_tighter_workspace_still_reaches_the_turning_goals(goal, faces):
    """Goals e and f in [-3, 3] x [-2, 2]: e pushed past and back from face 2, f from face 3."""
    p = plan_repositioning_push(PAPER_PUSH, START, goal, workspace=TIGHT)
    assert p.success and [ph.face for ph in p.phases] == faces
    assert_pushes_valid(p, [], TIGHT)


def test_the_obstacle_case_plans_alike_in_the_tighter_workspace():
    """Its plan in the larger square already fits the tighter rectangle."""
    tight = plan_repositioning_push(PAPER_PUSH, START, (2, 1), workspace=TIGHT,
                                    obstacles=[OBSTACLE])
    square = plan_repositioning_push(PAPER_PUSH, START, (2, 1), workspace=SQUARE,
                                     obstacles=[OBSTACLE])
    assert tight.success and square.success
    assert [ph.face for ph in tight.phases] == [ph.face for ph in square.phases]
    assert tight.cost == pytest.approx(square.cost, rel=1e-12)
    assert_pushes_valid(tight, [OBSTACLE], TIGHT)
