"""Compiled inner loops (numba), one module per family, for online rates.

A generator evaluation is a handful of tiny dense operations (matrices of a few rows and
at most a few dozen columns). In numpy each costs about a microsecond of call overhead,
whatever its size; compiled, the whole chain of them is one call. Every kernel is plain
loops over the given shapes, states the equation it computes and equals numpy's result
up to the order of floating-point sums (tests check each against a numpy twin):

- :mod:`.linalg`: Cholesky factorisation and solve;
- :mod:`.generators`: the Eq. (13) / (20) solve, ``b`` of Eq. (13), and the whole
  evaluation past the kinematics in one call (``fused_evaluation``, the task's terms
  formed there or given);
- :mod:`.objectives`: the manipulability ``v`` and ``grad_q v``, Eq. (20)'s ``q0''``;
- :mod:`.limits`: the viability bounds and the bounded solve's buffers;
- :mod:`.collision`: the bounding-sphere prefilter and the collision rows' bounds;
- :mod:`.drift`: the collision rows' drift in closed form from the witness features;
- :mod:`.integrators`: RK4 stages, the sampled-data hold, the divergence check;
- :mod:`.daqp`: the bounded QP built, solved by DAQP's C library and read back in one
  call (not imported here: it loads numba and that library, where
  :mod:`mmplan.limits.daqp_native` finds the daqp version it is written for).

numba is imported on the first call of any kernel (:mod:`.lazy`). The names below are
re-exported for tests and interactive use; the hot paths call the family modules.
"""

from . import collision, drift, generators, integrators, lazy, limits, linalg, objectives
from .generators import RANK_TOLERANCE, extended_rhs, solve_extended
from .integrators import all_finite, hold, rk4_finish, rk4_stage, state_within
from .limits import qp_fill, qp_finish, qp_rows, viability_bounds, within_bounds, within_rows
from .linalg import cholesky_in_place, cholesky_solve_in_place
from .objectives import (
    MANIPULABILITY_QR_THRESHOLD,
    gradient_sum,
    manipulability_gradient,
    manipulability_gradient_qr,
    platform_frame_arm_jacobian,
    weighted_sum,
)

lazy.register(globals())

__all__ = [
    "MANIPULABILITY_QR_THRESHOLD",
    "RANK_TOLERANCE",
    "all_finite",
    "cholesky_in_place",
    "cholesky_solve_in_place",
    "collision",
    "drift",
    "extended_rhs",
    "generators",
    "gradient_sum",
    "hold",
    "integrators",
    "limits",
    "linalg",
    "manipulability_gradient",
    "manipulability_gradient_qr",
    "objectives",
    "platform_frame_arm_jacobian",
    "qp_fill",
    "qp_finish",
    "qp_rows",
    "rk4_finish",
    "rk4_stage",
    "solve_extended",
    "state_within",
    "viability_bounds",
    "weighted_sum",
    "within_bounds",
    "within_rows",
]
