"""Colours, names and units shared by every figure, so a generator looks the same in all.

Eq. (13) is drawn in red and Eq. (20) in blue in every figure; a run whose generator is
already taken by an earlier run of the same comparison gets the next colour of
:data:`EXTRA_COLORS`.
"""

from __future__ import annotations

from collections.abc import Sequence

GENERATOR_COLORS = {"eq13": "#c0392b", "eq20": "#1f5fa8"}
EXTRA_COLORS = ("#2e8b57", "#8e44ad", "#d68910", "#17a2b8", "#7f8c8d", "#e84393")
GENERATOR_TITLES = {
    "eq13": "Eq. (13) pseudo-inverse",
    "eq20": "Eq. (20) vibration reduction",
}
REFERENCE_COLOR = "#444444"
DIVERGED_COLOR = "#e67e22"
STAGE_SHADE = "#f2f2f2"
DPI = 110


def generator_title(generator: str) -> str:
    """``Eq. (13) pseudo-inverse`` for ``eq13``; an unknown name as it is."""
    return GENERATOR_TITLES.get(generator, generator)


def run_colors(generators: Sequence[str]) -> list[str]:
    """One colour per run: the generator's own colour for its first run, then extras."""
    used: set[str] = set()
    extras = iter(EXTRA_COLORS * (len(generators) // len(EXTRA_COLORS) + 1))
    colors = []
    for generator in generators:
        color = GENERATOR_COLORS.get(generator)
        if color is None or color in used:
            color = next(c for c in extras if c not in used)
        used.add(color)
        colors.append(color)
    return colors


def length_unit(power: int) -> str:
    """``m``, ``m²``, ``m³`` ...: the unit of a product of ``power`` lengths."""
    superscripts = {2: "²", 3: "³", 4: "⁴", 5: "⁵", 6: "⁶"}
    if power <= 0:
        return "-"
    if power == 1:
        return "m"
    return "m" + superscripts.get(power, f"^{power}")
