"""The limits family: what a step may ask of ``q''``, and the bounded generator solve.

- :class:`Limit`, :class:`StepConstraints` (``limit.py``): the base class, one method
  turning the state at the start of a step into a box and general rows on ``q''``;
  :func:`combine` joins several limits' asks.
- :class:`JointLimits` (``joint_limits.py``): per-coordinate limits with A. Del Prete's
  viability bounds (RA-L 2018), METHOD.md "Beyond the paper"; :func:`build_limits` the
  URDF's limits with a task file's ``limits`` (``build.py``).
- :data:`LIMITS`, :func:`limits_from_config` (``registry.py``): the registry and its
  reader.
- :class:`BoundedSolver` (``bounded_solve.py``): Eq. (20) / (13) as a QP with those
  boxes and rows (DAQP), the closed form whenever none is active; ``daqp_native.py``:
  DAQP's workspaces called from compiled code (daqp 0.11, else ``daqp.Model``).
"""

from ..exceptions import LimitsInfeasible
from .bounded_solve import BoundedSolution, BoundedSolver
from .build import urdf_limits
from .joint_limits import DEFAULT_ACCELERATION, JointLimits, build_limits, check_initial_state
from .limit import Limit, LimitRecording, StepConstraints, combine
from .registry import LIMITS, limits_from_config

__all__ = [
    "DEFAULT_ACCELERATION",
    "LIMITS",
    "BoundedSolution",
    "BoundedSolver",
    "JointLimits",
    "Limit",
    "LimitRecording",
    "LimitsInfeasible",
    "StepConstraints",
    "build_limits",
    "check_initial_state",
    "combine",
    "limits_from_config",
    "urdf_limits",
]
