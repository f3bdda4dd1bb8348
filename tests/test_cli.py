"""The ``motioncone`` command line: ``bounds`` prints the paper's case as compute_curvature_bounds
computes it (text, RFC 8259 JSON, plots, both limit-surface models, unknown loads); bad
options and unwritable files exit 2 with one line and no traceback; ``push`` delivers the
paper's goals and reports what the simulator measured; ``validate`` checks its output
first; the console script and ``python -m`` run every command.
"""

import json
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
    assert "3.1051 m" in out  # 1/k'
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
        (["bounds", "--mu", "-1"], "mu must be finite and >= 0.0"),
        (["bounds", "--d-ro", "0"], "d_ro must be"),
        (["bounds", "--contact", "0.3", "0.4"], "contact must lie on the pushed face"),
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
        (["bounds", "--d-ro", "1e308"], "d_ro must be finite and > 0.0 and within 1e-100..1e+100"),
        (["bounds", "--d-ro", "1e-300"], "d_ro must be finite and > 0.0 and within"),
        (["bounds", "--d-ro", "1e200", "--depth", "1e-200", "--width", "1e-200"],
         "d_ro must be finite and > 0.0 and within"),
        (["bounds", "--d-ro", "1e90", "--depth", "1e-90", "--width", "1e-90"],
         "cannot be represented"),
        (["bounds", "--y-o", "1e308"], "y_o must be finite and at most 1e+100 in magnitude"),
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
    assert "exact surface" in out and "ellipsoid surface" in out and "warning" in out
    assert main(["bounds", "--closed-form-only", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["models"] is None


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
    assert "centre_region" in capsys.readouterr().err


def test_push_delivers_the_paper_goal_a_and_reports_what_the_simulator_measured(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "2", "1", "--duration", "15", "--local"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["success"] and r["final_distance"] < 0.1 and 5 < r["time"] < 15
    assert r["status"] == "delivered"
    assert r["max_slide"] < 1e-9 and r["max_constraint_violation"] <= 1e-9
    assert set(r) >= {"success", "time", "distance", "max_constraint_violation", "max_slide",
                      "solve_time_median"}


def test_push_local_reports_a_goal_inside_the_turning_circle_as_not_reached(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "0", "0", "--duration", "8", "--local"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert not r["success"] and r["time"] is None and r["max_slide"] < 1e-9
    assert r["planner"] == "local" and r["status"] == "not_delivered"


def test_push_global_reaches_the_goal_inside_the_turning_circle_by_repositioning(capsys):
    pytest.importorskip("casadi")
    assert main(["push", "--json", "--goal", "0", "0"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["planner"] == "global" and r["plan_status"] == "found"
    assert r["success"] and r["final_distance"] < 0.1
    # the box starts at (-1.34, 1): the robot drives at least its way less the tolerance
    assert r["distance"] >= np.hypot(1.34, 1.0) - 0.1
    assert r["repositionings"] >= 1 and len(r["faces"]) == r["repositionings"] + 1
    assert r["max_slide"] < 1e-9 and r["max_constraint_violation"] <= 1e-9
    assert not r["touched_box"] and r["in_workspace"] and r["solver_failures"] == 0
    assert r["repositionings_not_replanned"] == 0


def test_push_global_in_a_workspace_too_small_says_no_plan(capsys):
    pytest.importorskip("casadi")
    # a corridor 1.4 m wide: the robot's disc (0.59 m) cannot pass the box's (0.29 m) to
    # push it back the way it came, and no forward arc turns it round: no plan, not an error
    assert main(["push", "--json", "--start", "-0.5", "0", "0", "--goal", "-0.8", "0",
                 "--workspace", "-1.7", "1.7", "-0.7", "0.7"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert not r["success"] and r["plan_status"] == "no_plan_at_resolution"
    assert r["status"] == "no_plan_at_resolution"
    assert r["distance"] == 0.0 and r["final_distance"] == pytest.approx(0.96)
    # the same corridor, the goal ahead: a straight push
    assert main(["push", "--json", "--start", "-1", "0", "0", "--goal", "0.9", "0",
                 "--workspace", "-1.7", "1.7", "-0.7", "0.7"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["success"] and r["repositionings"] == 0 and r["faces"] == [0]
    assert main(["push", "--workspace", "1", "-1", "0", "1"]) == 2
    assert "workspace must be" in capsys.readouterr().err


def test_push_rejects_bad_obstacles(capsys):
    assert main(["push", "--obstacle", "0", "1", "-0.3", "0.2", "0"]) == 2
    assert "a must be" in capsys.readouterr().err


def test_push_plot_and_progress_bar(capsys, tmp_path):
    pytest.importorskip("casadi")
    pytest.importorskip("matplotlib")
    out = tmp_path / "run.png"
    assert main(["push", "--json", "--goal", "0", "1", "--duration", "10", "--plot", str(out),
                 "--progress", "--local"]) == 0
    cap = capsys.readouterr()
    r = json.loads(cap.out)
    # a straight push: the box's centre starts d_ro ahead of the robot at x = -2 and is
    # delivered 0.1 m short of x = 0, so the robot drives 2 - 0.66 - 0.1 m
    assert r["success"] and r["distance"] == pytest.approx(2 - 0.66 - 0.1, abs=0.01)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cap.err.rstrip().endswith("100%") and "pushing [" in cap.err
    assert main(["push", "--goal", "0", "1", "--no-progress"]) == 0
    cap = capsys.readouterr()
    assert cap.err == "" and cap.out.startswith("status ")
    assert cap.out.splitlines()[1].split() == ["success", "True"]


def test_push_plot_to_an_unwritable_place_is_an_error(capsys, tmp_path):
    pytest.importorskip("casadi")
    pytest.importorskip("matplotlib")
    bad = tmp_path / "no" / "such" / "dir" / "run.png"
    assert main(["push", "--goal", "0", "1", "--duration", "2", "--plot", str(bad)]) == 2
    assert "cannot write --plot" in capsys.readouterr().err


def test_push_a_goal_where_the_box_already_is_is_delivered_at_once(capsys):
    pytest.importorskip("casadi")
    # the box starts d_ro = 0.66 m ahead of the robot at (-2, 1): at (-1.34, 1), and 2 cm
    # off that is within the 0.1 m tolerance too
    for goal in (["-1.34", "1"], ["-1.34", "1.02"]):
        assert main(["push", "--json", "--goal", *goal]) == 0
        r = json.loads(capsys.readouterr().out)
        assert r["success"] and r["time"] == 0.0 and r["distance"] == 0.0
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
        assert main(["push", "--json", *argv]) == 0
        r = json.loads(capsys.readouterr().out)
        assert not r["success"] and r["plan_status"] == r["status"] == status
        assert r["touched_box"] is None and r["in_workspace"] is None
