"""Acceleration generators: the family base :class:`Generator`, Eq. (13)
(:class:`PseudoInverse`) and Eq. (20) (:class:`VibrationReduction`)."""

from .generator import Evaluation, Gains, Generator, PseudoInverse
from .vibration_reduction import VibrationReduction

#: Generators by the ``generator.type`` name used in task files.
GENERATORS: dict[str, type[Generator]] = {"eq13": PseudoInverse, "eq20": VibrationReduction}

__all__ = ["GENERATORS", "Evaluation", "Gains", "Generator", "PseudoInverse", "VibrationReduction"]
