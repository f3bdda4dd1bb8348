"""motioncone against the MuJoCo physics engine, or Drake (docs/validation.md).

By default (a few seconds): the paper's case in MuJoCo -- the curvature where the box
starts to slide, bracketed to 2 %, next to the exact-surface bound and motioncone.sim's
threshold under the same slide criterion, and the slide at 1.25 k'.

    python examples/engine_validation.py             # the paper's case (seconds)
    python examples/engine_validation.py --quick     # three cases (under a minute)
    python examples/engine_validation.py --full --plot docs/validation.png --table FILE
                                                     # the published sweep (minutes)
    python examples/engine_validation.py --full --stiff-bumper   # MuJoCo's default solimp
    python examples/engine_validation.py --facts     # what the engine's settings change
    python examples/engine_validation.py --nmpc      # the NMPC with MuJoCo as the plant
    python examples/engine_validation.py --nmpc-slide   # why the NMPC's box slides there
    python examples/engine_validation.py --full --engine drake   # the sweep in Drake

``--engine drake`` runs the paper's case, ``--quick`` and ``--full`` in Drake instead
(extra ``drake``); the other options are MuJoCo's. Without the engine's extra it says so
and exits 0.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys

import numpy as np

from motioncone import PushConfiguration
from motioncone.cases import PAPER_MU, PAPER_PUSH, PAPER_START


def paper_case(engine: str = "mujoco") -> None:
    from motioncone.validation.report import agreement
    from motioncone.validation.sweep import quick_cases, run_case

    r = run_case(quick_cases()[0], "k_max", rel_tol=0.04, fractions=(1.1, 1.25),
                 engine=engine)
    a = agreement(r)
    print(f"the paper's case (12 deg, d_ro = 0.66 m, 0.32 x 0.48 m box), k_max, {engine}:")
    for name, k in r.predicted.items():
        print(f"  predicted ({name:<11}) {k:.4f} 1/m")
    print(f"  engine: stuck at {r.engine.stick_k:.4f}, slid at {r.engine.slide_k:.4f} "
          f"(1 mm in 4 s); motioncone.sim: {r.sim.stick_k:.4f} .. {r.sim.slide_k:.4f}")
    print(f"  engine zero-slide threshold {a['zero_slide_k']:.4f} "
          f"(the exact bound's error against it: {100 * a['exact']:+.2f} %, > 0 unsafe)")
    for s in r.slides:
        print(f"  slide at {s['f']:g} k': engine {1e3 * s['engine_slide']:.3f} mm, "
              f"sim {1e3 * s['sim_slide']:.3f} mm")
    if engine == "mujoco":  # the planar box: the predicted bound sticks
        assert r.engine.stick_k >= r.predicted["exact"]


def facts() -> None:
    """What the engine's settings change, measured on the paper's case (about a minute)."""
    from dataclasses import replace

    from motioncone import PressureDistribution, compute_curvature_bounds
    from motioncone.validation import EngineSettings, run_arc, sim_slide, support_grid
    from motioncone.validation.sweep import exact_push

    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    kp = float(compute_curvature_bounds(exact_push(push)).k_max)
    base = EngineSettings()
    sim = {f: float(sim_slide(exact_push(push), f * kp)[0]) for f in (1.1, 1.25)}
    print(f"exact k' = {kp:.5f}; sim slides 1.1 k': {1e3 * sim[1.1]:.3f} mm, "
          f"1.25 k': {1e3 * sim[1.25]:.3f} mm")

    def show(label: str, settings: EngineSettings, fractions=(0.0, 0.5, 0.9, 1.1)) -> None:
        parts = []
        for f in fractions:
            r = run_arc(push, f * kp, settings=settings)
            parts.append(f"{f:g}k': {1e3 * r.slid_distance:.3f} mm "
                         f"(at least {r.floor_contacts} supports down)")
        print(f"{label:<34}", "; ".join(parts), flush=True)

    show("explicit floor friction", base)
    show("MuJoCo's own floor friction", replace(base, floor="engine"), (0.0, 0.5))
    show("impratio 10 (creep)", replace(base, impratio=10.0), (0.5, 0.9, 1.1))
    show("noslip 10 iterations", replace(base, noslip_iterations=10), (0.5, 0.9, 1.1))
    show("default solimp at the bumper", replace(base, bumper_solimp=(0.9, 0.95, 0.001)),
         (0.9, 1.1))
    show("stiffer contacts solref 0.002", replace(base, solref=(0.002, 1.0)), (0.9, 1.1))
    show("1 cm support grid", replace(base, grid=0.01), (0.9, 1.1))
    # the grid's own discretisation of the exact surface, without the engine
    for spacing in (0.02, 0.01):
        pts, w = support_grid(0.32, 0.48, spacing=spacing)
        grid = PressureDistribution.point_supports(pts, w, depth=0.32, width=0.48)
        b = compute_curvature_bounds(PushConfiguration.from_pressure(grid, push.mu, 0.66))
        print(f"exact bound of the {100 * spacing:g} cm grid itself: {float(b.k_max):.5f} "
              f"({float(b.k_max) / kp - 1:+.1e} relative)")


def nmpc() -> None:
    """The NMPC experiments of docs/planning.md (goals a-d, the obstacle) in both plants."""
    import time

    from motioncone import simulate_push
    from motioncone.planning import EllipticalObstacle, StablePushingMPC
    from motioncone.planning.closed_loop import MPCController, to_task_frame
    from motioncone.validation import engine_closed_loop

    push = PAPER_PUSH
    start = PAPER_START
    obstacle = EllipticalObstacle(0.2, 1.1, 0.3, 0.2)
    cases = [("a", (2, 1), []), ("b", (2, 0), []), ("c", (2, -1), []), ("d", (0, 1), []),
             ("a + obstacle", (2, 1), [obstacle])]
    print(f"{'goal':>13} {'plant':>7} {'reached s':>9} {'final m':>7} {'slide mm':>8} "
          f"{'along mm':>8} {'yaw mrad':>8} {'touch %':>7} {'wall s':>6}")
    for label, goal, obstacles in cases:
        for plant in ("sim", "mujoco"):
            mpc = StablePushingMPC(push, obstacles=obstacles)
            ctrl = MPCController(mpc, [goal], start=start, period=0.05)
            t0 = time.perf_counter()
            # one controller, unchanged, on either plant; both return a PushTrajectory
            if plant == "sim":
                tr = simulate_push(push, v=np.zeros(1), duration=16.0, dt=0.05,
                                   controller=ctrl)
                rel, touch, box = tr.object_R[0], tr.contact[0] > 0, tr.object_W[0]
            else:
                et = engine_closed_loop(push, ctrl, duration=16.0)
                rel, touch, box = et.object_R, et.contact > 0, et.object_W
            wall = time.perf_counter() - t0
            d = rel - rel[0]
            reached = ctrl.records[0].reached
            final = np.hypot(*(np.asarray(goal) - to_task_frame(start, box[-1])[:2]))
            print(f"{label:>13} {plant:>7} {'-' if reached is None else f'{reached:.2f}':>9} "
                  f"{final:7.3f} {1e3 * np.hypot(d[:, 0], d[:, 1]).max():8.3f} "
                  f"{1e3 * np.abs(d[:, 1]).max():8.3f} {1e3 * np.abs(d[:, 2]).max():8.3f} "
                  f"{100 * touch.mean():7.1f} {wall:6.1f}", flush=True)


def nmpc_slide() -> None:
    """The slide of the NMPC's turns in the engine, taken apart (a few minutes).

    First steady arcs (the robot accelerates at the NMPC's 0.5 m/s^2 to ``v`` on an arc
    of fixed curvature, then holds it for 1 m), with the box's centripetal inertia and
    with it cancelled by an external force, next to
    :func:`motioncone.steady_turn.steady_turn_bounds`; then
    the NMPC's goals c and b under lower speed limits, margins, the exact bound, and
    with the centripetal force cancelled.
    """
    from motioncone import compute_curvature_bounds
    from motioncone.steady_turn import steady_turn_bounds
    from motioncone.validation import engine_closed_loop
    from motioncone.validation.sweep import exact_push

    push = PAPER_PUSH
    kx = float(compute_curvature_bounds(exact_push(push)).k_max)
    print(f"steady arcs (exact k' = {kx:.4f} 1/m, mu_g = 0.5): along-bumper slide, mm, "
          "during the ramp / over the 1 m hold; 'cancelled': no centripetal inertia")
    print(f"{'v m/s':>6} {'model k/k_exact':>15} {'k/k_exact':>9} {'ramp':>6} {'cancelled':>9} "
          f"{'hold':>7} {'cancelled':>9} {'hold - cancelled':>16}")
    for v_top in (0.05, 0.1, 0.25, 0.5):
        model = steady_turn_bounds(exact_push(push), v_top, floor_friction=0.5)[1] / kx
        for f in (0.9, 0.95, 0.975, 1.0):
            (r0, h0), (r1, h1) = (_ramp_hold(engine_closed_loop, push, f * kx, v_top, c)
                                  for c in (False, True))
            print(f"{v_top:6.2f} {model:15.4f} {f:9.3f} {r0:6.2f} {r1:9.2f} {h0:7.2f} {h1:9.2f} "
                  f"{h0 - h1:16.2f}", flush=True)
    _nmpc_variants(push, kx)


def _ramp_hold(run, push, k, v_top, cancel, accel=0.5, hold=1.0):
    """(slide during the ramp, slide over the hold) along the bumper, mm."""
    def ctrl(state):
        v = min(v_top, accel * (state.t + 0.05))
        return v, k * v

    t_ramp = v_top / accel
    et = run(push, ctrl, duration=round(t_ramp + hold / v_top + 0.05, 2),
             cancel_centripetal=cancel)
    y = 1e3 * (et.object_R[:, 1] - et.object_R[0, 1])
    i = int(np.searchsorted(et.t, t_ramp + 0.05 - 1e-9))
    return abs(y[i]), abs(y[-1] - y[i])


def _nmpc_variants(push, kx) -> None:
    from motioncone import compute_curvature_bounds
    from motioncone.planning import RobotLimits, StablePushingMPC
    from motioncone.planning.closed_loop import MPCController
    from motioncone.steady_turn import steady_turn_bounds
    from motioncone.validation import engine_closed_loop
    from motioncone.validation.sweep import exact_push

    k_qs = float(compute_curvature_bounds(push).k_max)
    dyn = 1.0 - steady_turn_bounds(push, 0.5, floor_friction=0.5)[1] / k_qs
    variants = [("v_max 0.5 (the paper's)", {}, False),
                ("v_max 0.25", {"limits": RobotLimits(v_max=0.25)}, False),
                ("v_max 0.1", {"limits": RobotLimits(v_max=0.1)}, False),
                ("margin 0.05", {"margin": 0.05}, False),
                (f"margin {dyn:.3f} (steady_turn_bounds)", {"margin": dyn}, False),
                ("margin 0.1", {"margin": 0.1}, False), ("margin 0.2", {"margin": 0.2}, False),
                ("exact bound", {"bounds": compute_curvature_bounds(exact_push(push))}, False),
                ("centripetal cancelled", {}, True)]
    print(f"\nthe NMPC in the engine (start (-2, 1, 0)); k' = {k_qs:.4f} (exact {kx:.4f})")
    print(f"{'variant':>34} {'goal':>7} {'reached s':>9} {'along mm':>8} {'max |k|':>7} "
          f"{'s at bound':>10} {'max v2|k|':>9}")
    for label, kw, cancel in variants:
        for goal in ((2, -1), (2, 0)):
            mpc = StablePushingMPC(push, **kw)
            ctrl = MPCController(mpc, [goal], start=PAPER_START, period=0.05)
            et = engine_closed_loop(push, ctrl, duration=8.0 / mpc.limits.v_max,
                                    cancel_centripetal=cancel)
            v, w = et.command[:, 0], et.command[:, 1]
            k = np.abs(w) / np.maximum(v, 1e-9)
            held = float(mpc.bounds.shrunk(mpc.margin)[1])
            reached = ctrl.records[0].reached
            print(f"{label:>34} {str(goal):>7} {'-' if reached is None else f'{reached:.2f}':>9} "
                  f"{1e3 * np.abs(et.object_R[:, 1] - et.object_R[0, 1]).max():8.2f} "
                  f"{k.max():7.4f} {0.05 * np.count_nonzero(k > 0.99 * held):10.2f} "
                  f"{(v * v * k).max():9.4f}", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the three-case quick sweep")
    parser.add_argument("--full", action="store_true", help="the full sweep (minutes)")
    parser.add_argument("--plot", metavar="FILE", help="write the figure (with a sweep)")
    parser.add_argument("--table", metavar="FILE", help="write the Markdown table")
    parser.add_argument("--stiff-bumper", action="store_true",
                        help="MuJoCo's default solimp at the bumper (the sensitivity run)")
    parser.add_argument("--facts", action="store_true",
                        help="check the known facts about the engine (docs/validation.md)")
    parser.add_argument("--nmpc", action="store_true",
                        help="the NMPC goals a-d and the obstacle case, sim vs MuJoCo plant")
    parser.add_argument("--nmpc-slide", action="store_true",
                        help="why the NMPC's box slides in the engine (minutes)")
    parser.add_argument("--engine", choices=("mujoco", "drake"), default="mujoco",
                        help="the engine of the paper's case, --quick and --full "
                             "(default MuJoCo)")
    args = parser.parse_args(argv)
    if args.engine == "drake" and (args.facts or args.nmpc or args.nmpc_slide
                                   or args.stiff_bumper):
        parser.error("--facts, --nmpc, --nmpc-slide and --stiff-bumper are MuJoCo's")
    module, extra = ("pydrake", "drake") if args.engine == "drake" else ("mujoco", "mujoco")
    if importlib.util.find_spec(module) is None:
        print(f'{args.engine} is not installed (pip install "motioncone[{extra}]"): '
              "nothing to run")
        return 0
    if args.facts:
        facts()
        return 0
    if args.nmpc:
        nmpc()
        return 0
    if args.nmpc_slide:
        nmpc_slide()
        return 0
    if not (args.quick or args.full):
        paper_case(args.engine)
        return 0
    from motioncone.validation import full_cases, quick_cases, run_sweep
    from motioncone.validation.report import plot_results, results_table

    def bar(done: int, total: int, label: str) -> None:
        print(f"{done}/{total} {label}", file=sys.stderr, flush=True)

    if args.full:
        cases = full_cases()
        if args.stiff_bumper:
            from dataclasses import replace

            cases = [replace(c, settings=replace(c.settings, bumper_solimp=(0.9, 0.95, 0.001)))
                     for c in cases]
        results = run_sweep(cases, progress=bar, engine=args.engine)
    else:
        results = run_sweep(quick_cases(), sides_of=lambda c: ("k_max",), rel_tol=0.01,
                            fractions=(1.25,), progress=bar, engine=args.engine)
    table = results_table(results)
    print(table)
    if args.table:
        with open(args.table, "w") as fh:
            fh.write(table)
    if args.plot:
        plot_results(results, args.plot)
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
