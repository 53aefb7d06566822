"""Rendering figures to PNG / SVG bytes and writing them atomically."""

from __future__ import annotations

import io
from collections.abc import Iterable, Mapping
from pathlib import Path

from matplotlib.figure import Figure

from ..output import write_atomic

FORMATS = ("png", "svg")


def render(figure: Figure, fmt: str = "png") -> bytes:
    """The figure encoded as ``fmt`` (``png`` or ``svg``) at the figure's dpi, cropped to
    its drawn content (so no label is cut). SVG metadata carry no date."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown figure format {fmt!r}, expected one of {FORMATS}")
    buffer = io.BytesIO()
    metadata = {"Date": None} if fmt == "svg" else {}
    figure.savefig(buffer, format=fmt, metadata=metadata, bbox_inches="tight", pad_inches=0.08)
    return buffer.getvalue()


def save_figures(
    figures: Mapping[str, Figure], out_dir: Path, formats: Iterable[str] = ("png",)
) -> dict[str, dict[str, Path]]:
    """Write ``<out_dir>/<name>.<fmt>`` for every figure and format.

    Returns ``{name: {fmt: path}}``; the PNG bytes can be read back from the files."""
    out_dir = Path(out_dir)
    written: dict[str, dict[str, Path]] = {}
    for name, figure in figures.items():
        written[name] = {}
        for fmt in formats:
            path = out_dir / f"{name}.{fmt}"
            write_atomic(path, render(figure, fmt))
            written[name][fmt] = path
    return written
