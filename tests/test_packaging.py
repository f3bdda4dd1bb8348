"""The install is lean, the extras are what they say, and ``import motioncone`` is light."""

import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

from .helpers import modules_after

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _names(requirements):
    return {r.split(">")[0].split("[")[0].split("=")[0].strip() for r in requirements}


def test_the_core_needs_numpy_and_scipy_only():
    assert _names(PROJECT["dependencies"]) == {"numpy", "scipy"}


def test_the_extras():
    extras = PROJECT["optional-dependencies"]
    assert _names(extras["plot"]) == {"matplotlib"}
    assert _names(extras["symbolic"]) == {"sympy"}
    # the README's test command installs what the whole suite needs
    assert "motioncone[plot,symbolic,plan,mujoco]" in extras["test"]
    assert _names(extras["mujoco"]) == {"mujoco"}
    assert {"pytest", "hypothesis", "nbmake"} <= _names(extras["test"])
    (everything,) = extras["all"]
    inside = set(everything.split("[")[1].rstrip("]").split(","))
    assert inside == set(extras) - {"all"}


def test_plain_pytest_needs_no_plugin():
    addopts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"][
        "ini_options"]["addopts"]
    assert "--nbmake" not in addopts


def test_import_motioncone_is_lazy():
    loaded = modules_after("import motioncone")
    heavy = {m for m in loaded if m.split(".")[0] in ("scipy", "matplotlib", "sympy")}
    assert not heavy
    assert not {m for m in loaded if m.startswith(("motioncone.sim", "motioncone.bounds"))}


def test_the_bounds_load_neither_plot_nor_symbolic_nor_the_simulator():
    loaded = modules_after("from motioncone import compute_curvature_bounds\n"
                            "compute_curvature_bounds(0.2, 0.66, depth=0.32, width=0.48)")
    assert not {m for m in loaded if m.split(".")[0] in ("matplotlib", "sympy")}
    assert "motioncone.sim" not in loaded


def test_a_top_level_name_is_the_module_s_own():
    import motioncone
    from motioncone import bounds

    assert motioncone.compute_curvature_bounds is bounds.compute_curvature_bounds
    assert set(motioncone.__all__) <= set(dir(motioncone))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        motioncone.nope  # noqa: B018


@pytest.mark.parametrize("module, extra, blocked", [
    ("motioncone.plot", "plot", "matplotlib.pyplot"),
    ("motioncone.symbolic", "symbolic", "sympy"),
])
def test_a_missing_extra_is_one_clear_message(module, extra, blocked):
    code = (f"import sys; sys.modules[{blocked!r}] = None\n"
            f"try:\n    import {module}\n"
            "except ModuleNotFoundError as exc:\n    print(exc)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert f'pip install "motioncone[{extra}]"' in out


def test_the_sdist_carries_its_tests_docs_examples_and_changelog():
    manifest = (ROOT / "MANIFEST.in").read_text()
    for line in ("graft tests", "graft docs", "graft examples", "graft benchmarks",
                 "include README.md CHANGELOG.md LICENSE"):
        assert line in manifest
    classifiers = PROJECT["classifiers"]
    assert any(c.startswith("Development Status ::") for c in classifiers)
    assert "Programming Language :: Python :: 3.10" in classifiers
