"""Check shipped plans against their robots' URDF limits, independently of mmplan.limits.

For each task file: plan it (``mmplan run``'s pipeline), write its run folder, then read
``trajectory.csv`` back and compare every joint with the ``<limit>`` element of the URDF
the run was built from, parsed here with ``xml.etree`` (not with mmplan's limits model):
position range for revolute / prismatic joints, velocity for every joint with a limit.
Prints one line per config and exits 1 if any plan leaves its limits by more than 1e-6.

    python scripts/limits_check.py configs/*.yaml [--out /tmp/limits-check]
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

TOLERANCE = 1e-6


def urdf_joint_limits(urdf_path: str) -> dict[str, dict[str, float]]:
    """``joint -> {lower, upper, velocity}`` as the URDF writes them (missing: absent)."""
    limits: dict[str, dict[str, float]] = {}
    for joint in ET.parse(urdf_path).getroot().iter("joint"):
        kind = joint.get("type")
        element = joint.find("limit")
        if element is None or kind in ("fixed", "floating", "planar"):
            continue
        entry: dict[str, float] = {}
        if kind in ("revolute", "prismatic"):
            for key in ("lower", "upper"):
                if element.get(key) is not None:
                    entry[key] = float(element.get(key))
        if element.get("velocity") is not None and float(element.get("velocity")) > 0:
            entry["velocity"] = float(element.get("velocity"))
        limits[joint.get("name")] = entry
    return limits


def trajectory_violations(csv_path: Path, limits: dict[str, dict[str, float]]) -> dict[str, float]:
    """Worst position margin and velocity ratio over the joints of ``trajectory.csv``:
    ``{position_margin, position_joint, velocity_ratio, velocity_joint}``."""
    with open(csv_path) as handle:
        rows = list(csv.reader(handle))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    worst = {"position_margin": np.inf, "velocity_ratio": 0.0}
    names = {"position_joint": None, "velocity_joint": None}
    for joint, entry in limits.items():
        if joint not in header:
            continue
        q = data[:, header.index(joint)]
        v = data[:, header.index(f"{joint}_dot")]
        if "lower" in entry and "upper" in entry and entry["lower"] < entry["upper"]:
            margin = float(np.min(np.minimum(q - entry["lower"], entry["upper"] - q)))
            if margin < worst["position_margin"]:
                worst["position_margin"], names["position_joint"] = margin, joint
        if "velocity" in entry:
            ratio = float(np.max(np.abs(v)) / entry["velocity"])
            if ratio > worst["velocity_ratio"]:
                worst["velocity_ratio"], names["velocity_joint"] = ratio, joint
    return {**worst, **names}


def check(config: Path, out: Path) -> dict:
    """Plan ``config`` into ``out/<stem>`` and measure it against its URDF."""
    from mmplan.config import dump_resolved, load_task_file
    from mmplan.planner import Planner
    from mmplan.result import summarize
    from mmplan.run_folder import write_run

    loaded = load_task_file(config)
    planner = Planner.from_task_file(loaded)
    result = planner.run()
    metrics = loaded.config.metrics
    summary = summarize(result, metrics.tracking_threshold, metrics.stopped_wheel_speed)
    folder = out / config.stem
    write_run(folder, result, summary, dump_resolved(loaded))
    measured = trajectory_violations(
        folder / "trajectory.csv", urdf_joint_limits(planner.model.urdf_path)
    )
    tail = result.t >= 0.9 * result.t[-1]
    collision = collision_check(planner, loaded, result)
    return {
        "config": config.stem,
        "status": result.status,
        **measured,
        "tail_error_max": float(result.error_norm[tail].max()),
        "platform_stopped_at_s": summary["platform_stopped_at_s"],
        "wall_time_s": round(result.wall_time_s, 2),
        "task_relaxation": summary["limits"].get("task_relaxation"),
        **collision,
    }


def collision_check(planner, loaded, result) -> dict:
    """Every sample against the URDF's own collision meshes and the task's obstacles
    (:func:`mmplan.collision.check.check_states`: BVH meshes, not the planner's hulls),
    the pairs the robot's SRDF or ``collision.ignore`` disable left out; and the
    smallest distance the collision limit recorded (on its hulls; None: no limit)."""
    from mmplan.collision.build import wheel_links
    from mmplan.collision.check import check_states
    from mmplan.limits.collision import CollisionLimit

    limit = next((x for x in planner.generator.limits if isinstance(x, CollisionLimit)), None)
    skip, ground = [], []
    if limit is not None:
        removed = limit.collision.selection.removed
        skip = [tuple(pair) for pair, why in removed.items() if why != "Adjacent"]
        names = planner.model.coordinate_names
        ground = [names[i] for i in planner.platform.wheel_indices]
    report = check_states(
        planner.model,
        result.q,
        skip=skip,
        obstacles=loaded.config.obstacles,
        folder=loaded.path.parent,
        ground=wheel_links(planner.model, ground),
    )
    record = result.collision
    within = record is not None and np.isfinite(record.distances).any()
    return {
        "samples_in_contact": len(report.samples_in_contact()),
        "contacts": sorted(" -- ".join(p) for p in report.contacts),
        "min_distance": float(np.nanmin(record.distances)) if within else None,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=Path("/tmp/mmplan-limits-check"))
    parser.add_argument("--json", type=Path, help="also write the rows as JSON here")
    args = parser.parse_args(argv)
    rows, failed = [], False
    for config in args.configs:
        row = check(config, args.out)
        rows.append(row)
        bad = row["position_margin"] < -TOLERANCE or row["velocity_ratio"] > 1 + TOLERANCE
        failed |= bad
        print(json.dumps(row), flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
