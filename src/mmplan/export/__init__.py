"""Exporting a saved run for a robot: a ROS 2 bag (MCAP) or a resampled CSV.

Modules, one concept each: :mod:`.resample` (the export clock and the quintic Hermite
resampling of ``q, q', q''``), :mod:`.plan` (a run folder read back and what an export
samples: joint states, platform twist and pose, end-effector and reference poses),
:mod:`.rosbag2` (the bag, written with rosbags, imported only there) and :mod:`.csv`.
A new format is a module plus a line in :data:`FORMATS`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from ..exceptions import MmplanError
from .csv import write_csv
from .plan import Samples, SavedPlan, load_plan
from .resample import Clock, make_clock, quintic_hermite


def _rosbag2(plan, clock, out, options):
    from .rosbag2 import BagOptions, write_rosbag2

    return write_rosbag2(plan, clock, out, options or BagOptions())


def _csv(plan, clock, out, options):
    return write_csv(plan, clock, out)


#: Export formats: name -> ``writer(plan, clock, out, options) -> Path``.
FORMATS: dict[str, Callable[..., Path]] = {"rosbag2": _rosbag2, "csv": _csv}


def export_run(
    run_dir: str | os.PathLike[str],
    fmt: str,
    out: str | os.PathLike[str],
    rate: float | None = None,
    epoch_ns: int = 0,
    options=None,
) -> Path:
    """Export the run folder ``run_dir`` as ``fmt`` (a key of :data:`FORMATS`) to ``out``
    at ``rate`` [Hz] (None: the run's own, ``1 / dt``), stamps from ``epoch_ns``."""
    if fmt not in FORMATS:
        raise MmplanError(f"unknown export format '{fmt}'; formats: {', '.join(FORMATS)}")
    plan = load_plan(run_dir)
    if rate is None:
        rate = 1.0 / plan.planner.dt
    clock = make_clock(plan.t_end, rate, epoch_ns)
    return FORMATS[fmt](plan, clock, out, options)


__all__ = [
    "FORMATS",
    "Clock",
    "Samples",
    "SavedPlan",
    "export_run",
    "load_plan",
    "make_clock",
    "quintic_hermite",
]
