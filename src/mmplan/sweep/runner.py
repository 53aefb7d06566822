"""Planning a sweep (axes -> validated points) and running it on a Dask client.

:func:`plan_sweep` turns ``--set`` arguments into validated :class:`~.points.Point` s
before anything runs. :func:`run_sweep` submits the points not already done (by their
content key, :mod:`.points`) as Dask tasks, records each as it finishes in the journal
(:mod:`.table`), rewrites the tables as it goes and at the end, and writes ``sweep.json``
(what ``mmplan plot DIR`` redraws from).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import __version__
from ..exceptions import SweepError
from ..output import write_atomic
from ..run_folder import write_run_files
from .axes import (
    MAX_POINTS,
    Axis,
    check_axes,
    check_point_count,
    grid_points,
    parse_set,
    random_points,
)
from .backends import warm_workers
from .points import Point, build_points
from .table import (
    FLUSH_INTERVAL_S,
    JOURNAL,
    MANIFEST,
    Journal,
    journal_row,
    read_journal,
    table_rows,
    write_tables,
)
from .worker import STATUS_FAILED, failed, run_point

RUNS = "runs"


@dataclass
class Sweep:
    """A planned sweep: its task file, axes and validated points."""

    task: Path
    axes: list[Axis]
    points: list[Point]
    random: int | None = None
    seed: int | None = None

    @property
    def params(self) -> list[str]:
        """The swept keys, in ``--set`` order."""
        return [a.key for a in self.axes]

    def manifest(self, **extra: Any) -> dict[str, Any]:
        """The content of ``sweep.json``."""
        return {
            "mmplan": __version__,
            "task": str(self.task),
            "parameters": self.params,
            "axes": [
                {"key": a.key, "set": a.text, "values": list(a.values), "span": a.span}
                for a in self.axes
            ],
            "random": self.random,
            "seed": self.seed,
            "points": len(self.points),
            **extra,
        }


@dataclass
class SweepOutcome:
    """What a call of :func:`run_sweep` did."""

    rows: list[dict[str, Any]]
    skipped: int
    ran: int
    wall_s: float
    status_counts: dict[str, int] = field(default_factory=dict)


def plan_sweep(
    task: Path,
    sets: Sequence[str],
    random: int | None = None,
    seed: int | None = None,
    max_points: int = MAX_POINTS,
    progress: Callable[[int, int], None] | None = None,
) -> Sweep:
    """Axes from ``--set`` texts, their product (or ``random`` draws with ``seed``,
    default 0), every point validated as a task file (SweepError naming it otherwise).
    A count over ``max_points`` is refused before any point is prepared;
    ``progress(done, total)`` is called as points are validated."""
    if not sets:
        raise SweepError("give at least one --set KEY=VALUES")
    if max_points < 1:
        raise SweepError(f"--max-points must be >= 1, got {max_points}")
    axes = [parse_set(text, max_points) for text in sets]
    check_axes(axes)
    if seed is not None and random is None:
        raise SweepError("--seed applies to --random sampling")
    check_point_count(axes, random, max_points)
    if random is not None:
        seed = 0 if seed is None else seed
        raw = random_points(axes, random, seed)
    else:
        raw = grid_points(axes)
    return Sweep(Path(task), axes, build_points(Path(task), raw, progress), random, seed)


def done_keys(rows: dict[str, dict[str, Any]]) -> set[str]:
    """Keys of journal ``rows`` with a run outcome (not ``failed``)."""
    return {k for k, row in rows.items() if row.get("status") != STATUS_FAILED}


def pending_points(sweep: Sweep, out: Path) -> int:
    """Distinct points of ``sweep`` that ``out``'s journal does not hold as done."""
    done = done_keys(read_journal(Path(out) / JOURNAL))
    return len({p.key for p in sweep.points} - done)


def run_sweep(
    sweep: Sweep,
    out: Path,
    client: Any,
    keep_runs: bool = False,
    on_start: Callable[[int, int], None] | None = None,
    on_done: Callable[[dict[str, Any]], None] | None = None,
    backend: str = "",
    flush_interval_s: float = FLUSH_INTERVAL_S,
) -> SweepOutcome:
    """Run the points of ``sweep`` not yet done in ``out`` on Dask ``client``.

    A point is done when the journal holds a row for its key with a run outcome (``ok``,
    ``diverged``, ``singular``); ``failed`` rows (an exception, a lost worker) are run
    again (``client`` may be None when none is left to run). ``on_start(to_run,
    skipped)`` is called once before submitting,
    ``on_done(row)`` after each point. With ``keep_runs`` each run's files go to
    ``out/runs/<key>/``."""
    from distributed import as_completed

    out = Path(out)
    journal = Journal(out)
    started = time.perf_counter()
    try:
        done = done_keys(journal.rows)
        todo: dict[str, Point] = {}
        for point in sweep.points:
            if point.key not in done:
                todo.setdefault(point.key, point)
        skipped = len({p.key for p in sweep.points} & done)
        write_atomic(out / MANIFEST, _json(sweep.manifest(backend=backend)))
        if on_start is not None:
            on_start(len(todo), skipped)
        if todo:
            first = next(iter(todo.values()))
            warm_workers(client, first.text, str(sweep.task.resolve()))
        task_path = str(sweep.task.resolve())
        futures = {
            client.submit(
                run_chunk,
                [(p.text, p.sections) for p in chunk],
                task_path,
                keep_runs,
                key=f"mmplan-run-{chunk[0].key}-{len(chunk)}",
                pure=False,
            ): chunk
            for chunk in chunks(list(todo.values()), chunk_size(len(todo), client))
        }
        last_flush = time.perf_counter()
        try:
            for future in as_completed(futures) if futures else ():
                chunk = futures[future]
                try:
                    outcomes = future.result()
                except Exception as exc:  # a lost worker, a task the scheduler gave up
                    outcomes = [failed(exc)] * len(chunk)
                for point, outcome in zip(chunk, outcomes, strict=True):
                    if "files" in outcome:
                        write_run_files(out / RUNS / point.key, outcome["files"])
                    row = journal_row(point.key, outcome["summary"])
                    journal.append(row)
                    if on_done is not None:
                        on_done(row)
                if time.perf_counter() - last_flush >= flush_interval_s:
                    write_tables(out, table_rows(sweep.points, journal.rows), sweep.params)
                    last_flush = time.perf_counter()
        finally:
            for future in futures:
                future.cancel()
        wall = time.perf_counter() - started
        rows = table_rows(sweep.points, journal.rows)
        counts: dict[str, int] = {}
        for row in rows:
            counts[row["status"]] = counts.get(row["status"], 0) + 1
        write_atomic(
            out / MANIFEST,
            _json(sweep.manifest(backend=backend, wall_time_s=wall, status_counts=counts)),
        )
        return SweepOutcome(rows, skipped, len(todo), wall, counts)
    finally:
        journal.close()
        write_tables(out, table_rows(sweep.points, journal.rows), sweep.params)


#: Most points one Dask task runs: a task costs several milliseconds of wall time on a
#: local cluster (the scheduler's, the client's and the worker's messages; about 8 ms
#: on a 2-core VM, measured as the sweep time saved by halving the task count), so short
#: runs are sent a dozen or so at a time.
MAX_CHUNK = 16

#: Tasks each worker gets at least, when there are points enough (the last tasks to
#: finish are then short, whatever the runs' lengths: at most an eighth of a worker's
#: share is left to its last task).
TASKS_PER_WORKER = 8


def chunk_size(count: int, client: Any) -> int:
    """Points a task of a sweep of ``count`` points runs on ``client``'s cluster."""
    if count < 2 * TASKS_PER_WORKER:
        return 1
    workers = max(1, sum(client.nthreads().values()))
    return max(1, min(MAX_CHUNK, count // (TASKS_PER_WORKER * workers)))


def chunks(points: list[Point], size: int) -> list[list[Point]]:
    """``points`` in consecutive groups of ``size`` (the last may be shorter)."""
    return [points[i : i + size] for i in range(0, len(points), size)]


def run_chunk(
    points: list[tuple[str, str]], task_path: str | None, keep_files: bool
) -> list[dict[str, Any]]:
    """:func:`~.worker.run_point` of each point's ``(text, sections)``
    (:class:`~.points.Point`), on the worker the task went to."""
    return [run_point(text, task_path, keep_files, sections) for text, sections in points]


def _json(data: Any) -> str:
    return json.dumps(data, indent=2, allow_nan=False) + "\n"
