"""Figures of a sweep: every metric against every swept parameter.

One figure per swept parameter (``sweep_<key>``), one panel per metric column of the
results table (:func:`metric_columns`). Each point with a value is a dot (runs that
diverged or hit a singularity an orange ``x``: their metrics cover the samples before
it). In a grid sweep over several keys, each combination of the other keys is a line
when there are at most :data:`MAX_LINES` of them, else the median of the ``ok`` runs at
each value.
A numeric parameter spanning more than :data:`LOG_RATIO` is drawn on a log axis; a text
one (``generator.type``) as categories. Rows with status ``failed`` have no metrics.

Every panel's dots are a collection with ``gid`` ``"<metric>/points"`` (its offsets are
the plotted ``(parameter, metric)`` pairs), so a test can read the data back.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

from matplotlib.figure import Figure

from ..figures.style import DIVERGED_COLOR, DPI
from .table import LEAD_COLUMNS, STATUS_COLUMNS

#: summary.json entries that restate the task file's settings, not outcomes.
SETTINGS = ("dt", "duration", "tracking_threshold", "stopped_wheel_speed")
#: Metrics of the run's cost rather than its motion: drawn after the others.
COST_METRICS = (
    "simulated_time_s",
    "steps",
    "samples",
    "evaluations",
    "wall_time_s",
    "us_per_step",
    "real_time_factor",
)
MAX_LINES = 6
LOG_RATIO = 20.0
PANEL_COLUMNS = 4
LEGEND_COLUMNS = 5
#: Colours of the lines of the other keys' combinations (not the dots' blue nor the
#: diverged runs' orange).
LINE_COLORS = ("#2e8b57", "#8e44ad", "#17a2b8", "#7f8c8d", "#e84393", "#8c564b")
POINT_COLOR = "#1f5fa8"


def metric_columns(rows: Sequence[Mapping[str, Any]], params: Sequence[str]) -> list[str]:
    """Numeric columns that are metrics (not the point, key, parameters, status or a
    setting) and have at least one value, in table order (the run's cost last)."""
    skip = {*LEAD_COLUMNS, *STATUS_COLUMNS, *params, *SETTINGS}
    names: dict[str, None] = {}
    for row in rows:
        for key in row:
            names.setdefault(key)
    out = []
    for name in names:
        if name in skip:
            continue
        values = [row.get(name) for row in rows if row.get(name) is not None]
        if values and all(_is_number(v) for v in values):
            out.append(name)
    return sorted(out, key=lambda name: name in COST_METRICS)


def figure_name(param: str) -> str:
    """``sweep_generator_gamma`` for ``generator.gamma`` (a file-name-safe stem)."""
    return "sweep_" + re.sub(r"[^A-Za-z0-9_-]", "_", param)


def build_sweep_figures(
    rows: Sequence[Mapping[str, Any]], params: Sequence[str], grid: bool = True
) -> dict[str, Figure]:
    """``{figure_name(param): Figure}`` for each swept parameter that takes more than one
    value (a key set to one value, ``--set simulation.duration=5``, is a column of the
    table but nothing to draw against)."""
    metrics = metric_columns(rows, params)
    varied = [p for p in params if len({repr(row.get(p)) for row in rows}) > 1]
    return {figure_name(p): param_figure(rows, varied, p, metrics, grid) for p in varied}


def param_figure(
    rows: Sequence[Mapping[str, Any]],
    params: Sequence[str],
    param: str,
    metrics: Sequence[str],
    grid: bool,
) -> Figure:
    """Every metric against ``param`` (one panel each)."""
    ncols = max(1, min(PANEL_COLUMNS, len(metrics)))
    nrows = max(1, math.ceil(len(metrics) / ncols))
    width, height = 3.4 * ncols, 2.5 * nrows + 1.2
    fig = Figure(figsize=(width, height), dpi=DPI)  # fixed margins, set below
    axes = fig.subplots(nrows, ncols, squeeze=False)
    xs, ticks = _positions([row.get(param) for row in rows])
    others = [p for p in params if p != param]
    groups = _groups(rows, others) if grid and others else {}
    log_x = ticks is None and _log_scale([x for x in xs if x is not None])
    for i, metric in enumerate(metrics):
        ax = axes[i // ncols][i % ncols]
        _panel(ax, rows, xs, metric, groups, others)
        ax.set_title(metric, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
        if log_x:
            ax.set_xscale("log")
        if ticks is not None:
            ax.set_xticks(range(len(ticks)), [str(t) for t in ticks])
        if i // ncols == nrows - 1 or i + ncols >= len(metrics):
            ax.set_xlabel(param, fontsize=8)
    for j in range(len(metrics), nrows * ncols):
        axes[j // ncols][j % ncols].set_visible(False)
    if not metrics:
        axes[0][0].set_visible(True)
        axes[0][0].text(0.5, 0.5, "no point has metrics", ha="center", va="center")
    title = f"sweep: every metric against {param} ({len(rows)} points)"
    if groups and len(groups) > MAX_LINES:
        title += f"; line: median of the ok runs over the other {len(groups)} combinations"
    fig.suptitle(title, fontsize=10)
    found: dict[str, Any] = {}
    for ax in axes.flat:  # a line may be missing from a panel (no value there)
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            found.setdefault(label, handle)
    order = ["ok", "diverged / singular", *groups, "median of ok runs"]
    labels = [label for label in order if label in found]
    handles = [found[label] for label in labels]
    legend_rows = math.ceil(len(labels) / LEGEND_COLUMNS)
    if handles:
        fig.legend(
            handles, labels, loc="lower center", ncols=min(LEGEND_COLUMNS, len(labels)), fontsize=7
        )
    fig.subplots_adjust(  # a layout engine would cost more than the drawing
        left=0.55 / width,
        right=1 - 0.15 / width,
        top=1 - 0.75 / height,
        bottom=(0.6 + 0.2 * legend_rows) / height,
        hspace=0.55,
        wspace=0.3,
    )
    return fig


def _panel(ax, rows, xs, metric, groups, others) -> None:
    drawn = [
        (x, row[metric], row.get("status") == "ok")
        for x, row in zip(xs, rows, strict=True)
        if _plottable(x, row, metric)
    ]
    good = [(x, y) for x, y, fine in drawn if fine]
    bad = [(x, y) for x, y, fine in drawn if not fine]
    scatter = ax.scatter(
        [p[0] for p in good], [p[1] for p in good], s=10, color=POINT_COLOR, zorder=3, label="ok"
    )
    scatter.set_gid(f"{metric}/points")
    if bad:
        ax.scatter(
            [p[0] for p in bad],
            [p[1] for p in bad],
            s=22,
            marker="x",
            color=DIVERGED_COLOR,
            zorder=4,
            label="diverged / singular",
        ).set_gid(f"{metric}/diverged")
    if not groups:
        return
    if len(groups) <= MAX_LINES:
        for color, (label, members) in zip(LINE_COLORS, groups.items(), strict=False):
            line = sorted(
                (xs[i], rows[i][metric]) for i in members if _plottable(xs[i], rows[i], metric)
            )
            if line:
                ax.plot(*zip(*line, strict=True), color=color, lw=1, label=label)
        return
    by_x: dict[float, list[float]] = {}
    for x, y in good:
        by_x.setdefault(x, []).append(y)
    medians = sorted((x, _median(v)) for x, v in by_x.items())
    if medians:
        ax.plot(*zip(*medians, strict=True), color="#222222", lw=1, label="median of ok runs")


def _plottable(x: Any, row: Mapping[str, Any], metric: str) -> bool:
    value = row.get(metric)
    return (
        x is not None
        and isinstance(value, (int, float))
        and _is_number(value)
        and math.isfinite(value)
    )


def _positions(values: Sequence[Any]) -> tuple[list[Any], list[Any] | None]:
    """x positions of a parameter's values: the numbers themselves, or category indices
    (first-seen order) with their tick labels for anything else."""
    if all(_is_number(v) for v in values if v is not None):
        return [None if v is None else float(v) for v in values], None
    cats = list(dict.fromkeys(str(v) for v in values))
    return [cats.index(str(v)) for v in values], cats


def _groups(rows: Sequence[Mapping[str, Any]], others: Sequence[str]) -> dict[str, list[int]]:
    groups: dict[str, list[int]] = {}
    for i, row in enumerate(rows):
        label = ", ".join(f"{k}={_short(row.get(k))}" for k in others)
        groups.setdefault(label, []).append(i)
    return groups


def _short(value: Any) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _log_scale(xs: Sequence[float]) -> bool:
    return bool(xs) and min(xs) > 0 and max(xs) / min(xs) > LOG_RATIO


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _median(values: Sequence[float]) -> float:
    ordered = sorted(values)
    mid = len(ordered) // 2
    return ordered[mid] if len(ordered) % 2 else 0.5 * (ordered[mid - 1] + ordered[mid])
