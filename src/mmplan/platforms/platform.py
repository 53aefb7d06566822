"""Platform-constraint plugin interface: Pfaffian rows ``A(q)`` and their drift ``A' q'``.

A plugin is one file in :mod:`mmplan.platforms` holding three things, registered by one
line in :data:`mmplan.platforms.PLATFORMS`:

* a :class:`PlatformConstraint` subclass (the rows, their drift, the wheel contacts),
* its task-file schema, a :class:`PlatformSection` with ``type: Literal["<name>"]``
  (the class attribute :attr:`PlatformConstraint.Config`; ``platform`` of a task file is
  the union of the registered schemas),
* :meth:`PlatformConstraint.from_config`, which reads the wheels off the URDF (detection,
  radius, positions) and builds the plugin.
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Iterable, Sequence
from typing import Any, ClassVar, NamedTuple

import numpy as np
from pydantic import Field

from ..exceptions import MmplanError, PlatformError
from ..model import RobotModel
from ..schema import Section
from .steering import SteeringGeometry

#: Task-file keys of the platform section's wheels and wheel radius (errors carry them).
WHEELS_KEY = "platform.wheels"
RADIUS_KEY = "platform.wheel_radius"

#: Largest contact-point slip [m/s per unit |q'|] a plugin's rows may leave on the URDF's
#: wheels (checked when a plugin is built from a task file).
ROLLING_TOLERANCE = 1e-6


def check_wheel_joints(model: RobotModel, wheels: Iterable[str]) -> None:
    """Every name in ``wheels`` is a continuous joint of ``model``: JointNotFound for an
    unknown name, PlatformError for another joint type."""
    for name in wheels:
        model.index(name)
        if name not in model.continuous:
            raise PlatformError(
                f"wheel joint '{name}' is not a continuous joint in {model.source_label}",
                key=WHEELS_KEY,
            )


class PlatformSection(Section):
    """What every ``platform`` section declares (each plugin's ``Config`` extends it):
    the planar coordinates ``x, y, theta`` of the platform pose and the wheel joints
    (None: detected in the URDF). The rest of mmplan reads only these."""

    trailing_fields = ("x", "y", "theta", "wheels")

    type: str = ""  # each plugin's own: type: Literal["<type_name>"] = "<type_name>"
    x: str = "x_c"
    y: str = "y_c"
    theta: str = "theta"
    wheels: tuple[str, ...] | None = Field(None, description="wheel joints; None: detected")

    def key_of(self, exc: MmplanError) -> str:
        """The task-file key of an error raised while building from this section: its own
        ``key``, else the field whose value is the joint at fault (``exc.name``), else
        ``platform``."""
        if exc.key is not None:
            return exc.key
        name = getattr(exc, "name", None)
        if name is not None:
            fields: dict[str, Any] = self.model_dump()
            for field in ("x", "y", "theta", "wheels", *fields):
                value = fields.get(field)
                if value == name or isinstance(value, (list, tuple)) and name in value:
                    return f"platform.{field}"
        return "platform"


class WheelContact(NamedTuple):
    """A wheel's ground contact, as the URDF places it, and what the rows constrain there.

    The contact point is the lowest point of the wheel: its centre minus ``radius`` along
    the world's z. It is a point of the body of joint ``body`` (the wheel joint for a
    wheel that spins, the steering joint for a wheel fixed to a steering link). The rows
    make the velocity of that point zero along ``directions``, unit vectors fixed in the
    frame of joint ``frame`` (rollers absorb motion along the others).

    Attributes:
        body: Joint whose body carries the wheel (Pinocchio joint name).
        centre: Wheel centre in that joint's frame, (3,) [m].
        radius: Wheel radius [m].
        frame: Joint in whose frame ``directions`` are fixed.
        directions: Constrained directions, (d, 3), d = 3 for a wheel that neither rolls
            nor slides (a conventional wheel), 1 for a mecanum wheel or a passive wheel.
    """

    body: str
    centre: np.ndarray
    radius: float
    frame: str
    directions: np.ndarray


class PlatformConstraint(abc.ABC):
    """Rolling constraints of a wheeled platform in Pfaffian form, ``A(q) q' = 0``.

    A plugin knows which generalised coordinates belong to the platform
    (:attr:`platform_indices`, the ``q_p`` of METHOD.md); the arm coordinates are the rest.
    Rows are expressed in the robot model's velocity coordinates (``nv`` columns), so
    ``A(q) = [A~(q_p) 0]`` up to a column permutation.
    """

    #: ``platform.type`` of the plugin in task files.
    type_name: ClassVar[str]
    #: Task-file schema of the ``platform`` section.
    Config: ClassVar[type[PlatformSection]]
    #: Campion's class (degree of mobility, degree of steerability).
    campion_class: ClassVar[tuple[int, int]]

    #: Indices of the platform coordinates ``q_p`` in ``q``, shape (p,).
    platform_indices: np.ndarray
    #: Indices of the wheel coordinates in ``q``, shape (w,).
    wheel_indices: np.ndarray

    @classmethod
    def from_config(
        cls, model: RobotModel, cfg: PlatformSection
    ) -> tuple[PlatformConstraint, list[str]]:
        """Build from a validated ``platform`` section and the robot's URDF; returns the
        plugin and notes (numbers that disagree with the URDF). Raises MmplanError
        subclasses naming the joint or number at fault."""
        raise NotImplementedError(f"platform type {cls.type_name!r} has no from_config")

    @property
    @abc.abstractmethod
    def num_constraints(self) -> int:
        """Number of Pfaffian rows ``k``."""

    @abc.abstractmethod
    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """Pfaffian matrix ``A(q)``, shape (k, nv)."""

    @abc.abstractmethod
    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Drift ``A'(q, q') q'`` = ``(d/dt A(q)) q'``, shape (k,)."""

    def kernel_form(self) -> tuple | None:
        """What the compiled evaluation (:mod:`mmplan.generators.compiled`) needs to
        form :meth:`compute_matrix` and :meth:`compute_drift` itself:
        ``(code, columns, constants, rows)``, the platform code of
        :mod:`mmplan.kernels.generators` (``PLATFORM_*``), its three column indices, its
        constants (floats) and the constant rows (k, nv). None (the default): no
        compiled form, the generator calls the two methods."""
        return None

    def compute_residual(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """Constraint velocity ``A(q) q'``, shape (k,) (0 when the wheels roll)."""
        return self.compute_matrix(q) @ q_dot

    def wheel_contacts(self) -> list[WheelContact]:
        """Every ground contact the rows constrain (for checks against the URDF's own
        kinematics, :func:`mmplan.platforms.contacts.contact_slip`)."""
        raise NotImplementedError(f"platform type {self.type_name!r} lists no wheel contacts")

    @property
    def planar_indices(self) -> np.ndarray:
        """Indices in ``q`` of the platform pose ``x_c, y_c, theta``, shape (3,): by
        default the first three of :attr:`platform_indices`."""
        return self.platform_indices[:3]

    def coordinate_ranges(self) -> dict[str, tuple[float, float]]:
        """Position ranges the platform sets on its coordinates [rad or m], by coordinate
        name, in place of the URDF's (a car's steering range); default none."""
        return {}

    def steering_geometry(self) -> SteeringGeometry | None:
        """The steering coordinates and the geometry that turns a path curvature into
        their angles (:class:`~mmplan.platforms.steering.SteeringGeometry`); None for a
        platform that does not steer (the default)."""
        return None

    def range_violation(self, q: np.ndarray) -> str | None:
        """A message when ``q`` leaves a platform coordinate's range (a steering angle
        past its stop), else None. The planner stops a run there; default: no ranges."""
        return None

    def describe(self) -> dict[str, float | str | list]:
        """Numbers the plugin was built with, for ``mmplan info`` (SI units)."""
        return {}


def compiled_rows_match(
    platform: PlatformConstraint,
    rows: Callable[..., None],
    columns: Sequence[int],
    constants: np.ndarray,
    steered: Sequence[int],
) -> bool:
    """Whether the compiled rows ``rows(q, q', *columns, constants, A0, A, A' q')`` (a
    kernel of :mod:`mmplan.kernels.steering`) give ``platform``'s
    :meth:`~PlatformConstraint.compute_matrix` and
    :meth:`~PlatformConstraint.compute_drift` to the bit at 16 states, the ``steered``
    coordinates within the platform's steering range: numba and numpy reach BLAS
    through different libraries, which could sum otherwise on some machine. ``A0``: the
    rows' constant part, ``platform._matrix``."""
    rng = np.random.default_rng(0)
    lo, hi = platform.steering_range  # type: ignore[attr-defined]
    nv, k = platform.nv, platform.num_constraints  # type: ignore[attr-defined]
    A, drift = np.empty((k, nv)), np.empty(k)
    for _ in range(16):
        q, q_dot = rng.uniform(-4.0, 4.0, nv), rng.uniform(-2.0, 2.0, nv)
        for j in steered:
            q[j] = rng.uniform(lo, hi)
        rows(q, q_dot, *columns, constants, platform._matrix, A, drift)  # type: ignore[attr-defined]
        if not (
            np.array_equal(A, platform.compute_matrix(q))
            and np.array_equal(drift, platform.compute_drift(q, q_dot))
        ):
            return False
    return True
