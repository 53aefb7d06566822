"""A plan resampled at a given rate as CSV, for use without ROS.

Columns: ``t`` (plan time ``k period`` [s]), ``stamp_ns`` (``epoch + k period``, an exact
integer), then for each coordinate ``<name>``, ``<name>_dot``, ``<name>_ddot`` (the
quintic Hermite resampling of :mod:`.resample`: the three are one C2 spline and its
derivatives), then the platform twist ``cmd_vx, cmd_vy, cmd_wz`` [m/s, m/s, rad/s]
(:mod:`.plan`). Full double precision; written all-or-nothing
(:func:`mmplan.output.write_output_file`: locked, a temporary file renamed into place).
"""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np

from ..output import write_output_file
from .plan import SavedPlan
from .resample import Clock


def csv_text(plan: SavedPlan, clock: Clock) -> str:
    """The CSV text (module docstring)."""
    samples = plan.sample(clock)
    names = ["t", "stamp_ns"]
    for name in plan.coordinate_names:
        names += [name, f"{name}_dot", f"{name}_ddot"]
    names += ["cmd_vx", "cmd_vy", "cmd_wz"]
    n = len(plan.coordinate_names)
    table = np.empty((len(clock.times), 3 * n))
    table[:, 0::3], table[:, 1::3], table[:, 2::3] = samples.q, samples.q_dot, samples.q_ddot
    buffer = io.StringIO()
    buffer.write(",".join(names) + "\n")
    for t, ns, row, twist in zip(clock.times, clock.stamps_ns, table, samples.twist, strict=True):
        values = ",".join(f"{x:.17g}" for x in (*row, *twist))
        buffer.write(f"{t:.17g},{int(ns)},{values}\n")
    return buffer.getvalue()


def write_csv(plan: SavedPlan, clock: Clock, out: str | os.PathLike[str]) -> Path:
    """Write the resampled CSV to ``out`` all-or-nothing; returns its path."""
    out = Path(out)
    write_output_file(out, csv_text(plan, clock))
    return out
