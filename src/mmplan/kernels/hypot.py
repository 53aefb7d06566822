"""``math.hypot`` to the bit in compiled code: CPython's ``vector_norm``, which the
Python path calls (the switching function's ``|e|, |e'|``, the steering objective's
curvature roots), in plain loops."""

from __future__ import annotations

import math

import numpy as np

from .lazy import kernel


@kernel
def python_norm(x: np.ndarray | tuple) -> float:
    """``math.hypot(*x)`` to the bit: CPython's ``vector_norm`` (lossless scaling and
    squaring, compensated sums, one differential correction), for finite ``x``; nan if
    ``x`` holds a nan, inf if it holds an inf. ``x`` may be a tuple of floats too (no
    array to allocate for a pair of values)."""
    n = len(x)
    big = 0.0
    found_nan = False
    for i in range(n):
        a = abs(x[i])
        found_nan |= a != a
        big = max(big, a)
    if math.isinf(big):
        return big
    if found_nan:
        return math.nan
    if big == 0.0 or n <= 1:
        return big
    _, max_e = math.frexp(big)
    outer = 1.0
    if max_e < -1023:  # a subnormal largest entry: CPython divides by DBL_MIN first
        outer = 2.2250738585072014e-308
        _, max_e = math.frexp(big / outer)
    scale = math.ldexp(1.0, -max_e)
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for i in range(n):
        v = (abs(x[i]) / outer if outer != 1.0 else abs(x[i])) * scale
        hi, lo = _two_product(v, v)
        s = csum + hi
        frac1 += lo
        frac2 += hi - (s - csum)
        csum = s
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = csum + hi
    frac1 += lo
    frac2 += hi - (s - csum)
    csum = s
    v = csum - 1.0 + (frac1 + frac2)
    h += v / (2.0 * h)
    return outer * (h / scale) if outer != 1.0 else h / scale


@kernel
def _two_product(a: float, b: float) -> tuple:
    """``(fl(a b), a b - fl(a b))``, exactly (Veltkamp's split and Dekker's product;
    no overflow for the scaled entries of :func:`python_norm`)."""
    p = a * b
    factor = 134217729.0  # 2^27 + 1
    t = factor * a
    a_hi = t - (t - a)
    a_lo = a - a_hi
    t = factor * b
    b_hi = t - (t - b)
    b_lo = b - b_hi
    err = ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo
    return p, err
