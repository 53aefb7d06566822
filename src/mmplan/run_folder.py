"""A run folder: the files of one planned run, written and read back in one place.

``mmplan run`` (each run of ``compare``, each kept point of ``sweep``) writes three files:

- :data:`TRAJECTORY`: one row per sample, the columns of
  :func:`mmplan.result.trajectory_columns`, full double precision;
- :data:`SUMMARY`: the metrics of :func:`plan_and_summarize` (JSON, no NaN);
- :data:`RESOLVED_CONFIG`: the task file with every default filled in;

and, when the run has the collision limit on, :data:`COLLISION`: ``t`` and the signed
distance [m] of each link pair that came within the detection distance at some sample
(the pair labels as columns, the smallest distance over a link pair's shapes:
:func:`mmplan.collision.summary.by_label`; an empty field where it was beyond it).

The figures, the report, ``export``, ``vibration`` and the viewer read a folder back with
:func:`load_run_dir`, which checks the CSV against the config's robot and task, so the
data path runs one way: task file -> Planner -> Result -> run folder -> its readers.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from .collision.summary import by_label
from .config import LoadedTaskFile, load_task_file
from .exceptions import RunFileError
from .output import write_atomic
from .planner import Planner
from .recorder import ProgressCallback
from .result import Result, summarize, trajectory_columns
from .series import RunSeries, normalised_positions

TRAJECTORY = "trajectory.csv"
SUMMARY = "summary.json"
RESOLVED_CONFIG = "config.resolved.yaml"
#: The files of a run folder, in the order they are written.
RUN_FILES = (TRAJECTORY, SUMMARY, RESOLVED_CONFIG)
COLLISION = "collision.csv"
#: Files written only by some runs (:data:`COLLISION`: collision limit on).
OPTIONAL_FILES = (COLLISION,)

FileContent = str | Callable[[TextIO], None]


def plan_and_summarize(
    loaded: LoadedTaskFile,
    planner: Planner,
    progress: ProgressCallback | None = None,
    provenance: bool = True,
) -> tuple[Result, dict[str, Any]]:
    """Plan (``planner.run``) and summarise a task file: the Result and the content of
    ``summary.json``, that is :func:`mmplan.result.summarize` with the task file's
    ``metrics`` thresholds, then ``config`` (the task file's path, None without one)
    and, with ``provenance``, :meth:`Planner.provenance` (URDF, versions)."""
    result = planner.run(progress=progress)
    metrics = loaded.config.metrics
    summary = summarize(result, metrics.tracking_threshold, metrics.stopped_wheel_speed)
    summary["config"] = str(loaded.path) if loaded.path else None
    if provenance:
        summary.update(planner.provenance())
    return result, summary


# ------------------------------------------------------------------ writing
def write_trajectory(handle: TextIO, result: Result, rows_per_chunk: int = 10_000) -> None:
    """Write the CSV of a run to an open text file, ``rows_per_chunk`` rows at a time
    (a long run is never held as one string); refuses non-finite values."""
    names, table = result.columns()
    if not np.all(np.isfinite(table)):
        raise ValueError(f"refusing to write non-finite values to {TRAJECTORY}")
    handle.write(",".join(names) + "\n")
    for start in range(0, len(table), rows_per_chunk):
        np.savetxt(handle, table[start : start + rows_per_chunk], delimiter=",", fmt="%.17g")


def trajectory_csv(result: Result) -> str:
    """The CSV text of a run, one row per sample (full double precision)."""
    buffer = io.StringIO()
    write_trajectory(buffer, result)
    return buffer.getvalue()


def write_collision(handle: TextIO, result: Result, rows_per_chunk: int = 10_000) -> None:
    """Write :data:`COLLISION` of a run with a collision record (module docstring)."""
    record = result.collision
    if record is None:
        raise ValueError(f"{COLLISION} needs a run with the collision limit on")
    labels, d = by_label(tuple(record.pairs), record.distances)
    kept = np.flatnonzero(np.any(np.isfinite(d), axis=0)) if d.size else np.zeros(0, int)
    csv.writer(handle, lineterminator="\n").writerow(["t", *(labels[k] for k in kept)])
    table = np.column_stack([result.t, d[:, kept]]) if len(kept) else result.t[:, None]
    for start in range(0, len(table), rows_per_chunk):
        buffer = io.StringIO()
        np.savetxt(buffer, table[start : start + rows_per_chunk], delimiter=",", fmt="%.17g")
        handle.write(buffer.getvalue().replace("nan", ""))


def collision_csv(result: Result) -> str:
    """The text of :data:`COLLISION`."""
    buffer = io.StringIO()
    write_collision(buffer, result)
    return buffer.getvalue()


def summary_text(summary: Mapping[str, Any]) -> str:
    """The text of ``summary.json``: indented JSON, no NaN, a final newline."""
    return json.dumps(summary, indent=2, allow_nan=False) + "\n"


def run_files(
    result: Result, summary: Mapping[str, Any], resolved_config: str, stream: bool = True
) -> dict[str, FileContent]:
    """The contents of the :data:`RUN_FILES` (and of :data:`COLLISION` for a run with a
    collision record), by name; with ``stream`` the CSVs are functions writing them to an
    open file, else their text (to send from another process)."""
    table: FileContent = (
        (lambda handle: write_trajectory(handle, result)) if stream else trajectory_csv(result)
    )
    files = {TRAJECTORY: table, SUMMARY: summary_text(summary), RESOLVED_CONFIG: resolved_config}
    if result.collision is not None:
        files[COLLISION] = (
            (lambda handle: write_collision(handle, result)) if stream else collision_csv(result)
        )
    return files


def write_run_files(out_dir: Path, files: Mapping[str, FileContent]) -> list[Path]:
    """Write the files of :func:`run_files` into ``out_dir`` (each all-or-nothing,
    :func:`mmplan.output.write_atomic`); returns their paths."""
    paths = []
    for name, content in files.items():
        if name not in RUN_FILES + OPTIONAL_FILES:
            known = ", ".join(RUN_FILES + OPTIONAL_FILES)
            raise ValueError(f"{name!r} is not a run folder file ({known})")
        write_atomic(Path(out_dir) / name, content)
        paths.append(Path(out_dir) / name)
    return paths


def write_run(
    out_dir: Path, result: Result, summary: Mapping[str, Any], resolved_config: str
) -> list[Path]:
    """Write the files of a run into ``out_dir`` (:func:`run_files`); returns their paths."""
    return write_run_files(out_dir, run_files(result, summary, resolved_config))


# ------------------------------------------------------------------ reading
def read_trajectory(path: Path) -> tuple[list[str], np.ndarray]:
    """Column names and the (N, C) table of a ``trajectory.csv`` (no checks: see
    :func:`load_run_dir`)."""
    with open(path) as handle:
        header = handle.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, table


@dataclass(frozen=True)
class SavedRun:
    """A run folder read back and checked (:func:`load_run_dir`).

    Attributes:
        directory: The folder.
        series: What its figures plot.
        summary: ``summary.json``.
        loaded: The validated task file; planner: its planner, rebuilt.
        config_text: The task file's text.
        header: ``trajectory.csv``'s columns; table: its (N, C) values.
    """

    directory: Path
    series: RunSeries
    summary: dict[str, Any]
    loaded: LoadedTaskFile
    config_text: str
    planner: Planner
    header: tuple[str, ...]
    table: np.ndarray

    def columns(self, names: Sequence[str]) -> np.ndarray:
        """(N, len(names)) the table's columns ``names``."""
        col = {name: i for i, name in enumerate(self.header)}
        return self.table[:, [col[name] for name in names]]

    def motion(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, q_dot, q_ddot)``, each (N, nv), in the model's coordinate order."""
        names = self.planner.model.coordinate_names
        return tuple(  # type: ignore[return-value]
            self.columns([f"{n}{suffix}" for n in names]) for suffix in ("", "_dot", "_ddot")
        )


def load_run_dir(
    directory: str | Path, config: str | Path | None = None, label: str | None = None
) -> SavedRun:
    """Read a folder written by ``mmplan run`` (``trajectory.csv``, ``summary.json``,
    ``config.resolved.yaml``) and check the CSV belongs to the config's robot and task.

    Args:
        directory: The run folder.
        config: Task file to use instead of the folder's ``config.resolved.yaml``.
        label: Legend name; default the task file's ``name``, else the folder name.

    Raises:
        RunFileError: a missing or malformed file, a CSV whose columns are not those of
            the config's robot and task, or a summary that disagrees with the CSV.
        ConfigError: a config that does not validate or whose robot does not load.
    """
    directory = Path(directory)
    if not directory.is_dir():
        raise RunFileError(directory, "no such run folder")
    csv_path = directory / TRAJECTORY
    if not csv_path.is_file():
        raise RunFileError(
            csv_path,
            "missing (a run folder holds the trajectory.csv, "
            "summary.json and config.resolved.yaml that 'mmplan run' writes)",
        )
    config_path = Path(config) if config is not None else directory / RESOLVED_CONFIG
    if not config_path.is_file():
        if config is None:
            raise RunFileError(config_path, "missing; pass --config with the run's task file")
        raise RunFileError(config_path, "task file does not exist")
    loaded = load_task_file(config_path)
    planner = Planner.from_task_file(loaded, check_start=False)  # read back, not planned
    coordinates = planner.model.coordinate_names
    m = len(planner.task.component_names)
    expected = trajectory_columns(coordinates, m)
    header, table = _read_csv(csv_path)
    if header != expected:
        raise RunFileError(csv_path, _mismatch(header, expected, coordinates, config_path, m))
    summary = _read_summary(directory / SUMMARY)
    if summary.get("samples") not in (None, len(table)):
        raise RunFileError(
            directory / SUMMARY,
            f"says {summary['samples']} samples but "
            f"{csv_path} has {len(table)} rows: the files are from different runs",
        )
    label = label or loaded.config.name or directory.name
    series = _saved_series(header, table, summary, loaded, planner, label)
    clearance = read_collision(directory / COLLISION, table[:, 0], summary)
    if clearance:
        series = dataclasses.replace(series, **clearance)
    return SavedRun(
        directory, series, summary, loaded, config_path.read_text(), planner, tuple(header), table
    )


def _saved_series(
    header: list[str],
    table: np.ndarray,
    summary: dict[str, Any],
    loaded: LoadedTaskFile,
    planner: Planner,
    label: str,
) -> RunSeries:
    """The :class:`RunSeries` named ``label`` of a checked ``trajectory.csv`` (columns
    ``header``, values ``table``) and its ``summary``."""
    cfg = loaded.config
    col = {name: i for i, name in enumerate(header)}
    m = len(planner.task.component_names)
    coordinates = planner.model.coordinate_names
    return RunSeries(
        label=label,
        generator=str(summary.get("generator", cfg.generator.type)),
        t=table[:, 0],
        wheel_speed_norm=table[:, col["wheel_speed_norm"]],
        manipulability=table[:, col["manipulability"]],
        error=table[:, [col[f"e_{i + 1}"] for i in range(m)]],
        reference=table[:, [col[f"d_{i + 1}"] for i in range(m)]],
        platform_xy=table[:, [col[cfg.platform.x], col[cfg.platform.y]]],
        component_names=tuple(planner.task.component_names),
        status=str(summary.get("status", "ok")),
        diverged_at=summary.get("diverged_at"),
        message=str(summary.get("message", "")),
        tracking_start_s=summary.get("tracking_start_s"),
        tracking_threshold=float(summary.get("tracking_threshold", cfg.metrics.tracking_threshold)),
        duration=float(summary.get("duration", cfg.simulation.duration)),
        **normalised_positions(
            table[:, [col[n] for n in coordinates]], planner.generator.joint_limits
        ),
    )


def read_collision(path: Path, t: np.ndarray, summary: dict[str, Any]) -> dict[str, Any]:
    """The clearance fields of :class:`RunSeries` from :data:`COLLISION` (nothing when the
    file is absent); ``t``: the trajectory's sample times, which it must share."""
    if not path.is_file():
        return {}
    try:
        with open(path, newline="") as handle:
            header = next(csv.reader(handle), [])
            rows = [line for line in handle if line.strip()]
    except (OSError, UnicodeDecodeError) as exc:
        raise RunFileError(path, f"cannot read: {exc}") from None
    if not header or header[0] != "t":
        raise RunFileError(path, "expected a header starting with 't' and the pair labels")
    try:
        values = np.genfromtxt(rows, delimiter=",", ndmin=2) if rows else np.empty((0, 1))
    except ValueError as exc:
        raise RunFileError(path, f"malformed CSV: {exc}") from None
    values = values.reshape(len(rows), -1) if rows else np.empty((0, len(header)))
    if values.shape != (len(t), len(header)) or not np.allclose(values[:, 0], t, atol=1e-9):
        raise RunFileError(
            path,
            f"has {values.shape[0]} rows of {values.shape[1]} values for {len(t)} samples "
            f"and {len(header)} columns: not the run of {TRAJECTORY}",
        )
    entry = summary.get("collision") or {}
    security = (
        float(entry.get("security_distance") or np.nan),
        float(entry.get("self_security_distance") or np.nan),
    )
    return {
        "clearance_pairs": tuple(header[1:]),
        "clearance": values[:, 1:],
        "security_distances": security if entry.get("enabled") else None,
    }


def _read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    try:
        with open(path) as handle:
            header = handle.readline().strip().split(",")
            lines = [(number, line) for number, line in enumerate(handle, 2) if line.strip()]
    except (OSError, UnicodeDecodeError) as exc:
        raise RunFileError(path, f"cannot read: {exc}") from None
    for number, line in lines:  # line numbers as an editor shows them (header: line 1)
        count = line.count(",") + 1
        if count != len(header):
            raise RunFileError(
                path,
                f"line {number} has {count} columns, expected {len(header)} "
                "(truncated or corrupt file?)",
            )
    rows = [line for _, line in lines]
    if not rows:  # a run that stopped before its first sample
        return header, np.empty((0, len(header)))
    try:
        table = np.loadtxt(rows, delimiter=",", ndmin=2)
    except ValueError as exc:
        raise RunFileError(path, f"malformed CSV: {exc}") from None
    if table.shape[1] != len(header):
        raise RunFileError(path, f"{table.shape[1]} values per row for {len(header)} columns")
    if not np.all(np.isfinite(table)):
        raise RunFileError(path, "holds non-finite values")
    return header, table


def _read_summary(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise RunFileError(path, "missing (written by 'mmplan run' next to trajectory.csv)")
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise RunFileError(path, f"not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise RunFileError(path, "expected a JSON object")
    return data


def _mismatch(
    header: list[str], expected: list[str], coordinates: tuple[str, ...], config: Path, m: int
) -> str:
    missing = [name for name in expected if name not in header]
    extra = [name for name in header if name not in expected]
    if missing and not extra:
        return (
            f"lacks the columns {missing} that 'mmplan run' writes for the robot and task "
            f"of {config}"
        )
    coords = [h for h in header[1:] if h.endswith("_ddot")]
    coords = [h[: -len("_ddot")] for h in coords]
    errors = sum(1 for h in header if h.startswith("e_"))
    differ = f"missing columns {missing}, unexpected {extra}"
    if set(coords) - set(coordinates):
        return (
            f"columns are for coordinates {coords}, but the robot of {config} has "
            f"{list(coordinates)}: the CSV is from another robot ({differ})"
        )
    if errors != m:
        return (
            f"has {errors} task components (e_1..e_{errors}), but the config's task has "
            f"{m}: the CSV is from another task ({differ})"
        )
    if not missing and not extra:
        return f"columns are those 'mmplan run' writes for {config}, but in another order"
    return f"columns differ from those 'mmplan run' writes for the robot of {config} ({differ})"
