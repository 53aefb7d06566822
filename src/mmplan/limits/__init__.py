"""Joint limits (position, velocity, acceleration) and the bounded generator solve.

- :class:`Limit` (``limit.py``): the base class, one method turning the state at the
  start of a step into box bounds on ``q''``.
- :class:`JointLimits` (``joint_limits.py``): per-coordinate limits with A. Del Prete's
  viability bounds (RA-L 2018), METHOD.md "Joint bounds".
- :func:`build_limits` (``build.py``): the URDF's limits with a task file's ``limits``.
- :class:`BoundedSolver` (``bounded_solve.py``): Eq. (20) / (13) as a QP with those
  bounds (DAQP), the closed form whenever no bound is active.
"""

from .bounded_solve import BoundedSolution, BoundedSolver, LimitsInfeasible
from .build import build_limits, urdf_limits
from .joint_limits import DEFAULT_ACCELERATION, JointLimits
from .limit import Limit

#: Limit types by name (a new kind of limit: a file here and a line in this registry).
LIMITS: dict[str, type[Limit]] = {"joint": JointLimits}

__all__ = [
    "DEFAULT_ACCELERATION",
    "LIMITS",
    "BoundedSolution",
    "BoundedSolver",
    "JointLimits",
    "Limit",
    "LimitsInfeasible",
    "build_limits",
    "urdf_limits",
]
