"""Reference trajectory interface: ``d(t)`` and its first two time derivatives."""

from __future__ import annotations

import abc
from typing import ClassVar, NamedTuple

import numpy as np

from ..schema import Section, section_arguments


class ReferenceSample(NamedTuple):
    """Reference at one instant: ``d``, ``d'``, ``d''``, each shape (m,) [task units, /s, /s^2]."""

    value: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class Reference(abc.ABC):
    """A twice-differentiable reference trajectory ``d(t)`` in an m-dimensional task space.

    A reference type of task files is a subclass with a ``Config`` section (``type:
    Literal["<name>"]``), registered in :data:`mmplan.references.REFERENCES`."""

    #: Task-file schema of a ``reference`` section of this type.
    Config: ClassVar[type[Section]]
    #: Task-space dimension ``m``.
    dim: int

    @classmethod
    def from_config(cls, cfg: Section) -> Reference:
        """Build from a validated section of this type (its fields, but ``type``, as
        keyword arguments); errors carry their task-file key when known."""
        return cls(**section_arguments(cfg))

    @abc.abstractmethod
    def sample(self, t: float) -> ReferenceSample:
        """``(d(t), d'(t), d''(t))`` at time ``t`` [s]."""
