"""Which boxes of the random scene set can reach their goal at all: a check, not a planner.

Run: python benchmarks/scene_reachability.py [--scenes 7 9 10 ...] [--resolution 0.05]
     [--length 0.1] [--bins 72] [--curvatures 5] [--offsets 0]

The global planner reports ``no_plan_at_resolution`` for some position goals of
``benchmarks/scene_set.py``. This asks whether any planner of stable pushes could do
better there, with the planner's own code out of the loop: a breadth-first search over
the box's poses (nearest to the goal first; exhaustive when the goal is not reached) in
which every repositioning is free. At every box pose reached, the
robot may stand on any of the four faces (the face's push of ``face_pushes(PAPER_PUSH)``
shifted along the face by each of ``--offsets`` metres, default 0: centred, each contact
with its own bounds) where its footprint is clear, with no way there needed and
no cost, and push forward along arcs of ``--curvatures`` curvatures spread evenly over
the face's sticking bounds ``[k'', k']`` (``planning_bounds``), ``--length`` metres each,
the robot's footprint (the Husky's, ``scene_set.ROBOT``) and the box tested every 2.5 cm
as shapely rectangles against the walls of the workspace and against each ellipse's
*inscribed* 64-gon (so the obstacles are never larger than they are: the check can only
find more free room than there is); a push blocked on its way ends at its last free
sample. A box pose whose cell (``--resolution`` metres, ``--bins`` headings) was reached
before is not expanded again. The goal is reached when the box's centre comes within
0.1 m of it (``run_push``'s tolerance), also where it starts.

"unreachable" means: no sequence of such pushes (these curvatures and lengths, these
contacts) and free repositionings reaches the goal from the start at this resolution;
it is not a proof for every continuous plan. "reached" is optimistic the other way:
a free repositioning may put the robot on a contact from which no motion of its footprint
leads out. Scene 20's route, for one, switches faces at contacts (in the corner pocket
above the ellipse, against the top wall) from which a lattice search of the footprint's
straight and turning moves (1 cm, 1 degree, no clearance) finds no way out. Each scene
prints its status, the box cells
reached, the box's distance from its goal at the start and the nearest it came, and the
CPU time.
"""

from __future__ import annotations

import argparse
import heapq
import os
import sys
import time

import numpy as np
import shapely

from motioncone.cases import PAPER_PUSH
from motioncone.planning.closed_loop import seated
from motioncone.planning.limits import planning_bounds
from motioncone.planning.reposition import box_from_robot, face_pushes, robot_from_box

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_set  # noqa: E402

#: Metres between the collision samples along a push.
SAMPLE = 0.025
#: The box within this distance of its goal is delivered (metres).
TOLERANCE = 0.1


def rectangles(poses, cx, cy, hx, hy):
    """Shapely rectangles of half sizes (hx, hy) centred at (cx, cy) in each pose's frame."""
    poses = np.asarray(poses, float).reshape(-1, 3)
    corners = np.stack([scene_set._corners(*p, cx, cy, hx, hy) for p in poses])
    return shapely.polygons(corners)


def inscribed(ellipse, n=64):
    """The ellipse's inscribed n-gon: its vertices on the ellipse, so inside it."""
    x, y, a, b, t = ellipse
    u = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    px, py = a * np.cos(u), b * np.sin(u)
    return shapely.Polygon(np.stack([x + np.cos(t) * px - np.sin(t) * py,
                                     y + np.sin(t) * px + np.cos(t) * py], -1))


def arcs(robot, ks, length):
    """Robot poses every SAMPLE along forward arcs of curvatures ks: (len(ks), n, 3)."""
    s = np.linspace(SAMPLE, length, int(round(length / SAMPLE)))
    x, y, th = robot
    out = np.empty((len(ks), len(s), 3))
    for i, k in enumerate(ks):
        if abs(k) < 1e-12:
            out[i] = np.stack([x + s * np.cos(th), y + s * np.sin(th), np.full_like(s, th)], -1)
        else:
            t = th + k * s
            out[i] = np.stack([x + (np.sin(t) - np.sin(th)) / k,
                               y - (np.cos(t) - np.cos(th)) / k, t], -1)
    return out


def contacts(shifts):
    """Per contact: (face, (d_ro, y_o) in R, its sticking bounds), every face and shift."""
    out = []
    for f, p in enumerate(face_pushes(PAPER_PUSH)):
        for shift in shifts:
            try:
                b = planning_bounds(seated(p, (float(p.d_ro), float(p.y_o) + shift)))
            except ValueError:  # the face off the bumper there
                continue
            if not bool(b.feasible):  # nothing sticks there
                continue
            out.append((f, (float(p.d_ro), float(p.y_o) + shift), b))
    return out


def reachable(scene, resolution, bins, length, n_k, max_cells=300_000, shifts=(0.0,)):
    """('reached' | 'unreachable' | 'undecided', cells, nearest distance to the goal)."""
    faces = [(f, off, np.linspace(float(b.k_min), float(b.k_max), n_k))
             for f, off, b in contacts(shifts)]
    start_offset = (float(PAPER_PUSH.d_ro), float(PAPER_PUSH.y_o))
    x0, x1, y0, y1 = scene_set.WORKSPACE
    room_box = shapely.box(x0, y0, x1, y1)
    shapely.prepare(room_box)
    obstacles = shapely.union_all([inscribed(e) for e in scene["ellipses"]]) \
        if scene["ellipses"] else None
    if obstacles is not None:
        shapely.prepare(obstacles)

    def free(robot_poses, box_poses):
        shapes = np.concatenate([rectangles(robot_poses, *scene_set.ROBOT),
                                 rectangles(box_poses, 0.0, 0.0, scene_set.DEPTH / 2,
                                            scene_set.WIDTH / 2)])
        ok = shapely.contains(room_box, shapes)
        if obstacles is not None:
            ok &= ~shapely.intersects(obstacles, shapes)
        n = len(robot_poses)
        return ok[:n] & ok[n:]

    def cell(b):
        return (int(round(b[0] / resolution)), int(round(b[1] / resolution)),
                int(round(b[2] / (2 * np.pi / bins))) % bins)

    goal = np.asarray(scene["goal"][:2], float)
    start = box_from_robot(np.asarray(scene["start"], float), 0, start_offset)
    seen, queue = {cell(start)}, [(0.0, 0, start)]  # nearest to the goal first
    nearest = float(np.hypot(*(start[:2] - goal)))
    if nearest < TOLERANCE:
        return "reached", 1, nearest  # delivered where it starts
    while queue:
        if len(seen) > max_cells:
            return "undecided", len(seen), nearest
        b = heapq.heappop(queue)[2]
        for f, offset, ks in faces:
            robot = robot_from_box(b, f, offset)
            if not free(robot[None], b[None])[0]:
                continue  # no room for the robot on this face
            paths = arcs(robot, ks, length)  # (k, n, 3)
            flat = paths.reshape(-1, 3)
            boxes = box_from_robot(flat, f, offset)
            ok = free(flat, boxes).reshape(paths.shape[:2])
            boxes = boxes.reshape(paths.shape)
            for i in range(len(paths)):
                bad = np.flatnonzero(~ok[i])
                upto = bad[0] if bad.size else paths.shape[1]
                if upto == 0:
                    continue
                d = np.hypot(*(boxes[i, :upto, :2] - goal).T)
                nearest = min(nearest, float(d.min()))
                if d.min() < TOLERANCE:
                    return "reached", len(seen), nearest
                child = boxes[i, upto - 1]  # the push's end, or its last free sample
                c = cell(child)
                if c not in seen:
                    seen.add(c)
                    heapq.heappush(queue, (float(d[-1]), len(seen), child))
    return "unreachable", len(seen), nearest


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", type=int, nargs="+",
                    default=[7, 9, 10, 12, 13, 20, 31, 33, 34])
    ap.add_argument("--resolution", type=float, default=0.05)
    ap.add_argument("--bins", type=int, default=72)
    ap.add_argument("--length", type=float, default=0.1)
    ap.add_argument("--curvatures", type=int, default=5)
    ap.add_argument("--offsets", type=float, nargs="+", default=[0.0],
                    help="shifts of the robot along each face, metres (default 0: centred)")
    args = ap.parse_args(argv)
    all_scenes = scene_set.scenes()
    print(f"cells {args.resolution} m x {360 / args.bins:g} deg, pushes {args.length} m at "
          f"{args.curvatures} curvatures over [k'', k'], contacts shifted by "
          f"{' '.join(f'{o:g}' for o in args.offsets)} m, repositioning free")
    for i in args.scenes:
        sc = all_scenes[i]
        if len(sc["goal"]) != 2:
            print(f"scene {i}: a goal pose, skipped (position goals only)")
            continue
        c0 = time.process_time()
        status, cells, nearest = reachable(sc, args.resolution, args.bins, args.length,
                                           args.curvatures, shifts=tuple(args.offsets))
        at_start = float(np.hypot(sc["start"][0] + float(PAPER_PUSH.d_ro)
                                  * np.cos(sc["start"][2]) - sc["goal"][0],
                                  sc["start"][1] + float(PAPER_PUSH.d_ro)
                                  * np.sin(sc["start"][2]) - sc["goal"][1]))
        print(f"scene {i:2d}: {status:11s} {cells:7d} box cells, {at_start:6.3f} m from the "
              f"goal at the start, nearest {nearest:6.3f} m, "
              f"{time.process_time() - c0:6.1f} s CPU", flush=True)


if __name__ == "__main__":
    main()
