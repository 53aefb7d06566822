"""Errors raised by mmplan; every one names the file, key, joint or frame at fault."""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator
from contextlib import contextmanager


class MmplanError(Exception):
    """Base class of every error mmplan raises on purpose.

    Attributes:
        key: Dotted task-file key the error is about (``task.frame``), when known; an
            error raised while a family is built from its section carries it, so the
            planner reports it under that key (see :func:`at_key`).
    """

    key: str | None = None

    def __init__(self, *args: object, key: str | None = None):
        super().__init__(*args)
        if key is not None:
            self.key = key


class ConfigError(MmplanError):
    """A task file that cannot be used: malformed YAML, unknown key, wrong type or value.

    Attributes:
        path: The task file at fault (may be None for configs built in Python).
        key: Dotted key inside the file, e.g. ``generator.gains.Ll``.
        detail: The message without the file and key.
    """

    def __init__(self, message: str, path: str | None = None, key: str | None = None):
        self.path = path
        self.detail = message
        where = ""
        if path:
            where += f"{path}: "
        if key:
            where += f"key '{key}': "
        super().__init__(where + message)
        self.key = key


class RobotLoadError(MmplanError):
    """A robot description (URDF) that does not exist or does not load."""


class RobotBuildError(MmplanError):
    """A ``robot`` section that does not build; ``key`` is the dotted task-file key at
    fault (``robot.arm`` unless a subclass or the raiser says otherwise)."""

    key = "robot.arm"

    def __init__(self, message: str, key: str | None = None):
        super().__init__(message)
        if key is not None:
            self.key = key

    def __reduce__(self):
        return (type(self), (str(self), self.key))


class MountError(RobotBuildError):
    """A mount pose or locked-joint posture that cannot be used (names the item)."""

    key = "robot.mount"


class CompositionError(MountError):
    """An arm whose composed URDF does not load or order as expected (a fault of the arm's
    URDF, not of the mount pose: task files report it under ``robot.arm``)."""

    key = "robot.arm"


class WheeledBaseError(RobotBuildError):
    """A wheeled-base description whose numbers do not make a base (negative radius...)."""

    key = "robot.base"


class MeshWarning(UserWarning):
    """A mesh of a source URDF that resolves nowhere (the composed URDF keeps its name)."""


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


class Diverged(MmplanError):
    """The state stopped being finite or exceeded the speed bound at time ``t`` [s]."""

    def __init__(self, t: float, reason: str):
        self.t = t
        self.reason = reason
        super().__init__(f"run diverged at t = {t:.4f} s: {reason}")


class LimitsInfeasible(MmplanError):
    """No acceleration keeps both the Pfaffian rows and the limits at time ``t`` [s]."""

    def __init__(self, t: float, reason: str):
        self.t = t
        super().__init__(f"joint limits cannot be met at t = {t:.4f} s: {reason}")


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


class GeometryWarning(UserWarning):
    """A platform number that disagrees with the URDF's wheel geometry. Notes such as
    this travel in :attr:`mmplan.planner.Planner.notes` (no warning is emitted); the
    class stays for code that filters it."""


class CapacityWarning(GeometryWarning):
    """The arm alone cannot hold the task (:class:`~mmplan.tasks.capacity.TaskCapacity`):
    the platform keeps moving (a note of :attr:`mmplan.planner.Planner.notes`)."""


class LimitsWarning(GeometryWarning):
    """An initial state that starts over a joint limit (a note of
    :attr:`mmplan.planner.Planner.notes`)."""


@contextmanager
def at_key(key: str) -> Iterator[None]:
    """Give every MmplanError raised inside that names no key yet the task-file ``key``."""
    try:
        yield
    except MmplanError as exc:
        if exc.key is None:
            exc.key = key
        raise


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest valid name, or ``""``."""
    close = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


class CollisionError(MmplanError):
    """Collision geometry, pairs, an SRDF or an obstacle that cannot be used, or a state
    in contact where none is allowed; names the file, key, links or obstacle at fault."""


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
