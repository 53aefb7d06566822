"""The skeleton of mmplan's self-contained HTML pages (the ``report.html`` of ``compare``,
``vibration`` and ``sweep``): one stylesheet, one escape, one head and meta line."""

from __future__ import annotations

import html
from collections.abc import Sequence
from datetime import UTC, datetime
from typing import Any

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{margin-top:1.8em;border-bottom:1px solid #ddd}
.meta{color:#666}table{border-collapse:collapse;margin:.5em 0;font-size:.92em}
th,td{border:1px solid #ddd;padding:.25em .6em;text-align:left;vertical-align:top}
thead th{background:#f4f4f4}td.num{text-align:right;font-variant-numeric:tabular-nums}
td.ratio{color:#555;background:#fafafa}td.ok{color:#1e7b34;font-weight:600}
td.bad{color:#c0392b;font-weight:600}.swatch{display:inline-block;width:.8em;height:.8em;
margin-right:.4em;border-radius:2px;vertical-align:baseline}
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{color:#555;font-size:.9em}pre{background:#f7f7f7;padding:.6em;overflow-x:auto;
font-size:.85em}
"""


def escape(text: Any) -> str:
    """``str(text)`` with ``&``, ``<``, ``>`` and both quotes escaped (:func:`html.escape`)."""
    return html.escape(str(text), quote=True)


def generated(version: str = "") -> str:
    """``generated <UTC time>[ by mmplan <version>]`` for a page's meta line."""
    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    return f"generated {now}{' by mmplan ' + escape(version) if version else ''}"


def page(title: str, meta: str, sections: Sequence[str]) -> str:
    """The HTML text of a page: ``title`` (escaped here) as title and heading, the
    ``meta`` line (HTML) below it, then ``sections`` (HTML), one a line."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{escape(title)}</title>",
        f"<style>{CSS}</style></head><body>",
        f"<h1>{escape(title)}</h1>",
        f'<p class="meta">{meta}</p>',
        *sections,
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"
