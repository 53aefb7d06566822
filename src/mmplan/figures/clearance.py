"""The clearance figure: signed distance [m] against time [s] of the collision pairs that
came closest, one panel per run with the collision limit on.

Each panel draws the :data:`mmplan.collision.summary.CLOSEST_PAIRS` pairs with the
smallest sampled distance (gid ``<run label>/clearance/<pair>``), and the security
distances ``d_s`` as dashed lines (gids ``<label>/d_s/obstacle`` and ``<label>/d_s/self``).
A pair is drawn only while it is within the detection distance (gaps elsewhere: nothing
is computed beyond it).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from ..collision.summary import closest_pairs
from ..series import RunSeries
from .style import DIVERGED_COLOR, DPI, REFERENCE_COLOR, generator_title

#: Name of :func:`clearance_figure` (``figures/clearance.png``).
CLEARANCE_FIGURE = "clearance"


def clearance_figure(runs: Sequence[RunSeries]) -> Figure:
    """The figure of the module docstring for the runs that have ``clearance``."""
    shown = [r for r in runs if r.clearance is not None]
    if not shown:
        raise ValueError("clearance_figure needs a run with the collision limit on")
    fig = Figure(figsize=(8.0, 0.6 + 2.8 * len(shown)), dpi=DPI, layout="constrained")
    axes = fig.subplots(len(shown), 1, sharex=True, squeeze=False)[:, 0]
    t_end = max(r.duration for r in shown)
    for ax, run in zip(axes, shown, strict=True):
        _clearance_panel(ax, run, np.asarray(run.clearance, dtype=float))
        ax.set_xlim(0.0, t_end)
    axes[-1].set_xlabel("time t [s]")
    return fig


def _clearance_panel(ax, run: RunSeries, d: np.ndarray) -> None:
    """One run's closest pairs (``d``: its clearance, (N, P) [m]) and security distances."""
    picked = closest_pairs(d)
    for k in picked:
        name = run.clearance_pairs[k]
        ax.plot(run.t, 1e3 * d[:, k], lw=1.1, label=name, gid=f"{run.label}/clearance/{name}")
    if run.security_distances is not None:
        obstacle, own = run.security_distances
        for value, who, color, style in (
            (obstacle, "obstacle", DIVERGED_COLOR, "--"),
            (own, "self", REFERENCE_COLOR, ":"),
        ):
            ax.axhline(
                1e3 * value,
                color=color,
                lw=0.9,
                ls=style,
                label=f"d_s ({'obstacles' if who == 'obstacle' else 'own links'})",
                gid=f"{run.label}/d_s/{who}",
            )
    if picked:
        ax.legend(loc="upper right", fontsize=7, ncol=2, framealpha=0.9)
    else:
        ax.text(
            0.5, 0.5, "no pair within the detection distance", transform=ax.transAxes, ha="center"
        )
    ax.axhline(0.0, color="black", lw=0.6)
    ax.set_title(
        f"clearance of the closest pairs, {generator_title(run.generator)} ({run.label})",
        fontsize=10,
        loc="left",
    )
    ax.set_ylabel("signed distance d [mm]")
    ax.grid(True, alpha=0.3)
