"""``mmplan validate CONFIG``: check a task file (schema, robot, joints, frames) only;
with the collision limit on, the pairs checked, the links without geometry and the
obstacles.

A file validated before, and changed since in nothing it depends on, is answered from
the stored verdict (:mod:`mmplan.verdicts`); ``--no-cache`` validates it anyway."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..collision.describe import collision_text, describe_collision, planner_collision
from .common import EXIT_OK, load_planner


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser("validate", help="check a task file without running it")
    parser.add_argument("config", type=Path, help="YAML task file")
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="validate even a file whose verdict is stored (and store none)",
    )
    return parser


def run(args: argparse.Namespace) -> int:
    _, planner = load_planner(args.config)
    capacity = planner.capacity
    holds = ""
    if capacity is not None:
        holds = (
            f"; the arm alone {'can' if capacity.arm_holds_task else 'cannot'} hold the task "
            f"(rank {capacity.arm_rank} of {capacity.dim})"
        )
    print(
        f"{args.config}: valid ({planner.model.nv} coordinates, generator "
        f"{planner.generator.name}, {planner.duration:g} s at dt = {planner.dt:g} s{holds})"
    )
    collision = planner_collision(planner)
    if collision is not None:
        print("\n".join(collision_text(describe_collision(collision))))
    return EXIT_OK
