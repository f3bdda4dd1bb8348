"""The sweep's table and figure: predictions versus what the engine measured.

Errors are relative to the engine's threshold and signed so that a positive error
is on the **unsafe** side (the prediction admits a curvature at which the engine's box
slides): ``(k_pred - k_engine) / |k_engine|`` for ``k_max``, the opposite for ``k_min``.
The engine's threshold is the zero-slide threshold (the slide line beyond the bound
extended to zero, free of the slide criterion's offset); the bisected brackets of the
engine and the simulator under the same criterion are in the table too.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from .sweep import CaseResult

__all__ = ["agreement", "results_table", "plot_results", "unsafe_error"]


def unsafe_error(k_pred: float, k_true: float, side: str) -> float:
    """Relative error of a predicted bound, positive on the unsafe side.

    Parameters
    ----------
    k_pred, k_true : float
        Predicted and measured bound, 1/m.
    side : {"k_max", "k_min"}
        Which bound.

    Returns
    -------
    float
        ``(k_pred - k_true) / |k_true|`` for ``k_max``, its negative for ``k_min``.

    Examples
    --------
    >>> unsafe_error(0.33, 0.30, "k_max") > 0, unsafe_error(-0.33, -0.30, "k_min") > 0
    (True, True)
    """
    sign = 1.0 if side == "k_max" else -1.0
    return float(sign * (k_pred - k_true) / abs(k_true))


def agreement(r: CaseResult) -> dict[str, float]:
    """The comparisons of one result, as fractions.

    Parameters
    ----------
    r : CaseResult
        One case and side.

    Returns
    -------
    dict
        ``engine_vs_sim`` (bisected brackets' middles, same criterion),
        ``exact``, ``ellipsoid``, ``closed_form`` (unsafe-signed errors against the
        engine's zero-slide threshold), ``criterion_offset`` (the simulator's
        bracket middle beyond the exact bound), and ``slide_<f>`` (engine / sim - 1
        of the slide at each fraction ``f``).
    """
    k0 = r.zero_slide_k("engine")
    out = dict(
        engine_vs_sim=unsafe_error(r.sim.mid, r.engine.mid, r.side),
        criterion_offset=unsafe_error(r.sim.mid, r.predicted["exact"], r.side),
        zero_slide_k=k0,
    )
    for name in ("exact", "ellipsoid", "closed_form"):
        out[name] = unsafe_error(r.predicted[name], k0, r.side) if np.isfinite(k0) else np.nan
    for s in r.slides:
        ratio = s["engine_slide"] / s["sim_slide"] - 1.0 if s["sim_slide"] > 0 else np.nan
        out[f"slide_{s['f']:g}"] = float(ratio)
    return out


def _pct(x: float) -> str:
    return "" if not np.isfinite(x) else f"{100 * x:+.2f}"


def results_table(results: Sequence[CaseResult]) -> str:
    """A Markdown table of the sweep (one row per case and side).

    Parameters
    ----------
    results : sequence of CaseResult
        The sweep.

    Returns
    -------
    str
        The table: the case, the three predictions, the engine's and the
        simulator's brackets, the engine's zero-slide threshold, the errors (%,
        positive = unsafe) and the slides (mm) at the compared fractions.
    """
    fracs = sorted({s["f"] for r in results for s in r.slides})
    head = ["case", "side", "θμ °", "d_ro", "y_o", "contact", "ellipsoid", "exact",
            "closed form", "engine bracket", "sim bracket", "engine−sim %",
            "engine k₀", "exact %", "ellipsoid %", "closed form %"]
    head += [f"slide {f:g}k′ mm engine / sim" for f in fracs]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        a = agreement(r)
        c = np.asarray(r.case.push.contact, dtype=float)
        p = r.predicted
        row = [r.case.name, r.side, f"{r.case.theta_mu:.0f}", f"{float(r.case.push.d_ro):.3f}",
               f"{float(r.case.push.y_o):+.3f}", f"{c[0]:+.2f}..{c[1]:+.2f}",
               f"{p['ellipsoid']:+.4f}", f"{p['exact']:+.4f}", f"{p['closed_form']:+.4f}",
               f"{r.engine.stick_k:+.4f}..{r.engine.slide_k:+.4f}",
               f"{r.sim.stick_k:+.4f}..{r.sim.slide_k:+.4f}", _pct(a["engine_vs_sim"]),
               f"{a['zero_slide_k']:+.4f}", _pct(a["exact"]), _pct(a["ellipsoid"]),
               _pct(a["closed_form"])]
        by_f = {s["f"]: s for s in r.slides}
        for f in fracs:
            s = by_f.get(f)
            row.append("" if s is None else
                       f"{1e3 * s['engine_slide']:.2f} / {1e3 * s['sim_slide']:.2f}")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def plot_results(results: Sequence[CaseResult], path: Any, *, clip: float = 0.2) -> None:
    """Errors of the predicted bounds against the engine, and engine vs simulator slides.

    Left: per case and side, the unsafe-signed error of each prediction (ellipsoid,
    exact surface, closed form) against the engine's zero-slide threshold, in %;
    errors beyond ``clip`` are drawn at the edge with their value written. Right: the
    engine's slide over the simulator's, minus one, at each compared fraction of k'.

    Parameters
    ----------
    results : sequence of CaseResult
        The sweep.
    path : str or path-like
        Where to write the figure (any format matplotlib knows).
    clip : float, optional
        Largest error drawn to scale (default 0.2, i.e. 20 %).

    Raises
    ------
    ImportError
        Without matplotlib (the ``plot`` extra).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(2, 1, figsize=(11, 8), sharex=True)
    x = np.arange(len(results))
    labels = [f"{r.case.name} {r.side}" for r in results]
    for j, (name, marker) in enumerate((("ellipsoid", "o"), ("exact", "x"),
                                        ("closed_form", "s"))):
        err = 100 * np.array([agreement(r)[name] for r in results])
        shown = np.clip(err, -100 * clip, 100 * clip)
        ax.scatter(x + 0.15 * (j - 1), shown, marker=marker, color=f"C{j}",
                   label=name.replace("_", " "))
        for xi, e, v in zip(x, err, shown, strict=True):
            if e != v:
                ax.annotate(f"{e:+.0f} %", (xi + 0.15 * (j - 1), v), fontsize=7,
                            xytext=(3, -10 if v > 0 else 4), textcoords="offset points")
    ax.axhline(0.0, color="k", lw=0.8)
    ax.axhspan(-1.5, 1.5, color="0.9", zorder=0, label="±1.5 %")
    ax.set_ylabel("predicted vs engine, % (> 0: unsafe)")
    ax.set_title("curvature bounds against MuJoCo's zero-slide threshold")
    ax.legend(fontsize=8, ncol=4)
    fracs = sorted({s["f"] for r in results for s in r.slides})
    for j, f in enumerate(fracs):
        ratio = [next((100 * (s["engine_slide"] / s["sim_slide"] - 1) for s in r.slides
                       if s["f"] == f and s["sim_slide"] > 0), np.nan) for r in results]
        bx.scatter(x + 0.15 * (j - 1), np.clip(ratio, -100 * clip, 100 * clip),
                   color=f"C{j + 3}", label=f"{f:g} k′")
    bx.axhline(0.0, color="k", lw=0.8)
    bx.axhspan(-5, 5, color="0.9", zorder=0, label="±5 %")
    bx.set_ylabel("slide engine / sim − 1, %")
    bx.set_title("slides beyond the bound (4 s), MuJoCo vs motioncone.sim (exact surface)")
    bx.legend(fontsize=8, ncol=4)
    bx.set_xticks(x, labels, rotation=70, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
