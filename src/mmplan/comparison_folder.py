"""A comparison folder (``mmplan compare``, ``mmplan plot DIR...``): one run folder per
run (:mod:`mmplan.run_folder`), :data:`MANIFEST` (the list of runs that ``mmplan plot``
redraws from), :data:`FIGURES` (the paper's Figs. 2-7 and the plane view, every run on
them, PNG and SVG) and :data:`REPORT` (self-contained HTML)."""

from __future__ import annotations

import json
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from . import __version__
from .comparison import check_same_components, check_stage_start, stage_window
from .config import LoadedTaskFile, dump_resolved
from .output import write_atomic
from .planner import Planner
from .result import Result
from .run_folder import write_run
from .series import RunSeries

MANIFEST = "compare.json"
REPORT = "report.html"
FIGURES = "figures"

#: Names in a comparison folder that are compare's own, so no run may be named so.
RESERVED_NAMES = (MANIFEST, REPORT, FIGURES)
COMPARE_FORMATS = ("png", "svg")


class ComparedRun(NamedTuple):
    """One planned run of a comparison: its task file, planner, result and summary."""

    label: str
    loaded: LoadedTaskFile
    planner: Planner
    result: Result
    summary: dict[str, Any]


def write_comparison(
    out: Path,
    runs: Sequence[ComparedRun],
    stage_start: float | None = None,
    runs_s: float | None = None,
) -> dict[str, Any]:
    """Write each run's folder, then the figures, ``report.html`` and ``compare.json``.

    ``stage_start`` is checked against the runs' latest sample first (runs that diverged
    end before their duration), so a window outside them writes nothing."""
    from .report import ReportRun

    out = Path(out)
    check_stage_start(
        stage_start, max((float(r.result.t[-1]) for r in runs if len(r.result.t)), default=0.0)
    )
    entries = []
    for r in runs:
        text = dump_resolved(r.loaded)
        write_run(out / r.label, r.result, r.summary, text)
        series = RunSeries.from_result(r.result, r.summary, r.loaded.config, r.label)
        entries.append(ReportRun(series, r.summary, text, r.label))
    manifest = {
        "mmplan": __version__,
        "runs": [{"label": r.label, "dir": r.label, "config": str(r.loaded.path)} for r in runs],
        "stage_start": stage_start,
        "runs_wall_time_s": runs_s,
    }
    write_atomic(out / MANIFEST, json.dumps(manifest, indent=2, allow_nan=False) + "\n")
    paths = render_comparison(out, entries, stage_start, runs_s)
    paths["manifest"] = out / MANIFEST
    return paths


def render_comparison(
    out: Path, entries: Sequence[Any], stage_start: float | None = None, runs_s: float | None = None
) -> dict[str, Any]:
    """Figures (PNG + SVG) and ``report.html`` of runs ``entries`` (:class:`ReportRun`);
    shared by ``compare`` and ``plot`` so a redraw reproduces the same figures."""
    from .figures import build_figures, save_figures
    from .report import ReportTiming, render_report

    check_same_components(
        [e.series.label for e in entries], [e.series.component_names for e in entries]
    )
    started = time.perf_counter()
    window = stage_window([e.series for e in entries], stage_start)
    figures = build_figures([e.series for e in entries], window)
    written = save_figures(figures, Path(out) / FIGURES, COMPARE_FORMATS)
    png = {name: paths["png"].read_bytes() for name, paths in written.items()}
    figures_s = time.perf_counter() - started
    title = "mmplan comparison: " + " vs ".join(e.series.label for e in entries)
    html = render_report(entries, window, png, ReportTiming(runs_s, figures_s), title, __version__)
    write_atomic(Path(out) / REPORT, html)
    return {"report": Path(out) / REPORT, "figures": written, "window": window}
