"""Helpers shared by subcommands: exit codes, loading a planner, run names, printing a
summary."""

from __future__ import annotations

import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..config import LoadedTaskFile, load_task_file
from ..exceptions import ConfigError, MmplanError
from ..exit_codes import EXIT_DIVERGED, EXIT_ERROR, EXIT_INVALID, EXIT_OK
from ..formatting import format_value as _format_value
from ..output import unusable_folder
from ..planner import Planner

__all__ = [
    "EXIT_DIVERGED",
    "EXIT_ERROR",
    "EXIT_INVALID",
    "EXIT_OK",
    "PLAIN_NAME",
    "SUMMARY_KEYS",
    "check_out_dir",
    "collision_line",
    "default_out_dir",
    "format_value",
    "limits_line",
    "load_planner",
    "plural",
    "print_summary",
    "unique_labels",
    "view_obstacles",
]


def load_planner(config: Path) -> tuple[LoadedTaskFile, Planner]:
    """Validate a task file and build its planner, printing its notes as warnings."""
    loaded = load_task_file(config)
    planner = Planner.from_task_file(loaded)
    path = str(loaded.path) if loaded.path else None
    for note in planner.notes:
        print(f"warning: {path}: {note}", file=sys.stderr)
    return loaded, planner


def view_obstacles(loaded: LoadedTaskFile) -> dict[str, Any]:
    """``obstacles`` and ``obstacle_folder`` of :meth:`mmplan.viewer.ViewRun.from_planner`:
    the task file's obstacles (none when it has no ``obstacles`` section) and its folder,
    where mesh obstacles lie."""
    return {
        "obstacles": tuple(getattr(loaded.config, "obstacles", None) or ()),
        "obstacle_folder": str(Path(loaded.path).parent) if loaded.path else ".",
    }


def check_out_dir(path: Path) -> Path:
    """Fail early (before any planning) when ``path`` cannot be an output folder: it is an
    existing file, or a parent of it is a file, or it is not writable."""
    path = Path(path)
    blocker = unusable_folder(path, need_write_access=True)
    if blocker is not None:
        if not blocker.is_dir():
            raise MmplanError(f"--out {path}: {blocker} exists and is not a folder")
        raise MmplanError(f"--out {path}: {blocker} is not writable")
    return path


#: A run name that is a plain file name (the pattern of the task file's ``name``).
PLAIN_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")


def default_out_dir(config: Path, name: str | None) -> Path:
    """``out/<task name>`` (the task file's ``name``, else its stem); a stem that is no
    plain file name (``...yaml`` has the stem ``..``) is a ConfigError asking for
    ``name:``, never a folder outside ``out/``."""
    run_name = name or config.stem
    if not PLAIN_NAME.match(run_name) or run_name in (".", ".."):
        raise ConfigError(
            f"the file name gives the run name {run_name!r}, which is not a plain file name; "
            "set name: in the task file or give --out",
            str(config),
            "name",
        )
    return Path("out") / run_name


def format_value(value: object) -> str:
    """A metric in a terminal table: :func:`mmplan.formatting.format_value`, ``-`` when
    missing."""
    return _format_value(value, missing="-")


def plural(count: int, noun: str) -> str:
    """``1 run``, ``2 runs``."""
    return f"{count} {noun}{'' if count == 1 else 's'}"


def unique_labels(names: Sequence[str]) -> list[str]:
    """File-system-safe, unique run labels (characters other than ``A-Za-z0-9._-`` are
    replaced by ``_``; ``-2``, ``-3`` ... appended to repeats)."""
    seen: dict[str, int] = {}
    labels = []
    for name in names:
        base = re.sub(r"[^A-Za-z0-9._-]", "_", name).strip(".") or "run"
        count = seen.get(base, 0) + 1
        seen[base] = count
        labels.append(base if count == 1 else f"{base}-{count}")
    return labels


SUMMARY_KEYS = (
    "status",
    "generator",
    "steps",
    "us_per_step",
    "real_time_factor",
    "tracking_start_s",
    "tracking_error_max",
    "tracking_error_rms",
    "tracking_first_reached_s",
    "tracking_error_max_after_first_reach",
    "wheel_speed_mean",
    "wheel_speed_max",
    "manipulability_min",
    "constraint_residual_max",
    "platform_stopped_at_s",
)


def print_summary(summary: dict) -> None:
    width = max(len(k) for k in SUMMARY_KEYS)
    for key in SUMMARY_KEYS:
        print(f"  {key:<{width}}  {format_value(summary.get(key))}")
    limits = summary.get("limits")
    if limits:
        print(f"  {'limits':<{width}}  {limits_line(limits)}")
    collision = summary.get("collision")
    if collision and collision.get("enabled"):
        print(f"  {'collision':<{width}}  {collision_line(collision)}")


def limits_line(limits: dict) -> str:
    """One line of summary.json's ``limits``: worst margins, bounds touched, relaxation."""
    if not limits.get("enabled"):
        return "off"
    parts = []
    for kind in ("position", "velocity"):
        worst = limits.get(kind)
        if worst:
            parts.append(f"{kind} margin {worst['margin']:.3g} ({worst['joint']})")
    touched = limits.get("bounds_touched") or {}
    parts.append(f"{len(touched)} joint(s) held at a bound")
    relaxed = limits.get("task_relaxation")
    parts.append(
        "task rows exact"
        if relaxed is None
        else f"task relaxed {relaxed['time_s']:g} s (max slack {relaxed['slack_max']:.3g})"
    )
    return "; ".join(parts)


def collision_line(entry: dict[str, Any] | None) -> str:
    """One line of summary.json's ``collision``: closest pair, pairs, rows, events."""
    if not entry or not entry.get("enabled"):
        return "off"
    closest = entry.get("min_distance")
    parts = [
        "no pair within the detection distance"
        if closest is None
        else f"min distance {1e3 * closest['distance']:.3g} mm ({closest['pair']} at "
        f"{closest['t']:g} s)"
    ]
    parts.append(f"{entry.get('pairs_checked', 0)} pairs checked")
    parts.append(
        f"rows in force {entry.get('active_time_s', 0.0):g} s, "
        f"binding {entry.get('binding_time_s', 0.0):g} s"
    )
    counts = entry.get("event_counts") or {}
    parts.append(
        f"{counts.get('entering_too_fast', 0)} entering too fast, "
        f"{counts.get('task_relaxed', 0)} task relaxed"
    )
    return "; ".join(parts)
