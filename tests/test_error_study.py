"""The error study: its table in the docs is recomputed, and its claims asserted."""

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from motioncone import (
    PressureDistribution,
    PushConfiguration,
    compute_curvature_bounds,
    compute_robust_curvature_bounds,
)
from motioncone.cases import PAPER_MU, PAPER_PUSH

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("study", ROOT / "examples" /
                                              "limit_surface_error_study.py")
study = importlib.util.module_from_spec(spec)
spec.loader.exec_module(study)


@pytest.fixture(scope="module")
def rows():
    return study.study_rows()


def test_docs_table_is_current(rows):
    page = (ROOT / "docs" / "limit_surfaces.md").read_text()
    shown = re.search(r"<!-- error-study-table -->\n(.*?)\n<!-- /error-study-table -->", page,
                      re.S).group(1)
    assert shown.strip() == study.markdown_table(rows).strip()


def test_claims(rows):
    by = {(r["load"], r["depth"], r["angle"], r["d_ro"]): r for r in rows}
    husky = by[("uniform", 0.32, 12, 0.66)]
    assert 0.0 < study.overestimate(husky) < 0.5
    uniform = [r for r in rows if r["load"] == "uniform" and r["depth"] == 0.32]
    assert all(study.overestimate(r) >= -1e-9 for r in uniform)  # always on the unsafe side
    assert max(study.overestimate(r) for r in uniform) > 5.0
    front = by[("front-heavy 3:1", 0.32, 12, 0.66)]
    assert front["exact_k_max"] < 0.30 < 0.32 < front["paper_k_max"]
    left = by[("left-heavy 3:1", 0.32, 12, 0.66)]
    assert abs(left["exact_k_min"]) > 1.05 * left["exact_k_max"]  # asymmetric interval


def test_exact_bound_at_the_husky_setup_is_close_to_the_paper():
    dist = PressureDistribution.uniform_rectangle_of(0.32, 0.48)
    cfg = PushConfiguration.from_pressure(dist, 0.0, 0.66).geometry
    e = compute_curvature_bounds(PAPER_MU, **cfg)
    assert float(e.k_max) == pytest.approx(0.32206, rel=2e-3)


def test_robust_bounds_equal_dense_sampling_of_the_box():
    mu = PAPER_MU
    r = compute_robust_curvature_bounds(PAPER_PUSH, mu_range=(0.8 * mu, 1.2 * mu),
                                        y_o_range=(-0.05, 0.08),
                                        contact_range=((-0.24, -0.01), (0.02, 0.24)))
    assert r.proven and r.feasible
    rng = np.random.default_rng(1)
    n = 20000
    b = compute_curvature_bounds(rng.uniform(0.8 * mu, 1.2 * mu, n), 0.66,
                                 y_o=rng.uniform(-0.05, 0.08, n), depth=0.32, width=0.48,
                                 contact=np.c_[rng.uniform(-0.24, -0.01, n),
                                               rng.uniform(0.02, 0.24, n)])
    assert np.all(b.k_max >= r.k_max - 1e-12) and np.all(b.k_min <= r.k_min + 1e-12)
    assert b.k_max.min() == pytest.approx(r.k_max, rel=0.02)  # the corner is nearly reached
    # and the corner itself is attained
    at = r.k_max_at
    one = compute_curvature_bounds(at["mu"], 0.66, y_o=at["y_o"], depth=0.32, width=0.48,
                                   contact=(at["y_1"], at["y_2"]))
    assert float(one.k_max) == r.k_max


def test_robust_exact_and_infeasible():
    mu = PAPER_MU
    exact = PushConfiguration(mu, 0.66, depth=0.32, width=0.48, limit_surface="exact")
    r = compute_robust_curvature_bounds(exact, mu_range=(0.8 * mu, 1.2 * mu), samples=32)
    assert not r.proven and r.feasible and r.k_max < 0.8 * mu / 0.66
    push = PushConfiguration(0.2, 0.66, depth=0.32, width=0.48)
    bad = compute_robust_curvature_bounds(push, contact_range=((0.1, 0.2), (0.2, 0.24)))
    assert not bad.feasible and np.isnan(bad.k_max)
    with pytest.raises(ValueError, match=r"mu_range must be a number or a range"):
        compute_robust_curvature_bounds(push, mu_range=(0.3, 0.1))


def test_docs_fit_table_is_current():
    page = (ROOT / "docs" / "limit_surfaces.md").read_text()
    shown = re.search(r"<!-- fit-table -->\n(.*?)\n<!-- /fit-table -->", page, re.S).group(1)
    assert shown.strip() == study.fit_table().strip()


def test_the_fit_lowers_the_average_error_more_than_the_worst_as_the_page_says():
    """The page's prose against its own table (kept current above)."""
    page = (ROOT / "docs" / "limit_surfaces.md").read_text()
    table = re.search(r"<!-- fit-table -->\n(.*?)\n<!-- /fit-table -->", page, re.S).group(1)
    cuts = []
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        paper = [float(v) for v in re.findall(r"([0-9.]+) %", cells[2])]
        fitted = [float(v) for v in re.findall(r"([0-9.]+) %", cells[5])]
        cuts.append([1 - f / p for p, f in zip(paper, fitted, strict=True)])
    mean_cut, worst_cut = np.array(cuts).T
    assert (worst_cut > 0).all() and (mean_cut > worst_cut).all()
    prose = " ".join(page.split())  # the sentences, their line breaks as spaces
    stated = re.search(r"lowers the average error \(by (\d+) % to (\d+) %\) and the worst "
                       r"one less \(by (\d+) % to (\d+) %\)", prose).groups()
    shown = [round(100 * v) for v in (mean_cut.min(), mean_cut.max(), worst_cut.min(),
                                      worst_cut.max())]
    assert shown == [int(v) for v in stated]
    # and the paper's worst errors it quotes: the uniform box's and the largest of all
    worst = {line.strip("|").split("|")[0].strip(): float(re.findall(
        r"([0-9.]+) %", line.strip("|").split("|")[2])[1]) for line in table.splitlines()[2:]}
    uniform, largest = (float(v) for v in re.search(
        r"up to ([0-9.]+) % \(uniform box\) and ([0-9.]+) %", prose).groups())
    assert uniform == round(worst["uniform"], 1) and largest == round(max(worst.values()), 1)
