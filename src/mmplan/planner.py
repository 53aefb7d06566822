"""Build a planner from a task file and run it: the whole pipeline of ``mmplan run``.

:meth:`Planner.from_task_file` is a thin builder: each family builds itself from its
section (platform, reference, task, limits, generator); an error carries its task-file
key and becomes a ConfigError naming the file and that key. What the build notices
without failing (a platform number that disagrees with the URDF, an arm that cannot hold
the task alone, an initial rate over its limit) is a note in :attr:`Planner.notes`, the
one channel the commands print them from (``warning: <file>: <note>``).
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .built_base import BuiltBase, base_limits, build_base
from .config import (
    LoadedTaskFile,
    TaskFile,
    load_task_file,
)
from .exceptions import (
    CapacityWarning,
    ConfigError,
    GeometryWarning,
    LimitsWarning,
    MmplanError,
)
from .generators import Generator, VibrationReduction
from .generators.config import build_generator
from .initial_state import initial_state
from .limits import check_initial_state
from .model import RobotModel
from .platforms import PlatformConstraint
from .robots.loading import load_robot, planar_root_wheels, robot_error_key
from .sample_budget import check_samples
from .tasks import Task
from .tasks.capacity import TaskCapacity

if TYPE_CHECKING:  # the recording loop is imported by run (validate builds, never runs)
    from .recorder import ProgressCallback
    from .result import Result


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
    base: BuiltBase | None = dataclasses.field(default=None, repr=False, compare=False)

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
            return load_robot(cfg.robot, loaded.resolve, wheels=planar_root_wheels(cfg.platform))
        except MmplanError as exc:
            path = str(loaded.path) if loaded.path else None
            key = exc.key or robot_error_key(cfg.robot, exc)
            raise ConfigError(str(exc), path, key) from None

    @classmethod
    def from_task_file(
        cls,
        loaded: LoadedTaskFile,
        model: RobotModel | None = None,
        base: BuiltBase | None = None,
        check_start: bool = True,
    ) -> Planner:
        """Build from a validated task file; semantic errors (unknown joint or frame, a
        URDF that does not load) are ConfigErrors naming the file and key. ``model``: the
        file's robot model (:meth:`load_model`), already loaded (a sweep worker reuses
        one across runs); None loads it. ``base``: the :attr:`base` of a planner whose
        task file has the same :data:`~mmplan.built_base.BASE_SECTIONS` (built on the
        same ``model``). ``check_start=False`` skips the limits' checks of the initial
        state (a run folder read back: its start was checked when it ran)."""
        path = str(loaded.path) if loaded.path else None
        if model is None:
            model = cls.load_model(loaded)
        try:
            return cls._build(loaded.config, model, path, base, check_start)
        except ConfigError:
            raise
        except MmplanError as exc:
            raise ConfigError(str(exc), path, exc.key) from None

    @classmethod
    def _build(
        cls,
        cfg: TaskFile,
        model: RobotModel,
        path: str | None,
        base: BuiltBase | None = None,
        check_start: bool = True,
    ) -> Planner:
        """The families built from their sections, in the order their errors are reported
        (``base``: those of :data:`~mmplan.built_base.BASE_SECTIONS`, already built for an
        equal section)."""
        if base is None:
            base = build_base(cfg, model)
        limits = base_limits(cfg, model, path, base.platform)
        notes = list(base.notes)
        generator = build_generator(
            model,
            base.task,
            base.platform,
            cfg.generator,
            base.arm,
            limits,
            cfg.simulation.dt,
            cfg.limits.slack_weight,
        )
        q0, q_dot0 = initial_state(model, cfg.initial_state.q, cfg.initial_state.q_dot)
        outside = base.platform.range_violation(q0)
        if outside is not None:
            raise ConfigError(f"initial state: {outside}", path, "initial_state.q")
        notes += check_initial_state(generator.joint_limits, q0, q_dot0, path)
        for limit in generator.limits if check_start else ():
            notes += limit.check_initial(q0, q_dot0, path)
        sim = cfg.simulation
        check_samples(sim.duration, sim.dt, model.nv, base.task.dim, path)
        return cls(
            model=model,
            platform=base.platform,
            task=base.task,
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
            capacity=base.capacity,
            base=base,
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
        from .integrators import integrate, sample_times
        from .recorder import Recorder, warm_up

        generator = self.generator
        times = sample_times(self.duration, self.dt)
        recorder = Recorder(times, generator, self.task, self.platform)
        constraints = generator.step_constraints if generator.limits else None
        warm_up(  # load the compiled kernels (mmplan.kernels) before the clock starts
            generator,
            self.q0,
            self.q_dot0,
            self.dt,
            method=self.integrator,
            max_speed=self.max_speed,
            rtol=self.rtol,
            atol=self.atol,
            surface=self._surface(),
            constraints=constraints,
        )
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
            constraints=constraints,
            projection=recorder.projection,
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


__all__ = ["CapacityWarning", "GeometryWarning", "LimitsWarning", "Planner", "VibrationReduction"]
