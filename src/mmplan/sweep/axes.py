"""Swept task-file keys (``--set KEY=VALUES``) and the points they span.

An :class:`Axis` is one dotted task-file key with the values it takes, written as a
comma-separated list (``generator.gamma=0.1,0.3,1``; each item a YAML scalar or flow
list, numbers may be expressions of ``pi``) or as ``linspace(a, b, n)`` (``n`` evenly
spaced values from ``a`` to ``b``, both included, as :func:`numpy.linspace`).

:func:`grid_points` is the Cartesian product of the axes (the first axis varies slowest);
:func:`random_points` draws ``N`` points with a seeded generator: a listed axis picks
one of its values uniformly, a ``linspace`` axis a real number uniformly in ``[a, b]``.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import dataclass
from typing import Any

import yaml

from ..config import parse_real
from ..exceptions import SweepError

#: ``linspace(a, b, n)``, blanks allowed.
_LINSPACE = re.compile(r"^\s*linspace\s*\((.*)\)\s*$")
#: A dotted task-file key: ``generator.gains.Ll``, ``initial_state.q.theta``.
_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_][A-Za-z0-9_-]*)*$")

#: Default cap on a sweep's point count (``--max-points``): a grid or ``--random`` count
#: over it is refused before any point is prepared.
MAX_POINTS = 100_000


@dataclass(frozen=True)
class Axis:
    """One swept key.

    Attributes:
        key: Dotted task-file key, e.g. ``generator.gamma``.
        values: The values of a grid sweep, in order (a ``linspace`` spelled out).
        span: ``(a, b)`` of a ``linspace`` axis (random points draw from it), else None.
        text: The ``--set`` argument as given (for messages and ``sweep.json``).
    """

    key: str
    values: tuple[Any, ...]
    span: tuple[float, float] | None
    text: str


def parse_set(text: str, max_points: int = MAX_POINTS) -> Axis:
    """An :class:`Axis` from ``KEY=v1,v2,...`` or ``KEY=linspace(a,b,n)``; raises
    SweepError naming the argument (also for a ``linspace`` count over ``max_points``,
    before its values are spelled out)."""
    key, sep, spec = text.partition("=")
    key = key.strip()
    where = f"--set {text}"
    if not sep or not key:
        raise SweepError(f"{where}: expected KEY=v1,v2,... or KEY=linspace(a,b,n)")
    if not _KEY.match(key):
        raise SweepError(f"{where}: {key!r} is not a dotted task-file key (e.g. generator.gamma)")
    match = _LINSPACE.match(spec)
    if match:
        parts = split_items(match.group(1))
        if len(parts) != 3:
            raise SweepError(f"{where}: linspace takes (a, b, n), got {len(parts)} argument(s)")
        a, b = (_real(p, where) for p in parts[:2])
        n = _count(parts[2], where)
        if n > max_points:
            raise SweepError(f"{where}: {n} values, over the cap of {cap_text(max_points)}")
        import numpy as np

        values = tuple(float(v) for v in np.linspace(a, b, n))
        return Axis(key, values, (a, b), text)
    items = split_items(spec)
    if not items or any(not item.strip() for item in items):
        raise SweepError(f"{where}: empty value in the list")
    return Axis(key, tuple(parse_value(item, where) for item in items), None, text)


def split_items(text: str) -> list[str]:
    """Split at commas outside brackets: ``1,[2,3],pi/2`` -> ``['1', '[2,3]', 'pi/2']``."""
    items, depth, current = [], 0, ""
    for char in text:
        if char in "[{(":
            depth += 1
        elif char in "]})":
            depth -= 1
        if char == "," and depth == 0:
            items.append(current)
            current = ""
        else:
            current += char
    items.append(current)
    return [item.strip() for item in items]


def parse_value(item: str, where: str) -> Any:
    """A listed value: a number or expression of ``pi`` as a float, else the YAML value
    (``eq13``, ``true``, ``[1, 2]``)."""
    try:
        value = yaml.safe_load(item)
    except yaml.YAMLError:
        raise SweepError(f"{where}: {item!r} is not a YAML value") from None
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, (int, float)):
        return _real(item, where)
    if isinstance(value, str):
        try:
            return float(parse_real(value))
        except ValueError:
            return value
    return value


def _real(item: str, where: str) -> float:
    try:
        value = float(parse_real(item.strip()))
    except (ValueError, TypeError) as exc:
        reason = str(exc)
        if "not finite" in reason:  # parse_real's own words for a number out of range
            raise SweepError(f"{where}: {reason}") from None
        raise SweepError(f"{where}: {item.strip()!r} is not a number") from None
    if not math.isfinite(value):
        raise SweepError(f"{where}: {item.strip()!r} is not finite")
    return value


def _count(item: str, where: str) -> int:
    try:
        n = int(item.strip())
    except ValueError:
        raise SweepError(f"{where}: linspace count {item.strip()!r} is not an integer") from None
    if n < 1:
        raise SweepError(f"{where}: linspace count must be >= 1, got {n}")
    return n


def check_axes(axes: list[Axis]) -> None:
    """Each key swept once, and no key inside another swept key."""
    seen: dict[str, Axis] = {}
    for axis in axes:
        if axis.key in seen:
            raise SweepError(f"--set {axis.key} given twice ({seen[axis.key].text}, {axis.text})")
        for other in seen:
            if axis.key.startswith(other + ".") or other.startswith(axis.key + "."):
                raise SweepError(f"--set {axis.key} overlaps --set {other}")
        seen[axis.key] = axis


def cap_text(max_points: int) -> str:
    """How a message names the cap: ``100000 points (--max-points N to change it)``."""
    return f"{max_points} points (--max-points N to change it)"


def check_point_count(axes: list[Axis], random: int | None, max_points: int) -> int:
    """The sweep's point count (``random``, else the product of the axes' lengths),
    computed without building a point; a SweepError over ``max_points``."""
    count = random if random is not None else math.prod(len(a.values) for a in axes)
    if count > max_points:
        what = "--random count" if random is not None else "grid"
        raise SweepError(f"{what} of {count} points is over the cap of {cap_text(max_points)}")
    return count


def grid_points(axes: list[Axis]) -> list[dict[str, Any]]:
    """Every combination of the axes' values, as ``{key: value}`` (last axis fastest)."""
    keys = [a.key for a in axes]
    return [
        dict(zip(keys, combo, strict=True))
        for combo in itertools.product(*(a.values for a in axes))
    ]


def random_points(axes: list[Axis], count: int, seed: int) -> list[dict[str, Any]]:
    """``count`` points drawn with ``numpy.random.default_rng(seed)`` (the same seed gives
    the same points, so a random sweep resumes like a grid)."""
    import numpy as np

    if count < 1:
        raise SweepError(f"--random must be >= 1, got {count}")
    rng = np.random.default_rng(seed)
    points = []
    for _ in range(count):
        point = {}
        for axis in axes:
            if axis.span is not None:
                point[axis.key] = float(rng.uniform(*axis.span))
            else:
                point[axis.key] = axis.values[int(rng.integers(len(axis.values)))]
        points.append(point)
    return points
