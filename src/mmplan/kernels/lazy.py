"""Deferred compilation of mmplan's numba kernels.

A kernel module decorates its functions with :func:`kernel`. numba is imported on the
first call of any kernel (:func:`load`), not when the module is imported, so that
commands that plan nothing (``mmplan validate``, ``--version``) do not pay for it. The
load replaces every deferred kernel, in every kernel module and wherever a kernel module
imported it by name, by its ``numba.njit`` dispatcher (compiled per signature on first
use and cached on disk, ``cache=True``; IEEE arithmetic, no fastmath). Later calls
through ``module.<name>`` reach the compiled code directly.

A kernel that Python calls once per evaluation or step and that returns only scalars
is marked :func:`entry_kernel`: it is compiled without numba's reference-counting
runtime (NRT). Its array arguments are then unboxed without a counted wrapper each (no
allocation per argument), and the views it and its callees take of them count no
references (their counts test a null pointer): in the fused evaluation these atomic
counts were more than half of the compiled call's time, and the wrappers half of the
dispatch. Such a kernel cannot allocate nor receive an array from a call (numba
refuses both when it compiles it); a helper that returns a view is inlined
(:func:`inline_kernel`). The kernels it calls keep the runtime, so they could still
allocate (and free) their own temporaries: those of the evaluation's path take scratch
instead, which ``tests/test_no_allocation.py`` checks with numba's allocation counters.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

from ..interrupts import guard_numba

#: Every deferred kernel, in the order of definition.
_deferred: list[_Deferred] = []

#: ``numba.njit``'s option that compiles without its reference-counting runtime (the
#: target option ``_nrt`` of ``numba.core.options``; numba's type stubs omit it).
WITHOUT_RUNTIME: dict[str, Any] = {"_nrt": False}
#: The same option set for every other kernel: a kernel that leaves it unset inherits
#: its first caller's, so that one first compiled for an :func:`entry_kernel` would be
#: compiled without the runtime too (and fail where it allocates), or not, by the order
#: of the first calls.
WITH_RUNTIME: dict[str, Any] = {"_nrt": True}

#: Namespaces (module globals) that may hold deferred kernels.
_namespaces: list[dict[str, Any]] = []


class _Deferred:
    """A kernel before numba is loaded; its first call (or attribute use) loads them all."""

    def __init__(self, fn: Callable[..., Any], runtime: bool = True, inline: bool = False):
        self.py_func = fn
        #: Whether numba's reference-counting runtime (NRT) is on (:func:`entry_kernel`).
        self.runtime = runtime
        #: Whether numba inlines it into its callers (:func:`inline_kernel`).
        self.inline = inline
        self.compiled: Any = None
        functools.update_wrapper(self, fn)

    def __call__(self, *args: Any) -> Any:
        return load(self)(*args)

    def __getattr__(self, name: str) -> Any:
        return getattr(load(self), name)


def kernel(fn: Callable[..., Any]) -> Any:
    """Mark ``fn`` (plain loops over arrays and scalars) as a compiled kernel."""
    return _defer(fn, runtime=True)


def entry_kernel(fn: Callable[..., Any]) -> Any:
    """Mark ``fn`` as a compiled kernel called from Python that allocates nothing,
    receives no array from its calls and returns scalars only: compiled without numba's
    runtime (module docstring)."""
    return _defer(fn, runtime=False)


def inline_kernel(fn: Callable[..., Any]) -> Any:
    """Mark ``fn`` as a compiled kernel that numba inlines into the kernels that call it
    (``inline="always"``): a helper that returns a view, which an :func:`entry_kernel`
    can call only inlined."""
    return _defer(fn, runtime=True, inline=True)


def _defer(fn: Callable[..., Any], runtime: bool, inline: bool = False) -> Any:
    deferred = _Deferred(fn, runtime, inline)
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
        jits = {
            (True, False): numba.njit(cache=True, nogil=True, **WITH_RUNTIME),
            (False, False): numba.njit(cache=True, nogil=True, **WITHOUT_RUNTIME),
            (True, True): numba.njit(cache=True, nogil=True, inline="always"),
        }
        for pending in _deferred:
            if pending.compiled is None:
                pending.compiled = jits[pending.runtime, pending.inline](pending.py_func)
        for namespace in _namespaces:
            for name, value in list(namespace.items()):
                if isinstance(value, _Deferred):
                    namespace[name] = value.compiled
    return deferred.compiled
