"""The bounded least-squares problem behind Eq. (20) / (13), solved by DAQP.

METHOD.md ("Beyond the paper"): Eq. (20)'s acceleration is the minimiser of
``1/2 ||x - q0''||^2`` subject to ``Jx x = -b``, Eq. (13)'s the same with ``q0'' = 0``.
With joint bounds (:mod:`mmplan.limits.joint_limits`) it becomes the QP::

    min_x  1/2 ||x - q0''||^2
    s.t.   A x = -b_A            (Pfaffian rows: hard, the wheels never slip)
           J x = -b_J            (task rows)
           lb <= x <= ub

solved with hard task rows first; only when that is infeasible (the bounds do not let
the task's error dynamics hold) are the task rows relaxed through a slack ``s``::

    min_{x,s} 1/2 ||x - q0''||^2 + W/2 ||s||^2   s.t.  A x = -b_A,  J x + s = -b_J,  lb <= x <= ub

With a damped inverse (``generator.damping = lambda > 0``) the relaxed form with
``W = 1/lambda^2`` is used whenever a bound is active: it is exactly the damped
task-priority solution of METHOD.md when no bound is active, so the two agree.

DAQP (dual active-set, dense; Arnstrom et al., IEEE TAC 2022) solves each QP; the
active bounds of the previous solve warm-start the next.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..exceptions import MmplanError

#: DAQP's infinity (its bounds at or beyond this are ignored).
_DAQP_INF = 1e30
_EQUALITY = 5
_ACTIVE = 1


class LimitsInfeasible(MmplanError):
    """No acceleration keeps both the Pfaffian rows and the joint bounds at time ``t``."""

    def __init__(self, t: float, reason: str):
        self.t = t
        super().__init__(f"joint limits cannot be met at t = {t:.4f} s: {reason}")


class BoundedSolution(NamedTuple):
    """A solve of the bounded problem."""

    q_ddot: np.ndarray  # (nv,)
    slack: np.ndarray  # (m,) s = -b_J - J x (zeros when the task rows hold)
    active: np.ndarray  # (nv,) bool: bounds active at the solution


class BoundedSolver:
    """Solves the module's QP for fixed sizes ``nv, m, k`` (buffers reused).

    Args:
        nv, m, k: Coordinates, task rows, Pfaffian rows.
        slack_weight: ``W`` of the relaxed problem (used when the hard one is infeasible).
        damping: ``lambda`` of the generator's damped inverse; > 0 always relaxes the
            task rows with ``W = 1/lambda^2``.
    """

    def __init__(self, nv: int, m: int, k: int, slack_weight: float = 1e6, damping: float = 0.0):
        self.nv, self.m, self.k = nv, m, k
        self.weight = 1.0 / damping**2 if damping > 0 else float(slack_weight)
        self.always_relaxed = damping > 0
        self._hard_H = np.eye(nv)
        self._relaxed_H = np.diag(np.r_[np.ones(nv), np.full(m, self.weight)])
        self._hard_sense = np.r_[np.zeros(nv), np.full(m + k, _EQUALITY)].astype(np.int32)
        self._relaxed_sense = np.r_[np.zeros(nv + m), np.full(m + k, _EQUALITY)].astype(np.int32)
        self._warm = np.zeros(nv, dtype=bool)
        self.solves = 0

    def solve(
        self,
        t: float,
        q0: np.ndarray,
        J: np.ndarray,
        b_J: np.ndarray,
        A: np.ndarray,
        b_A: np.ndarray,
        lb: np.ndarray,
        ub: np.ndarray,
    ) -> BoundedSolution:
        """The QP's solution for ``q0''`` (nv,), ``J`` (m, nv), ``b_J`` (m,), ``A``
        (k, nv), ``b_A`` (k,), bounds (nv,); raises LimitsInfeasible if even the relaxed
        problem has no solution (the bounds contradict the Pfaffian rows)."""
        import daqp

        nv, m = self.nv, self.m
        lo = np.maximum(lb, -_DAQP_INF)
        hi = np.minimum(ub, _DAQP_INF)
        if not self.always_relaxed:
            rows = np.vstack([J, A])
            rhs = -np.r_[b_J, b_A]
            sense = self._hard_sense.copy()
            sense[:nv][self._warm] = _ACTIVE
            x, _, flag, info = daqp.solve(
                self._hard_H, -q0, rows, np.r_[hi, rhs], np.r_[lo, rhs], sense
            )
            self.solves += 1
            if flag >= 1:
                return self._solution(np.array(x[:nv]), np.zeros(m), info, lo, hi)
        rows = np.zeros((m + self.k, nv + m))
        rows[:m, :nv] = J
        rows[:m, nv:] = np.eye(m)
        rows[m:, :nv] = A
        rhs = -np.r_[b_J, b_A]
        sense = self._relaxed_sense.copy()
        sense[:nv][self._warm] = _ACTIVE
        free = np.full(m, _DAQP_INF)
        x, _, flag, info = daqp.solve(
            self._relaxed_H,
            np.r_[-q0, np.zeros(m)],
            rows,
            np.r_[hi, free, rhs],
            np.r_[lo, -free, rhs],
            sense,
        )
        self.solves += 1
        if flag < 1:
            raise LimitsInfeasible(
                t, f"the QP solver (DAQP) returned exit flag {flag} with the task relaxed"
            )
        x = np.array(x)
        return self._solution(x[:nv], x[nv:], info, lo, hi)

    def _solution(self, x, slack, info, lo, hi) -> BoundedSolution:
        lam = np.asarray(info["lam"])[: self.nv]
        active = lam != 0.0
        self._warm = active
        # DAQP meets an active bound to its primal tolerance; put it on the bound.
        x = np.where(active & (x > hi), hi, np.where(active & (x < lo), lo, x))
        return BoundedSolution(x, slack, active)


__all__ = ["BoundedSolution", "BoundedSolver", "LimitsInfeasible"]
