"""Task files: the YAML schema, its validation and loading.

Every error names the file and the dotted key (``generator.gains.Ll``); unknown keys are
errors with the closest valid name suggested. Numbers may be written as arithmetic
expressions of ``pi`` (``pi/2``, ``-pi/4``, ``2*pi``). Relative paths are relative to the
task file. Configuration objects are immutable once validated.

The YAML is read strictly (:class:`StrictLoader`): a key given twice is an error naming
both lines, only plain mappings, lists and scalars (strings, numbers, booleans, null) are
accepted (no ``!!set``, ``!!binary``, dates or other tags), nesting deeper than
:data:`MAX_YAML_DEPTH` and integers longer than :data:`MAX_INT_DIGITS` digits are errors,
and an expression is at most :data:`MAX_EXPRESSION_CHARS` characters, so no input costs
unbounded time or memory.
"""

from __future__ import annotations

import ast
import math
import operator
import os
import types
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, Literal, TypeAlias, Union

import pydantic
import pydantic_core
import yaml
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from .exceptions import ConfigError, did_you_mean

_BINARY: dict[type[ast.operator], Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY: dict[type[ast.unaryop], Callable[[float], float]] = {
    ast.UAdd: operator.pos,
    ast.USub: operator.neg,
}
_NAMES = {"pi": math.pi, "tau": math.tau, "e": math.e}

#: Longest arithmetic expression accepted as a number [characters].
MAX_EXPRESSION_CHARS = 200

#: Deepest nesting of YAML mappings / lists accepted in a task file.
MAX_YAML_DEPTH = 32

#: Most digits of a YAML integer (a float carries 17 significant digits).
MAX_INT_DIGITS = 40


def parse_real(value: Any) -> Any:
    """Numbers pass through; strings such as ``"pi/2"`` are evaluated (arithmetic on
    numbers and ``pi``, ``tau``, ``e`` only). Anything else is left for pydantic to reject."""
    if isinstance(value, bool):
        raise ValueError("expected a number, got a boolean")
    if not isinstance(value, str):
        return value

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if (
            isinstance(node, ast.Constant)
            and isinstance(node.value, (int, float))
            and not isinstance(node.value, bool)  # "True" is not the number 1
        ):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _NAMES:
            return _NAMES[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](ev(node.operand))
        raise ValueError(f"not a number or an expression of pi: {value!r}")

    text = value.strip()
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ValueError(
            f"not a number or an expression of pi: {len(text)} characters "
            f"(at most {MAX_EXPRESSION_CHARS})"
        )
    try:
        result = ev(ast.parse(text, mode="eval"))
    except (SyntaxError, ZeroDivisionError, ValueError, RecursionError, MemoryError) as exc:
        raise ValueError(f"not a number or an expression of pi: {value!r}") from exc
    except OverflowError:
        raise ValueError(f"{value!r} overflows a float (> 1.8e308)") from None
    if not math.isfinite(result):
        raise ValueError(f"{value!r} is not finite")
    return result


Real = Annotated[float, BeforeValidator(parse_real), Field(allow_inf_nan=False)]
PositiveReal = Annotated[Real, Field(gt=0)]
NonNegativeReal = Annotated[Real, Field(ge=0)]
Gain = PositiveReal | list[PositiveReal]


class Section(BaseModel):
    """Base of every task-file section: unknown keys are errors, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)


class RobotConfig(Section):
    """``robot``: the robot description, a URDF file.

    ``planar_root: true`` marks a whole mobile manipulator (wheels are joints of the URDF,
    no planar coordinates): mmplan adds ``x_c, y_c, theta`` at its root
    (:func:`mmplan.robots.add_planar_root`). ``urdf`` may also name a catalogue robot of
    example-robot-data (``tiago``). ``locked_joints`` fixes joints at a posture [rad, m].
    """

    urdf: str = Field(
        description="URDF path, relative to the task file, a catalogue name, or the name "
        "of a packaged robot (unicycle_scara: robots/unicycle_scara.urdf shipped with mmplan)"
    )
    planar_root: bool = False
    locked_joints: dict[str, Real] = {}


class BaseConfig(Section):
    """``robot.base``: the differential-drive base an arm is mounted on [m, kg]."""

    wheel_radius: PositiveReal = 0.1
    half_axle: PositiveReal = 0.25
    wheel_width: PositiveReal = 0.04
    body_size: tuple[PositiveReal, PositiveReal, PositiveReal] = (0.6, 0.4, 0.2)
    body_offset: Real = 0.1
    body_elevation: NonNegativeReal = 0.05
    name: str = "diffdrive"


class MountConfig(Section):
    """``robot.mount``: pose of the arm's root link in ``base_link`` [m, rad]."""

    xyz: tuple[Real, Real, Real]
    rpy: tuple[Real, Real, Real] = (0.0, 0.0, 0.0)


class MountedRobotConfig(Section):
    """``robot`` as an arm mounted on a differential-drive base
    (:func:`mmplan.robots.mount_arm`); ``arm`` is a URDF path or a catalogue name
    (panda, ur5, z1, xarm7). ``locked_joints`` None: the catalogue's gripper posture."""

    base: BaseConfig = Field(default_factory=BaseConfig)
    arm: str
    mount: MountConfig | None = None
    locked_joints: dict[str, Real] | None = None


class PositionTaskConfig(Section):
    """``task`` of type ``position``: world coordinates of a frame's origin."""

    type: Literal["position"] = "position"
    frame: str
    components: tuple[Literal["x", "y", "z"], ...] = ("x", "y", "z")


class CircleConfig(Section):
    """``reference`` of type ``circle``."""

    type: Literal["circle"] = "circle"
    center: tuple[Real, ...]
    radius: PositiveReal
    angular_rate: Real = 1.0
    phase: Real = 0.0
    axes: tuple[tuple[Real, ...], tuple[Real, ...]] | None = None


# ------------------------------------------------- task types and references (issue 5)
Vector3 = tuple[Real, Real, Real]
Timing = Literal["quintic", "cubic"]


class PoseTaskConfig(Section):
    """``task`` of type ``pose``: a frame's position and orientation (6-D, log map)."""

    type: Literal["pose"] = "pose"
    frame: str


class LineConfig(Section):
    """``reference`` of type ``line``: ``start`` to ``end`` along a timing law."""

    type: Literal["line"] = "line"
    start: tuple[Real, ...]
    end: tuple[Real, ...]
    duration: PositiveReal
    start_time: NonNegativeReal = 0.0
    timing: Timing = "quintic"


class WaypointsConfig(Section):
    """``reference`` of type ``waypoints``: ``points[i]`` reached at ``times[i]`` [s]."""

    type: Literal["waypoints"] = "waypoints"
    points: tuple[tuple[Real, ...], ...]
    times: tuple[NonNegativeReal, ...]
    interpolation: Literal["spline", "segments"] = "spline"
    timing: Timing = "quintic"


class PointConfig(Section):
    """``reference`` of type ``point``: a fixed position."""

    type: Literal["point"] = "point"
    position: tuple[Real, ...]


class FixedOrientationConfig(Section):
    """Orientation reference of type ``fixed`` (roll, pitch, yaw about fixed x, y, z)."""

    type: Literal["fixed"] = "fixed"
    rpy: Vector3


class RotationConfig(Section):
    """Orientation reference of type ``rotation``: ``rpy`` turned about a world axis."""

    type: Literal["rotation"] = "rotation"
    rpy: Vector3 = (0.0, 0.0, 0.0)
    axis: Vector3
    angular_rate: Real


class SlerpConfig(Section):
    """Orientation reference of type ``slerp``: geodesic from ``start_rpy`` to ``end_rpy``."""

    type: Literal["slerp"] = "slerp"
    start_rpy: Vector3
    end_rpy: Vector3
    duration: PositiveReal
    start_time: NonNegativeReal = 0.0
    timing: Timing = "quintic"


def tagged_union(*members: type[Section], default: str | None = None) -> Any:
    """A union of sections chosen by their ``type`` value (``default`` when absent).

    Tags are written ``type[<value>]`` so that error locations drop them (see
    :func:`_is_union_tag`)."""
    names = [typing.get_args(m.model_fields["type"].annotation)[0] for m in members]

    def tag(value: Any) -> str | None:
        if isinstance(value, dict):
            kind = value.get("type", default)
        else:
            kind = getattr(value, "type", None)
        return f"type[{kind}]" if kind is not None else None

    tagged = tuple(
        Annotated[m, pydantic.Tag(f"type[{n}]")] for m, n in zip(members, names, strict=True)
    )
    return Annotated[
        Union[tagged],  # noqa: UP007
        pydantic.Discriminator(
            tag,
            custom_error_type="invalid_type",
            custom_error_message=f"unknown or missing type; valid types: {', '.join(names)}",
        ),
    ]


class ByType:
    """Marker of a union of sections chosen by their ``type`` value:
    ``Annotated[A | B, ByType(default="a")]`` validates as :func:`tagged_union` of the
    members (the static type stays the plain union, for type checkers)."""

    def __init__(self, default: str | None = None):
        self.default = default

    def __get_pydantic_core_schema__(
        self, source: Any, handler: pydantic.GetCoreSchemaHandler
    ) -> pydantic_core.CoreSchema:
        return handler.generate_schema(tagged_union(*typing.get_args(source), default=self.default))


PositionReferenceConfig: TypeAlias = Annotated[
    CircleConfig | LineConfig | WaypointsConfig | PointConfig, ByType(default="circle")
]
OrientationReferenceConfig: TypeAlias = Annotated[
    FixedOrientationConfig | RotationConfig | SlerpConfig, ByType()
]


class PoseReferenceConfig(Section):
    """``reference`` of type ``pose``: a position and an orientation reference."""

    type: Literal["pose"] = "pose"
    position: PositionReferenceConfig
    orientation: OrientationReferenceConfig


class FixedPoseConfig(Section):
    """``reference`` of type ``fixed_pose``: a constant position and orientation."""

    type: Literal["fixed_pose"] = "fixed_pose"
    xyz: Vector3
    rpy: Vector3 = (0.0, 0.0, 0.0)


ReferenceConfig: TypeAlias = Annotated[
    CircleConfig
    | LineConfig
    | WaypointsConfig
    | PointConfig
    | PoseReferenceConfig
    | FixedPoseConfig,
    ByType(default="circle"),
]
TaskConfig: TypeAlias = Annotated[PositionTaskConfig | PoseTaskConfig, ByType(default="position")]


class ByRegistry:
    """Marker of the ``platform`` union: the schemas (``Config``) of the plugins in
    :data:`mmplan.platforms.PLATFORMS`, chosen by ``type`` like :class:`ByType`. They are
    collected when :class:`TaskFile` is first validated (its schema build is deferred),
    since each plugin file defines its schema on :class:`Section` from this module."""

    def __init__(self, default: str):
        self.default = default

    @staticmethod
    def members() -> tuple[type[Section], ...]:
        from .platforms import PLATFORMS

        members = []
        for name, plugin in PLATFORMS.items():
            schema = plugin.Config
            if not (isinstance(schema, type) and issubclass(schema, Section)):
                raise TypeError(f"platform plugin {name!r}: Config must be a config.Section")
            members.append(schema)
        return tuple(members)

    def __get_pydantic_core_schema__(
        self, source: Any, handler: pydantic.GetCoreSchemaHandler
    ) -> pydantic_core.CoreSchema:
        return handler.generate_schema(tagged_union(*self.members(), default=self.default))


#: ``platform``: a registered plugin's section, by ``type`` (default differential_drive).
PlatformConfig: TypeAlias = Annotated[Any, ByRegistry(default="differential_drive")]


def default_platform() -> BaseModel:
    """The ``platform`` of a task file without one: a differential drive, detected."""
    from .platforms import PLATFORMS

    return PLATFORMS["differential_drive"].Config()


class GainsConfig(Section):
    """``generator.gains``: diagonal gains of the error dynamics (scalar or per row)."""

    Ll: Gain = 1.0
    Lv: Gain = 2.0
    Lc: Gain = 3.0


class GeneratorConfig(Section):
    """``generator``: Eq. (13) or Eq. (20) and their parameters."""

    type: Literal["eq13", "eq20"] = "eq20"
    gains: GainsConfig = Field(default_factory=GainsConfig)
    gamma: PositiveReal = 1.0
    damping: Annotated[NonNegativeReal, Field(le=1e6)] = 0.0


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


class JointLimitConfig(Section):
    """``limits.joints.<coordinate>``: overrides of one coordinate's limits (any subset)."""

    lower: Real | None = Field(None, description="lowest position [rad or m]")
    upper: Real | None = Field(None, description="highest position [rad or m]")
    velocity: PositiveReal | None = Field(None, description="|q'| limit [rad/s or m/s]")
    acceleration: PositiveReal | None = Field(None, description="|q''| limit [/s^2]")

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> JointLimitConfig:
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise ValueError(f"lower = {self.lower:g} exceeds upper = {self.upper:g}")
        return self


class LimitsConfig(Section):
    """``limits``: joint position / velocity / acceleration limits (mmplan.limits).

    Position and velocity limits come from the URDF; ``acceleration`` is the ``|q''|``
    limit of every coordinate that has a position or velocity limit (URDF has none);
    ``joints`` overrides any of them by coordinate name; ``margin`` shrinks every
    position range on both sides."""

    enabled: bool = True
    acceleration: PositiveReal = Field(10.0, description="default |q''| limit [/s^2]")
    margin: NonNegativeReal = Field(0.0, description="position margin [rad or m]")
    slack_weight: PositiveReal = Field(
        1e6, description="weight of the task slack when the bounds force relaxing the task"
    )
    joints: dict[str, JointLimitConfig] = {}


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
    """A whole task file."""

    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)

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
    generator: GeneratorConfig = Field(default_factory=GeneratorConfig)
    initial_state: InitialStateConfig = Field(default_factory=InitialStateConfig)
    simulation: SimulationConfig
    metrics: MetricsConfig = Field(default_factory=MetricsConfig)
    limits: LimitsConfig = Field(default_factory=LimitsConfig)
    vibration: VibrationConfig = Field(default_factory=VibrationConfig)


class LoadedTaskFile(typing.NamedTuple):
    """A validated task file and where it came from."""

    config: TaskFile
    path: Path | None

    def resolve(self, relative: str) -> Path:
        """A path of the task file, made absolute relative to the file's folder."""
        base = self.path.parent if self.path else Path.cwd()
        return (base / os.path.expanduser(relative)).resolve()


# ----------------------------------------------------------------------------- loading
class StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader made strict for task files: duplicate keys, tags other than
    plain mappings / lists / scalars, nesting deeper than :data:`MAX_YAML_DEPTH` and
    integers longer than :data:`MAX_INT_DIGITS` raise :class:`_YamlRefusal` (with the
    line), which :func:`load_task_file` turns into a ConfigError naming the file."""

    #: Tags a value may resolve to: plain scalars, lists and mappings.
    PLAIN_TAGS = frozenset(
        "tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")
    )

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                mark = self.peek_event().start_mark
                raise _YamlRefusal(f"nested deeper than {MAX_YAML_DEPTH} levels", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_object(self, node: Any, deep: bool = False) -> Any:
        if node.tag not in self.PLAIN_TAGS:
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            raise _YamlRefusal(
                f"{tag} value not accepted (only mappings, lists, strings, numbers, "
                "booleans and null; quote it to make it a string)",
                node.start_mark,
            )
        return super().construct_object(node, deep=deep)

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else id(key_node)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise _YamlRefusal(
                    f"duplicate key '{key}' at lines {seen[key]} and {line} (a second "
                    "entry would silently replace the first)",
                    None,
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: Any) -> Any:
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise _YamlRefusal(
                f"integer of {digits} digits (at most {MAX_INT_DIGITS})", node.start_mark
            )
        return super().construct_yaml_int(node)


StrictLoader.add_constructor("tag:yaml.org,2002:int", StrictLoader.construct_yaml_int)


class _YamlRefusal(Exception):
    """A YAML construct :class:`StrictLoader` refuses, with where it is."""

    def __init__(self, message: str, mark: Any):
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        super().__init__(f"{message}{where}")


def load_yaml(text: str) -> Any:
    """Parse task-file YAML with :class:`StrictLoader`; raises ``yaml.YAMLError`` or
    ``_YamlRefusal``."""
    loader = StrictLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def load_task_file(path: str | os.PathLike[str]) -> LoadedTaskFile:
    """Read and validate a YAML task file; raises ConfigError naming file and key."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError("is a folder, not a task file", str(path))
    if not path.is_file():
        raise ConfigError("task file does not exist", str(path))
    try:
        text = path.read_text()
        data = load_yaml(text)
    except _YamlRefusal as exc:
        raise ConfigError(str(exc), str(path)) from None
    except RecursionError:
        raise ConfigError(f"nested deeper than {MAX_YAML_DEPTH} levels", str(path)) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"malformed YAML{where}: {problem}", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read: {exc}", str(path)) from None
    return LoadedTaskFile(validate_task_data(data, str(path)), path.resolve())


def validate_task_data(data: Any, path: str | None = None) -> TaskFile:
    """Validate a parsed task file (a mapping) against :class:`TaskFile`."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"expected a mapping of sections at the top level, got {type(data).__name__}", path
        )
    check_unknown_keys(data, TaskFile, path)
    try:
        return TaskFile.model_validate(data)
    except pydantic.ValidationError as exc:
        error = _most_specific_error(exc)
        raise ConfigError(_format_error(exc, error), path, _error_key(error)) from None


def check_unknown_keys(
    data: Any, model: type[BaseModel], path: str | None, prefix: str = ""
) -> None:
    """Raise ConfigError for the first key of ``data`` that ``model`` does not define,
    suggesting the closest valid key; recurses into nested sections."""
    if not isinstance(data, dict):
        return
    fields = model.model_fields
    for key, value in data.items():
        dotted = f"{prefix}{key}"
        if key not in fields:
            hint = did_you_mean(str(key), fields)
            raise ConfigError(f"unknown key{hint}; valid keys: {', '.join(fields)}", path, dotted)
        members = _section_types(fields[key].annotation)
        for marker in fields[key].metadata:  # pydantic keeps Annotated markers here
            if isinstance(marker, ByRegistry):
                members = list(marker.members())
        for sub in _pick_members(value, members):
            check_unknown_keys(value, sub, path, dotted + ".")
        for sub in _mapping_values(fields[key].annotation):  # dict[str, Section]
            for name, item in value.items() if isinstance(value, dict) else ():
                check_unknown_keys(item, sub, path, f"{dotted}.{name}.")


def _pick_members(value: Any, members: list[type[BaseModel]]) -> list[type[BaseModel]]:
    """The union member that ``value`` is meant for: the one whose ``type`` matches (none
    when no member has that type: pydantic reports it), else the first member that knows
    every key, else the one that knows most keys (its unknown key is reported)."""
    if len(members) < 2 or not isinstance(value, dict):
        return members
    tags: dict[Any, type[BaseModel]] = {}
    for member in members:
        field = member.model_fields.get("type")
        if field is not None:
            for literal in typing.get_args(field.annotation):
                tags.setdefault(literal, member)
    if tags and "type" in value:
        return [tags[value["type"]]] if value["type"] in tags else []
    known = [(len(set(value) & set(m.model_fields)), -i, m) for i, m in enumerate(members)]
    full = [m for m in members if set(value) <= set(m.model_fields)]
    return full[:1] or [max(known, key=lambda x: x[:2])[2]]


def _mapping_values(annotation: Any) -> list[type[BaseModel]]:
    """Section classes of the values of a ``dict[str, Section]`` field."""
    if typing.get_origin(annotation) is dict:
        return _section_types(typing.get_args(annotation)[1])
    return []


def _section_types(annotation: Any) -> list[type[BaseModel]]:
    """Section classes a field annotation may hold (through Optional / Union)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    origin = typing.get_origin(annotation)
    if origin in (Union, types.UnionType):
        return [t for arg in typing.get_args(annotation) for t in _section_types(arg)]
    if origin is Annotated:
        return _section_types(typing.get_args(annotation)[0])
    return []


def _other_union_member(error: Any, chosen: Any) -> bool:
    """Whether ``error`` comes from another member of a union that ``chosen`` went into:
    those are alternatives the value did not mean, not further mistakes."""
    for a, b in zip(error["loc"], chosen["loc"], strict=False):
        if a != b:
            return _is_union_tag(a) and _is_union_tag(b)
    return False


def _error_key(error: Any) -> str:
    parts = [str(p) for p in error["loc"] if not _is_union_tag(p)]
    return ".".join(parts)


def _is_union_tag(part: Any) -> bool:
    # pydantic inserts the chosen union member into loc ("float", "list[...]", a section
    # class name such as "MountedRobotConfig", a tag "type[line]"); drop it.
    if isinstance(part, str) and part[:1].isupper() and part.endswith("Config"):
        return True
    return isinstance(part, str) and (
        "[" in part
        or part in {"float", "function-before[parse_real(), float]", "constrained-float"}
    )


def _most_specific_error(exc: pydantic.ValidationError) -> Any:
    """The deepest error (for a union, the member that got furthest into the value)."""
    errors = exc.errors()
    return max(errors, key=lambda e: len(e["loc"]))


def _format_error(exc: pydantic.ValidationError, error: Any) -> str:
    msg = error["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    got = error.get("input")
    if (
        error["type"] not in ("missing",)
        and not isinstance(got, (dict, list))
        and repr(got) not in msg
    ):
        shown = repr(got)
        msg += f" (got {shown if len(shown) <= 80 else shown[:60] + '...' + shown[-12:]})"
    elif error["type"] == "invalid_type" and isinstance(got, dict) and "type" in got:
        valid = msg.rsplit("valid types: ", 1)[-1]
        hint = did_you_mean(str(got["type"]), valid.split(", "))
        msg = f"unknown type {got['type']!r}{hint}; valid types: {valid}"
    other_keys = {_error_key(e) for e in exc.errors() if not _other_union_member(e, error)} - {
        _error_key(error)
    }
    if other_keys:
        msg += f" [also invalid: {', '.join(sorted(other_keys))}]"
    return msg


def dump_resolved(loaded: LoadedTaskFile) -> str:
    """YAML of the validated task file with every default filled and paths absolute."""
    data = loaded.config.model_dump(mode="json")
    robot = data["robot"]
    key = "urdf" if "urdf" in robot else "arm"  # a file, or a catalogue name kept as is
    if loaded.resolve(robot[key]).is_file() or key == "urdf" and robot[key].endswith(".urdf"):
        robot[key] = str(loaded.resolve(robot[key]))
    header = f"# resolved from {loaded.path}\n" if loaded.path else ""
    return header + yaml.safe_dump(data, sort_keys=False)
