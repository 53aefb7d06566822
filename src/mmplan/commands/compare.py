"""``mmplan compare CONFIG [CONFIG ...] [--out DIR]``: run task files side by side.

Writes, in DIR: one folder per run with the ``trajectory.csv``, ``summary.json``,
``config.resolved.yaml`` and ``animation.html`` (unless ``--no-animation``) that
``mmplan run`` writes; ``figures/*.png`` and ``*.svg`` (the
paper's Figs. 2-7 and the plane view, every run on them); ``report.html`` (self-contained);
and ``compare.json``, the list of runs that ``mmplan plot DIR`` redraws from.

:func:`run_configs` does the planning and returns the runs, so other front ends (a
viewer) can be handed the same list; :func:`mmplan.comparison_folder.write_comparison`
writes the files.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from ..collision.summary import collision_rows
from ..comparison import check_same_components, check_stage_start
from ..comparison_folder import FIGURES, REPORT, RESERVED_NAMES, ComparedRun, write_comparison
from ..exceptions import MmplanError
from ..output import output_folder
from ..progress import ProgressBar
from ..result import STATUS_OK
from ..run_folder import plan_and_summarize
from ..viewer import ViewRun, add_view_arguments, view_runs, write_animation_file
from ..viewer.cli import check_view_server
from .common import (
    EXIT_DIVERGED,
    EXIT_OK,
    SUMMARY_KEYS,
    check_out_dir,
    format_value,
    load_planner,
    plural,
    unique_labels,
    view_obstacles,
)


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
        views = [
            ViewRun.from_planner(r.label, r.planner, r.result, **view_obstacles(r.loaded))
            for r in runs
        ]
        animations = []
        for r, view in zip(runs, views, strict=True):
            title = f"mmplan: {r.loaded.path}"
            written = write_animation_file(
                folder / r.label, [view], args, title, shown_dir=out / r.label
            )
            animations.append(written[0])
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
    (:func:`mmplan.comparison.check_stage_start`) and ``before_planning`` (the view
    server check) called before the first run, so neither fails after hours of planning."""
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
            result, summary = plan_and_summarize(loaded, planner, progress=bar)
        runs.append(ComparedRun(label, loaded, planner, result, summary))
    return runs


def print_comparison(runs: Sequence[ComparedRun]) -> None:
    """Key metrics side by side on stdout."""
    labels = [r.label for r in runs]
    width = max(len(k) for k in SUMMARY_KEYS)
    col = max(12, *(len(label) for label in labels))
    print(f"  {'':<{width}}  " + "  ".join(f"{label:>{col}}" for label in labels))
    for key in SUMMARY_KEYS:
        values = "  ".join(f"{format_value(r.summary.get(key)):>{col}}" for r in runs)
        print(f"  {key:<{width}}  {values}")
    if any((r.summary.get("collision") or {}).get("enabled") for r in runs):
        rows = [collision_rows(r.summary) for r in runs]
        for key in ("collision_min_distance", "collision_binding_time_s"):
            values = "  ".join(f"{format_value(row[key]):>{col}}" for row in rows)
            print(f"  {key:<{width}}  {values}")
