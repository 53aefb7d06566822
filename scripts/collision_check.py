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
this process on this machine [us].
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
from mmplan.collision.pairs import select_pairs  # noqa: E402
from mmplan.planner import Planner  # noqa: E402
from mmplan.step import Controller  # noqa: E402


def read_states(run: Path, names: tuple[str, ...], every: int) -> tuple[np.ndarray, np.ndarray]:
    with open(run / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))[::every]
    t = np.array([float(r["t"]) for r in rows])
    q = np.array([[float(r[n]) for n in names] for r in rows])
    return t, q


def per_call_us(fn, count: int) -> float:
    fn()
    start = time.perf_counter()
    for _ in range(count):
        fn()
    return (time.perf_counter() - start) / count * 1e6


def bench(planner: Planner) -> None:
    robot = planner.model
    collision = CollisionModel(robot)
    selection = select_pairs(collision)
    rows = CollisionConstraints(robot, collision, selection)
    rng = np.random.default_rng(0)
    q, q_dot = planner.q0.copy(), 0.1 * rng.normal(size=robot.nv)
    found = rows.distances(q)
    print(f"pairs kept {len(selection.pairs)}; within detection at q0: {found.count}")
    dp = rows.distance_pass
    dp.placements(q)
    kept = int(np.sum(dp.sphere_gaps() < rows.detection_distance))
    print(f"pairs past the bounding-sphere prefilter at q0: {kept}")
    controller = Controller.from_planner(planner)
    gen = planner.generator
    n = 2000
    print(f"distance pass (prefilter + coal) {per_call_us(lambda: rows.distances(q), n):.1f} us")
    print(f"rows(q, q', dt)                  {per_call_us(lambda: rows.rows(q, q_dot, 0.01), n):.1f} us")
    print(f"generator evaluation             {per_call_us(lambda: gen.evaluate(0.0, q, q_dot), n):.1f} us")
    rk4 = per_call_us(lambda: controller.advance(0.0, q, q_dot, method="rk4"), n // 4)
    print(f"RK4 step (4 evaluations)         {rk4:.1f} us")


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("task")
    parser.add_argument("run", nargs="?", type=Path)
    parser.add_argument("--every", type=int, default=5)
    parser.add_argument("--bench", action="store_true")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    planner = Planner.from_yaml(args.task)
    if args.bench:
        bench(planner)
    if args.run is not None:
        t, q = read_states(args.run, planner.model.coordinate_names, args.every)
        report = check_states(planner.model, q)
        hits = report.samples_in_contact()
        print(f"{args.task}: {len(hits)} of {report.samples} samples in contact "
              f"({len(report.pairs)} pairs checked)")
        for pair, where in sorted(report.contacts.items(), key=lambda x: x[1][0]):
            print(f"  {pair[0]} - {pair[1]}: {len(where)} samples from t = {t[where[0]]:.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
