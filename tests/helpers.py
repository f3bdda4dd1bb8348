"""Test helpers: the paper's case; the LP oracle (one copy, in motioncone.reference)."""

from __future__ import annotations

from motioncone import gamma_rectangle
from motioncone.cases import PAPER_MU
from motioncone.reference import lp_curvature_bounds

__all__ = ["HUSKY", "husky_gamma", "lp_curvature_bounds"]

HUSKY = dict(mu=PAPER_MU, d_ro=0.66, depth=0.32, width=0.48)


def husky_gamma():
    return float(gamma_rectangle(HUSKY["depth"], HUSKY["width"]))
