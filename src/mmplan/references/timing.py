"""Timing laws ``s(t)`` from 0 to 1: the progress along a path, and its derivatives."""

from __future__ import annotations

from ..exceptions import MmplanError

TIMINGS = ("quintic", "cubic")


class TimingLaw:
    """``s(t)`` rising from 0 at ``start_time`` to 1 at ``start_time + duration`` [s].

    * ``quintic``: ``s = 10 u^3 - 15 u^4 + 6 u^5``, ``u = (t - t0)/T``: zero velocity and
      acceleration at both ends (twice continuously differentiable at the joins).
    * ``cubic``: ``s = 3 u^2 - 2 u^3``: zero velocity at both ends (acceleration jumps).

    Before the start ``s = 0``, after the end ``s = 1``, derivatives 0.

    Args:
        duration: ``T`` > 0 [s].
        start_time: ``t0`` >= 0 [s].
        kind: ``"quintic"`` or ``"cubic"``.
    """

    def __init__(self, duration: float, start_time: float = 0.0, kind: str = "quintic"):
        if not duration > 0:
            raise MmplanError(f"timing law duration must be > 0, got {duration}")
        if kind not in TIMINGS:
            raise MmplanError(f"unknown timing law '{kind}'; valid: {', '.join(TIMINGS)}")
        self.duration = float(duration)
        self.start_time = float(start_time)
        self.kind = kind

    def __call__(self, t: float) -> tuple[float, float, float]:
        """``(s, s', s'')`` at ``t`` [1, 1/s, 1/s^2]."""
        T = self.duration
        u = (t - self.start_time) / T
        if u <= 0.0:
            return 0.0, 0.0, 0.0
        if u >= 1.0:
            return 1.0, 0.0, 0.0
        if self.kind == "quintic":
            s = u**3 * (10 - 15 * u + 6 * u * u)
            ds = 30 * u * u * (1 - u) ** 2 / T
            dds = 60 * u * (1 - u) * (1 - 2 * u) / (T * T)
        else:
            s = u * u * (3 - 2 * u)
            ds = 6 * u * (1 - u) / T
            dds = 6 * (1 - 2 * u) / (T * T)
        return s, ds, dds
