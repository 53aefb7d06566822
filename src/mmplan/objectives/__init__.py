"""Secondary objectives for the null space of Eq. (20)."""

from .manipulability import Manipulability
from .platform_damping import PlatformDamping
from .switching import PaperWeights, switching_function

__all__ = ["Manipulability", "PaperWeights", "PlatformDamping", "switching_function"]
