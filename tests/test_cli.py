import json
import subprocess
import sys

import pytest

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
    assert d["feasible"] is False and d["k_max"] == "nan"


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
    assert exact["closed_form_half_span"] == "nan"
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
