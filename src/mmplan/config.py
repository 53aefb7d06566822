"""Task files: the YAML schema, its validation and loading.

The schema is composed of the families' sections (each family's ``Config``: platforms,
tasks, references, generators, limits, collision) and the sections of the run itself (robot,
initial state, simulation, metrics, vibration). Every error names the file and the
dotted key (``generator.gains.Ll``); unknown keys are errors with the closest valid name
suggested (:mod:`mmplan.schema_errors`). Numbers may be written as arithmetic expressions
of ``pi`` (:func:`mmplan.schema.parse_real`). The YAML is read strictly
(:mod:`mmplan.task_yaml`). Relative paths are relative to the task file. Configuration
objects are immutable once validated.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, NamedTuple, TypeAlias

import pydantic
from pydantic import Field

from .collision.config import CollisionConfig, ObstacleConfig, parse_obstacles
from .exceptions import ConfigError
from .generators.config import GainsConfig, GeneratorConfig, default_generator
from .limits.config import JointLimitConfig, LimitsConfig
from .platforms import PLATFORMS, PlatformSection
from .references import REFERENCES
from .robots.config import MountedRobotConfig, RobotConfig
from .schema import (
    MAX_EXPRESSION_CHARS,
    ByRegistry,
    ByType,
    NonNegativeReal,
    PositiveReal,
    Real,
    Section,
    parse_real,
    registry_markers,
    tagged_union,
)
from .schema_errors import check_unknown_keys, validation_error
from .task_yaml import MAX_INT_DIGITS, MAX_YAML_DEPTH, StrictLoader, load_yaml, read_task_yaml
from .tasks import TASKS
from .yaml_text import dump_plain

#: ``platform``: a registered plugin's section, by ``type`` (default differential_drive).
PlatformConfig: TypeAlias = Annotated[
    Any, ByRegistry(PLATFORMS, default="differential_drive", what="platform plugin")
]
#: ``task``: a registered task's section, by ``type`` (default position).
TaskConfig: TypeAlias = Annotated[Any, ByRegistry(TASKS, default="position", what="task")]
#: ``reference``: a registered reference's section, by ``type`` (default circle).
ReferenceConfig: TypeAlias = Annotated[
    Any, ByRegistry(REFERENCES, default="circle", what="reference")
]


def default_platform() -> PlatformSection:
    """The ``platform`` of a task file without one: a differential drive, detected."""
    return PLATFORMS["differential_drive"].Config()


class InitialStateConfig(Section):
    """``initial_state``: coordinates and rates by coordinate name (others are 0)."""

    q: dict[str, Real] = {}
    q_dot: dict[str, Real] = {}


class SimulationConfig(Section):
    """``simulation``: duration, sampling and integrator."""

    duration: PositiveReal
    dt: PositiveReal = 0.01
    integrator: Literal["rk4", "sampled", "adaptive"] = "rk4"
    rtol: PositiveReal = 1e-8
    atol: PositiveReal = 1e-10
    max_speed: PositiveReal = Field(1e3, description="divergence bound on max |q'|")


class MetricsConfig(Section):
    """``metrics``: thresholds of the summary metrics."""

    tracking_threshold: PositiveReal = Field(1e-3, description="||e|| bound [m] of tracking")
    stopped_wheel_speed: PositiveReal = Field(0.1, description="platform stopped [rad/s]")


class FloorConfig(Section):
    """``vibration.floor``: the seeded random floor profile under each contact (ISO 8608
    shape ``G_d(n) = roughness (n / reference_wavenumber)^-waviness`` between the two
    wavelengths, scaled to an indoor floor; see :mod:`mmplan.vibration.floor`)."""

    enabled: bool = Field(True, description="excite the contacts with the floor profile")
    seed: int = Field(0, ge=0, description="random seed of the profiles")
    roughness: PositiveReal = Field(1e-6, description="G_d(n0) [m^3]")
    reference_wavenumber: PositiveReal = Field(0.1, description="n0 [cycles/m]")
    waviness: PositiveReal = Field(2.0, description="w, the spectrum's slope")
    wavelength_min: PositiveReal = Field(0.01, description="shortest wavelength [m]")
    wavelength_max: PositiveReal = Field(10.0, description="longest wavelength [m]")
    length: PositiveReal = Field(200.0, description="period of each profile [m]")


class MountComplianceConfig(Section):
    """``vibration.mount``: a compliant arm mount, torsional springs about the x and y
    axes of joint ``joint``'s origin (the arm's first joint or its fixed mount joint)."""

    joint: str = Field(description="joint whose origin becomes the compliant mount")
    stiffness: PositiveReal = Field(description="torsional stiffness [N m/rad]")
    damping: NonNegativeReal | None = Field(
        None, description="torsional damping [N m s/rad]; default from damping_ratio"
    )


class VibrationConfig(Section):
    """``vibration``: the compliant model of ``mmplan vibration`` (chassis heave, roll,
    pitch on spring-dampers at the contacts; see :mod:`mmplan.vibration`)."""

    coordinates: tuple[Literal["heave", "roll", "pitch"], ...] = Field(
        ("heave", "roll", "pitch"), min_length=1, description="compliant chassis coordinates"
    )
    contacts: tuple[str, ...] | None = Field(
        None, description="contact links; default the wheels' links and links named *caster*"
    )
    casters: tuple[tuple[Real, Real], ...] | None = Field(
        None, description="extra contact points (x, y) in the chassis frame [m]; default auto"
    )
    stiffness: PositiveReal | list[PositiveReal] | None = Field(
        None, description="per-contact stiffness [N/m]; default from frequency"
    )
    damping: NonNegativeReal | list[NonNegativeReal] | None = Field(
        None, description="per-contact damping [N s/m]; default from damping_ratio"
    )
    frequency: PositiveReal = Field(10.0, description="default heave frequency [Hz]")
    damping_ratio: NonNegativeReal = Field(0.1, description="default heave damping ratio")
    dt: PositiveReal = Field(1e-3, description="integration step [s]")
    inertial: bool = Field(True, description="excite through the mass-matrix coupling")
    floor: FloorConfig = Field(default_factory=FloorConfig)
    mount: MountComplianceConfig | None = Field(None, description="compliant arm mount")


class TaskFile(Section):
    """A whole task file: the families' sections and the run's own (module docstring)."""

    name: str | None = Field(
        None,
        pattern=r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$",
        description="run name, a plain file name (the default output folder is out/<name>)",
    )
    robot: RobotConfig | MountedRobotConfig
    platform: PlatformConfig = Field(default_factory=default_platform)
    arm_joints: tuple[str, ...] | None = Field(
        None, description="arm coordinates q_r; default every non-platform coordinate"
    )
    task: TaskConfig
    reference: ReferenceConfig
    generator: GeneratorConfig = Field(default_factory=default_generator)
    initial_state: InitialStateConfig = Field(default_factory=InitialStateConfig)
    simulation: SimulationConfig
    metrics: MetricsConfig = Field(default_factory=MetricsConfig)
    limits: LimitsConfig = Field(default_factory=LimitsConfig)
    vibration: VibrationConfig = Field(default_factory=VibrationConfig)
    collision: CollisionConfig = Field(default_factory=CollisionConfig)
    obstacles: tuple[ObstacleConfig, ...] = ()


class LoadedTaskFile(NamedTuple):
    """A validated task file and where it came from."""

    config: TaskFile
    path: Path | None

    def resolve(self, relative: str) -> Path:
        """A path of the task file, made absolute relative to the file's folder."""
        base = self.path.parent if self.path else Path.cwd()
        return (base / os.path.expanduser(relative)).resolve()


def load_task_file(path: str | os.PathLike[str]) -> LoadedTaskFile:
    """Read and validate a YAML task file; raises ConfigError naming file and key."""
    data = read_task_yaml(path)
    return LoadedTaskFile(validate_task_data(data, str(path)), Path(path).resolve())


def validate_task_data(
    data: Any,
    path: str | None = None,
    known: Mapping[str, Any] | None = None,
    name_unknown_keys: bool = True,
) -> TaskFile:
    """Validate a parsed task file (a mapping) against :class:`TaskFile`. ``known``:
    top-level sections of ``data`` already validated, by name (the validated section of
    the same data: a sweep point's sections it does not change), taken as they are; the
    others are checked and validated as usual (no section's validity depends on another).
    ``name_unknown_keys``: look for an unknown key first, to name it with the closest
    valid one (:func:`~mmplan.schema_errors.check_unknown_keys`); without it pydantic
    still refuses one (every section forbids extra keys), in its own words: a sweep's
    worker, validating a point its client checked, leaves the search out."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"expected a mapping of sections at the top level, got {type(data).__name__}", path
        )
    _rebuild_if_registered()
    new = data if not known else {k: v for k, v in data.items() if k not in known}
    if "obstacles" in new or not known:
        parse_obstacles(data.get("obstacles"), path)  # its errors name obstacles[i].field
    if name_unknown_keys:
        check_unknown_keys(new, TaskFile, path)
    if known:
        data = {k: known.get(k, v) for k, v in data.items()}
    try:
        return TaskFile.model_validate(data)
    except pydantic.ValidationError as exc:
        raise validation_error(exc, path) from None


def task_file_schema() -> dict[str, Any]:
    """The JSON schema of :class:`TaskFile` as the registries stand now (rebuilt first if
    a plugin joined or left one since it was built)."""
    _rebuild_if_registered()
    return TaskFile.model_json_schema()


_built_with: list[tuple[int, ...]] = []
_walked: list[tuple[list[ByRegistry], list[type[pydantic.BaseModel]]]] = []


def _rebuild_if_registered() -> None:
    """Rebuild the schema when a plugin joined a registry since it was built (a plugin
    registered after the first validation, as a test's throwaway plugin is), the nested
    sections holding a registry (``generator.objectives``) first."""
    if not _walked:
        _walked.append(registry_markers(TaskFile))
    signature = [marker.signature() for marker in _walked[0][0]]
    if _built_with and _built_with != signature:
        _walked[0] = registry_markers(TaskFile)  # new members may hold registries too
        for section in _walked[0][1]:
            section.model_rebuild(force=True)
        signature = [marker.signature() for marker in _walked[0][0]]
    _built_with[:] = signature


def resolved_data(loaded: LoadedTaskFile) -> dict[str, Any]:
    """The validated task file as plain data, every default filled and paths absolute."""
    data = loaded.config.model_dump(mode="json")
    robot = data["robot"]
    key = "urdf" if "urdf" in robot else "arm"  # a file, or a catalogue name kept as is
    if loaded.resolve(robot[key]).is_file() or key == "urdf" and robot[key].endswith(".urdf"):
        robot[key] = str(loaded.resolve(robot[key]))
    if key == "arm":
        if "urdf" in robot["base"]:
            robot["base"]["urdf"] = str(loaded.resolve(robot["base"]["urdf"]))
        robot["package_dirs"] = [str(loaded.resolve(d)) for d in robot["package_dirs"]]
    return data


def dump_resolved(loaded: LoadedTaskFile) -> str:
    """YAML of the validated task file with every default filled and paths absolute."""
    header = f"# resolved from {loaded.path}\n" if loaded.path else ""
    return header + dump_plain(resolved_data(loaded))


__all__ = [
    "MAX_EXPRESSION_CHARS",
    "MAX_INT_DIGITS",
    "MAX_YAML_DEPTH",
    "ByRegistry",
    "ByType",
    "GainsConfig",
    "JointLimitConfig",
    "LimitsConfig",
    "LoadedTaskFile",
    "MountedRobotConfig",
    "NonNegativeReal",
    "PositiveReal",
    "Real",
    "RobotConfig",
    "Section",
    "StrictLoader",
    "TaskFile",
    "dump_resolved",
    "resolved_data",
    "load_task_file",
    "load_yaml",
    "parse_real",
    "tagged_union",
    "validate_task_data",
]
