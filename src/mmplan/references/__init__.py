"""Reference trajectories ``d(t)``."""

from .circle import Circle
from .reference import Reference, ReferenceSample

__all__ = ["Circle", "Reference", "ReferenceSample"]
