"""Errors raised by mmplan; every one names the file, key, joint or frame at fault."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class MmplanError(Exception):
    """Base class of every error mmplan raises on purpose."""


class ConfigError(MmplanError):
    """A task file that cannot be used: malformed YAML, unknown key, wrong type or value.

    Attributes:
        path: The task file at fault (may be None for configs built in Python).
        key: Dotted key inside the file, e.g. ``generator.gains.Ll``.
    """

    def __init__(self, message: str, path: str | None = None, key: str | None = None):
        self.path = path
        self.key = key
        where = ""
        if path:
            where += f"{path}: "
        if key:
            where += f"key '{key}': "
        super().__init__(where + message)


class RobotLoadError(MmplanError):
    """A robot description (URDF) that does not exist or does not load."""


class JointNotFound(MmplanError):
    """A joint or coordinate name that the robot does not have."""

    def __init__(
        self, name: str, valid: Iterable[str], what: str = "joint", where: str | None = None
    ):
        self.name = name
        self.valid = list(valid)
        hint = did_you_mean(name, self.valid)
        of = f" of {where}" if where else ""
        super().__init__(
            f"unknown {what} '{name}'{of}{hint}; valid {what}s: {', '.join(self.valid)}"
        )


class FrameNotFound(MmplanError):
    """A frame name that the robot does not have."""

    def __init__(self, name: str, valid: Iterable[str]):
        self.name = name
        self.valid = list(valid)
        hint = did_you_mean(name, self.valid)
        super().__init__(f"unknown frame '{name}'{hint}; valid frames: {', '.join(self.valid)}")


class PlatformError(MmplanError):
    """A platform-constraint plugin that cannot be built for the given robot."""


class DimensionError(MmplanError):
    """An array of the wrong shape handed to a public function."""

    def __init__(self, name: str, expected: tuple[int, ...], got: tuple[int, ...]):
        super().__init__(f"{name}: expected shape {expected}, got {got}")


class SingularityError(MmplanError):
    """The extended Jacobian of Eq. (13) lost rank and no damping was configured."""


class OutputError(MmplanError):
    """An output file or folder that cannot be written; names the path."""


class RunFileError(MmplanError):
    """A saved run (``trajectory.csv``, ``summary.json``, its config) that cannot be used:
    missing, malformed, or written for another robot or task. Names the file at fault."""

    def __init__(self, path: object, message: str):
        self.path = str(path)
        super().__init__(f"{path}: {message}")


class ViewerError(MmplanError):
    """The viewer cannot build or show a scene; the message names the file, mesh or URL."""


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest valid name, or ``""``."""
    close = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


class ServerStopped(SystemExit):
    """The meshcat server mmplan started died while serving: ends mmplan with exit status
    1 (:data:`mmplan.exit_codes.EXIT_ERROR`: not an input error) after one line on stderr,
    from whichever command served (``run``, ``compare`` or ``view``)."""


class VibrationModelError(ConfigError):
    """A ``vibration`` section that cannot make a compliant model (names the key)."""


class MountJointError(MmplanError):
    """``vibration.mount.joint`` names no joint of the URDF."""


class SweepError(MmplanError):
    """A ``--set`` / ``--random`` / ``--seed`` that cannot define a sweep, or a point of
    it that is not a valid task file; the message names the key and value."""
