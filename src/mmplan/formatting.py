"""How a metric is shown in a report cell or a terminal table."""

from __future__ import annotations

import math
from typing import Any

#: What a missing metric (None, NaN) shows in a report: an en dash.
MISSING = "\u2013"


def format_value(value: Any, missing: str = MISSING) -> str:
    """A metric as text: ``missing`` for None or a non-finite float, ``true`` /
    ``false`` for a bool, 4 significant digits for a float, else ``str``. The terminal
    tables pass ``missing="-"``."""
    if value is None:
        return missing
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        if not math.isfinite(value):
            return missing
        return f"{value:.4g}"
    return str(value)
