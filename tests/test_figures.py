"""Figures: every plotted series is the run's own data, marks, colours, labels, divergence."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from matplotlib.image import imread

from mmplan.commands.common import load_planner
from mmplan.comparison import stage_window
from mmplan.figures import (
    FIGURE_NAMES,
    RunSeries,
    build_figures,
    save_figures,
    tracking_error_figure,
    wheel_speed_figure,
)
from mmplan.figures.style import GENERATOR_COLORS, run_colors
from mmplan.model import RobotModel
from mmplan.result import summarize

from .conftest import PAPER_URDF, paper_config_copy


def plan(path):
    loaded, planner = load_planner(path)
    result = planner.run()
    summary = summarize(result, loaded.config.metrics.tracking_threshold)
    return loaded, result, summary, RunSeries.from_result(result, summary, loaded.config)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Eq. (13) and Eq. (20) for 13 s: Eq. (20) enters its tracking stage at about 11 s."""
    tmp = tmp_path_factory.mktemp("figures")
    return [
        plan(paper_config_copy(tmp, name, duration=13.0)) for name in ("paper_eq13", "paper_eq20")
    ]


@pytest.fixture(scope="module")
def figures(runs):
    series = [r[3] for r in runs]
    window = stage_window(series)
    return window, build_figures(series, window)


def lines(figure, gid):
    found = [ln for ax in figure.axes for ln in ax.get_lines() if ln.get_gid() == gid]
    assert found, f"no line {gid!r} in figure"
    return found


def test_every_figure_is_built(figures):
    """build_figures returns every named figure, each with axes and labelled lines."""
    _, figs = figures
    assert tuple(figs) == FIGURE_NAMES
    for fig in figs.values():
        assert fig.axes and all(ax.get_lines() for ax in fig.axes)


def test_wheel_speed_lines_are_the_run_data(runs, figures):
    """Figs. 2/3 plot exactly t and ||(phi_1', phi_2')|| of each run's q_dot."""
    _, figs = figures
    for _, result, _, series in runs:
        (line,) = lines(figs["wheel_speed"], f"{series.label}/wheel_speed_norm")
        wheels = result.q_dot[:, [result.coordinate_names.index(w) for w in ("phi_1", "phi_2")]]
        np.testing.assert_array_equal(line.get_xdata(), result.t)
        np.testing.assert_array_equal(line.get_ydata(), np.linalg.norm(wheels, axis=1))


def test_manipulability_lines_are_the_run_data(runs, figures):
    """Figs. 4/5 plot exactly the run's manipulability samples, which lie in [0, l1 l2]."""
    _, figs = figures
    for _, result, _, series in runs:
        (line,) = lines(figs["manipulability"], f"{series.label}/manipulability")
        np.testing.assert_array_equal(line.get_xdata(), result.t)
        np.testing.assert_array_equal(line.get_ydata(), result.manipulability)
        assert 0.0 <= line.get_ydata().min() and line.get_ydata().max() <= 1.0 + 1e-12


def test_tracking_error_lines_cover_the_common_window(runs, figures):
    """Figs. 6/7 plot E_i of every run from the earliest tracking start on (log: |E_i|)."""
    window, figs = figures
    eq20_start = runs[1][2]["tracking_start_s"]
    assert eq20_start is not None and runs[0][2]["tracking_start_s"] is None
    assert window.start_s == eq20_start
    for _, result, _, series in runs:
        mask = result.t >= eq20_start
        for i in range(2):
            (lin,) = lines(figs["tracking_error"], f"{series.label}/E{i + 1}")
            (log,) = lines(figs["tracking_error_log"], f"{series.label}/E{i + 1}")
            np.testing.assert_array_equal(lin.get_xdata(), result.t[mask])
            np.testing.assert_array_equal(lin.get_ydata(), result.error[mask, i])
            np.testing.assert_array_equal(log.get_ydata(), np.abs(result.error[mask, i]))
    assert all(ax.get_yscale() == "log" for ax in figs["tracking_error_log"].axes)
    assert all(ax.get_xlim()[0] == eq20_start for ax in figs["tracking_error"].axes)


def test_plane_view_lines(runs, figures):
    """The plane view draws d(t), the platform's (x_c, y_c) and f(q) = d + e, and that
    end-effector trace is the robot's forward kinematics."""
    _, figs = figures
    model = RobotModel(PAPER_URDF)
    fid = model.frame_id("ee")
    for _, result, _, series in runs:
        ref = lines(figs["plane"], f"{series.label}/reference")[0].get_xydata()
        base = lines(figs["plane"], f"{series.label}/platform_path")[0].get_xydata()
        ee = lines(figs["plane"], f"{series.label}/end_effector")[0].get_xydata()
        np.testing.assert_array_equal(ref, result.reference)
        np.testing.assert_array_equal(base, result.q[:, :2])
        np.testing.assert_array_equal(ee, result.reference + result.error)
        for k in (0, len(result.t) // 2, len(result.t) - 1):
            model.update(result.q[k], result.q_dot[k])
            np.testing.assert_allclose(
                ee[k], model.frame_placement(fid).translation[:2], atol=1e-12
            )


def test_tracking_stage_start_is_marked(runs, figures):
    """A run's tracking-stage start is a vertical line at summary's tracking_start_s; a
    run without one says so in its legend."""
    _, figs = figures
    (_, _, s13, r13), (_, _, s20, r20) = runs
    for name in ("wheel_speed", "manipulability"):
        (mark,) = lines(figs[name], f"{r20.label}/tracking_start")
        assert list(mark.get_xdata()) == [s20["tracking_start_s"]] * 2
        assert not [
            ln
            for ax in figs[name].axes
            for ln in ax.get_lines()
            if ln.get_gid() == f"{r13.label}/tracking_start"
        ]
        legend_texts = [t.get_text() for t in figs[name].axes[0].get_legend().get_texts()]
        assert any("no tracking stage" in t for t in legend_texts)


def test_colours_are_consistent_per_generator(runs, figures):
    """Each generator has one colour in every figure, and the two differ."""
    _, figs = figures
    seen = {}
    for fig in figs.values():
        for ax in fig.axes:
            for ln in ax.get_lines():
                gid = ln.get_gid() or ""
                for _, _, _, series in runs:
                    if gid.startswith(series.label + "/") and not gid.endswith(
                        ("/reference", "/diverged")
                    ):
                        seen.setdefault(series.generator, set()).add(ln.get_color())
    assert seen == {"eq13": {GENERATOR_COLORS["eq13"]}, "eq20": {GENERATOR_COLORS["eq20"]}}


def test_titles_and_axis_labels(figures):
    """Titles name the generator (and the paper's figure number); axes carry units."""
    _, figs = figures
    ws = figs["wheel_speed"].axes
    assert "Fig. 2" in ws[0].get_title(loc="left") and "Eq. (13)" in ws[0].get_title(loc="left")
    assert "Fig. 3" in ws[1].get_title(loc="left") and "Eq. (20)" in ws[1].get_title(loc="left")
    assert all("[rad/s]" in ax.get_ylabel() for ax in ws)
    assert ws[-1].get_xlabel() == "time t [s]"
    ma = figs["manipulability"].axes
    assert "Fig. 4" in ma[0].get_title(loc="left") and "Fig. 5" in ma[1].get_title(loc="left")
    assert all("[m²]" in ax.get_ylabel() for ax in ma)
    te = figs["tracking_error"].axes
    assert [ax.get_ylabel() for ax in te] == ["E1 (x error) [m]", "E2 (y error) [m]"]
    assert all(ax.get_xlabel() in ("", "time t [s]") for ax in te)
    assert "Figs. 6/7" in figs["tracking_error"].get_suptitle()
    assert [ax.get_xlabel() for ax in figs["plane"].axes] == ["x [m]", "x [m]"]


def test_diverged_run_figures_stop_at_divergence(tmp_path):
    """A run that diverges (Eq. (13), tiny max_speed) is drawn up to its last sample,
    which is marked, and the title says it diverged."""
    _, result, _, series = plan(
        paper_config_copy(tmp_path, "paper_eq13", duration=3.0, max_speed=5.0)
    )
    assert result.status == "diverged" and result.diverged_at < 3.0
    fig = wheel_speed_figure([series])
    (line,) = lines(fig, f"{series.label}/wheel_speed_norm")
    np.testing.assert_array_equal(line.get_xdata(), result.t)
    assert line.get_xdata()[-1] <= result.diverged_at
    (mark,) = lines(fig, f"{series.label}/diverged")
    assert mark.get_xdata()[0] == result.t[-1]
    assert mark.get_ydata()[0] == result.wheel_speed_norm[-1]
    assert "diverged" in fig.axes[0].get_title(loc="left")
    assert fig.axes[0].get_xlim() == (0.0, 3.0)
    err = tracking_error_figure([series], stage_window([series], 0.0))
    (e1,) = lines(err, f"{series.label}/E1")
    assert e1.get_xdata()[-1] == result.t[-1]
    assert lines(err, f"{series.label}/diverged")


def test_run_colors():
    """Eq. (13) red, Eq. (20) blue; a repeated generator gets a distinct colour."""
    assert run_colors(["eq13", "eq20"]) == [GENERATOR_COLORS["eq13"], GENERATOR_COLORS["eq20"]]
    colors = run_colors(["eq20", "eq20", "eq13", "eq20"])
    assert colors[0] == GENERATOR_COLORS["eq20"] and colors[2] == GENERATOR_COLORS["eq13"]
    assert len(set(colors)) == 4


def test_save_figures_writes_png_and_svg(figures, tmp_path):
    """PNG and SVG files of each figure; the PNG is about the figure's pixel size (cropped
    to its content) and nothing drawn touches its border (no label is cut off)."""
    _, figs = figures
    for name in ("wheel_speed", "plane"):
        written = save_figures({name: figs[name]}, tmp_path, ("png", "svg"))
        png, svg = written[name]["png"], written[name]["svg"]
        image = imread(png)
        width, height = figs[name].get_size_inches() * figs[name].dpi
        assert abs(image.shape[0] - height) < 0.2 * height
        assert abs(image.shape[1] - width) < 0.2 * width
        dark = (image[:, :, :3] < 0.5).any(axis=2)
        assert not (dark[0].any() or dark[-1].any() or dark[:, 0].any() or dark[:, -1].any())
        assert svg.read_text().lstrip().startswith("<?xml") and "<svg" in svg.read_text()
    assert not list(tmp_path.glob(".*.tmp"))


def synthetic(components, generator="eq20"):
    n, m = 5, len(components)
    t = np.linspace(0.0, 1.0, n)
    return RunSeries(
        label="s",
        generator=generator,
        t=t,
        wheel_speed_norm=np.ones(n),
        manipulability=np.full(n, 0.5),
        error=np.full((n, m), 1e-3),
        reference=np.zeros((n, m)),
        platform_xy=np.zeros((n, 2)),
        component_names=tuple(components),
        status="ok",
        diverged_at=None,
        message="",
        tracking_start_s=None,
        tracking_threshold=1e-3,
        duration=1.0,
    )


def test_units_and_plane_view_follow_the_task_components():
    """A pose task's orientation errors are in rad, its manipulability in m³; the plane
    view needs x and y among the components."""
    pose = synthetic(("x", "y", "z", "rx", "ry", "rz"))
    figs = build_figures([pose], stage_window([pose]))
    labels = [ax.get_ylabel() for ax in figs["tracking_error"].axes]
    assert labels[2] == "E3 (z error) [m]" and labels[3] == "E4 (rx error) [rad]"
    assert "[m³]" in figs["manipulability"].axes[0].get_ylabel()
    assert "plane" in figs
    xz = synthetic(("x", "z"))
    assert "plane" not in build_figures([xz], stage_window([xz]))
    with pytest.raises(ValueError, match="different task components"):
        build_figures([pose, xz], stage_window([pose, xz]))


def _annotations(ax):
    from matplotlib.text import Annotation

    return [c for c in ax.get_children() if isinstance(c, Annotation)]


def _inside_axes_horizontally(fig, ax, artist) -> bool:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig).draw()
    box, frame = artist.get_window_extent(), ax.get_window_extent()
    return box.x0 >= frame.x0 - 0.5 and box.x1 <= frame.x1 + 0.5


def test_tracking_error_title_without_a_tracking_stage():
    """With no tracking stage (no ||e|| below the threshold) Figs. 6/7 say they show the
    whole run, not "in the tracking stage, t >= 0.00 s"."""
    run = synthetic(("x", "y"))  # ||e|| = 1.4e-3 > 1e-3 throughout
    window = stage_window([run])
    assert window.kind == "whole"
    title = tracking_error_figure([run], window).get_suptitle()
    assert "whole run" in title and "no tracking stage" in title
    assert "in the tracking stage" not in title
    staged = replace(run, tracking_start_s=0.5)
    assert (
        "in the tracking stage, t \u2265 0.50 s"
        in tracking_error_figure([staged], stage_window([staged])).get_suptitle()
    )


def test_divergence_marker_is_not_cut_at_the_right_edge():
    """A run diverging at the window's end: the x-axis reaches beyond its last sample and
    the marker is not clipped; its label stays inside the panel."""
    run = replace(synthetic(("x", "y")), status="diverged", diverged_at=1.0)
    fig = tracking_error_figure([run], stage_window([run]))
    ax = fig.axes[0]
    (mark,) = [ln for ln in ax.get_lines() if ln.get_gid() == "s/diverged"]
    assert ax.get_xlim()[1] > mark.get_xdata()[0] == 1.0
    assert mark.get_clip_on() is False
    (label,) = _annotations(ax)
    assert _inside_axes_horizontally(fig, ax, label)


def test_one_sample_diverged_run_has_a_sensible_time_axis():
    """A run that diverged at its first sample: Figs. 6/7 span its requested duration (not
    0..1e-6 s) and the divergence label stays inside the panel, right of the marker."""
    one = synthetic(("x", "y"))
    one = replace(
        one,
        t=one.t[:1],
        wheel_speed_norm=one.wheel_speed_norm[:1],
        manipulability=one.manipulability[:1],
        error=one.error[:1],
        reference=one.reference[:1],
        platform_xy=one.platform_xy[:1],
        status="diverged",
        diverged_at=0.0,
        duration=30.0,
    )
    for fig in (
        tracking_error_figure([one], stage_window([one])),
        wheel_speed_figure([one]),
    ):
        ax = fig.axes[0]
        low, high = ax.get_xlim()
        assert low == 0.0 and high >= 30.0
        (label,) = _annotations(ax)
        assert _inside_axes_horizontally(fig, ax, label)


def test_later_runs_are_dashed_so_coinciding_errors_both_show():
    """Two runs whose errors coincide (a pose task's rows): the first solid and wider, the
    second dashed on top, so the first (Eq. (13), red) is not hidden."""
    a = replace(synthetic(("x", "y", "z", "rx", "ry", "rz"), "eq13"), label="a")
    b = replace(synthetic(("x", "y", "z", "rx", "ry", "rz"), "eq20"), label="b")
    fig = tracking_error_figure([a, b], stage_window([a, b]), log=True)
    for i in range(1, 7):
        (first,) = lines(fig, f"a/E{i}")
        (second,) = lines(fig, f"b/E{i}")
        np.testing.assert_array_equal(first.get_ydata(), second.get_ydata())
        assert first.get_linestyle() == "-" and second.get_linestyle() != "-"
        assert first.get_linewidth() > second.get_linewidth()
        assert first.get_color() == GENERATOR_COLORS["eq13"]
