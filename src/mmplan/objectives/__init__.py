"""The objectives family: the weighted terms of Eq. (20)'s null-space acceleration.

- :class:`Objective`, :class:`ObjectiveSection`, :class:`ObjectiveContext`
  (``objective.py``): the base class, its section and what a generator builds it with.
- :class:`ManipulabilityAscent` (``grad_q v``, weight ``c/(c+1)``) and
  :class:`PlatformDamping` (``-[q_p'; 0]``, weight ``1/(gamma (c+1))``): Eq. (20)'s pair;
  :class:`Steering`: a car's steering angles toward the reference (pure pursuit).
- :data:`OBJECTIVES`, :func:`build_objectives` (``registry.py``): the registry and its
  reader; ``config.py`` the ``generator.objectives`` schema.
- :class:`Manipulability` (the metric and its analytic gradient) and the switching
  function of Eq. (21).
"""

from .manipulability import Manipulability
from .manipulability_ascent import ManipulabilityAscent
from .objective import Objective, ObjectiveContext, ObjectiveSection
from .platform_damping import PlatformDamping
from .registry import OBJECTIVES, build_objectives, default_sections
from .steering import Steering, SteeringConfig
from .switching import PaperWeights, damping_weight, manipulability_weight, switching_function

__all__ = [
    "OBJECTIVES",
    "Manipulability",
    "ManipulabilityAscent",
    "Objective",
    "ObjectiveContext",
    "ObjectiveSection",
    "PaperWeights",
    "PlatformDamping",
    "Steering",
    "SteeringConfig",
    "build_objectives",
    "damping_weight",
    "default_sections",
    "manipulability_weight",
    "switching_function",
]
