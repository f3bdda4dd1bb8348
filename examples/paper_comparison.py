"""The paper's Table II measured: the NMPC, the LTV MPC baseline and the reactive baseline.

Run: python examples/paper_comparison.py [--full | --quick] [--json]

All three push the paper's 0.32 x 0.48 box (theta_mu = 12 deg, d_ro = 0.66, a 0.67 m
bumper, the Husky's body in the simulator) from (-2, 1) facing +x at 20 Hz:

* ``NMPC``: the paper's stable-pushing NMPC (``StablePushingMPC``, fatrop);
* ``LTV MPC``: the contact forces as decision variables with the friction cones, one QP
  per step linearised about the shifted plan (``LTVPushingMPC``, qpOASES);
* ``reactive``: the PID strategy of Krivic and Piater with repositioning.

Every number is measured here. Success is the box within 0.1 m of its goal on the
paper's three hardest goals d, e, f (the Table's "Goal 1, 2, 3") and, for the two MPCs,
on tracking a reference path (the shortest stable-pushing path to (1, 0)). ``solvable``
lists every solver tried, on which formulation, and the fraction of the cold solves
(from rest at the start, to each of the six goals) it solved; for the LTV MPC also the
QP solvers in closed loop on goal d. Hyper-parameters are counted as the paper counts
them (module constants below).

The default run takes ~20 s of CPU (goals d, e, f for 7 s each, the path for 9 s); ``--full``
runs 30 s per goal, all six goals, and every QP solver in closed loop on goal d.
``--json`` prints the three rows as JSON only.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time
from collections.abc import Iterator

import numpy as np

from motioncone import compute_curvature_bounds, simulate_push
from motioncone.cases import HUSKY_BODY, PAPER_GOALS, PAPER_PUSH, PAPER_START

try:
    import casadi as ca
except ImportError:
    print("skipped: the MPCs need CasADi: pip install \"motioncone[plan]\"")
    sys.exit(0)

from motioncone.planning import (
    LTVController,
    LTVPushingMPC,
    MPCController,
    StablePushingMPC,
    reactive_push,
    shortest_push_path,
)
from motioncone.planning.closed_loop import ReferencePath, push_metrics, to_task_frame

PUSH, START, BODY = PAPER_PUSH, PAPER_START, HUSKY_BODY
GOALS = np.array(PAPER_GOALS)
LABELS = "abcdef"
HARD = [3, 4, 5]  # goals d, e, f: the paper's "three hardest goals"
PERIOD = 0.05
#: The reference path's goal: the shortest stable-pushing path to it.
PATH_GOAL = (1.0, 0.0)
#: Hyper-parameters as the paper counts them (what must be tuned or identified beyond the
#: shared horizon, step and cost weights, which the paper does not count).
HYPER = {
    "NMPC": ["k' = -k''"],
    "LTV MPC": ["mu (bumper-box friction)", "gamma (limit surface)",
                "q_force (force weight)", "q_track (reference weight)",
                "reference_speed (reference timing)"],
    "reactive": ["speed", "kp", "ki", "kd", "realign"],
}


def nmpc(goals: np.ndarray, duration: float, reference=None) -> tuple[list, list]:
    ctrl = MPCController(StablePushingMPC(PUSH), goals, start=START, period=PERIOD,
                         reference=reference)
    tr = simulate_push(PUSH, v=np.zeros(len(ctrl.goals)), duration=duration, dt=PERIOD,
                       controller=ctrl, body=BODY)
    return _metrics(tr, ctrl.goals, ctrl.records), [tr]


def ltv(goals: np.ndarray, duration: float, reference=None,
        solver: str = "qpoases") -> tuple[list, list]:
    ctrl = LTVController(LTVPushingMPC(PUSH, solver=solver), goals, start=START,
                         period=PERIOD, reference=reference)
    tr = simulate_push(PUSH, v=np.zeros(len(ctrl.goals)), duration=duration, dt=PERIOD,
                       controller=ctrl, body=BODY)
    return _metrics(tr, ctrl.goals, ctrl.records), [tr]


def _metrics(tr, goals, records) -> list:
    rows = push_metrics(tr, goals, start=START, bounds=compute_curvature_bounds(PUSH),
                        records=records)
    for r, rec in zip(rows, records, strict=True):
        r["solve_times"] = list(rec.solve_times)
    return rows


def cross_track(tr, reference: ReferencePath) -> float:
    """Largest distance of the box's centre from the reference polyline, metres."""
    box = to_task_frame(START, tr.object_W[0])[:, :2]
    a, b = reference.points[:-1], reference.points[1:]
    ab = b - a
    u = np.clip(np.einsum("tij,ij->ti", box[:, None] - a, ab) / np.einsum("ij,ij->i", ab, ab),
                0.0, 1.0)
    near = a + u[..., None] * ab
    return float(np.hypot(*np.moveaxis(box[:, None] - near, -1, 0)).min(axis=1).max())


@contextlib.contextmanager
def _quiet_stderr(quiet: bool) -> Iterator[None]:
    """Standard error (the C library's too, where CasADi logs) to /dev/null, if ``quiet``."""
    if not quiet:
        yield
        return
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(null)
        os.close(saved)


def cold_solves() -> dict:
    """Which solvers solve each formulation from rest at the start, to the six goals."""
    out: dict[str, dict] = {"NMPC": {}, "LTV MPC": {}}
    x0 = np.r_[START, 0.0, 0.0]
    for solver in ("fatrop", "ipopt"):
        mpc = StablePushingMPC(PUSH, solver=solver)
        ok = [mpc.solve(x0, g).success for g in GOALS]
        out["NMPC"][solver] = dict(formulation="NLP (multiple shooting, 7 variables/stage)",
                                   solved=float(np.mean(ok)))
    for solver in ("qpoases", "proxqp", "osqp", "qrqp"):
        m = LTVPushingMPC(PUSH, solver=solver)
        ok = [m.solve(x0, g).success for g in GOALS]
        out["LTV MPC"][solver] = dict(formulation="LTV QP (3 linearisations from rest)",
                                      solved=float(np.mean(ok)))
    m = LTVPushingMPC(PUSH)
    for solver, stagewise in (("ipopt", False), ("fatrop", False), ("fatrop", True)):
        ok, note = [], ""
        for g in GOALS:
            prob = m.nonlinear_problem(x0, g, stagewise=stagewise)
            opts: dict = dict(expand=True, print_time=False)
            if solver == "ipopt":
                opts["ipopt"] = dict(print_level=0, sb="yes")
            else:
                opts.update(structure_detection="auto", equality=prob["equality"],
                            fatrop=dict(print_level=0))
            try:
                with _quiet_stderr(solver == "fatrop"):  # its structure detection's log
                    s = ca.nlpsol("ltv_nlp", solver, prob["nlp"], opts)
            except RuntimeError as err:  # the structure is the goal's as much as any other's
                note = str(err).split("Fatrop:")[-1].split(".")[0][:100].strip()
                ok += [False] * (len(GOALS) - len(ok))
                break
            s(x0=prob["x0"], lbg=prob["lbg"], ubg=prob["ubg"], lbx=prob["lbx"],
              ubx=prob["ubx"])
            st = s.stats()
            ok.append(bool(st.get("success", False)) if solver == "ipopt" else
                      int(st.get("fatrop", {}).get("return_flag", -1)) in (0, 2))
        form = ("NLP, forces with states 0..N-1 (stage-local)" if stagewise else
                "NLP, forces with states 1..N (the QP's)")
        row = dict(formulation=form, solved=float(np.mean(ok)))
        if note:
            row["error"] = f"cannot be built: {note}"
        out["LTV MPC"][f"{solver} (NLP{', stagewise' if stagewise else ''})"] = row
    return out


def summary(method: str, rows: list, path_row: dict | None, per_step, per_problem,
            solvable) -> dict:
    hard = [rows[i] for i in range(len(rows))]
    reached = [r for r in hard if r["success"]]
    times = np.concatenate([r.get("solve_times", []) for r in hard + (
        [path_row] if path_row else [])]) if method != "reactive" else np.array([])
    key = "max_slide" if method != "reactive" else "slid"
    return dict(
        method=method,
        hyper_parameters=len(HYPER[method]), hyper_parameter_names=HYPER[method],
        decision_variables_per_step=per_step, decision_variables_per_problem=per_problem,
        solvable=solvable,
        success={LABELS[i]: bool(r["success"]) for i, r in zip(HARD_USED, hard, strict=True)},
        success_rate=float(np.mean([r["success"] for r in hard])),
        max_slide=float(max(r[key] for r in hard)),
        time=float(np.mean([r["time"] for r in reached])) if reached else None,
        distance=float(np.mean([r["distance"] for r in reached])) if reached else None,
        solve_time_median=float(np.median(times)) if times.size else None,
        solve_time_p95=float(np.percentile(times, 95)) if times.size else None,
        solver_failures=int(sum(r.get("failures", 0) for r in hard)),
        path_tracking=None if path_row is None else dict(
            success=bool(path_row["success"]), max_cross_track=path_row["cross_track"],
            max_slide=path_row["max_slide"]),
    )


HARD_USED = HARD


def main() -> None:
    global HARD_USED
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--full", action="store_true", help="30 s runs, all goals, all QP solvers")
    p.add_argument("--quick", action="store_true", help="the default run (kept for symmetry)")
    p.add_argument("--json", action="store_true", help="print the rows as JSON only")
    args = p.parse_args()
    full = args.full and not args.quick
    HARD_USED = list(range(6)) if full else HARD
    goals = GOALS[HARD_USED]
    duration = 30.0 if full else 7.0
    t0 = time.perf_counter()
    path = shortest_push_path(PUSH, START, PATH_GOAL)
    ref = ReferencePath.from_path(path)
    path_time = ref.length / 0.4 + 3.0

    solvable = cold_solves()
    n_rows, n_trs = nmpc(goals, duration)
    n_path, n_ptr = nmpc(None, path_time, reference=path)
    n_path[0]["cross_track"] = cross_track(n_ptr[0], ref)
    l_rows, l_trs = ltv(goals, duration)
    l_path, l_ptr = ltv(None, path_time, reference=path)
    l_path[0]["cross_track"] = cross_track(l_ptr[0], ref)
    if full:  # every QP solver in closed loop on goal d
        for solver in ("qpoases", "proxqp", "osqp", "qrqp"):
            r, _ = ltv(GOALS[[3]], duration, solver=solver)
            steps = len(r[0]["solve_times"])
            solvable["LTV MPC"][solver]["closed_loop_goal_d"] = dict(
                failed_steps=r[0]["failures"], steps=steps, success=r[0]["success"],
                solve_time_median=float(np.median(r[0]["solve_times"])))
    r_rows = [reactive_push(PUSH, g, duration=90.0, start=START, body=BODY,
                            period=PERIOD).metrics() for g in goals]
    mpc = StablePushingMPC(PUSH)
    ltv_mpc = LTVPushingMPC(PUSH)
    n = mpc.problem.horizon
    table = [
        summary("NMPC", n_rows, n_path[0], 7, 7 * n + 5, solvable["NMPC"]),
        summary("LTV MPC", l_rows, l_path[0], ltv_mpc.decision_variables_per_stage,
                ltv_mpc.decision_variables, solvable["LTV MPC"]),
        summary("reactive", r_rows, None, 0, 0, {"none": dict(
            formulation="PID, no optimisation", solved=1.0)}),
    ]
    for row in table[:2]:
        assert row["max_slide"] < 1e-3, f"{row['method']} slid the box"
    if args.json:
        print(json.dumps(table, indent=1))
        return
    print(f"Table II measured ({'full' if full else 'quick'}, "
          f"{time.perf_counter() - t0:.0f} s wall); goals "
          f"{', '.join(LABELS[i] for i in HARD_USED)}, path to {PATH_GOAL}")
    head = (f"{'method':>9} {'hyper':>5} {'vars/step':>9} {'vars/QP':>7} {'success':>22} "
            f"{'slide m':>7} {'time s':>6} {'dist m':>6} {'solve ms med/p95':>16} "
            f"{'path: reached, max xtrack m':>28}")
    print(head)
    for r in table:
        succ = " ".join(f"{k}:{'y' if v else 'n'}" for k, v in r["success"].items())
        st = ("-" if r["solve_time_median"] is None else
              f"{r['solve_time_median'] * 1e3:.1f}/{r['solve_time_p95'] * 1e3:.1f}")
        pt = ("-" if r["path_tracking"] is None else
              f"{r['path_tracking']['success']}, {r['path_tracking']['max_cross_track']:.4f}")
        tm = "-" if r["time"] is None else f"{r['time']:.1f}"
        ds = "-" if r["distance"] is None else f"{r['distance']:.2f}"
        print(f"{r['method']:>9} {r['hyper_parameters']:>5} "
              f"{r['decision_variables_per_step']:>9} {r['decision_variables_per_problem']:>7} "
              f"{succ:>22} {r['max_slide']:7.4f} {tm:>6} {ds:>6} {st:>16} {pt:>28}")
    print("\nsolvable (fraction of cold solves from the start to the six goals):")
    for r in table:
        for name, s in r["solvable"].items():
            extra = {k: v for k, v in s.items() if k not in ("formulation", "solved")}
            print(f"  {r['method']:>9} {name:>14}: {s['solved']:.2f}  [{s['formulation']}]"
                  + (f" {extra}" if extra else ""))
    print("\nthe paper: NMPC 1 hyper-parameter, 7 variables, 100 %, 100 %, 0 %, solvable; "
          "reactive 5, -, 100 %, 60 %, 0 %; LTV MPC 5, 11 variables, -, not solvable (ACADOS)")


if __name__ == "__main__":
    main()
