#!/usr/bin/env python
"""Check a run's trajectory for self-collision on the URDF's own meshes, and time the
collision rows of a task file's robot.

    python scripts/collision_check.py TASK.yaml RUN_FOLDER [--every 5]
    python scripts/collision_check.py TASK.yaml --bench

The check (:func:`mmplan.collision.check.check_states`: Pinocchio's URDF geometry, BVH
meshes, coal's boolean test, adjacent links left out) prints, per link pair in contact,
the samples in contact and the first time. ``--bench`` times, at the task's initial
state moving with a random velocity, one distance pass with the bounding-sphere
prefilter (self-collision on), the full rows of a step, and one generator evaluation and
one RK4 step of the planner (as scripts/bench.py measures ``panda.rk4_step_us``), all in
this process, as CPU time per call [us] (on a shared machine wall time is not).
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from mmplan.collision.check import check_states  # noqa: E402
from mmplan.collision.constraints import CollisionConstraints  # noqa: E402
from mmplan.collision.geometry import CollisionModel  # noqa: E402
from mmplan.collision.pairs import (  # noqa: E402
    catalogue_srdf,
    mounted_rename,
    read_srdf,
    select_pairs,
    srdf_link_names,
)
from mmplan.planner import Planner  # noqa: E402
from mmplan.step import Controller  # noqa: E402


def read_states(run: Path, names: tuple[str, ...], every: int) -> tuple[np.ndarray, np.ndarray]:
    with open(run / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))[::every]
    t = np.array([float(r["t"]) for r in rows])
    q = np.array([[float(r[n]) for n in names] for r in rows])
    return t, q


def per_call_us(fn, count: int) -> float:
    """CPU time of this process per call [us] (the machine is shared: wall time is not)."""
    fn()
    start = time.process_time()
    for _ in range(count):
        fn()
    return (time.process_time() - start) / count * 1e6


def collision_rows(planner: Planner, arm: str | None, ignore=()) -> CollisionConstraints:
    """Rows of the planner's robot: every non-adjacent pair, minus the catalogue arm's
    SRDF (example-robot-data) when there is one."""
    robot = planner.model
    collision = CollisionModel(robot)
    disabled = []
    srdf = catalogue_srdf(arm) if arm else None
    if srdf is not None:
        rename = mounted_rename(srdf_link_names(srdf), collision.links)
        disabled = read_srdf(srdf, collision.links, rename)
    selection = select_pairs(collision, disabled=disabled, ignore=ignore)
    return CollisionConstraints(robot, collision, selection)


def clear_state(rows: CollisionConstraints, q0: np.ndarray) -> np.ndarray:
    """The state with the fewest pairs within the detection distance among 300 with the
    arm joints of ``q0`` drawn at random (the platform kept)."""
    rng = np.random.default_rng(1)
    arm = [i for i, n in enumerate(rows.robot.coordinate_names) if n.endswith("_joint")]
    best, fewest = q0, rows.distances(q0).count
    for _ in range(300):
        q = q0.copy()
        q[arm] = rng.uniform(-np.pi, np.pi, len(arm))
        count = rows.distances(q).count
        if count < fewest:
            best, fewest = q, count
    return best


def bench(planner: Planner, arm: str | None, ignore=()) -> None:
    rows = collision_rows(planner, arm, ignore)
    dp = rows.distance_pass
    rng = np.random.default_rng(0)
    q_dot = 0.1 * rng.normal(size=rows.robot.nv)
    gen = planner.generator
    controller = Controller.from_planner(planner)
    n = 2000
    print(f"pairs kept {len(rows.selection.pairs)} (catalogue SRDF: {arm}, ignored: {ignore})")
    for label, q in (("clear", clear_state(rows, planner.q0)), ("initial", planner.q0)):
        dp.placements(q)
        kept = int(np.sum(dp.sphere_gaps() < rows.detection_distance))
        found = rows.distances(q).count
        print(f"[{label} state] past the prefilter {kept}, within detection {found}")
        results = {
            "placements (FK + shapes)": per_call_us(lambda q=q: dp.placements(q), n),
            "distance pass (FK + prefilter + coal)": per_call_us(lambda q=q: rows.distances(q), n),
            "rows(q, q', dt)": per_call_us(lambda q=q: rows.rows(q, q_dot, 0.01), n),
            "generator evaluation": per_call_us(lambda q=q: gen.evaluate(0.0, q, q_dot), n),
            "RK4 step (4 evaluations)": per_call_us(
                lambda q=q: controller.advance(0.0, q, q_dot, method="rk4"), n // 4
            ),
        }
        for name, us in results.items():
            print(f"  {name:40s} {us:8.1f} us")


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("task")
    parser.add_argument("run", nargs="?", type=Path)
    parser.add_argument("--every", type=int, default=5)
    parser.add_argument("--bench", action="store_true")
    parser.add_argument("--ignore", nargs=2, help="a link pair left out for a second bench")
    parser.add_argument("--arm", help="catalogue arm whose SRDF applies (ur5, panda...)")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    planner = Planner.from_yaml(args.task)
    if args.bench:
        bench(planner, args.arm)
        if args.ignore:
            bench(planner, args.arm, [tuple(args.ignore)])
    if args.run is not None:
        t, q = read_states(args.run, planner.model.coordinate_names, args.every)
        report = check_states(planner.model, q)
        hits = report.samples_in_contact()
        print(
            f"{args.task}: {len(hits)} of {report.samples} samples in contact "
            f"({len(report.pairs)} pairs checked)"
        )
        for pair, where in sorted(report.contacts.items(), key=lambda x: x[1][0]):
            print(f"  {pair[0]} - {pair[1]}: {len(where)} samples from t = {t[where[0]]:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
