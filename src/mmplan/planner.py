"""Build a planner from a task file and run it: the whole pipeline of ``mmplan run``."""

from __future__ import annotations

import os
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .config import LoadedTaskFile, load_task_file
from .exceptions import ConfigError, FrameNotFound, MmplanError
from .generators import GENERATORS, Gains, Generator, VibrationReduction
from .generators.generator import complement
from .integrators import integrate, sample_times
from .limits import JointLimits, limits_from_config
from .model import RobotModel
from .platforms import PLATFORMS, PlatformConstraint
from .recorder import ProgressCallback, Recorder
from .references import PoseReference, Reference
from .references.factory import build_reference as _build_reference
from .result import Result
from .robots.loading import load_robot, robot_error_key
from .tasks import PoseTask, PositionTask, Task
from .tasks.capacity import TaskCapacity, check_task_capacity

#: Largest sampled trajectory a run may hold in memory [bytes].
MAX_RESULT_BYTES = 4 * 2**30

#: Most samples a run may hold: its trajectory.csv (about 0.5 kB a sample for the paper
#: robot), figures and animation stay within a few GiB of memory and disk.
MAX_SAMPLES = 2_000_000


class GeometryWarning(UserWarning):
    """A platform number that disagrees with the URDF's wheel geometry."""


class CapacityWarning(GeometryWarning):
    """The arm alone cannot hold the task (:class:`~mmplan.tasks.capacity.TaskCapacity`):
    the platform keeps moving. A GeometryWarning, so that the commands print it too."""


class LimitsWarning(GeometryWarning):
    """An initial state that starts over a joint limit (the CLI prints it like a
    geometry warning)."""


@dataclass
class Planner:
    """Everything a run needs, built once: model, platform, task, generator, initial state."""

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
    warnings: tuple[str, ...] = ()
    capacity: TaskCapacity | None = None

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
            raise ConfigError(str(exc), path, robot_error_key(cfg.robot, exc)) from None

    @classmethod
    def from_task_file(cls, loaded: LoadedTaskFile, model: RobotModel | None = None) -> Planner:
        """Build from a validated task file; semantic errors (unknown joint or frame, a
        URDF that does not load) are ConfigErrors naming the file and key. ``model``: the
        file's robot model (:meth:`load_model`), already loaded (a sweep worker reuses
        one across runs); None loads it."""
        cfg, path = loaded.config, str(loaded.path) if loaded.path else None
        if model is None:
            model = cls.load_model(loaded)

        def keyed(key: str, build):
            try:
                return build()
            except MmplanError as exc:
                raise ConfigError(str(exc), path, _refine_key(key, exc, cfg)) from None

        platform, notes = keyed("platform", lambda: build_platform(model, cfg.platform))
        for note in notes:
            warnings.warn(f"{path}: {note}", GeometryWarning, stacklevel=2)
        reference = keyed("reference", lambda: build_reference(cfg.reference))
        task = keyed("task", lambda: build_task(model, cfg.task, reference))
        arm = None
        if cfg.arm_joints is not None:
            arm = keyed("arm_joints", lambda: model.indices(cfg.arm_joints))
            overlap = set(arm.tolist()) & set(platform.platform_indices.tolist())
            if overlap:
                raise ConfigError(
                    f"arm joints {[model.coordinate_names[i] for i in sorted(overlap)]} are "
                    "platform coordinates",
                    path,
                    "arm_joints",
                )
        gen_cfg = cfg.generator
        gains = Gains(
            Ll=_gain(gen_cfg.gains.Ll), Lv=_gain(gen_cfg.gains.Lv), Lc=_gain(gen_cfg.gains.Lc)
        )
        kwargs: dict = {"gamma": gen_cfg.gamma} if gen_cfg.type == "eq20" else {}
        root = (cfg.platform.x, cfg.platform.y, cfg.platform.theta)
        steering = getattr(platform, "steering_range", None)  # car_like: its own range
        ranges = {platform.steering: steering} if steering is not None else None
        limits = limits_from_config(model, cfg, path=path, free=root, ranges=ranges)
        kwargs.update(
            limits=limits, limits_dt=cfg.simulation.dt, slack_weight=cfg.limits.slack_weight
        )
        served = arm if arm is not None else complement(model.nv, platform.platform_indices)
        capacity = keyed(
            "task",
            lambda: check_task_capacity(
                model,
                task,
                served,
                platform.num_constraints,
                constraint_matrix=platform.compute_matrix,
            ),
        )
        if not capacity.arm_holds_task:
            notes.append(capacity.note(task))
            warnings.warn(f"{path}: {notes[-1]}", CapacityWarning, stacklevel=2)
        generator = keyed(
            "generator",
            lambda: GENERATORS[gen_cfg.type](
                model,
                task,
                platform,
                gains=gains,
                damping=gen_cfg.damping,
                arm_indices=arm,
                **kwargs,
            ),
        )
        q0 = np.zeros(model.nv)
        q_dot0 = np.zeros(model.nv)
        for field, target in (("q", q0), ("q_dot", q_dot0)):
            for name, value in getattr(cfg.initial_state, field).items():
                index = keyed(f"initial_state.{field}.{name}", lambda name=name: model.index(name))
                target[index] = value
        outside = platform.range_violation(q0)
        if outside is not None:
            raise ConfigError(f"initial state: {outside}", path, "initial_state.q")
        limit_notes = check_initial_state(generator.joint_limits, q0, q_dot0, path)
        for note in limit_notes:
            warnings.warn(f"{path}: {note}", LimitsWarning, stacklevel=2)
        notes = list(notes) + limit_notes
        sim = cfg.simulation
        if sim.dt > sim.duration:
            raise ConfigError(
                f"dt = {sim.dt} exceeds duration = {sim.duration}", path, "simulation.dt"
            )
        steps = sim.duration / sim.dt  # a float: inf for dt = 1e-300 and duration = 1e300
        stored = (steps + 1) * (3 * model.nv + 3 * task.dim + 3) * 8  # bytes of the Result
        if stored > MAX_RESULT_BYTES or steps + 1 > MAX_SAMPLES:
            raise ConfigError(
                f"duration / dt = {steps:.3g} steps would need {stored / 2**30:.3g} GiB "
                f"of samples (at most {MAX_SAMPLES:.3g} samples and "
                f"{MAX_RESULT_BYTES / 2**30:.0f} GiB): use a larger dt or a shorter duration",
                path,
                "simulation.dt",
            )
        return cls(
            model,
            platform,
            task,
            generator,
            q0,
            q_dot0,
            sim.duration,
            sim.dt,
            sim.integrator,
            sim.max_speed,
            sim.rtol,
            sim.atol,
            tuple(notes),
            capacity,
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


def check_initial_state(
    limits: JointLimits | None, q0: np.ndarray, q_dot0: np.ndarray, path: str | None
) -> list[str]:
    """Reject an initial ``q`` outside a position range (ConfigError naming the joint,
    its value and range); return warnings for initial rates over their limits."""
    if limits is None:
        return []
    for name, value, lower, upper in limits.position_violation(q0):
        raise ConfigError(
            f"initial {name} = {value:g} is outside its position range [{lower:g}, {upper:g}]"
            + (
                f" (URDF range shrunk by limits.margin = {limits.margin:g})"
                if limits.margin
                else ""
            ),
            path,
            f"initial_state.q.{name}",
        )
    notes = []
    for i in np.flatnonzero(np.abs(q_dot0) > limits.velocity):
        notes.append(
            f"initial_state.q_dot.{limits.names[i]} = {q_dot0[i]:g} exceeds its velocity "
            f"limit {limits.velocity[i]:g}: the bounds brake it as fast as a_max allows"
        )
    return notes


def _refine_key(key: str, exc: MmplanError, cfg) -> str:
    """The most precise key for an error raised while building section ``key``: the
    frame of a task, the wheels or planar joints of a platform."""
    if key == "task" and isinstance(exc, FrameNotFound):
        return "task.frame"
    if key == "task" and "task components must be" in str(exc):
        return "task.components"
    if key == "task" and str(exc).startswith("reference has dimension"):
        return "reference"
    if key == "generator" and str(exc).startswith("gain "):
        return f"generator.gains.{str(exc).split()[1]}"
    if key == "platform" and str(exc).startswith("wheel_radius "):
        return "platform.wheel_radius"
    if key == "platform":
        name = getattr(exc, "name", None)
        fields = cfg.platform.model_dump()
        for field in ("x", "y", "theta"):
            if name is not None and name == fields.get(field):
                return f"platform.{field}"
        wheels = fields.get("wheels") or ()
        if (name is not None and name in wheels) or "wheel joint" in str(exc):
            return "platform.wheels"
        for field, value in fields.items():  # another joint-naming key of the plugin
            if name is not None and (
                value == name or isinstance(value, (list, tuple)) and name in value
            ):
                return f"platform.{field}"
    return key


def _planar_root_wheels(cfg) -> tuple[str, str] | None:
    """``platform.wheels`` (right, left) of a differential drive, for ``planar_root``
    (which adds the planar joints of a two-wheeled base); None for other platforms."""
    wheels = getattr(cfg.platform, "wheels", None)
    return (wheels[0], wheels[1]) if wheels is not None and len(wheels) == 2 else None


def _gain(value):
    return list(value) if isinstance(value, (list, tuple)) else float(value)


def build_platform(model: RobotModel, cfg) -> tuple[PlatformConstraint, list[str]]:
    """The plugin of ``platform.type`` (:data:`mmplan.platforms.PLATFORMS`) built from
    its section: the plugin reads its wheels off the URDF and checks its rows against
    the URDF's kinematics; returns it and its notes (numbers that disagree with the URDF)."""
    return PLATFORMS[cfg.type].from_config(model, cfg)


def build_reference(cfg) -> Reference:
    """Reference of a ``reference`` section (see :mod:`mmplan.references.factory`)."""
    return _build_reference(cfg)


def build_task(model: RobotModel, cfg, reference: Reference) -> Task:
    """Position task (planar or 3-D) or 6-D pose task of a ``task`` section."""
    if cfg.type == "pose":
        return PoseTask(model, cfg.frame, reference)
    if isinstance(reference, PoseReference):
        raise MmplanError(f"reference of type pose needs task type pose, got {cfg.type}")
    return PositionTask(model, cfg.frame, reference, cfg.components)


__all__ = ["CapacityWarning", "GeometryWarning", "LimitsWarning", "Planner", "VibrationReduction"]
