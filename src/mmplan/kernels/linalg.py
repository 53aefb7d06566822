"""Cholesky factorisation and solve of small symmetric positive definite systems.

Shared by the generator solve (:mod:`.generators`) and the manipulability gradient
(:mod:`.objectives`); each equals LAPACK's / numpy's ``cholesky`` and ``cho_solve`` up to
the order of floating-point sums.
"""

from __future__ import annotations

import math

import numpy as np

from .lazy import kernel


@kernel
def cholesky_in_place(G: np.ndarray, min_pivot: float = 0.0) -> bool:
    """Overwrite the lower triangle of the symmetric (s, s) ``G`` with ``L``, ``G = L L^T``.

    Returns False, leaving ``G`` partly overwritten, when a squared pivot is not above
    ``min_pivot`` (``G`` not positive definite, numerically rank-deficient, or not
    finite); with ``min_pivot = 0`` this is LAPACK's ``dpotrf`` test.
    """
    s = G.shape[0]
    for j in range(s):
        d = G[j, j]
        for p in range(j):
            d -= G[j, p] * G[j, p]
        if not d > min_pivot:
            return False
        d = math.sqrt(d)
        G[j, j] = d
        for i in range(j + 1, s):
            acc = G[i, j]
            for p in range(j):
                acc -= G[i, p] * G[j, p]
            G[i, j] = acc / d
    return True


@kernel
def cholesky_solve_in_place(L: np.ndarray, y: np.ndarray) -> None:
    """``y <- (L L^T)^-1 y`` for the lower factor of :func:`cholesky_in_place`, (s,)."""
    s = L.shape[0]
    for i in range(s):  # L z = y
        acc = y[i]
        for p in range(i):
            acc -= L[i, p] * y[p]
        y[i] = acc / L[i, i]
    for i in range(s - 1, -1, -1):  # L^T x = z
        acc = y[i]
        for p in range(i + 1, s):
            acc -= L[p, i] * y[p]
        y[i] = acc / L[i, i]


@kernel
def copy_rows(source: np.ndarray, out: np.ndarray) -> None:
    """``out[:] = source`` for two (k, n) arrays (a platform's constant Pfaffian rows into
    ``A`` before its varying entries are written)."""
    k, n = out.shape
    for i in range(k):
        for c in range(n):
            out[i, c] = source[i, c]
