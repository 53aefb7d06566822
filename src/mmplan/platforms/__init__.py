"""Platform-constraint plugins (Pfaffian matrices)."""

from .differential_drive import DifferentialDrive, DifferentialDriveGeometry
from .platform import PlatformConstraint

#: Plugins by the ``platform.type`` name used in task files.
PLATFORMS: dict[str, type[PlatformConstraint]] = {"differential_drive": DifferentialDrive}

__all__ = ["PLATFORMS", "DifferentialDrive", "DifferentialDriveGeometry", "PlatformConstraint"]
