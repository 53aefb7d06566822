"""``report.html`` of a comparison: one self-contained page (figures embedded as base64
PNG, no external file, script or font) that opens offline.

It holds the status of each run (a diverged run is marked, with its message), the
summary metrics of every ``summary.json`` side by side with the ratio of each run to the
first, the collision metrics (when a run has the collision limit on), the stage metrics
over the common comparison window (and why that window), the
figures, the timing and the resolved configuration of every run.

Every metric cell carries ``data-run``, ``data-key`` and ``data-value`` (the exact
value, ``repr`` of the float) so the page can be checked against the JSON files.
"""

from __future__ import annotations

import base64
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .collision.summary import COLLISION_ROWS, collision_rows
from .comparison import StageWindow, ratio, window_metric_labels, window_metrics
from .figures.style import generator_title, run_colors
from .formatting import format_value
from .html_page import escape, generated, page
from .series import RunSeries

SUMMARY_ROWS: tuple[tuple[str, str], ...] = (
    ("status", "status"),
    ("generator", "generator"),
    ("diverged_at", "diverged / stopped at [s]"),
    ("samples", "samples"),
    ("simulated_time_s", "simulated time [s]"),
    ("tracking_threshold", "tracking threshold [m]"),
    ("tracking_start_s", "tracking-stage start [s]"),
    ("tracking_error_max", "max \u2016e\u2016 in own tracking stage [m]"),
    ("tracking_error_rms", "rms \u2016e\u2016 in own tracking stage [m]"),
    ("wheel_speed_mean", "mean wheel-speed norm in own tracking stage [rad/s]"),
    ("wheel_speed_max", "max wheel-speed norm in own tracking stage [rad/s]"),
    ("manipulability_min", "min manipulability (sampled)"),
    ("manipulability_max", "max manipulability (sampled)"),
    ("constraint_residual_max", "max constraint residual \u2016A q'\u2016"),
    ("platform_stopped_at_s", "platform stopped from [s]"),
    ("final_error_norm", "final \u2016e\u2016 [m]"),
)
TIMING_ROWS: tuple[tuple[str, str], ...] = (
    ("wall_time_s", "wall time of the run [s]"),
    ("steps", "integration steps"),
    ("evaluations", "generator evaluations"),
    ("us_per_step", "wall time per step [\u00b5s]"),
    ("real_time_factor", "real-time factor (simulated / wall)"),
)
FIGURE_CAPTIONS = {
    "wheel_speed": "Figs. 2/3: wheel-speed norm of each run (stage 1 shaded).",
    "manipulability": "Figs. 4/5: manipulability of the arm.",
    "tracking_error": "Figs. 6/7: tracking-error components in the comparison window.",
    "tracking_error_log": "Figs. 6/7 on a log scale: |E_i| in the comparison window.",
    "plane": "Plane view: platform path, reference path and end-effector trace.",
    "joint_ranges": "Joint positions normalised to their ranges (0 and 1 are the limits).",
    "clearance": "Clearance: signed distance of the pairs that came closest (dashed: the "
    "security distances; gaps: beyond the detection distance).",
}


@dataclass(frozen=True)
class ReportRun:
    """What the report shows of one run.

    Attributes:
        series: The plotted series (for the window metrics).
        summary: The run's ``summary.json`` content.
        config_text: Its ``config.resolved.yaml``.
        directory: Its folder, relative to the report (for links), e.g. ``paper_eq13``.
    """

    series: RunSeries
    summary: Mapping[str, Any]
    config_text: str
    directory: str

    @property
    def label(self) -> str:
        return self.series.label


@dataclass(frozen=True)
class ReportTiming:
    """Wall times [s] of the comparison as a whole (each run's own are in its summary)."""

    runs_s: float | None = None
    figures_s: float | None = None
    extra: Mapping[str, str] = field(default_factory=dict)


def render_report(
    runs: Sequence[ReportRun],
    window: StageWindow,
    figures_png: Mapping[str, bytes],
    timing: ReportTiming | None = None,
    title: str = "mmplan comparison",
    version: str = "",
) -> str:
    """The HTML text of ``report.html``."""
    timing = timing or ReportTiming()
    colors = run_colors([r.series.generator for r in runs])
    meta = f"{escape(', '.join(r.label for r in runs))}; {generated(version)}."
    sections = [
        _status_section(runs, colors),
        _window_section(runs, window),
        _summary_section(runs),
        _collision_section(runs),
        _figures_section(figures_png),
        _timing_section(runs, timing),
        _config_section(runs),
    ]
    return page(title, meta, [s for s in sections if s])


def _cell(run: str, key: str, value: Any) -> str:
    data = "" if value is None else (repr(value) if isinstance(value, float) else str(value))
    css = "num" if isinstance(value, (int, float)) and not isinstance(value, bool) else "txt"
    return (
        f'<td class="{css}" data-run="{escape(run)}" data-key="{escape(key)}" '
        f'data-value="{escape(data)}">{escape(format_value(value))}</td>'
    )


def _ratio_cells(key: str, values: Sequence[Any], labels: Sequence[str]) -> str:
    cells = []
    for label, value in zip(labels[1:], values[1:], strict=True):
        r = ratio(value, values[0])
        text = "\u2013" if r is None else f"{r:.3g}"
        data = "" if r is None else repr(r)
        cells.append(
            f'<td class="num ratio" data-run="{escape(label)}" data-key="{escape(key)}" '
            f'data-ratio="{escape(data)}">{escape(text)}</td>'
        )
    return "".join(cells)


def _header(runs: Sequence[ReportRun], first: str = "metric") -> str:
    labels = [r.label for r in runs]
    cells = [f"<th>{escape(first)}</th>"] + [f"<th>{escape(label)}</th>" for label in labels]
    cells += [f"<th>ratio {escape(label)} / {escape(labels[0])}</th>" for label in labels[1:]]
    return "<thead><tr>" + "".join(cells) + "</tr></thead>"


def _status_section(runs: Sequence[ReportRun], colors: Sequence[str]) -> str:
    rows = []
    for run, color in zip(runs, colors, strict=True):
        s = run.summary
        status = str(s.get("status", run.series.status))
        badge = "ok" if status == "ok" else "bad"
        shown = f"{status}"
        if status != "ok":
            at = s.get("diverged_at")
            shown += f" at t = {at:.3f} s" if isinstance(at, (int, float)) else ""
            shown += f" (figures drawn up to the last of its {s.get('samples', '?')} samples)"
        warnings = "; ".join(str(w) for w in s.get("warnings", []) or [])
        rows.append(
            "<tr>"
            f'<td><span class="swatch" style="background:{color}"></span>{escape(run.label)}</td>'
            f"<td>{escape(generator_title(run.series.generator))}</td>"
            f'<td class="{badge}" data-run="{escape(run.label)}" data-key="status" '
            f'data-value="{escape(status)}">{escape(shown)}</td>'
            f"<td>{escape(s.get('message', '') or '')}"
            f"{escape('; ' + warnings if warnings else '')}</td>"
            f"<td>{escape(s.get('config', ''))}</td>"
            f"<td>{file_link(run.directory, 'trajectory.csv')}</td>"
            "</tr>"
        )
    return (
        "<h2>Runs</h2><table><thead><tr><th>run</th><th>generator</th><th>status</th>"
        "<th>message</th><th>task file</th><th>files</th></tr></thead><tbody>"
        + "".join(rows)
        + "</tbody></table>"
    )


def _metric_table(
    runs: Sequence[ReportRun],
    rows: Sequence[tuple[str, str]],
    values: Sequence[Mapping[str, Any]],
    css: str,
) -> str:
    labels = [r.label for r in runs]
    body = []
    for key, text in rows:
        vals = [v.get(key) for v in values]
        cells = "".join(_cell(label, key, v) for label, v in zip(labels, vals, strict=True))
        body.append(
            f'<tr><th scope="row">{escape(text)}</th>{cells}{_ratio_cells(key, vals, labels)}</tr>'
        )
    return f'<table class="{css}">{_header(runs)}<tbody>{"".join(body)}</tbody></table>'


def _window_section(runs: Sequence[ReportRun], window: StageWindow) -> str:
    metrics = [window_metrics(r.series, window) for r in runs]
    rows = window_metric_labels(runs[0].series.component_names)
    return (
        f'<h2>Tracking stage, common window</h2><p class="window" '
        f'data-start="{window.start_s!r}" data-end="{window.end_s!r}">Window '
        f"{window.start_s:.2f} s \u2264 t \u2264 {window.end_s:.2f} s: {escape(window.reason)}. "
        "Computed from each run's trajectory over this window.</p>"
        + _metric_table(runs, rows, metrics, "window-metrics")
    )


def _summary_section(runs: Sequence[ReportRun]) -> str:
    return (
        "<h2>Summary metrics (summary.json)</h2><p>Each run's own metrics; the "
        "tracking-stage ones cover that run's own tracking stage (none when its "
        "\u2016e\u2016 never stays below the threshold).</p>"
        + _metric_table(runs, SUMMARY_ROWS, [r.summary for r in runs], "summary-metrics")
    )


def _collision_section(runs: Sequence[ReportRun]) -> str:
    """The collision rows of every run (empty when no run has the collision limit on)."""
    if not any((r.summary.get("collision") or {}).get("enabled") for r in runs):
        return ""
    values = [collision_rows(dict(r.summary)) for r in runs]
    return (
        "<h2>Collision avoidance (summary.json collision)</h2><p>Signed distances of the "
        "pairs checked, sampled; a row is in force while its pair is within the detection "
        "distance and binding while it is active at the solution.</p>"
        + _metric_table(runs, COLLISION_ROWS, values, "collision-metrics")
    )


def _figures_section(figures_png: Mapping[str, bytes]) -> str:
    parts = ["<h2>Figures</h2>"]
    for name, png in figures_png.items():
        data = base64.b64encode(png).decode("ascii")
        caption = FIGURE_CAPTIONS.get(name, name)
        parts.append(
            f'<figure id="fig-{escape(name)}"><img alt="{escape(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{escape(caption)} '
            f"(figures/{escape(name)}.png, .svg)</figcaption></figure>"
        )
    return "\n".join(parts)


def _timing_section(runs: Sequence[ReportRun], timing: ReportTiming) -> str:
    table = _metric_table(runs, TIMING_ROWS, [r.summary for r in runs], "timing")
    notes = []
    if timing.runs_s is not None:
        notes.append(f"loading and running all task files: {timing.runs_s:.2f} s wall")
    if timing.figures_s is not None:
        notes.append(f"drawing the figures: {timing.figures_s:.2f} s")
    notes += [f"{k}: {v}" for k, v in timing.extra.items()]
    return "<h2>Timing</h2>" + table + (f"<p>{escape('; '.join(notes))}.</p>" if notes else "")


def _config_section(runs: Sequence[ReportRun]) -> str:
    parts = ["<h2>Configurations</h2>"]
    for run in runs:
        parts.append(f"<h3>{escape(run.label)}</h3><pre>{escape(run.config_text)}</pre>")
    return "\n".join(parts)


def file_link(directory: str, name: str) -> str:
    """An ``<a>`` to ``<directory>/<name>`` when ``directory`` is a plain relative path
    (no scheme, not absolute, no ``..``): percent-encoded and prefixed ``./``, so it can
    only be a file beside the report (a ``"dir": "javascript:alert(1)"`` in a
    compare.json someone sent is a folder name, never a script). Any other directory is
    shown as text, unlinked."""
    from pathlib import PurePosixPath
    from urllib.parse import quote

    text = escape(f"{directory}/")
    parts = PurePosixPath(directory).parts
    if not parts or PurePosixPath(directory).is_absolute() or ".." in parts or "\\" in directory:
        return text
    href = "./" + "/".join(quote(p, safe="") for p in (*parts, name))
    return f'<a href="{escape(href)}">{text}</a>'
