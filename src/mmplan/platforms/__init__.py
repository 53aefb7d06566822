"""Platform-constraint plugins (Pfaffian matrices), one file each, registered below."""

from .car_like import CarLike
from .differential_drive import DifferentialDrive, DifferentialDriveGeometry
from .omnidirectional import Omnidirectional
from .platform import PlatformConstraint, WheelContact

#: Plugins by the ``platform.type`` name used in task files (a new plugin: its file and
#: one line here; the task-file schema, ``mmplan info`` and the tests follow).
PLATFORMS: dict[str, type[PlatformConstraint]] = {
    plugin.type_name: plugin for plugin in (DifferentialDrive, Omnidirectional, CarLike)
}

__all__ = [
    "PLATFORMS",
    "CarLike",
    "DifferentialDrive",
    "DifferentialDriveGeometry",
    "Omnidirectional",
    "PlatformConstraint",
    "WheelContact",
]
