"""One ``daqp.Model`` workspace of the bounded solve (:mod:`mmplan.limits.bounded_solve`)
with its data buffers: the Python path of every QP, and the reference the compiled path
(:mod:`mmplan.limits.daqp_native`) is checked against at its first use."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..kernels.daqp_layout import EQUALITY, INF


class ModelProblem:
    """One DAQP workspace (``daqp.Model``) of fixed size with its data buffers: ``n``
    variables (the first ``nb`` bounded), ``equalities`` equality rows, then
    ``inequalities`` two-sided rows."""

    def __init__(self, H: np.ndarray, nb: int, equalities: int, inequalities: int = 0):
        n = H.shape[0]
        rows = equalities + inequalities
        self.H = H
        self.f = np.zeros(n)
        self.A = np.zeros((rows, n))
        self.upper = np.full(n + rows, INF)
        self.lower = np.full(n + rows, -INF)
        self.sense = np.zeros(n + rows, dtype=np.int32)
        self.sense[n : n + equalities] = EQUALITY
        self.nb = nb
        self.equalities = equalities
        self.model: Any = None  # daqp.Model after the first solve

    def solve(self, warm: np.ndarray):
        """Solve with ``warm`` (nb,) as the initial active set of the bounds: DAQP sense
        flags, 0 (inactive), ``ACTIVE`` (lower) or ``ACTIVE | UPPER``."""
        import daqp

        sense = self.sense
        sense[: self.nb] = warm
        sense[self.H.shape[0] + self.equalities :] = 0
        if self.model is None:
            self.model = daqp.Model()
            self.model.setup(self.H, self.f, self.A, self.upper, self.lower, sense)
        else:
            self.model.update(f=self.f, A=self.A, bupper=self.upper, blower=self.lower, sense=sense)
        return self.model.solve()


__all__ = ["ModelProblem"]
