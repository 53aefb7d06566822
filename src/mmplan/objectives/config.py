"""Task-file schema of ``generator.objectives``: a list of registered objectives' sections,
each chosen by its ``type``."""

from __future__ import annotations

from typing import Annotated, Any

from ..schema import ByRegistry
from .registry import OBJECTIVES, default_sections

#: One item of ``generator.objectives``: a registered objective's section, by ``type``.
ObjectiveConfig = Annotated[Any, ByRegistry(OBJECTIVES, what="objective")]

#: Description of ``generator.objectives`` in the task-file reference.
OBJECTIVES_DESCRIPTION = (
    "null-space objectives of Eq. (20), each by its type (default: manipulability, "
    "platform_damping, steering; steering only where the platform steers)"
)

__all__ = ["OBJECTIVES_DESCRIPTION", "ObjectiveConfig", "default_sections"]
