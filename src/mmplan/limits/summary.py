"""The ``limits`` entry of ``summary.json``: margins, bounds touched, task relaxation."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .joint_limits import JointLimits


def _worst(margins: np.ndarray, names: tuple[str, ...]) -> dict[str, Any] | None:
    """The smallest entry of an (N, n) margin table, with its joint; None if empty."""
    if margins.size == 0 or not np.any(np.isfinite(margins)):
        return None
    per_joint = np.min(np.where(np.isfinite(margins), margins, np.inf), axis=0)
    i = int(np.argmin(per_joint))
    return {"joint": names[i], "margin": float(per_joint[i])}


def _spans(t: np.ndarray, mask: np.ndarray, dt: float) -> float:
    """Time [s] during which ``mask`` holds, counting ``dt`` per sample."""
    return round(float(np.count_nonzero(mask)) * dt, 9)


def limits_summary(
    limits: JointLimits | None,
    t: np.ndarray,
    q: np.ndarray,
    q_dot: np.ndarray,
    q_ddot: np.ndarray,
    dt: float,
    bounded: np.ndarray | None = None,
    slack: np.ndarray | None = None,
) -> dict[str, Any]:
    """Metrics of a run against ``limits`` (None: ``{"enabled": false}``).

    - ``position`` / ``velocity`` / ``acceleration``: the worst margin over every sample
      and coordinate that has that kind of limit, ``limit - |value|`` (for position the
      distance to the nearer end of the range) [rad, m, /s, /s^2]; negative = violated.
      ``velocity_ratio_max``: the largest ``|q'| / v_max``.
    - ``bounds_touched``: joint -> time [s] during which the generator held it at a bound
      (an acceleration bound active in the QP).
    - ``task_relaxation``: the largest ``||s||`` of the relaxed task rows, and the first
      and last time and total time it was non-zero (None: the task rows always held).
    """
    if limits is None:
        return {"enabled": False}
    names = limits.names
    out: dict[str, Any] = {"enabled": True}
    pos = np.isfinite(limits.lower) | np.isfinite(limits.upper)
    margin = np.minimum(q[:, pos] - limits.lower[pos], limits.upper[pos] - q[:, pos])
    out["position"] = _worst(margin, tuple(n for n, p in zip(names, pos, strict=True) if p))
    for kind, values in (("velocity", q_dot), ("acceleration", q_ddot)):
        cap = getattr(limits, kind)
        has = np.isfinite(cap)
        sub = tuple(n for n, p in zip(names, has, strict=True) if p)
        out[kind] = _worst(cap[has] - np.abs(values[:, has]), sub)
        if kind == "velocity":
            ratio = np.abs(values[:, has]) / cap[has]
            out["velocity_ratio_max"] = float(ratio.max()) if ratio.size else None
    touched: dict[str, float] = {}
    if bounded is not None and bounded.size:
        for i in np.flatnonzero(bounded.any(axis=0)):
            touched[names[i]] = _spans(t, bounded[:, i], dt)
    out["bounds_touched"] = touched
    relaxed = None
    if slack is not None and slack.size and np.any(slack > 0):
        on = np.flatnonzero(slack > 0)
        relaxed = {
            "slack_max": float(slack.max()),
            "first_s": round(float(t[on[0]]), 9),
            "last_s": round(float(t[on[-1]]), 9),
            "time_s": _spans(t, slack > 0, dt),
        }
    out["task_relaxation"] = relaxed
    return _clean(out)


def _clean(value: Any) -> Any:
    """Non-finite floats -> None, recursively (summary.json holds no NaN)."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


__all__ = ["limits_summary"]
