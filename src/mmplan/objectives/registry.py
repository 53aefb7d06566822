"""The objectives registry and its reader: the objectives of ``generator.objectives``."""

from __future__ import annotations

from collections.abc import Sequence

from ..exceptions import at_key
from .manipulability_ascent import ManipulabilityAscent
from .objective import Objective, ObjectiveContext, ObjectiveSection
from .platform_damping import PlatformDamping
from .steering import Steering

#: Objectives by the ``type`` of a ``generator.objectives`` item (a new objective: a file
#: in this package and a line here; the task-file schema follows).
OBJECTIVES: dict[str, type[Objective]] = {
    cls.type_name: cls for cls in (ManipulabilityAscent, PlatformDamping, Steering)
}


def default_sections() -> tuple[ObjectiveSection, ...]:
    """The objectives of a generator given none: the paper's pair of Eq. (20), and the
    steering of a car-like base (it drops out on a platform that does not steer, so
    every other plan is the paper's pair's)."""
    return (ManipulabilityAscent.Config(), PlatformDamping.Config(), Steering.Config())


def build_objectives(
    sections: Sequence[ObjectiveSection | Objective], context: ObjectiveContext
) -> tuple[Objective, ...]:
    """Each section's objective (its type's ``from_config``), built ones kept as given,
    those that drop out (None) left out; errors carry ``generator.objectives[i]``."""
    built = []
    for i, item in enumerate(sections):
        if isinstance(item, Objective):
            built.append(item)
            continue
        with at_key(f"generator.objectives.{i}"):
            objective = OBJECTIVES[item.type].from_config(item, context)
        if objective is not None:
            built.append(objective)
    return tuple(built)


__all__ = ["OBJECTIVES", "build_objectives", "default_sections"]
