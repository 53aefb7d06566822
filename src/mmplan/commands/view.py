"""``mmplan view RUN_DIR [RUN_DIR ...]``: watch saved runs in the browser, without planning.

Reads each folder written by ``mmplan run`` (``trajectory.csv`` checked against its
``config.resolved.yaml`` by :func:`mmplan.run_folder.load_run_dir`), rebuilds the
robot from the config and shows the recorded ``q`` like ``mmplan run --view``: a meshcat
server on localhost until Ctrl-C, or the one at ``--zmq-url``. ``--html FILE`` writes the
self-contained animation instead (and also serves when ``--view`` is given).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ..result import Result
from ..run_folder import load_run_dir
from ..viewer import ViewRun, add_view_arguments, view_runs
from ..viewer.cli import build_scene_reporting, check_view_server, view_options
from ..viewer.html import write_animation
from .common import EXIT_OK, view_obstacles


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser("view", help="watch saved runs (folders of mmplan run) in the browser")
    parser.add_argument(
        "dirs",
        type=Path,
        nargs="+",
        metavar="RUN_DIR",
        help="folders written by mmplan run (or the run folders of compare)",
    )
    parser.add_argument(
        "--html",
        type=Path,
        default=None,
        metavar="FILE",
        help="write the animation to FILE (self-contained) instead of serving",
    )
    add_view_arguments(parser, animation_file=False)
    return parser


def run(args: argparse.Namespace) -> int:
    runs = [saved_view_run(d) for d in args.dirs]
    if args.html is None:
        args.view = True
    check_view_server(args)
    if args.html is not None:
        scene = build_scene_reporting(runs, view_options(args))
        path = write_animation(args.html, scene, title=f"mmplan: {', '.join(map(str, args.dirs))}")
        print(f"wrote {path} ({scene.num_frames} frames)")
        if not (args.view or args.zmq_url):
            return EXIT_OK
        return view_runs(runs, args, scene)
    return view_runs(runs, args)


def saved_view_run(directory: Path) -> ViewRun:
    """A saved run as a :class:`ViewRun`: the planner rebuilt from its resolved config,
    a Result holding the recorded columns of ``trajectory.csv`` (``error_rate`` and
    ``switching`` are not recorded there and are NaN; the viewer does not use them).

    Raises RunFileError / ConfigError (from ``load_run_dir``) for a folder whose files are
    missing, malformed or from another robot or task.
    """
    saved = load_run_dir(directory)
    planner, table = saved.planner, saved.table
    m = len(planner.task.component_names)
    q, q_dot, q_ddot = saved.motion()
    n = len(table)
    sim = saved.loaded.config.simulation
    result = Result(
        coordinate_names=planner.model.coordinate_names,
        component_names=tuple(planner.task.component_names),
        platform_indices=planner.platform.platform_indices,
        wheel_indices=planner.platform.wheel_indices,
        generator=planner.generator.name,
        dt=sim.dt,
        duration=sim.duration,
        t=table[:, 0],
        q=q,
        q_dot=q_dot,
        q_ddot=q_ddot,
        error=saved.columns([f"e_{i + 1}" for i in range(m)]),
        error_rate=np.full((n, m), np.nan),
        reference=saved.columns([f"d_{i + 1}" for i in range(m)]),
        manipulability=saved.columns(["manipulability"])[:, 0],
        constraint_residual=saved.columns(["constraint_residual"])[:, 0],
        switching=np.full(n, np.nan),
        status=str(saved.summary.get("status", "ok")),
    )
    return ViewRun.from_planner(saved.series.label, planner, result, **view_obstacles(saved.loaded))
