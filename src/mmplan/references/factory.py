"""Reference objects from the ``reference`` section of a task file (by its ``type``)."""

from __future__ import annotations

from ..exceptions import at_key
from ..schema import Section
from .orientation import ORIENTATIONS, OrientationReference
from .pose import POSITION_REFERENCES, FixedPose, PoseReference
from .reference import Reference

#: References by the ``reference.type`` name used in task files (a new reference: its
#: file and one line here; the task-file schema follows).
REFERENCES: dict[str, type[Reference]] = {
    **POSITION_REFERENCES,
    "pose": PoseReference,
    "fixed_pose": FixedPose,
}


def build_reference(cfg: Section) -> Reference:
    """:class:`Reference` of a validated reference section (its type's ``from_config``);
    errors carry the key ``reference`` unless a more precise one."""
    with at_key("reference"):
        return REFERENCES[cfg.type].from_config(cfg)  # type: ignore[attr-defined]


def build_orientation(cfg: Section) -> OrientationReference:
    """:class:`OrientationReference` of an orientation section (fixed, rotation, slerp)."""
    return ORIENTATIONS[cfg.type].from_config(cfg)  # type: ignore[attr-defined]
