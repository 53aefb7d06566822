"""Task-file sections of the robot: ``robot`` as a URDF, as an arm on mmplan's own
differential-drive base, or as an arm on the user's base URDF (built by
:mod:`mmplan.robots.loading`). Paths are relative to the task file."""

from __future__ import annotations

from pydantic import Field

from ..collision.config import RobotSrdf
from ..schema import NonNegativeReal, PositiveReal, Real, Section


class RobotConfig(RobotSrdf):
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


class UrdfBaseConfig(Section):
    """``robot.base`` as the user's base URDF: the arm hangs from link ``link`` (default
    the base's root link); the base's wheels are detected and the planar root added
    (:func:`mmplan.robots.mount_on_urdf`)."""

    urdf: str = Field(description="base URDF path, relative to the task file")
    link: str | None = Field(None, description="base link the arm hangs from; None: the root")


class MountConfig(Section):
    """``robot.mount``: pose of the arm's root link in ``base_link`` [m, rad]."""

    xyz: tuple[Real, Real, Real]
    rpy: tuple[Real, Real, Real] = (0.0, 0.0, 0.0)


class MountedRobotConfig(RobotSrdf):
    """``robot`` as an arm mounted on a base (:func:`mmplan.robots.mount_arm` for mmplan's
    differential-drive base, :func:`mmplan.robots.mount_on_urdf` for ``base: {urdf,
    link}``); ``arm`` is a URDF path or a catalogue name (panda, ur5, z1, xarm7).
    ``locked_joints`` None: the catalogue's gripper posture. ``package_dirs``: folders
    that ``package://NAME/...`` mesh names resolve against (besides a folder ``NAME``
    beside or above each source URDF); ``prefix``: prefix of the arm's link and joint
    names that a base URDF already uses (None: such a clash is an error)."""

    base: BaseConfig | UrdfBaseConfig = Field(default_factory=BaseConfig)
    arm: str
    mount: MountConfig | None = None
    locked_joints: dict[str, Real] | None = None
    prefix: str | None = Field(None, description="prefix of clashing arm names (base URDF)")
    package_dirs: tuple[str, ...] = Field(
        (), description="folders for package:// mesh names, relative to the task file"
    )
