"""The table of docs/unknown_loads.md is what examples/load_sensitivity.py computes."""

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _example():
    spec = importlib.util.spec_from_file_location("load_sensitivity",
                                                  ROOT / "examples" / "load_sensitivity.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def rows():
    return _example().rows()


def test_docs_table_is_current(rows):
    text = (ROOT / "docs" / "unknown_loads.md").read_text()
    for r in rows:
        line = next(ln for ln in text.splitlines() if ln.startswith(f"| {r['load']} |"))
        cells = [c.strip() for c in line.strip("|").split("|")][1:]
        numbers = [float(re.sub(" cm$", "", c)) for c in cells]
        want = [r["k_min"], r["k_max"], r["any_k_min"], r["any_k_max"], r["slide_left_cm"],
                r["slide_right_cm"]]
        assert numbers == pytest.approx(want, abs=6e-3)


def test_a_load_slides_exactly_when_the_paper_k_is_outside_its_own_bounds(rows):
    for r in rows:
        for k, slide in ((0.32, r["slide_left_cm"]), (-0.32, r["slide_right_cm"])):
            inside = r["k_min"] <= k <= r["k_max"]
            assert (slide < 1e-6) == inside, r


def test_the_any_load_interval_lies_inside_its_own_by_what_the_page_says(rows):
    """The page: inside each centre's own bounds by 0.8-1.8 % (of each bound)."""
    text = (ROOT / "docs" / "unknown_loads.md").read_text()
    low, high = (float(v) for v in re.search(
        r"inside that centre's own bounds by ([0-9.]+)-([0-9.]+) %", text).groups())
    gaps = [1 - r[f"any_{k}"] / r[k] for r in rows for k in ("k_min", "k_max")]
    assert all(g > 0 for g in gaps)  # inside: the same sign, nearer zero
    assert round(100 * min(gaps), 1) == low and round(100 * max(gaps), 1) == high
