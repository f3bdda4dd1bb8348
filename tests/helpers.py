"""Test helpers: an independent LP formulation of the curvature bounds."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from motioncone import face_wrench_cone_rays, gamma_rectangle

HUSKY = dict(mu=float(np.tan(np.radians(12.0))), d_ro=0.66, depth=0.32, width=0.48)


def lp_curvature_bounds(mu, d_ro, y_o, depth, contact, gamma):
    """Max and min of k = omega/v by linear programming (Charnes-Cooper, v = 1).

    Variables (lambda_1..4, omega): the twist (1 - omega y_o, omega d_ro, omega)
    must equal H @ (sum_j lambda_j w_j) with w_j the edge wrenches of the contact
    (built from the friction cone and the contact Jacobian, not from facets).
    Returns (k_min, k_max) with +-inf for unbounded and (nan, nan) if infeasible.
    """
    rays = face_wrench_cone_rays(mu, depth, contact)  # (4, 3)
    h = np.diag([1.0, 1.0, gamma**2])
    u = h @ rays.T  # (3, 4) twist rays
    b = np.array([-y_o, d_ro, 1.0])
    a_eq = np.hstack([u, -b[:, None]])
    b_eq = np.array([1.0, 0.0, 0.0])
    bounds = [(0, None)] * 4 + [(None, None)]
    out = []
    for sign in (+1.0, -1.0):  # minimise sign*omega
        res = linprog(
            c=[0, 0, 0, 0, sign], A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs"
        )
        if res.status == 2:
            return (np.nan, np.nan)
        if res.status == 3:
            out.append(-sign * np.inf)
        else:
            assert res.status == 0, res.message
            out.append(res.x[-1])
    return out[0], out[1]



def husky_gamma():
    return float(gamma_rectangle(HUSKY["depth"], HUSKY["width"]))
