"""The ``motioncone`` command line: ``bounds`` prints the paper's case as compute_curvature_bounds
computes it (text, RFC 8259 JSON, plots, both limit-surface models, unknown loads); bad
options and unwritable files exit 2 with one line and no traceback; ``push`` delivers the
paper's goals and reports what the simulator measured; ``validate`` checks its output
first; the console script and ``python -m`` run every command.
"""

import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest

from motioncone import compute_curvature_bounds
from motioncone.cases import PAPER_MU
from motioncone.cli import main


def test_default_is_the_paper_husky_case(capsys):
    assert main(["bounds"]) == 0
    out = capsys.readouterr().out
    assert "0.32206" in out and "-0.32206" in out and "closed_form" in out
    # the turning radius of the safe (exact-surface) k' = 0.32172 1/m leads
    assert f"{1 / 0.3217164781:.5g} m" in out and "3.1083 m" in out
    assert "contact the closed form needs" in out


def test_json_keys_and_values(capsys):
    assert main(["bounds", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("k_min", "k_max", "feasible", "regime"):
        assert key in data
    assert data["k_max"] == pytest.approx(0.3220553965, rel=1e-9)
    assert data["feasible"] is True and data["regime"] == "closed_form"


def test_friction_angle_and_mu_agree(capsys):
    main(["bounds", "--json", "--friction-angle", "20"])
    a = json.loads(capsys.readouterr().out)
    main(["bounds", "--json", "--mu", "0.36397023426620234"])
    b = json.loads(capsys.readouterr().out)
    assert a["k_max"] == pytest.approx(b["k_max"], rel=1e-12)


def test_short_contact_and_infeasible(capsys):
    main(["bounds", "--json", "--contact", "0.0", "0.02"])
    d = json.loads(capsys.readouterr().out)
    assert d["regime"] == "contact_limited" and d["k_max"] < 0.32
    main(["bounds", "--json", "--contact", "0.2", "0.2"])
    d = json.loads(capsys.readouterr().out)
    assert d["feasible"] is False and d["k_max"] is None  # JSON has no NaN: null


def test_closed_form_only(capsys):
    main(["bounds", "--json", "--closed-form-only"])
    d = json.loads(capsys.readouterr().out)
    assert d["regime"] == "unchecked" and d["depth"] is None


@pytest.mark.parametrize(
    "argv, match",
    [
        (["bounds", "--mu", "-1"], "--mu must be finite and >= 0.0"),
        (["bounds", "--d-ro", "0"], "--d-ro must be"),
        (["bounds", "--contact", "0.3", "0.4"], "--contact must lie on the pushed face"),
        (["bounds", "--plot", "."], "cannot write --plot .: expected a file name"),
        (["bounds", "--plot", ""], "cannot write --plot : expected a file name"),
        (["bounds", "--plot", "bounds"], "the extension '(none)' is not one of"),
        (["bounds", "--friction-angle", "95"], "--friction-angle must be in"),
        (["bounds", "--mu", "0.2", "--friction-angle", "10"], "not allowed with"),
        (["bounds", "--bogus"], "unrecognized arguments"),
        (["bounds", "--mu", "abc"], "invalid float value"),
    ],
)
def test_bad_options_exit_2_with_one_line(argv, match, capsys):
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and match in err


def test_console_script_entry_point():
    out = subprocess.run([sys.executable, "-m", "motioncone.cli", "bounds", "--json"],
                         capture_output=True, text=True, check=True).stdout
    assert json.loads(out)["regime"] == "closed_form"


def test_help(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["bounds", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "--friction-angle" in out and "Exit codes" in out


def test_plot_writes_the_construction_figure(tmp_path, capsys):
    out = tmp_path / "cone.png"
    assert main(["bounds", "--plot", str(out)]) == 0
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    assert f"wrote {out}" in capsys.readouterr().out


def test_plot_to_a_bad_path_exits_2(tmp_path, capsys):
    assert main(["bounds", "--plot", str(tmp_path / "missing" / "x.png")]) == 2
    assert "cannot write --plot" in capsys.readouterr().err


def test_top_level_help_lists_the_subcommand(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    assert "bounds" in out and "Exit codes" in out


def test_limit_surface_options(capsys):
    main(["bounds", "--json", "--limit-surface", "exact"])
    exact = json.loads(capsys.readouterr().out)
    assert exact["limit_surface"] == "exact"
    assert exact["k_max"] == pytest.approx(0.3217164781, rel=1e-8)  # the exact surface
    assert exact["closed_form_half_span"] is None
    main(["bounds", "--json", "--gamma", "20", "--contact", "-0.24", "0.02"])
    stiff = json.loads(capsys.readouterr().out)
    main(["bounds", "--json", "--contact", "-0.24", "0.02"])
    default = json.loads(capsys.readouterr().out)
    assert stiff["k_min"] != default["k_min"]  # gamma moves the contact-end bound
    assert main(["bounds", "--limit-surface", "exact"]) == 0
    assert "limit surface" in capsys.readouterr().out


def test_python_dash_m():
    out = subprocess.run([sys.executable, "-m", "motioncone", "bounds", "--json"],
                         capture_output=True, text=True, check=True).stdout
    assert json.loads(out)["k_max"] == pytest.approx(0.3220553965, rel=1e-9)


def test_json_is_rfc_8259_with_null_for_infinities_and_nan(capsys):
    assert main(["bounds", "--json", "--y-o", "-4", "--d-ro", "0.66"]) == 0  # mu |y_o| > d_ro
    text = capsys.readouterr().out
    d = json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert d["regime"] == "unbounded" and d["feasible"] is True
    assert None in (d["k_min"], d["k_max"])
    with pytest.raises(SystemExit) as exc:
        main(["bounds", "--help"])
    assert exc.value.code == 0
    assert "null stands for" in " ".join(capsys.readouterr().out.split())


def test_no_negative_zero(capsys):
    assert main(["bounds", "--mu", "0"]) == 0
    out = capsys.readouterr().out
    assert "-0 " not in out and "-0]" not in out and "[-0," not in out
    assert main(["bounds", "--mu", "0", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert all(str(v) != "-0.0" for v in d.values())


def test_bare_command_prints_usage_and_exits_2(capsys):
    assert main([]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "usage:" in captured.err and "bounds" in captured.err


@pytest.mark.parametrize(
    "argv, match",
    [
        (["bounds", "--d-ro", "1e308"],
         "--d-ro must be finite and > 0.0 and within 1e-100..1e+100"),
        (["bounds", "--d-ro", "1e-300"], "--d-ro must be finite and > 0.0 and within"),
        (["bounds", "--d-ro", "1e200", "--depth", "1e-200", "--width", "1e-200"],
         "--d-ro must be finite and > 0.0 and within"),
        (["bounds", "--d-ro", "1e90", "--depth", "1e-90", "--width", "1e-90"],
         "cannot be represented"),
        (["bounds", "--y-o", "1e308"], "--y-o must be finite and at most 1e+100 in magnitude"),
        (["bounds", "--d-ro", "1" + "0" * 400], "too large for a floating-point number"),
        (["bounds", "--mu", "9" * 5000], "too large for a floating-point number"),
    ],
)
def test_extreme_scales_exit_2_with_a_message_and_no_warning(argv, match):
    run = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", "motioncone",
                          *argv], capture_output=True, text=True)
    assert run.returncode == 2 and run.stdout == ""
    assert len(run.stderr.strip().splitlines()) == 1 and match in run.stderr
    assert "Warning" not in run.stderr and "Traceback" not in run.stderr


def test_extreme_but_representable_scales_still_answer(capsys):
    # beyond 1e-60 m the bounds are computed in units of d_ro (k scales as 1/length)
    assert main(["bounds", "--json", "--d-ro", "6.6e-81", "--depth", "3.2e-81",
                 "--width", "4.8e-81"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["regime"] == "closed_form" and d["k_max"] == pytest.approx(0.3220553965e80)


def test_a_closed_pipe_ends_quietly():
    proc = subprocess.Popen([sys.executable, "-m", "motioncone", "bounds", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before the first write (like | head -0)
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 1
    assert err == ""


def test_plot_error_comes_before_any_output(tmp_path, capsys):
    assert main(["bounds", "--plot", str(tmp_path / "missing" / "x.png")]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "cannot write --plot" in captured.err


def test_version(capsys):
    from motioncone import __version__

    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"motioncone {__version__}"


def test_plot_without_matplotlib_names_the_extra(tmp_path, capsys, monkeypatch):
    monkeypatch.delitem(sys.modules, "motioncone.plot", raising=False)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # as if not installed
    assert main(["bounds", "--plot", str(tmp_path / "x.png")]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert 'pip install "motioncone[plot]"' in captured.err


def test_both_models_side_by_side(capsys):
    """Whenever a footprint is known the table and the JSON carry both limit surfaces."""
    assert main(["bounds", "--contact", "-0.24", "0.02", "--json"]) == 0
    models = json.loads(capsys.readouterr().out)["models"]
    ell = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48,
                                   contact=(-0.24, 0.02))
    exact = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48,
                                     contact=(-0.24, 0.02), limit_surface="exact")
    assert models["ellipsoid"]["k_min"] == float(ell.k_min)
    assert models["exact"]["k_min"] == float(exact.k_min)
    assert models["exact"]["regime"] == "contact_limited"
    # the ellipsoid's k'' is conservative here (12 % inside the exact one), but its k' is
    # 0.1 % beyond: the unsafe side, and said so
    assert float(ell.k_min) > float(exact.k_min) and float(ell.k_max) > float(exact.k_max)
    assert models["ellipsoid_unsafe"]
    pct = models["ellipsoid_vs_exact_percent"]["k_min"]
    assert pct == pytest.approx(100 * (float(ell.k_min) / float(exact.k_min) - 1))
    assert main(["bounds", "--contact", "-0.24", "0.02", "--limit-surface", "exact"]) == 0
    out = capsys.readouterr().out
    assert "k', paper's ellipsoid" in out and "unsafe" in out and "note" in out
    assert main(["bounds", "--closed-form-only", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"] is None


def _rows(text: str) -> dict[str, str]:
    """The text table as {label: value} (two spaces or more part them)."""
    return dict(re.split(r"\s{2,}", line, maxsplit=1) for line in text.splitlines())


@pytest.mark.parametrize("argv", [[], ["--contact", "-0.24", "0.02"]])
def test_bounds_leads_with_the_exact_surfaces_safe_bounds(capsys, argv):
    assert main(["bounds", *argv]) == 0
    rows = _rows(capsys.readouterr().out)
    contact = (-0.24, 0.02) if argv else None
    exact = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48, contact=contact,
                                     limit_surface="exact")
    ell = compute_curvature_bounds(PAPER_MU, 0.66, depth=0.32, width=0.48, contact=contact)
    labels = list(rows)
    # the first bounds printed are the exact surface's, the ellipsoid's after them
    assert labels.index("k' (k_max)") < labels.index("k', paper's ellipsoid")
    assert rows["limit surface"].startswith("exact")
    assert rows["k' (k_max)"].startswith(f"{float(exact.k_max):.5g} 1/m")
    assert rows["k'' (k_min)"].startswith(f"{float(exact.k_min):.5g} 1/m")
    for key, label in (("k_max", "k', paper's ellipsoid"), ("k_min", "k'', paper's ellipsoid")):
        e, x = float(getattr(ell, key)), float(getattr(exact, key))
        value = rows[label]
        assert value.startswith(f"{e:.5g} 1/m") and f"({e - x:+.2g} 1/m" in value
        beyond = (e > x) if key == "k_max" else (e < x)  # the side that admits a slide
        assert ("unsafe" in value) == beyond
    # the paper's headline k' = 0.32206 is not the first k' printed: 0.32172 is
    assert rows["k' (k_max)"].startswith("0.32172")


def test_unknown_load_bounds_lie_inside_the_uniform_boxs(capsys):
    assert main(["bounds", "--json", "--load", "unknown"]) == 0
    unknown = json.loads(capsys.readouterr().out)
    assert main(["bounds", "--json", "--limit-surface", "exact"]) == 0
    uniform = json.loads(capsys.readouterr().out)
    # every load includes the uniform one: the any-load interval lies inside its bounds
    assert uniform["k_min"] <= unknown["k_min"] < 0 < unknown["k_max"] <= uniform["k_max"]
    assert unknown["load"] == "unknown" and unknown["regime"] == "closed_form"
    assert main(["bounds", "--json", "--load", "unknown", "--centre-region", "footprint"]) == 0
    nothing = json.loads(capsys.readouterr().out)
    assert nothing["k_min"] == nothing["k_max"] == 0.0  # only the straight push is left


def test_unknown_load_rejects_options_it_cannot_honour(capsys):
    assert main(["bounds", "--load", "unknown", "--gamma", "6"]) == 2
    assert "--load unknown" in capsys.readouterr().err
    assert main(["bounds", "--load", "unknown", "--centre-region", "0.1"]) == 2
    assert "--centre-region takes vertices X,Y" in capsys.readouterr().err


def test_push_delivers_the_paper_goal_a_and_reports_what_the_simulator_measured(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "2", "1", "--duration", "15", "--local"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["success"] and r["box_distance_to_goal"] < 0.1 and 5 < r["time"] < 15
    assert r["status"] == "delivered"
    assert r["max_slide"] < 1e-9 and r["max_constraint_violation"] <= 1e-9
    assert set(r) >= {"success", "time", "robot_distance", "max_constraint_violation", "max_slide",
                      "solve_time_median"}


def test_push_local_reports_a_goal_inside_the_turning_circle_as_not_reached(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "0", "0", "--duration", "8", "--local"]) == 1
    cap = capsys.readouterr()
    r = json.loads(cap.out)
    assert cap.err.count("\n") == 1 and "not delivered" in cap.err and "--duration" in cap.err
    assert not r["success"] and r["time"] is None and r["max_slide"] < 1e-9
    assert r["planner"] == "local" and r["status"] == "not_delivered"


def test_push_global_reaches_the_goal_inside_the_turning_circle_by_repositioning(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "0", "0"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["planner"] == "global" and r["plan_status"] == "found"
    assert r["success"] and r["box_distance_to_goal"] < 0.1
    # the box starts at (-1.34, 1): the robot drives at least its way less the tolerance
    assert r["robot_distance"] >= np.hypot(1.34, 1.0) - 0.1
    assert r["repositionings"] >= 1 and len(r["faces_pushed"]) == r["repositionings"] + 1
    # the robot docks on the new face in closed loop: sub-millimetre slides at the touch
    assert r["max_slide"] < 1e-3 and r["max_constraint_violation"] <= 1e-3
    assert not r["robot_touched_box"] and r["in_workspace"] and r["solver_failures"] == 0
    assert r["repositionings_not_replanned"] == 0


def test_push_global_in_a_workspace_too_small_says_no_plan(capsys):
    pytest.importorskip("casadi")
    # a corridor 1.4 m wide: the robot's disc (0.59 m) cannot pass the box's (0.29 m) to
    # push it back the way it came, and no forward arc turns it round: no plan, not an error
    assert main(["push", "--json", "--start", "-0.5", "0", "0", "--goal", "-0.8", "0",
                 "--workspace", "-1.7", "1.7", "-0.7", "0.7"]) == 1
    cap = capsys.readouterr()
    r = json.loads(cap.out)
    assert cap.err == ("motioncone: no plan inside the workspace -1.7 1.7 -0.7 0.7 at the "
                       "planner's resolution: try --workspace, another --start or fewer "
                       "obstacles\n")
    assert not r["success"] and r["plan_status"] == "no_plan_at_resolution"
    assert r["status"] == "no_plan_at_resolution"
    assert r["robot_distance"] == 0.0 and r["box_distance_to_goal"] == pytest.approx(0.96)
    # the same corridor, the goal ahead: a straight push
    assert main(["push", "--json", "--start", "-1", "0", "0", "--goal", "0.9", "0",
                 "--workspace", "-1.7", "1.7", "-0.7", "0.7"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["success"] and r["repositionings"] == 0 and r["faces_pushed"] == [0]
    assert main(["push", "--workspace", "1", "-1", "0", "1"]) == 2
    assert "--workspace 1 -1 0 1: expected X0 X1 Y0 Y1" in capsys.readouterr().err


def test_push_rejects_bad_obstacles(capsys):
    assert main(["push", "--obstacle", "0", "1", "-0.3", "0.2", "0"]) == 2
    assert "--obstacle 0 1 -0.3 0.2 0: expected X Y A B THETA" in capsys.readouterr().err
    assert main(["push", "--obstacle", "0", "1", "0.3", "0", "0"]) == 2
    assert "semi-axes A and B > 0 metres" in capsys.readouterr().err


def test_push_plot_and_progress_bar(capsys, tmp_path):
    pytest.importorskip("casadi")
    pytest.importorskip("matplotlib")
    out = tmp_path / "run.png"
    assert main(["push", "--json", "--goal", "0", "1", "--duration", "10", "--plot", str(out),
                 "--progress", "--local"]) == 0
    cap = capsys.readouterr()
    r = json.loads(cap.out)
    # a straight push: the box's centre starts d_ro ahead of the robot at x = -2 and the
    # local run stops it LOCAL_STOP_TOLERANCE short of x = 0: the robot drives 2 - 0.66 -
    # 0.03 m
    from motioncone.planning.run import LOCAL_STOP_TOLERANCE
    assert r["success"] and r["robot_distance"] == pytest.approx(
        2 - 0.66 - LOCAL_STOP_TOLERANCE, abs=0.01)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cap.err.rstrip().endswith("100%") and "pushing [" in cap.err
    assert main(["push", "--goal", "0", "1", "--no-progress"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and cap.out.startswith("status ")
    assert cap.out.splitlines()[1].split() == ["success", "yes"]


def test_push_plot_to_an_unwritable_place_is_an_error(capsys, tmp_path):
    pytest.importorskip("casadi")
    pytest.importorskip("matplotlib")
    bad = tmp_path / "no" / "such" / "dir" / "run.png"
    assert main(["push", "--goal", "0", "1", "--plot", str(bad)]) == 2
    assert "cannot write --plot" in capsys.readouterr().err


def test_push_a_goal_where_the_box_already_is_is_delivered_at_once(capsys):
    pytest.importorskip("casadi")
    # the box starts d_ro = 0.66 m ahead of the robot at (-2, 1): at (-1.34, 1), and 2 cm
    # off that is within the 0.1 m tolerance too
    for goal in (["-1.34", "1"], ["-1.34", "1.02"]):
        assert main(["push", "--json", "--goal", *goal]) == 0
        r = json.loads(capsys.readouterr().out)
        assert r["success"] and r["time"] == 0.0 and r["robot_distance"] == 0.0
        assert r["plan_status"] == r["status"] == "delivered_at_start"


def test_push_checks_the_plot_file_before_the_run(capsys, tmp_path):
    for bad, why in ((tmp_path / "run.txt", "extension '.txt'"),
                     (tmp_path / "no" / "run.png", "no such directory")):
        assert main(["push", "--goal", "0", "0", "--plot", str(bad)]) == 2
        cap = capsys.readouterr()
        assert why in cap.err and cap.out == ""  # nothing ran, nothing printed


def test_python_m_motioncone_cli_runs_every_command():
    for cmd in ("push", "validate", "bounds"):
        res = subprocess.run([sys.executable, "-m", "motioncone.cli", cmd, "--help"],
                             capture_output=True, text=True, timeout=60)
        assert res.returncode == 0 and "usage:" in res.stdout, res.stderr


def test_validate_checks_its_output_before_the_sweep(capsys, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("")
    assert main(["validate", "--quick", "-o", str(afile)]) == 2
    cap = capsys.readouterr()
    assert "is not a directory" in cap.err and cap.out == ""


def test_push_says_which_end_leaves_the_workspace(capsys):
    pytest.importorskip("casadi")
    # the robot's 0.59 m disc at x = 2.8 leaves the [-3, 3] square; a box goal at y = 2.9
    # leaves it by the box's 0.29 m disc
    for argv, status in ((["--start", "2.8", "1", "0", "--goal", "0", "0"],
                          "start_outside_workspace"),
                         (["--goal", "0", "2.9"], "goal_outside_workspace")):
        assert main(["push", "--json", *argv]) == 1
        cap = capsys.readouterr()
        r = json.loads(cap.out)
        assert cap.err.count("\n") == 1 and "workspace -3 3 -3 3: try --workspace" in cap.err
        assert not r["success"] and r["plan_status"] == r["status"] == status
        assert r["robot_touched_box"] is None and r["in_workspace"] is None


# --- motioncone push: the box, the robot, the scene and the outcome ---------------------

def _run_push_takes(keyword):
    """Skip unless run_push takes ``keyword`` (the option cannot reach the run otherwise)."""
    import inspect

    from motioncone.planning.run import run_push

    if keyword not in inspect.signature(run_push).parameters:
        pytest.skip(f"run_push takes no {keyword!r} keyword in this tree")


def _true_geometry():
    """Skip unless the planner tests the true shapes (robot footprint and box rectangles)."""
    from motioncone.planning import world

    if not hasattr(world, "footprint_of"):
        pytest.skip("the planner models robot and box as discs in this tree")


def _push_json(argv, capsys, code=0):
    """``motioncone push --json ARGV``: its exit code checked (unless None), the report and
    stderr."""
    result = main(["push", "--json", *argv])
    assert code is None or result == code
    cap = capsys.readouterr()
    return json.loads(cap.out), cap.err


def _csv(path):
    """A saved run's table: column name -> array (numbers; empty cells NaN)."""
    rows = path.read_text().splitlines()
    head = [h.removesuffix("[0]") for h in rows[0].split(",")]  # one run: batch index 0
    cells = [r.split(",") for r in rows[1:]]
    out = {}
    for j, name in enumerate(head):
        try:
            out[name] = np.array([float(c[j]) if c[j] else np.nan for c in cells])
        except ValueError:
            out[name] = np.array([c[j] for c in cells])
    return out


def _npz(path):
    """A saved run's arrays, one run: the batch axis (of size 1, if any) dropped."""
    with np.load(path) as z:
        out = {k: z[k] for k in z.files}
    if out["robot_W"].ndim == 3:
        out = {k: v[0] if v.ndim and v.shape[0] == 1 and k != "t" else v
               for k, v in out.items()}
    return out


def _corners(poses, centre, half):
    """Corners in W, (T, 4, 2), of a rectangle fixed in a frame at ``poses`` (T, 3)."""
    x, y, th = poses[:, 0], poses[:, 1], poses[:, 2]
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * half + centre  # (4, 2), CCW
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    return np.stack([x[:, None] + c * local[:, 0] - s * local[:, 1],
                     y[:, None] + s * local[:, 0] + c * local[:, 1]], axis=-1)


def _gap_to_ellipse(corners, x0, y0, a, b, theta):
    """Per rectangle, the distance from the ellipse to it in the ellipse's unit-circle
    coordinates less 1: < 0 where they overlap (an affine map keeps convexity and
    overlap)."""
    c, s = np.cos(theta), np.sin(theta)
    dx, dy = corners[..., 0] - x0, corners[..., 1] - y0
    p = np.stack([(c * dx + s * dy) / a, (-s * dx + c * dy) / b], axis=-1)  # (T, 4, 2)
    q = np.roll(p, -1, axis=1)
    e = q - p
    # the origin inside the (counter-clockwise) parallelogram: on the left of every edge
    inside = np.all(e[..., 0] * (-p[..., 1]) - e[..., 1] * (-p[..., 0]) >= 0, axis=1)
    t = np.clip(-np.sum(p * e, axis=-1) / np.sum(e * e, axis=-1), 0, 1)
    dist = np.hypot(*np.moveaxis(p + t[..., None] * e, -1, 0)).min(axis=1)
    return np.where(inside, -1.0, dist - 1.0)


def test_the_independent_geometry_check_sees_an_overlap():
    """The checks of the saved runs below: a unit square against a unit circle."""
    square = _corners(np.array([[1.4, 0, 0], [1.6, 0, 0], [0, 0, 0.3]]), (0, 0), (0.5, 0.5))
    gap = _gap_to_ellipse(square, 0, 0, 1, 1, 0)
    assert gap[0] < 0 < gap[1] and gap[2] == -1.0
    assert gap[1] == pytest.approx(0.1)
    # the ellipse turned upright: 0.5 m across x, the square's near side at x = 0.9
    assert _gap_to_ellipse(square, 0, 0, 2, 0.5, np.pi / 2)[0] == pytest.approx(0.9 / 0.5 - 1)


@pytest.mark.parametrize("argv, match", [
    (["--duration", "3"], "--duration applies to --local only"),
    (["--local", "--workspace", "-4", "4", "-4", "4"], "--workspace needs the global planner"),
    (["--local", "--goal", "1", "1", "0"], "a goal heading (--goal X Y THETA) needs the global"),
    (["--goal-symmetry", "pi"], "--goal-symmetry needs a goal heading"),
    (["--seed", "3"], "--seed seeds the noises"),
    (["--local", "--no-replan"], "--no-replan needs the global planner"),
    (["--local", "--plan-margin", "0.1"], "--plan-margin needs the global planner"),
    (["--plan-margin", "1"], "--plan-margin must be a fraction in [0, 1), got 1"),
    (["--plan-margin", "-0.1"], "--plan-margin must be a fraction in [0, 1), got -0.1"),
    (["--actuation-noise", "-0.1"], "--actuation-noise must be a relative standard deviation"),
    (["--goal", "1", "2", "3", "4"], "--goal: expected X Y [THETA], got 4 numbers"),
    (["--goal", "1"], "--goal: expected X Y [THETA], got 1 numbers"),
    (["--robot", "tank"], "expected husky or boxer or LENGTH,WIDTH"),
    (["--robot", "0.8,0"], "width must be a positive number of metres"),
    (["--friction-angle", "90"], "--friction-angle must be in [0, 90)"),
    (["--depth", "0"], "--depth must be a positive number of metres"),
    (["--width", "-0.4"], "--width must be a positive number of metres"),
    # the box's face behind the axle, beyond the body; a bumper wider than reason; off the face
    (["--d-ro", "0.1"], "at x = -0.06 m, behind the wheel axis"),
    (["--d-ro", "1.2"], "beyond the robot's 0.985 m body"),
    (["--bumper-width", "2.1"], "--bumper-width 2.1: bumper_width = 2.1"),
    (["--bumper-offset", "0.6", "--bumper-width", "0.1"], "does not reach the pushed face"),
    (["--obstacle-polygon", "0", "0", "2", "0", "1", "0.5", "2", "2", "0", "2"],
     "must make a convex polygon"),
    (["--obstacle-polygon", "0", "0", "1", "1", "1", "0", "0", "1"], "must make a convex"),
    (["--obstacle-polygon", "0", "0", "1", "0", "1"], "3 corners or more, got 5 numbers"),
    (["--latency", "0.07"], "--latency must be a whole number of 0.05 s control periods"),
    (["--friction-range", "14", "9"], "--friction-range must be LO <= HI"),
    (["--true-friction-angle", "95"], "--true-friction-angle must be in (0, 90)"),
    (["--speed", "0", "--floor-friction", "0.5"], "--speed must be a positive number of m/s"),
    (["--floor-friction", "-1"], "--floor-friction must be a friction coefficient > 0"),
    (["--pose-noise", "-0.01", "1"], "--pose-noise takes standard deviations >= 0"),
    (["--plant", "gazebo"], "invalid choice: 'gazebo'"),
    (["--workspace", "-3", "3", "2", "2"], "--workspace -3 3 2 2: expected X0 X1 Y0 Y1"),
    (["--obstacle", "1", "1", "0", "0.3", "0"], "--obstacle 1 1 0 0.3 0: expected X Y A B"),
    (["--save", "run.txt"], "cannot write --save run.txt: the extension '.txt' is not one of "
                            ".npz, .csv"),
    (["--save", "/no/such/dir/run.npz"], "no such directory"),
])
def test_push_bad_or_inapplicable_options_exit_2_with_one_line(argv, match, capsys):
    with pytest.raises(SystemExit) as exc:
        raise SystemExit(main(["push", *argv]))
    assert exc.value.code == 2
    cap = capsys.readouterr()
    assert cap.out == "" and len(cap.err.strip().splitlines()) == 1, cap.err
    assert match in cap.err


def test_push_options_make_the_push_the_robot_and_the_scene():
    """What the options give run_push, against hand-computed values."""
    from motioncone.cases import BOXER, HUSKY
    from motioncone.cli import _push_options, build_parser

    def options(*argv):
        return _push_options(build_parser().parse_args(["push", *argv]))

    o = options()  # the paper's case
    assert float(o.push.d_ro) == 0.66 and o.push.contact.tolist() == [-0.24, 0.24]
    assert float(o.push.mu) == PAPER_MU and o.robot is HUSKY and "robot" not in o.keywords
    assert o.start == (-2.0, 1.0, 0.0) and o.goal == (2.0, 1.0)
    o = options("--robot", "boxer", "--depth", "0.39", "--width", "0.59",
                "--friction-angle", "20")
    assert o.keywords["robot"] is BOXER and float(o.push.d_ro) == pytest.approx(0.375 + 0.195)
    assert o.push.contact.tolist() == pytest.approx([-0.275, 0.275])  # the 0.55 m bumper
    assert float(o.push.mu) == pytest.approx(np.tan(np.radians(20)))
    o = options("--depth", "1.0", "--width", "0.6", "--d-ro", "1.2", "--bumper-width", "0.5",
                "--bumper-offset", "0.1")
    assert o.robot.axle_to_bumper == pytest.approx(0.7)  # the bumper line at d_ro - depth/2
    assert float(o.push.d_ro) == pytest.approx(1.2)
    assert o.push.bumper.tolist() == pytest.approx([-0.15, 0.35])
    assert o.push.contact.tolist() == pytest.approx([-0.15, 0.3])  # bumper cut by the face
    o = options("--robot", "0.8,0.5")
    assert (o.robot.length, o.robot.width, o.robot.bumper_width) == (0.8, 0.5, 0.5)
    assert float(o.push.d_ro) == pytest.approx(0.4 + 0.16)
    o = options("--degrees", "--start", "0", "0", "90", "--goal", "1", "2", "-45",
                "--obstacle", "1", "1", "0.3", "0.2", "30", "--goal-symmetry", "half_pi")
    assert o.start[2] == pytest.approx(np.pi / 2) and o.goal[2] == pytest.approx(-np.pi / 4)
    assert o.keywords["obstacles"][0][4] == pytest.approx(np.pi / 6)
    assert o.keywords["goal_symmetry"] == "half_pi"
    assert options("--goal", "1", "2", "3").goal == (1.0, 2.0, 3.0)  # radians by default
    assert options("--goal", "1", "2", "3", "--goal-symmetry", "none").keywords[
        "goal_symmetry"] is None
    # a clockwise square is reversed, a counter-clockwise one kept
    cw = options("--obstacle-polygon", "0", "0", "0", "1", "1", "1", "1", "0")
    ccw = options("--obstacle-polygon", "0", "0", "1", "0", "1", "1", "0", "1")
    v = cw.keywords["obstacles"][0]
    assert v.tolist() == [[1, 0], [1, 1], [0, 1], [0, 0]]
    assert ccw.keywords["obstacles"][0].tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]
    two = options("--obstacle-polygon", "0", "0", "1", "0", "0", "1",
                  "--obstacle-polygon", "5", "5", "6", "5", "5", "6")
    assert len(two.keywords["obstacles"]) == 2
    o = options("--local", "--duration", "4")
    assert o.keywords["planner"] == "local" and o.keywords["duration"] == 4.0


def test_push_real_world_options_become_run_push_keywords():
    pytest.importorskip("motioncone.planning.plants")
    from motioncone.cli import _push_options, build_parser

    kw = _push_options(build_parser().parse_args([
        "push", "--plant", "mujoco", "--pose-noise", "0.01", "1", "--latency", "0.1",
        "--seed", "7", "--actuation-noise", "0.05", "--no-replan",
        "--true-friction-angle", "9.6", "--box-offset", "0.09",
        "--friction-range", "9.6", "14.4", "--floor-friction", "0.5", "--speed", "0.3"])).keywords
    assert kw["plant"] == "mujoco" and kw["speed"] == 0.3 and kw["floor_friction"] == 0.5
    assert kw["friction_range"] == pytest.approx(np.radians((9.6, 14.4)), abs=1e-15)
    assert kw["noise"].pose == pytest.approx((0.01, np.radians(1.0)), abs=1e-15)
    assert kw["noise"].latency == 2 and kw["seed"] == 7
    assert kw["noise"].actuation == 0.05 and kw["replan"] is False
    assert kw["true_push"].friction_angle == pytest.approx(np.radians(9.6), abs=1e-15)
    assert kw["true_push"].box_offset == 0.09
    assert "plan_margin" not in kw
    margin = _push_options(build_parser().parse_args(["push", "--plan-margin", "0.1"]))
    assert margin.keywords["plan_margin"] == 0.1


def test_push_goal_outside_the_workspace_exits_1_with_one_line(capsys):
    r, err = _push_json(["--goal", "10", "10"], capsys, code=1)
    assert r["status"] == "goal_outside_workspace" and not r["success"]
    assert err == ("motioncone: the box at its goal 10 10 is not inside the workspace "
                   "-3 3 -3 3: try --workspace\n")
    res = subprocess.run([sys.executable, "-m", "motioncone.cli", "push", "--goal", "10", "10"],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 1 and res.stderr.count("\n") == 1
    assert res.stdout.startswith("status ")


def test_push_start_outside_or_on_an_obstacle_exits_1_naming_why(capsys):
    r, err = _push_json(["--start", "5", "5", "0"], capsys, code=1)
    assert r["status"] == "start_outside_workspace"
    assert "the robot or the box at the start is not inside the workspace" in err
    r, err = _push_json(["--obstacle", "-2", "1", "0.3", "0.3", "0"], capsys, code=1)
    assert r["status"] == "start_in_collision" and err.count("\n") == 1
    assert "overlaps an obstacle: move --start or the obstacle" in err


def test_push_polygon_obstacle_on_the_start_exits_1(capsys):
    """A square round the robot's start, given clockwise: the start collides."""
    _true_geometry()
    square = ["-2.2", "0.8", "-2.2", "1.2", "-1.8", "1.2", "-1.8", "0.8"]
    r, err = _push_json(["--obstacle-polygon", *square], capsys, code=1)
    assert r["status"] == "start_in_collision" and "overlaps an obstacle" in err


@pytest.mark.slow
def test_push_round_a_polygon_obstacle_is_delivered_clear_of_it(capsys, tmp_path):
    """A 0.5 x 0.6 m rectangle across the straight way to (2, 1): the NMPC holds it as its
    enclosing ellipse, the plan goes round it; the saved footprint and box (shapely, the
    rectangle itself) never overlap it."""
    pytest.importorskip("casadi")
    from motioncone.cases import PAPER_PUSH
    from motioncone.planning.world import PolygonalObstacle, footprint_of
    from tests.true_shapes import overlaps

    square = [0.0, 0.8, 0.5, 0.8, 0.5, 1.4, 0.0, 1.4]
    out = tmp_path / "run.npz"
    r, _ = _push_json(["--obstacle-polygon", *map(str, square), "--goal", "2", "1",
                       "--save", str(out)], capsys)
    assert r["success"] and r["status"] == "delivered" and r["solver_failures"] == 0
    with np.load(out) as run:
        robot_W, box_W = run["robot_W"].reshape(-1, 3), run["object_W"].reshape(-1, 3)
    poly = PolygonalObstacle(np.reshape(square, (4, 2)))
    shapes = footprint_of(PAPER_PUSH, None)  # the Husky's rectangle in R, the box's size
    assert len(overlaps(robot_W, shapes.robot_centre, shapes.robot_half, [poly], None)) == 0
    assert len(overlaps(box_W, (0.0, 0.0), shapes.box_half, [poly], None)) == 0


@pytest.mark.slow
def test_the_local_nmpc_keeps_clear_of_a_polygon_it_holds_as_an_ellipse(capsys):
    """--local with a square beside the straight way to (0, 1): the NMPC holds the square's
    enclosing circle, delivers, and its discs keep clear of the square itself."""
    pytest.importorskip("casadi")
    square = ["-1.2", "1.6", "-0.8", "1.6", "-0.8", "2.0", "-1.2", "2.0"]
    r, _ = _push_json(["--local", "--obstacle-polygon", *square, "--goal", "0", "1"], capsys)
    assert r["success"] and r["solver_failures"] == 0
    assert r["min_robot_clearance"] > 0 and r["min_box_clearance"] > 0
    # a square reaching to 0.4 m of the way, inside the 0.59 m robot disc's sweep: the NMPC
    # holds back (the local planner stops in front of obstacles) and never overlaps it
    near = ["-0.9", "1.4", "-0.5", "1.4", "-0.5", "1.8", "-0.9", "1.8"]
    r, _ = _push_json(["--local", "--obstacle-polygon", *near, "--goal", "0", "1",
                       "--duration", "8"], capsys, code=None)
    assert r["min_robot_clearance"] >= 0 and r["clearance_violations"] == 0


def test_push_saves_its_run_and_the_box_sits_where_its_size_puts_it(capsys, tmp_path):
    """--depth 0.4: the box's centre starts 0.50 + 0.2 m ahead of the wheel axis."""
    pytest.importorskip("casadi")
    out = tmp_path / "run.csv"
    r, _ = _push_json(["--depth", "0.4", "--goal", "-0.9", "1", "--save", str(out)], capsys)
    assert r["success"]
    t = _csv(out)
    assert t["t"][0] == 0 and np.all(np.diff(t["t"]) > 0)
    assert (t["robot_x"][0], t["robot_y"][0], t["robot_theta"][0]) == (-2.0, 1.0, 0.0)
    assert t["box_x"][0] == pytest.approx(-2 + 0.7, abs=1e-12)
    assert np.hypot(t["box_x"][-1] + 0.9, t["box_y"][-1] - 1) == pytest.approx(
        r["box_distance_to_goal"], abs=1e-9)


def test_a_saved_run_that_starts_by_repositioning_keeps_the_boxs_heading(capsys, tmp_path):
    """The run's first step backs off face 0 to push another face: the saved box heading
    still starts at the box's own, 0 (the robot's, facing +x), and moves on continuously."""
    pytest.importorskip("casadi")
    out = tmp_path / "run.csv"
    r, _ = _push_json(["--goal", "-2", "-2", "--save", str(out)], capsys)
    t = _csv(out)
    assert r["success"] and r["repositionings"] >= 1 and t["face"][0] != 0
    assert t["box_theta"][0] == pytest.approx(0.0, abs=1e-12)
    assert np.abs(np.diff(t["box_theta"])).max() < 0.01


def test_push_d_ro_moves_the_bumper_line_and_the_box_with_it(capsys, tmp_path):
    """--d-ro 0.8: the box's centre starts 0.8 m ahead of the wheel axis, in R and in W."""
    pytest.importorskip("casadi")
    _run_push_takes("robot")
    npz = tmp_path / "run.npz"
    r, _ = _push_json(["--d-ro", "0.8", "--goal", "-0.9", "1", "--save", str(npz)], capsys)
    assert r["success"]
    z = _npz(npz)
    assert z["object_W"][0].tolist() == pytest.approx([-1.2, 1.0, 0.0])
    assert z["object_R"][0, :2].tolist() == pytest.approx([0.8, 0.0])
    assert len(z["t"]) == len(z["robot_W"]) > 10


def test_push_degrees_turn_the_start(capsys, tmp_path):
    """Facing +y (90 degrees): the box starts 0.66 m north of the robot and goes north."""
    pytest.importorskip("casadi")
    out = tmp_path / "run.csv"
    r, _ = _push_json(["--degrees", "--start", "-2", "0", "90", "--goal", "-2", "1",
                       "--save", str(out)], capsys)
    t = _csv(out)
    assert r["success"] and t["robot_theta"][0] == pytest.approx(np.pi / 2, abs=1e-12)
    assert (t["box_x"][0], t["box_y"][0]) == pytest.approx((-2, 0.66), abs=1e-12)
    assert t["box_y"][-1] > 0.9


def test_push_text_report_gives_each_number_its_unit(capsys):
    """Every number of the JSON report appears in the text with its unit (3 figures)."""
    pytest.importorskip("casadi")
    from motioncone.cli import REPORT_COUNTS, REPORT_UNITS, ROUNDING, _push_text

    for argv, code in ((["--goal", "10", "10"], 1), (["--goal", "-0.9", "1"], 0)):
        r, _ = _push_json(argv, capsys, code)
        assert main(["push", *argv]) == code
        printed = dict(line.split(None, 1) for line in capsys.readouterr().out.splitlines())
        assert list(printed) == list(r)  # the same names as the JSON, in its order
        rows = dict(line.split(None, 1) for line in _push_text(r).splitlines())
        for key, value in r.items():
            if isinstance(value, float) and key not in REPORT_COUNTS:
                assert key in REPORT_UNITS, f"no unit for {key}"
                unit, text = REPORT_UNITS[key], rows[key]
                if math.isnan(value):
                    assert text == printed[key] == "n/a"
                elif unit == "s" and 0 < abs(value) < 1:
                    assert text == f"{1000 * value:.3g} ms"
                    assert printed[key].endswith(" ms")
                elif unit == "rad":
                    assert text.startswith(f"{value:.3g} rad (")
                elif abs(value) < ROUNDING:  # floating-point rounding of a zero
                    assert text == printed[key] == f"0 {unit}"
                else:
                    assert text == f"{value:.3g} {unit}"
                    assert printed[key].endswith(f" {unit}")
            elif value is None:
                assert rows[key] == printed[key] == "n/a"
    # JSON keeps the full precision the text rounds
    assert r["box_distance_to_goal"] != float(f"{r['box_distance_to_goal']:.3g}")


def test_push_closed_pipe_keeps_the_runs_exit_code():
    """stdout closed before the report: a delivered push still exits 0, quietly."""
    for goal, code in ((["-1.34", "1"], 0), (["10", "10"], 1)):
        p = subprocess.Popen([sys.executable, "-m", "motioncone.cli", "push", "--goal", *goal],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        p.stdout.close()  # the reader is gone before the report is printed
        err = p.stderr.read()
        assert p.wait(timeout=120) == code
        assert err.count("\n") == code and "Traceback" not in err


def test_push_help_states_units_exit_codes_and_save_columns(capsys):
    with pytest.raises(SystemExit):
        main(["push", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "0 delivered" in text and "1 not delivered" in text and "2 bad options" in text
    assert "--goal X Y [THETA]" in text and "radians" in text
    assert "t, robot_x, robot_y, robot_theta, box_x, box_y, box_theta, v, omega" in text


@pytest.mark.parametrize("command", ["bounds", "push", "validate"])
def test_docs_command_line_synopsis_is_the_parsers(command):
    """docs/index.md's synopsis of each command names exactly the parser's options."""
    import pathlib

    from motioncone.cli import build_parser

    text = (pathlib.Path(__file__).parents[1] / "docs" / "index.md").read_text()
    blocks = re.findall(r"```text\n(.*?)```", text.split("## Command line", 1)[1], re.S)
    lines = "\n".join(blocks).splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith(f"motioncone {command} "))
    end = next((i for i in range(start + 1, len(lines))
                if lines[i].startswith("motioncone ")), len(lines))
    synopsis = " ".join(" ".join(lines[start:end]).split())
    documented = set(re.findall(r"--[a-z][a-z-]*", synopsis))
    parser = build_parser()._subparsers._group_actions[0].choices[command]
    options = {s for a in parser._actions for s in a.option_strings if s.startswith("--")}
    assert documented == options - {"--help"}
    for action in parser._actions:  # each option's arguments as the help shows them
        if action.option_strings and action.option_strings[0] != "-h" and action.nargs != 0:
            long = next(s for s in action.option_strings if s.startswith("--"))
            shown = parser._get_formatter()._format_args(action, action.dest.upper())
            assert f"{long} {shown}" in synopsis, (long, shown)
    for a, b in re.findall(r"\[(--[a-z-]+)[^\]]*\| (--[a-z-]+)", synopsis):  # exclusive
        if b == f"--no-{a[2:]}":  # one switch and its negation
            continue
        group = next(g for g in parser._mutually_exclusive_groups
                     if a in {s for x in g._group_actions for s in x.option_strings})
        assert b in {s for x in group._group_actions for s in x.option_strings}, (a, b)


def test_docs_state_every_exit_code():
    import pathlib

    text = (pathlib.Path(__file__).parents[1] / "docs" / "index.md").read_text()
    section = " ".join(text.split("## Command line", 1)[1].split("```{toctree}")[0].split())
    assert "1 the output could not be written" in section and "1 not delivered" in section
    assert section.count("Exit codes: 0") == 2 and "2 bad options" in section


def test_push_boxer_delivers_the_large_box(capsys, tmp_path):
    """The Boxer run: the 0.39 x 0.59 m box on its 0.55 m bumper to (1.5, 0.5)."""
    pytest.importorskip("casadi")
    _run_push_takes("robot")
    out = tmp_path / "run.npz"
    r, _ = _push_json(["--robot", "boxer", "--depth", "0.39", "--width", "0.59", "--goal",
                       "1.5", "0.5", "--save", str(out)], capsys)
    assert r["success"] and r["box_distance_to_goal"] < 0.1 and r["max_slide"] < 1e-6
    # the box flush on the Boxer's bumper, 0.375 m ahead of its axle
    assert _npz(out)["object_R"][0, :2].tolist() == pytest.approx([0.375 + 0.195, 0.0])


def test_push_big_box_delivered_inside_the_workspace_at_every_instant(capsys, tmp_path):
    """A 1.0 x 0.6 m box at 19.3 deg past an obstacle near its goal: delivered, and at
    every saved instant the box's and the robot's rectangles inside the workspace and
    clear of the obstacle (checked here on the saved poses, not by the planner)."""
    pytest.importorskip("casadi")
    _true_geometry()
    out = tmp_path / "run.npz"
    r, err = _push_json(["--depth", "1.0", "--width", "0.6", "--d-ro", "1.0",
                         "--bumper-width", "0.67", "--friction-angle", "19.3", "--start",
                         "-2.5", "1", "0", "--goal", "2", "1", "--obstacle", "2.7", "1", "0.3",
                         "0.3", "0", "--workspace", "-4", "4", "-4", "4", "--save", str(out)],
                        capsys)
    assert r["success"] and r["box_distance_to_goal"] < 0.1 and err == ""
    z = _npz(out)
    box_W, robot_W = z["object_W"], z["robot_W"]
    box = _corners(box_W, (0, 0), (0.5, 0.3))
    robot = _corners(robot_W, (0.5 - 0.985 / 2, 0), (0.985 / 2, 0.335))
    for corners in (box, robot):
        assert np.all(np.abs(corners) <= 4 + 1e-9)
        assert _gap_to_ellipse(corners, 2.7, 1, 0.3, 0.3, 0).min() > -1e-9
    assert len(box_W) > 50


# --- the real world's options, each seen in the run it changes --------------------------

SHORT = ["--goal", "-0.9", "1"]  # a straight push of 0.44 m from the paper's start


def _bounds_of(angle_deg):
    from motioncone.cases import HUSKY, PAPER_BOX

    b = compute_curvature_bounds(HUSKY.push(*PAPER_BOX, np.tan(np.radians(angle_deg))))
    return float(b.k_min), float(b.k_max)


def test_push_box_offset_is_where_the_true_box_starts_and_is_corrected(capsys, tmp_path):
    """The true box 0.09 m off the bumper's centre: delivered within 3 cm all the same."""
    pytest.importorskip("casadi")
    _run_push_takes("true_push")
    out = tmp_path / "run.npz"
    r, _ = _push_json(["--goal", "0", "1", "--box-offset", "0.09", "--save", str(out)], capsys)
    assert _npz(out)["object_R"][0, :2].tolist() == pytest.approx([0.66, 0.09])
    assert r["success"] and r["box_distance_to_goal"] <= 0.03


def test_push_speed_caps_the_commands(capsys, tmp_path):
    pytest.importorskip("casadi")
    _run_push_takes("speed")
    fast, slow = tmp_path / "fast.npz", tmp_path / "slow.npz"
    r, _ = _push_json([*SHORT, "--save", str(fast)], capsys)
    r_slow, _ = _push_json([*SHORT, "--speed", "0.2", "--save", str(slow)], capsys)
    assert r["success"] and r_slow["success"]
    v_fast = np.abs(_npz(fast)["command"][..., 0]).max()
    v_slow = np.abs(_npz(slow)["command"][..., 0]).max()
    assert v_fast > 0.25 and v_slow <= 0.2 + 1e-9


def test_push_speed_sets_the_steady_turn_bounds(capsys):
    """With a floor friction, the bounds at 0.2 m/s are wider than at the 0.5 m/s default
    (less centripetal force to hold) and inside the quasi-static ones."""
    pytest.importorskip("casadi")
    _run_push_takes("speed")
    r, _ = _push_json([*SHORT, "--floor-friction", "0.5"], capsys)
    r_slow, _ = _push_json([*SHORT, "--floor-friction", "0.5", "--speed", "0.2"], capsys)
    assert r["success"] and r_slow["success"]
    k_min, k_max = _bounds_of(12.0)
    slow, fast = r_slow["bounds"], r["bounds"]
    assert k_min <= slow["k_min"] < fast["k_min"] and fast["k_max"] < slow["k_max"] <= k_max


def test_push_latency_holds_the_robot_until_the_first_command_arrives(capsys, tmp_path):
    """Two 0.05 s periods of latency: no motion for the first 0.1 s, then the push."""
    pytest.importorskip("casadi")
    _run_push_takes("noise")
    late, now = tmp_path / "late.npz", tmp_path / "now.npz"
    r, _ = _push_json([*SHORT, "--latency", "0.1", "--save", str(late)], capsys)
    _push_json([*SHORT, "--save", str(now)], capsys)
    z, z0 = _npz(late), _npz(now)
    first = z["t"][:-1] < 0.1 - 1e-9
    assert r["success"] and first.any() and np.all(z["command"][first] == 0)
    assert np.all(z0["command"][z0["t"][:-1] < 0.1 - 1e-9][:, 0] > 0)


def test_push_pose_noise_is_seeded(capsys, tmp_path):
    """The same seed, the same run to the bit; another seed, another run."""
    pytest.importorskip("casadi")
    _run_push_takes("noise")
    runs = []
    for i, seed in enumerate(("3", "3", "4")):
        out = tmp_path / f"run{i}.npz"
        r, _ = _push_json([*SHORT, "--pose-noise", "0.01", "1", "--seed", seed,
                           "--save", str(out)], capsys)
        assert r["success"]
        runs.append(_npz(out)["robot_W"])
    assert np.array_equal(runs[0], runs[1])
    assert runs[0].shape != runs[2].shape or not np.array_equal(runs[0], runs[2])


def test_push_friction_range_and_floor_friction_narrow_the_planners_bounds(capsys):
    """Robust bounds over 9.6-14.4 deg lie inside those at 9.6 deg; the steady-turn
    bounds of a 0.5 floor friction inside the quasi-static ones at 12 deg."""
    pytest.importorskip("casadi")
    _run_push_takes("friction_range")
    _run_push_takes("floor_friction")
    nominal = _bounds_of(12.0)
    r, _ = _push_json(SHORT, capsys)
    assert (r["bounds"]["k_min"], r["bounds"]["k_max"]) == pytest.approx(nominal, rel=1e-9)
    low = _bounds_of(9.6)
    r, _ = _push_json([*SHORT, "--friction-range", "9.6", "14.4"], capsys)
    assert r["success"]
    assert low[0] - 1e-12 <= r["bounds"]["k_min"] and r["bounds"]["k_max"] <= low[1] + 1e-12
    r, _ = _push_json([*SHORT, "--floor-friction", "0.5"], capsys)
    assert r["success"]
    assert nominal[0] <= r["bounds"]["k_min"] and r["bounds"]["k_max"] <= nominal[1]
    assert r["bounds"]["k_max"] - r["bounds"]["k_min"] < nominal[1] - nominal[0]


@pytest.mark.slow
def test_push_true_friction_slides_unless_the_range_covers_it(capsys):
    """Goal b (2, 0): at a true 9.6 deg the 12 deg bounds slide; robust bounds over
    9.6-14.4 deg deliver with no slide above 1 mm."""
    pytest.importorskip("casadi")
    _run_push_takes("true_push")
    _run_push_takes("friction_range")
    slid, _ = _push_json(["--goal", "2", "0", "--true-friction-angle", "9.6"], capsys,
                         code=None)
    safe, _ = _push_json(["--goal", "2", "0", "--true-friction-angle", "9.6",
                          "--friction-range", "9.6", "14.4"], capsys)
    assert slid["max_slide"] > 1e-3
    assert safe["success"] and safe["max_slide"] <= 1e-3


@pytest.mark.mujoco
def test_push_in_mujoco(capsys):
    pytest.importorskip("casadi")
    pytest.importorskip("mujoco")
    _run_push_takes("plant")
    r, _ = _push_json([*SHORT, "--plant", "mujoco"], capsys)
    assert r["plant"] == "mujoco" and r["success"]
    r, _ = _push_json(SHORT, capsys)
    assert r["plant"] == "sim"


def test_push_goal_pose_and_its_symmetry(capsys):
    """A straight push to (-0.6, 1) facing +x: the heading 0 is met; asked for pi, the
    symmetry modulo pi makes the same straight push a delivery."""
    pytest.importorskip("casadi")
    _run_push_takes("goal_symmetry")
    import inspect

    from motioncone.planning.reposition import plan_repositioning_push

    if "goal_symmetry" not in inspect.signature(plan_repositioning_push).parameters:
        pytest.skip("the planner takes no goal poses in this tree")
    r, _ = _push_json(["--goal", "-0.6", "1", "0"], capsys)
    assert r["success"] and abs(r["goal_heading_error"]) < 0.05
    r, _ = _push_json(["--goal", "-0.6", "1", "180", "--degrees", "--goal-symmetry", "pi"],
                      capsys)
    assert r["success"] and abs(r["goal_heading_error"]) < 0.05


def test_an_output_that_cannot_be_taken_is_one_line_and_exit_1():
    """stdout on a full disk: exit 1 and one line on stderr, no traceback."""
    import os

    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full here")
    with open("/dev/full", "w") as full:
        run = subprocess.run([sys.executable, "-m", "motioncone", "bounds"], stdout=full,
                             stderr=subprocess.PIPE, text=True)
    assert run.returncode == 1 and "Traceback" not in run.stderr
    assert run.stderr.strip().splitlines() == [
        "motioncone: cannot write the output: No space left on device"]


def test_validate_refuses_an_output_under_a_file_before_the_sweep(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    assert main(["validate", "--quick", "-o", str(tmp_path / "f" / "sub")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is a file, not a directory" in err[0]


def test_push_refuses_an_empty_save_path(capsys):
    assert main(["push", "--goal", "1", "1", "--save", ""]) == 2
    assert "cannot write --save : expected a file name" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--mu", "1e-320"], ["--friction-angle", "1e-320"],
                                  ["--y-o", "1e20"]])
def test_a_curvature_near_zero_has_an_infinite_radius_and_no_warning(argv):
    run = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", "motioncone",
                          "bounds", "--json", *argv], capture_output=True, text=True)
    assert run.returncode == 0 and run.stderr == ""
    r = json.loads(run.stdout)
    for side in ("k_max", "k_min"):  # JSON's null for inf: a k ~ 0's radius, or k itself
        k, radius = r[side], r[f"turning_radius_at_{side}"]
        if k is None:  # an unbounded side: radius 0
            assert radius == 0.0
        else:
            assert (radius is None or abs(radius) > 1e15) if abs(k) < 1e-15 else (
                radius == pytest.approx(1.0 / k)), (side, k, radius)
