"""The limits registry and its reader: every limit a task file asks for."""

from __future__ import annotations

from typing import Any

from ..model import RobotModel
from .collision import CollisionLimit
from .joint_limits import JointLimits
from .limit import Limit

#: Limit types by name (a new kind of limit: a file in this package and a line here).
LIMITS: dict[str, type[Limit]] = {"joint": JointLimits, "collision": CollisionLimit}


def limits_from_config(model: RobotModel, cfg: Any, **context: Any) -> tuple[Limit, ...]:
    """The limits of a validated task file ``cfg``, in registry order: each registered
    type's :meth:`~mmplan.limits.Limit.from_config` (``context`` as there), those that
    restrict something. The order is the generator's priority where boxes conflict."""
    built = (kind.from_config(model, cfg, **context) for kind in LIMITS.values())
    return tuple(limit for limit in built if limit is not None and limit.restricts)


__all__ = ["LIMITS", "limits_from_config"]
