"""``mmplan run CONFIG [--out DIR]``: plan a task file, write trajectory and summary.

The output folder is built all-or-nothing (:func:`mmplan.output.output_folder`): an
interrupted, failed or concurrent run leaves ``DIR`` as it was."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..config import dump_resolved
from ..output import output_folder
from ..progress import ProgressBar
from ..result import STATUS_OK
from ..run_folder import COLLISION, RUN_FILES, plan_and_summarize, write_run
from ..viewer import ViewRun, add_view_arguments, view_runs, write_animation_file
from ..viewer.cli import check_view_server
from .common import (
    EXIT_DIVERGED,
    EXIT_OK,
    check_out_dir,
    default_out_dir,
    load_planner,
    print_summary,
    view_obstacles,
)


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser("run", help="plan a task file and write its trajectory and summary")
    parser.add_argument("config", type=Path, help="YAML task file")
    parser.add_argument(
        "--out", type=Path, default=None, help="output folder (default: out/<task name>)"
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    parser.add_argument(
        "--no-figures",
        action="store_true",
        help="do not write figures/*.png (the paper's Figs. 2-7, plane view)",
    )
    add_view_arguments(parser)
    return parser


def run(args: argparse.Namespace) -> int:
    loaded, planner = load_planner(args.config)
    out = check_out_dir(args.out or default_out_dir(args.config, loaded.config.name))
    check_view_server(args)
    with output_folder(out, inputs=[args.config]) as folder:
        with ProgressBar(str(args.config), enabled=not args.quiet) as bar:
            result, summary = plan_and_summarize(loaded, planner, progress=bar)
        write_run(folder, result, summary, dump_resolved(loaded))
        if not args.no_figures:
            from ..figures import write_run_figures

            write_run_figures(folder, result, summary, loaded.config)
        name = loaded.config.name or args.config.stem
        view = [ViewRun.from_planner(name, planner, result, **view_obstacles(loaded))]
        title = f"mmplan: {args.config}"
        animation, scene = write_animation_file(folder, view, args, title, shown_dir=out)
    if not args.quiet:
        print_summary(summary)
        figures = "" if args.no_figures else ", figures/*.png"
        animation_note = ", animation.html" if animation else ""
        files = RUN_FILES + ((COLLISION,) if result.collision is not None else ())
        print(f"wrote {out}/{', '.join(files)}{figures}{animation_note}")
    if result.status != STATUS_OK:
        print(
            f"error: {args.config}: {result.message}; {len(result.t)} sample(s) kept in {out}",
            file=sys.stderr,
        )
        view_runs(view, args, scene)
        return EXIT_DIVERGED
    view_runs(view, args, scene)
    return EXIT_OK
