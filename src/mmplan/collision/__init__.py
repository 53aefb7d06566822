"""Collision avoidance: the robot's shapes and the task's obstacles (Pinocchio + coal),
the pairs checked, their distances and the rows ``J_d q'' >= lb_d - c`` of the bounded
solve (:mod:`mmplan.collision.constraints`).

The names below are imported on first use (PEP 562): the task-file schema reads
:mod:`.config` alone, so validating a file does not load the collision model, the
distance pass or their kernels; a robot without shapes and a task without obstacles
never do."""

from typing import TYPE_CHECKING, Any

from ..lazy_names import lazy_attribute

if TYPE_CHECKING:
    from .build import build_collision, wheel_links
    from .check import CheckReport, check_states
    from .config import CollisionConfig, parse_obstacles
    from .constraints import CollisionConstraints, CollisionRows, distance_bounds
    from .distances import DistancePass, PairDistances
    from .geometry import CollisionModel, CollisionObject
    from .pairs import PairSelection, adjacent_links, read_srdf, select_pairs

#: Module of each public name, imported on first use.
_LAZY = {
    **dict.fromkeys(("build_collision", "wheel_links"), "build"),
    **dict.fromkeys(("CheckReport", "check_states"), "check"),
    **dict.fromkeys(("CollisionConfig", "parse_obstacles"), "config"),
    **dict.fromkeys(("CollisionConstraints", "CollisionRows", "distance_bounds"), "constraints"),
    **dict.fromkeys(("DistancePass", "PairDistances"), "distances"),
    **dict.fromkeys(("CollisionModel", "CollisionObject"), "geometry"),
    **dict.fromkeys(("PairSelection", "adjacent_links", "read_srdf", "select_pairs"), "pairs"),
}


def __getattr__(name: str) -> Any:
    return lazy_attribute(globals(), _LAZY, name)


__all__ = [
    "CheckReport",
    "CollisionConfig",
    "CollisionConstraints",
    "CollisionModel",
    "CollisionObject",
    "CollisionRows",
    "DistancePass",
    "PairDistances",
    "PairSelection",
    "adjacent_links",
    "build_collision",
    "check_states",
    "distance_bounds",
    "parse_obstacles",
    "read_srdf",
    "select_pairs",
    "wheel_links",
]
