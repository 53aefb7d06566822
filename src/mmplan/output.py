"""Writing a run's files atomically: ``trajectory.csv``, ``summary.json``, the config.

Each file is written to a temporary name in the output folder and renamed into place, so
a reader never sees half a file; non-finite numbers never reach a file (a run stops at
its divergence, and the summary holds None where a metric does not exist).
"""

from __future__ import annotations

import io
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from .exceptions import OutputError
from .result import Result


def unusable_folder(folder: Path, need_write_access: bool = False) -> Path | None:
    """The nearest existing one of ``folder`` and its parents if it cannot hold output
    (it is not a folder, or, with ``need_write_access``, it is not writable); None when
    the output can be created there."""
    for candidate in (folder, *folder.parents):
        if candidate.exists():
            usable = candidate.is_dir() and (
                not need_write_access or os.access(candidate, os.W_OK | os.X_OK)
            )
            return None if usable else candidate
    return None


def write_atomic(path: Path, content: str | bytes) -> None:
    """Write ``content`` to ``path`` through a temporary file and ``os.replace``, with the
    permissions a plain ``open`` would give (0666 less the umask). A path that cannot be
    written (a folder in the way, a parent that is a file, no permission) raises
    OutputError naming it."""
    path = Path(path)
    blocker = unusable_folder(path.parent)
    if blocker is not None:
        raise OutputError(f"{path}: cannot write: {blocker} is a file, not a folder")
    try:
        if path.is_dir():
            raise IsADirectoryError(21, "is a folder", str(path))
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
    try:
        if isinstance(content, bytes):
            with os.fdopen(fd, "wb") as handle:
                handle.write(content)
        else:
            with os.fdopen(fd, "w", newline="") as handle:
                handle.write(content)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}") from None
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def trajectory_csv(result: Result) -> str:
    """The CSV text of a run, one row per sample (full double precision)."""
    names, table = result.columns()
    if not np.all(np.isfinite(table)):
        raise ValueError("refusing to write non-finite values to trajectory.csv")
    buffer = io.StringIO()
    buffer.write(",".join(names) + "\n")
    np.savetxt(buffer, table, delimiter=",", fmt="%.17g")
    return buffer.getvalue()


def write_run(
    out_dir: Path, result: Result, summary: dict[str, Any], resolved_config: str
) -> list[Path]:
    """Write the three files of a run into ``out_dir``; returns their paths."""
    out_dir = Path(out_dir)
    files = {
        "trajectory.csv": trajectory_csv(result),
        "summary.json": json.dumps(summary, indent=2, allow_nan=False) + "\n",
        "config.resolved.yaml": resolved_config,
    }
    paths = []
    for name, text in files.items():
        write_atomic(out_dir / name, text)
        paths.append(out_dir / name)
    return paths


def read_trajectory(path: Path) -> tuple[list[str], np.ndarray]:
    """Column names and the (N, C) table of a ``trajectory.csv``."""
    with open(path) as handle:
        header = handle.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, table
