"""The planner's collision workload: robot footprints against ellipses and convex polygons.

Times :mod:`motioncone.planning.collision` against shapely 2's vectorised predicates and
python-fcl (each skipped when not installed) on one workload: ``--poses`` Husky footprints
(0.985 x 0.67 m, centred 7.5 mm ahead of the wheel axis) at random poses in the paper's
workspace against 3 ellipses and 2 convex polygons, at clearance 0 and at the planner's
0.05 m; and counts how often each answer agrees with the exact one. shapely and fcl see
an ellipse as a polygon of ``--sides`` vertices inscribed in it (GEOS has no ellipse) and
fcl as an ellipsoid (its own GJK); the exact answer is bracketed by shapely on an
inscribed and a circumscribed polygon of 4096 vertices.

Run: ``python benchmarks/bench_collision.py`` (``--poses 10000 --fcl-poses 1000``).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from motioncone.cases import HUSKY_BODY, PAPER_PUSH, PAPER_WORKSPACE
from motioncone.planning import EllipticalObstacle
from motioncone.planning.collision import (
    ConvexPolygon,
    body_rectangle,
    centres_from_poses,
    rectangle_corners,
    rectangle_ellipse_distances,
    rectangle_polygon_distances,
    rectangles_clear_of_ellipses,
    rectangles_clear_of_polygons,
)

ELLIPSES = [EllipticalObstacle(0.0, 0.0, 0.5, 0.15, 0.0),
            EllipticalObstacle(1.2, -0.8, 0.4, 0.25, 0.6),
            EllipticalObstacle(-1.0, 1.6, 0.05, 0.6, -0.3)]
POLYGONS = [ConvexPolygon([[1.0, 1.0], [1.8, 1.1], [1.5, 1.9]]),
            ConvexPolygon([[-2.0, -1.5], [-1.2, -1.5], [-1.0, -0.9], [-1.5, -0.5],
                           [-2.1, -0.9]])]


def best_of(fn: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    """Least CPU time of ``repeat`` calls, seconds, and the last result."""
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t)
    return best, out


def small_calls(poses: np.ndarray, centre_R: np.ndarray, half: np.ndarray, n: int,
                calls: int) -> None:
    """CPU per call of ``n`` poses (the planner's calls along one move), microseconds."""
    sub = poses[:n]
    rows = [("motioncone.planning.collision", lambda: ours(sub, centre_R, half, 0.05))]
    try:  # the planner's disc test of today, for scale (robot disc only, ellipses only)
        from motioncone.planning.search import discs_free_each

        box = (-3.0, 3.0, -3.0, 3.0)
        rows.append(("discs_free_each (0.59 m disc, ellipses)",
                     lambda: discs_free_each(sub, 0.59, ELLIPSES, box)))
    except ImportError:
        pass
    try:
        rows.append(("shapely dwithin (64-gon)",
                     shapely_runs(sub, centre_R, half, 0.05, 64)["shapely intersects/dwithin "
                                                                   "(64-gon)"]))
    except ImportError:
        pass
    print(f"\nper call of {n} poses, clearance 0.05 m (CPU microseconds, {calls} calls)")
    for name, fn in rows:
        t = time.process_time()
        for _ in range(calls):
            fn()
        print(f"{name:40s} {1e6 * (time.process_time() - t) / calls:9.1f}")


def ellipse_polygon(e: EllipticalObstacle, sides: int, grow: float = 1.0) -> np.ndarray:
    t = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    x, y = grow * e.a * np.cos(t), grow * e.b * np.sin(t)
    c, s = np.cos(e.theta), np.sin(e.theta)
    return np.c_[e.x + c * x - s * y, e.y + s * x + c * y]


def ours(poses: np.ndarray, centre_R: np.ndarray, half: np.ndarray,
         clearance: float) -> np.ndarray:
    centres = centres_from_poses(poses, centre_R)
    return (rectangles_clear_of_ellipses(centres, poses[:, 2], half, ELLIPSES, clearance)
            & rectangles_clear_of_polygons(centres, poses[:, 2], half, POLYGONS, clearance))


def exact_bracket(corners: np.ndarray, clearance: float) -> tuple[np.ndarray, np.ndarray]:
    """(surely clear, surely not clear) by shapely on 4096-gon brackets of the ellipses."""
    import shapely

    rects = shapely.polygons(corners)
    sure_clear = np.ones(len(rects), bool)
    sure_hit = np.zeros(len(rects), bool)
    for e in ELLIPSES:
        inner = shapely.Polygon(ellipse_polygon(e, 4096))
        outer = shapely.Polygon(ellipse_polygon(e, 4096, 1.0 / np.cos(np.pi / 4096)))
        lo, hi = shapely.distance(rects, outer), shapely.distance(rects, inner)
        deep = shapely.area(shapely.intersection(rects, inner)) > 1e-12
        sure_clear &= lo > clearance if clearance > 0 else lo > 0
        sure_hit |= (hi < clearance) | deep
    for p in POLYGONS:
        d = shapely.distance(rects, shapely.Polygon(p.vertices))
        deep = shapely.area(shapely.intersection(rects, shapely.Polygon(p.vertices))) > 1e-12
        sure_clear &= d >= clearance + 1e-9 if clearance > 0 else ~deep & (d > 1e-9)
        sure_hit |= (d < clearance - 1e-9) | deep
    return sure_clear, sure_hit


def shapely_runs(poses: np.ndarray, centre_R: np.ndarray, half: np.ndarray,
                 clearance: float, sides: int) -> dict[str, Callable[[], np.ndarray]]:
    import shapely

    obstacles = ([shapely.Polygon(ellipse_polygon(e, sides)) for e in ELLIPSES]
                 + [shapely.Polygon(p.vertices) for p in POLYGONS])
    for g in obstacles:
        shapely.prepare(g)

    def rects() -> np.ndarray:
        corners = rectangle_corners(centres_from_poses(poses, centre_R), poses[:, 2], half)
        return shapely.polygons(corners)

    def vectorised() -> np.ndarray:
        r = rects()
        hit = np.zeros(len(r), bool)
        for g in obstacles:
            hit |= (shapely.dwithin(r, g, clearance) if clearance > 0
                    else shapely.intersects(r, g))
        return ~hit

    def tree() -> np.ndarray:
        r = rects()
        index = shapely.STRtree(r)
        if clearance > 0:
            pairs = index.query(obstacles, predicate="dwithin", distance=clearance)
        else:
            pairs = index.query(obstacles, predicate="intersects")
        free = np.ones(len(r), bool)
        free[pairs[1]] = False
        return free

    return {f"shapely intersects/dwithin ({sides}-gon)": vectorised,
            f"shapely STRtree query ({sides}-gon)": tree}


def fcl_run(poses: np.ndarray, centre_R: np.ndarray, half: np.ndarray,
            clearance: float) -> Callable[[], np.ndarray]:
    import fcl

    def prism(v: np.ndarray) -> Any:
        m = len(v)
        verts = np.r_[np.c_[v, np.full(m, -0.5)], np.c_[v, np.full(m, 0.5)]]
        faces = [m, *range(m - 1, -1, -1), m, *range(m, 2 * m)]
        for i in range(m):
            j = (i + 1) % m
            faces += [4, i, j, m + j, m + i]
        return fcl.Convex(verts, m + 2, np.array(faces))

    obstacles = []
    for e in ELLIPSES:
        c, s = np.cos(e.theta), np.sin(e.theta)
        rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        obstacles.append(fcl.CollisionObject(fcl.Ellipsoid(e.a, e.b, 1.0),
                                             fcl.Transform(rot, [e.x, e.y, 0.0])))
    obstacles += [fcl.CollisionObject(prism(p.vertices), fcl.Transform()) for p in POLYGONS]
    body = fcl.CollisionObject(fcl.Box(2 * half[0], 2 * half[1], 1.0), fcl.Transform())
    centres = centres_from_poses(poses, centre_R)

    def run() -> np.ndarray:
        free = np.ones(len(poses), bool)
        for k, ((x, y), th) in enumerate(zip(centres, poses[:, 2], strict=True)):
            c, s = np.cos(th), np.sin(th)
            body.setTransform(fcl.Transform(np.array([[c, -s, 0.0], [s, c, 0.0],
                                                      [0.0, 0.0, 1.0]]), [x, y, 0.0]))
            for o in obstacles:
                if clearance > 0:
                    d = fcl.distance(body, o, fcl.DistanceRequest(), fcl.DistanceResult())
                    hit = d < clearance
                else:
                    hit = fcl.collide(body, o, fcl.CollisionRequest(), fcl.CollisionResult())
                if hit:
                    free[k] = False
                    break
        return free

    return run


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=10_000)
    parser.add_argument("--fcl-poses", type=int, default=1000,
                        help="poses fcl is timed on (its time is scaled to --poses)")
    parser.add_argument("--sides", type=int, default=64, help="vertices of an ellipse in shapely")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--small", type=int, default=30, help="poses of one small call")
    parser.add_argument("--calls", type=int, default=200, help="small calls timed")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    x0, x1, y0, y1 = PAPER_WORKSPACE
    poses = np.c_[rng.uniform(x0, x1, args.poses), rng.uniform(y0, y1, args.poses),
                  rng.uniform(-np.pi, np.pi, args.poses)]
    centre_R, half = body_rectangle(HUSKY_BODY, PAPER_PUSH.d_ro - PAPER_PUSH.depth / 2)
    corners = rectangle_corners(centres_from_poses(poses, centre_R), poses[:, 2], half)
    print(f"{args.poses} Husky footprints, {len(ELLIPSES)} ellipses, {len(POLYGONS)} "
          f"polygons; best of {args.repeat}")
    for clearance in (0.0, 0.05):
        sure_clear, sure_hit = exact_bracket(corners, clearance)
        print(f"\nclearance {clearance} m: {sure_clear.sum()} surely clear, {sure_hit.sum()} "
              f"surely not, {(~sure_clear & ~sure_hit).sum()} undecided by the bracket")
        print(f"{'method':40s} {'CPU ms':>9s} {'x ours':>8s} {'wrong clear':>12s} "
              f"{'wrong hit':>10s}")
        base, got = best_of(lambda c=clearance: ours(poses, centre_R, half, c), args.repeat)
        rows = [("motioncone.planning.collision", base, got, args.poses)]
        try:
            for name, fn in shapely_runs(poses, centre_R, half, clearance, args.sides).items():
                t, out = best_of(fn, args.repeat)
                rows.append((name, t, out, args.poses))
        except ImportError:
            print("(shapely 2 not installed: skipped)")
        try:
            n = min(args.fcl_poses, args.poses)
            run = fcl_run(poses[:n], centre_R, half, clearance)
            t, out = best_of(run, 1)
            rows.append((f"python-fcl (timed on {n}, scaled)", t * args.poses / n, out, n))
        except ImportError:
            print("(python-fcl not installed: skipped)")
        for name, t, out, n in rows:
            wrong_clear = int(np.sum(out & sure_hit[:n]))
            wrong_hit = int(np.sum(~out & sure_clear[:n]))
            print(f"{name:40s} {1e3 * t:9.2f} {t / base:8.1f} {wrong_clear:12d} {wrong_hit:10d}")
    small_calls(poses, centre_R, half, min(args.small, args.poses), args.calls)
    # how conservative the ellipse distances are: against the bracket's inscribed polygon
    d = rectangle_ellipse_distances(centres_from_poses(poses, centre_R), poses[:, 2], half,
                                    ELLIPSES)
    p = rectangle_polygon_distances(centres_from_poses(poses, centre_R), poses[:, 2], half,
                                    POLYGONS)
    print(f"\nnearest ellipse {d.min():.4f} m, nearest polygon {p.min():.4f} m "
          f"(negative: penetration)")


if __name__ == "__main__":
    main()
