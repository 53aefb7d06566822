"""Robot descriptions: a differential-drive base, arms mounted on it, whole mobile
manipulators from URDF, and the example-robot-data catalogue."""

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .base import BASE_JOINTS, BaseDescription, BaseError
    from .library import ARMS, MOBILE_MANIPULATORS, ArmSpec, arm_spec, package_dirs, robots_dir
    from .mount import MOUNT_JOINT, MountError, MountPose, lock_joints, mount_arm

#: Module of each public name, imported on first use (PEP 562): ``base`` and ``mount``
#: import yourdfpy (and trimesh), which a robot given as a plain URDF never needs.
_LAZY = {
    **dict.fromkeys(("BASE_JOINTS", "BaseDescription", "BaseError"), "base"),
    **dict.fromkeys(
        ("ARMS", "MOBILE_MANIPULATORS", "ArmSpec", "arm_spec", "package_dirs", "robots_dir"),
        "library",
    ),
    **dict.fromkeys(
        ("MOUNT_JOINT", "MountError", "MountPose", "lock_joints", "mount_arm"), "mount"
    ),
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
    "arm_spec",
    "lock_joints",
    "mount_arm",
    "package_dirs",
    "robots_dir",
]
