"""The series a figure draws, taken from a finished run or read back from its files.

:class:`RunSeries` holds exactly what the figures plot, so a figure drawn right after a
run (:meth:`RunSeries.from_result`) and one redrawn later from ``trajectory.csv``
(:func:`load_run_dir`) draw the same numbers (the CSV keeps full double precision).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..config import LoadedTaskFile, TaskFile, load_task_file
from ..exceptions import RunFileError
from ..planner import Planner
from ..result import Result

TRAJECTORY = "trajectory.csv"
SUMMARY = "summary.json"
RESOLVED_CONFIG = "config.resolved.yaml"


@dataclass(frozen=True)
class RunSeries:
    """One run's plotted series, ``N`` samples (up to the divergence of a diverged run).

    Attributes:
        label: Run name shown in legends (the task file's ``name``).
        generator: ``eq13`` or ``eq20``.
        t: (N,) sample times [s].
        wheel_speed_norm: (N,) ``||(phi_1', phi_2')||`` [rad/s] (Figs. 2/3).
        manipulability: (N,) arm manipulability ``v(q)`` [m^m] (Figs. 4/5).
        error: (N, m) tracking error ``e = f(q) - d`` [m] (Figs. 6/7: E1, E2).
        reference: (N, m) reference ``d(t)`` [m].
        platform_xy: (N, 2) platform position ``(x_c, y_c)`` [m].
        component_names: Task components (``x``, ``y``).
        status: ``ok``, ``diverged`` or ``singular``; diverged_at: time [s] or None.
        tracking_start_s: Start of the run's tracking stage [s] (``||e||`` stays below
            ``tracking_threshold`` from then on) or None.
        duration: Requested duration [s].
        joint_range_names: Coordinates with a position range (joint limits on).
        joint_positions: (N, len(joint_range_names)) positions normalised to their
            ranges, ``(q - lower) / (upper - lower)``: 0 and 1 are the limits.
    """

    label: str
    generator: str
    t: np.ndarray
    wheel_speed_norm: np.ndarray
    manipulability: np.ndarray
    error: np.ndarray
    reference: np.ndarray
    platform_xy: np.ndarray
    component_names: tuple[str, ...]
    status: str
    diverged_at: float | None
    message: str
    tracking_start_s: float | None
    tracking_threshold: float
    duration: float
    joint_range_names: tuple[str, ...] = ()
    joint_positions: np.ndarray | None = None

    @property
    def end_effector(self) -> np.ndarray:
        """(N, m) end-effector position ``f(q) = d + e`` [m]."""
        return self.reference + self.error

    @property
    def error_norm(self) -> np.ndarray:
        """(N,) ``||e||`` [m]."""
        return np.linalg.norm(self.error, axis=1)

    @property
    def stopped_early(self) -> bool:
        """True for a run that diverged or hit a singularity before its duration."""
        return self.status != "ok"

    @classmethod
    def from_result(
        cls, result: Result, summary: dict[str, Any], config: TaskFile, label: str | None = None
    ) -> RunSeries:
        """The series of a run just computed (``summary`` from :func:`mmplan.summarize`)."""
        names = list(result.coordinate_names)
        xy = [names.index(config.platform.x), names.index(config.platform.y)]
        return cls(
            label=label or config.name or result.generator,
            generator=result.generator,
            t=result.t,
            wheel_speed_norm=result.wheel_speed_norm,
            manipulability=result.manipulability,
            error=result.error,
            reference=result.reference,
            platform_xy=result.q[:, xy],
            component_names=tuple(result.component_names),
            status=result.status,
            diverged_at=result.diverged_at,
            message=result.message,
            tracking_start_s=summary.get("tracking_start_s"),
            tracking_threshold=float(
                summary.get("tracking_threshold", config.metrics.tracking_threshold)
            ),
            duration=result.duration,
            **normalised_positions(result.q, result.limits),
        )


def normalised_positions(q: np.ndarray, limits) -> dict[str, Any]:
    """``joint_range_names`` and ``joint_positions`` of :class:`RunSeries` for positions
    ``q`` (N, nv) and a :class:`mmplan.limits.JointLimits` (nothing when None)."""
    if limits is None:
        return {}
    ranged = np.flatnonzero(np.isfinite(limits.lower) & np.isfinite(limits.upper))
    if not ranged.size:
        return {}
    lower, upper = limits.lower[ranged], limits.upper[ranged]
    return {
        "joint_range_names": tuple(limits.names[i] for i in ranged),
        "joint_positions": (q[:, ranged] - lower) / (upper - lower),
    }


def trajectory_columns(coordinate_names: tuple[str, ...] | list[str], m: int) -> list[str]:
    """Column names of ``trajectory.csv`` for a robot's coordinates and ``m`` task rows
    (the layout of :meth:`mmplan.result.Result.columns`)."""
    names = ["t"]
    for name in coordinate_names:
        names += [name, f"{name}_dot", f"{name}_ddot"]
    names += [f"e_{i + 1}" for i in range(m)] + [f"d_{i + 1}" for i in range(m)]
    return names + ["manipulability", "wheel_speed_norm", "constraint_residual"]


@dataclass(frozen=True)
class SavedRun:
    """A run folder read back: its series, ``summary.json`` and config text."""

    directory: Path
    series: RunSeries
    summary: dict[str, Any]
    loaded: LoadedTaskFile
    config_text: str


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
    cfg = loaded.config
    planner = Planner.from_task_file(loaded)
    coordinates = planner.model.coordinate_names
    components = tuple(planner.task.component_names)
    m = len(components)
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
    col = {name: i for i, name in enumerate(header)}
    series = RunSeries(
        label=label or cfg.name or directory.name,
        generator=str(summary.get("generator", cfg.generator.type)),
        t=table[:, 0],
        wheel_speed_norm=table[:, col["wheel_speed_norm"]],
        manipulability=table[:, col["manipulability"]],
        error=table[:, [col[f"e_{i + 1}"] for i in range(m)]],
        reference=table[:, [col[f"d_{i + 1}"] for i in range(m)]],
        platform_xy=table[:, [col[cfg.platform.x], col[cfg.platform.y]]],
        component_names=components,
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
    return SavedRun(directory, series, summary, loaded, config_path.read_text())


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
