"""The paper's figures as matplotlib figures (no pyplot, no global state).

- :func:`wheel_speed_figure`: Figs. 2/3, ``||(phi_1', phi_2')||`` [rad/s] against time,
  one panel per run.
- :func:`manipulability_figure`: Figs. 4/5, the arm's manipulability ``v(q)``.
- :func:`tracking_error_figure`: Figs. 6/7, the tracking-error components ``E_i`` in the
  tracking stage, one panel per component with every run on it (``log=True``: ``|E_i|``
  on a log axis, since the generators differ by orders of magnitude).
- :func:`plane_figure`: the platform path, the reference path and the end-effector
  trace in the plane, one panel per run.
- :func:`joint_range_figure`: joint positions normalised to their ranges (0 and 1 are
  the limits), one panel per run; drawn when joint limits are on (``joint_ranges``).
- :func:`mmplan.figures.clearance.clearance_figure`: the closest collision pairs over
  time; drawn when some run has the collision limit on (``clearance``).

Every drawn series is a ``Line2D`` whose ``gid`` is ``"<run label>/<series>"`` (for
example ``paper_eq20/wheel_speed_norm``, ``paper_eq13/E1``), so its data can be read back
and checked. A run's own tracking-stage start is a dashed vertical line; the time before
it is shaded. A run that diverged is drawn up to its last sample, which is marked with
an ``x`` (gid ``<label>/diverged``) and annotated with the time of the divergence.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..comparison import StageWindow, in_window
from ..series import RunSeries
from .clearance import CLEARANCE_FIGURE, clearance_figure
from .style import (
    DIVERGED_COLOR,
    DPI,
    REFERENCE_COLOR,
    STAGE_SHADE,
    generator_title,
    length_unit,
    run_colors,
)

PAPER_FIGURE_NUMBERS = {
    "wheel_speed": {"eq13": 2, "eq20": 3},
    "manipulability": {"eq13": 4, "eq20": 5},
}
POSITION_COMPONENTS = ("x", "y", "z")
#: Smallest time span [s] of the x-axis of Figs. 6/7.
MIN_TIME_SPAN = 1e-3

#: Line styles of the runs after the first on Figs. 6/7 (the first is solid).
LATER_RUN_DASHES = ((0, (4, 3)), (0, (1.5, 2.5)), (0, (6, 2, 1, 2)))
FIGURE_NAMES = ("wheel_speed", "manipulability", "tracking_error", "tracking_error_log", "plane")
#: Name of :func:`joint_range_figure`, drawn after FIGURE_NAMES when some run has limits.
LIMITS_FIGURE = "joint_ranges"


def build_figures(runs: Sequence[RunSeries], window: StageWindow) -> dict[str, Figure]:
    """The figures of :data:`FIGURE_NAMES` for ``runs``, keyed by name (the plane view
    only when ``x`` and ``y`` are task components of every run)."""
    if not runs:
        raise ValueError("build_figures needs at least one run")
    components = {r.component_names for r in runs}
    if len(components) != 1:
        raise ValueError(f"runs of different task components cannot share figures: {components}")
    figures = {
        "wheel_speed": wheel_speed_figure(runs),
        "manipulability": manipulability_figure(runs),
        "tracking_error": tracking_error_figure(runs, window, log=False),
        "tracking_error_log": tracking_error_figure(runs, window, log=True),
    }
    if {"x", "y"} <= set(runs[0].component_names):
        figures["plane"] = plane_figure(runs)
    if any(r.joint_range_names for r in runs):
        figures[LIMITS_FIGURE] = joint_range_figure(runs)
    if any(r.clearance is not None for r in runs):
        figures[CLEARANCE_FIGURE] = clearance_figure(runs)
    return figures


def joint_range_figure(runs: Sequence[RunSeries]) -> Figure:
    """Joint positions normalised to their ranges, ``(q - lower) / (upper - lower)``
    (unitless; 0 and 1 are the limits, dashed), against time [s], one panel per run;
    the line of joint ``j`` has gid ``<label>/range/<j>``."""
    fig = Figure(figsize=(8.0, 0.6 + 2.8 * max(len(runs), 1)), dpi=DPI, layout="constrained")
    axes = fig.subplots(len(runs), 1, sharex=True, squeeze=False)[:, 0]
    t_end = max(r.duration for r in runs)
    for ax, run in zip(axes, runs, strict=True):
        ax.axhline(0.0, color=DIVERGED_COLOR, lw=0.9, ls="--")
        ax.axhline(1.0, color=DIVERGED_COLOR, lw=0.9, ls="--")
        if run.joint_positions is None or not run.joint_range_names:
            ax.text(0.5, 0.5, "joint limits off", transform=ax.transAxes, ha="center")
        else:
            for j, name in enumerate(run.joint_range_names):
                ax.plot(
                    run.t,
                    run.joint_positions[:, j],
                    lw=1.1,
                    label=name,
                    gid=f"{run.label}/range/{name}",
                )
            ax.legend(loc="upper right", fontsize=7, ncol=4, framealpha=0.9)
        ax.set_title(f"joint positions in their ranges, {run_title(run)}", fontsize=10, loc="left")
        ax.set_ylabel("(q - lower) / (upper - lower)")
        ax.set_xlim(0.0, t_end)
        ax.set_ylim(-0.05, 1.35)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    return fig


def component_unit(name: str) -> str:
    """``m`` for a position component (x, y, z), ``rad`` for an orientation one."""
    return "m" if name in POSITION_COMPONENTS else "rad"


def run_title(run: RunSeries) -> str:
    """``Eq. (20) vibration reduction (paper_eq20)``, plus the divergence if any."""
    title = f"{generator_title(run.generator)} ({run.label})"
    if run.stopped_early:
        when = f" at t = {run.diverged_at:.2f} s" if run.diverged_at is not None else ""
        title += f": {run.status}{when}"
    return title


def wheel_speed_figure(runs: Sequence[RunSeries]) -> Figure:
    """Figs. 2/3: wheel-speed norm [rad/s] against time [s], one panel per run."""
    return _time_panels(
        runs,
        "wheel_speed",
        "wheel_speed_norm",
        lambda r: r.wheel_speed_norm,
        "wheel-speed norm \u2016(\u03c6\u2081', \u03c6\u2082')\u2016 [rad/s]",
        "wheel-speed norm",
    )


def manipulability_figure(runs: Sequence[RunSeries]) -> Figure:
    """Figs. 4/5: the arm's manipulability ``v(q) = sqrt(det(Jr Jr^T))`` against time
    [m^k], ``k`` the number of position rows of the task (orientation rows are unitless)."""
    unit = length_unit(sum(c in POSITION_COMPONENTS for c in runs[0].component_names))
    return _time_panels(
        runs,
        "manipulability",
        "manipulability",
        lambda r: r.manipulability,
        f"manipulability v(q) [{unit}]",
        "arm manipulability",
    )


def _time_panels(runs, kind, key, values, ylabel, what) -> Figure:
    colors = run_colors([r.generator for r in runs])
    fig = Figure(figsize=(8.0, 0.6 + 2.5 * max(len(runs), 1)), dpi=DPI, layout="constrained")
    axes = fig.subplots(len(runs), 1, sharex=True, squeeze=False)[:, 0]
    t_end = max(r.duration for r in runs)
    for ax, run, color in zip(axes, runs, colors, strict=True):
        y = values(run)
        ax.plot(
            run.t,
            y,
            color=color,
            lw=1.3,
            gid=f"{run.label}/{key}",
            label=generator_title(run.generator),
        )
        _mark_stage(ax, run, color)
        _mark_divergence(ax, run, run.t, y, (0.0, t_end))
        if not len(run.t):
            ax.text(
                0.5,
                0.5,
                f"no samples: the run stopped ({run.status}) at its start",
                transform=ax.transAxes,
                ha="center",
                va="center",
                color=DIVERGED_COLOR,
            )
        number = PAPER_FIGURE_NUMBERS[kind].get(run.generator)
        prefix = f"Fig. {number}: " if number else ""
        ax.set_title(f"{prefix}{what}, {run_title(run)}", fontsize=10, loc="left")
        ax.set_ylabel(ylabel)
        ax.set_xlim(0.0, t_end)
        _headroom(ax, y)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8, ncol=2, framealpha=0.9)
    axes[-1].set_xlabel("time t [s]")
    return fig


def tracking_error_figure(
    runs: Sequence[RunSeries], window: StageWindow, log: bool = False
) -> Figure:
    """Figs. 6/7: tracking-error components ``E_i = f_i(q) - d_i(t)`` [m] over the
    comparison window, one panel per component, every run on each panel.

    With ``log=True`` the panels show ``|E_i|`` on a logarithmic axis (exact zeros are
    not drawable there and are left out by matplotlib).
    """
    colors = run_colors([r.generator for r in runs])
    components = runs[0].component_names
    xlim = _window_limits(runs, window)
    fig = Figure(figsize=(8.0, 0.8 + 2.6 * len(components)), dpi=DPI, layout="constrained")
    axes = fig.subplots(len(components), 1, sharex=True, squeeze=False)[:, 0]
    for i, (ax, name) in enumerate(zip(axes, components, strict=True)):
        for k, (run, color) in enumerate(zip(runs, colors, strict=True)):
            mask = in_window(run, window)
            t, e = run.t[mask], run.error[mask, i]
            y = np.abs(e) if log else e
            ax.plot(
                t,
                y,
                color=color,
                # later runs dashed on top: where two runs' errors coincide (a pose
                # task's orientation rows), both stay visible
                lw=1.8 if k == 0 else 1.1,
                ls="-" if k == 0 else LATER_RUN_DASHES[(k - 1) % len(LATER_RUN_DASHES)],
                gid=f"{run.label}/E{i + 1}",
                label=f"{generator_title(run.generator)} ({run.label})",
            )
            if run.tracking_start_s is not None and run.tracking_start_s > window.start_s:
                ax.axvline(
                    run.tracking_start_s,
                    color=color,
                    ls="--",
                    lw=0.9,
                    gid=f"{run.label}/tracking_start",
                    label=f"{run.label}: tracking stage from {run.tracking_start_s:.2f} s",
                )
            if t.size:
                _mark_divergence(ax, run, t, y, xlim)
        if log:
            ax.set_yscale("log")
            ax.set_ylabel(f"|E{i + 1}| ({name} error) [{component_unit(name)}]")
        else:
            ax.axhline(0.0, color=REFERENCE_COLOR, lw=0.6)
            ax.set_ylabel(f"E{i + 1} ({name} error) [{component_unit(name)}]")
        ax.set_xlim(*xlim)
        ax.grid(True, alpha=0.3, which="both" if log else "major")
        # a divergence marker sits at a run's last sample, often the upper right corner
        stopped = any(r.stopped_early and in_window(r, window).any() for r in runs)
        ax.legend(loc="best" if stopped else "upper right", fontsize=8)
    scale = ", log scale" if log else ""
    fig.suptitle(f"Figs. 6/7: tracking error {window.title()}{scale}", fontsize=11)
    axes[-1].set_xlabel("time t [s]")
    return fig


def _window_limits(runs: Sequence[RunSeries], window: StageWindow) -> tuple[float, float]:
    """x-axis limits [s] of Figs. 6/7: the window, at least :data:`MIN_TIME_SPAN` wide
    (up to the longest requested duration when the window is a single instant, e.g. a
    run that diverged at its first sample), with a margin on the right when a run
    stopped early so its divergence marker is not cut by the edge."""
    start, end = window.start_s, window.end_s
    if end - start < MIN_TIME_SPAN:
        end = max(start + MIN_TIME_SPAN, max(r.duration for r in runs))
    if any(r.stopped_early for r in runs):
        end += 0.03 * (end - start)
    return float(start), float(end)


def plane_figure(runs: Sequence[RunSeries]) -> Figure:
    """The plane view [m]: reference path ``d(t)``, end-effector trace ``f(q) = d + e``
    and platform path ``(x_c, y_c)``, one panel per run with common axis limits (the
    task's ``x`` and ``y`` components; a 3-D task is seen from above)."""
    colors = run_colors([r.generator for r in runs])
    n = len(runs)
    (x0, x1), (y0, y1) = _common_limits(runs)
    width = min(4.6 * n, 14.0)
    panel = (width - 0.8) / n - 0.3  # inches of one panel's plotting area
    height = panel * (y1 - y0) / (x1 - x0) + 1.1
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    axes = fig.subplots(1, n, sharex=True, sharey=True, squeeze=False)[0]
    axes[0].set_xlim(x0, x1)
    axes[0].set_ylim(y0, y1)
    for ax, run, color in zip(axes, runs, colors, strict=True):
        xy = _plane_columns(run)
        ee, ref, base = run.end_effector[:, xy], run.reference[:, xy], run.platform_xy
        ax.plot(
            ref[:, 0],
            ref[:, 1],
            color=REFERENCE_COLOR,
            lw=4.0,
            alpha=0.35,
            solid_capstyle="round",
            gid=f"{run.label}/reference",
            label="reference d(t)",
        )
        ax.plot(
            base[:, 0],
            base[:, 1],
            color=color,
            lw=2.2,
            alpha=0.35,
            gid=f"{run.label}/platform_path",
            label="platform (x_c, y_c)",
        )
        ax.plot(
            ee[:, 0],
            ee[:, 1],
            color=color,
            lw=0.9,
            zorder=3,
            gid=f"{run.label}/end_effector",
            label="end-effector f(q)",
        )
        if len(run.t):
            ax.plot(*base[0, :2], "s", color=color, ms=6, mfc="white", label="start")
            ax.plot(*ee[0, :2], "s", color=color, ms=5, mfc="white")
            ax.plot(*base[-1, :2], "o", color=color, ms=6, label="end")
            ax.plot(*ee[-1, :2], "o", color=color, ms=4)
        if run.stopped_early and len(run.t):
            ax.plot(
                *ee[-1, :2],
                "x",
                color=DIVERGED_COLOR,
                ms=11,
                mew=2.5,
                gid=f"{run.label}/diverged",
                label=run.status,
            )
        ax.set_title(run_title(run), fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=7)
    axes[0].set_ylabel("y [m]")
    fig.suptitle("Plane view: platform path, reference path and end-effector trace", fontsize=11)
    return fig


def _plane_columns(run: RunSeries) -> list[int]:
    """Columns of the task components ``x`` and ``y``."""
    return [run.component_names.index("x"), run.component_names.index("y")]


def _common_limits(
    runs: Sequence[RunSeries], margin: float = 0.08
) -> tuple[tuple[float, float], tuple[float, float]]:
    """(x, y) limits [m] holding every run's reference, end-effector and platform path,
    the shorter side widened to an aspect ratio between 0.6 and 1.4."""
    points = np.concatenate(
        [
            np.concatenate(
                [
                    r.reference[:, _plane_columns(r)],
                    r.end_effector[:, _plane_columns(r)],
                    r.platform_xy,
                ]
            )
            for r in runs
        ]
    )
    if not len(points):  # every run stopped before its first sample
        return (0.0, 1.0), (0.0, 1.0)
    low, high = points.min(axis=0), points.max(axis=0)
    pad = margin * max(float(np.max(high - low)), 1e-3)
    low, high = low - pad, high + pad
    # widen the shorter side so the panel's height / width stays in [0.6, 1.4]
    span = high - low
    aspect = span[1] / span[0]
    if aspect < 0.6:
        grow = 0.5 * (0.6 * span[0] - span[1])
        low[1], high[1] = low[1] - grow, high[1] + grow
    elif aspect > 1.4:
        grow = 0.5 * (span[1] / 1.4 - span[0])
        low[0], high[0] = low[0] - grow, high[0] + grow
    return (float(low[0]), float(high[0])), (float(low[1]), float(high[1]))


def _mark_stage(ax: Axes, run: RunSeries, color: str) -> None:
    """Shade stage 1 and draw the tracking-stage start (in the legend), or say in the
    legend that the run has none."""
    if run.tracking_start_s is not None:
        ax.axvspan(0.0, run.tracking_start_s, color=STAGE_SHADE, zorder=0)
        ax.axvline(
            run.tracking_start_s,
            color=color,
            ls="--",
            lw=0.9,
            gid=f"{run.label}/tracking_start",
            label=f"tracking stage from {run.tracking_start_s:.2f} s",
        )
    else:
        ax.plot(
            [],
            [],
            " ",
            label=f"no tracking stage (‖e‖ never stays below {run.tracking_threshold:g} m)",
        )


def _headroom(ax: Axes, y: np.ndarray, fraction: float = 0.3) -> None:
    """Room above the data for a one-row legend."""
    finite = y[np.isfinite(y)]
    if not finite.size:
        return
    low, high = float(min(finite.min(), 0.0)), float(finite.max())
    span = high - low if high > low else 1.0
    ax.set_ylim(low - 0.04 * span, high + fraction * span)


def _mark_divergence(
    ax: Axes, run: RunSeries, t: np.ndarray, y: np.ndarray, xlim: tuple[float, float]
) -> None:
    """An ``x`` on the last sample of a run that stopped early, with its time; the label
    goes below the marker, to its left in the right half of ``xlim`` [s], else to its
    right (so it stays inside the panel), and the marker is not clipped at the edge."""
    if not run.stopped_early or not len(t):
        return
    ax.plot(
        t[-1],
        y[-1],
        "x",
        color=DIVERGED_COLOR,
        ms=11,
        mew=2.5,
        gid=f"{run.label}/diverged",
        clip_on=False,
    )
    when = run.diverged_at if run.diverged_at is not None else float(t[-1])
    left = float(t[-1]) > 0.5 * (xlim[0] + xlim[1])
    ax.annotate(
        f"{run.status} at t = {when:.2f} s",
        (t[-1], y[-1]),
        # below the marker: a diverging series ends at its largest value, at the top
        xytext=(-8, -10) if left else (8, -10),
        textcoords="offset points",
        ha="right" if left else "left",
        va="top",
        fontsize=8,
        color=DIVERGED_COLOR,
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.8},
    )
