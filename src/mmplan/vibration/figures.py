"""Figures of ``mmplan vibration``: the end-effector vibration over time and its
spectrum, every run overlaid in its generator's colour (Eq. (13) red, Eq. (20) blue)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..figures.style import DPI, STAGE_SHADE, generator_title, run_colors
from .metrics import spectrum, window_mask


def vibration_figures(entries: Sequence[Any], window: tuple[float, float]) -> dict[str, Any]:
    """``{"vibration_time": Figure, "vibration_psd": Figure}`` of ``entries``
    (:class:`mmplan.commands.vibration.VibrationEntry`), the tracking-stage ``window`` [s]
    shaded on the time plot; the PSD is of the window."""
    from matplotlib.figure import Figure

    colors = run_colors([e.generator for e in entries])
    time_fig = Figure(figsize=(8.0, 4.2), dpi=DPI)
    ax = time_fig.add_subplot(1, 1, 1)
    ax.axvspan(window[0], window[1], color=STAGE_SHADE, zorder=0, label="tracking stage")
    for e, color in zip(entries, colors, strict=True):
        d = e.dynamic
        ax.plot(
            d.t,
            1e3 * np.linalg.norm(d.deviation, axis=1),
            color=color,
            lw=0.8,
            label=f"{e.label} ({generator_title(e.generator)})",
        )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("‖u‖: end-effector vibration [mm]")
    if any(np.any(np.linalg.norm(e.dynamic.deviation, axis=1) > 0) for e in entries):
        ax.set_yscale("log")
    ax.set_title("End-effector deviation from the rigid plan (compliant chassis, rough floor)")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    psd_fig = Figure(figsize=(8.0, 4.2), dpi=DPI)
    ax2 = psd_fig.add_subplot(1, 1, 1)
    for e, color in zip(entries, colors, strict=True):
        d = e.dynamic
        f, p = spectrum(d.deviation[window_mask(d.t, window)], d.dt)
        keep = (f > 0) & (f <= 60.0)
        if np.any(keep):
            ax2.semilogy(
                f[keep],
                p[keep],
                color=color,
                lw=0.9,
                label=f"{e.label}: dominant {e.metrics['dominant_frequency_hz'] or 0:.2f} Hz",
            )
    ax2.set_xlabel("frequency [Hz]")
    ax2.set_ylabel("PSD of u [m²/Hz]")
    ax2.set_title(f"Welch spectrum of the vibration, t in [{window[0]:.2f}, {window[1]:.2f}] s")
    if ax2.get_legend_handles_labels()[0]:
        ax2.legend(loc="upper right", fontsize=8)
    ax2.grid(True, which="both", alpha=0.3)
    return {"vibration_time": time_fig, "vibration_psd": psd_fig}
