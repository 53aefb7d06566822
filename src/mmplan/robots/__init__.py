"""Robot descriptions: a differential-drive base, arms mounted on it, whole mobile
manipulators from URDF, and the example-robot-data catalogue."""

from .base import BASE_JOINTS, BaseDescription, BaseError
from .library import ARMS, MOBILE_MANIPULATORS, ArmSpec, arm_spec, package_dirs, robots_dir
from .mount import MOUNT_JOINT, MountError, MountPose, lock_joints, mount_arm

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
