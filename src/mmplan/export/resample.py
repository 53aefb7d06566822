"""Resampling a plan at another rate: a clock of exact stamps and quintic Hermite splines.

A run is sampled at times ``t_i`` with ``q_i``, ``q'_i``, ``q''_i`` (``trajectory.csv``).
Between two samples (``h = t_{i+1} - t_i``, ``s = (t - t_i) / h`` in [0, 1]) each
coordinate is the quintic that matches position, velocity and acceleration at both ends:

    q(s) = c0 + c1 s + c2 s^2 + c3 s^3 + c4 s^4 + c5 s^5,
    c0 = q_i,  c1 = h q'_i,  c2 = h^2 q''_i / 2,
    c3 = 10 D - 6 h q'_i - 4 h q'_{i+1} - 3/2 h^2 q''_i + 1/2 h^2 q''_{i+1},
    c4 = -15 D + 8 h q'_i + 7 h q'_{i+1} + 3/2 h^2 q''_i - h^2 q''_{i+1},
    c5 = 6 D - 3 h q'_i - 3 h q'_{i+1} - 1/2 h^2 q''_i + 1/2 h^2 q''_{i+1},   D = q_{i+1} - q_i,

and the resampled velocity and acceleration are its derivatives ``dq/ds / h`` and
``d2q/ds2 / h^2``, so the three stay consistent (``q'`` is the derivative of ``q``) and the
spline is C2 through the samples. A time that falls on a sample (within 1e-9 of a step)
takes that sample's values exactly, so resampling at the run's own rate reproduces the
CSV bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..exceptions import MmplanError

#: A resampling time closer than this fraction of a step to a sample takes that sample.
SNAP = 1e-9

#: Most samples an export may have (the CSV text and the bag's messages are built in memory).
MAX_SAMPLES = 1_000_000

#: Latest stamp [ns since the Unix epoch] an int64 holds.
MAX_STAMP_NS = 2**63 - 1


@dataclass(frozen=True)
class Clock:
    """Stamps of an export: ``stamps_ns[k] = epoch_ns + k period_ns`` (exact integers).

    Attributes:
        epoch_ns: Stamp of the plan's ``t = 0`` [ns since the Unix epoch].
        period_ns: Sample period [ns] (``round(1e9 / rate)``).
        times: (K,) plan times ``k period_ns 1e-9`` [s] that are sampled.
    """

    epoch_ns: int
    period_ns: int
    times: np.ndarray

    @property
    def offsets_ns(self) -> np.ndarray:
        """(K,) ``k period_ns`` [ns], int64."""
        return np.arange(len(self.times), dtype=np.int64) * np.int64(self.period_ns)

    @property
    def stamps_ns(self) -> np.ndarray:
        """(K,) ``epoch_ns + k period_ns`` [ns], int64."""
        return np.int64(self.epoch_ns) + self.offsets_ns

    @property
    def rate(self) -> float:
        """Sample rate [Hz] of the period actually used."""
        return 1e9 / self.period_ns


def make_clock(t_end: float, rate: float, epoch_ns: int = 0) -> Clock:
    """The samples ``k / rate`` (period rounded to whole nanoseconds) in ``[0, t_end]``.

    Raises MmplanError for a rate that is not a finite positive number, a period below
    1 ns, more than :data:`MAX_SAMPLES` samples, or an epoch that is negative or puts the
    last stamp beyond an int64.
    """
    if not (isinstance(rate, int | float) and math.isfinite(rate) and rate > 0):
        raise MmplanError(f"--rate must be a finite number of Hz > 0, got {rate}")
    period_ns = round(1e9 / rate)
    if period_ns < 1:
        raise MmplanError(f"--rate {rate:g} Hz gives a period below 1 ns")
    if epoch_ns < 0:
        raise MmplanError(f"--epoch must not be negative, got {epoch_ns} ns")
    # The last sample may pass t_end by float round-off only (t_end = N dt is inexact),
    # never by the period's rounding to whole ns (1/7 s: 210 periods are 30.00000003 s).
    end_ns = t_end * 1e9 * (1.0 + 1e-14) + 1e-4
    count = int(math.floor(end_ns / period_ns)) + 1
    if count > MAX_SAMPLES:
        raise MmplanError(
            f"--rate {rate:g} Hz gives {count:.3g} samples over the run's {t_end:g} s "
            f"(at most {MAX_SAMPLES:,}): use a lower rate"
        )
    last_ns = epoch_ns + (count - 1) * period_ns
    if last_ns > MAX_STAMP_NS:
        raise MmplanError(
            f"--epoch {epoch_ns / 1e9:.9g} s: the last stamp, {last_ns / 1e9:.9g} s, does not "
            f"fit in a 64-bit count of nanoseconds (at most {MAX_STAMP_NS / 1e9:.9g} s)"
        )
    times = (np.arange(count, dtype=np.int64) * np.int64(period_ns)) / 1e9
    return Clock(int(epoch_ns), int(period_ns), times)


def quintic_hermite(
    t: np.ndarray, q: np.ndarray, q_dot: np.ndarray, q_ddot: np.ndarray, times: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity and acceleration of the quintic Hermite spline (module
    docstring) through samples ``t`` (N,) strictly increasing [s] with ``q``, ``q_dot``,
    ``q_ddot`` (N, n), at ``times`` (K,) within ``[t_0, t_{N-1}]``; each result (K, n)."""
    t = np.asarray(t, dtype=float)
    q, v, a = (np.asarray(x, dtype=float) for x in (q, q_dot, q_ddot))
    times = np.asarray(times, dtype=float)
    if len(t) == 0:
        raise MmplanError("cannot resample a run with no samples")
    if np.any(np.diff(t) <= 0):
        raise MmplanError("sample times must increase strictly")
    tol = SNAP * (float(np.min(np.diff(t))) if len(t) > 1 else 1.0)
    if times.size and (times.min() < t[0] - tol or times.max() > t[-1] + tol):
        raise MmplanError(
            f"resampling times [{times.min():g}, {times.max():g}] s leave the run's "
            f"[{t[0]:g}, {t[-1]:g}] s"
        )
    out_q = np.empty((len(times), q.shape[1]))
    out_v = np.empty_like(out_q)
    out_a = np.empty_like(out_q)
    nearest = np.clip(np.searchsorted(t, times), 0, len(t) - 1)
    below = np.clip(nearest - 1, 0, len(t) - 1)
    pick = np.where(np.abs(t[below] - times) < np.abs(t[nearest] - times), below, nearest)
    on_sample = np.abs(t[pick] - times) <= tol
    out_q[on_sample], out_v[on_sample], out_a[on_sample] = (
        q[pick[on_sample]],
        v[pick[on_sample]],
        a[pick[on_sample]],
    )
    between = ~on_sample
    if np.any(between):
        i = np.clip(np.searchsorted(t, times[between], side="right") - 1, 0, len(t) - 2)
        h = (t[i + 1] - t[i])[:, None]
        s = ((times[between] - t[i]) / h[:, 0])[:, None]
        D = q[i + 1] - q[i]
        v0, v1, a0, a1 = h * v[i], h * v[i + 1], h * h * a[i], h * h * a[i + 1]
        c0, c1, c2 = q[i], v0, 0.5 * a0
        c3 = 10 * D - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1
        c4 = -15 * D + 8 * v0 + 7 * v1 + 1.5 * a0 - a1
        c5 = 6 * D - 3 * v0 - 3 * v1 - 0.5 * a0 + 0.5 * a1
        out_q[between] = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
        out_v[between] = (c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))) / h
        out_a[between] = (2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))) / (h * h)
    return out_q, out_v, out_a
