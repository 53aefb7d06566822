"""The ``collision`` entry of ``summary.json`` (from a run's :class:`CollisionRecord`) and
its flat rows for the tables of ``compare`` and ``report.html``."""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .record import CollisionRecord

#: Pairs listed under ``closest`` (and drawn in the clearance figure).
CLOSEST_PAIRS = 5

#: Event kinds of :attr:`CollisionRecord.events`.
EVENT_KINDS = ("entering_too_fast", "task_relaxed")


def link_pair(label: str) -> str:
    """The link pair of a shape pair's label: ``"a -- b #2"`` -> ``"a -- b"`` (the second
    and later shape pairs of two links are numbered, :func:`.record.pair_labels`)."""
    return re.sub(r" #\d+$", "", label)


def by_label(pairs: tuple[str, ...], distances: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
    """One column per link pair (two links that carry several shapes have a pair per
    shape pair, :func:`link_pair`): ``(labels, (N, L))``, the smallest distance of its
    shape pairs at each sample [m] (nan where none was within the detection distance)."""
    links = [link_pair(label) for label in pairs]
    labels = tuple(dict.fromkeys(links))
    d = np.asarray(distances, dtype=float)
    if len(labels) == len(pairs):
        return labels, d
    out = np.full((d.shape[0], len(labels)), np.nan)
    column = {label: i for i, label in enumerate(labels)}
    for k, label in enumerate(links):
        j = column[label]
        out[:, j] = np.fmin(out[:, j], d[:, k])
    return labels, out


def closest_pairs(distances: np.ndarray, count: int = CLOSEST_PAIRS) -> list[int]:
    """Columns of the ``count`` pairs that came closest in ``distances`` (N, P) [m]
    (nan: beyond the detection distance), closest first; pairs never within the
    detection distance are left out."""
    d = np.asarray(distances, dtype=float)
    if d.size == 0:
        return []
    seen = np.any(np.isfinite(d), axis=0)
    least = np.where(seen, np.nanmin(np.where(np.isfinite(d), d, np.inf), axis=0), np.inf)
    order = [int(k) for k in np.argsort(least, kind="stable") if seen[k]]
    return order[:count]


def collision_summary(record: CollisionRecord | None, t: np.ndarray, dt: float) -> dict[str, Any]:
    """Metrics of a run's collision avoidance (None: ``{"enabled": false}``).

    - ``min_distance``: ``{"distance" [m], "pair", "t" [s]}`` of the smallest signed
      distance sampled (None: no pair ever came within the detection distance);
    - ``closest``: the same for the :data:`CLOSEST_PAIRS` pairs that came closest;
    - ``pairs_checked``, ``pairs``: how many link pairs (a link pair whose links carry
      several shapes counts once, at its smallest distance: :func:`by_label`) and which;
      ``shape_pairs``: how many shape pairs;
    - ``active_time_s``: time with a collision row in force, ``binding_time_s``: with
      one active at the QP solution (``dt`` per sample) [s];
    - ``events`` and ``event_counts`` (per kind).
    """
    if record is None:
        return {"enabled": False}
    labels, d = by_label(tuple(record.pairs), record.distances)
    closest = [_closest_entry(labels, t, d, k) for k in closest_pairs(d)]
    counts = {kind: 0 for kind in EVENT_KINDS}
    for event in record.events:
        counts[str(event.get("kind"))] = counts.get(str(event.get("kind")), 0) + 1
    out = {
        "enabled": True,
        "min_distance": closest[0] if closest else None,
        "closest": closest,
        "pairs_checked": len(labels),
        "pairs": list(labels),
        "shape_pairs": len(record.pairs),
        "security_distance": float(record.security_distance),
        "self_security_distance": float(record.self_security_distance),
        "detection_distance": float(record.detection_distance),
        "active_time_s": _time_with(record.active, dt),
        "binding_time_s": _time_with(record.binding, dt),
        "event_counts": counts,
        "events": [_jsonable(e) for e in record.events],
    }
    return _jsonable(out)


def _closest_entry(labels: tuple[str, ...], t: np.ndarray, d: np.ndarray, k: int) -> dict:
    column = np.where(np.isfinite(d[:, k]), d[:, k], np.inf)
    i = int(np.argmin(column))
    return {"pair": labels[k], "distance": float(column[i]), "t": round(float(t[i]), 9)}


def _time_with(rows: np.ndarray | None, dt: float) -> float:
    """Time [s] with at least one row, ``dt`` per sample."""
    if rows is None:
        return 0.0
    return round(float(np.count_nonzero(np.asarray(rows) > 0)) * dt, 9)


def _jsonable(value: Any) -> Any:
    """numpy scalars and arrays as Python values, non-finite floats as None, recursively."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


#: ``(key, label)`` of the flat rows of :func:`collision_rows` (compare, report.html).
COLLISION_ROWS: tuple[tuple[str, str], ...] = (
    ("collision_min_distance", "min distance of the pairs checked [m]"),
    ("collision_min_pair", "closest pair"),
    ("collision_min_t", "closest at [s]"),
    ("collision_pairs_checked", "pairs checked"),
    ("collision_active_time_s", "time with a collision row in force [s]"),
    ("collision_binding_time_s", "time with a collision row binding [s]"),
    ("collision_events", "collision events (entering too fast, task relaxed)"),
)


def collision_rows(summary: dict[str, Any]) -> dict[str, Any]:
    """The :data:`COLLISION_ROWS` values of a ``summary.json`` (all None when the
    collision limit is off or the summary has none)."""
    entry = summary.get("collision") or {}
    if not entry.get("enabled"):
        return {key: None for key, _ in COLLISION_ROWS}
    closest = entry.get("min_distance") or {}
    counts = entry.get("event_counts") or {}
    return {
        "collision_min_distance": closest.get("distance"),
        "collision_min_pair": closest.get("pair"),
        "collision_min_t": closest.get("t"),
        "collision_pairs_checked": entry.get("pairs_checked"),
        "collision_active_time_s": entry.get("active_time_s"),
        "collision_binding_time_s": entry.get("binding_time_s"),
        "collision_events": sum(int(v) for v in counts.values()),
    }
