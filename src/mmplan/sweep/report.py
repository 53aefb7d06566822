"""``report.html`` of a sweep: one self-contained page (figures embedded as base64 PNG,
no external file, script or font) that opens offline, like ``mmplan compare``'s.

It holds the sweep's definition (task file, ``--set`` axes, points, random seed), the
status count, every point that did not end ``ok`` with its message, the figures of each
metric against each swept parameter (:mod:`.figures`) and the results table (the
parameters, status and key metrics of each point; every column is in
``results.parquet`` / ``results.csv``). Table cells carry ``data-point``, ``data-key``
and ``data-value`` (``repr`` of a float) so the page can be checked against the table.

:func:`write_sweep_report` draws and writes it; :func:`redraw_sweep` does the same from
a sweep folder's ``sweep.json`` and ``results.parquet`` (``mmplan plot DIR``).
"""

from __future__ import annotations

import base64
import io
import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..exceptions import RunFileError
from ..formatting import format_value
from ..html_page import escape, generated, page
from ..output import write_atomic
from .table import MANIFEST, read_table

REPORT = "report.html"
FIGURES = "figures"
#: Rows shown in the page's table (all rows are in results.parquet / .csv).
MAX_TABLE_ROWS = 2000
#: Metrics shown in the page's table, when the table has them.
TABLE_METRICS = (
    "tracking_start_s",
    "tracking_error_max",
    "tracking_error_rms",
    "wheel_speed_mean",
    "wheel_speed_max",
    "manipulability_min",
    "platform_stopped_at_s",
    "final_error_norm",
    "diverged_at",
    "wall_time_s",
)


def write_sweep_report(
    out: Path, manifest: Mapping[str, Any], rows: Sequence[Mapping[str, Any]]
) -> dict[str, Any]:
    """Figures (``figures/sweep_<key>.png``) and ``report.html`` of a sweep, in ``out``."""
    from .figures import build_sweep_figures

    started = time.perf_counter()
    params = list(manifest["parameters"])
    figures = build_sweep_figures(rows, params, grid=manifest.get("random") is None)
    png, written = {}, {}
    for name, figure in figures.items():
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png")  # fixed margins (no tight bbox: one draw)
        png[name] = buffer.getvalue()
        written[name] = {"png": Path(out) / FIGURES / f"{name}.png"}
        write_atomic(written[name]["png"], png[name])
    figures_s = time.perf_counter() - started
    text = render_sweep_report(manifest, rows, png, figures_s, Path(out))
    write_atomic(Path(out) / REPORT, text)
    return {"report": Path(out) / REPORT, "figures": written}


def redraw_sweep(directory: Path, out: Path | None = None) -> dict[str, Any]:
    """Redraw a sweep folder's figures and report from ``sweep.json`` and
    ``results.parquet`` (in ``out``, default the folder itself)."""
    path = Path(directory) / MANIFEST
    try:
        manifest = json.loads(path.read_text())
        if not isinstance(manifest.get("parameters"), list):
            raise KeyError("parameters")
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, KeyError, AttributeError) as exc:
        raise RunFileError(path, f"not a sweep manifest: {exc}") from None
    rows = read_table(Path(directory))
    return write_sweep_report(Path(out or directory), manifest, rows)


def render_sweep_report(
    manifest: Mapping[str, Any],
    rows: Sequence[Mapping[str, Any]],
    figures_png: Mapping[str, bytes],
    figures_s: float | None = None,
    out: Path | None = None,
) -> str:
    """The HTML text of a sweep's ``report.html``."""
    title = f"mmplan sweep: {Path(str(manifest.get('task', ''))).name}"
    meta = f"{len(rows)} points; {generated(manifest.get('mmplan', ''))}."
    sections = [
        _definition_section(manifest),
        _status_section(rows, manifest),
        _figures_section(figures_png, list(manifest["parameters"])),
        _table_section(rows, list(manifest["parameters"]), out),
        _timing_section(manifest, figures_s),
    ]
    return page(title, meta, sections)


def _definition_section(manifest: Mapping[str, Any]) -> str:
    items = [f"<li>task file: <code>{escape(manifest.get('task'))}</code></li>"]
    for axis in manifest.get("axes", []):
        values = ", ".join(format_value(v) for v in axis.get("values", []))
        items.append(f"<li><code>--set {escape(axis.get('set'))}</code>: {escape(values)}</li>")
    if manifest.get("random") is not None:
        items.append(
            f"<li>{escape(manifest['random'])} random points, seed {escape(manifest.get('seed'))} "
            "(listed values drawn uniformly, a linspace axis uniformly over its span)</li>"
        )
    else:
        items.append(f"<li>Cartesian product: {escape(manifest.get('points'))} points</li>")
    return "<h2>Sweep</h2><ul>" + "".join(items) + "</ul>"


def _status_section(rows: Sequence[Mapping[str, Any]], manifest: Mapping[str, Any]) -> str:
    counts: dict[str, int] = {}
    for row in rows:
        counts[str(row.get("status"))] = counts.get(str(row.get("status")), 0) + 1
    total = manifest.get("points")
    missing = "" if total is None or total == len(rows) else f"; {total - len(rows)} not run yet"
    summary = ", ".join(f"{n} {status}" for status, n in sorted(counts.items()))
    parts = [f"<h2>Status</h2><p>{escape(summary or 'no point run')}{escape(missing)}.</p>"]
    bad = [row for row in rows if row.get("status") != "ok"]
    if bad:
        params = list(manifest["parameters"])
        head = "".join(f"<th>{escape(h)}</th>" for h in ["point", *params, "status", "error"])
        body = []
        for row in bad[:MAX_TABLE_ROWS]:
            cells = [row.get("point"), *(row.get(p) for p in params), row.get("status")]
            body.append(
                "<tr>"
                + "".join(f"<td>{escape(format_value(c))}</td>" for c in cells)
                + f'<td class="bad">{escape(row.get("error", ""))}</td></tr>'
            )
        parts.append(
            f'<table id="not-ok"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody>'
            "</table>"
        )
    return "\n".join(parts)


def _figures_section(figures_png: Mapping[str, bytes], params: Sequence[str]) -> str:
    from .figures import figure_name

    keys = {figure_name(p): p for p in params}
    parts = ["<h2>Figures</h2>"]
    if not figures_png:
        parts.append("<p>None: no swept key takes more than one value.</p>")
    for name, png in figures_png.items():
        data = base64.b64encode(png).decode("ascii")
        caption = f"Every metric against {keys.get(name, name)}"
        parts.append(
            f'<figure id="fig-{escape(name)}"><img alt="{escape(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{escape(caption)} '
            f"(figures/{escape(name)}.png)</figcaption></figure>"
        )
    return "\n".join(parts)


def _table_section(
    rows: Sequence[Mapping[str, Any]], params: Sequence[str], out: Path | None
) -> str:
    present = {k for row in rows for k in row}
    metrics = [m for m in TABLE_METRICS if m in present]
    names = ["point", *params, "status", *metrics, "key"]
    head = "".join(f"<th>{escape(n)}</th>" for n in names)
    body = []
    for row in rows[:MAX_TABLE_ROWS]:
        cells = []
        for name in names:
            value = row.get(name)
            data = (
                "" if value is None else (repr(value) if isinstance(value, float) else str(value))
            )
            css = (
                "num" if isinstance(value, (int, float)) and not isinstance(value, bool) else "txt"
            )
            if name == "status":
                css = "ok" if value == "ok" else "bad"
            shown = escape(format_value(value))
            if name == "key" and out is not None and (out / "runs" / str(value)).is_dir():
                shown = f'<a href="runs/{shown}/">{shown}</a>'  # a --keep-runs run folder
            cells.append(
                f'<td class="{css}" data-point="{escape(row.get("point"))}" '
                f'data-key="{escape(name)}" '
                f'data-value="{escape(data)}">{shown}</td>'
            )
        body.append("<tr>" + "".join(cells) + "</tr>")
    note = (
        f" The first {MAX_TABLE_ROWS} of {len(rows)} rows are shown."
        if len(rows) > MAX_TABLE_ROWS
        else ""
    )
    return (
        "<h2>Results</h2><p>Key metrics of each point; every summary.json metric is in "
        f"results.parquet and results.csv.{escape(note)}</p>"
        f'<table id="results"><thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody>'
        "</table>"
    )


def _timing_section(manifest: Mapping[str, Any], figures_s: float | None) -> str:
    notes = []
    if manifest.get("backend"):
        notes.append(f"ran on {manifest['backend']}")
    if manifest.get("wall_time_s") is not None:
        notes.append(f"last sweep call: {manifest['wall_time_s']:.2f} s wall")
    if figures_s is not None:
        notes.append(f"drawing the figures: {figures_s:.2f} s")
    return "<h2>Timing</h2>" + (f"<p>{escape('; '.join(notes))}.</p>" if notes else "")
