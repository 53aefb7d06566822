"""The paper's figures (Figs. 2-7 and the plane view), drawn with matplotlib's Agg
renderer from a run's series; see :mod:`.builders` for what each figure shows."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..comparison import stage_window
from ..result import Result
from ..series import RunSeries
from .builders import (
    FIGURE_NAMES,
    LIMITS_FIGURE,
    build_figures,
    joint_range_figure,
    manipulability_figure,
    plane_figure,
    tracking_error_figure,
    wheel_speed_figure,
)
from .clearance import CLEARANCE_FIGURE, clearance_figure
from .export import FORMATS, render, save_figures

if TYPE_CHECKING:
    from ..config import TaskFile


def write_run_figures(
    out_dir: str | Path,
    result: Result,
    summary: dict[str, Any],
    config: TaskFile,
    formats: tuple[str, ...] = ("png",),
) -> list[Path]:
    """The single-run figures of ``mmplan run`` in ``<out_dir>/figures/``; returns paths.

    The tracking-error figures cover the run's own tracking stage (see
    :func:`mmplan.comparison.stage_window`)."""
    series = RunSeries.from_result(result, summary, config)
    figures = build_figures([series], stage_window([series]))
    written = save_figures(figures, Path(out_dir) / "figures", formats)
    return [path for paths in written.values() for path in paths.values()]


__all__ = [
    "CLEARANCE_FIGURE",
    "FIGURE_NAMES",
    "FORMATS",
    "LIMITS_FIGURE",
    "RunSeries",
    "build_figures",
    "clearance_figure",
    "joint_range_figure",
    "manipulability_figure",
    "plane_figure",
    "render",
    "save_figures",
    "tracking_error_figure",
    "wheel_speed_figure",
    "write_run_figures",
]
