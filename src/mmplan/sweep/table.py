"""The results of a sweep: a journal written as points finish, and the table.

- ``journal.jsonl``: one JSON object per finished point (its key, status, error and
  every summary metric), appended and flushed as each point finishes, so a sweep that is
  killed loses at most the points still running; a torn last line is ignored. A later
  line for the same key replaces an earlier one.
- ``results.parquet`` and ``results.csv``: one row per point of the sweep, in point
  order: ``point``, ``key``, the swept parameters, ``status``, ``error``, then every
  ``summary.json`` metric (a nested mapping flattened to dotted columns, a list written
  as JSON text; a metric a run does not have is null / empty). Both are rewritten
  atomically while the sweep runs (at most every :data:`FLUSH_INTERVAL_S`) and at its end.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ..exceptions import RunFileError
from ..output import write_atomic

JOURNAL = "journal.jsonl"
MANIFEST = "sweep.json"
PARQUET = "results.parquet"
CSV = "results.csv"
FLUSH_INTERVAL_S = 2.0

#: Columns in front of the parameters, and right after them.
LEAD_COLUMNS = ("point", "key")
STATUS_COLUMNS = ("status", "error")
#: summary.json entries that are not metrics of the run (the file's own path) or are
#: already a column (its message is ``error``).
SKIPPED_SUMMARY = ("config", "status", "message")


def journal_row(key: str, summary: Mapping[str, Any]) -> dict[str, Any]:
    """The journal entry of a finished point: ``key``, ``status``, ``error`` and its
    metrics, flattened (:func:`flatten`)."""
    row: dict[str, Any] = {
        "key": key,
        "status": summary.get("status"),
        "error": summary.get("message") or "",
    }
    metrics = {k: v for k, v in summary.items() if k not in SKIPPED_SUMMARY}
    row.update(flatten(metrics))
    return row


def flatten(mapping: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}, "w": ["x"]}`` -> ``{"a.b": 1, "w": '["x"]'}``; non-finite
    floats become None (they never reach a file)."""
    flat: dict[str, Any] = {}
    for key, value in mapping.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + "."))
        elif isinstance(value, (list, tuple)):
            flat[name] = json.dumps(value, allow_nan=False) if value else ""
        elif isinstance(value, float) and not math.isfinite(value):
            flat[name] = None
        else:
            flat[name] = value
    return flat


class Journal:
    """``journal.jsonl`` of a sweep folder, opened for appending."""

    def __init__(self, folder: Path):
        self.path = Path(folder) / JOURNAL
        self.rows = read_journal(self.path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._handle = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 (closed by close)

    def append(self, row: dict[str, Any]) -> None:
        """Record a finished point (written through to the file at once)."""
        self._handle.write(json.dumps(row, allow_nan=False) + "\n")
        self._handle.flush()
        self.rows[row["key"]] = row

    def sync(self) -> None:
        """Flush the journal to disk (``fsync``)."""
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        if not self._handle.closed:
            self.sync()
            self._handle.close()


def read_journal(path: Path) -> dict[str, dict[str, Any]]:
    """``{key: row}`` of a journal (empty when there is none); lines that do not parse
    (a sweep killed while writing one) are skipped."""
    rows: dict[str, dict[str, Any]] = {}
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        return rows
    for line in text.splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and isinstance(row.get("key"), str):
            rows[row["key"]] = row
    return rows


def table_rows(
    points: Sequence[Any], done: Mapping[str, Mapping[str, Any]]
) -> list[dict[str, Any]]:
    """One row per point that has a journal entry, in point order: ``point``, ``key``,
    the parameters, then the entry (``status``, ``error``, metrics)."""
    rows = []
    for point in points:
        entry = done.get(point.key)
        if entry is None:
            continue
        row: dict[str, Any] = {"point": point.index, "key": point.key}
        row.update({k: _param(v) for k, v in point.params.items()})
        row.update({k: v for k, v in entry.items() if k != "key"})
        rows.append(row)
    return rows


def _param(value: Any) -> Any:
    """A parameter as a table cell: lists as JSON text."""
    return json.dumps(value) if isinstance(value, (list, tuple, dict)) else value


def columns(rows: Iterable[Mapping[str, Any]], params: Sequence[str]) -> list[str]:
    """Column order: lead, parameters, status, then metrics in first-seen order."""
    fixed = [*LEAD_COLUMNS, *params, *STATUS_COLUMNS]
    seen = dict.fromkeys(fixed)
    for row in rows:
        for key in row:
            seen.setdefault(key)
    return list(seen)


def arrow_table(rows: Sequence[Mapping[str, Any]], params: Sequence[str]):
    """A :class:`pyarrow.Table` of ``rows``: a column of numbers is int64 if every value
    is an int, else float64; text is string; an all-null metric is float64."""
    import pyarrow as pa

    names = columns(rows, params)
    arrays = {}
    for name in names:
        values = [row.get(name) for row in rows]
        arrays[name] = pa.array(values, type=_arrow_type(values))
    return pa.table(arrays)


def _arrow_type(values: Sequence[Any]):
    import pyarrow as pa

    present = [v for v in values if v is not None]
    if not present:
        return pa.float64()
    if all(isinstance(v, bool) for v in present):
        return pa.bool_()
    if all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        return pa.int64()
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.float64()
    return pa.string()


def csv_text(rows: Sequence[Mapping[str, Any]], params: Sequence[str]) -> str:
    """The CSV of ``rows`` (header first; floats at full precision, null as empty)."""
    names = columns(rows, params)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    for row in rows:
        writer.writerow([_csv_cell(row.get(name)) for name in names])
    return buffer.getvalue()


def _csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_tables(folder: Path, rows: Sequence[Mapping[str, Any]], params: Sequence[str]) -> None:
    """Write ``results.parquet`` and ``results.csv`` atomically."""
    import pyarrow.parquet as pq

    folder = Path(folder)
    buffer = io.BytesIO()
    pq.write_table(arrow_table(rows, params), buffer)
    write_atomic(folder / PARQUET, buffer.getvalue())
    write_atomic(folder / CSV, csv_text(rows, params))


def read_table(folder: Path) -> list[dict[str, Any]]:
    """The rows of ``results.parquet`` as dicts (for ``mmplan plot`` and tests)."""
    import pyarrow.parquet as pq

    path = Path(folder) / PARQUET
    try:
        return pq.read_table(path).to_pylist()
    except (OSError, ValueError) as exc:
        raise RunFileError(path, f"cannot read the sweep's results: {exc}") from None
