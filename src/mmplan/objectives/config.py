"""Task-file schema of ``generator.objectives``: a list of registered objectives' sections,
each chosen by its ``type``."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import Field

from ..schema import ByRegistry
from .registry import OBJECTIVES, default_sections

#: One item of ``generator.objectives``: a registered objective's section, by ``type``.
ObjectiveConfig = Annotated[Any, ByRegistry(OBJECTIVES, what="objective")]

#: ``generator.objectives``: the terms of Eq. (20)'s ``q0''`` (default the paper's pair and
#: a car's steering).
ObjectivesField = Annotated[
    tuple[ObjectiveConfig, ...],
    Field(
        default_factory=default_sections,
        min_length=1,
        description="null-space objectives of Eq. (20), each by its type (default: "
        "manipulability, platform_damping, steering; steering only where the platform steers)",
    ),
]
