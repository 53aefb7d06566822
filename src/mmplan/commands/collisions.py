"""``mmplan collisions ROBOT_OR_TASK -o FILE.srdf``: write an SRDF of the link pairs that
need no collision check (Adjacent, Default, Always, Never), as the MoveIt Setup
Assistant does (:mod:`mmplan.collision.srdf`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..collision.geometry import CollisionModel
from ..collision.srdf import classify_pairs, srdf_text
from ..exceptions import MmplanError
from ..model import RobotModel
from ..output import write_atomic
from ..robots.library import catalogue_urdf
from .common import EXIT_OK, load_planner


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "collisions",
        help="write an SRDF of the link pairs that need no collision check",
        description="Classify every pair of links with collision shapes as Adjacent, "
        "Default (in contact at the initial state), Always (in contact in >= 95%% of "
        "random states) or Never (in no random state within the joint limits) and write "
        "the disabled pairs as an SRDF with their reasons.",
    )
    parser.add_argument("target", help="URDF file, catalogue robot or YAML task file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="SRDF file to write")
    parser.add_argument("--samples", type=int, default=10_000, help="random states (default 10000)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument(
        "--geometry",
        choices=("collision", "visual"),
        default="collision",
        help="URDF elements that give the shapes (default collision)",
    )
    return parser


def _robot(target: str):
    """``(robot, initial state or None)`` of a task file, URDF or catalogue name."""
    if target.endswith((".yaml", ".yml")):
        _, planner = load_planner(Path(target))
        return planner.model, planner.q0
    return RobotModel(catalogue_urdf(target) or target), None


def run(args: argparse.Namespace) -> int:
    if args.samples < 1:
        raise MmplanError(f"--samples must be at least 1, got {args.samples}")
    robot, q0 = _robot(args.target)
    collision = CollisionModel(robot, geometry=args.geometry)
    reasons = classify_pairs(robot, collision, args.samples, q0, args.seed)
    write_atomic(args.output, srdf_text(robot.model.name, reasons, args.samples))
    counts: dict[str, int] = {}
    for r in reasons:
        counts[r.reason or "enabled"] = counts.get(r.reason or "enabled", 0) + 1
    shown = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
    print(f"wrote {args.output}: {len(reasons)} link pairs ({shown})")
    if collision.links_without_geometry:
        print(
            f"links without {args.geometry} geometry: {', '.join(collision.links_without_geometry)}"
        )
    return EXIT_OK
