"""Joint position, velocity and acceleration limits and their viability bounds.

Per coordinate ``i``: ``q_min <= q_i <= q_max``, ``|q_i'| <= v_max``, ``|q_i''| <= a_max``
(``inf`` where a kind does not apply). The acceleration bounds of one step of length
``dt`` are those of A. Del Prete, "Joint Position and Velocity Bounds in Discrete-Time
Acceleration/Torque Control of Robot Manipulators", IEEE RA-L 3(1), 2018 (METHOD.md,
"Beyond the paper", joint bounds), for an acceleration held over the step::

    position in one step:  q'' <= 2 (q_max - q - dt q') / dt^2
    velocity in one step:  q'' <= (v_max - q') / dt
    viability (can still stop before q_max decelerating at a_max):
        q'' <= ( -(2 q' + a_max dt) + sqrt(a_max (a_max dt^2 - 4 dt q' + 8 (q_max - q))) )
               / (2 dt)
    acceleration:          q'' <= a_max

``ub`` is the smallest of these and ``lb`` their mirror image. Any acceleration profile
``a(s)`` with ``lb <= a(s) <= ub`` for ``s`` in the step (not only a constant one) ends
the step inside the bounds, because ``q(dt) = q + dt q' + int_0^dt (dt - s) a(s) ds`` and
``q'(dt) = q' + int_0^dt a(s) ds`` are monotone in ``a``: this is why the integrators
evaluate the bounds once per step, at its start (RK4's stages, adaptive sub-steps).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ConfigError, MmplanError
from ..kernels import limits as limit_kernels
from ..model import RobotModel
from .build import joint_limit_fields
from .limit import Limit, StepConstraints

#: Acceleration limit [rad/s^2 or m/s^2] of every coordinate that has a position or
#: velocity limit and no acceleration limit of its own (URDF has none).
DEFAULT_ACCELERATION = 10.0


@dataclass(frozen=True)
class JointLimits(Limit):
    """Box limits of the ``nv`` coordinates (mmplan's unwrapped coordinates).

    Attributes:
        names: Coordinate names, (nv,).
        lower, upper: Position range [rad or m], ``-inf`` / ``inf`` where unbounded
            (continuous joints, the planar root); the margin is already applied.
        velocity: ``v_max`` > 0 [rad/s or m/s], ``inf`` where unbounded.
        acceleration: ``a_max`` > 0 [rad/s^2 or m/s^2], ``inf`` where unbounded.
        margin: Distance [rad or m] by which the URDF / configured range was shrunk.
        sources: Per coordinate, where its limits come from (``urdf``, ``task file``;
            ``, limits.acceleration`` where the task file's default ``a_max`` applies).
    """

    names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    margin: float = 0.0
    sources: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        n = len(self.names)
        for field in ("lower", "upper", "velocity", "acceleration"):
            value = np.array(getattr(self, field), dtype=float)
            if value.shape != (n,):
                raise MmplanError(f"limits {field} must have shape ({n},), got {value.shape}")
            value.setflags(write=False)
            object.__setattr__(self, field, value)
        for i, name in enumerate(self.names):
            if np.isnan(self.lower[i]) or np.isnan(self.upper[i]) or self.lower[i] > self.upper[i]:
                raise MmplanError(
                    f"joint '{name}': lower position limit {self.lower[i]:g} exceeds upper "
                    f"{self.upper[i]:g}"
                )
            for kind in ("velocity", "acceleration"):
                value = getattr(self, kind)[i]
                if not value > 0:
                    raise MmplanError(
                        f"joint '{name}': {kind} limit must be positive, got {value:g}"
                    )
        bounded = np.isfinite(self.lower) | np.isfinite(self.upper)
        if np.any(bounded & ~np.isfinite(self.acceleration)):
            bad = [self.names[i] for i in np.flatnonzero(bounded & ~np.isfinite(self.acceleration))]
            raise MmplanError(
                f"joints {bad} have a position range but no acceleration limit: the "
                "viability bound needs a finite a_max"
            )
        object.__setattr__(
            self, "_active", bounded | np.isfinite(self.velocity) | np.isfinite(self.acceleration)
        )
        table = np.array([self.lower, self.upper, self.velocity, self.acceleration])
        object.__setattr__(self, "_table", table)  # (4, nv): one kernel argument

    @property
    def nv(self) -> int:
        """Number of coordinates."""
        return len(self.names)

    @property
    def table(self) -> np.ndarray:
        """The limits as one array (4, nv): rows lower, upper, velocity, acceleration (the
        compiled calls' argument; read only by convention)."""
        return self._table  # type: ignore[attr-defined]

    @property
    def limited(self) -> np.ndarray:
        """Boolean mask (nv,) of the coordinates with at least one finite limit."""
        return self._active  # type: ignore[attr-defined]

    @property
    def any(self) -> bool:
        """True when some coordinate has a finite limit."""
        return bool(np.any(self.limited))

    def position_violation(self, q: np.ndarray) -> list[tuple[str, float, float, float]]:
        """``(name, value, lower, upper)`` of every coordinate of ``q`` outside its range."""
        out = []
        for i in np.flatnonzero((q < self.lower) | (q > self.upper)):
            out.append((self.names[i], float(q[i]), float(self.lower[i]), float(self.upper[i])))
        return out

    model_free = True  # the bounds need no kinematics

    @property
    def restricts(self) -> bool:
        """True when some coordinate has a finite limit (:attr:`any`)."""
        return self.any

    def admits(self, q: np.ndarray, q_dot: np.ndarray, dt: float, q_ddot: np.ndarray) -> bool:
        """True when ``q''`` keeps the box :meth:`constraints` would return (the same
        arithmetic in one compiled call, no box built)."""
        if not dt > 0:
            raise MmplanError(f"limits need a positive step dt, got {dt}")
        table = self._table  # type: ignore[attr-defined]
        return limit_kernels.viability_admits(q, q_dot, float(dt), table, q_ddot)

    def constraints(
        self, model: RobotModel | None, q: np.ndarray, q_dot: np.ndarray, dt: float
    ) -> StepConstraints:
        """Del Prete's bounds (module docstring) for a step of ``dt`` [s] from
        ``(q, q')``: the box ``lower, upper`` (nv,) each [/s^2], no rows (``model`` is
        not used). Where round-off or a state already past a limit leaves ``lb > ub``,
        both are set to the bound that moves away from the nearer position limit
        (decelerate toward the inside of the range)."""
        if not dt > 0:
            raise MmplanError(f"limits need a positive step dt, got {dt}")
        lb, ub = np.empty(q.size), np.empty(q.size)
        limit_kernels.viability_box(
            np.asarray(q, dtype=float),
            np.asarray(q_dot, dtype=float),
            float(dt),
            self._table,  # type: ignore[attr-defined]
            lb,
            ub,
        )
        return StepConstraints(lb, ub)

    @classmethod
    def from_config(cls, model: RobotModel, cfg: Any, **context: Any) -> JointLimits | None:
        """The URDF's limits with the task file's ``limits`` section
        (:func:`mmplan.limits.build.build_limits`; ``context``: ``path``, ``free``,
        ``ranges``)."""
        return build_limits(
            model,
            cfg.limits,
            free=context.get("free", ()),
            path=context.get("path"),
            ranges=context.get("ranges"),
        )


def build_limits(
    model: RobotModel,
    cfg: Any,
    free: Iterable[str] = (),
    path: str | None = None,
    ranges: dict[str, tuple[float, float]] | None = None,
) -> JointLimits | None:
    """:class:`JointLimits` of ``model`` with the ``limits`` section ``cfg``
    (:class:`mmplan.config.LimitsConfig`, see :func:`~mmplan.limits.build.joint_limit_fields`);
    None when ``cfg.enabled`` is false or no coordinate has a limit."""
    fields = joint_limit_fields(model, cfg, free, path, ranges)
    if fields is None:
        return None
    limits = JointLimits(**fields)
    return limits if limits.any else None


def check_initial_state(
    limits: JointLimits | None, q0: np.ndarray, q_dot0: np.ndarray, path: str | None
) -> list[str]:
    """Reject an initial ``q`` outside a position range (ConfigError naming the joint,
    its value and range); return warnings for initial rates over their limits."""
    if limits is None:
        return []
    for name, value, lower, upper in limits.position_violation(q0):
        raise ConfigError(
            f"initial {name} = {value:g} is outside its position range [{lower:g}, {upper:g}]"
            + (
                f" (URDF range shrunk by limits.margin = {limits.margin:g})"
                if limits.margin
                else ""
            ),
            path,
            f"initial_state.q.{name}",
        )
    notes = []
    for i in np.flatnonzero(np.abs(q_dot0) > limits.velocity):
        notes.append(
            f"initial_state.q_dot.{limits.names[i]} = {q_dot0[i]:g} exceeds its velocity "
            f"limit {limits.velocity[i]:g}: the bounds brake it as fast as a_max allows"
        )
    return notes
