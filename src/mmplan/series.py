"""The series a figure draws, taken from a finished run or read back from its files.

:class:`RunSeries` holds exactly what the figures plot, so a figure drawn right after a
run (:meth:`RunSeries.from_result`) and one redrawn later from ``trajectory.csv``
(:func:`mmplan.run_folder.load_run_dir`) draw the same numbers (the CSV keeps full
double precision).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .collision.summary import by_label
from .result import Result

if TYPE_CHECKING:
    from .config import TaskFile


@dataclass(frozen=True)
class RunSeries:
    """One run's plotted series, ``N`` samples (up to the divergence of a diverged run).

    Attributes:
        label: Run name shown in legends (the task file's ``name``).
        generator: ``eq13`` or ``eq20``.
        t: (N,) sample times [s].
        wheel_speed_norm: (N,) ``||(phi_1', phi_2')||`` [rad/s] (Figs. 2/3).
        manipulability: (N,) arm manipulability ``v(q)`` [m^m] (Figs. 4/5).
        error: (N, m) tracking error ``e = f(q) - d`` [m] (Figs. 6/7: E1, E2).
        reference: (N, m) reference ``d(t)`` [m].
        platform_xy: (N, 2) platform position ``(x_c, y_c)`` [m].
        component_names: Task components (``x``, ``y``).
        status: ``ok``, ``diverged`` or ``singular``; diverged_at: time [s] or None.
        tracking_start_s: Start of the run's tracking stage [s] (``||e||`` stays below
            ``tracking_threshold`` from then on) or None.
        duration: Requested duration [s].
        joint_range_names: Coordinates with a position range (joint limits on).
        joint_positions: (N, len(joint_range_names)) positions normalised to their
            ranges, ``(q - lower) / (upper - lower)``: 0 and 1 are the limits.
        clearance_pairs: Labels of the collision link pairs (collision limit on).
        clearance: (N, len(clearance_pairs)) their signed distances [m] (the smallest
            over each link pair's shapes), nan beyond the detection distance (None: the
            collision limit is off).
        security_distances: ``(d_s to obstacles, d_s between the robot's links)`` [m].
    """

    label: str
    generator: str
    t: np.ndarray
    wheel_speed_norm: np.ndarray
    manipulability: np.ndarray
    error: np.ndarray
    reference: np.ndarray
    platform_xy: np.ndarray
    component_names: tuple[str, ...]
    status: str
    diverged_at: float | None
    message: str
    tracking_start_s: float | None
    tracking_threshold: float
    duration: float
    joint_range_names: tuple[str, ...] = ()
    joint_positions: np.ndarray | None = None
    clearance_pairs: tuple[str, ...] = ()
    clearance: np.ndarray | None = None
    security_distances: tuple[float, float] | None = None

    @property
    def end_effector(self) -> np.ndarray:
        """(N, m) end-effector position ``f(q) = d + e`` [m]."""
        return self.reference + self.error

    @property
    def error_norm(self) -> np.ndarray:
        """(N,) ``||e||`` [m]."""
        return np.linalg.norm(self.error, axis=1)

    @property
    def stopped_early(self) -> bool:
        """True for a run that diverged or hit a singularity before its duration."""
        return self.status != "ok"

    @classmethod
    def from_result(
        cls, result: Result, summary: dict[str, Any], config: TaskFile, label: str | None = None
    ) -> RunSeries:
        """The series of a run just computed (``summary`` from :func:`mmplan.summarize`)."""
        names = list(result.coordinate_names)
        xy = [names.index(config.platform.x), names.index(config.platform.y)]
        return cls(
            label=label or config.name or result.generator,
            generator=result.generator,
            t=result.t,
            wheel_speed_norm=result.wheel_speed_norm,
            manipulability=result.manipulability,
            error=result.error,
            reference=result.reference,
            platform_xy=result.q[:, xy],
            component_names=tuple(result.component_names),
            status=result.status,
            diverged_at=result.diverged_at,
            message=result.message,
            tracking_start_s=summary.get("tracking_start_s"),
            tracking_threshold=float(
                summary.get("tracking_threshold", config.metrics.tracking_threshold)
            ),
            duration=result.duration,
            **normalised_positions(result.q, result.limits),
            **clearance_fields(result.collision),
        )


def normalised_positions(q: np.ndarray, limits) -> dict[str, Any]:
    """``joint_range_names`` and ``joint_positions`` of :class:`RunSeries` for positions
    ``q`` (N, nv) and a :class:`mmplan.limits.JointLimits` (nothing when None)."""
    if limits is None:
        return {}
    ranged = np.flatnonzero(np.isfinite(limits.lower) & np.isfinite(limits.upper))
    if not ranged.size:
        return {}
    lower, upper = limits.lower[ranged], limits.upper[ranged]
    return {
        "joint_range_names": tuple(limits.names[i] for i in ranged),
        "joint_positions": (q[:, ranged] - lower) / (upper - lower),
    }


def clearance_fields(record) -> dict[str, Any]:
    """``clearance_pairs``, ``clearance`` and ``security_distances`` of
    :class:`RunSeries` from a :class:`mmplan.collision.record.CollisionRecord` (nothing
    when None)."""
    if record is None:
        return {}
    labels, distances = by_label(tuple(record.pairs), record.distances)
    return {
        "clearance_pairs": labels,
        "clearance": distances,
        "security_distances": (
            float(record.security_distance),
            float(record.self_security_distance),
        ),
    }
