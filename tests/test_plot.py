"""Figures are rendered with Agg and checked for what they draw."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import QuadMesh  # noqa: E402

from motioncone import (  # noqa: E402
    compute_curvature_bounds,
    cone_from_rays,
    face_wrench_cone_rays,
    gamma_rectangle,
    intersect_cone_with_plane,
)
from motioncone.plot import (  # noqa: E402
    plot_construction,
    plot_curvature_map,
    plot_robot_cone,
    plot_scene,
    plot_stable_arcs,
)

MU = float(np.tan(np.radians(12.0)))


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def _patches(ax, label):
    return [p for p in ax.patches if p.get_label() == label]


@pytest.mark.parametrize("contact, cones", [(None, 2), ((-0.1, 0.2), 2), ((0.05, 0.05), 1)])
def test_scene_is_to_scale(contact, cones):
    ax = plot_scene(MU, 0.66, y_o=0.05, depth=0.32, width=0.48, contact=contact)
    (box,) = _patches(ax, "box")
    assert box.get_xy() == pytest.approx((0.66 - 0.16, 0.05 - 0.24))
    assert (box.get_width(), box.get_height()) == pytest.approx((0.32, 0.48))
    (bumper,) = _patches(ax, "bumper")
    assert bumper.get_x() + bumper.get_width() == pytest.approx(0.5)
    fc = _patches(ax, "friction cone")
    assert len(fc) == cones
    tip, left, right = fc[0].get_xy()[:3]
    half_angle = np.arctan2(left[1] - tip[1], left[0] - tip[0])
    assert half_angle == pytest.approx(np.radians(12.0))
    assert ax.get_aspect() == 1.0


def test_construction_has_five_panels_and_the_cut_edges():
    fig = plot_construction(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.02))
    axes = fig.axes
    assert len(axes) == 5
    assert [a.name for a in axes] == ["rectilinear", "3d", "3d", "3d", "3d"]
    assert [a.get_title()[:3] for a in axes] == ["(a)", "(b)", "(c)", "(d)", "(e)"]
    edges = [ln for ln in axes[4].lines if ln.get_label().startswith("edge")]
    assert len(edges) == 2
    # the drawn edges are the V-route's cut of the motion cone
    g = float(gamma_rectangle(0.32, 0.48))
    twists = face_wrench_cone_rays(MU, 0.32, (-0.24, 0.02)) @ np.diag([1, 1, g**2])
    cut = intersect_cone_with_plane(cone_from_rays(twists), [0, 1, -0.66])
    drawn = np.array([np.array(ln.get_data_3d())[:, 1] for ln in edges])
    for r in cut.rays:
        assert np.min(np.linalg.norm(drawn - r, axis=1)) < 1e-12
    b = compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.02))
    ks = sorted(float(ln.get_label().split("=")[1]) for ln in edges)
    assert ks == pytest.approx([float(b.k_min), float(b.k_max)], rel=5e-3)  # 3 digits


def test_construction_of_a_point_contact_has_one_edge():
    fig = plot_construction(MU, 0.66, depth=0.32, width=0.48, contact=(0.0, 0.0))
    edges = [ln for ln in fig.axes[4].lines if ln.get_label().startswith("edge")]
    assert len(edges) == 1


def test_robot_cone_wedge_slopes():
    b = compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.02))
    ax = plot_robot_cone(b, v_max=0.4)
    (wedge,) = _patches(ax, "stable")
    (o, lo, hi) = wedge.get_xy()[:3]
    assert tuple(o) == (0.0, 0.0)
    assert lo[1] / lo[0] == pytest.approx(float(b.k_min))
    assert hi[1] / hi[0] == pytest.approx(float(b.k_max))
    empty = plot_robot_cone(compute_curvature_bounds(MU, 0.66, depth=0.32, width=0.48,
                                                     contact=(0.2, 0.2)))
    assert not _patches(empty, "stable")


def test_curvature_map_shows_the_bounds_and_the_boundary():
    mu = np.linspace(0.05, 1.0, 12)
    d = np.linspace(0.2, 2.0, 10)
    ax = plot_curvature_map(mu, d, depth=0.32, width=0.48, contact=(-0.1, 0.24))
    (mesh,) = [c for c in ax.collections if isinstance(c, QuadMesh)]
    want = compute_curvature_bounds(mu[None, :], d[:, None], depth=0.32, width=0.48,
                                    contact=(-0.1, 0.24)).k_max
    np.testing.assert_allclose(np.asarray(mesh.get_array()).reshape(want.shape), want)
    (cs,) = [c for c in ax.collections if c.get_label() == "closed form valid"]
    # on the drawn boundary the reach l* equals the nearer contact end (0.1 m)
    from motioncone import closed_form_half_span, gamma_rectangle
    pts = np.vstack([p.vertices for p in cs.get_paths()])
    ell = closed_form_half_span(pts[:, 0], pts[:, 1], 0.32, gamma_rectangle(0.32, 0.48))
    np.testing.assert_allclose(ell, 0.1, rtol=0.05)  # linear interpolation in grid cells


def test_stable_arcs_one_pair_of_paths_per_limit():
    ax = plot_stable_arcs([0.2, 0.5], (2.5, 1.0), mu=0.8, d_ro=0.66, depth=0.32, width=0.48,
                          duration=40.0)
    labels = [ln.get_label() for ln in ax.lines]
    assert labels.count("robot, |k| <= 0.20") == 1 and labels.count("box, |k| <= 0.50") == 1
    box = [ln for ln in ax.lines if ln.get_label() == "box, |k| <= 0.50"][0]
    x, y = box.get_data()
    assert (x[0], y[0]) == pytest.approx((0.66, 0.0))
    assert np.hypot(x[-1] - 2.5, y[-1] - 1.0) < 0.06  # reached the goal
