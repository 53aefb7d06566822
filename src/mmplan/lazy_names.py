"""Names of a package imported on first use (PEP 562): the package's ``__getattr__``
looks a name up in its table of modules, imports that module, keeps the value in the
package's namespace (the next lookup is a plain attribute) and returns it."""

from __future__ import annotations

import importlib
from typing import Any


def lazy_attribute(namespace: dict[str, Any], modules: dict[str, str], name: str) -> Any:
    """``name`` of the package whose globals are ``namespace``, from its submodule
    ``modules[name]`` (imported now); AttributeError for a name not in ``modules``."""
    package = namespace["__name__"]
    if name not in modules:
        raise AttributeError(f"module {package!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{modules[name]}", package), name)
    namespace[name] = value
    return value
