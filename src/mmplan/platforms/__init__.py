"""Platform-constraint plugins (Pfaffian matrices), one file each, registered below."""

from __future__ import annotations

from ..exceptions import MmplanError
from ..model import RobotModel
from .car_like import CarLike
from .differential_drive import DifferentialDrive, DifferentialDriveGeometry
from .omnidirectional import Omnidirectional
from .platform import PlatformConstraint, PlatformSection, WheelContact

#: Plugins by the ``platform.type`` name used in task files (a new plugin: its file and
#: one line here; the task-file schema, ``mmplan info`` and the tests follow).
PLATFORMS: dict[str, type[PlatformConstraint]] = {
    plugin.type_name: plugin for plugin in (DifferentialDrive, Omnidirectional, CarLike)
}


def build_platform(model: RobotModel, cfg: PlatformSection) -> tuple[PlatformConstraint, list[str]]:
    """The plugin of ``platform.type`` built from its section (the plugin reads its wheels
    off the URDF and checks its rows against the URDF's kinematics); returns it and its
    notes (numbers that disagree with the URDF). An error carries its task-file key
    (:meth:`PlatformSection.key_of`)."""
    try:
        return PLATFORMS[cfg.type].from_config(model, cfg)
    except MmplanError as exc:
        exc.key = cfg.key_of(exc)
        raise


__all__ = [
    "PLATFORMS",
    "CarLike",
    "DifferentialDrive",
    "DifferentialDriveGeometry",
    "Omnidirectional",
    "PlatformConstraint",
    "PlatformSection",
    "WheelContact",
    "build_platform",
]
