"""Build a planner from a task file and run it: the whole pipeline of ``mmplan run``.

:meth:`Planner.from_task_file` is a thin builder: each family builds itself from its
section (platform, reference, task, limits, generator); an error carries its task-file
key and becomes a ConfigError naming the file and that key. What the build notices
without failing (a platform number that disagrees with the URDF, an arm that cannot hold
the task alone, an initial rate over its limit) is a note in :attr:`Planner.notes`, the
one channel the commands print them from (``warning: <file>: <note>``).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .config import (
    InitialStateConfig,
    LoadedTaskFile,
    SimulationConfig,
    TaskFile,
    load_task_file,
)
from .exceptions import (
    CapacityWarning,
    ConfigError,
    GeometryWarning,
    LimitsWarning,
    MmplanError,
    at_key,
)
from .generators import Generator, VibrationReduction
from .generators.config import build_generator
from .generators.generator import complement
from .integrators import integrate, sample_times
from .limits import check_initial_state, limits_from_config
from .model import RobotModel
from .platforms import PlatformConstraint, build_platform
from .recorder import ProgressCallback, Recorder
from .references import build_reference
from .result import Result
from .robots.loading import load_robot, robot_error_key
from .tasks import Task, build_task
from .tasks.capacity import TaskCapacity, check_task_capacity

#: Largest sampled trajectory a run may hold in memory [bytes].
MAX_RESULT_BYTES = 4 * 2**30

#: Most samples a run may hold: its trajectory.csv (about 0.5 kB a sample for the paper
#: robot), figures and animation stay within a few GiB of memory and disk.
MAX_SAMPLES = 2_000_000


@dataclass(kw_only=True)
class Planner:
    """Everything a run needs, built once: model, platform, task, generator, initial
    state (``q0``, ``q_dot0``, shape (nv,)), the simulation's numbers [s] and the build's
    ``notes``."""

    model: RobotModel
    platform: PlatformConstraint
    task: Task
    generator: Generator
    q0: np.ndarray
    q_dot0: np.ndarray
    duration: float
    dt: float
    integrator: str = "rk4"
    max_speed: float = 1e3
    rtol: float = 1e-8
    atol: float = 1e-10
    notes: tuple[str, ...] = ()
    capacity: TaskCapacity | None = None

    @property
    def warnings(self) -> tuple[str, ...]:
        """The build's notes (:attr:`notes`), as recorded in summary.json's ``warnings``."""
        return self.notes

    @classmethod
    def from_yaml(cls, path: str | os.PathLike[str]) -> Planner:
        """Load, validate and build a task file in one call."""
        return cls.from_task_file(load_task_file(path))

    @staticmethod
    def load_model(loaded: LoadedTaskFile) -> RobotModel:
        """The robot model of a task file's ``robot`` section (and, for ``planar_root``,
        its platform's wheels); a ConfigError naming the key when it does not load."""
        cfg = loaded.config
        try:
            return load_robot(cfg.robot, loaded.resolve, wheels=_planar_root_wheels(cfg))
        except MmplanError as exc:
            path = str(loaded.path) if loaded.path else None
            key = exc.key or robot_error_key(cfg.robot, exc)
            raise ConfigError(str(exc), path, key) from None

    @classmethod
    def from_task_file(cls, loaded: LoadedTaskFile, model: RobotModel | None = None) -> Planner:
        """Build from a validated task file; semantic errors (unknown joint or frame, a
        URDF that does not load) are ConfigErrors naming the file and key. ``model``: the
        file's robot model (:meth:`load_model`), already loaded (a sweep worker reuses
        one across runs); None loads it."""
        path = str(loaded.path) if loaded.path else None
        if model is None:
            model = cls.load_model(loaded)
        try:
            return cls._build(loaded.config, model, path)
        except ConfigError:
            raise
        except MmplanError as exc:
            raise ConfigError(str(exc), path, exc.key) from None

    @classmethod
    def _build(cls, cfg: TaskFile, model: RobotModel, path: str | None) -> Planner:
        """The families built from their sections, in the order their errors are reported."""
        platform, notes = build_platform(model, cfg.platform)
        task = build_task(model, cfg.task, build_reference(cfg.reference))
        arm = _arm_indices(model, cfg.arm_joints, platform)
        planar = [model.coordinate_names[i] for i in platform.planar_indices]
        wheels = [model.coordinate_names[i] for i in platform.wheel_indices]
        limits = limits_from_config(
            model, cfg, path=path, free=planar, ranges=platform.coordinate_ranges(), wheels=wheels
        )
        served = arm if arm is not None else complement(model.nv, platform.platform_indices)
        with at_key("task"):
            capacity = check_task_capacity(
                model,
                task,
                served,
                platform.num_constraints,
                constraint_matrix=platform.compute_matrix,
            )
        if not capacity.arm_holds_task:
            notes.append(capacity.note(task))
        generator = build_generator(
            model,
            task,
            platform,
            cfg.generator,
            arm,
            limits,
            cfg.simulation.dt,
            cfg.limits.slack_weight,
        )
        q0, q_dot0 = _initial_state(model, cfg.initial_state)
        outside = platform.range_violation(q0)
        if outside is not None:
            raise ConfigError(f"initial state: {outside}", path, "initial_state.q")
        notes += check_initial_state(generator.joint_limits, q0, q_dot0, path)
        for limit in generator.limits:
            notes += limit.check_initial(q0, q_dot0, path)
        sim = cfg.simulation
        check_samples(sim, model.nv, task.dim, path)
        return cls(
            model=model,
            platform=platform,
            task=task,
            generator=generator,
            q0=q0,
            q_dot0=q_dot0,
            duration=sim.duration,
            dt=sim.dt,
            integrator=sim.integrator,
            max_speed=sim.max_speed,
            rtol=sim.rtol,
            atol=sim.atol,
            notes=tuple(notes),
            capacity=capacity,
        )

    def _surface(self) -> Callable[[np.ndarray], float] | None:
        """Jump surface of the right-hand side for the adaptive integrator (else None)."""
        return self.generator.jump_surface() if self.integrator == "adaptive" else None

    def provenance(self) -> dict:
        """What summary.json records about how the run was built: the URDF that was
        loaded (``robot_urdf``: path, the user's file it came from, SHA-256 of its bytes;
        a composed URDF can be rebuilt and compared) and whether the arm alone can hold
        the task (``arm_holds_task``, ``arm_task_rank``, ``task_dim``; see
        :class:`~mmplan.tasks.capacity.TaskCapacity`)."""
        built = getattr(self.model, "built", None)
        record: dict = {"robot_urdf": built.record() if built is not None else None}
        if self.capacity is not None:
            record["arm_holds_task"] = self.capacity.arm_holds_task
            record["arm_task_rank"] = self.capacity.arm_rank
            record["task_dim"] = self.capacity.dim
        return record

    def run(self, progress: ProgressCallback | None = None) -> Result:
        """Integrate from the initial state; stops early (keeping every sample so far)
        with status ``diverged`` or ``singular``."""
        generator = self.generator
        times = sample_times(self.duration, self.dt)
        recorder = Recorder(times, generator, self.task, self.platform)
        try:  # load the compiled kernels (mmplan.kernels) before the clock starts
            generator.evaluate(0.0, self.q0, self.q_dot0)
        except MmplanError:
            pass  # the run below meets and reports the same error
        if generator.solver is not None:
            generator.solver.reset()
        start = time.perf_counter()
        samples = integrate(
            recorder.evaluate,
            recorder.acceleration,
            self.q0,
            self.q_dot0,
            self.duration,
            self.dt,
            self.integrator,
            self.max_speed,
            self.rtol,
            self.atol,
            surface=self._surface(),
            constraints=generator.step_constraints if generator.limits else None,
        )
        recorder.consume(samples, self.duration, progress)
        wall = time.perf_counter() - start
        if progress is not None:
            progress(recorder.last_time, self.duration)
        return recorder.result(
            coordinate_names=self.model.coordinate_names,
            component_names=self.task.component_names,
            platform_indices=self.platform.platform_indices,
            wheel_indices=self.platform.wheel_indices,
            generator=generator.name,
            dt=self.dt,
            duration=self.duration,
            wall_time_s=wall,
            warnings=list(self.warnings),
        )


def check_samples(sim: SimulationConfig, nv: int, task_dim: int, path: str | None) -> None:
    """A ConfigError under ``simulation.dt`` when ``dt`` exceeds the duration or the run
    would hold more than :data:`MAX_SAMPLES` samples or :data:`MAX_RESULT_BYTES`."""
    if sim.dt > sim.duration:
        raise ConfigError(f"dt = {sim.dt} exceeds duration = {sim.duration}", path, "simulation.dt")
    steps = sim.duration / sim.dt  # a float: inf for dt = 1e-300 and duration = 1e300
    stored = (steps + 1) * (3 * nv + 3 * task_dim + 3) * 8  # bytes of the Result
    if stored > MAX_RESULT_BYTES or steps + 1 > MAX_SAMPLES:
        raise ConfigError(
            f"duration / dt = {steps:.3g} steps would need {stored / 2**30:.3g} GiB "
            f"of samples (at most {MAX_SAMPLES:.3g} samples and "
            f"{MAX_RESULT_BYTES / 2**30:.0f} GiB): use a larger dt or a shorter duration",
            path,
            "simulation.dt",
        )


def _arm_indices(
    model: RobotModel, names: tuple[str, ...] | None, platform: PlatformConstraint
) -> np.ndarray | None:
    """Indices of ``arm_joints`` (None: every non-platform coordinate), none of them a
    platform coordinate; errors under the key ``arm_joints``."""
    if names is None:
        return None
    with at_key("arm_joints"):
        arm = model.indices(names)
    overlap = set(arm.tolist()) & set(platform.platform_indices.tolist())
    if overlap:
        raise MmplanError(
            f"arm joints {[model.coordinate_names[i] for i in sorted(overlap)]} are "
            "platform coordinates",
            key="arm_joints",
        )
    return arm


def _initial_state(model: RobotModel, cfg: InitialStateConfig) -> tuple[np.ndarray, np.ndarray]:
    """``q0``, ``q_dot0`` (nv,) of the ``initial_state`` section (other coordinates 0);
    an unknown name is an error under ``initial_state.<q|q_dot>.<name>``."""
    q0, q_dot0 = np.zeros(model.nv), np.zeros(model.nv)
    for field, target in (("q", q0), ("q_dot", q_dot0)):
        for name, value in getattr(cfg, field).items():
            with at_key(f"initial_state.{field}.{name}"):
                target[model.index(name)] = value
    return q0, q_dot0


def _planar_root_wheels(cfg: TaskFile) -> tuple[str, str] | None:
    """``platform.wheels`` (right, left) of a differential drive, for ``planar_root``
    (which adds the planar joints of a two-wheeled base); None for other platforms."""
    wheels = cfg.platform.wheels
    return (wheels[0], wheels[1]) if wheels is not None and len(wheels) == 2 else None


__all__ = ["CapacityWarning", "GeometryWarning", "LimitsWarning", "Planner", "VibrationReduction"]
