"""The Boxer pushes a box around the room: waypoints through the global planner.

Run: python examples/boxer_room.py [--json] [--plot FILE]

The paper's Boxer (``motioncone.cases.BOXER``) pushes the 0.32 x 0.48 m box
(theta_mu = 12 deg) through a sequence of waypoints in a 6 x 6 m room: along one wall,
round a corner, along the next. Each leg is one :func:`motioncone.planning.run_push`
with the global planner (pushes from any face, repositionings round the box, the NMPC
tracking each push, the Boxer's body in the simulator), from where the last leg left the
robot and the box. A leg ending on another face of the box starts the next leg with that
face's push (:func:`~motioncone.planning.face_pushes`). The waypoints are chosen, as
the paper's were, so that the turns cannot be pushed at the bound's radius inside the
room: the planner switches face at each corner. A few seconds.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from motioncone.cases import BOXER, PAPER_BOX

try:
    import casadi  # noqa: F401
except ImportError:
    print("skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone import compute_curvature_bounds
from motioncone.planning import face_pushes, run_push

PUSH = BOXER.push(*PAPER_BOX)
ROOM = (-3.0, 3.0, -3.0, 3.0)
START = (-2.2, -1.5, 0.0)
#: The box's waypoints, metres: along the south wall, up the east side, along the north.
WAYPOINTS = ((1.2, -1.5), (1.2, 1.5), (-1.5, 1.5))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE", help="draw the robot's and the box's paths")
    args = p.parse_args()
    push, start = PUSH, np.array(START)
    legs, paths = [], []
    for wp in WAYPOINTS:
        run = run_push(push, start, wp, planner="global", robot=BOXER, workspace=ROOM,
                       duration=60.0)
        r = run.report
        legs.append(dict(waypoint=list(wp), status=str(r["status"]), success=bool(r["success"]),
                         switches=int(r["repositionings"]), faces=list(r["faces"]),
                         max_slide=float(r["max_slide"]),
                         final_distance=float(r["final_distance"]), time=float(r["time"]),
                         distance=float(r["distance"]),
                         d_ro=float(push.d_ro)))
        paths.append((run.robot_W[:, :2], run.object_W[:, :2]))
        if not run.success:
            break
        start = run.robot_W[-1].copy()
        if r["faces"] and r["faces"][-1] != 0:  # the box now meets the bumper on another face
            push = face_pushes(push)[r["faces"][-1]]
    total = dict(
        delivered=all(leg["success"] for leg in legs) and len(legs) == len(WAYPOINTS),
        switches=sum(leg["switches"] for leg in legs),
        max_slide=max(leg["max_slide"] for leg in legs),
        time=sum(leg["time"] for leg in legs), distance=sum(leg["distance"] for leg in legs))
    if args.json:
        print(json.dumps(dict(legs=legs, total=total), indent=1))
        return
    b = compute_curvature_bounds(PUSH)
    print(f"Boxer, 0.32 x 0.48 box, bounds +-{b.k_max:.4f} 1/m (turn radius "
          f"{1 / b.k_max:.2f} m), room {ROOM}, start {START}")
    print(f"{'waypoint':>14} {'status':>10} {'switches':>8} {'faces':>6} {'slide m':>8} "
          f"{'left m':>6} {'time s':>6} {'dist m':>6}")
    for leg in legs:
        print(f"{str(tuple(leg['waypoint'])):>14} {leg['status']:>10} {leg['switches']:>8} "
              f"{str(leg['faces']):>6} {leg['max_slide']:8.1e} {leg['final_distance']:6.3f} "
              f"{leg['time']:6.1f} {leg['distance']:6.2f}")
    print(f"total: delivered {total['delivered']}, {total['switches']} face switches, "
          f"largest slide {total['max_slide']:.1e} m, {total['time']:.1f} s, "
          f"{total['distance']:.2f} m driven")
    assert total["delivered"]
    assert total["max_slide"] < 1e-3
    if args.plot:
        draw(paths, args.plot)


def draw(paths: list, file: str) -> None:
    """The robot's (red) and the box's (blue) paths, the waypoints (green), the room."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.2, 4.2))
    x0, x1, y0, y1 = ROOM
    ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], "k-", lw=1)
    for i, (robot, box) in enumerate(paths):
        ax.plot(*robot.T, "r-", lw=1, label="robot" if i == 0 else None)
        ax.plot(*box.T, "b-", lw=1.5, label="box" if i == 0 else None)
    ax.plot(*np.array(WAYPOINTS).T, "go", label="waypoints")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7, loc="center")
    fig.tight_layout()
    fig.savefig(file, dpi=120)
    print(f"wrote {file}")


if __name__ == "__main__":
    main()
