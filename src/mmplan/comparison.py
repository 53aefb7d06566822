"""Comparing runs over one common tracking-stage window.

The paper compares the generators in the tracking stage (stage 2, Figs. 6/7). Each run's
own stage start (``tracking_start_s``: ``||e||`` stays below the tracking threshold from
then on) may not exist (Eq. (13) on the paper's task never stays below 1 mm), so
comparisons use one window ``[start, end]`` for every run, chosen by
:func:`stage_window` and named in the report, and recompute the stage metrics over it
from the trajectories (:func:`window_metrics`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .exceptions import MmplanError
from .series import RunSeries


@dataclass(frozen=True)
class StageWindow:
    """The common comparison window ``start_s <= t <= end_s`` [s] and why it was chosen.

    ``kind`` says how (for figure titles): ``option`` (``--stage-start``), ``stage`` (a
    run's tracking stage), ``first_below`` (where a run's ``||e||`` first falls below its
    threshold, no run has a tracking stage) or ``whole`` (the whole run: no tracking
    stage and no ``||e||`` below a threshold)."""

    start_s: float
    end_s: float
    reason: str
    kind: str = "stage"

    def title(self) -> str:
        """What the window is, for a figure title: ``in the tracking stage, t >= 3.20 s``."""
        if self.kind == "option":
            return f"for t \u2265 {self.start_s:.2f} s (--stage-start)"
        if self.kind == "first_below":
            return (
                f"from t = {self.start_s:.2f} s, where \u2016e\u2016 first falls below the "
                "threshold (no tracking stage)"
            )
        if self.kind == "whole":
            return "over the whole run (no tracking stage)"
        return f"in the tracking stage, t \u2265 {self.start_s:.2f} s"


def stage_window(runs: Sequence[RunSeries], stage_start: float | None = None) -> StageWindow:
    """The window for comparing ``runs``.

    In order of preference: ``stage_start`` (``--stage-start``); the earliest
    ``tracking_start_s`` among the runs; the first time any run's ``||e||`` falls below
    its tracking threshold; the whole run (t >= 0). The end is the latest sample time.
    A ``stage_start`` outside ``[0, end)`` is an MmplanError.
    """
    if not runs:
        raise ValueError("stage_window needs at least one run")
    end = max((float(r.t[-1]) for r in runs if len(r.t)), default=0.0)
    if stage_start is not None and not 0.0 <= stage_start < end:
        raise MmplanError(
            f"--stage-start {stage_start:g} s is outside the runs' time span [0, {end:g}) s"
        )
    if stage_start is not None:
        return StageWindow(float(stage_start), end, "set by --stage-start", "option")
    starts = [
        (r.tracking_start_s, r.label, r.tracking_threshold)
        for r in runs
        if r.tracking_start_s is not None
    ]
    if starts:
        start, label, threshold = min(starts)
        return StageWindow(
            float(start),
            end,
            (
                "the earliest tracking-stage start among the runs "
                f"({label}: \u2016e\u2016 stays below {threshold:g} m from then on)"
            ),
        )
    firsts = []
    for r in runs:
        below = np.flatnonzero(r.error_norm < r.tracking_threshold)
        if below.size:
            firsts.append((float(r.t[below[0]]), r.label, r.tracking_threshold))
    if firsts:
        start, label, threshold = min(firsts)
        return StageWindow(
            start,
            end,
            (
                "no run's \u2016e\u2016 stays below its tracking threshold; "
                f"the window starts where {label}'s \u2016e\u2016 first falls below {threshold:g} m"
            ),
            "first_below",
        )
    return StageWindow(
        0.0,
        end,
        "the whole run, since no run's \u2016e\u2016 ever falls below its "
        "tracking threshold (set a window with --stage-start)",
        "whole",
    )


def in_window(run: RunSeries, window: StageWindow) -> np.ndarray:
    """(N,) boolean mask of the run's samples inside the window."""
    return (run.t >= window.start_s - 1e-12) & (run.t <= window.end_s + 1e-12)


WINDOW_METRICS: tuple[tuple[str, str], ...] = (
    ("samples", "samples in the window"),
    ("error_norm_max", "max \u2016e\u2016 [m]"),
    ("error_norm_rms", "rms \u2016e\u2016 [m]"),
    ("wheel_speed_mean", "mean wheel-speed norm [rad/s]"),
    ("wheel_speed_max", "max wheel-speed norm [rad/s]"),
    ("manipulability_min", "min manipulability (sampled)"),
    ("manipulability_max", "max manipulability (sampled)"),
    ("manipulability_range", "manipulability range (max - min)"),
)


def window_metric_labels(components: Sequence[str]) -> list[tuple[str, str]]:
    """``(key, label)`` of every window metric, with ``max |E_i|`` per task component."""
    rows = list(WINDOW_METRICS[:3])
    rows += [
        (f"error_{i + 1}_max", f"max |E{i + 1}| ({name}) [m]") for i, name in enumerate(components)
    ]
    return rows + list(WINDOW_METRICS[3:])


def window_metrics(run: RunSeries, window: StageWindow) -> dict[str, float | None]:
    """Stage metrics of one run over the window, computed from its samples; every value
    finite or None (None when the run has no sample in the window, e.g. it diverged
    before the window starts)."""
    mask = in_window(run, window)
    n = int(mask.sum())
    keys = [key for key, _ in window_metric_labels(run.component_names)]
    out: dict[str, float | None] = dict.fromkeys(keys)
    out["samples"] = float(n)
    if n == 0:
        return out
    e_norm = run.error_norm[mask]
    wheels = run.wheel_speed_norm[mask]
    manip = run.manipulability[mask]
    out.update(
        {
            "error_norm_max": float(np.max(e_norm)),
            "error_norm_rms": float(np.sqrt(np.mean(e_norm**2))),
            "wheel_speed_mean": float(np.mean(wheels)),
            "wheel_speed_max": float(np.max(wheels)),
            "manipulability_min": float(np.min(manip)),
            "manipulability_max": float(np.max(manip)),
            "manipulability_range": float(np.max(manip) - np.min(manip)),
        }
    )
    for i in range(run.error.shape[1]):
        out[f"error_{i + 1}_max"] = float(np.max(np.abs(run.error[mask, i])))
    return {k: (v if v is None or math.isfinite(v) else None) for k, v in out.items()}


def ratio(value: object, base: object) -> float | None:
    """``value / base`` for two finite numbers with ``base != 0``, else None."""
    if isinstance(value, bool) or isinstance(base, bool):
        return None
    if not isinstance(value, (int, float)) or not isinstance(base, (int, float)):
        return None
    if base == 0 or not (math.isfinite(value) and math.isfinite(base)):
        return None
    out = value / base
    return out if math.isfinite(out) else None


def check_stage_start(stage_start: float | None, end: float) -> None:
    """``--stage-start`` must lie in ``[0, end)``, ``end`` the runs' last time [s] (the
    longest duration before planning, the latest sample after); raises MmplanError with
    the message of :func:`stage_window` otherwise."""
    if stage_start is not None and not 0.0 <= stage_start < end:
        raise MmplanError(
            f"--stage-start {stage_start:g} s is outside the runs' time span [0, {end:g}) s"
        )


def check_same_components(names: Sequence[str], components: Sequence[tuple[str, ...]]) -> None:
    """Runs drawn on one figure must share their task components (Figs. 6/7 overlay
    them); raises MmplanError naming the first run that differs."""
    for name, comps in zip(names[1:], components[1:], strict=True):
        if comps != components[0]:
            raise MmplanError(
                f"{name}: task components {list(comps)} differ from {list(components[0])} of "
                f"{names[0]}; compare runs of the same task"
            )
