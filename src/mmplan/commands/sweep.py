"""``mmplan sweep TASK --set KEY=VALUES [--set ...] [--random N --seed S] --out DIR``.

Runs the Cartesian product of the ``--set`` values (or ``N`` random points) of a task
file as Dask tasks: on a LocalCluster of this machine's cores by default, on an existing
scheduler with ``--scheduler tcp://HOST:PORT``. Every point is validated as a task file
before anything runs (a bad key or value: exit 2, nothing written).

Writes, in DIR: ``results.parquet`` and ``results.csv`` (one row per point: parameters,
status, error, every summary.json metric), ``journal.jsonl`` (points as they finish: a
sweep run again skips those done), ``sweep.json`` (the definition, for ``mmplan plot
DIR``), ``figures/sweep_<key>.png`` and ``report.html``; with ``--keep-runs`` each run's
files in ``runs/<point key>/``.

Exit status: 0 when every point has a run outcome (``ok``, ``diverged`` or ``singular``:
a row each), 3 when a point ``failed`` (an exception or a lost worker; it is run again
on the next call), 2 invalid input.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from pathlib import Path

from ..sweep import open_backend, plan_sweep, run_sweep
from ..sweep.axes import MAX_POINTS
from ..sweep.backends import Backend
from ..sweep.report import write_sweep_report
from ..sweep.runner import pending_points
from ..sweep.worker import STATUS_FAILED
from .common import EXIT_DIVERGED, EXIT_OK, check_out_dir, load_planner, plural


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "sweep",
        help="run a task file over a grid (or random sample) of key values on Dask",
        description="Run a task file for every combination of --set values (or --random N "
        "samples) as Dask tasks; write results.parquet / results.csv, figures and "
        "report.html. Points already done in DIR are skipped.",
    )
    parser.add_argument("task", type=Path, metavar="TASK", help="YAML task file")
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="KEY=VALUES",
        help="a swept task-file key: KEY=v1,v2,... or KEY=linspace(a,b,n) "
        "(e.g. generator.gamma=0.1,1,10, initial_state.q.theta=linspace(0,2*pi,8)); repeat",
    )
    parser.add_argument(
        "--random",
        type=int,
        default=None,
        metavar="N",
        help="N random points instead of the product (a listed key draws one of its "
        "values, a linspace key a number in its span)",
    )
    parser.add_argument(
        "--seed", type=int, default=None, metavar="S", help="seed of --random (default 0)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help="output folder (default: out/<task name>-sweep)",
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="an existing Dask scheduler (tcp://HOST:PORT); default: a LocalCluster here",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes of the LocalCluster (default: this machine's cores)",
    )
    parser.add_argument(
        "--keep-runs",
        action="store_true",
        help="keep each run's trajectory.csv, summary.json, config in DIR/runs/<key>/",
    )
    parser.add_argument(
        "--max-points",
        type=int,
        default=MAX_POINTS,
        metavar="N",
        help=f"refuse a grid or --random count over N points before anything runs "
        f"(default {MAX_POINTS})",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def run(args: argparse.Namespace) -> int:

    loaded, _ = load_planner(args.task)  # the base file, its geometry warnings printed once
    preparing = _Bar(enabled=not args.quiet)
    try:
        sweep = plan_sweep(
            args.task, args.sets, args.random, args.seed, args.max_points, preparing.prepared
        )
    finally:
        preparing.close()
    name = loaded.config.name or args.task.stem
    out = check_out_dir(args.out or Path("out") / f"{name}-sweep")
    say = (lambda text: None) if args.quiet else print
    distinct = len({p.key for p in sweep.points})
    repeats = f" ({distinct} distinct)" if distinct != len(sweep.points) else ""
    say(f"{plural(len(sweep.points), 'point')}{repeats} of {args.task}, all valid")
    if pending_points(sweep, out):
        opened = open_backend(args.scheduler, args.workers)
    else:  # every point done already: redraw the tables and report, start no cluster
        opened = contextlib.nullcontext(Backend(None, "no cluster (every point done)", None))
    with opened as backend:
        if backend.client is not None:
            say(f"running on {backend.description}")
            if backend.dashboard:
                say(f"dashboard: {backend.dashboard}")
            else:
                say("dashboard: none (the scheduler serves none; pip install bokeh)")
        bar = _Bar(enabled=not args.quiet)
        try:
            outcome = run_sweep(
                sweep,
                out,
                backend.client,
                keep_runs=args.keep_runs,
                on_start=lambda todo, skipped: bar.start(todo, skipped, say),
                on_done=bar.update,
                backend=backend.description,
            )
        finally:
            bar.close()
    started = time.perf_counter()
    manifest = sweep.manifest(
        backend=backend.description, wall_time_s=outcome.wall_s, status_counts=outcome.status_counts
    )
    paths = write_sweep_report(out, manifest, outcome.rows)
    counts = ", ".join(f"{n} {s}" for s, n in sorted(outcome.status_counts.items()))
    say(
        f"ran {plural(outcome.ran, 'point')} in {outcome.wall_s:.1f} s"
        f" ({outcome.skipped} already done); {counts}"
    )
    say(
        f"wrote {out / 'results.parquet'}, results.csv, {paths['report']} "
        f"({plural(len(paths['figures']), 'figure')}, {time.perf_counter() - started:.1f} s)"
    )
    failed = [r for r in outcome.rows if r["status"] == STATUS_FAILED]
    for row in failed:
        print(f"error: point {row['point']}: {row['error']}", file=sys.stderr)
    return EXIT_DIVERGED if failed else EXIT_OK


class _Bar:
    """A tqdm progress bar of finished points, on stderr when it is a terminal."""

    def __init__(self, enabled: bool):
        self.enabled = enabled and sys.stderr.isatty()
        self.bar = None

    def start(self, todo: int, skipped: int, say) -> None:
        if skipped:
            say(f"{plural(skipped, 'point')} already done in this folder: skipped")
        if self.enabled and todo:
            from tqdm import tqdm

            self.bar = tqdm(total=todo, unit="run", desc="sweep", file=sys.stderr)

    def prepared(self, done: int, total: int) -> None:
        """One more point validated (of ``total``): a bar of points prepared."""
        if self.enabled and self.bar is None and total > 1:
            from tqdm import tqdm

            self.bar = tqdm(total=total, unit="point", desc="validating", file=sys.stderr)
        if self.bar is not None:
            self.bar.update(1)

    def update(self, row: dict) -> None:
        if self.bar is not None:
            self.bar.update(1)
            if row.get("status") != "ok":
                self.bar.set_postfix_str(f"last not ok: {row.get('status')}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
