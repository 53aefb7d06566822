"""Acceleration generators: Eq. (13) (pseudo-inverse) and Eq. (20) (vibration reduction)."""

from .generator import Evaluation, Gains, Generator
from .vibration_reduction import VibrationReduction

#: Generators by the ``generator.type`` name used in task files.
GENERATORS: dict[str, type[Generator]] = {"eq13": Generator, "eq20": VibrationReduction}

__all__ = ["GENERATORS", "Evaluation", "Gains", "Generator", "VibrationReduction"]
