"""Deferred compilation of mmplan's numba kernels.

A kernel module decorates its functions with :func:`kernel`. numba is imported on the
first call of any kernel (:func:`load`), not when the module is imported, so that
commands that plan nothing (``mmplan validate``, ``--version``) do not pay for it. The
load replaces every deferred kernel, in every kernel module and wherever a kernel module
imported it by name, by its ``numba.njit`` dispatcher (compiled per signature on first
use and cached on disk, ``cache=True``; IEEE arithmetic, no fastmath). Later calls
through ``module.<name>`` reach the compiled code directly.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from ..interrupts import guard_numba

#: Every deferred kernel, in the order of definition.
_deferred: list[_Deferred] = []

#: Namespaces (module globals) that may hold deferred kernels.
_namespaces: list[dict[str, Any]] = []


class _Deferred:
    """A kernel before numba is loaded; its first call (or attribute use) loads them all."""

    def __init__(self, fn: Callable[..., Any]):
        self.py_func = fn
        self.compiled: Any = None
        functools.update_wrapper(self, fn)

    def __call__(self, *args: Any) -> Any:
        return load(self)(*args)

    def __getattr__(self, name: str) -> Any:
        return getattr(load(self), name)


def kernel(fn: Callable[..., Any]) -> Any:
    """Mark ``fn`` (plain loops over arrays and scalars) as a compiled kernel."""
    deferred = _Deferred(fn)
    _deferred.append(deferred)
    register(fn.__globals__)
    return deferred


def register(namespace: dict[str, Any]) -> None:
    """Also replace the deferred kernels bound in ``namespace`` (a module's globals)."""
    if not any(namespace is known for known in _namespaces):
        _namespaces.append(namespace)


def load(deferred: _Deferred) -> Any:
    """Import numba, wrap every deferred kernel not yet wrapped and rebind the names
    in every registered namespace; returns ``deferred``'s dispatcher."""
    if deferred.compiled is None:
        import numba

        guard_numba()  # a stop signal during a kernel's load is raised after it
        jit = numba.njit(cache=True, nogil=True)
        for pending in _deferred:
            if pending.compiled is None:
                pending.compiled = jit(pending.py_func)
        for namespace in _namespaces:
            for name, value in list(namespace.items()):
                if isinstance(value, _Deferred):
                    namespace[name] = value.compiled
    return deferred.compiled
