"""``report.html`` of ``mmplan vibration``: one self-contained page (figures inlined)
with each run's vibration metrics side by side, the ratio to the first run, the
compliant model and the configurations, in the style of ``mmplan compare``'s report."""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from typing import Any

from ..report import _CSS, format_value

#: Rows of the metrics table, in order.
REPORT_KEYS = (
    "generator",
    "status",
    "plan_status",
    "window_s",
    "ee_vibration_rms_m",
    "ee_vibration_peak_m",
    "ee_vibration_std_m",
    "dominant_frequency_hz",
    "ee_vibration_rms_whole_m",
    "ee_vibration_peak_whole_m",
    "ee_sag_m",
    "contact_force_min_n",
    "lift_off_s",
    "modes_hz",
    "supported_mass_kg",
    "dt_s",
    "steps",
    "wall_time_s",
)


def _e(text: Any) -> str:
    return html.escape(str(text))


def _value(value: Any) -> str:
    if isinstance(value, list):
        return ", ".join(format_value(v) for v in value)
    return format_value(value)


def render_vibration_report(
    runs: Sequence[Mapping[str, Any]],
    configs: Sequence[str],
    figures_png: Mapping[str, bytes],
    window_reason: str,
    version: str = "",
) -> str:
    """HTML text of the report: ``runs`` the entries of ``vibration.json``."""
    labels = [r["name"] for r in runs]
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    title = "mmplan vibration: " + " vs ".join(labels)
    head = "".join(f"<th>{_e(label)}</th>" for label in labels)
    ratio_head = "".join(f"<th>{_e(label)} / {_e(labels[0])}</th>" for label in labels[1:])
    rows = []
    for key in REPORT_KEYS:
        cells = "".join(f'<td class="num">{_e(_value(r.get(key)))}</td>' for r in runs)
        ratios = ""
        for r in runs[1:]:
            a, b = runs[0].get(key), r.get(key)
            ratio = b / a if isinstance(a, float) and isinstance(b, float) and a != 0 else None
            ratios += f'<td class="num ratio">{format_value(ratio)}</td>'
        rows.append(f"<tr><th>{_e(key)}</th>{cells}{ratios}</tr>")
    contacts = []
    for r in runs:
        items = "".join(
            f"<tr><td>{_e(c['name'])}</td><td class='num'>{_e(_value(c['point_m']))}</td>"
            f"<td class='num'>{format_value(c['stiffness_n_per_m'])}</td>"
            f"<td class='num'>{format_value(c['damping_n_s_per_m'])}</td></tr>"
            for c in r["contacts"]
        )
        contacts.append(
            f"<h3>{_e(r['name'])}</h3><table><thead><tr><th>contact</th><th>point in the "
            "chassis frame [m]</th><th>k [N/m]</th><th>c [N s/m]</th></tr></thead>"
            f"<tbody>{items}</tbody></table>"
        )
    figures = "".join(
        f'<figure><img alt="{_e(name)}" src="data:image/png;base64,'
        f'{base64.b64encode(png).decode()}"><figcaption>{_e(name)}</figcaption></figure>'
        for name, png in figures_png.items()
    )
    config_parts = "".join(
        f"<h3>{_e(label)}</h3><pre>{_e(text)}</pre>"
        for label, text in zip(labels, configs, strict=True)
    )
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>",
        f"<h1>{_e(title)}</h1>",
        f'<p class="meta">generated {now}{" by mmplan " + _e(version) if version else ""}. '
        "The end-effector vibration u is the compliant model's end-effector position less the "
        "rigid plan's, less the static sag at the start. Window: "
        f"{_e(window_reason)}.</p>",
        "<h2>Vibration metrics</h2>",
        f"<table><thead><tr><th>metric</th>{head}{ratio_head}</tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table>",
        "<h2>Figures</h2>",
        figures,
        "<h2>Compliant model</h2>",
        "".join(contacts),
        "<h2>Configurations</h2>",
        config_parts,
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"
