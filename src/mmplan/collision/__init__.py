"""Collision avoidance: the robot's shapes and the task's obstacles (Pinocchio + coal),
the pairs checked, their distances and the rows ``J_d q'' >= lb_d - c`` of the bounded
solve (:mod:`mmplan.collision.constraints`)."""

from .build import build_collision, wheel_links
from .check import CheckReport, check_states
from .config import CollisionConfig, parse_obstacles
from .constraints import CollisionConstraints, CollisionRows, distance_bounds
from .distances import DistancePass, PairDistances
from .geometry import CollisionModel, CollisionObject
from .pairs import PairSelection, adjacent_links, read_srdf, select_pairs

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
