"""Hypothesis strategies for pushing configurations that reach the hard places on purpose.

Each draw picks a *kind* for the friction, the contact and the offset y_o, with weights, so
every hard place is a few per cent of the draws and none dominates:

* friction: mu = 0 is one case (about 1 draw in 18), tiny mu, the Husky value, typical mu;
* contact: free and one-sided segments, point contacts anywhere / at the centre / at the face
  edge, the whole face, and the closed form's reach l* hit to (1 +- eps): both ends, one
  end, a one-sided segment starting there, and a point contact at the edge of its reach;
* offset: y_o = 0, moderate, far (mu |y_o| > d_ro is common), and the pole
  mu |y_o| = (1 +- eps) d_ro, including the float nearest to d_ro / mu itself.

eps is log-uniform in [1e-12, 1e-3]. :func:`hard_places` names the hard places a draw is at,
for measuring the mix of a strategy.
"""

from __future__ import annotations

import numpy as np
from hypothesis import settings
from hypothesis import strategies as st

from motioncone import closed_form_half_span, compute_curvature_bounds, gamma_rectangle

finite = dict(allow_nan=False, allow_infinity=False)

#: eps log-uniform in [1e-12, 1e-3] (a float exponent, so every decade is equally likely)
EPS = st.floats(-12.0, -3.0, **finite).map(lambda e: 10.0**e)
#: relative distance counted as "at" a boundary when measuring the mix
NEAR = 1e-3

# Hypothesis favours the first element of a sampled_from (it "zeroes" choices while it
# explores), so each list starts with a generic kind and keeps the special values elsewhere.
MU_KINDS = ["typical"] * 13 + ["tiny"] * 2 + ["husky"] * 2 + ["zero"]
Y_O_KINDS = ["moderate"] * 5 + ["zero"] * 2 + ["far"] * 2 + ["pole"] * 3
CONTACT_KINDS = ["full", "free", "one_sided", "point", "centre", "face_edge",
                 "ends_at_reach", "one_end_at_reach", "one_sided_from_reach", "point_at_reach"]
REACH_KINDS = {"ends_at_reach", "one_end_at_reach", "one_sided_from_reach", "point_at_reach"}


def examples(n: int) -> int:
    """``n`` examples scaled by the loaded profile (100 by default, 50x under "thorough")."""
    return max(1, round(n * settings.default.max_examples / 100))


def half_span(mu, d_ro, depth, width) -> float:
    """l*: the closed form's reach (``closed_form_half_span`` of the uniform rectangle)."""
    return float(closed_form_half_span(mu, d_ro, depth, gamma_rectangle(depth, width)))


def _near(draw, x: float) -> float:
    """x (1 + s eps) with s = +-1, eps log-uniform; or x itself (1 draw in 5)."""
    if draw(st.integers(0, 4)) == 0:
        return x
    return x * (1.0 + draw(st.sampled_from([-1.0, 1.0])) * draw(EPS))


def _clip(y: float, half: float) -> float:
    return min(max(y, -half), half)


@st.composite
def configurations(draw, mu_kinds=MU_KINDS, y_o_kinds=Y_O_KINDS, contact_kinds=CONTACT_KINDS):
    """A configuration dict(mu, d_ro, y_o, depth, width, contact) for the keyword form."""
    d_ro = draw(st.floats(0.05, 3.0, **finite))
    depth = draw(st.floats(0.05, 1.0, **finite))
    width = draw(st.floats(0.05, 1.0, **finite))
    half = width / 2
    mu_kind = draw(st.sampled_from(mu_kinds))
    mu = {"zero": lambda: 0.0,
          "typical": lambda: draw(st.floats(1e-3, 2.0, **finite)),
          "tiny": lambda: draw(EPS) * 1e-3,
          "husky": lambda: float(np.tan(0.2094))}[mu_kind]()
    kind = draw(st.sampled_from(contact_kinds))
    ell = half_span(mu, d_ro, depth, width)
    if kind in REACH_KINDS and mu > 0 and not ell * (1 + 2 * NEAR) < half:
        # l* is linear in mu: scale mu so that l* lands inside the face
        mu *= draw(st.floats(0.02, 0.95, **finite)) * half / ell
        ell = half_span(mu, d_ro, depth, width)
    sign = draw(st.sampled_from([-1.0, 1.0]))
    if kind == "free":
        contact = tuple(sorted(draw(st.floats(-half, half, **finite)) for _ in range(2)))
    elif kind == "one_sided":
        lo, hi = sorted(draw(st.floats(0.0, half, **finite)) for _ in range(2))
        contact = (lo, hi) if sign > 0 else (-hi, -lo)
    elif kind == "point":  # off the centre (that is the next kind)
        y = sign * draw(st.floats(1e-3 * half, half, **finite))
        contact = (y, y)
    elif kind == "centre":
        contact = (0.0, 0.0)
    elif kind == "face_edge":
        contact = (sign * half, sign * half)
    elif kind == "full":
        contact = (-half, half)
    elif kind == "ends_at_reach":
        contact = (_clip(-_near(draw, ell), half), _clip(_near(draw, ell), half))
    elif kind == "one_end_at_reach":
        end = _clip(_near(draw, ell), half)
        other = draw(st.floats(-half, end, **finite))
        contact = (other, end) if sign > 0 else (-end, -other)
    elif kind == "one_sided_from_reach":
        start = _clip(_near(draw, ell), half)
        stop = draw(st.floats(start, half, **finite))
        contact = (start, stop) if sign > 0 else (-stop, -start)
    else:  # point_at_reach
        y = _clip(sign * _near(draw, ell), half)
        contact = (y, y)
    y_o_kind = draw(st.sampled_from(y_o_kinds))
    if y_o_kind == "pole" and mu > 0 and d_ro / mu <= 100.0:
        y_o = draw(st.sampled_from([-1.0, 1.0])) * _near(draw, d_ro / mu)
    elif y_o_kind in ("far", "pole"):
        y_o = draw(st.sampled_from([-1.0, 1.0])) * draw(st.floats(1e-3, 5.0, **finite))
    elif y_o_kind == "moderate":  # y_o = 0 is a kind of its own
        y_o = draw(st.sampled_from([-1.0, 1.0])) * draw(st.floats(1e-3, 1.0, **finite))
    else:
        y_o = 0.0
    return dict(mu=mu, d_ro=d_ro, y_o=y_o, depth=depth, width=width, contact=contact)


def hard_places(cfg) -> list[str]:
    """The hard places a configuration is at (for measuring the mix of a strategy)."""
    mu, d_ro, y_o = cfg["mu"], cfg["d_ro"], cfg["y_o"]
    y1, y2 = cfg["contact"]
    ell = half_span(mu, d_ro, cfg["depth"], cfg["width"])
    out = []
    if mu == 0:
        out.append("mu == 0")
    if mu * abs(y_o) > 0 and abs(mu * abs(y_o) / d_ro - 1) < NEAR:
        out.append("pole")
    if mu * abs(y_o) > d_ro:
        out.append("mu |y_o| > d_ro")
    if y1 == y2:
        out.append("point")
        if y1 == 0:
            out.append("point at centre")
        if ell > 0 and abs(abs(y1) / ell - 1) < NEAR:
            out.append("point at reach")
    else:
        if y1 >= 0 or y2 <= 0:
            out.append("one-sided segment")
        if ell > 0 and any(abs(abs(e) / ell - 1) < NEAR for e in (y1, y2)):
            out.append("segment end at reach")
    return out


def batch(cfgs):
    """Arrays of a list of configurations, for one batched call."""
    return {k: np.array([c[k] for c in cfgs], dtype=float) for k in cfgs[0]}


def bounds_of(cfg, limit_surface=None, **over):
    """``compute_curvature_bounds`` of a configuration or a :func:`batch` of them, with
    the fields in ``over`` replaced."""
    c = {**cfg, **over}
    return compute_curvature_bounds(c["mu"], c["d_ro"], y_o=c["y_o"], depth=c["depth"],
                                    width=c["width"], contact=c["contact"],
                                    limit_surface=limit_surface)
