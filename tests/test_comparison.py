"""The common tracking-stage window and the stage metrics computed over it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.comparison import ratio, stage_window, window_metrics
from mmplan.figures import RunSeries


def series(label, error_norm, tracking_start=None, threshold=1e-3, status="ok", dt=0.5):
    n = len(error_norm)
    t = np.arange(n) * dt
    error = np.stack([np.asarray(error_norm, float), np.zeros(n)], axis=1)
    return RunSeries(
        label=label,
        generator="eq20",
        t=t,
        wheel_speed_norm=np.linspace(1.0, 2.0, n),
        manipulability=np.linspace(0.5, 0.9, n),
        error=error,
        reference=np.zeros((n, 2)),
        platform_xy=np.zeros((n, 2)),
        component_names=("x", "y"),
        status=status,
        diverged_at=None,
        message="",
        tracking_start_s=tracking_start,
        tracking_threshold=threshold,
        duration=float(t[-1]),
    )


def test_stage_start_option_wins():
    """--stage-start sets the window whatever the runs' own starts."""
    w = stage_window([series("a", [1, 1e-4, 1e-4], tracking_start=0.5)], stage_start=0.25)
    assert (w.start_s, w.end_s) == (0.25, 1.0) and "--stage-start" in w.reason


def test_earliest_tracking_start():
    """The earliest tracking_start_s among the runs, named in the reason."""
    runs = [
        series("late", [1, 1, 1e-4, 1e-4], 1.0),
        series("early", [1, 1e-4, 1e-4, 1e-4], 0.5),
        series("never", [1, 1, 1, 1]),
    ]
    w = stage_window(runs)
    assert w.start_s == 0.5 and w.end_s == 1.5 and "early" in w.reason


def test_first_time_below_when_no_run_stays_below():
    """Without any tracking start: the first time a run's ||e|| dips below its threshold."""
    runs = [series("a", [1, 1, 1e-4, 1]), series("b", [1, 1, 1, 1e-4, 1])]
    w = stage_window(runs)
    assert w.start_s == 1.0 and "first falls below" in w.reason and "a" in w.reason


def test_whole_run_when_never_below():
    """No run ever below its threshold: the whole run, and the reason says so."""
    w = stage_window([series("a", [1, 2, 3])])
    assert w.start_s == 0.0 and "whole run" in w.reason


def test_window_metrics_are_computed_over_the_window():
    """Stage metrics equal numpy over the samples with t >= start."""
    run = series("a", [3.0, 2.0, 1.0, 4.0, 0.5])
    w = stage_window([run], stage_start=1.0)
    m = window_metrics(run, w)
    mask = run.t >= 1.0
    assert m["samples"] == 3
    assert m["error_norm_max"] == 4.0
    assert m["error_norm_rms"] == pytest.approx(math.sqrt((1 + 16 + 0.25) / 3), rel=1e-15)
    assert m["error_1_max"] == 4.0 and m["error_2_max"] == 0.0
    assert m["wheel_speed_mean"] == pytest.approx(np.mean(run.wheel_speed_norm[mask]))
    assert m["manipulability_min"] == run.manipulability[mask].min()
    assert m["manipulability_range"] == pytest.approx(np.ptp(run.manipulability[mask]))


def test_window_metrics_none_for_a_run_that_ended_before_the_window():
    """A run that stopped before the window has no stage metrics (None, not NaN)."""
    short = series("short", [1.0, 2.0], status="diverged")
    long = series("long", [1.0, 1.0, 1.0, 1.0, 1e-4], tracking_start=2.0)
    w = stage_window([short, long])
    m = window_metrics(short, w)
    assert m["samples"] == 0 and all(v is None for k, v in m.items() if k != "samples")


def test_ratio():
    """ratio is value / base for finite numbers, None for None, zero base or text."""
    assert ratio(1.0, 4.0) == 0.25
    assert ratio(3, 2) == 1.5
    assert ratio(None, 1.0) is None and ratio(1.0, None) is None
    assert ratio(1.0, 0.0) is None and ratio("ok", "ok") is None and ratio(True, 1.0) is None


def test_stage_start_outside_the_runs_is_an_error():
    """A --stage-start before 0 or at / after the last sample is refused."""
    from mmplan.exceptions import MmplanError

    run = series("a", [1.0, 1.0, 1.0])
    for bad in (-0.1, 1.0, 5.0):
        with pytest.raises(MmplanError, match="outside"):
            stage_window([run], stage_start=bad)
