"""``mmplan plot DIR [DIR ...]``: redraw figures from saved runs, without re-running.

- ``DIR`` written by ``mmplan compare`` (it holds ``compare.json``): the comparison
  figures and ``report.html`` are redrawn in it (or in ``--out``).
- ``DIR`` written by ``mmplan run`` (``trajectory.csv``, ``summary.json``,
  ``config.resolved.yaml``): its single-run figures go to ``DIR/figures`` (or ``--out``).
- Several run folders: a comparison of them is drawn in ``--out``.
- ``DIR`` written by ``mmplan sweep`` (it holds ``sweep.json``): the figures of every
  metric against every swept key and ``report.html`` are redrawn from
  ``results.parquet`` (in DIR, or in ``--out``).

Each ``trajectory.csv`` is checked against its config's robot and task (another robot's
CSV is an error naming both), so a figure is never drawn from mismatched data.

A redraw of run and comparison folders is all-or-nothing
(:func:`mmplan.output.output_folder`; a sweep folder's is :mod:`mmplan.sweep.report`'s
own): the new figures (and
report) are built in a temporary sibling folder and swapped in whole -- for a
comparison redrawn in place, the whole comparison folder, its run folders hard-linked
into the new one -- so an error, Ctrl-C or SIGTERM leaves the older figures and report
exactly as they were, never new figures beside an old report. ``--out`` may be new, or
hold only what plot writes (``figures/``, ``report.html``).
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path, PurePosixPath

from ..comparison import stage_window
from ..comparison_folder import FIGURES, MANIFEST, REPORT, render_comparison
from ..exceptions import MmplanError, RunFileError
from ..output import is_replaceable, link_tree, output_folder
from ..run_folder import load_run_dir
from ..sweep.report import redraw_sweep
from ..sweep.table import MANIFEST as SWEEP_MANIFEST
from .common import EXIT_OK, plural, unique_labels

#: What a figure folder holds (a redraw replaces such a folder whole).
FIGURE_SUFFIXES = (".png", ".svg")


def is_figure_folder(folder: Path) -> bool:
    """Whether ``folder`` holds only figure files (``*.png``, ``*.svg``) or nothing."""
    try:
        return all(
            p.suffix in FIGURE_SUFFIXES and p.is_file() and not p.is_symlink()
            for p in folder.iterdir()
        )
    except OSError:
        return False


def is_plot_output(folder: Path) -> bool:
    """Whether ``folder`` holds only what plot writes in ``--out`` (``report.html`` and a
    figure folder) or nothing: the only folders a plot into ``--out`` replaces."""
    try:
        entries = list(folder.iterdir())
    except OSError:
        return False
    for entry in entries:
        if entry.name == REPORT and entry.is_file() and not entry.is_symlink():
            continue
        if entry.name == FIGURES and entry.is_dir() and not entry.is_symlink():
            if is_figure_folder(entry):
                continue
        return False
    return True


def _refuse_unless(check, what: str):
    def replace(folder: Path) -> bool:
        if not check(folder):
            raise MmplanError(
                f"--out {folder} exists and holds other files than {what}: refusing to "
                "replace it; choose another --out"
            )
        return True

    return replace


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "plot",
        help="redraw figures from saved runs (trajectory.csv) without re-running",
        description="Redraw the figures of a folder written by 'mmplan run', "
        "'mmplan compare' or 'mmplan sweep' from its saved files, or compare several run "
        "folders.",
    )
    parser.add_argument(
        "dirs", type=Path, nargs="+", metavar="DIR", help="run folder(s) or a comparison folder"
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        help="task file of a single run folder (default: its config.resolved.yaml)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="where to write (default: DIR/figures for a run, DIR for a "
        "comparison; required for several run folders)",
    )
    parser.add_argument(
        "--stage-start",
        type=float,
        default=None,
        metavar="SECONDS",
        help="start [s] of the tracking-stage window of Figs. 6/7",
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def run(args: argparse.Namespace) -> int:
    dirs: list[Path] = args.dirs
    if len(dirs) == 1 and (dirs[0] / SWEEP_MANIFEST).is_file():
        if args.config is not None or args.stage_start is not None:
            raise MmplanError("--config and --stage-start apply to run folders, not a sweep")
        paths = redraw_sweep(dirs[0], args.out)
        _say(args, f"redrew {plural(len(paths['figures']), 'figure')} and {paths['report']}")
        return EXIT_OK
    if len(dirs) == 1 and (dirs[0] / MANIFEST).is_file():
        if args.config is not None:
            raise MmplanError("--config applies to a single run folder, not a comparison")
        out = args.out or dirs[0]
        paths = redraw_comparison(dirs[0], out, args.stage_start)
        figures = plural(len(paths["figures"]), "figure")
        _say(args, f"redrew {figures} in {out / FIGURES} and {paths['report']}")
        return EXIT_OK
    if len(dirs) == 1:
        files = redraw_run(dirs[0], args.out, args.config, args.stage_start)
        _say(args, f"redrew {plural(len(files), 'figure')} in {files[0].parent}")
        return EXIT_OK
    if args.config is not None:
        raise MmplanError(
            "--config applies to a single run folder; each of several run "
            "folders must hold its config.resolved.yaml"
        )
    if args.out is None:
        raise MmplanError("plotting several run folders together needs --out DIR")
    paths = compare_saved(dirs, args.out, args.stage_start)
    _say(
        args,
        f"wrote {paths['report']} ({plural(len(dirs), 'run')}, figures in {args.out / FIGURES})",
    )
    return EXIT_OK


def redraw_run(
    directory: Path,
    out: Path | None = None,
    config: Path | None = None,
    stage_start: float | None = None,
) -> list[Path]:
    """The single-run figures (PNG, as ``mmplan run`` writes them) of a saved run."""
    from ..figures import build_figures, save_figures

    target = Path(out or Path(directory) / FIGURES)
    replace = _refuse_unless(is_figure_folder, "figures (*.png, *.svg)")
    saved = load_run_dir(directory, config)
    figures = build_figures([saved.series], stage_window([saved.series], stage_start))
    with output_folder(target, replace=replace, inputs=[directory]) as folder:
        written = save_figures(figures, folder, ("png",))
    return [target / p.name for paths in written.values() for p in paths.values()]


def redraw_comparison(directory: Path, out: Path, stage_start: float | None = None) -> dict:
    """Redraw a ``mmplan compare`` folder from its ``compare.json`` and run folders; the
    window of the original comparison is kept unless ``stage_start`` is given.

    In place (``out`` is ``directory``) the folder is rebuilt whole: everything but
    ``figures/`` and ``report.html`` hard-linked into the new folder, which replaces it."""
    manifest = _read_bytes(Path(directory) / MANIFEST)
    entries, stage_start, runs_s = _read_comparison(directory, stage_start)
    if os.path.realpath(out) == os.path.realpath(directory):
        with output_folder(Path(directory), replace=is_replaceable) as folder:
            if _read_bytes(Path(directory) / MANIFEST) != manifest:
                raise RunFileError(Path(directory) / MANIFEST, "changed while plotting")
            link_tree(Path(directory), folder, skip=(FIGURES, REPORT))
            paths = render_comparison(folder, entries, stage_start, runs_s)
    else:
        replace = _refuse_unless(is_plot_output, f"{FIGURES}/ and {REPORT}")
        with output_folder(Path(out), replace=replace, inputs=[directory]) as folder:
            paths = render_comparison(folder, entries, stage_start, runs_s)
    paths["report"] = Path(out) / REPORT
    return paths


def _read_bytes(path: Path) -> bytes | None:
    try:
        return path.read_bytes()
    except OSError:
        return None


def _read_comparison(directory: Path, stage_start: float | None):
    """The report entries of a comparison folder, its stage start (``stage_start``
    unless None) and its runs' wall time."""
    path = Path(directory) / MANIFEST
    try:
        manifest = json.loads(path.read_text())
        runs = [(str(r["label"]), str(r["dir"])) for r in manifest["runs"]]
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError) as exc:
        raise RunFileError(path, f"not a comparison manifest: {exc}") from None
    if not runs:
        raise RunFileError(path, "lists no runs")
    for _, sub in runs:  # only run folders inside the comparison are read
        parts = PurePosixPath(sub).parts
        inside = (Path(directory) / sub).resolve().is_relative_to(Path(directory).resolve())
        if not parts or PurePosixPath(sub).is_absolute() or ".." in parts or not inside:
            raise RunFileError(
                path, f"run folder {sub!r} is not a relative path inside {directory}"
            )
    if stage_start is None:
        stage_start = manifest.get("stage_start")
    entries = [_entry(Path(directory) / sub, label, sub) for label, sub in runs]
    return entries, stage_start, manifest.get("runs_wall_time_s")


def compare_saved(dirs: list[Path], out: Path, stage_start: float | None = None) -> dict:
    """A comparison of several saved run folders, written in ``out``."""
    saved = [_entry(d, None, None) for d in dirs]
    labels = unique_labels([e.series.label for e in saved])
    entries = [_entry(d, label, _relative(d, out)) for d, label in zip(dirs, labels, strict=True)]
    replace = _refuse_unless(is_plot_output, f"{FIGURES}/ and {REPORT}")
    with output_folder(Path(out), replace=replace, inputs=dirs) as folder:
        paths = render_comparison(folder, entries, stage_start)
    paths["report"] = Path(out) / REPORT
    return paths


def _entry(directory: Path, label: str | None, link: str | None):
    from ..report import ReportRun

    saved = load_run_dir(directory, label=label)
    return ReportRun(saved.series, saved.summary, saved.config_text, link or str(directory))


def _relative(directory: Path, out: Path) -> str:
    try:
        return str(Path(directory).resolve().relative_to(Path(out).resolve()))
    except ValueError:
        return str(Path(directory).resolve())


def _say(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(text)
