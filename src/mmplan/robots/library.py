"""Arms shipped by the ``example-robot-data`` wheel, located through its installed files.

example-robot-data (PyPI, cmeel build) ships data only: the robots lie under
``<site-packages>/cmeel.prefix/share/example-robot-data/robots/<name>_description/`` and
their meshes are named ``package://example-robot-data/robots/...``. Such a name resolves
against :func:`package_dirs` (``<dir>/example-robot-data/robots/...``), the convention of
Pinocchio's ``package_dirs`` and of mmplan's viewer.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path

from ..exceptions import RobotLoadError, did_you_mean

DISTRIBUTION = "example-robot-data"
PACKAGE_NAME = "example-robot-data"


@dataclass(frozen=True)
class ArmSpec:
    """One arm of the catalogue.

    Attributes:
        name: Catalogue name (``panda``, ``ur5``...).
        urdf: URDF path inside ``example-robot-data/robots/``.
        ee_frame: The tool frame used as end-effector by the shipped task files.
        locked: Gripper / finger joints locked by default and their posture [rad or m].
        description: One line for ``mmplan info``.
    """

    name: str
    urdf: str
    ee_frame: str
    locked: dict[str, float] = field(default_factory=dict)
    description: str = ""


#: Arms known by name in task files (``robot.arm: panda``) and on the command line.
ARMS: dict[str, ArmSpec] = {
    spec.name: spec
    for spec in (
        ArmSpec(
            "panda",
            "panda_description/urdf/panda.urdf",
            "panda_hand_tcp",
            {"panda_finger_joint1": 0.04, "panda_finger_joint2": 0.04},
            "Franka Emika Panda, 7 revolute joints, fingers locked open (0.04 m)",
        ),
        ArmSpec(
            "ur5",
            "ur_description/urdf/ur5_robot.urdf",
            "tool0",
            {},
            "Universal Robots UR5, 6 revolute joints",
        ),
        ArmSpec(
            "z1",
            "z1_description/urdf/z1.urdf",
            "gripperStator",
            {"jointGripper": 0.0},
            "Unitree Z1, 6 revolute joints, gripper locked closed (0 rad)",
        ),
        ArmSpec(
            "xarm7",
            "xarm_description/urdf/xarm7.urdf",
            "link_eef",
            {},
            "UFACTORY xArm7, 7 revolute joints",
        ),
    )
}

#: Whole mobile manipulators of example-robot-data (wheels are URDF joints).
MOBILE_MANIPULATORS: dict[str, str] = {
    "tiago": "tiago_description/robots/tiago_no_hand.urdf",
    "tiago_hand": "tiago_description/robots/tiago.urdf",
}


@functools.lru_cache(maxsize=1)
def robots_dir() -> Path:
    """``.../share/example-robot-data/robots`` of the installed distribution.

    Raises:
        RobotLoadError: example-robot-data is not installed or ships no robots folder.
    """
    import importlib.metadata  # ~10 ms (email, socket): only for a catalogue robot

    try:
        dist = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise RobotLoadError(
            f"the '{DISTRIBUTION}' package is not installed (pip install {DISTRIBUTION})"
        ) from None
    marker = f"share/{PACKAGE_NAME}/robots/"
    for file in dist.files or ():
        text = str(file).replace("\\", "/")
        at = text.find(marker)
        if at >= 0:
            root = Path(str(dist.locate_file(text[: at + len(marker)])))
            if root.is_dir():
                return root.resolve()
    raise RobotLoadError(f"the installed '{DISTRIBUTION}' has no {marker} folder")


def package_dirs() -> list[str]:
    """Folders against which ``package://example-robot-data/...`` names resolve, shape [1]."""
    return [str(robots_dir().parent.parent)]


def resolve_package_uri(uri: str, dirs: list[str] | None = None) -> Path | None:
    """File of a ``package://PKG/rest`` name: the first ``<dir>/PKG/rest`` that exists."""
    if not uri.startswith("package://"):
        return None
    rest = uri[len("package://") :]
    for d in dirs if dirs is not None else package_dirs():
        candidate = Path(d) / rest
        if candidate.exists():
            return candidate
    return None


def arm_spec(name: str) -> ArmSpec:
    """Catalogue entry ``name``; RobotLoadError lists the known arms."""
    try:
        return ARMS[name]
    except KeyError:
        raise RobotLoadError(
            f"unknown arm '{name}'{did_you_mean(name, ARMS)}; known arms: {', '.join(ARMS)} "
            "(or give a URDF path)"
        ) from None


def is_catalogue_name(arm: str) -> bool:
    """True when ``arm`` names a catalogue arm rather than a file (no suffix, no slash)."""
    return arm in ARMS or ("/" not in arm and "\\" not in arm and not arm.endswith(".urdf"))


def example_robot_urdf(relative: str) -> Path:
    """Absolute path of ``robots/<relative>`` inside example-robot-data; must exist."""
    path = robots_dir() / relative
    if not path.is_file():
        raise RobotLoadError(f"example-robot-data has no robots/{relative}")
    return path


def mobile_manipulator_urdf(name: str) -> Path:
    """URDF of a whole mobile manipulator of the catalogue (``tiago``)."""
    try:
        return example_robot_urdf(MOBILE_MANIPULATORS[name])
    except KeyError:
        raise RobotLoadError(
            f"unknown mobile manipulator '{name}'{did_you_mean(name, MOBILE_MANIPULATORS)}; "
            f"known: {', '.join(MOBILE_MANIPULATORS)}"
        ) from None


def catalogue_names() -> list[str]:
    """Every catalogue robot name: the arms, then the whole mobile manipulators."""
    return [*ARMS, *MOBILE_MANIPULATORS]


def catalogue_urdf(name: str) -> Path | None:
    """The URDF of catalogue robot ``name`` (an arm's own URDF or a whole mobile
    manipulator's), or None when ``name`` is not one."""
    if name in ARMS:
        return example_robot_urdf(arm_spec(name).urdf)
    if name in MOBILE_MANIPULATORS:
        return mobile_manipulator_urdf(name)
    return None
