"""Global stable-pushing plans with repositionings: all six paper goals and the obstacle case.

Run: python examples/global_paths.py [--plot FILE] [--workspace X0 X1 Y0 Y1] [--nmpc]

The paper's scene: the robot starts at (-2, 1) facing +x with the
0.32 x 0.48 box on its 0.67 m bumper (theta_mu = 12 deg, d_ro = 0.66: bounds +-0.322 1/m
on the long faces, +-0.287 1/m on the short ones, d_ro = 0.74 there). The workspace is
the paper's motion-capture area as documented here: the 4 m square spanned by the goals
and the start (x and y in [-2, 2]) plus a 1 m margin, so x and y in [-3, 3]; the robot's
footprint and the box (the rectangles they are) stay inside it and outside the obstacle
(ellipse at (0.2, 1.1), semi-axes 0.3 x 0.2, goal (2, 1)).

For each goal, ``plan_repositioning_push`` plans pushes and repositionings (cost: the
robot's distance plus 1 m per repositioning) and ``execute_plan`` runs the plan in
``motioncone.sim`` phase by phase (the path-tracking controller, 0.5 m/s, 20 Hz, the
Husky's body behind the bumper; repositionings kinematic at 0.5 m/s and 1 rad/s). The
table gives what the simulator measured and compares the goals the paper's NMPC averages
over with its numbers. ``--plot FILE`` draws the plans to scale. A few seconds.

``--nmpc`` runs every push phase under the paper's NMPC instead, tracking the phase's
box path (``NMPCPhaseTracking``: ``MPCController(..., reference=phase.path)``, the face's
push and bounds, the obstacle in its constraints, each phase ended once delivered),
planned as ``motioncone push`` plans: with each face's bounds shrunk by
``DEFAULT_PLAN_MARGIN`` (0.1) of their half-width, so that the NMPC holding the full
bounds has room to correct (needs CasADi, about 10 s more).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from motioncone.cases import PAPER_GOALS, PAPER_PUSH, PAPER_START, PAPER_WORKSPACE
from motioncone.planning import EllipticalObstacle, NMPCPhaseTracking
from motioncone.planning.collision import rectangle_corners
from motioncone.planning.execute import execute_plan
from motioncone.planning.limits import planning_bounds
from motioncone.planning.reposition import PushPhase, face_pushes, plan_repositioning_push
from motioncone.planning.run import DEFAULT_PLAN_MARGIN

START = PAPER_START
GOALS = dict(zip("abcdef", PAPER_GOALS, strict=True))
OBSTACLE = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
WORKSPACE = PAPER_WORKSPACE
#: The paper's averages over its three hardest goals (its "d, e, f"): NMPC and reactive.
PAPER = {"NMPC": (6.53, 13.2), "reactive": (8.53, 58.4)}


def run_case(goal, obstacles, workspace, nmpc=False):
    margin = {}
    if nmpc:  # as run_push plans: inside the bounds the trackers hold
        margin["bounds"] = [tuple(float(k) for k in planning_bounds(p).shrunk(
            DEFAULT_PLAN_MARGIN)) for p in face_pushes(PAPER_PUSH)]
    plan = plan_repositioning_push(PAPER_PUSH, START, goal, workspace=workspace,
                                   obstacles=obstacles, **margin)
    if not plan.success:
        return plan, None, None
    tracking = NMPCPhaseTracking(plan, obstacles) if nmpc else None
    run = execute_plan(PAPER_PUSH, plan, workspace=workspace, obstacles=obstacles,
                       controller=tracking, planner_options=margin)  # replans as planned
    return plan, run, tracking


def faces_of(plan):
    """The faces pushed in order, '>' per repositioning; '(k) >' a repositioning first."""
    return " > ".join(str(s.face) if isinstance(s, PushPhase) else
                      (f"({s.from_face})" if i == 0 else "") for i, s in
                      enumerate(plan.steps)).replace(" >  > ", " > ")


def table(cases, workspace, nmpc=False):
    who = "NMPC tracking each phase" if nmpc else "path-tracking controller"
    print(f"{who}; workspace x in [{workspace[0]}, {workspace[1]}], y in [{workspace[2]}, "
          f"{workspace[3]}]; start {START}")
    print(f"{'case':>12} {'faces':>10} {'rep':>3} {'plan m':>7} {'sim m':>6} {'sim s':>6} "
          f"{'est s':>6} {'left m':>7} {'slide m':>8} {'viol':>8} {'touch':>5} {'in ws':>5} "
          f"{'plan ms':>7}" + (f" {'fails':>5} {'solve ms':>8}" if nmpc else ""))
    out = {}
    for name, (goal, obstacles) in cases.items():
        plan, run, tracking = run_case(goal, obstacles, workspace, nmpc)
        out[name] = (plan, run)
        if run is None:
            print(f"{name:>12} {plan.status} ({plan.expansions} expansions, "
                  f"{plan.planning_time * 1e3:.0f} ms)")
            continue
        print(f"{name:>12} {faces_of(plan):>10} {len(plan.repositionings):3d} "
              f"{plan.distance:7.2f} {run.distance:6.2f} {run.time:6.1f} {plan.time:6.1f} "
              f"{run.final_distance:7.4f} {run.max_slide:8.1e} {run.max_violation:8.1e} "
              f"{str(run.touched):>5} {str(run.in_workspace and run.clear_of_obstacles):>5} "
              f"{plan.planning_time * 1e3:7.0f}", end="")
        if tracking is not None:  # the NMPC's failed solves and median solve time
            fails, solve = tracking.solver_stats()
            print(f" {fails:5d} {solve * 1e3:8.1f}", end="")
        print()
    return out


def compare(out):
    print("\nagainst the paper (averages over three goals; distance m, time s):")
    for label, names in (("goals d, e, f (the paper's labels)", "def"),
                         ("goals c, e, f (the turning ones)", "cef")):
        runs = [out[n][1] for n in names if out[n][1] is not None]
        if len(runs) == 3:
            d, t = np.mean([r.distance for r in runs]), np.mean([r.time for r in runs])
            print(f"  here, {label}: {d:.2f} m, {t:.1f} s")
    for who, (d, t) in PAPER.items():
        print(f"  paper {who}: {d:.2f} m, {t:.1f} s")


def plot(out, workspace, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Ellipse, Polygon, Rectangle

    def box_corners(pose):
        return rectangle_corners(pose[:2], pose[2], (0.16, 0.24))

    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    panels = [(axes[0], list(GOALS), "The six goals"), (axes[1], ["a + obstacle"],
                                                         "Obstacle case, goal (2, 1)")]
    for ax, names, title in panels:
        for i, name in enumerate(names):
            plan, run = out[name]
            col = colours[i % len(colours)]
            if run is None:
                continue
            for step in run.steps:
                if step.kind == "push":
                    box = step.trajectory.object_W[0]
                    ax.plot(step.poses[:, 0], step.poses[:, 1], "--", color=col, lw=0.9)
                    ax.plot(box[:, 0], box[:, 1], "-", color=col, lw=1.8)
                    ax.add_patch(Polygon(box_corners(box[-1]), closed=True, fill=False,
                                         ec=col, lw=0.8))
                else:
                    ax.plot(step.poses[:, 0], step.poses[:, 1], ":", color=col, lw=1.2)
            goal = plan.goal
            ax.plot(*goal, marker="*", ms=12, color=col, ls="none")
            ax.annotate(f"{name[0]} ({len(plan.repositionings)} rep.)", goal, xytext=(6, 6),
                        textcoords="offset points", fontsize=8, color=col)
        x0, x1, y0, y1 = workspace
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="k", lw=1.2))
        ax.add_patch(Polygon(box_corners(np.array([-1.34, 1.0, 0.0])), closed=True,
                             fill=False, ec="k", lw=1))
        ax.plot(*START[:2], "ks", ms=5)
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlim(x0 - 0.2, x1 + 0.2)
        ax.set_ylim(y0 - 0.2, y1 + 0.2)
        ax.set_xlabel(r"$x$ in W [m]")
        ax.set_ylabel(r"$y$ in W [m]")
        ax.grid(alpha=0.3)
    o = OBSTACLE
    axes[1].add_patch(Ellipse((o.x, o.y), 2 * o.a, 2 * o.b, angle=np.degrees(o.theta),
                              fc="0.6", ec="k"))
    axes[0].plot([], [], "k--", lw=0.9, label="robot pushing (wheel axis)")
    axes[0].plot([], [], "k-", lw=1.8, label="box centre")
    axes[0].plot([], [], "k:", lw=1.2, label="robot repositioning")
    axes[0].legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"\nwrote {path}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--plot", metavar="FILE", help="draw the plans to scale into FILE")
    p.add_argument("--workspace", type=float, nargs=4, default=WORKSPACE,
                   metavar=("X0", "X1", "Y0", "Y1"), help="the workspace rectangle, m")
    p.add_argument("--nmpc", action="store_true",
                   help="also run each push phase under the NMPC tracking its path")
    args = p.parse_args()
    ws = tuple(args.workspace)
    cases = {name: (g, []) for name, g in GOALS.items()}
    cases["a + obstacle"] = (GOALS["a"], [OBSTACLE])
    t0 = time.perf_counter()
    out = table(cases, ws)
    compare(out)
    print(f"\n{time.perf_counter() - t0:.1f} s in all")
    runs = [out]
    if args.nmpc:
        try:
            import casadi  # noqa: F401
        except ImportError:
            print("--nmpc skipped: the NMPC needs CasADi: pip install \"motioncone[plan]\"")
        else:
            print()
            runs.append(table(cases, ws, nmpc=True))
            compare(runs[-1])
    if ws == WORKSPACE:  # the documented result: every case reached, cleanly
        for result in runs:
            for name, (_, run) in result.items():
                assert run is not None and run.success, name
                assert run.max_slide < 1e-9 and run.max_violation < 1e-9, name
                assert not run.touched and run.in_workspace and run.clear_of_obstacles, name
    if args.plot:
        plot(out, ws, args.plot)


if __name__ == "__main__":
    main()
