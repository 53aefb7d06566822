"""Task-file sections of the generators: ``generator: {type, gains, gamma, damping}``
and, for Eq. (20), ``objectives`` (:mod:`mmplan.objectives.config`).

One section per registered generator type (:data:`GENERATOR_SECTIONS`, the ``type``
names of :data:`mmplan.generators.GENERATORS`); :func:`build_generator` builds the
registered class from its section with the options the section declares
(:meth:`GeneratorSection.options`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from ..exceptions import at_key
from ..limits import Limit
from ..model import RobotModel
from ..objectives.config import OBJECTIVES_DESCRIPTION, ObjectiveConfig, default_sections
from ..platforms import PlatformConstraint
from ..schema import ByRegistry, Gain, NonNegativeReal, PositiveReal, Section
from ..tasks import Task
from . import GENERATORS, Gains, Generator

#: ``generator.damping``: the damping of the extended Jacobian's inverse.
Damping = Annotated[NonNegativeReal, Field(le=1e6)]


class GainsConfig(Section):
    """``generator.gains``: diagonal gains of the error dynamics (scalar or per row)."""

    Ll: Gain = 1.0
    Lv: Gain = 2.0
    Lc: Gain = 3.0

    def build(self, task_dim: int, num_constraints: int) -> Gains:
        """:class:`Gains` for ``task_dim`` task rows and ``num_constraints`` Pfaffian rows;
        a gain of another length is an error under ``generator.gains.<name>``."""
        gains = Gains(Ll=_gain(self.Ll), Lv=_gain(self.Lv), Lc=_gain(self.Lc))
        for name, size in (("Ll", task_dim), ("Lv", task_dim), ("Lc", num_constraints)):
            with at_key(f"generator.gains.{name}"):
                gains.vector(name, size)
        return gains


class GeneratorSection(Section):
    """What every ``generator`` section declares: its type and gains."""

    type: str
    gains: GainsConfig = Field(default_factory=GainsConfig)

    def options(self) -> dict[str, Any]:
        """Keyword arguments of the generator's constructor beyond the common ones."""
        return {}


class Eq13Config(GeneratorSection):
    """``generator`` of type ``eq13``: the pseudo-inverse solution, Eq. (13)."""

    type: Literal["eq13"] = "eq13"
    gamma: PositiveReal = Field(
        1.0, description="unused by Eq. (13); accepted so that a file switches type alone"
    )
    damping: Damping = 0.0
    objectives: tuple[ObjectiveConfig, ...] = Field(
        default_factory=default_sections,
        min_length=1,
        description="unused by Eq. (13) (no null-space term); accepted as gamma is",
    )


class Eq20Config(GeneratorSection):
    """``generator`` of type ``eq20``: vibration reduction, Eq. (20), with the switching
    weights' ``gamma`` (Eq. (21)) and the null-space objectives summed into ``q0''``."""

    type: Literal["eq20"] = "eq20"
    gamma: PositiveReal = 1.0
    damping: Damping = 0.0
    objectives: tuple[ObjectiveConfig, ...] = Field(
        default_factory=default_sections, min_length=1, description=OBJECTIVES_DESCRIPTION
    )

    def options(self) -> dict[str, Any]:
        return {"gamma": self.gamma, "objectives": self.objectives}


#: Sections by ``generator.type`` (a new generator: its class in ``GENERATORS`` and its
#: section here).
GENERATOR_SECTIONS: dict[str, type[GeneratorSection]] = {"eq13": Eq13Config, "eq20": Eq20Config}

#: ``generator``: a registered generator's section, by ``type`` (default eq20).
GeneratorConfig = Annotated[
    Any, ByRegistry(GENERATOR_SECTIONS, default="eq20", what="generator", unknown_at_type=True)
]


def default_generator() -> GeneratorSection:
    """The ``generator`` of a task file without one: Eq. (20) with the paper's numbers."""
    return Eq20Config()


def build_generator(
    model: RobotModel,
    task: Task,
    platform: PlatformConstraint,
    cfg: GeneratorSection,
    arm_indices: np.ndarray | None,
    limits: Sequence[Limit],
    limits_dt: float,
    slack_weight: float,
) -> Generator:
    """The generator of ``cfg.type`` built from its section; errors carry their key
    (``generator`` unless a more precise one)."""
    with at_key("generator"):
        return GENERATORS[cfg.type](
            model,
            task,
            platform,
            gains=cfg.gains.build(task.dim, platform.num_constraints),
            damping=cfg.damping,  # type: ignore[attr-defined]
            arm_indices=arm_indices,
            limits=limits,
            limits_dt=limits_dt,
            slack_weight=slack_weight,
            **cfg.options(),
        )


def _gain(value: float | list[float]) -> float | list[float]:
    return list(value) if isinstance(value, (list, tuple)) else float(value)
