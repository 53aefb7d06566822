"""A planned run: sampled trajectories, its status and the metrics users compare."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .collision.summary import collision_summary
from .limits.summary import limits_summary

if TYPE_CHECKING:
    from .collision.record import CollisionRecord

STATUS_OK = "ok"
STATUS_DIVERGED = "diverged"
STATUS_SINGULAR = "singular"


@dataclass
class Result:
    """Samples of one run, ``N`` rows at ``t = 0, dt, ...`` up to the end or divergence.

    Attributes:
        coordinate_names: Names of the ``nv`` generalised coordinates.
        component_names: Names of the ``m`` task components.
        wheel_indices: Indices of the wheel coordinates.
        platform_indices: Indices of the platform coordinates.
        t: (N,) [s]; q, q_dot, q_ddot: (N, nv); error: (N, m) ``e = f(q) - d``;
        error_rate: (N, m); manipulability: (N,); wheel_speed_norm: (N,) [rad/s];
        constraint_residual: (N,) ``||A q'||``; reference: (N, m) ``d(t)``;
        switching: (N,) ``c`` of Eq. (21) (nan for Eq. (13)).
        status: ``ok``, ``diverged`` or ``singular``; diverged_at: time [s] or None.
        limits: The :class:`mmplan.limits.JointLimits` the run respected (None: off);
        slack: (N,) ``||s||`` of the task rows relaxed because the joint bounds left no
        exact solution (0 where the task rows held); bounded: (N, nv) bool, the joint
        bounds active at each sample (both None without limits).
        projection: (N,) ``||dq'||`` of the correction of ``q'`` onto the null space of
            ``A(q)`` made at the end of the step that reached each sample (0.0: none; a
            step that used the bounded solve, ``rk4`` and ``adaptive``:
            :class:`mmplan.integrators.RollingProjection`); None without limits.
        collision: The :class:`mmplan.collision.record.CollisionRecord` of the run
            (None: the collision limit is off).
    """

    coordinate_names: tuple[str, ...]
    component_names: tuple[str, ...]
    platform_indices: np.ndarray
    wheel_indices: np.ndarray
    generator: str
    dt: float
    duration: float
    t: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    error: np.ndarray
    error_rate: np.ndarray
    reference: np.ndarray
    manipulability: np.ndarray
    constraint_residual: np.ndarray
    switching: np.ndarray
    status: str = STATUS_OK
    diverged_at: float | None = None
    message: str = ""
    wall_time_s: float = 0.0
    evaluations: int = 0
    warnings: list[str] = field(default_factory=list)
    limits: Any = None  # mmplan.limits.JointLimits in force, or None
    slack: np.ndarray | None = None  # (N,) ||s|| of the task rows relaxed by the bounds
    bounded: np.ndarray | None = None  # (N, nv) bool: joint bounds active at the sample
    collision: CollisionRecord | None = None  # None: the collision limit is off
    projection: np.ndarray | None = None  # (N,) ||dq'|| of the rolling correction

    @property
    def steps(self) -> int:
        """Integration steps taken (samples after the first)."""
        return max(len(self.t) - 1, 0)

    @property
    def wheel_speed_norm(self) -> np.ndarray:
        """``||(phi_1', phi_2', ...)||`` per sample, (N,) [rad/s]."""
        return np.linalg.norm(self.q_dot[:, self.wheel_indices], axis=1)

    @property
    def error_norm(self) -> np.ndarray:
        """``||e||`` per sample, (N,)."""
        return np.linalg.norm(self.error, axis=1)

    def columns(self) -> tuple[list[str], np.ndarray]:
        """Column names (:func:`trajectory_columns`) and the (N, C) table of
        ``trajectory.csv``."""
        blocks = [self.t[:, None]]
        for i in range(len(self.coordinate_names)):
            blocks.append(np.stack([self.q[:, i], self.q_dot[:, i], self.q_ddot[:, i]], axis=1))
        names = trajectory_columns(self.coordinate_names, self.error.shape[1])
        blocks += [
            self.error,
            self.reference,
            self.manipulability[:, None],
            self.wheel_speed_norm[:, None],
            self.constraint_residual[:, None],
        ]
        return names, np.concatenate(blocks, axis=1)


def trajectory_columns(coordinate_names: tuple[str, ...] | list[str], m: int) -> list[str]:
    """Column names of ``trajectory.csv`` for a robot's coordinates and ``m`` task rows:
    ``t``, then ``name, name_dot, name_ddot`` per coordinate, ``e_1..e_m``, ``d_1..d_m``,
    ``manipulability``, ``wheel_speed_norm``, ``constraint_residual``."""
    names = ["t"]
    for name in coordinate_names:
        names += [name, f"{name}_dot", f"{name}_ddot"]
    names += [f"e_{i + 1}" for i in range(m)] + [f"d_{i + 1}" for i in range(m)]
    return names + ["manipulability", "wheel_speed_norm", "constraint_residual"]


def first_index_staying_below(values: np.ndarray, threshold: float) -> int | None:
    """First ``i`` such that ``values[j] < threshold`` for every ``j >= i``; None if the
    last value is not below it."""
    if len(values) == 0 or not values[-1] < threshold:
        return None
    above = np.flatnonzero(~(values < threshold))
    return 0 if above.size == 0 else int(above[-1] + 1)


def first_time_staying_below(t: np.ndarray, values: np.ndarray, threshold: float) -> float | None:
    """``t`` at :func:`first_index_staying_below` (rounded by :func:`sample_time`)."""
    index = first_index_staying_below(values, threshold)
    return None if index is None else sample_time(t[index])


def sample_time(t: float) -> float:
    """A sample time for the summary, without the float noise of ``k * dt``
    (11.043000000000001 -> 11.043): rounded to 1e-9 s."""
    return round(float(t), 9)


def summarize(
    result: Result, tracking_threshold: float = 1e-3, stopped_wheel_speed: float = 0.1
) -> dict[str, Any]:
    """Metrics of ``summary.json``; every value finite or None (never NaN).

    The tracking stage starts at the first time after which ``||e||`` stays below
    ``tracking_threshold`` (so its max error is below the threshold by definition: it
    compares how well and how late runs settle); ``tracking_first_reached_s`` is the
    first time ``||e||`` gets below the threshold at all, and
    ``tracking_error_max_after_first_reach`` the largest ``||e||`` from then on, which
    shows a run that reaches the reference and leaves it again. The platform is stopped
    from the first time after which the wheel-speed norm stays below
    ``stopped_wheel_speed``.
    """
    t, e_norm, wheels = result.t, result.error_norm, result.wheel_speed_norm
    start_index = first_index_staying_below(e_norm, tracking_threshold)
    tracking_start = None if start_index is None else sample_time(t[start_index])
    stopped_at = first_time_staying_below(t, wheels, stopped_wheel_speed)
    stage = np.zeros(len(t), bool)
    if start_index is not None:
        stage[start_index:] = True
    below = np.flatnonzero(e_norm < tracking_threshold)
    first_reached = sample_time(t[below[0]]) if below.size else None
    after_reach = e_norm[below[0] :] if below.size else e_norm[:0]
    wall = result.wall_time_s
    simulated = float(t[-1]) if len(t) else 0.0

    def stat(fn, values):
        return _finite(fn(values)) if values.size else None

    return {
        "status": result.status,
        "diverged_at": result.diverged_at,
        "message": result.message,
        "generator": result.generator,
        "steps": result.steps,
        "samples": int(len(t)),
        "dt": result.dt,
        "duration": result.duration,
        "simulated_time_s": simulated,
        "wall_time_s": wall,
        "evaluations": result.evaluations,
        "us_per_step": _finite(1e6 * wall / result.steps) if result.steps else None,
        "real_time_factor": _finite(simulated / wall) if wall > 0 else None,
        "tracking_threshold": tracking_threshold,
        "tracking_start_s": tracking_start,
        "tracking_error_max": stat(np.max, e_norm[stage]),
        "tracking_error_rms": stat(lambda x: np.sqrt(np.mean(x**2)), e_norm[stage]),
        "tracking_first_reached_s": first_reached,
        "tracking_error_max_after_first_reach": stat(np.max, after_reach),
        "wheel_speed_mean": stat(np.mean, wheels[stage]),
        "wheel_speed_max": stat(np.max, wheels[stage]),
        "manipulability_min": stat(np.min, result.manipulability),
        "manipulability_max": stat(np.max, result.manipulability),
        "constraint_residual_max": stat(np.max, result.constraint_residual),
        "stopped_wheel_speed": stopped_wheel_speed,
        "platform_stopped_at_s": stopped_at,
        "final_error_norm": stat(lambda x: x[-1], e_norm),
        "warnings": list(result.warnings),
        "limits": _limits_summary(result),
        "collision": collision_summary(result.collision, t, result.dt),
        "rolling_projection": _projection_summary(t, result.projection),
    }


def _projection_summary(t: np.ndarray, corrections: np.ndarray | None) -> dict | None:
    """The corrections of ``q'`` onto the null space of ``A(q)`` after steps that used the
    bounded solve: how many, the largest ``||dq'||`` and the first and last sample time
    reached by one (None without limits)."""
    if corrections is None:
        return None
    on = np.flatnonzero(corrections > 0)
    return {
        "steps": int(on.size),
        "correction_max": float(corrections.max()) if corrections.size else 0.0,
        "first_s": round(float(t[on[0]]), 9) if on.size else None,
        "last_s": round(float(t[on[-1]]), 9) if on.size else None,
    }


def _limits_summary(result: Result) -> dict[str, Any]:
    return limits_summary(
        result.limits,
        result.t,
        result.q,
        result.q_dot,
        result.q_ddot,
        result.dt,
        result.bounded,
        result.slack,
    )


def _finite(x: Any) -> float | None:
    x = float(x)
    return x if math.isfinite(x) else None
