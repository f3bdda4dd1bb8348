"""Figures are rendered with Agg and checked for what they draw."""

import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import QuadMesh  # noqa: E402

from motioncone import (  # noqa: E402
    EllipsoidalLimitSurface,
    PushConfiguration,
    compute_curvature_bounds,
    face_wrench_cone_rays,
    gamma_rectangle,
)
from motioncone.cases import PAPER_MU  # noqa: E402
from motioncone.plot import (  # noqa: E402
    plot_construction,
    plot_curvature_map,
    plot_robot_cone,
    plot_scene,
    plot_stable_arcs,
)
from motioncone.polyhedral_cone import cone_from_rays, intersect_cone_with_plane  # noqa: E402

MU = PAPER_MU


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def _patches(ax, label):
    return [p for p in ax.patches if p.get_label() == label]


@pytest.mark.parametrize("contact, cones", [(None, 2), ((-0.1, 0.2), 2), ((0.05, 0.05), 1)])
def test_scene_is_to_scale(contact, cones):
    ax = plot_scene(PushConfiguration(MU, 0.66, y_o=0.05, depth=0.32, width=0.48,
                                      contact=contact))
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
    fig = plot_construction(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                              contact=(-0.24, 0.02)))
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
    fig = plot_construction(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                              contact=(0.0, 0.0)))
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
    ax = plot_stable_arcs(PushConfiguration(0.8, 0.66, depth=0.32, width=0.48),
                          k_limits=[0.2, 0.5], goal=(2.5, 1.0), duration=40.0)
    labels = [ln.get_label() for ln in ax.lines]
    assert labels.count(r"robot, $|k| \leq 0.20$ 1/m") == 1
    assert labels.count(r"box, $|k| \leq 0.50$ 1/m") == 1
    box = [ln for ln in ax.lines if ln.get_label() == r"box, $|k| \leq 0.50$ 1/m"][0]
    x, y = box.get_data()
    assert (x[0], y[0]) == pytest.approx((0.66, 0.0))
    assert np.hypot(x[-1] - 2.5, y[-1] - 1.0) < 0.06  # reached the goal


def test_scene_draws_a_configuration_and_its_bumper():
    push = PushConfiguration.from_bumper(MU, 0.66, depth=0.32, width=0.48, bumper_width=0.3,
                                         bumper_offset=0.1)
    ax = plot_scene(push)
    (bumper,) = _patches(ax, "bumper")
    assert (bumper.get_y(), bumper.get_y() + bumper.get_height()) == pytest.approx((-0.05, 0.25))
    (contact,) = [ln for ln in ax.lines if ln.get_label() == "contact"]
    assert contact.get_ydata() == pytest.approx([-0.05, 0.24])


def test_construction_draws_the_push_s_own_ellipsoid():
    gamma = EllipsoidalLimitSurface(9.0)
    kw = dict(y_o=0.03, depth=0.32, width=0.48, contact=(-0.2, 0.1), limit_surface=gamma)
    fig = plot_construction(PushConfiguration(MU, 0.66, **kw))
    labels = [ln.get_label() for ln in fig.axes[4].lines]
    assert len(labels) == 2
    # the edges carry the stiffer ellipsoid's bounds, not the footprint's
    want = compute_curvature_bounds(MU, 0.66, **kw)
    ks = sorted(float(lab.split("=")[1]) for lab in labels)
    assert ks == pytest.approx([float(want.k_min), float(want.k_max)], rel=5e-3)


def test_construction_needs_an_ellipsoid():
    with pytest.raises(ValueError, match="limit_surface must be an ellipsoid"):
        plot_construction(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                            limit_surface="exact"))


BAD = [  # (keywords changed from the Husky case, what the message names)
    (dict(mu=-0.2), r"mu must be finite and >= 0"),
    (dict(mu=np.nan), r"mu must be finite"),
    (dict(d_ro=0.0), r"d_ro must be finite and > 0"),
    (dict(width=-0.48), r"width must be finite and > 0"),
    (dict(width=None), r"depth and width must be given together"),
    (dict(depth=None, width=None), r"needs the object's footprint"),
    (dict(contact=(0.3, 0.4)), r"contact must lie on the pushed face"),
    (dict(contact=(0.2, -0.1)), r"contact must have y_1 <= y_2"),
    (dict(mu=[0.1, 0.2]), r"draws one configuration"),
]


def _husky(**changes):
    kw = dict(mu=MU, d_ro=0.66, depth=0.32, width=0.48)
    kw.update(changes)
    return kw.pop("mu"), kw.pop("d_ro"), kw


@pytest.mark.parametrize("changes, match", BAD)
@pytest.mark.parametrize("draw", [plot_scene, plot_construction])
def test_bad_configuration_raises_a_value_error_naming_it(draw, changes, match):
    mu, d_ro, kw = _husky(**changes)
    with pytest.raises(ValueError, match=match):
        draw(PushConfiguration(mu, d_ro, **kw))


@pytest.mark.parametrize("changes, match", BAD[:4] + [(dict(goal=(1.0, 2.0, 3.0)), "goal"),
                                                      (dict(k_limits=[-0.1]), "k_limits"),
                                                      (dict(duration=0.0), "duration")])
def test_stable_arcs_validate(changes, match):
    mu, d_ro, kw = _husky(**changes)
    drawing = dict(k_limits=[0.2], goal=(1.0, 0.0), duration=1.0)
    drawing.update({k: kw.pop(k) for k in list(kw) if k in drawing})
    with pytest.raises(ValueError, match=match):
        plot_stable_arcs(PushConfiguration(mu, d_ro, **kw), **drawing)


def test_other_plots_validate():
    with pytest.raises(ValueError, match="mu must be finite and >= 0"):
        plot_curvature_map([-0.1, 0.2], [0.5, 0.6], depth=0.32, width=0.48)
    with pytest.raises(ValueError, match="d_ro must be a 1-D grid"):
        plot_curvature_map([0.1, 0.2], 0.6, depth=0.32, width=0.48)
    with pytest.raises(ValueError, match="width must be finite and > 0"):
        plot_curvature_map([0.1, 0.2], [0.5, 0.6], depth=0.32, width=0.0)
    with pytest.raises(ValueError, match="bounds must be one CurvatureBounds"):
        plot_robot_cone(compute_curvature_bounds([0.1, 0.2], 0.66))
    with pytest.raises(ValueError, match="v_max must be finite and > 0"):
        plot_robot_cone(compute_curvature_bounds(0.1, 0.66), v_max=-1.0)
    with pytest.raises(ValueError, match="push must be a PushConfiguration"):
        plot_scene(MU)


# -- figures fit for a paper: nothing clipped, legends, symbols, units, no internal names

FIGURES = {  # the pictures of examples/pictures.py, at the size they are saved
    "scene": lambda: plot_scene(PushConfiguration(MU, 0.66, depth=0.32, width=0.48,
                                                  contact=(-0.2, 0.24))).figure,
    "construction": lambda: plot_construction(PushConfiguration(MU, 0.66, depth=0.32,
                                                                width=0.48)),
    "construction, short contact": lambda: plot_construction(PushConfiguration(
        MU, 0.66, depth=0.32, width=0.48, contact=(-0.24, 0.02))),
    "robot cone": lambda: plot_robot_cone(compute_curvature_bounds(MU, 0.66, depth=0.32,
                                                                   width=0.48)).figure,
    "curvature map": lambda: plot_curvature_map(np.linspace(0.05, 1.0, 12),
                                                np.linspace(0.2, 2, 10), depth=0.32,
                                                width=0.48, contact=(-0.1, 0.24)).figure,
    "stable arcs": lambda: plot_stable_arcs(PushConfiguration(1.0, 0.66, depth=0.32,
                                                              width=0.48),
                                            k_limits=[0.2, 0.6], goal=(2.5, 1.5),
                                            duration=10.0).figure,
}


def _texts(fig):
    out = [t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text()]
    return out


class _Figures(dict):
    def __missing__(self, name):
        self[name] = FIGURES[name]()
        return self[name]


@pytest.fixture
def figures():
    return _Figures()


@pytest.mark.parametrize("name", list(FIGURES))
def test_every_artist_lies_inside_the_canvas(figures, name, tmp_path):
    fig = figures[name]
    fig.savefig(tmp_path / "f.png", dpi=100)  # as saved, not as tightened by bbox_inches
    renderer = fig.canvas.get_renderer()
    canvas = fig.bbox
    outside = []
    for artist in list(fig.axes) + list(fig.legends) + list(fig.texts):
        box = artist.get_tightbbox(renderer)  # what is drawn: labels, ticks, titles, legends
        if box is None:
            continue
        if box.x0 < canvas.x0 - 1 or box.y0 < canvas.y0 - 1 or box.x1 > canvas.x1 + 1 \
                or box.y1 > canvas.y1 + 1:
            title = artist.get_title() if hasattr(artist, "get_title") else ""
            outside.append((type(artist).__name__, title, box.bounds, canvas.bounds))
    assert not outside, outside


@pytest.mark.parametrize("name", ["scene", "construction", "robot cone", "curvature map",
                                  "stable arcs"])
def test_labels_are_symbols_with_units_and_no_internal_names(figures, name):
    fig = figures[name]
    words = re.sub(r"\$[^$]*\$", " ", " ".join(t.get_text() for t in _texts(fig)))
    for ascii_name in (r"\bmu\b", r"\bomega\b", r"\btau\b", r"\btheta", r"\bd_ro\b",
                       r"\bv_x\b", r"regime:", r"closed_form", r"contact_limited", "<="):
        assert not re.search(ascii_name, words), (name, ascii_name, words)
    for ax in fig.axes:
        if ax.name == "3d":
            labels = [ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()]
        else:
            labels = [ax.get_xlabel(), ax.get_ylabel()]
        for label in filter(None, labels):
            assert "[" in label or "no unit" in label, (name, label)


def test_the_scene_legend_explains_every_colour(figures):
    (ax,) = figures["scene"].axes
    entries = [t.get_text() for t in ax.get_legend().get_texts()]
    for needed in ("robot", "bumper", "box", "contact", "friction cone", "centre of friction"):
        assert needed in entries
    assert len(entries) == len(set(entries))  # one entry per label


def test_construction_legends_are_distinct_and_clear_of_the_ticks(figures):
    fig = figures["construction"]
    renderer = fig.canvas.get_renderer()
    legend = fig.axes[4].get_legend()
    entries = [t.get_text() for t in legend.get_texts()]
    assert len(entries) == 2 and len(set(entries)) == 2
    colours = {matplotlib.colors.to_hex(h.get_color()) for h in legend.legend_handles}
    assert len(colours) == 2
    box = legend.get_window_extent(renderer)
    assert box.y1 <= fig.axes[4].get_window_extent(renderer).y0 + 1  # below the panel
    assert [t.get_text() for t in fig.legends[0].get_texts()][:3] == ["robot", "wheel",
                                                                       "bumper"]


def test_robot_cone_title_names_the_regime_in_words(figures):
    (ax,) = figures["robot cone"].axes
    assert "closed form" in ax.get_title() and "closed_form" not in ax.get_title()


def test_plot_push_run_draws_the_run_it_is_given():
    from types import SimpleNamespace

    from motioncone.planning import EllipticalObstacle
    from motioncone.plot import plot_push_run

    t = np.linspace(0.0, 5.0, 51)
    robot = np.stack([-2 + 0.2 * t, np.ones_like(t), np.zeros_like(t)], -1)
    box = robot + [0.66, 0.0, 0.0]
    touching = t < 4.0
    run = SimpleNamespace(
        t=t, robot_W=robot, object_W=box, touching=touching, goal=np.array([0.0, 1.0]),
        obstacles=(EllipticalObstacle(0.5, 0.0, 0.3, 0.2, 0.4),),
        push=PushConfiguration(MU, 0.66, depth=0.32, width=0.48),
        report=dict(success=False, time=float("nan"), distance=1.0, final_distance=0.34,
                    max_slide=0.002))
    ax = plot_push_run(run, snapshots=3)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(lines["robot (wheel axis)"].get_xydata(), robot[:, :2])
    pushed = lines["box (pushed)"].get_xydata()
    assert np.isnan(pushed[~touching, 1]).all() and np.allclose(pushed[touching], box[touching, :2])
    outlines = [ln for ln in ax.get_lines() if ln.get_label() == "box outline"]
    assert len(outlines) == 3  # start, middle, end
    # each outline is the 0.32 x 0.48 rectangle around the box's pose
    assert np.allclose(np.ptp(outlines[0].get_xydata(), axis=0), [0.32, 0.48])
    assert [p.get_label() for p in ax.patches].count("obstacle") == 1
    assert "not reached (0.34 m left)" in ax.get_title()
    with pytest.raises(ValueError, match="snapshots"):
        plot_push_run(run, snapshots=1)
    plt.close("all")


def test_plot_push_run_tells_repositionings_from_pushes():
    from types import SimpleNamespace

    from motioncone.plot import plot_push_run

    t = np.linspace(0.0, 3.0, 31)
    robot = np.stack([t, np.zeros_like(t), np.zeros_like(t)], -1)
    segment = (t > 1.0).astype(int) + (t > 2.0).astype(int)  # push, reposition, push
    run = SimpleNamespace(
        t=t, robot_W=robot, object_W=robot + [0.66, 0.0, 0.0], touching=segment != 1,
        goal=np.array([3.7, 0.0]), obstacles=(), workspace=(-1.0, 5.0, -2.0, 2.0),
        push=PushConfiguration(MU, 0.66, depth=0.32, width=0.48), segment=segment,
        segments=(("push", 0), ("reposition", 3), ("push", 3)),
        report=dict(success=True, time=3.0, distance=3.0, final_distance=0.05, max_slide=0.0,
                    repositionings=1))
    ax = plot_push_run(run)
    lines = {ln.get_label(): ln.get_xydata() for ln in ax.get_lines()}
    moving = segment == 1
    assert np.isnan(lines["robot (wheel axis)"][moving, 1]).all()
    assert np.allclose(lines["robot repositioning"][moving], robot[moving, :2])
    assert np.isnan(lines["robot repositioning"][~moving, 1]).all()
    assert "box (not touching)" not in lines  # leaving the box on purpose is not a loss
    (ws,) = [p for p in ax.patches if p.get_label() == "workspace"]
    assert (ws.get_x(), ws.get_y(), ws.get_width(), ws.get_height()) == (-1.0, -2.0, 6.0, 4.0)
    assert "1 repositioning," in ax.get_title()
    plt.close("all")
