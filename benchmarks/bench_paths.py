"""Planning time of the global stable-pushing planner: the paper's scene and a random set.

Run: python benchmarks/bench_paths.py [--repeats 5]

The paper's scene: the robot starts at (-2, 1) facing +x and pushes the 0.32 x 0.48 box
(d_ro = 0.66, mu = tan 12 deg: k_max = -k_min = 0.322 1/m, a 3.1 m turn radius) to each of
the six goals. Targets: under 50 ms per goal without obstacles, under 1 s with the
obstacle. The paper does not give its obstacle's position; this uses the ellipse the NMPC
developer used (centre (0.2, 1.1), semi-axes 0.3 x 0.2, examples/paper_experiments.py).
The robot's footprint (the Husky's) and the box are tested as the rectangles they are.
The workspace is 16 m x 16 m
around the scene (x, y in [-8, 8]): the turning loops these bounds need to reach the goals
beside the start are 6.2 m across plus the discs, more than the paper's motion-capture area
holds (the answer to that is repositioning, a later item of the issue). A second obstacle
row moves the same ellipse to (0.8, 1.1), where a detour exists, so the search itself is
timed as well, and then once more in a tight 8 m x 7 m workspace (x in [-4, 4], y in
[-3, 4]) where the loops do not fit, so that the search must expand every reachable cell
before it can say that no path exists (neither is a target scene).

Then the planner with repositionings (item 3, ``plan_repositioning_push``) in the
paper's workspace: the 4 m square spanned by the goals and the start (x and y in
[-2, 2]) plus a 1 m margin, x and y in [-3, 3]; without and with the obstacle (the
target scenes), then with ``improve_expansions=0`` (the first plan found), and in the
tighter rectangle x in [-3, 3], y in [-2, 2] (the goals' 4 m x 2 m bounding box plus
1 m). Times are the median over the repeats, on the shared 2-core machine: wall time
(what the targets are about) and the process's CPU time (less sensitive to the other
jobs on the machine).

``--scenes`` plans the seeded random scene set of ``benchmarks/scene_set.py`` (40
position goals, 8 goal poses, 0-3 ellipses, a quarter of the position goals starting
facing a wall) with ``plan_repositioning_push`` and prints the success rate, the failures'
statuses and the CPU time (p50, p95 and max for position goals, the median for goal
poses); ``--old DIR`` also runs an older checkout in DIR (its own API, in a subprocess,
in the same run) on the same scenes and prints its figures beside, or ``--old-results
FILE`` reads that checkout's rows saved before (``python benchmarks/scene_set.py
SCENES.json`` run with the old checkout on ``PYTHONPATH``). A second line gives the
figures as ``run_push`` starts: a box that starts within its 0.1 m tolerance of a
position goal is delivered there without a plan (``delivered_at_start``, planning time
0), where the planner alone, asked for the exact point, may search to prove that no
push reaches it (a point a few centimetres to the side of a 3 m turn radius); the other
scenes keep the planner's times with the bounds the run used (``--plan-margin 0.1`` for
``run_push``'s own).

``--plan-margin M`` (with ``--scenes``) plans inside each face's bounds shrunk by ``M``
of their half-width, as ``run_push`` and ``motioncone push`` do by default (``M`` = 0.1,
``DEFAULT_PLAN_MARGIN``): the planning time a user of those sees; default 0, the
planner's own default (the full bounds).

``--compare-old DIR`` times a copy of an older motioncone against this one, interleaved
run by run on the two target scenes, and asserts that both return the same plans (status,
expansions, faces, words, segment lengths, repositioning poses and cost to 1e-9). Make
the copy with ``git archive <commit> motioncone | tar -x -C DIR`` and rename the package
``motioncone_old`` (its absolute ``motioncone`` imports too, e.g. with ``sed``). With
``--scenes`` as well, it plans every scene of the random set and the paper's six goals
without and with the obstacle once with each and asserts the same plans, scene by scene.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import time

import numpy as np

from motioncone import compute_curvature_bounds
from motioncone.cases import PAPER_GOALS, PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.planning import EllipticalObstacle
from motioncone.planning.reposition import PushPhase, box_from_robot, plan_repositioning_push
from motioncone.planning.run import TOLERANCE
from motioncone.planning.search import plan_push_path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_set  # noqa: E402

#: The quasi-static bounds of the paper's push under the ellipsoid (not the exact surface
#: planning_bounds would use for a short contact: the whole face touches here).
BOUNDS = compute_curvature_bounds(PAPER_PUSH)
START = PAPER_START
GOALS = PAPER_GOALS
WORKSPACE = (-8.0, 8.0, -8.0, 8.0)
TIGHT_WORKSPACE = (-3.0, 3.0, -2.0, 2.0)
PAPER_OBSTACLE = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
MOVED_OBSTACLE = EllipticalObstacle(0.8, 1.1, 0.3, 0.2)


def run(goal, obstacles, repeats, workspace):
    times, result = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = plan_push_path(PAPER_PUSH, START, goal, bounds=BOUNDS, workspace=workspace,
                                obstacles=obstacles)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), result


def scene(name, obstacles, target, repeats, workspace=WORKSPACE):
    print(f"\n{name} (target < {target * 1e3:.0f} ms per goal)")
    print(f"{'goal':>10} {'status':>22} {'word':>8} {'length m':>9} {'expanded':>8} "
          f"{'time ms':>8}  target")
    worst = 0.0
    for goal in GOALS:
        t, r = run(goal, obstacles, repeats, workspace)
        worst = max(worst, t)
        word = r.path.word if r.path else "-"
        length = f"{r.path.length:9.3f}" if r.path else f"{'-':>9}"
        print(f"{str(goal):>10} {r.status:>22} {word:>8} {length} {r.expansions:8d} "
              f"{t * 1e3:8.1f}  {'met' if t < target else 'MISSED'}")
    print(f"worst {worst * 1e3:.1f} ms: target {'met' if worst < target else 'MISSED'}")


def describe(plan):
    """The faces pushed, e.g. '0 > 3' (a '>' per repositioning; '(0) > 3': one first)."""
    return " > ".join(str(s.face) if isinstance(s, PushPhase) else
                      (f"({s.from_face})" if i == 0 else "") for i, s in
                      enumerate(plan.steps)).replace(" >  > ", " > ") or "-"


def multi_face(name, obstacles, target, repeats, workspace=PAPER_WORKSPACE, **kw):
    print(f"\n{name} (target < {target * 1e3:.0f} ms per goal)")
    print(f"{'goal':>10} {'status':>22} {'faces':>12} {'dist m':>7} {'cost m':>7} "
          f"{'est s':>6} {'expanded':>8} {'time ms':>8} {'cpu ms':>7}  target")
    worst = 0.0
    for goal in GOALS:
        times, cpu, p = [], [], None
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            p = plan_repositioning_push(PAPER_PUSH, START, goal, workspace=workspace,
                                        obstacles=obstacles, **kw)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        t = float(np.median(times))
        worst = max(worst, t)
        dist = f"{p.distance:7.2f} {p.cost:7.2f} {p.time:6.1f}" if p.success else \
            f"{'-':>7} {'-':>7} {'-':>6}"
        print(f"{str(goal):>10} {p.status:>22} {describe(p):>12} {dist} {p.expansions:8d} "
              f"{t * 1e3:8.1f} {np.median(cpu) * 1e3:7.1f}  "
              f"{'met' if t < target else 'MISSED'}")
    print(f"worst {worst * 1e3:.1f} ms: target {'met' if worst < target else 'MISSED'}")


def same_plans(a, b):
    """Assert that two plans are the same: steps, faces, words, lengths, poses and cost."""
    assert (a.status, a.expansions, len(a.steps)) == (b.status, b.expansions, len(b.steps)), \
        (a.status, a.expansions, b.status, b.expansions)
    assert a.cost == b.cost or abs(a.cost - b.cost) <= 1e-9, (a.cost, b.cost)
    for s, t in zip(a.steps, b.steps, strict=True):
        assert type(s).__name__ == type(t).__name__
        if hasattr(s, "path"):
            assert (s.face, s.path.word) == (t.face, t.path.word)
            assert np.allclose([g.length for g in s.path.segments],
                               [g.length for g in t.path.segments], rtol=0, atol=1e-9)
        else:
            assert (s.from_face, s.to_face, s.poses.shape) == (t.from_face, t.to_face,
                                                                t.poses.shape)
            assert np.allclose(s.poses, t.poses, rtol=0, atol=1e-9)


def _old_planner(path):
    """The copy's planner as ``plan(start, goal, workspace, obstacles)`` and its ellipse."""
    import inspect
    sys.path.insert(0, path)
    old = importlib.import_module("motioncone_old.planning.reposition")
    try:
        old_push = importlib.import_module("motioncone_old.cases").PAPER_PUSH
    except ImportError:  # an older copy
        old_push = importlib.import_module("motioncone_old.planning.run").PAPER_PUSH
    old_obstacle = importlib.import_module("motioncone_old.planning").EllipticalObstacle
    push_first = next(iter(inspect.signature(old.plan_repositioning_push).parameters)) == "push"

    def plan(start, goal, workspace, obstacles):
        args = (old_push, start, goal) if push_first else (start, goal, old_push)
        return old.plan_repositioning_push(*args, workspace=workspace, obstacles=obstacles)
    return plan, old_obstacle


def compare_old_scenes(path):
    """The random scene set and the paper's goals, old against new: the same plans."""
    plan_old, old_obstacle = _old_planner(path)
    cases = [(sc["start"], sc["goal"], sc["ellipses"], scene_set.WORKSPACE)
             for sc in scene_set.scenes()]
    cases += [(START, g, [(o.x, o.y, o.a, o.b, o.theta) for o in obs], PAPER_WORKSPACE)
              for obs in ([], [PAPER_OBSTACLE]) for g in GOALS]
    print(f"\n--- old ({path}) against new on {len(cases)} scenes: the same plans ---")
    print(f"{'case':>5} {'status':>24} {'expanded':>8} {'cost m':>8} {'old ms':>8} "
          f"{'new ms':>8}")
    cpu = []
    for n, (start, goal, ells, ws) in enumerate(cases):
        c0 = time.process_time()
        a = plan_old(start, goal, ws, [old_obstacle(*e) for e in ells])
        c1 = time.process_time()
        b = plan_repositioning_push(PAPER_PUSH, start, goal, workspace=ws,
                                    obstacles=[EllipticalObstacle(*e) for e in ells])
        c2 = time.process_time()
        same_plans(a, b)
        cpu.append((c1 - c0, c2 - c1))
        print(f"{n:5d} {b.status:>24} {b.expansions:8d} {b.cost:8.3f} "
              f"{(c1 - c0) * 1e3:8.1f} {(c2 - c1) * 1e3:8.1f}")
    print("same plans: yes")
    sets = scene_set.scenes()
    scene_cpu = list(zip(cpu[: len(sets)], sets, strict=True))  # the paper's come after
    xy = np.array([c for c, sc in scene_cpu if len(sc["goal"]) == 2]) * 1e3
    pose = np.array([c for c, sc in scene_cpu if len(sc["goal"]) == 3]) * 1e3
    for k, who in enumerate(("old", "new")):  # interleaved scene by scene: the same load
        print(f"{who}: position goals CPU ms p50 {np.median(xy[:, k]):.0f}, p95 "
              f"{np.percentile(xy[:, k], 95):.0f}, max {xy[:, k].max():.0f} | goal poses "
              f"median {np.median(pose[:, k]):.0f}, max {pose[:, k].max():.0f}")


def compare_old(path, repeats):
    """Old (a copy under ``path``) against new, interleaved; the plans must be the same."""
    plan_old, old_obstacle = _old_planner(path)
    print(f"\n--- old ({path}) against new, interleaved, {repeats} runs each; load average "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())} ---")
    print(f"{'scene':>8} {'goal':>8} {'status':>18} {'cost m':>7} {'expanded':>8} "
          f"{'old ms wall/cpu':>16} {'new ms wall/cpu':>16}")
    for name, obstacles in (("none", []), ("obstacle", [PAPER_OBSTACLE])):
        old_obstacles = [old_obstacle(o.x, o.y, o.a, o.b) for o in obstacles]
        for goal in GOALS:
            times = {"old": ([], []), "new": ([], [])}
            for _ in range(repeats):
                plans = {}
                calls = (("old", lambda g=goal, o=old_obstacles: plan_old(
                             START, g, PAPER_WORKSPACE, o)),
                         ("new", lambda g=goal, o=obstacles: plan_repositioning_push(
                             PAPER_PUSH, START, g, workspace=PAPER_WORKSPACE, obstacles=o)))
                for tag, call in calls:
                    t0, c0 = time.perf_counter(), time.process_time()
                    plans[tag] = call()
                    times[tag][0].append(time.perf_counter() - t0)
                    times[tag][1].append(time.process_time() - c0)
                same_plans(plans["old"], plans["new"])
            p = plans["new"]
            cells = [f"{np.median(w) * 1e3:7.1f} /{np.median(c) * 1e3:6.1f}"
                     for w, c in times.values()]
            print(f"{name:>8} {str(goal):>8} {p.status:>18} {p.cost:7.3f} {p.expansions:8d} "
                  f"{cells[0]:>16} {cells[1]:>16}")
    print(f"same plans: yes; load average {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


def held_bounds(margin):
    """Each face's bounds as ``run_push`` plans with them at ``plan_margin=margin``."""
    from motioncone.planning import planning_bounds
    from motioncone.planning.reposition import face_pushes
    return [tuple(float(k) for k in planning_bounds(f).shrunk(margin))
            for f in face_pushes(PAPER_PUSH)]


def delivered_at_start(sc):
    """Whether the box starts within ``run_push``'s tolerance of a position goal."""
    if len(sc["goal"]) != 2:
        return False
    box = box_from_robot(np.asarray(sc["start"], float), 0,
                         (float(PAPER_PUSH.d_ro), float(PAPER_PUSH.y_o)))
    return bool(np.hypot(*(box[:2] - np.asarray(sc["goal"], float))) < TOLERANCE)


def scene_rows(scenes, goal_symmetry=None, margin=0.0):
    """Plan every scene with this checkout: status, CPU seconds, expansions.

    ``margin`` > 0: with the bounds ``run_push`` plans with at that ``plan_margin``.
    """
    bounds = held_bounds(margin) if margin > 0 else None
    rows = []
    for sc in scenes:
        obs = [EllipticalObstacle(*e) for e in sc["ellipses"]]
        c0 = time.process_time()
        p = plan_repositioning_push(PAPER_PUSH, sc["start"], sc["goal"],
                                    workspace=scene_set.WORKSPACE, obstacles=obs,
                                    goal_symmetry=goal_symmetry, bounds=bounds)
        rows.append({"status": str(p.status), "cpu": time.process_time() - c0,
                     "expansions": p.expansions})
    return rows


def summary(name, scenes, rows):
    """The success rate, failures and CPU figures of one run of the scene set."""
    pos = [r for sc, r in zip(scenes, rows, strict=True) if len(sc["goal"]) == 2]
    poses = [r for sc, r in zip(scenes, rows, strict=True) if len(sc["goal"]) == 3]
    ok = sum(r["status"] == "found" for r in pos)
    fails = {}
    for r in pos:
        if r["status"] != "found":
            fails[r["status"]] = fails.get(r["status"], 0) + 1
    cpu = np.array([r["cpu"] for r in pos]) * 1e3
    pose_cpu = np.array([r["cpu"] for r in poses]) * 1e3
    pose_ok = sum(r["status"] == "found" for r in poses)
    print(f"{name:>8}: position goals {ok}/{len(pos)} found ({100 * ok / len(pos):.0f} %), "
          f"failures {fails or '-'}; CPU ms p50 {np.median(cpu):.0f}, p95 "
          f"{np.percentile(cpu, 95):.0f}, max {cpu.max():.0f} | goal poses {pose_ok}/"
          f"{len(poses)} found, CPU ms median {np.median(pose_cpu):.0f}, max "
          f"{pose_cpu.max():.0f}")
    # as run_push plans: a box already within its tolerance of a position goal is
    # delivered where it starts, and nothing is planned (planning time 0)
    at_start = np.array([delivered_at_start(sc) for sc in scenes if len(sc["goal"]) == 2])
    met = ok + sum(r["status"] != "found" for r, a in zip(pos, at_start, strict=True) if a)
    cpu_run = np.where(at_start, 0.0, cpu)
    print(f"{'':>8}  as run_push starts ({int(at_start.sum())} box(es) within "
          f"{TOLERANCE} m of the goal at the start: delivered there, not planned; the others "
          f"with the bounds above): position goals "
          f"{met}/{len(pos)} delivered or planned; CPU ms p50 {np.median(cpu_run):.0f}, "
          f"p95 {np.percentile(cpu_run, 95):.0f}, max {cpu_run.max():.0f}")
    limited = sum(r["status"] == "expansion_limit" for r in pos + poses)
    proven = all(r["status"] in ("found", "no_plan_at_resolution") or a
                 for r, a in zip(pos, at_start, strict=True))
    checks = (("position goals >= 95 % found or delivered at the start",
               met >= 0.95 * len(pos)),
              ("every failure a proven no_plan", proven),
              ("position CPU p95 <= 100 ms (planner alone)", np.percentile(cpu, 95) <= 100),
              ("position CPU p95 <= 100 ms (as run_push starts)",
               np.percentile(cpu_run, 95) <= 100),
              ("position CPU max <= 1 s", cpu.max() <= 1000),
              ("no goal pose at the expansion limit", limited == 0),
              ("goal-pose CPU median <= 1 s", np.median(pose_cpu) <= 1000))
    print(f"{'':>8}  targets: " + "; ".join(f"{t} {'met' if m else 'MISSED'}"
                                            for t, m in checks))


def scene_set_run(old=None, old_results=None, margin=0.0):
    scenes = scene_set.scenes()
    held = (f"each face's bounds shrunk by {margin:g} (as run_push plans)" if margin > 0
            else "each face's full planning_bounds (the planner's default)")
    print(f"\n--- the random scene set ({len(scenes)} scenes, seed 23, workspace "
          f"{scene_set.WORKSPACE}), {held}; load average "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())} ---")
    rows = scene_rows(scenes, margin=margin)
    print(f"{'scene':>5} {'wall':>5} {'goal':>5} {'status':>24} {'expanded':>8} {'cpu ms':>8}")
    for i, (sc, r) in enumerate(zip(scenes, rows, strict=True)):
        print(f"{i:5d} {str(sc['wall']):>5} {'pose' if len(sc['goal']) == 3 else 'xy':>5} "
              f"{r['status']:>24} {r['expansions']:8d} {r['cpu'] * 1e3:8.1f}")
    if old is not None:
        import json
        import subprocess
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
            json.dump(scenes, f)
        env = dict(os.environ, PYTHONPATH=old)
        out = subprocess.run([sys.executable, scene_set.__file__, f.name], env=env,
                             capture_output=True, text=True, check=True).stdout
        old_rows = json.loads(out)
    elif old_results is not None:
        import json
        with open(old_results) as f:
            old_rows = json.loads(f.read().strip().splitlines()[-1])
    else:
        old_rows = None
    summary("this", scenes, rows)
    if old_rows is not None:
        summary("old", scenes, old_rows)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenes", action="store_true", help="plan the random scene set")
    p.add_argument("--old", metavar="DIR", help="with --scenes: an older checkout to run too")
    p.add_argument("--old-results", metavar="FILE",
                   help="with --scenes: the older checkout's rows saved before")
    p.add_argument("--repeats", type=int, default=5, help="runs per goal (median)")
    p.add_argument("--only-repositioning", action="store_true",
                   help="time only the planner with repositionings")
    p.add_argument("--compare-old", metavar="DIR",
                   help="time a copy of an older motioncone (package motioncone_old in DIR) "
                        "against this one and assert the same plans")
    p.add_argument("--plan-margin", type=float, default=0.0, metavar="M",
                   help="with --scenes: plan inside each face's bounds shrunk by M, as "
                        "run_push does (its default 0.1); default 0: the full bounds")
    args = p.parse_args()
    repeats = args.repeats
    if args.plan_margin and not args.scenes:
        p.error("--plan-margin applies to --scenes only")
    if args.plan_margin and (args.compare_old or args.old or args.old_results):
        p.error("--plan-margin does not apply to --compare-old, --old or --old-results "
                "(the older checkouts plan with their own defaults)")
    if not 0.0 <= args.plan_margin < 1.0:
        p.error(f"--plan-margin must be in [0, 1), got {args.plan_margin}")
    if args.scenes and args.compare_old:
        compare_old_scenes(args.compare_old)
        return
    if args.scenes:
        scene_set_run(args.old, args.old_results, args.plan_margin)
        return
    if args.compare_old:
        compare_old(args.compare_old, repeats)
        return
    print(f"k_min {float(BOUNDS.k_min):.4f}, k_max {float(BOUNDS.k_max):.4f} 1/m; "
          f"start {START}; workspace {WORKSPACE}")
    if not args.only_repositioning:
        scene("no obstacle", [], 0.05, repeats)
        scene("the NMPC's obstacle, ellipse at (0.2, 1.1), 0.3 x 0.2", [PAPER_OBSTACLE], 1.0,
              repeats)
        scene("the same ellipse moved to (0.8, 1.1) (a detour exists)", [MOVED_OBSTACLE], 1.0,
              repeats)
        scene("moved ellipse, tight workspace [-4, 4] x [-3, 4]", [MOVED_OBSTACLE], 1.0,
              repeats, (-4.0, 4.0, -3.0, 4.0))
    print(f"\n--- with repositionings, paper workspace {PAPER_WORKSPACE}; load average "
          f"{' '.join(f'{v:.2f}' for v in os.getloadavg())} ---")
    multi_face("no obstacle", [], 0.05, repeats)
    multi_face("the NMPC's obstacle", [PAPER_OBSTACLE], 1.0, repeats)
    multi_face("no obstacle, first plan (improve_expansions=0)", [], 0.05, repeats,
               improve_expansions=0)
    multi_face("the NMPC's obstacle, first plan (improve_expansions=0)", [PAPER_OBSTACLE],
               1.0, repeats, improve_expansions=0)
    multi_face(f"no obstacle, tighter workspace {TIGHT_WORKSPACE}", [], 0.05, repeats,
               TIGHT_WORKSPACE)
    multi_face(f"the NMPC's obstacle, tighter workspace {TIGHT_WORKSPACE}", [PAPER_OBSTACLE],
               1.0, repeats, TIGHT_WORKSPACE)


if __name__ == "__main__":
    main()
