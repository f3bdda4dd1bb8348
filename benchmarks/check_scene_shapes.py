"""Plan the random scene set and check every plan against the true shapes with shapely.

Run: python benchmarks/check_scene_shapes.py [--execute]

Independent of the planner's own collision tests: the robot's footprint and the box are
shapely polygons from their corners at every pose (pushes sampled every 1 cm, the
repositionings' poses densified to 5 mm and 0.005 rad, turns in place included), the
ellipses polygons circumscribing them (tests/true_shapes.py). Prints, per found plan, the
least distance of footprint and box to any obstacle and wall, and whether the footprint
overlaps the box while repositioning; then the worst over the set. ``--execute`` also
runs each plan in closed loop on the quasi-static simulator (``execute_plan``) and checks
the run's saved poses the same way (the robot's and the box's poses at every recorded
instant, the data ``motioncone push --save`` writes): whether the box was delivered, and
the least clearance of footprint and box along what was driven. ``--run-push`` instead
runs every scene as ``motioncone push`` does (``run_push``: plan, NMPC tracking of each
push, replanning), writes the run with ``PushRun.save`` to an ``.npz`` and checks the
poses read back from that file (``--plan-margin F``: planned with the bounds shrunk by
``F``, tracked with the full ones; by default ``run_push``'s own margin, 0.1).
``--random-pushes N`` runs ``N`` random pushes the same way, each with its own robot (the
Husky or the Boxer, ``Robot.push``), box (0.2-0.8 m deep, 0.3-0.9 m wide), friction angle
(10-30 degrees), workspace ([-3, 3]^2 or [-4, 4]^2), 0-2 obstacles (ellipses and convex
polygons), start, and goal (a position, or a pose modulo pi for a quarter of them); it
checks that every delivered run is clear of everything at every saved instant and ends
within 0.1 m of its goal, and that a start refused as in collision or outside does
overlap.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections import Counter

import numpy as np
import shapely

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import scene_set  # noqa: E402

from motioncone.cases import PAPER_PUSH  # noqa: E402
from motioncone.planning import EllipticalObstacle  # noqa: E402
from motioncone.planning.execute import execute_plan  # noqa: E402
from motioncone.planning.reposition import face_pushes, plan_repositioning_push  # noqa: E402
from tests.true_shapes import densified, obstacle_shape, rectangles  # noqa: E402

ROBOT = scene_set.ROBOT


def clearance(rects, shapes, room, workspace=scene_set.WORKSPACE):
    """Least distance of the rectangles to the obstacles and walls (< 0: overlap/outside)."""
    best = np.inf
    for shp in shapes:
        d = shapely.distance(rects, shp)
        d = np.where(shapely.intersects(rects, shp), -1.0, d)
        best = min(best, float(d.min()))
    x0, x1, y0, y1 = workspace
    inside = shapely.contains(room, rects)
    bounds = shapely.bounds(rects)
    walls = np.minimum.reduce([bounds[:, 0] - x0, x1 - bounds[:, 2], bounds[:, 1] - y0,
                               y1 - bounds[:, 3]])
    return min(best, float(np.where(inside, walls, -1.0).min()))


def poses_clearance(robot_W, box_W, shapes, room, robot=None, push=None,
                    workspace=scene_set.WORKSPACE):
    """Least clearance of the footprint at robot poses and the box at its poses (T, 3).

    ``robot`` ``(x, y, half_x, half_y)``, ``push`` (its box) and ``workspace``: the
    scene set's unless given.
    """
    x, y, hx, hy = ROBOT if robot is None else robot
    box = PAPER_PUSH if push is None else push
    rects = [rectangles(robot_W, (x, y), (hx, hy)),
             rectangles(box_W, (0.0, 0.0), (float(box.depth) / 2, float(box.width) / 2))]
    return min(clearance(r, shapes, room, workspace) for r in rects)


def driven_clearance(plan, obs, shapes, room):
    """Execute ``plan``; (delivered, least clearance of footprint and box on the run)."""
    run = execute_plan(PAPER_PUSH, plan, obstacles=obs, workspace=scene_set.WORKSPACE)
    traj = run.trajectory
    robot_W, box_W = traj.robot_W.reshape(-1, 3), traj.object_W.reshape(-1, 3)
    return run.success, poses_clearance(robot_W, box_W, shapes, room), len(robot_W)


def saved_clearance(sc, obs, shapes, room, folder, margin=None):
    """``run_push`` the scene, save it, check the saved poses: (run, clearance, poses)."""
    from motioncone.planning.run import run_push

    run = run_push(PAPER_PUSH, sc["start"], sc["goal"], workspace=scene_set.WORKSPACE,
                   obstacles=obs, **({} if margin is None else {"plan_margin": margin}))
    robot_W, box_W = saved_poses(run, folder)
    return run, poses_clearance(robot_W, box_W, shapes, room), len(robot_W)


def saved_poses(run, folder):
    """``run`` written with ``PushRun.save`` into ``folder`` and its poses read back."""
    path = os.path.join(folder, "run.npz")
    run.save(path)
    with np.load(path) as saved:
        return saved["robot_W"].reshape(-1, 3), saved["object_W"].reshape(-1, 3)


def run_push_set(margin=None):
    """Every scene through ``run_push``; its saved poses checked against the true shapes."""
    import tempfile
    import time

    room = shapely.box(*np.array(scene_set.WORKSPACE)[[0, 2, 1, 3]])
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for i, sc in enumerate(scene_set.scenes()):
            obs = [EllipticalObstacle(*e) for e in sc["ellipses"]]
            shapes = [obstacle_shape(o) for o in obs]
            t0 = time.perf_counter()
            run, least, samples = saved_clearance(sc, obs, shapes, room, folder, margin)
            r = run.report
            rows.append((len(sc["goal"]), str(r["plan_status"]), bool(run.success), least))
            print(f"scene {i:2d} ({'pose' if len(sc['goal']) == 3 else 'xy'}): plan "
                  f"{r['plan_status']}, {r['status']}, final {r['final_distance']:.3f} m, "
                  f"replans {r['replans']}, carried on {r['pushes_carried_on']}, "
                  f"{samples} saved poses, least clearance {least * 1e3:7.2f} mm, "
                  f"{time.perf_counter() - t0:.1f} s", flush=True)
    for n, name in ((2, "position goals"), (3, "goal poses")):
        mine = [row for row in rows if row[0] == n]
        found = [row for row in mine if row[1] == "found"]
        failed = Counter(row[1] for row in mine if not row[2])
        print(f"{name}: {sum(row[2] for row in mine)}/{len(mine)} delivered ({len(found)} "
              f"planned, {sum(row[2] for row in found)} of those delivered); not "
              f"delivered by plan status {dict(failed)}; least clearance along the saved "
              f"runs {min(row[3] for row in mine) * 1e3:.2f} mm")


def random_push(rng):
    """One random robot, box, workspace, obstacle set, start and goal."""
    from scipy.spatial import ConvexHull

    from motioncone.cases import BOXER, HUSKY
    from motioncone.planning.world import PolygonalObstacle

    robot = (HUSKY, BOXER)[int(rng.integers(2))]
    depth, width = rng.uniform(0.2, 0.8), rng.uniform(0.3, 0.9)
    push = robot.push(depth, width, float(np.tan(np.radians(rng.uniform(10, 30)))))
    half = 3.0 if rng.random() < 0.6 else 4.0
    obstacles = []
    for _ in range(int(rng.integers(0, 3))):
        c = rng.uniform(-half + 0.5, half - 0.5, 2)
        if rng.random() < 0.5:
            obstacles.append(EllipticalObstacle(c[0], c[1], rng.uniform(0.1, 0.5),
                                                rng.uniform(0.1, 0.5), rng.uniform(-3, 3)))
        else:
            pts = c + rng.uniform(-0.4, 0.4, (6, 2))
            obstacles.append(PolygonalObstacle(pts[ConvexHull(pts).vertices]))
    start = np.array([*rng.uniform(-half + 1, half - 1, 2), rng.uniform(-np.pi, np.pi)])
    pose = rng.random() < 0.25
    goal = np.array([*rng.uniform(-half + 0.7, half - 0.7, 2)]
                    + ([rng.uniform(-np.pi, np.pi)] if pose else []))
    return robot, push, (-half, half, -half, half), obstacles, start, goal


def random_pushes(n, seed=0):
    """``n`` random pushes through ``run_push``, their saved runs checked (module docs)."""
    import tempfile

    from motioncone.planning.run import run_push

    rng = np.random.default_rng(seed)
    rows, wrong = [], []
    with tempfile.TemporaryDirectory() as folder:
        for i in range(n):
            robot, push, ws, obs, start, goal = random_push(rng)
            run = run_push(push, start, goal, obstacles=obs, workspace=ws, robot=robot,
                           goal_symmetry="pi" if goal.size == 3 else None)
            robot_W, box_W = saved_poses(run, folder)
            room = shapely.box(ws[0], ws[2], ws[1], ws[3])
            least = poses_clearance(robot_W, box_W, [obstacle_shape(o) for o in obs], room,
                                    robot.footprint, push, ws)
            r = run.report
            if run.success and (least < 0 or np.hypot(*(box_W[-1, :2] - goal[:2])) > 0.1):
                wrong.append(f"push {i}: delivered with clearance {least} m, box at "
                             f"{box_W[-1].round(3).tolist()}")
            refused = str(r["status"]) in ("start_in_collision", "start_outside_workspace")
            if refused and least >= 0:
                wrong.append(f"push {i}: start refused ({r['status']}) but clear by {least} m")
            rows.append((str(r["plan_status"]), bool(run.success)))
            print(f"push {i:2d}: {robot.name}, box {float(push.depth):.2f} x "
                  f"{float(push.width):.2f} m, mu {float(push.mu):.2f}, workspace "
                  f"{ws[1]:.0f}, {len(obs)} obstacles, goal {'pose' if goal.size == 3 else 'xy'}"
                  f": plan {r['plan_status']}, {r['status']}, max slide "
                  f"{r['max_slide'] * 1e3:.2f} mm, least clearance {least * 1e3:.2f} mm",
                  flush=True)
    found = [ok for status, ok in rows if status == "found"]
    print(f"{sum(ok for _, ok in rows)}/{n} delivered; {sum(found)}/{len(found)} of the planned "
          f"delivered; not planned: {dict(Counter(s for s, _ in rows if s != 'found'))}")
    print("every check held" if not wrong else "\n".join(wrong))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--execute", action="store_true",
                        help="also run each plan and check the driven poses")
    parser.add_argument("--run-push", action="store_true",
                        help="run each scene with run_push, check its saved .npz")
    parser.add_argument("--plan-margin", type=float, default=None,
                        help="with --run-push: run_push's plan_margin (default run_push's)")
    parser.add_argument("--random-pushes", type=int, default=0, metavar="N",
                        help="run N random robots, boxes and scenes with run_push instead")
    args = parser.parse_args()
    if args.random_pushes:
        random_pushes(args.random_pushes)
        return
    if args.run_push:
        run_push_set(args.plan_margin)
        return
    pushes = face_pushes(PAPER_PUSH)
    driven_worst, delivered, runs = np.inf, 0, 0
    room = shapely.box(*np.array(scene_set.WORKSPACE)[[0, 2, 1, 3]])
    worst, worst_box_overlap, n = np.inf, 0.0, 0
    for i, sc in enumerate(scene_set.scenes()):
        obs = [EllipticalObstacle(*e) for e in sc["ellipses"]]
        shapes = [obstacle_shape(o) for o in obs]
        p = plan_repositioning_push(PAPER_PUSH, sc["start"], sc["goal"],
                                    workspace=scene_set.WORKSPACE, obstacles=obs)
        if not p.success:
            continue
        n += 1
        least, overlap = np.inf, 0.0
        for step in p.steps:
            if hasattr(step, "path"):
                rob = step.path.sample(0.01)
                push = pushes[step.face]
                rects = [rectangles(rob, ROBOT[:2], ROBOT[2:]),
                         rectangles(rob, (float(push.d_ro), 0.0),
                                    (float(push.depth) / 2, float(push.width) / 2))]
            else:
                rob = densified(step.poses)
                rects = [rectangles(rob, ROBOT[:2], ROBOT[2:])]
                box = rectangles(step.box[None], (0.0, 0.0), (0.16, 0.24))[0]
                overlap = max(overlap, float(shapely.area(
                    shapely.intersection(rects[0], box)).max()))
            for r in rects:
                least = min(least, clearance(r, shapes, room))
        worst, worst_box_overlap = min(worst, least), max(worst_box_overlap, overlap)
        driven = ""
        if args.execute:
            ok, run_least, samples = driven_clearance(p, obs, shapes, room)
            runs, delivered = runs + 1, delivered + ok
            driven_worst = min(driven_worst, run_least)
            driven = (f"; run: {'delivered' if ok else 'NOT delivered'}, {samples} poses, "
                      f"least clearance {run_least * 1e3:7.2f} mm")
        print(f"scene {i:2d}: {len(p.phases)} pushes, {len(p.repositionings)} "
              f"repositionings; least clearance {least * 1e3:7.2f} mm; footprint-box "
              f"overlap while repositioning {overlap:.2e} m^2{driven}", flush=True)
    print(f"{n} plans: least clearance of footprint or box to any obstacle or wall "
          f"{worst * 1e3:.2f} mm (negative: an overlap); largest footprint-box overlap "
          f"{worst_box_overlap:.2e} m^2")
    if args.execute:
        print(f"{runs} runs: {delivered} delivered; least clearance of footprint or box to "
              f"any obstacle or wall along the driven poses {driven_worst * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
