"""Test helpers: the paper's case; the LP oracle (one copy, in motioncone.reference)."""

from __future__ import annotations

import numpy as np

from motioncone import gamma_rectangle
from motioncone.reference import lp_curvature_bounds

__all__ = ["HUSKY", "husky_gamma", "lp_curvature_bounds"]

HUSKY = dict(mu=float(np.tan(np.radians(12.0))), d_ro=0.66, depth=0.32, width=0.48)


def husky_gamma():
    return float(gamma_rectangle(HUSKY["depth"], HUSKY["width"]))
