"""What ``validate`` and ``info`` say of a robot's collision avoidance: the pairs kept,
the pairs removed and why, the links without geometry and the obstacles.

Light to import: the collision modules are imported where a description is made, so
that ``validate`` of a task without collision constraints loads none of them."""

from __future__ import annotations

import sys
from collections import Counter
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .constraints import CollisionConstraints


def describe_collision(constraints: CollisionConstraints | None) -> dict[str, Any]:
    """The pairs checked (shape pairs, and their link pairs in order), the link pairs
    removed with their reasons (``Adjacent``, an SRDF's reason, ``User``), the links
    without geometry, the obstacles and the distances [m] (None: ``{"enabled": false}``)."""
    if constraints is None:
        return {"enabled": False}
    from .record import pair_labels
    from .summary import link_pair

    selection = constraints.selection
    labels = list(dict.fromkeys(link_pair(label) for label in pair_labels(constraints)))
    removed = sorted(
        (
            {"pair": " -- ".join(sorted(pair)), "reason": reason}
            for pair, reason in selection.removed.items()
        ),
        key=lambda e: (e["reason"], e["pair"]),
    )
    collision = constraints.collision
    security = constraints.security
    return {
        "enabled": True,
        "geometry": collision.geometry,
        "shape_pairs": len(selection.pairs),
        "self_pairs": int(sum(selection.self_pair)),
        "pairs_checked": len(labels),
        "pairs": labels,
        "removed": removed,
        "removed_counts": dict(Counter(e["reason"] for e in removed)),
        "links_without_geometry": list(collision.links_without_geometry),
        "obstacles": [{"name": o.link, "type": o.kind} for o in collision.objects if o.obstacle],
        "security_distances": sorted({float(d) for d in security}),
        "detection_distance": constraints.detection_distance,
    }


def collision_text(info: dict[str, Any], full: bool = False) -> list[str]:
    """Lines of :func:`describe_collision` for the terminal; ``full``: every pair kept
    and removed (``info``), else counts (``validate``)."""
    if not info.get("enabled"):
        return ["collision: off"]
    counts = ", ".join(f"{n} {reason}" for reason, n in info["removed_counts"].items())
    lines = [
        f"collision: {info['pairs_checked']} link pairs checked ({info['shape_pairs']} shape "
        f"pairs, {info['self_pairs']} of them self-collision; {info['geometry']} geometry); "
        f"{len(info['removed'])} removed" + (f" ({counts})" if counts else "")
    ]
    bare = info["links_without_geometry"]
    lines.append("  links without geometry: " + (", ".join(bare) if bare else "none"))
    obstacles = [f"{o['name']} ({o['type']})" for o in info["obstacles"]]
    lines.append("  obstacles: " + (", ".join(obstacles) if obstacles else "none"))
    if full:
        lines += ["  pairs checked:"] + [f"    {p}" for p in info["pairs"]]
        lines += ["  pairs removed:"] + [f"    {e['pair']}: {e['reason']}" for e in info["removed"]]
    return lines


def planner_collision(planner) -> CollisionConstraints | None:
    """The :class:`CollisionConstraints` among the planner's limits (a limit that is one,
    or holds one as an attribute), or None when the collision limit is off."""
    built = sys.modules.get(f"{__package__}.constraints")
    if built is None:
        return None  # its module was never imported: no CollisionConstraints exists
    kind = built.CollisionConstraints
    for limit in getattr(planner.generator, "limits", None) or ():
        if isinstance(limit, kind):
            return limit
        for value in vars(limit).values() if hasattr(limit, "__dict__") else ():
            if isinstance(value, kind):
                return value
    return None
