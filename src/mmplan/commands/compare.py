"""``mmplan compare CONFIG [CONFIG ...] [--out DIR]``: run task files side by side.

Writes, in DIR: one folder per run with the ``trajectory.csv``, ``summary.json``,
``config.resolved.yaml`` and ``animation.html`` (unless ``--no-animation``) that
``mmplan run`` writes; ``figures/*.png`` and ``*.svg`` (the
paper's Figs. 2-7 and the plane view, every run on them); ``report.html`` (self-contained);
and ``compare.json``, the list of runs that ``mmplan plot DIR`` redraws from.

:func:`run_configs` does the planning and returns the runs, so other front ends (a
viewer) can be handed the same list; :func:`write_comparison` writes the files.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from .. import __version__
from ..config import LoadedTaskFile, dump_resolved
from ..exceptions import MmplanError
from ..output import output_folder, write_atomic, write_run
from ..progress import ProgressBar
from ..result import STATUS_OK, Result, summarize
from ..viewer import ViewRun, add_view_arguments, view_runs, write_animation_file
from ..viewer.cli import check_view_server
from .common import EXIT_DIVERGED, EXIT_OK, check_out_dir, format_value, load_planner

if TYPE_CHECKING:
    from ..planner import Planner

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


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "compare",
        help="run task files side by side; write figures and report.html",
        description="Plan each task file (e.g. the same task with Eq. (13) and Eq. (20)) and "
        "write per-run files, the paper's figures and a self-contained report.html.",
    )
    parser.add_argument("configs", type=Path, nargs="+", metavar="CONFIG", help="YAML task files")
    parser.add_argument(
        "--out", type=Path, default=None, help="output folder (default: out/compare)"
    )
    parser.add_argument(
        "--stage-start",
        type=float,
        default=None,
        metavar="SECONDS",
        help="start [s] of the common tracking-stage window of Figs. 6/7 and "
        "the stage metrics (default: the earliest tracking-stage start)",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    add_view_arguments(parser)
    return parser


def run(args: argparse.Namespace) -> int:
    out = check_out_dir(args.out or Path("out") / "compare")
    if args.stage_start is not None and args.stage_start < 0:
        raise MmplanError(f"--stage-start must be >= 0 s, got {args.stage_start:g}")
    with output_folder(out, inputs=args.configs) as folder:  # all-or-nothing: see mmplan.output
        started = time.perf_counter()
        runs = run_configs(
            args.configs,
            show_progress=not args.quiet,
            stage_start=args.stage_start,
            before_planning=lambda: check_view_server(args),
        )
        runs_s = time.perf_counter() - started
        paths = write_comparison(folder, runs, stage_start=args.stage_start, runs_s=runs_s)
        views = [ViewRun.from_planner(r.label, r.planner, r.result) for r in runs]
        animations = []
        for r, view in zip(runs, views, strict=True):
            title = f"mmplan: {r.loaded.path}"
            animations.append(write_animation_file(folder / r.label, [view], args, title)[0])
    paths["report"] = out / REPORT
    if not args.quiet:
        print_comparison(runs)
        note = ", animation.html in each run folder" if any(animations) else ""
        runs_text = plural(len(runs), "run")
        print(f"wrote {paths['report']} ({runs_text}, figures in {out / FIGURES}{note})")
    failed = [r for r in runs if r.result.status != STATUS_OK]
    for r in failed:
        print(
            f"error: {r.loaded.path}: {r.result.message}; {len(r.result.t)} samples kept in "
            f"{out / r.label}",
            file=sys.stderr,
        )
    view_runs(views, args)
    return EXIT_DIVERGED if failed else EXIT_OK


def plural(count: int, noun: str) -> str:
    """``1 run``, ``2 runs``."""
    return f"{count} {noun}{'' if count == 1 else 's'}"


def run_configs(
    configs: Sequence[Path],
    show_progress: bool = True,
    stage_start: float | None = None,
    before_planning: Callable[[], None] | None = None,
) -> list[ComparedRun]:
    """Validate every task file first (a bad one fails before anything runs), then plan
    each in turn; returns the runs in the order given, with unique labels (the task
    file's ``name``, else its stem; ``-2``, ``-3`` ... appended to repeats).

    A ``stage_start`` (``--stage-start``, s) is checked against the configs' durations
    (:func:`check_stage_start`) and ``before_planning`` (the view server check) called
    before the first run, so neither fails after hours of planning."""
    built = [load_planner(Path(c)) for c in configs]
    check_same_components(
        [str(c) for c in configs], [tuple(planner.task.component_names) for _, planner in built]
    )
    check_stage_start(stage_start, max(planner.duration for _, planner in built))
    if before_planning is not None:
        before_planning()
    labels = unique_labels(
        [loaded.config.name or Path(c).stem for (loaded, _), c in zip(built, configs, strict=True)]
    )
    for label, config in zip(labels, configs, strict=True):
        if label.lower() in RESERVED_NAMES:
            raise MmplanError(
                f"{config}: run name '{label}' is the name of compare's own "
                f"{label.lower()}; set another name: in the task file"
            )
    runs = []
    for label, (loaded, planner) in zip(labels, built, strict=True):
        with ProgressBar(label, enabled=show_progress) as bar:
            result = planner.run(progress=bar)
        metrics = loaded.config.metrics
        summary = summarize(result, metrics.tracking_threshold, metrics.stopped_wheel_speed)
        summary["config"] = str(loaded.path)
        summary.update(planner.provenance())
        runs.append(ComparedRun(label, loaded, planner, result, summary))
    return runs


def check_stage_start(stage_start: float | None, end: float) -> None:
    """``--stage-start`` must lie in ``[0, end)``, ``end`` the runs' last time [s] (the
    longest duration before planning, the latest sample after); raises MmplanError with
    the message of :func:`mmplan.comparison.stage_window` otherwise."""
    if stage_start is not None and not 0.0 <= stage_start < end:
        raise MmplanError(
            f"--stage-start {stage_start:g} s is outside the runs' time span [0, {end:g}) s"
        )


def check_same_components(names: Sequence[str], components: Sequence[tuple[str, ...]]) -> None:
    """Runs drawn on one figure must share their task components (Figs. 6/7 overlay
    them); raises MmplanError naming the first run that differs."""
    for name, comps in zip(names[1:], components[1:], strict=True):
        if comps != components[0]:
            raise MmplanError(
                f"{name}: task components {list(comps)} differ from {list(components[0])} of "
                f"{names[0]}; compare runs of the same task"
            )


def unique_labels(names: Sequence[str]) -> list[str]:
    """File-system-safe, unique run labels (characters other than ``A-Za-z0-9._-`` are
    replaced by ``_``)."""
    seen: dict[str, int] = {}
    labels = []
    for name in names:
        base = re.sub(r"[^A-Za-z0-9._-]", "_", name).strip(".") or "run"
        count = seen.get(base, 0) + 1
        seen[base] = count
        labels.append(base if count == 1 else f"{base}-{count}")
    return labels


def write_comparison(
    out: Path,
    runs: Sequence[ComparedRun],
    stage_start: float | None = None,
    runs_s: float | None = None,
) -> dict[str, Any]:
    """Write each run's folder, then the figures, ``report.html`` and ``compare.json``.

    ``stage_start`` is checked against the runs' latest sample first (runs that diverged
    end before their duration), so a window outside them writes nothing."""
    from ..figures import RunSeries
    from ..report import ReportRun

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
    from ..comparison import stage_window
    from ..figures import build_figures, save_figures
    from ..report import ReportTiming, render_report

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


def print_comparison(runs: Sequence[ComparedRun]) -> None:
    """Key metrics side by side on stdout."""
    from .common import SUMMARY_KEYS

    labels = [r.label for r in runs]
    width = max(len(k) for k in SUMMARY_KEYS)
    col = max(12, *(len(label) for label in labels))
    print(f"  {'':<{width}}  " + "  ".join(f"{label:>{col}}" for label in labels))
    for key in SUMMARY_KEYS:
        values = "  ".join(f"{format_value(r.summary.get(key)):>{col}}" for r in runs)
        print(f"  {key:<{width}}  {values}")
