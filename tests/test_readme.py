"""The README is the front door: its commands and its example must stay true."""

import contextlib
import io
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _section(title):
    return README.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]


def _blocks(lang, text=README):
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_exactly_two_setup_commands_and_ci_runs_the_test_one():
    commands = [b.strip() for b in _blocks("bash")]
    assert commands == ['pip install . && motioncone bounds',
                        'pip install ".[test]" && python -m pytest']
    assert [b.strip() for b in _blocks("bash", _section("Set up"))] == commands
    ci = ROOT / ".ci" / "run"
    if not ci.exists():
        pytest.skip("no .ci/run in an unpacked sdist")
    assert commands[1] in ci.read_text().splitlines()


def test_the_development_commands_are_the_real_ones():
    (block,) = _blocks("console", _section("Development"))
    conftest = (ROOT / "tests" / "conftest.py").read_text()
    assert "HYPOTHESIS_PROFILE=thorough" in block and '"thorough"' in conftest
    assert "sphinx-build -W -n -b html docs" in block
    ci = ROOT / ".ci" / "run"
    if ci.exists():
        assert "sphinx-build -W -n" in ci.read_text()


def test_example_prints_what_its_comments_say():
    (code,) = _blocks("python")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    printed = out.getvalue().splitlines()
    expected = [line.split("#", 1)[1].strip() for line in code.splitlines()
                if line.startswith("print(")]
    assert printed == expected
    assert len(code.strip().splitlines()) <= 12
