"""Robot descriptions: wheeled bases, arms mounted on them or on a base URDF, whole mobile
manipulators from URDF, and the example-robot-data catalogue."""

from typing import TYPE_CHECKING, Any

from ..exceptions import MountError, WheeledBaseError
from ..lazy_names import lazy_attribute

#: Former name of :class:`~mmplan.exceptions.WheeledBaseError`.
BaseError = WheeledBaseError

if TYPE_CHECKING:
    from .base import BASE_JOINTS, MOUNT_JOINT, BaseDescription, WheeledBase
    from .library import ARMS, MOBILE_MANIPULATORS, ArmSpec, arm_spec, package_dirs, robots_dir
    from .locks import lock_joints
    from .mount import MountPose, mount_arm
    from .urdf_base import mount_on_urdf

#: Module of each public name, imported on first use (PEP 562): ``base`` and ``mount``
#: import yourdfpy (and trimesh), which a robot given as a plain URDF never needs.
_LAZY = {
    **dict.fromkeys(("BASE_JOINTS", "MOUNT_JOINT", "BaseDescription", "WheeledBase"), "base"),
    **dict.fromkeys(
        ("ARMS", "MOBILE_MANIPULATORS", "ArmSpec", "arm_spec", "package_dirs", "robots_dir"),
        "library",
    ),
    **dict.fromkeys(("MountPose", "mount_arm"), "mount"),
    "lock_joints": "locks",
    "mount_on_urdf": "urdf_base",
}


def __getattr__(name: str) -> Any:
    return lazy_attribute(globals(), _LAZY, name)


__all__ = [
    "ARMS",
    "BASE_JOINTS",
    "MOBILE_MANIPULATORS",
    "MOUNT_JOINT",
    "ArmSpec",
    "BaseDescription",
    "BaseError",
    "MountError",
    "MountPose",
    "WheeledBase",
    "WheeledBaseError",
    "arm_spec",
    "lock_joints",
    "mount_arm",
    "mount_on_urdf",
    "package_dirs",
    "robots_dir",
]
