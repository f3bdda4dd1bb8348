"""The command line's options: negative vertices, options that do not apply, plain errors.

Fast: no push is run (an option that does not apply is refused before any planning).
"""

from __future__ import annotations

import json

import pytest

from motioncone.cases import PAPER_MU
from motioncone.cli import _glue_vertices, _plain, main
from motioncone.loads import compute_unknown_load_bounds
from motioncone.push import PushConfiguration

SQUARE = ["-0.05,-0.05", "0.05,-0.05", "0.05,0.05", "-0.05,0.05"]


@pytest.mark.parametrize("argv", [
    ["--centre-region", *SQUARE],
    [f"--centre-region={SQUARE[0]}", *SQUARE[1:]],
    ["--y-o", "0", "--centre-region", *SQUARE, "--d-ro", "0.66"],
])
def test_a_centre_region_round_the_centre_takes_negative_vertices(capsys, argv):
    assert main(["bounds", "--load", "unknown", *argv, "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    push = PushConfiguration(PAPER_MU, 0.66, depth=0.32, width=0.48)
    region = [tuple(float(v) for v in t.split(",")) for t in SQUARE]
    b = compute_unknown_load_bounds(push, centre_region=region)  # the library, directly
    assert (r["k_min"], r["k_max"]) == (float(b.k_min), float(b.k_max))
    # the region lets the centre move: a narrower interval than the centre at O gives
    assert main(["bounds", "--load", "unknown", "--json"]) == 0
    at_o = json.loads(capsys.readouterr().out)
    assert at_o["k_min"] < r["k_min"] < 0 < r["k_max"] < at_o["k_max"]


def test_vertices_are_glued_only_after_the_centre_region():
    argv = ["bounds", "--y-o", "-0.1", "--centre-region", "-1,2", "3,-4", "--json", "-0.5,1"]
    assert _glue_vertices(argv) == ["bounds", "--y-o", "-0.1", "--centre-region=-1,2 3,-4",
                                    "--json", "-0.5,1"]
    assert _glue_vertices(["--centre-region", "footprint"]) == ["--centre-region", "footprint"]
    assert _glue_vertices(["--", "--centre-region", "-1,2"]) == ["--", "--centre-region", "-1,2"]


@pytest.mark.parametrize(("argv", "named"), [
    (["bounds", "--centre-region", "0,0"], "--load unknown"),
    (["bounds", "--load", "unknown", "--plot", "x.png"], "--plot"),
    (["bounds", "--closed-form-only", "--depth", "0.3"], "--depth"),
    (["bounds", "--closed-form-only", "--contact", "-0.1", "0.1"], "--contact"),
    (["bounds", "--closed-form-only", "--limit-surface", "exact"], "--limit-surface"),
    (["bounds", "--closed-form-only", "--plot", "x.png"], "--plot"),
    # given at their default values, they are given all the same
    (["bounds", "--closed-form-only", "--depth", "0.32"], "--depth"),
    (["bounds", "--closed-form-only", "--width", "0.48"], "--width"),
    (["bounds", "--load", "unknown", "--limit-surface", "ellipsoid"], "--limit-surface"),
    (["bounds", "--load", "unknown", "--limit-surface", "exact"], "--limit-surface"),
    (["push", "--duration", "10"], "--duration"),
    (["push", "--local", "--workspace", "-3", "3", "-3", "3"], "--workspace"),
    (["push", "--local", "--no-replan"], "--no-replan"),
    (["push", "--seed", "3"], "--seed"),
    (["push", "--goal-symmetry", "pi"], "--goal-symmetry"),
    (["push", "--start", "-2", "1", "90"], "--degrees"),
    (["push", "--goal", "2", "1", "-180"], "--degrees"),
])
def test_an_option_that_does_not_apply_is_an_error_naming_it(capsys, tmp_path, argv, named):
    argv = [str(tmp_path / a) if a.endswith(".png") else a for a in argv]
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and named in captured.err
    assert captured.err.count("\n") == 1  # one line, no traceback


def test_errors_print_numbers_not_numpy_reprs(capsys):
    assert main(["bounds", "--load", "unknown", "--centre-region", "0.5,0", "0.6,0"]) == 2
    err = capsys.readouterr().err
    assert "np." not in err and "depth/2 = 0.16" in err
    shown = _plain("a = np.float64(0.16), b = np.int64(3), c = np.True_")
    assert shown == "a = 0.16, b = 3, c = True"
