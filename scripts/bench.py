#!/usr/bin/env python
"""Benchmark mmplan for online use, and pink (velocity-level QP IK) side by side.

    python scripts/bench.py [--json PATH] [--quick] [--compare OLD.json] [--only SECTIONS]

What is measured (wall clock, this process, after a warm-up; each figure is the median
of repeated batches, with the inter-quartile range and min/max of the batches):

- paper robot (robots/unicycle_scara.urdf, configs/paper_eq13.yaml / paper_eq20.yaml):
  one generator evaluation (Eq. (13), Eq. (20)) at a moving state of the paper run,
  one RK4 step (four evaluations) and one sampled-data step through the step API, and
  the real-time factor of the full 30 s run (``Planner.run``, dt = 0.01 s) in RK4 and
  sampled-data mode;
- Panda on the differential-drive base (configs/panda_position_eq20.yaml, 3-D position
  task), when that task file is present;
- scaling: Eq. (20) evaluation on n-joint arms (2..12) on the same base
  (:mod:`mmplan.synthetic`), planar chains with an (x, y) task and spatial chains with
  an (x, y, z) task, generated in a temporary folder;
- joint limits (:mod:`mmplan.limits`): the Eq. (20) evaluation without limits, with
  limits on and no bound active (the closed-form fast path: bounds computed and
  checked), and with bounds active (the DAQP solve), on the paper robot and the Panda,
  each measured at the same state in the same process; and the wall time of the
  configs/panda_pose_eq20.yaml run with its limits and with them switched off;
- collision avoidance (:mod:`mmplan.collision`) on the Panda on the base, per RK4 step
  through the step API, at one moving state of its run, every variant timed in turn in
  the same batches as the same step without collision rows (``collision.
  panda_baseline_step_us``; ``panda.rk4_step_us`` of this run beside it):
  ``collision.panda_step_us`` self-collision on (the SRDF's pairs), no pair within the
  detection distance (0.12 m here: at the default 0.15 m, panda_link5 and the fingers
  are always within it), ``collision.panda_default_step_us`` the default 0.15 m (those
  self rows in force, none binding), ``collision.panda_active_step_us`` plus a sphere
  obstacle ahead of the hand (an obstacle row in force); the ``..._ratio`` keys are the
  medians of the paired ratios to the baseline (target <= 2.5). The rows come from the
  generator's :class:`mmplan.limits.collision.CollisionLimit`, computed once per step
  like the joint bounds (the baseline has the joint limits only; ``panda.rk4_step_us``
  is the task file as shipped, whose collision limit is on by default);
- pink: ``Configuration.update`` + ``solve_ik`` with one ``FrameTask`` on the same frame
  of the same model (position cost 1, orientation cost 0), QP solver daqp;
- start-up (target <= 0.4 s): wall time of a fresh ``python -m mmplan.cli
  --version`` (``startup.version_s``) and ``... validate configs/paper_eq20.yaml``
  (``startup.validate_s``), median of repeated processes, and the heavy modules each one
  imported (none is expected);
- sweep (``mmplan sweep``): 64 paper runs of 10 s (Eq. (20), gamma = linspace(0.1, 10,
  64); a sweep writes no figure or animation) on a LocalCluster of one worker process
  per core, warm (kernels loaded, model built), journal and tables written as in
  ``mmplan sweep``: ``sweep.runs_per_s``, and ``sweep.speedup_over_loop`` against the
  same runs (:func:`mmplan.sweep.worker.run_point`) in a plain loop in this process
  (each repeat times the loop, a plain ``multiprocessing`` pool of as many warm
  processes, then the sweep; medians of the paired ratios). The pool's speedup shows
  what the cores give at the time; the load average is recorded too (the machine may be
  shared).

The two sides do not compute the same thing: mmplan returns joint accelerations of the
second-order error dynamics with the Pfaffian rolling constraints and the Eq. (20)
null-space terms; pink returns joint velocities from a QP over the task and joint limits
and does not enforce rolling constraints. The ratio compares one step of each.

No timing is asserted anywhere: the numbers depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import multiprocessing
import os
import platform
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))  # run from a checkout without installing

from mmplan.collision import CollisionConfig, build_collision, parse_obstacles  # noqa: E402
from mmplan.config import LoadedTaskFile, validate_task_data  # noqa: E402
from mmplan.generators import GENERATORS, VibrationReduction  # noqa: E402
from mmplan.limits import JointLimits  # noqa: E402
from mmplan.limits.collision import CollisionLimit  # noqa: E402
from mmplan.model import RobotModel  # noqa: E402
from mmplan.planner import Planner  # noqa: E402
from mmplan.platforms import DifferentialDrive  # noqa: E402
from mmplan.references import Circle  # noqa: E402
from mmplan.step import Controller  # noqa: E402
from mmplan.synthetic import chain_urdf  # noqa: E402
from mmplan.task_yaml import read_task_yaml  # noqa: E402
from mmplan.tasks import PositionTask  # noqa: E402

PANDA_CONFIG = ROOT / "configs" / "panda_position_eq20.yaml"


# --------------------------------------------------------------------------- timing
def time_call(fn, batch: int, repeats: int) -> dict:
    """Microseconds per call of ``fn()``: median over ``repeats`` batches of ``batch``
    calls, with quartiles and extremes of the batch means (after one warm-up batch)."""
    for _ in range(batch):
        fn()
    per_call = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(batch):
            fn()
        per_call.append((time.perf_counter() - start) / batch * 1e6)
    return spread(per_call)


def spread(values: list[float]) -> dict:
    q1, median, q3 = (
        statistics.quantiles(values, n=4, method="inclusive")
        if len(values) > 1
        else (values[0],) * 3
    )
    return {
        "median": median,
        "q1": q1,
        "q3": q3,
        "min": min(values),
        "max": max(values),
        "n": len(values),
    }


def time_run(planner: Planner, repeats: int) -> dict:
    """Wall time of whole ``Planner.run`` calls [s] (one warm-up run first)."""
    result = planner.run()
    walls = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = planner.run()
        walls.append(time.perf_counter() - start)
    stats = spread(walls)
    stats["status"] = result.status
    stats["simulated_s"] = float(result.t[-1]) if len(result.t) else 0.0
    return stats


def with_integrator(planner: Planner, integrator: str) -> Planner:
    return dataclasses.replace(planner, integrator=integrator)


def moving_state(planner: Planner, t: float) -> tuple[float, np.ndarray, np.ndarray]:
    """State of the planner's own (RK4) run at time ``t``: a generic, moving state."""
    short = dataclasses.replace(planner, duration=t)
    result = short.run()
    return float(result.t[-1]), result.q[-1].copy(), result.q_dot[-1].copy()


# --------------------------------------------------------------------------- mmplan
def bench_planner(planner: Planner, quick: bool, t_state: float = 5.0) -> dict:
    """Evaluation, RK4 / sampled step [us] and real-time factors of one task file."""
    batch, repeats = (300, 5) if quick else (2000, 15)
    t, q, q_dot = moving_state(planner, t_state)
    gen = planner.generator
    controller = Controller.from_planner(planner)
    out = {
        "eval_us": time_call(lambda: gen.evaluate(t, q, q_dot), batch, repeats),
        "rk4_step_us": time_call(
            lambda: controller.advance(t, q, q_dot, method="rk4"), batch // 4, repeats
        ),
        "sampled_step_us": time_call(
            lambda: controller.advance(t, q, q_dot, method="sampled"), batch, repeats
        ),
        "state_t_s": t,
    }
    out.update(rk4_paired(planner, quick, (t, q, q_dot)))
    run_repeats = 1 if quick else 5
    for mode in ("rk4", "sampled"):
        run = time_run(with_integrator(planner, mode), run_repeats)
        run["real_time_factor"] = run["simulated_s"] / run["median"]
        out[f"run_{mode}_s"] = run
    return out


def rk4_paired(planner: Planner, quick: bool, state=None, t_state: float = 5.0) -> dict:
    """One RK4 step through the step API (``Controller.advance``) against the generator
    calls it makes, timed in turn within each repeat (the same load), medians of the
    paired ratios; ``state`` ``(t, q, q')`` (default the run's at ``t_state``).

    ``rk4_over_four_evals``: the step over its own four calls made directly (the
    evaluation at ``(t, q, q')`` with the step constraints of the limits computed there,
    once, and the accelerations at the three stage states it reaches, so each call
    meets the same inputs, and the reference the same times, as inside the step): what
    the step costs beyond its evaluations.
    ``rk4_over_four_same_state_evals``: the step over four evaluations at ``(t, q, q')``
    (a repeated time and state, which the reference's last-sample cache answers)."""
    from mmplan.integrators import rk4_step

    batch, repeats = (50, 7) if quick else (150, 25)
    t, q, q_dot = moving_state(planner, t_state) if state is None else state
    gen, dt = planner.generator, planner.dt
    controller = Controller.from_planner(planner)
    step = gen.step_constraints(q, q_dot, dt)
    stages = []

    def record(ts, qs, vs):
        stages.append((ts, qs.copy(), vs.copy()))
        return gen.acceleration(ts, qs, vs, step)

    rk4_step(record, t, q, q_dot, dt, gen.evaluate(t, q, q_dot, step).q_ddot)

    def four():
        gen.evaluate(t, q, q_dot, gen.step_constraints(q, q_dot, dt))
        for ts, qs, vs in stages:
            gen.acceleration(ts, qs, vs, step)

    fns = {
        "rk4": lambda: controller.advance(t, q, q_dot, dt, method="rk4"),
        "four": four,
        "eval": lambda: gen.evaluate(t, q, q_dot),
    }
    times: dict[str, list[float]] = {name: [] for name in fns}
    for repeat in range(repeats + 1):  # the first a warm-up
        for name, fn in fns.items():
            start = time.perf_counter()
            for _ in range(batch):
                fn()
            if repeat:
                times[name].append((time.perf_counter() - start) / batch * 1e6)
    pairs = list(zip(times["rk4"], times["four"], times["eval"], strict=True))
    return {
        "rk4_over_four_evals": statistics.median(r / f for r, f, _ in pairs),
        "rk4_over_four_same_state_evals": statistics.median(r / (4 * e) for r, _, e in pairs),
        "rk4_paired_us": {name: spread(values) for name, values in times.items()},
    }


def limits_variants(planner: Planner, t_state: float) -> dict:
    """Eq. (20) generators of ``planner``'s robot and task at one moving state: without
    limits, with wide limits (every arm joint limited, none active: fast path) and with
    an arm acceleration limit below the commanded one (bounds active: DAQP)."""
    t, q, q_dot = moving_state(dataclasses.replace(planner, generator=_unlimited(planner)), t_state)
    g = planner.generator
    names = planner.model.coordinate_names
    arm = np.zeros(len(names), bool)
    arm[g.arm_indices] = True

    def limited(acceleration: float) -> VibrationReduction:
        inf = np.full(len(names), np.inf)
        limits = JointLimits(
            names,
            np.where(arm, -1e3, -np.inf),
            np.where(arm, 1e3, np.inf),
            np.where(arm, 1e3, np.inf),
            np.where(arm, acceleration, inf),
        )
        return GENERATORS["eq20"](
            g.model, g.task, g.platform, gamma=getattr(g, "gamma", 1.0), limits=limits
        )

    free = _unlimited(planner)
    commanded = float(np.max(np.abs(free.evaluate(t, q, q_dot).q_ddot[g.arm_indices])))
    wide, tight, last = limited(1e6), limited(0.5 * commanded), limited(0.5 * commanded)
    last.solver.last_active_set = True  # the QP tried on the last active bounds first
    assert wide.evaluate(t, q, q_dot).bounded is None  # fast path
    assert tight.evaluate(t, q, q_dot).bounded is not None  # QP, bounds active
    return {"state": (t, q, q_dot), "free": free, "wide": wide, "tight": tight, "last": last}


def without_collision(config: Path) -> Planner:
    """The task file's planner with its joint limits and ``collision.enabled: false``:
    the evaluation, step and pink figures measure the generator as before the collision
    limit existed; the ``collision.*`` keys measure its rows beside it
    (:func:`bench_collision`)."""
    data = read_task_yaml(config)
    data["collision"] = {**(data.get("collision") or {}), "enabled": False}
    return Planner.from_task_file(
        LoadedTaskFile(validate_task_data(data, str(config)), config.resolve())
    )


def _unlimited(planner: Planner) -> VibrationReduction:
    g = planner.generator
    return GENERATORS["eq20"](g.model, g.task, g.platform, gamma=getattr(g, "gamma", 1.0))


def bench_limits(planner: Planner, quick: bool, t_state: float = 5.0) -> dict:
    """Eq. (20) evaluation [us] without limits, limits on and inactive, bounds active,
    timed in turn within each repeat (:func:`time_paired`): ``limits_eval_us_ratio`` and
    ``limits_active_eval_us_ratio`` are the medians of the paired ratios to the
    unlimited evaluation; ``limits_active_last_set_eval_us`` the bounded evaluation with
    ``BoundedSolver.last_active_set`` on (off by default)."""
    batch, repeats = (100, 9) if quick else (200, 60)
    v = limits_variants(planner, t_state)
    t, q, q_dot = v["state"]
    fns = {
        name: lambda gen=v[key]: gen.evaluate(t, q, q_dot)
        for name, key in (
            ("eval_us", "free"),
            ("limits_eval_us", "wide"),
            ("limits_active_eval_us", "tight"),
            ("limits_active_last_set_eval_us", "last"),
        )
    }
    out = time_paired(fns, batch, repeats)
    out["state_t_s"] = t
    return out


def time_paired(fns: dict, batch: int, repeats: int) -> dict:
    """:func:`time_call` of several functions in turn within each repeat (so they share
    the machine's load), plus ``<name>_ratio``: the median of the per-repeat ratios of
    each to the first."""
    for fn in fns.values():
        for _ in range(batch):
            fn()
    per_call: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            start = time.perf_counter()
            for _ in range(batch):
                fn()
            per_call[name].append((time.perf_counter() - start) / batch * 1e6)
    out: dict = {name: spread(values) for name, values in per_call.items()}
    first = next(iter(fns))
    for name in list(fns)[1:]:
        ratios = [a / b for a, b in zip(per_call[name], per_call[first], strict=True)]
        out[f"{name}_ratio"] = statistics.median(ratios)
    return out


def collision_controllers(planner: Planner, t_state: float) -> dict:
    """Controllers of the Panda task without and with collision rows (see the module
    docstring), the state, and what each variant has in force there."""
    t, q, q_dot = moving_state(planner, t_state)
    g = planner.generator
    names = planner.model.coordinate_names
    wheels = [names[i] for i in planner.platform.wheel_indices]
    hand = planner.model.frame_id(planner.task.frame)
    planner.model.update(q)
    ahead = planner.model.frame_placement(hand).translation + np.array([0.0, 0.0, -0.2])
    sphere = {"name": "ball", "type": "sphere", "radius": 0.04, "xyz": ahead.tolist()}
    variants = {
        "baseline": None,
        "step": (CollisionConfig(detection_distance=0.12), ()),
        "default_step": (CollisionConfig(), ()),
        "active_step": (CollisionConfig(), parse_obstacles([sphere])),
    }
    out: dict = {"state": (t, q, q_dot), "controllers": {}, "in_force": {}}
    for name, spec in variants.items():
        limits = tuple(lim for lim in g.limits if not isinstance(lim, CollisionLimit))
        if spec is not None:
            rows = build_collision(
                planner.model, spec[0], spec[1], arm="panda", wheel_joints=wheels
            )
            found = rows.distances(q)
            out["in_force"][name] = {
                "rows": found.count,
                "obstacle_rows": int(sum(not rows.selection.self_pair[k] for k in found.index)),
                "pairs_checked": len(rows.selection.pairs),
            }
            limits += (CollisionLimit(rows),)
        gen = GENERATORS["eq20"](
            g.model, g.task, g.platform, gamma=getattr(g, "gamma", 1.0), limits=limits
        )
        controller = Controller.from_planner(dataclasses.replace(planner, generator=gen))
        if spec is not None:
            ev = controller.advance(t, q, q_dot, method="rk4").evaluation
            out["in_force"][name]["binding"] = ev.bounded is not None or ev.slack > 0
            # the rows the measured step hands the solve (look-ahead rows included)
            out["in_force"][name]["rows_in_solve"] = int(limits[-1].last.G.shape[0])
        out["controllers"][name] = controller
    force = out["in_force"]
    # what each variant is named for holds at the state (or the figures mean nothing)
    assert force["step"]["rows_in_solve"] == 0, force
    assert force["default_step"]["rows_in_solve"] > 0, force
    assert force["active_step"]["obstacle_rows"] > 0, force
    assert force["active_step"]["rows_in_solve"] > force["default_step"]["rows_in_solve"], force
    return out


def bench_collision(planner: Planner, quick: bool, t_state: float = 5.0) -> dict:
    """RK4 step [us] of the Panda without and with collision rows, paired."""
    batch, repeats = (50, 5) if quick else (300, 15)
    v = collision_controllers(planner, t_state)
    t, q, q_dot = v["state"]
    fns = {
        name: (lambda c=c: c.advance(t, q, q_dot, method="rk4"))
        for name, c in v["controllers"].items()
    }
    out = time_paired(fns, batch, repeats)
    out["in_force"] = v["in_force"]
    out["state_t_s"] = t
    out["measured"] = (
        "Controller.advance(method='rk4') of the Eq. (20) generator with the joint limits "
        "and mmplan.limits.collision.CollisionLimit (rows computed once per step)"
    )
    return out


def chain_generator(folder: Path, n: int, planar: bool) -> tuple[VibrationReduction, np.ndarray]:
    """Eq. (20) on an n-joint chain: (x, y) task for planar chains, (x, y, z) otherwise."""
    path = folder / f"chain_{n}_{'planar' if planar else 'spatial'}.urdf"
    path.write_text(chain_urdf(n, planar=planar))
    model = RobotModel(path)
    platform_ = DifferentialDrive(model, ("phi_1", "phi_2"), 0.1, 0.25)
    components = ("x", "y") if planar else ("x", "y", "z")
    center = [1.0, 0.5] if planar else [1.0, 0.5, 0.6]
    task = PositionTask(model, "ee", Circle(center, 0.2), components)
    arm = model.indices([name for name in model.coordinate_names if name.startswith("j_")])
    return VibrationReduction(model, task, platform_, arm_indices=arm), arm


def bench_scaling(quick: bool) -> list[dict]:
    rng = np.random.default_rng(6)
    batch, repeats = (300, 5) if quick else (2000, 9)
    sizes = (2, 4, 8, 12) if quick else tuple(range(2, 13))
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for planar in (True, False):
            for n in sizes:
                if not planar and n < 3:
                    continue  # a 2-joint arm has no 3-D manipulability
                gen, arm = chain_generator(Path(folder), n, planar)
                q = np.zeros(gen.nv)
                q[arm] = rng.uniform(0.3, 1.2, size=n)  # away from straight singular poses
                q_dot = rng.normal(scale=0.1, size=gen.nv)
                stats = time_call(lambda g=gen, q=q, v=q_dot: g.evaluate(1.0, q, v), batch, repeats)
                rows.append(
                    {
                        "arm_joints": n,
                        "chain": "planar" if planar else "spatial",
                        "task_dim": gen.m,
                        "nv": gen.nv,
                        "eq20_eval_us": stats["median"],
                        "eq20_eval": stats,
                    }
                )
    return rows


# --------------------------------------------------------------------------- pink
def pink_step(planner: Planner, t_state: float = 5.0):
    """``(step, frame)``: one pink differential-IK step (``Configuration.update`` and
    ``solve_ik``) on the planner's model and task frame at its state at ``t_state``, or
    ``(None, reason)`` without pink."""
    try:
        import pink
        from pink.tasks import FrameTask
    except ImportError as exc:
        return None, f"pink not installed ({exc}); pip install -e '.[bench]'"
    model = planner.model
    _, q, _ = moving_state(planner, t_state)
    q_pin = model.to_pinocchio(q)
    configuration = pink.Configuration(model.model, model.model.createData(), q_pin)
    frame = model.model.frames[planner.task.frame_id].name
    task = FrameTask(frame, position_cost=1.0, orientation_cost=0.0)
    target = configuration.get_transform_frame_to_world(frame).copy()
    target.translation = target.translation + np.array([0.05, -0.03, 0.0])
    task.set_target(target)
    dt = planner.dt

    def step():
        configuration.update(q_pin)
        return pink.solve_ik(configuration, [task], dt, solver="daqp")

    return step, frame


def bench_pink(planner: Planner, quick: bool, t_state: float = 5.0) -> dict:
    """One pink differential-IK step on the planner's model and task frame."""
    step, frame = pink_step(planner, t_state)
    if step is None:
        return {"error": frame}
    import pink
    import pinocchio as pin

    batch, repeats = (200, 5) if quick else (1000, 15)
    velocity = step()
    stats = time_call(step, batch, repeats)
    return {
        "step_us": stats["median"],
        "step": stats,
        "frame": frame,
        "version": getattr(pink, "__version__", "?"),
        "solver": "daqp",
        "velocity_norm": float(np.linalg.norm(velocity)),
        "pinocchio": pin.__version__,
    }


def bench_eval(quick: bool, t_state: float = 5.0) -> dict:
    """Eq. (20) evaluation [us] against pink's step, paired (each repeat times both
    in turn, so they share the machine's load): the paper robot (its task file) and
    the Panda on the base (joint limits on, collision rows off, as :func:`run`).
    Timed beside them, ``kinematics_over_pink``: the evaluation's Pinocchio calls alone
    (:meth:`~mmplan.model.RobotModel.frame_terms_reader`: the kinematics pass, the
    frame's Jacobian and drift) over pink's step, the part of the ratio no change past
    Pinocchio can remove."""
    batch, repeats = (300, 7) if quick else (1000, 21)
    out: dict = {}
    configs = {"paper": ROOT / "configs" / "paper_eq20.yaml", "panda": PANDA_CONFIG}
    for name, config in configs.items():
        if not config.is_file():
            continue
        planner = Planner.from_yaml(config) if name == "paper" else without_collision(config)
        step, frame = pink_step(planner, t_state)
        if step is None:
            out[name] = {"error": frame}
            continue
        t, q, q_dot = moving_state(planner, t_state)

        def evaluate(gen=planner.generator, t=t, q=q, q_dot=q_dot):
            return gen.evaluate(t, q, q_dot)

        terms = planner.model.frame_terms_reader(planner.generator.task.frame_id)

        def kinematics(terms=terms, q=q, q_dot=q_dot):
            return terms(q, q_dot)

        fns = {"pink_step_us": step, "eq20_eval_us": evaluate, "kinematics_us": kinematics}
        paired = time_paired(fns, batch, repeats)
        out[name] = {
            "eq20_eval_us": paired["eq20_eval_us"]["median"],
            "pink_step_us": paired["pink_step_us"]["median"],
            "kinematics_us": paired["kinematics_us"]["median"],
            "eq20_over_pink": paired["eq20_eval_us_ratio"],
            "kinematics_over_pink": paired["kinematics_us_ratio"],
            "details": paired,
        }
    return out


# --------------------------------------------------------------------------- report
def bench_sweep(quick: bool) -> dict:
    """Runs per second of a sweep on a warm LocalCluster and its speedup over a loop."""
    import yaml

    from mmplan.sweep import open_backend, plan_sweep, run_sweep
    from mmplan.sweep.backends import machine_cores, warm_workers
    from mmplan.sweep.worker import run_point, warm_up

    runs, duration, repeats = (16, 4.0, 1) if quick else (64, 10.0, 5)
    with tempfile.TemporaryDirectory() as tmp:
        data = yaml.safe_load((ROOT / "configs" / "paper_eq20.yaml").read_text())
        data["robot"]["urdf"] = str(ROOT / "robots" / "unicycle_scara.urdf")
        data["simulation"]["duration"] = duration
        task = Path(tmp) / "paper_eq20.yaml"
        task.write_text(yaml.safe_dump(data))
        sweep = plan_sweep(task, [f"generator.gamma=linspace(0.1,10,{runs})"])
        task_path = str(task.resolve())
        warm_up(sweep.points[0].text, task_path)  # the loop is as warm as a worker
        load_before = os.getloadavg()
        started = time.perf_counter()
        texts = [point.text for point in sweep.points]
        workers = machine_cores()
        spawn = multiprocessing.get_context("spawn")
        with (
            open_backend(None, None) as backend,
            spawn.Pool(workers, warm_up, (texts[0], task_path)) as pool,
        ):
            cluster_start_s = time.perf_counter() - started
            warm_workers(backend.client, texts[0], task_path)
            pool.starmap(run_point, [(text, task_path) for text in texts[:workers]])
            loop_s, pool_s, sweep_s = [], [], []
            for repeat in range(repeats):
                start = time.perf_counter()
                for text in texts:
                    run_point(text, task_path)
                loop_s.append(time.perf_counter() - start)
                start = time.perf_counter()
                pool.starmap(run_point, [(text, task_path) for text in texts], chunksize=1)
                pool_s.append(time.perf_counter() - start)
                start = time.perf_counter()
                outcome = run_sweep(sweep, Path(tmp) / f"out{repeat}", backend.client)
                sweep_s.append(time.perf_counter() - start)
                assert outcome.status_counts == {"ok": runs}, outcome.status_counts
        load_after = os.getloadavg()
    swept = statistics.median(sweep_s)
    loop = statistics.median(loop_s)
    ratios = [a / b for a, b in zip(loop_s, sweep_s, strict=True)]  # paired: same load
    ceiling = [a / b for a, b in zip(loop_s, pool_s, strict=True)]
    return {
        "runs_per_s": runs / swept,
        "speedup_over_loop": statistics.median(ratios),
        "speedup_per_repeat": ratios,
        # The same runs on as many plain warm processes (multiprocessing, no Dask, no
        # files): what the machine's cores give at the time, for judging the speedup.
        "process_pool_speedup_over_loop": statistics.median(ceiling),
        "loop_runs_per_s": runs / loop,
        "runs": runs,
        "run_duration_s": duration,
        "workers": workers,
        "repeats": repeats,
        "sweep_s": sweep_s,
        "loop_s": loop_s,
        "pool_s": pool_s,
        "cluster_start_s": cluster_start_s,
        "load_average_before": list(load_before),
        "load_average_after": list(load_after),
    }


def machine() -> dict:
    import numba
    import pinocchio as pin
    import scipy

    cpu = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pinocchio": pin.__version__,
        "numba": numba.__version__,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE"),
        "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None,
    }


#: Modules the start-up commands must not import (they do not need them).
HEAVY_MODULES = ("matplotlib", "meshcat", "numba", "scipy", "yourdfpy", "trimesh", "tqdm")


def bench_startup(quick: bool) -> dict:
    """Seconds of a fresh process for ``mmplan --version`` and ``mmplan validate`` of the
    paper config (median and spread over repeated runs), and heavy modules imported."""
    import subprocess

    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    commands = {
        "version_s": ["--version"],
        "validate_s": ["validate", str(ROOT / "configs" / "paper_eq20.yaml")],
    }
    probe = (
        "import sys, runpy; sys.argv = ['mmplan', *sys.argv[1:]]\n"
        "try:\n    runpy.run_module('mmplan.cli', run_name='__main__')\n"
        "except SystemExit:\n    pass\n"
        f"print('HEAVY', [m for m in {HEAVY_MODULES!r} if m in sys.modules], file=sys.stderr)"
    )
    import resource

    def cpu() -> float:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime

    report: dict = {}
    for key, args in commands.items():
        times, cpus = [], []
        for _ in range(5 if quick else 15):
            start, cpu_start = time.perf_counter(), cpu()
            subprocess.run(
                [sys.executable, "-m", "mmplan.cli", *args],
                env=env,
                capture_output=True,
                check=True,
            )
            times.append(time.perf_counter() - start)
            cpus.append(cpu() - cpu_start)
        heavy = subprocess.run(
            [sys.executable, "-c", probe, *args], env=env, capture_output=True, text=True
        ).stderr
        name = key.removesuffix("_s")
        report[key] = statistics.median(times)
        report[f"{name}_cpu_s"] = statistics.median(cpus)  # user + system: load-independent
        report[f"{name}_heavy_imports"] = heavy.rsplit("HEAVY ", 1)[-1].strip()
        report[f"{name}_details"] = spread(times)
    python = []
    for _ in range(5):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        python.append(time.perf_counter() - start)
    report["bare_python_s"] = statistics.median(python)
    report["load_average_1min"] = os.getloadavg()[0]  # the machine's load while measured
    report["cpus"] = os.cpu_count()
    return report


def run(quick: bool) -> dict:
    warnings.simplefilter("ignore")
    startup = bench_startup(quick)
    eq13 = bench_planner(Planner.from_yaml(ROOT / "configs" / "paper_eq13.yaml"), quick)
    eq20 = bench_planner(Planner.from_yaml(ROOT / "configs" / "paper_eq20.yaml"), quick)
    paper_planner = Planner.from_yaml(ROOT / "configs" / "paper_eq20.yaml")
    report = {
        "paper": {
            "eq13_eval_us": eq13["eval_us"]["median"],
            "eq20_eval_us": eq20["eval_us"]["median"],
            "rk4_step_us": eq20["rk4_step_us"]["median"],
            "rk4_over_four_evals": eq20["rk4_over_four_evals"],
            "rk4_over_four_same_state_evals": eq20["rk4_over_four_same_state_evals"],
            "sampled_step_us": eq20["sampled_step_us"]["median"],
            "real_time_factor_rk4": eq20["run_rk4_s"]["real_time_factor"],
            "real_time_factor_sampled": eq20["run_sampled_s"]["real_time_factor"],
            "eq13_real_time_factor_rk4": eq13["run_rk4_s"]["real_time_factor"],
            "eq13_real_time_factor_sampled": eq13["run_sampled_s"]["real_time_factor"],
            "details": {"eq13": eq13, "eq20": eq20},
        },
    }
    if PANDA_CONFIG.is_file():
        panda_planner = without_collision(PANDA_CONFIG)
        panda = bench_planner(panda_planner, quick)
        report["panda"] = {
            "eq20_eval_us": panda["eval_us"]["median"],
            "rk4_step_us": panda["rk4_step_us"]["median"],
            "rk4_over_four_evals": panda["rk4_over_four_evals"],
            "rk4_over_four_same_state_evals": panda["rk4_over_four_same_state_evals"],
            "real_time_factor_rk4": panda["run_rk4_s"]["real_time_factor"],
            "real_time_factor_sampled": panda["run_sampled_s"]["real_time_factor"],
            "nv": panda_planner.model.nv,
            "task_dim": panda_planner.task.dim,
            "details": panda,
        }
    else:
        panda_planner = None
        report["panda"] = {"error": f"{PANDA_CONFIG} not found"}
    add_limits(report, paper_planner, panda_planner, quick)
    report["scaling"] = bench_scaling(quick)
    pink_paper = bench_pink(paper_planner, quick)
    report["pink"] = {
        **pink_paper,
        "robot": "paper (unicycle_scara)",
        "ratio_mmplan_over_pink": (
            report["paper"]["eq20_eval_us"] / pink_paper["step_us"]
            if "step_us" in pink_paper
            else None
        ),
        "computes": {
            "pink": "velocity-level QP differential IK (FrameTask, position only), "
            "joint limits, no rolling constraints",
            "mmplan": "acceleration-level Eq. (20): extended Jacobian [J; A] with the "
            "Pfaffian rolling constraints, null-space manipulability gradient "
            "and platform damping",
        },
    }
    if panda_planner is not None:
        pink_panda = bench_pink(panda_planner, quick)
        report["pink"]["panda"] = pink_panda
        if "step_us" in pink_panda:
            report["pink"]["panda"]["ratio_mmplan_over_pink"] = (
                report["panda"]["eq20_eval_us"] / pink_panda["step_us"]
            )
    report["startup"] = startup
    report["vibration"] = bench_vibration(quick)
    report["sweep"] = bench_sweep(quick)
    add_speed_figures(report, quick)
    report["machine"] = machine()
    report["quick"] = quick
    return report


def add_limits(report: dict, paper_planner: Planner, panda_planner, quick: bool) -> None:
    """The joint-limit keys of the paper robot and the Panda, the collision keys and the
    panda_pose_eq20 runs (into ``report``)."""
    paper_limits = bench_limits(paper_planner, quick)
    report["paper"]["eq20_limits_eval_us"] = paper_limits["limits_eval_us"]["median"]
    report["paper"]["eq20_limits_active_eval_us"] = paper_limits["limits_active_eval_us"]["median"]
    report["paper"]["eq20_unlimited_eval_us"] = paper_limits["eval_us"]["median"]
    report["paper"]["details"]["limits"] = paper_limits
    if panda_planner is not None:
        panda_limits = bench_limits(panda_planner, quick)
        report["panda"]["eq20_limits_eval_us"] = panda_limits["limits_eval_us"]["median"]
        report["panda"]["eq20_limits_active_eval_us"] = panda_limits["limits_active_eval_us"][
            "median"
        ]
        report["panda"]["eq20_unlimited_eval_us"] = panda_limits["eval_us"]["median"]
        report["panda"]["details"]["limits"] = panda_limits
    if panda_planner is not None:
        report["collision"] = collision_report(bench_collision(panda_planner, quick), report)
    pose = ROOT / "configs" / "panda_pose_eq20.yaml"
    if pose.is_file():
        with_limits = Planner.from_yaml(pose)
        off = dataclasses.replace(with_limits, generator=_unlimited(with_limits))
        report["panda_pose_eq20"] = {
            "run_limits_s": time_run(with_limits, 1 if quick else 3),
            "run_no_limits_s": time_run(off, 1 if quick else 3),
        }


def collision_report(details: dict, report: dict) -> dict:
    """The ``collision`` keys of the report from :func:`bench_collision`."""
    out = {"panda_rk4_step_us": report["panda"]["rk4_step_us"]}
    out["panda_baseline_step_us"] = details["baseline"]["median"]
    for name in ("step", "default_step", "active_step"):
        out[f"panda_{name}_us"] = details[name]["median"]
        out[f"panda_{name}_ratio"] = details[f"{name}_ratio"]
    out["target_ratio"] = 2.5
    out["details"] = details
    return out


def bench_vibration(quick: bool) -> dict:
    """``mmplan vibration``'s dynamic execution of the 30 s paper run (Eq. (20), its
    task file's step, 1 ms): the median wall time of :func:`mmplan.vibration.execute.
    execute` after one warm-up run (the numba kernel's compile), as ``paper_s``."""
    from mmplan.config import load_task_file
    from mmplan.vibration.execute import compliant_model, execute, plan_of_task_file

    loaded = load_task_file(ROOT / "configs" / "paper_eq20.yaml")
    planned = plan_of_task_file("paper_eq20", loaded, Planner.from_task_file(loaded))
    model = compliant_model(loaded, planned.planner, planned.plan.q[0])
    execute(planned, model)  # warm-up: compile and cache the kernel
    times = []
    for _ in range(1 if quick else 3):
        started = time.perf_counter()
        dynamic = execute(planned, model)
        times.append(time.perf_counter() - started)
    return {
        "paper_s": float(np.median(times)),
        "steps": len(dynamic.t) - 1,
        "dt_s": dynamic.dt,
        "duration_s": float(dynamic.t[-1]),
        "runs_s": times,
    }


def print_table(report: dict) -> None:
    paper, panda = report["paper"], report["panda"]
    d20 = paper["details"]["eq20"]

    def iqr(stats):
        return (
            f"{stats['median']:8.1f}  [{stats['q1']:.1f}, {stats['q3']:.1f}]  "
            f"min {stats['min']:.1f}"
        )

    print("mmplan benchmark (median [IQR] and min over batches; us unless named)")
    print(
        f"  machine: {report['machine']['cpu']}, {report['machine']['cores']} cores, "
        f"OPENBLAS_CORETYPE={report['machine']['OPENBLAS_CORETYPE']}"
    )
    st = report["startup"]
    print("start-up, fresh process (median, s; target <= 0.4)")
    print(
        f"  mmplan --version {st['version_s']:.3f} (CPU {st['version_cpu_s']:.3f}), validate "
        f"paper_eq20 {st['validate_s']:.3f} (CPU {st['validate_cpu_s']:.3f}), bare python "
        f"{st['bare_python_s']:.3f}; heavy imports: "
        f"{st['version_heavy_imports']} / {st['validate_heavy_imports']}"
    )
    print("paper robot (7 coordinates, planar task, 3 Pfaffian rows)")
    print(f"  Eq. (13) evaluation      {iqr(paper['details']['eq13']['eval_us'])}")
    print(f"  Eq. (20) evaluation      {iqr(d20['eval_us'])}")
    print(f"  Eq. (20) RK4 step        {iqr(d20['rk4_step_us'])}")
    print(f"  Eq. (20) sampled step    {iqr(d20['sampled_step_us'])}")
    for mode in ("rk4", "sampled"):
        run = d20[f"run_{mode}_s"]
        best = run["simulated_s"] / run["min"]
        print(
            f"  30 s run, {mode:8s}       {paper[f'real_time_factor_{mode}']:8.0f} x real time "
            f"(best run {best:.0f} x; Eq. (13): "
            f"{paper[f'eq13_real_time_factor_{mode}']:.0f} x)"
        )
    if "eq20_eval_us" in panda:
        print(f"Panda on the base ({panda['nv']} coordinates, 3-D position task)")
        print(f"  Eq. (20) evaluation      {iqr(panda['details']['eval_us'])}")
        print(f"  Eq. (20) RK4 step        {iqr(panda['details']['rk4_step_us'])}")
        print(
            f"  20 s run, RK4 / sampled  {panda['real_time_factor_rk4']:8.0f} x / "
            f"{panda['real_time_factor_sampled']:.0f} x real time"
        )
    else:
        print(f"Panda: {panda['error']}")
    if "collision" in report:
        print_collision(report["collision"])
    print("joint limits: Eq. (20) evaluation without / limits on, none active / bounds active")
    for name, block in (("paper", paper), ("Panda", panda)):
        if "eq20_limits_eval_us" in block:
            free = block["eq20_unlimited_eval_us"]
            print(
                f"  {name:6s} {free:8.1f} / {block['eq20_limits_eval_us']:.1f} "
                f"({block['eq20_limits_eval_us'] / free:.2f} x) / "
                f"{block['eq20_limits_active_eval_us']:.1f} "
                f"({block['eq20_limits_active_eval_us'] / free:.2f} x)"
            )
    if "panda_pose_eq20" in report:
        pose = report["panda_pose_eq20"]
        print(
            f"  panda_pose_eq20 run (20 s): {pose['run_limits_s']['median']:.2f} s with "
            f"limits, {pose['run_no_limits_s']['median']:.2f} s without"
        )
    print("scaling: Eq. (20) evaluation vs arm joints")
    for row in report["scaling"]:
        print(
            f"  {row['chain']:8s} {row['arm_joints']:3d} joints  task {row['task_dim']}  "
            f"{row['eq20_eval_us']:8.1f}"
        )
    print_pink_and_sweep(report)


def print_pink_and_sweep(report: dict) -> None:
    """The pink comparison and the sweep rows of :func:`print_table`."""
    paper, panda, pink = report["paper"], report["panda"], report["pink"]
    if "step_us" in pink:
        print(f"pink {pink['version']} ({pink['solver']}), FrameTask on '{pink['frame']}'")
        print(
            f"  paper robot: pink step {pink['step_us']:.1f} us, mmplan Eq. (20) "
            f"{paper['eq20_eval_us']:.1f} us, ratio mmplan/pink "
            f"{pink['ratio_mmplan_over_pink']:.3f}"
        )
        if "panda" in pink and "step_us" in pink["panda"]:
            print(
                f"  Panda:       pink step {pink['panda']['step_us']:.1f} us, mmplan "
                f"Eq. (20) {panda['eq20_eval_us']:.1f} us, ratio "
                f"{pink['panda']['ratio_mmplan_over_pink']:.3f}"
            )
        print(f"  pink:   {pink['computes']['pink']}")
        print(f"  mmplan: {pink['computes']['mmplan']}")
    else:
        print(f"pink: {pink['error']}")
    sweep = report["sweep"]
    print(
        f"sweep: {sweep['runs']} paper runs of {sweep['run_duration_s']:g} s on "
        f"{sweep['workers']} warm worker processes (median of {sweep['repeats']})"
    )
    print(
        f"  {sweep['runs_per_s']:8.1f} runs/s, {sweep['speedup_over_loop']:.2f} x a loop in one "
        f"process ({sweep['loop_runs_per_s']:.1f} runs/s; plain process pool "
        f"{sweep['process_pool_speedup_over_loop']:.2f} x); cluster start "
        f"{sweep['cluster_start_s']:.1f} s; load average "
        f"{sweep['load_average_before'][0]:.2f} -> {sweep['load_average_after'][0]:.2f}"
    )


def print_collision(block: dict) -> None:
    """The collision keys: each RK4 step beside the paired baseline, and its ratio."""
    print(
        f"collision (Panda, RK4 step; baseline {block['panda_baseline_step_us']:.0f} us, "
        f"panda.rk4_step_us {block['panda_rk4_step_us']:.0f} us):"
    )
    for name, what in (
        ("step", "self-collision, no row in force"),
        ("default_step", "self-collision, default distances"),
        ("active_step", "plus an obstacle row in force"),
    ):
        rows = block["details"]["in_force"][name]["rows"]
        print(
            f"  {what:<36} {block[f'panda_{name}_us']:8.0f} us  "
            f"{block[f'panda_{name}_ratio']:.2f} x  ({rows} rows)"
        )


def print_vibration(report: dict) -> None:
    v = report["vibration"]
    print(
        f"vibration: paper run ({v['duration_s']:.0f} s, {v['steps']} steps of "
        f"{1e3 * v['dt_s']:.0f} ms) executed dynamically in {v['paper_s']:.2f} s"
    )


# ---------------------------------------------------------------- speed figures, side by side
def bench_first_run(quick: bool) -> dict:
    """Seconds of the first ``mmplan run`` after an install: a cold numba cache (a
    fresh ``NUMBA_CACHE_DIR``), so every kernel is compiled; and the same run warm."""
    import subprocess

    config = ROOT / "configs" / "paper_eq20.yaml"
    report: dict = {}
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "NUMBA_CACHE_DIR": tmp}
        for key in ("first_run_s", "warm_run_s"):
            out = Path(tmp) / key
            args = ["run", str(config), "--out", str(out), "--no-figures", "--quiet"]
            start = time.perf_counter()
            subprocess.run([sys.executable, "-m", "mmplan.cli", *args], env=env, check=True)
            report[key] = time.perf_counter() - start
    return report


def bench_startup_ratio(quick: bool) -> dict:
    """``mmplan validate`` start-up over bare ``python -c pass``, the processes
    alternated (same load): median of the paired ratios. ``validate_over_bare_python``
    runs in this process's environment as it is (with ``PYTHONDONTWRITEBYTECODE`` set and
    no ``__pycache__``, every mmplan module it imports is compiled from source each time);
    ``validate_bytecode_over_bare_python`` with mmplan's bytecode cached (in a temporary
    ``PYTHONPYCACHEPREFIX``), as an installed package has it. Both validate a file
    validated before (one run each first), which a stored verdict answers
    (:mod:`mmplan.verdicts`); ``validate_no_cache_over_bare_python`` validates it with
    ``--no-cache`` (bytecode cached): the whole validation, every time;
    ``imports_floor_over_bare_python`` only imports the libraries a validation cannot do
    without (``import numpy, pinocchio, pydantic, yaml``): the floor of the previous."""
    import subprocess

    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    config = str(ROOT / "configs/paper_eq20.yaml")
    validate = [sys.executable, "-m", "mmplan.cli", "validate", config]
    no_cache = [sys.executable, "-m", "mmplan.cli", "validate", "--no-cache", config]
    bare = [sys.executable, "-c", "pass"]
    floor = [sys.executable, "-c", "import numpy, pinocchio, pydantic, yaml"]
    with tempfile.TemporaryDirectory() as prefix:
        cached = {k: v for k, v in env.items() if k != "PYTHONDONTWRITEBYTECODE"}
        cached["PYTHONPYCACHEPREFIX"] = prefix
        runs = ((validate, env), (validate, cached), (no_cache, cached), (bare, env), (floor, env))
        for command, environment in runs[:2]:  # the bytecode, the verdicts
            subprocess.run(command, env=environment, capture_output=True, check=True)
        rows = []
        for _ in range(5 if quick else 15):
            times = []
            for command, environment in runs:
                start = time.perf_counter()
                subprocess.run(command, env=environment, capture_output=True, check=True)
                times.append(time.perf_counter() - start)
            rows.append(times)
    return {
        "validate_over_bare_python": statistics.median(r[0] / r[3] for r in rows),
        "validate_bytecode_over_bare_python": statistics.median(r[1] / r[3] for r in rows),
        "validate_no_cache_over_bare_python": statistics.median(r[2] / r[3] for r in rows),
        "imports_floor_over_bare_python": statistics.median(r[4] / r[3] for r in rows),
        "validate_paired_s": statistics.median(r[0] for r in rows),
        "validate_bytecode_paired_s": statistics.median(r[1] for r in rows),
        "validate_no_cache_paired_s": statistics.median(r[2] for r in rows),
        "bare_python_paired_s": statistics.median(r[3] for r in rows),
        "imports_floor_paired_s": statistics.median(r[4] for r in rows),
    }


def bench_sweep_overhead(quick: bool) -> dict:
    """Overhead of a sweep of short runs (0.05 s, 5 steps each) beyond running them:
    ``(prepare + sweep wall) * workers - loop`` over the point count [ms], where
    ``loop`` runs the same planners (built once, outside the sweep) in this process,
    its kernels loaded first (the workers' are, by their warm-up), so that the figure is
    the same in a full run and in ``--only sweep``. One warm cluster runs the sweep
    several times, each time prepared afresh and paired with its own loop (a sweep of
    200 short runs takes a few tenths of a second, which the machine's other load moves
    by a third): the median of the repeats' overheads, their range beside it."""
    import dataclasses as dc

    import yaml

    from mmplan.sweep import open_backend, plan_sweep, run_sweep
    from mmplan.sweep.backends import machine_cores, warm_workers
    from mmplan.sweep.worker import build_planner

    count, repeats = (40, 3) if quick else (200, 5)
    workers = machine_cores()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        data = yaml.safe_load((ROOT / "configs" / "paper_eq20.yaml").read_text())
        data["robot"]["urdf"] = str(ROOT / "robots" / "unicycle_scara.urdf")
        data["simulation"]["duration"] = 0.05
        task = Path(tmp) / "short.yaml"
        task.write_text(yaml.safe_dump(data))
        sets = [f"generator.gamma=linspace(0.1,10,{count})"]
        with open_backend(None, None) as backend:
            for repeat in range(repeats):
                start = time.perf_counter()
                sweep = plan_sweep(task, sets)
                prepare_s = time.perf_counter() - start
                planners = [build_planner(p.text, str(task))[1] for p in sweep.points]
                dc.replace(planners[0]).run()  # kernels loaded: the loop is timed warm
                start = time.perf_counter()
                for planner in planners:
                    dc.replace(planner).run()
                loop_s = time.perf_counter() - start
                if repeat == 0:
                    warm_workers(backend.client, sweep.points[0].text, str(task))
                start = time.perf_counter()
                outcome = run_sweep(sweep, Path(tmp) / f"out{repeat}", backend.client)
                sweep_s = time.perf_counter() - start
                if outcome.status_counts != {"ok": count}:  # a failing point is no run
                    raise RuntimeError(f"sweep overhead: points {outcome.status_counts}")
                overhead = (prepare_s + sweep_s) * workers - loop_s
                rows.append((1e3 * overhead / count, prepare_s, loop_s, sweep_s))
    overheads = [row[0] for row in rows]
    return {
        "overhead_per_point_ms": statistics.median(overheads),
        "overhead_per_point_ms_range": [min(overheads), max(overheads)],
        "prepare_per_point_ms": 1e3 * statistics.median(r[1] for r in rows) / count,
        "run_per_point_ms": 1e3 * statistics.median(r[2] for r in rows) / count,
        "points": count,
        "workers": workers,
        "overhead_repeats": repeats,
        # not sweep_s / loop_s: those of bench_sweep share the report's block
        "overhead_prepare_s": statistics.median(r[1] for r in rows),
        "overhead_sweep_s": statistics.median(r[3] for r in rows),
        "overhead_loop_s": statistics.median(r[2] for r in rows),
    }


def add_speed_figures(report: dict, quick: bool) -> None:
    """Cold start, the start-up ratio, the sweep overhead and the target ratios."""
    report["startup"].update(bench_first_run(quick))
    report["startup"].update(bench_startup_ratio(quick))
    report["sweep"].update(bench_sweep_overhead(quick))
    report["eval"] = bench_eval(quick)  # the pink ratios paired, as ``--only eval``
    report["ratios"] = speed_ratios(report)


def speed_ratios(report: dict) -> dict:
    """The ratios of the speed targets, each from figures measured in this process."""
    paper, panda, pink = report["paper"], report["panda"], report["pink"]
    paired = report.get("eval", {})  # each repeat times pink's step and the evaluation
    out = {
        "eq20_over_pink_paper": paired.get("paper", {}).get(
            "eq20_over_pink", pink.get("ratio_mmplan_over_pink")
        ),
        "eq20_over_pink_panda": paired.get("panda", {}).get(
            "eq20_over_pink", pink.get("panda", {}).get("ratio_mmplan_over_pink")
        ),
        "kinematics_over_pink_paper": paired.get("paper", {}).get("kinematics_over_pink"),
        "kinematics_over_pink_panda": paired.get("panda", {}).get("kinematics_over_pink"),
        "rk4_step_over_four_evals_paper": paper.get("rk4_over_four_evals"),
        "rk4_step_over_four_same_state_evals_paper": paper.get("rk4_over_four_same_state_evals"),
        "validate_over_bare_python": report["startup"].get("validate_over_bare_python"),
        "validate_bytecode_over_bare_python": report["startup"].get(
            "validate_bytecode_over_bare_python"
        ),
        "validate_no_cache_over_bare_python": report["startup"].get(
            "validate_no_cache_over_bare_python"
        ),
        "imports_floor_over_bare_python": report["startup"].get("imports_floor_over_bare_python"),
    }
    for name, block in (("paper", paper), ("panda", panda)):
        if "eq20_unlimited_eval_us" in block:
            paired = block["details"]["limits"]  # medians of the paired ratios
            out[f"limits_inactive_over_unlimited_{name}"] = paired["limits_eval_us_ratio"]
            out[f"limits_active_over_unlimited_{name}"] = paired["limits_active_eval_us_ratio"]
        if name == "panda" and "rk4_over_four_evals" in block:
            out["rk4_step_over_four_evals_panda"] = block["rk4_over_four_evals"]
            same = block["rk4_over_four_same_state_evals"]
            out["rk4_step_over_four_same_state_evals_panda"] = same
    return {k: v for k, v in out.items() if v is not None}


def print_ratios(report: dict) -> None:
    """The target ratios and the cold-start and sweep figures."""
    print("\nratios (side by side in this process):")
    for key, value in report["ratios"].items():
        print(f"  {key:40s} {value:8.3f}")
    st, sw = report["startup"], report["sweep"]
    print(f"  first run, cold cache: {st['first_run_s']:.1f} s (warm {st['warm_run_s']:.1f} s)")
    low, high = sw["overhead_per_point_ms_range"]
    print(
        f"  sweep overhead: {sw['overhead_per_point_ms']:.1f} ms a point (median of "
        f"{sw['overhead_repeats']} sweeps on one cluster, {low:.1f}-{high:.1f})"
    )


#: The start-up ratios of :func:`bench_startup_ratio`.
STARTUP_RATIOS = (
    "validate_over_bare_python",
    "validate_bytecode_over_bare_python",
    "validate_no_cache_over_bare_python",
    "imports_floor_over_bare_python",
)

#: Sections of ``--only``: each a few of the target figures, without the rest.
SECTIONS = ("startup", "sweep", "rk4", "eval", "collision", "limits")


def run_sections(names: list[str], quick: bool) -> dict:
    """The figures of the ``--only`` sections (:data:`SECTIONS`) and their ratios:
    ``startup`` the validate / bare-python ratio, ``sweep`` the sweep overhead a point,
    ``rk4`` the paired RK4 step / four evaluations of the paper robot and the Panda,
    ``eval`` the paired Eq. (20) evaluation / pink step of both, ``collision`` the
    Panda's RK4 step with collision rows / without (:func:`bench_collision`, its
    baseline timed in the same batches), ``limits`` the paired Eq. (20) evaluation with
    limits (none active, bounds active) / without of both (:func:`bench_limits`)."""
    warnings.simplefilter("ignore")
    report: dict = {"only": names, "ratios": {}}
    if "startup" in names:
        report["startup"] = bench_startup_ratio(quick)
        for key in STARTUP_RATIOS:
            report["ratios"][key] = report["startup"][key]
    if "sweep" in names:
        report["sweep"] = bench_sweep_overhead(quick)
        report["ratios"]["sweep_overhead_per_point_ms"] = report["sweep"]["overhead_per_point_ms"]
    if "rk4" in names:
        configs = {"paper": ROOT / "configs" / "paper_eq20.yaml", "panda": PANDA_CONFIG}
        for name, config in configs.items():
            if config.is_file():
                report[name] = rk4_paired(without_collision(config), quick)
                for kind in ("four_evals", "four_same_state_evals"):
                    ratio = report[name][f"rk4_over_{kind}"]
                    report["ratios"][f"rk4_step_over_{kind}_{name}"] = ratio
    if "eval" in names:
        report["eval"] = bench_eval(quick)
        for name, block in report["eval"].items():
            for key in ("eq20_over_pink", "kinematics_over_pink"):
                if key in block:
                    report["ratios"][f"{key}_{name}"] = block[key]
    if "collision" in names and PANDA_CONFIG.is_file():
        report["collision"] = collision_section(quick)
        for name in ("step", "default_step", "active_step"):
            report["ratios"][f"collision_panda_{name}_ratio"] = report["collision"][
                f"panda_{name}_ratio"
            ]
    if "limits" in names:
        add_limits_section(report, quick)
    report["machine"] = machine()
    report["quick"] = quick
    return report


def collision_section(quick: bool) -> dict:
    """The ``collision`` keys of ``--only collision``: :func:`bench_collision` with its
    paired baseline (no ``panda.rk4_step_us`` of a full run: the baseline stands for it),
    the rows in force at the state and the load average while measured."""
    details = bench_collision(without_collision(PANDA_CONFIG), quick)
    out = {"panda_baseline_step_us": details["baseline"]["median"]}
    for name in ("step", "default_step", "active_step"):
        out[f"panda_{name}_us"] = details[name]["median"]
        out[f"panda_{name}_ratio"] = details[f"{name}_ratio"]
        out[f"panda_{name}_rows"] = details["in_force"][name]["rows"]
    out["target_ratio"] = 2.5
    out["load_average_1min"] = os.getloadavg()[0]
    out["details"] = details
    return out


def add_limits_section(report: dict, quick: bool) -> None:
    """The ``limits`` section of ``--only``: the paired limit keys of the paper robot
    and the Panda (joint limits, no collision rows) and their ratios (into ``report``)."""
    configs = {"paper": ROOT / "configs" / "paper_eq20.yaml", "panda": PANDA_CONFIG}
    for name, config in configs.items():
        if not config.is_file():
            continue
        block = bench_limits(without_collision(config), quick)
        entry = report.setdefault(name, {})
        entry["eq20_unlimited_eval_us"] = block["eval_us"]["median"]
        entry["eq20_limits_eval_us"] = block["limits_eval_us"]["median"]
        entry["eq20_limits_active_eval_us"] = block["limits_active_eval_us"]["median"]
        entry["details"] = {"limits": block}
        ratios = report["ratios"]
        ratios[f"limits_inactive_over_unlimited_{name}"] = block["limits_eval_us_ratio"]
        ratios[f"limits_active_over_unlimited_{name}"] = block["limits_active_eval_us_ratio"]
        last = block["limits_active_last_set_eval_us_ratio"]
        ratios[f"limits_active_last_set_over_unlimited_{name}"] = last


def numbers(report, prefix: str = "") -> dict[str, float]:
    """Every number of a report by its dotted key (lists left out)."""
    flat: dict[str, float] = {}
    if isinstance(report, dict):
        for key, value in report.items():
            flat.update(numbers(value, f"{prefix}{key}."))
    elif isinstance(report, (int, float)) and not isinstance(report, bool):
        flat[prefix[:-1]] = float(report)
    return flat


def print_compare(new: dict, old: dict) -> None:
    """The ratio new / old of every figure both reports hold (``--compare OLD.json``)."""
    now, then = numbers(new), numbers(old)
    print(f"\n{'figure':60s} {'old':>12s} {'new':>12s} {'new/old':>8s}")
    for key in sorted(now.keys() & then.keys()):
        if key.startswith(("machine.", "details.")) or ".details." in key:
            continue
        ratio = now[key] / then[key] if then[key] else math.nan
        print(f"{key:60s} {then[key]:12.4g} {now[key]:12.4g} {ratio:8.3f}")


def finite(report) -> bool:
    """True if every number in the report is finite (NaN never goes to the JSON)."""
    if isinstance(report, dict):
        return all(finite(v) for v in report.values())
    if isinstance(report, (list, tuple)):
        return all(finite(v) for v in report)
    return not isinstance(report, float) or math.isfinite(report)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1].strip())
    parser.add_argument("--json", metavar="PATH", help="write the report as JSON")
    parser.add_argument(
        "--quick", action="store_true", help="fewer batches and chain sizes (a smoke run, ~1 min)"
    )
    parser.add_argument(
        "--compare", metavar="OLD.json", help="print each figure's ratio to a saved report"
    )
    parser.add_argument(
        "--only",
        metavar="SECTIONS",
        help=f"only these comma-separated sections ({', '.join(SECTIONS)}): a few "
        "figures and their ratios, not the whole report",
    )
    args = parser.parse_args(argv)
    if args.only:
        names = [n.strip() for n in args.only.split(",") if n.strip()]
        unknown = sorted(set(names) - set(SECTIONS))
        if unknown or not names:
            parser.error(f"--only: unknown section(s) {unknown}; expected some of {SECTIONS}")
        report = run_sections(names, args.quick)
        print("\nratios (side by side in this process):")
        for key, value in report["ratios"].items():
            print(f"  {key:40s} {value:8.3f}")
    else:
        report = run(args.quick)
        print_table(report)
        print_vibration(report)
        print_ratios(report)
    if args.compare:
        print_compare(report, json.loads(Path(args.compare).read_text()))
    if not finite(report):
        print("error: a measured value is not finite", file=sys.stderr)
        return 1
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
