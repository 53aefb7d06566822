"""Task-file section ``limits``: joint position / velocity / acceleration limits."""

from __future__ import annotations

import pydantic
from pydantic import Field

from ..schema import NonNegativeReal, PositiveReal, Real, Section


class JointLimitConfig(Section):
    """``limits.joints.<coordinate>``: overrides of one coordinate's limits (any subset)."""

    lower: Real | None = Field(None, description="lowest position [rad or m]")
    upper: Real | None = Field(None, description="highest position [rad or m]")
    velocity: PositiveReal | None = Field(None, description="|q'| limit [rad/s or m/s]")
    acceleration: PositiveReal | None = Field(None, description="|q''| limit [/s^2]")

    @pydantic.model_validator(mode="after")
    def _ordered(self) -> JointLimitConfig:
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise ValueError(f"lower = {self.lower:g} exceeds upper = {self.upper:g}")
        return self


class LimitsConfig(Section):
    """``limits``: joint position / velocity / acceleration limits (mmplan.limits).

    Position and velocity limits come from the URDF; ``acceleration`` is the ``|q''|``
    limit of every coordinate that has a position or velocity limit (URDF has none);
    ``joints`` overrides any of them by coordinate name; ``margin`` shrinks every
    position range on both sides."""

    enabled: bool = True
    acceleration: PositiveReal = Field(10.0, description="default |q''| limit [/s^2]")
    margin: NonNegativeReal = Field(0.0, description="position margin [rad or m]")
    slack_weight: PositiveReal = Field(
        1e6, description="weight of the task slack when the bounds force relaxing the task"
    )
    joints: dict[str, JointLimitConfig] = {}
