"""``report.html`` of ``mmplan vibration``: one self-contained page (figures inlined)
with each run's vibration metrics side by side, the ratio to the first run, the
compliant model and the configurations, in the style of ``mmplan compare``'s report."""

from __future__ import annotations

import base64
from collections.abc import Mapping, Sequence
from typing import Any

from ..formatting import format_value
from ..html_page import escape, generated, page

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
    title = "mmplan vibration: " + " vs ".join(labels)
    head = "".join(f"<th>{escape(label)}</th>" for label in labels)
    ratio_head = "".join(f"<th>{escape(label)} / {escape(labels[0])}</th>" for label in labels[1:])
    rows = []
    for key in REPORT_KEYS:
        cells = "".join(f'<td class="num">{escape(_value(r.get(key)))}</td>' for r in runs)
        ratios = ""
        for r in runs[1:]:
            a, b = runs[0].get(key), r.get(key)
            ratio = b / a if isinstance(a, float) and isinstance(b, float) and a != 0 else None
            ratios += f'<td class="num ratio">{format_value(ratio)}</td>'
        rows.append(f"<tr><th>{escape(key)}</th>{cells}{ratios}</tr>")
    contacts = []
    for r in runs:
        items = "".join(
            f"<tr><td>{escape(c['name'])}</td><td class='num'>{escape(_value(c['point_m']))}</td>"
            f"<td class='num'>{format_value(c['stiffness_n_per_m'])}</td>"
            f"<td class='num'>{format_value(c['damping_n_s_per_m'])}</td></tr>"
            for c in r["contacts"]
        )
        contacts.append(
            f"<h3>{escape(r['name'])}</h3><table><thead><tr><th>contact</th><th>point in the "
            "chassis frame [m]</th><th>k [N/m]</th><th>c [N s/m]</th></tr></thead>"
            f"<tbody>{items}</tbody></table>"
        )
    figures = "".join(
        f'<figure><img alt="{escape(name)}" src="data:image/png;base64,'
        f'{base64.b64encode(png).decode()}"><figcaption>{escape(name)}</figcaption></figure>'
        for name, png in figures_png.items()
    )
    config_parts = "".join(
        f"<h3>{escape(label)}</h3><pre>{escape(text)}</pre>"
        for label, text in zip(labels, configs, strict=True)
    )
    meta = (
        f"{generated(version)}. The end-effector vibration u is the compliant model's "
        "end-effector position less the rigid plan's, less the static sag at the start. "
        f"Window: {escape(window_reason)}."
    )
    sections = [
        "<h2>Vibration metrics</h2>",
        f"<table><thead><tr><th>metric</th>{head}{ratio_head}</tr></thead>"
        f"<tbody>{''.join(rows)}</tbody></table>",
        "<h2>Figures</h2>",
        figures,
        "<h2>Compliant model</h2>",
        "".join(contacts),
        "<h2>Configurations</h2>",
        config_parts,
    ]
    return page(title, meta, sections)
