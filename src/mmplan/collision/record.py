"""What the collision rows of a run did, sample by sample: :class:`CollisionRecord`.

The record is filled from what the limit computed at each sample (its rows, the pairs
within the detection distance) and from the generator's evaluation there (the
acceleration, whether the closed form was returned, the task slack); it never feeds
back into the plan.

Events (one per streak, at its first sample):

- ``entering_too_fast``: a pair entering the detection distance closes faster than the
  deceleration budget ``a_d`` can stop before ``d_s``: ``d' < 0`` and
  ``d'^2 > 2 a_d (d - d_s)`` (it is braked with ``d'^2 / (2 (d - d_s))`` instead,
  :func:`mmplan.collision.constraints.distance_bounds`). Also when no acceleration
  keeps every row with the joints' box and the Pfaffian rows, and the rows were moved to
  the strongest braking those allow (:mod:`mmplan.limits.bounded_solve`): ``G q''``
  below a row's bound; ``detail`` says by how much.
- ``task_relaxed``: the task rows were relaxed (slack > 0) with collision rows binding;
  ``pair`` is the closest pair of that sample.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .constraints import CollisionConstraints, CollisionRows, braking

#: A row is binding when ``G q'' - lower`` is within this of zero, relative to
#: ``max(1, |lower|)`` (DAQP's primal tolerance is far below it).
BINDING_TOLERANCE = 1e-7


@dataclass
class CollisionRecord:
    """Collision rows of a run of ``N`` samples over ``P`` pairs.

    Attributes:
        pairs: Labels ``"link_a -- link_b"`` / ``"obstacle -- link"`` of every pair
            checked, (P,) (links with several shapes: ``"a -- b #2"`` for the second).
        distances: Signed distance [m] of each pair at each sample, (N, P); nan where the
            pair was beyond the detection distance (not computed).
        active: Collision rows in force at each sample (pairs within detection), (N,) int.
        binding: Pairs with a collision row active at the QP solution (its own row or
            its look-ahead row), (N,) int (0 when the closed form was returned).
        events: ``{"t": s, "kind": "entering_too_fast" | "task_relaxed", "pair": label,
            "detail": str}`` (module docstring).
        security_distance, self_security_distance, detection_distance: [m].
    """

    pairs: tuple[str, ...]
    distances: np.ndarray
    active: np.ndarray
    binding: np.ndarray
    events: list[dict] = field(default_factory=list)
    security_distance: float = 0.02
    self_security_distance: float = 0.01
    detection_distance: float = 0.15


def pair_labels(constraints: CollisionConstraints) -> tuple[str, ...]:
    """``"link_a -- link_b"`` (or ``"obstacle -- link"``) of every selected pair; the
    second and later shape pairs of the same two links get `` #2``, `` #3`` ..."""
    labels: list[str] = []
    seen: dict[str, int] = {}
    for k, (_, b) in enumerate(constraints.selection.pairs):
        name_a, name_b = constraints.pair_names(k)
        if constraints.collision.objects[b].obstacle:
            name_a, name_b = name_b, name_a
        label = f"{name_a} -- {name_b}"
        seen[label] = seen.get(label, 0) + 1
        labels.append(label if seen[label] == 1 else f"{label} #{seen[label]}")
    return tuple(labels)


class CollisionSamples:
    """Preallocated :class:`CollisionRecord` arrays of ``n`` samples, filled by
    :meth:`sample` from the limit's rows of that sample.

    Args:
        constraints: The limit's collision constraints.
        n: Number of samples.
    """

    def __init__(self, constraints: CollisionConstraints, n: int):
        self.constraints = constraints
        self.labels = pair_labels(constraints)
        self.distances = np.full((n, len(self.labels)), np.nan)
        self.active = np.zeros(n, dtype=int)
        self.binding = np.zeros(n, dtype=int)
        self.events: list[dict] = []
        self._near: set[int] = set()
        self._relaxed = False
        self._moved: tuple[dict, float] | None = None  # the streak's event, its largest move

    def sample(self, k: int, t: float, q_dot: np.ndarray, rows: CollisionRows | None, ev) -> None:
        """Store sample ``k`` at ``t`` [s]: ``rows`` the limit computed at its state
        ``(q, q')`` (None: none), ``ev`` the generator's evaluation there."""
        if rows is None or rows.distances.count == 0:
            self._near.clear()
            self._relaxed = False
            self._moved = None
            return
        found = rows.distances
        self.distances[k, found.index] = found.distance
        self.active[k] = found.count
        if ev.bounded is not None:
            gap = rows.G @ ev.q_ddot - rows.lower
            scale = np.maximum(1.0, np.abs(rows.lower))
            at_bound = np.abs(gap) <= BINDING_TOLERANCE * scale
            pairs = np.r_[found.index, rows.ahead]  # the pair of each row
            self.binding[k] = int(np.unique(pairs[at_bound]).size)
        self._entering(t, q_dot, rows)
        if ev.bounded is not None:
            self._short(t, rows, gap, scale)
        else:
            self._moved = None
        relaxed = ev.slack > 0 and self.binding[k] > 0
        if relaxed and not self._relaxed:
            closest = int(found.index[int(np.argmin(found.distance))])
            detail = f"task rows relaxed, ||s|| = {ev.slack:.3g}; {self.binding[k]} row(s) binding"
            self._event(t, "task_relaxed", closest, detail)
        self._relaxed = relaxed

    def _entering(self, t: float, q_dot: np.ndarray, rows: CollisionRows) -> None:
        """``entering_too_fast`` events of the pairs just within the detection distance
        that cannot brake before ``d_s``."""
        found, c = rows.distances, self.constraints
        d_dot = rows.G[: found.count] @ q_dot
        d_s = c.security[found.index]
        a_d = c.deceleration
        gap = np.maximum(found.distance - d_s, 0.0)
        too_fast = (d_dot < 0) & (d_dot * d_dot > 2.0 * a_d * gap)
        entering = {int(p) for p in found.index[too_fast]} - self._near
        asked = braking(found.distance, d_dot, d_s, a_d)
        for p in sorted(entering):
            i = int(np.flatnonzero(found.index == p)[0])
            detail = (
                f"d = {found.distance[i] * 1e3:.1f} mm closing at {-d_dot[i]:.3g} m/s, "
                f"more than a_d = {a_d:g} m/s^2 can stop before d_s = {d_s[i] * 1e3:.0f} mm; "
                f"braked at {asked[i]:.3g} m/s^2"
            )
            self._event(t, "entering_too_fast", p, detail)
        self._near = {int(p) for p in found.index}

    def _short(self, t: float, rows: CollisionRows, gap: np.ndarray, scale: np.ndarray) -> None:
        """``entering_too_fast`` for the rows the bounded solve had to move (``gap = G q''
        - lower`` below zero: the strongest braking the joints allow falls short), one
        per streak of such samples, with the streak's largest move."""
        short = gap < -BINDING_TOLERANCE * scale
        if not np.any(short):
            self._moved = None
            return
        worst = int(np.argmin(gap))
        most = float(-gap[worst])
        if self._moved is not None:
            most = max(most, self._moved[1])
        detail = (
            "no acceleration keeps every row within the joints' bounds and the rolling "
            f"constraint: rows moved by up to {most:.3g} m/s^2 (braked as hard as the "
            "joints allow)"
        )
        if self._moved is None:
            pairs = np.r_[rows.distances.index, rows.ahead]
            self._event(t, "entering_too_fast", int(pairs[worst]), detail)
            self._moved = (self.events[-1], most)
        else:
            self._moved[0]["detail"] = detail
            self._moved = (self._moved[0], most)

    def _event(self, t: float, kind: str, pair: int, detail: str) -> None:
        self.events.append(
            {"t": float(t), "kind": kind, "pair": self.labels[pair], "detail": detail}
        )

    def record(self, count: int) -> CollisionRecord:
        """The :class:`CollisionRecord` of the first ``count`` samples."""
        c = self.constraints
        return CollisionRecord(
            pairs=self.labels,
            distances=self.distances[:count],
            active=self.active[:count],
            binding=self.binding[:count],
            events=list(self.events),
            security_distance=c.security_distance,
            self_security_distance=c.self_security_distance,
            detection_distance=c.detection_distance,
        )


__all__ = ["BINDING_TOLERANCE", "CollisionRecord", "CollisionSamples", "pair_labels"]
