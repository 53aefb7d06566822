"""Acceleration-level pseudo-inverse generator with Pfaffian constraints, Eq. (13)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .. import kernels
from ..exceptions import MmplanError, SingularityError
from ..model import RobotModel
from ..objectives import Manipulability
from ..platforms import PlatformConstraint
from ..tasks import Task


@dataclass(frozen=True)
class Gains:
    """Diagonal gains of the imposed error dynamics (METHOD.md):
    ``e'' + Lv e' + Ll e = 0`` and ``(A q')' + Lc (A q') = 0``.

    Each is a positive scalar or a sequence of positive per-row values [1/s^2, 1/s, 1/s].
    Defaults are the paper's: ``Ll = 1, Lv = 2, Lc = 3``.
    """

    Ll: float | Sequence[float] = 1.0
    Lv: float | Sequence[float] = 2.0
    Lc: float | Sequence[float] = 3.0
    _arrays: dict[str, np.ndarray] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("Ll", "Lv", "Lc"):
            value = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            if value.ndim != 1 or not np.all(np.isfinite(value)) or np.any(value <= 0):
                raise MmplanError(f"gain {name} must be positive, got {getattr(self, name)}")
            self._arrays[name] = value

    def vector(self, name: str, size: int) -> np.ndarray:
        """Gain ``name`` broadcast to shape (size,)."""
        value = self._arrays[name]
        if value.size not in (1, size):
            raise MmplanError(f"gain {name} has {value.size} values, expected 1 or {size}")
        return np.broadcast_to(value, (size,)).copy()


class Evaluation(NamedTuple):
    """One generator evaluation at ``(t, q, q')``, with the quantities a run records."""

    q_ddot: np.ndarray  # (nv,)
    error: np.ndarray  # e, (m,)
    error_rate: np.ndarray  # e', (m,)
    manipulability: float  # v(q)
    constraint_residual: np.ndarray  # A q', (k,)
    switching: float  # c of Eq. (21) (Eq. (20) only; nan for Eq. (13))


class Generator:
    """Eq. (13): ``q'' = -Jx# b`` with ``Jx = [J; A]`` and
    ``b = [J' q' - d'' + Lv (J q' - d') + Ll e;  A' q' + Lc A q']``.

    Subclasses add a null-space acceleration ``q0''`` (Eq. (20)); the solution is then
    ``q'' = -Jx# b + (I - Jx# Jx) q0'' = q0'' - Jx^T G^-1 (b + Jx q0'')`` with
    ``G = Jx Jx^T + lambda^2 I``: one Cholesky solve of an (m+k)-square system, no
    explicit inverse. ``lambda = 0`` is the paper's exact pseudo-inverse; ``lambda > 0``
    the damped least-squares inverse for near-singular configurations.

    Args:
        model: Robot model.
        task: Primary task with its reference.
        platform: Pfaffian constraint plugin.
        arm_indices: Arm coordinates ``q_r`` (default: every coordinate not the platform's).
        gains: ``Ll, Lv, Lc``.
        damping: ``lambda`` of the damped pseudo-inverse [same units as ``Jx``].
    """

    name = "eq13"

    def __init__(
        self,
        model: RobotModel,
        task: Task,
        platform: PlatformConstraint,
        gains: Gains | None = None,
        damping: float = 0.0,
        arm_indices: np.ndarray | None = None,
    ):
        if not damping >= 0:
            raise MmplanError(f"damping must be >= 0, got {damping}")
        gains = gains or Gains()
        self.model = model
        self.task = task
        self.platform = platform
        if arm_indices is None:
            arm_indices = complement(model.nv, platform.platform_indices)
        self.arm_indices = np.asarray(arm_indices, dtype=int)
        self.m = task.dim
        self.k = platform.num_constraints
        self.nv = model.nv
        if self.m + self.k > self.nv:
            raise MmplanError(
                f"task dimension {self.m} + {self.k} constraints exceed the {self.nv} "
                "coordinates: the extended Jacobian cannot have full row rank"
            )
        self.Ll = gains.vector("Ll", self.m)
        self.Lv = gains.vector("Lv", self.m)
        self.Lc = gains.vector("Lc", self.k)
        self.damping = float(damping)
        self.manipulability = Manipulability(
            model,
            task.frame_id,
            task.manipulability_rows,
            self.arm_indices,
            platform.platform_indices,
        )
        self._damping_sq = self.damping**2
        self._zero_q0 = np.zeros(self.nv)

    # -------------------------------------------------------------------- Eq. (13)
    @staticmethod
    def _singular(t: float) -> SingularityError:
        return SingularityError(
            f"extended Jacobian [J; A] lost rank at t = {t:.4f} s; set generator.damping"
            " > 0 for a damped pseudo-inverse"
        )

    def null_space_acceleration(
        self,
        t: float,
        q: np.ndarray,
        q_dot: np.ndarray,
        error: np.ndarray,
        error_rate: np.ndarray,
        record: bool = True,
    ) -> tuple[np.ndarray | None, float, float]:
        """``(q0'', v, c)``: null-space acceleration (None for Eq. (13)), the arm's
        manipulability and the switching value. Eq. (13) has no null-space term; ``v``
        is computed only to be recorded (``record``; nan otherwise)."""
        if not record:
            return None, float("nan"), float("nan")
        jacobian = self.model.frame_jacobian(self.task.frame_id)
        return None, self.manipulability.value(jacobian), float("nan")

    def evaluate(self, t: float, q: np.ndarray, q_dot: np.ndarray) -> Evaluation:
        """Commanded acceleration and the recorded quantities at ``(t, q, q')``.

        One kinematics update, the task and platform terms, then Eq. (13) / (20) in one
        compiled call (:func:`mmplan.kernels.solve_extended`): ``G = Jx Jx^T + lambda^2 I``
        is factored by Cholesky, no inverse is formed. Returned arrays are new.
        """
        return self._evaluate(t, q, q_dot, True)

    def _evaluate(self, t: float, q: np.ndarray, q_dot: np.ndarray, record: bool):
        """:meth:`evaluate`; with ``record=False`` what is only recorded (Eq. (13)'s
        manipulability) is left nan."""
        self.model.update(q, q_dot)
        ts = self.task.compute(self.model, q_dot, t)
        platform = self.platform
        q0, manip, c = self.null_space_acceleration(t, q, q_dot, ts.error, ts.error_rate, record)
        q_ddot = np.empty(self.nv)
        residual = np.empty(self.k)
        if not kernels.solve_extended(
            ts.jacobian,
            ts.drift,
            ts.error,
            ts.error_rate,
            platform.compute_matrix(q),
            platform.compute_drift(q, q_dot),
            q_dot,
            self.Ll,
            self.Lv,
            self.Lc,
            self._zero_q0 if q0 is None else q0,
            self._damping_sq,
            q_ddot,
            residual,
        ):
            if not (np.isfinite(ts.jacobian).all() and np.isfinite(ts.drift).all()):
                # inf / nan in G fails the pivot test too, but that is no lost rank
                from ..integrators import Diverged

                raise Diverged(t, "numeric overflow: the task Jacobian or drift is not finite")
            raise self._singular(t)
        return Evaluation(q_ddot, ts.error, ts.error_rate, manip, residual, c)

    def acceleration(self, t: float, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Commanded acceleration ``q''`` at ``(t, q, q')``, shape (nv,) (the RK4 stages:
        nothing is computed only to be recorded)."""
        return self._evaluate(t, q, q_dot, False).q_ddot


def complement(n: int, indices: np.ndarray) -> np.ndarray:
    """``0..n-1`` without ``indices``, sorted, shape (n - len(unique indices),): what
    ``np.setdiff1d(np.arange(n), indices)`` gives, without its import of numpy.ma (a
    start-up cost of ``mmplan validate``)."""
    keep = np.ones(n, dtype=bool)
    keep[np.asarray(indices, dtype=int)] = False
    return np.flatnonzero(keep)
