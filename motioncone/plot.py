"""Pictures of the mechanics: the scene, the motion-cone construction, the robot's wedge.

Every function draws on matplotlib axes (created if not given) and returns the
figure or axes; none calls ``show()``. Lengths are drawn to scale in metres.

* :func:`plot_scene` -- top view of robot, bumper, box and the friction cones at
  the contact;
* :func:`plot_construction` -- the paper's Fig. "motion cone construction",
  panels a-e: friction cones; each contact's generalized friction cone; their
  convex hull with the limit-surface ellipsoid; wrenches on the surface and the
  twists normal to it; the motion cone, the nonholonomic plane and their
  intersection edges;
* :func:`plot_robot_cone` -- the admissible wedge in the ``(v, omega)`` plane;
* :func:`plot_curvature_map` -- ``k'`` over ``(mu, d_ro)`` with the closed
  form's validity boundary;
* :func:`plot_stable_arcs` -- robot and object paths to a goal for several
  curvature limits (the paper's Fig. "trajectories for various limits of
  curvature").
"""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle
from numpy.typing import ArrayLike

from .bounds import CurvatureBounds, compute_curvature_bounds
from .limit_surface import EllipsoidalLimitSurface, gamma_rectangle
from .motion_cone import nonholonomic_plane_normal
from .polyhedral_cone import cone_from_rays, intersect_cone_with_plane
from .sim import pursuit_controller, simulate_push
from .wrench_cone import face_wrench_cone_rays

__all__ = [
    "plot_construction",
    "plot_curvature_map",
    "plot_robot_cone",
    "plot_scene",
    "plot_stable_arcs",
]


def _contact(width: float, contact: ArrayLike | None) -> tuple[float, float]:
    if contact is None:
        return -width / 2, width / 2
    c = np.asarray(contact, dtype=float)
    return float(c[0]), float(c[1])


def plot_scene(
    mu: float,
    d_ro: float,
    *,
    y_o: float = 0.0,
    depth: float,
    width: float,
    contact: ArrayLike | None = None,
    robot_length: float = 0.97,
    robot_width: float = 0.67,
    cone_length: float | None = None,
    ax: Axes | None = None,
) -> Axes:
    """Top view of the robot, its bumper, the box and the contact's friction cones.

    Parameters
    ----------
    mu, d_ro, y_o, depth, width, contact
        As in :func:`motioncone.compute_curvature_bounds`.
    robot_length, robot_width : float, optional
        The robot's body (default: the paper's Husky, 0.97 x 0.67 m); its
        front is the bumper at ``x = d_ro - depth/2``.
    cone_length : float, optional
        Length of the drawn friction cones (default: a third of ``depth``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes
        With patches ``robot``, ``box``, ``bumper`` and one ``friction cone``
        polygon per contact end (labelled through ``get_label()``).
    """
    ax = ax if ax is not None else plt.subplots(figsize=(6, 4))[1]
    y1, y2 = _contact(width, contact)
    bumper_x = d_ro - depth / 2
    ax.add_patch(Rectangle((bumper_x - robot_length, -robot_width / 2), robot_length, robot_width,
                           fc="0.85", ec="0.3", label="robot"))
    for side in (-1, 1):  # wheels on the axis through the origin of R
        ax.add_patch(Rectangle((-0.15, side * robot_width / 2 - 0.05), 0.3, 0.1, fc="0.2",
                               ec="0.2", label="wheel"))
    ax.add_patch(Rectangle((bumper_x - 0.02, -robot_width / 2), 0.02, robot_width, fc="C1",
                           ec="C1", label="bumper"))
    ax.add_patch(Rectangle((d_ro - depth / 2, y_o - width / 2), depth, width, fc="C0",
                           alpha=0.25, ec="C0", label="box"))
    ax.plot([bumper_x, bumper_x], [y_o + y1, y_o + y2], color="C3", lw=4, label="contact")
    length = cone_length if cone_length is not None else depth / 3
    theta = np.arctan(mu)
    for y in sorted({y1, y2}):
        tip = np.array([bumper_x, y_o + y])
        left = tip + length * np.array([np.cos(theta), np.sin(theta)])
        right = tip + length * np.array([np.cos(theta), -np.sin(theta)])
        ax.add_patch(Polygon([tip, left, right], closed=True, fc="C2", alpha=0.4, ec="C2",
                             label="friction cone"))
    ax.plot([0], [0], "k+", ms=10, label="R origin")
    ax.plot([d_ro], [y_o], "kx", ms=8, label="centre of friction")
    ax.annotate("", (0.25, 0), (0, 0), arrowprops=dict(arrowstyle="->"))
    ax.set_aspect("equal")
    ax.set_xlim(bumper_x - robot_length - 0.1, d_ro + depth / 2 + 0.2)
    lim = max(robot_width, width + 2 * abs(y_o)) / 2 + 0.15
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("x in R [m]")
    ax.set_ylabel("y in R [m]")
    ax.set_title(f"theta_mu = {np.degrees(theta):.3g} deg, d_ro = {d_ro:.3g} m")
    return ax


def _cone_surface(ax: Any, origin_rays: np.ndarray, scale: float, **kw: Any) -> None:
    """Fan of triangles origin -> consecutive rays (a cone's boundary)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    r = origin_rays / np.linalg.norm(origin_rays, axis=1, keepdims=True) * scale
    faces = [[np.zeros(3), r[i], r[(i + 1) % len(r)]] for i in range(len(r))]
    ax.add_collection3d(Poly3DCollection(faces, **kw))


def plot_construction(
    mu: float,
    d_ro: float,
    *,
    y_o: float = 0.0,
    depth: float,
    width: float,
    contact: ArrayLike | None = None,
    limit_surface: EllipsoidalLimitSurface | None = None,
    fig: Figure | None = None,
) -> Figure:
    """The motion-cone construction, the paper's panels a-e.

    Parameters
    ----------
    mu, d_ro, y_o, depth, width, contact
        As in :func:`motioncone.compute_curvature_bounds`.
    limit_surface : EllipsoidalLimitSurface, optional
        Default: uniform pressure over the footprint.
    fig : matplotlib.figure.Figure, optional
        Figure to draw on (cleared).

    Returns
    -------
    matplotlib.figure.Figure
        Five axes: (a) a 2-D scene, (b)-(e) 3-D. Panel (e) holds the edges of
        the motion cone's cut by the nonholonomic plane (the paper's ``v'`` and
        ``v''``) as thick lines labelled ``"edge, k = ..."``.
    """
    fig = fig if fig is not None else plt.figure(figsize=(16, 3.8))
    fig.clear()
    y1, y2 = _contact(width, contact)
    gamma = (float(gamma_rectangle(depth, width)) if limit_surface is None
             else float(limit_surface.gamma))
    rays = face_wrench_cone_rays(mu, depth, (y1, y2))  # 1L, 1R, 2L, 2R
    h = np.diag([1.0, 1.0, gamma**2])
    twist_rays = rays @ h.T
    order = [0, 2, 3, 1]  # around the cone: 1L, 2L, 2R, 1R
    ax_a = fig.add_subplot(1, 5, 1)
    plot_scene(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=(y1, y2), ax=ax_a)
    ax_a.set_xlim(d_ro - depth / 2 - 0.15, d_ro + depth / 2 + 0.05)
    ax_a.set_title("(a) friction cones")
    axes = [fig.add_subplot(1, 5, i, projection="3d") for i in range(2, 6)]
    labels = ("f_x", "f_y", "tau")
    for ax in axes[:3]:
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        ax.set_zlabel(labels[2])
    # (b) each contact's generalized friction cone
    ax = axes[0]
    for i, color in ((0, "C0"), (1, "C1")):
        pair = rays[2 * i: 2 * i + 2]
        _cone_surface(ax, pair, 1.0, alpha=0.35, fc=color)
        for r in pair:
            ax.plot(*np.c_[np.zeros(3), r], color=color, label=f"contact {i + 1}")
    ax.set_title("(b) contact wrench cones")
    # (c) their convex hull and the limit-surface ellipsoid
    ax = axes[1]
    _cone_surface(ax, rays[order], 1.0, alpha=0.3, fc="C0")
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.linspace(0, np.pi, 12))
    ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v) / gamma,
                      color="C4", lw=0.3, alpha=0.6)
    ax.set_title("(c) hull and limit surface")
    # (d) wrenches on the surface and their normals (the twists)
    ax = axes[2]
    on_surface = rays / np.sqrt(np.einsum("ij,jk,ik->i", rays, h, rays))[:, None]
    _cone_surface(ax, rays[order], 1.0, alpha=0.15, fc="C2")
    normals = twist_rays / np.linalg.norm(twist_rays, axis=1, keepdims=True) * 0.5
    ax.quiver(*on_surface.T, *normals.T, color="C1", label="twist directions")
    ax.scatter(*on_surface.T, color="C2")
    ax.set_title("(d) force-motion map")
    # (e) motion cone, nonholonomic plane and the edges of their intersection
    ax = axes[3]
    _cone_surface(ax, twist_rays[order], 1.0, alpha=0.25, fc="C3")
    n = nonholonomic_plane_normal(d_ro)
    s = np.linspace(-1, 1, 2)
    pv, pw = np.meshgrid(s, s)  # plane points (v_x, omega) with v_y = d_ro omega
    ax.plot_surface(pv, d_ro * pw, pw, alpha=0.2, color="C7")
    # the edges of the cut (the paper's v' and v'' when the closed form holds), by the
    # double-description plane cut of polyhedral_cone
    cut = intersect_cone_with_plane(cone_from_rays(twist_rays), n)
    edges = []
    for e in cut.rays:
        k_e = e[2] / (e[0] + y_o * e[2])
        edges.append(ax.plot(*np.c_[np.zeros(3), e], color="k", lw=3,
                             label=f"edge, k = {k_e:.3g}")[0])
    b = compute_curvature_bounds(mu, d_ro, y_o=y_o, depth=depth, width=width, contact=(y1, y2),
                                 limit_surface=limit_surface)
    ax.set_xlabel("v_x")
    ax.set_ylabel("v_y")
    ax.set_zlabel("omega")
    ax.set_title(f"(e) motion cone: k in [{float(b.k_min):.3g}, {float(b.k_max):.3g}]")
    if edges:
        ax.legend(handles=edges, fontsize=7)
    fig.tight_layout()
    return fig


def plot_robot_cone(
    bounds: CurvatureBounds, *, v_max: float = 0.5, ax: Axes | None = None
) -> Axes:
    """The admissible wedge ``k_min v <= omega <= k_max v``, ``v >= 0``.

    Parameters
    ----------
    bounds : CurvatureBounds
        A scalar result of :func:`motioncone.compute_curvature_bounds`.
    v_max : float, optional
        Largest speed drawn, m/s (default 0.5).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes
        With one polygon labelled ``"stable"`` (none if infeasible) whose edges
        have slopes ``k_min`` and ``k_max``.
    """
    ax = ax if ax is not None else plt.subplots(figsize=(4, 4))[1]
    w_max = v_max * 2.0
    if bool(bounds.feasible):
        k_lo, k_hi = float(bounds.k_min), float(bounds.k_max)

        def end(k: float) -> tuple[float, float]:
            if np.isinf(k):
                return (0.0, np.sign(k) * w_max)
            return (v_max, k * v_max)

        ax.add_patch(Polygon([(0.0, 0.0), end(k_lo), end(k_hi)], closed=True, fc="C2",
                             alpha=0.4, ec="C2", label="stable"))
    ax.axhline(0, color="0.5", lw=0.5)
    ax.axvline(0, color="0.5", lw=0.5)
    ax.set_xlim(-0.05 * v_max, 1.05 * v_max)
    ax.set_ylim(-w_max, w_max)
    ax.set_xlabel("v [m/s]")
    ax.set_ylabel("omega [rad/s]")
    ax.set_title(f"regime: {bounds.regime}")
    return ax


def plot_curvature_map(
    mu: ArrayLike,
    d_ro: ArrayLike,
    *,
    depth: float,
    width: float,
    contact: ArrayLike | None = None,
    ax: Axes | None = None,
) -> Axes:
    """``k'`` over a grid of ``(mu, d_ro)``, with the closed form's validity boundary.

    Parameters
    ----------
    mu, d_ro : array_like, 1-D
        Grid values.
    depth, width, contact
        As in :func:`motioncone.compute_curvature_bounds`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes
        A ``pcolormesh`` of ``k_max`` (rows ``d_ro``, columns ``mu``) and, where
        the grid has both regimes, the contour ``l*(mu, d_ro) = min(-y_1, y_2)``
        (the closed form holds on its low-friction side), labelled
        ``"closed form valid"``.
    """
    ax = ax if ax is not None else plt.subplots(figsize=(5, 4))[1]
    m = np.asarray(mu, dtype=float)
    d = np.asarray(d_ro, dtype=float)
    b = compute_curvature_bounds(m[None, :], d[:, None], depth=depth, width=width,
                                 contact=contact)
    mesh = ax.pcolormesh(m, d, b.k_max, shading="auto", cmap="viridis")
    plt.colorbar(mesh, ax=ax, label="k' [1/m]")
    # the boundary is where the reach l* of the friction edges meets the nearer contact end
    y1, y2 = _contact(width, contact)
    margin = min(-y1, y2) - np.asarray(b.closed_form_half_span)
    if margin.min() < 0 < margin.max():
        cs = ax.contour(m, d, margin, levels=[0.0], colors="w", linewidths=2)
        cs.set_label("closed form valid")
    ax.set_xlabel("mu")
    ax.set_ylabel("d_ro [m]")
    ax.set_title("k' (exact, ellipsoid); white: closed-form boundary")
    return ax


def plot_stable_arcs(
    k_limits: ArrayLike,
    goal: ArrayLike,
    *,
    mu: float,
    d_ro: float,
    depth: float,
    width: float,
    duration: float = 60.0,
    ax: Axes | None = None,
) -> Axes:
    """Robot and box paths to a goal when the curvature is limited to ``|k| <= k_limit``.

    :func:`motioncone.sim.pursuit_controller` carries the box towards ``goal``
    (world frame; the robot starts at the origin facing +x) with its curvature
    clipped to each limit, simulated by :func:`motioncone.sim.simulate_push`.

    Parameters
    ----------
    k_limits : array_like, 1-D
        Curvature limits, 1/m.
    goal : array_like, shape (2,)
        Goal of the box, metres.
    mu, d_ro, depth, width
        The pushing configuration.
    duration : float, optional
        Simulated seconds (default 60).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on.

    Returns
    -------
    matplotlib.axes.Axes
        Two lines per limit (robot dashed, box solid), labelled with the limit.
    """
    ax = ax if ax is not None else plt.subplots(figsize=(5, 4))[1]
    lim = np.asarray(k_limits, dtype=float)
    g = np.asarray(goal, dtype=float)
    controller = pursuit_controller(np.tile(g, (len(lim), 1)), d_ro=d_ro, k_min=-lim, k_max=lim)
    tr = simulate_push(np.zeros(len(lim)), np.zeros(len(lim)), mu=mu, d_ro=d_ro, depth=depth,
                       width=width, duration=duration, dt=0.05, controller=controller)
    for i, k in enumerate(lim):
        color = f"C{i}"
        ax.plot(*tr.robot_W[i, :, :2].T, "--", color=color, label=f"robot, |k| <= {k:.2f}")
        ax.plot(*tr.object_W[i, :, :2].T, "-", color=color, label=f"box, |k| <= {k:.2f}")
    ax.plot(*g, "rD", label="goal")
    ax.plot(0, 0, "bs", label="start")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    return ax
