"""An SRDF of disabled collision pairs, the way the MoveIt Setup Assistant writes one.

Every pair of links with shapes gets one of these reasons, first match wins:

- ``Adjacent``: joined by one joint, through fixed joints and links without shapes
  (:func:`mmplan.collision.pairs.adjacent_links`);
- ``Default``: in contact at the default state (the task's initial state, else zeros
  clipped into the joint ranges);
- ``Always``: in contact in at least :data:`ALWAYS_FRACTION` of the random states;
- ``Never``: in contact in none of ``samples`` random states, drawn uniformly within the
  joint limits (continuous joints in [-pi, pi]; the planar root held at zero).

Pairs seen in contact only sometimes stay enabled. Contact is tested on the hulls
(:class:`~mmplan.collision.geometry.CollisionModel`), which contain the meshes: a pair
"never" in contact on hulls is never in contact on meshes either. A bounding-sphere test
skips the coal query for pairs far apart. "Never" only holds inside the sampled joint
ranges, and a sampled statistic is no proof: plans never drop a pair by sampling alone
unless the user gives the file as the robot's SRDF.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from ..exceptions import CollisionError
from ..model import RobotModel
from .distances import DistancePass
from .geometry import CollisionModel
from .pairs import adjacent_links

#: Share of the random states in contact above which a pair is ``Always`` disabled.
ALWAYS_FRACTION = 0.95

#: Random states drawn by default (MoveIt's default).
DEFAULT_SAMPLES = 10_000

#: Joints of mmplan's planar root, held at zero while sampling.
PLANAR_ROOT = ("x_c", "y_c", "theta")


@dataclass(frozen=True)
class PairReason:
    """A link pair and why it is disabled (``contacts``: random states in contact)."""

    link1: str
    link2: str
    reason: str
    contacts: int = 0


def sample_states(robot: RobotModel, count: int, rng: np.random.Generator) -> np.ndarray:
    """``count`` states (count, nv) uniform in the URDF joint ranges."""
    model = robot.model
    lower = np.full(robot.nv, -np.pi)
    upper = np.full(robot.nv, np.pi)
    for j in range(1, model.njoints):
        joint = model.joints[j]
        if joint.nv != 1 or joint.nq != 1:
            continue  # continuous: [-pi, pi]
        lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
        if np.isfinite(lo) and np.isfinite(hi) and hi > lo:
            lower[joint.idx_v], upper[joint.idx_v] = lo, hi
    for name in PLANAR_ROOT:
        if name in robot.coordinate_names:
            i = robot.index(name)
            lower[i] = upper[i] = 0.0
    return rng.uniform(lower, upper, size=(count, robot.nv))


def default_state(robot: RobotModel) -> np.ndarray:
    """Zeros, clipped into the joint ranges."""
    model = robot.model
    q = np.zeros(robot.nv)
    for j in range(1, model.njoints):
        joint = model.joints[j]
        if joint.nv == 1 and joint.nq == 1:
            lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
            q[joint.idx_v] = np.clip(0.0, lo, hi) if hi >= lo else 0.0
    return q


def link_pairs(collision: CollisionModel) -> list[tuple[str, str]]:
    """Every pair of links with shapes, in the order of their first shape."""
    links = list(dict.fromkeys(o.link for o in collision.objects if not o.obstacle))
    return list(itertools.combinations(links, 2))


def classify_pairs(
    robot: RobotModel,
    collision: CollisionModel,
    samples: int = DEFAULT_SAMPLES,
    initial: np.ndarray | None = None,
    seed: int = 0,
) -> list[PairReason]:
    """Reason of every link pair (module docstring); ``""`` for a pair kept enabled."""
    if samples < 1:
        raise CollisionError(f"collisions: samples must be at least 1, got {samples}")
    adjacent = adjacent_links(collision)
    pairs = link_pairs(collision)
    shape_pairs, owner = [], []
    for k, (a, b) in enumerate(pairs):
        if frozenset((a, b)) in adjacent:
            continue
        for i, j in itertools.product(collision.link_objects(a), collision.link_objects(b)):
            shape_pairs.append((i, j))
            owner.append(k)
    owner_arr = np.array(owner, dtype=int)
    dp = DistancePass(robot, collision, shape_pairs)
    q0 = default_state(robot) if initial is None else np.asarray(initial, dtype=float)
    default = _contacts(dp, q0, owner_arr, len(pairs))
    counts = np.zeros(len(pairs), dtype=int)
    for q in sample_states(robot, samples, np.random.default_rng(seed)):
        counts += _contacts(dp, q, owner_arr, len(pairs))
    out = []
    for k, (a, b) in enumerate(pairs):
        if frozenset((a, b)) in adjacent:
            reason = "Adjacent"
        elif default[k]:
            reason = "Default"
        elif counts[k] >= ALWAYS_FRACTION * samples:
            reason = "Always"
        elif counts[k] == 0:
            reason = "Never"
        else:
            reason = ""
        out.append(PairReason(a, b, reason, int(counts[k])))
    return out


def _contacts(dp: DistancePass, q: np.ndarray, owner: np.ndarray, npairs: int) -> np.ndarray:
    """Per link pair (npairs,), whether any of its shape pairs overlaps at ``q``."""
    hit = np.zeros(npairs, dtype=int)
    if owner.size == 0:
        return hit
    dp.placements(q)
    near = np.flatnonzero(dp.sphere_gaps() <= 0.0)
    for k in near:
        if hit[owner[k]]:
            continue
        pin.computeCollision(dp.geometry_model, dp.geometry_data, int(k))
        if dp.geometry_data.collisionResults[int(k)].isCollision():
            hit[owner[k]] = 1
    return hit


def srdf_text(robot_name: str, reasons: list[PairReason], samples: int) -> str:
    """The SRDF document of the disabled pairs (reasons not empty)."""
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- disabled collision pairs written by mmplan collisions: Adjacent, Default, "
        f"Always (>= {ALWAYS_FRACTION:.0%} of {samples} random states), Never (none of "
        f"{samples} random states within the joint limits) -->",
        f"<robot name={quoteattr(robot_name)}>",
    ]
    for r in reasons:
        if r.reason:
            lines.append(
                f"  <disable_collisions link1={quoteattr(r.link1)} link2={quoteattr(r.link2)} "
                f"reason={quoteattr(r.reason)}/>"
            )
    lines.append("</robot>")
    return "\n".join(lines) + "\n"
