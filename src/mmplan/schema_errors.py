"""Validation errors of task files as one ConfigError naming the dotted key.

Unknown keys are found before pydantic validates (:func:`check_unknown_keys`), with the
closest valid name suggested; of pydantic's errors the most specific one is reported
(:func:`most_specific_error`), without the alternatives of a union the value did not mean.
"""

from __future__ import annotations

import functools
import types
import typing
from typing import Annotated, Any, Union

import pydantic
from pydantic import BaseModel

from .exceptions import ConfigError, did_you_mean
from .schema import ByRegistry


def validation_error(exc: pydantic.ValidationError, path: str | None) -> ConfigError:
    """The ConfigError of a failed validation: its most specific error, under its key."""
    error = most_specific_error(exc)
    return ConfigError(format_error(exc, error), path, error_key(error))


def check_unknown_keys(
    data: Any, model: type[BaseModel], path: str | None, prefix: str = ""
) -> None:
    """Raise ConfigError for the first key of ``data`` that ``model`` does not define,
    suggesting the closest valid key; recurses into nested sections."""
    if not isinstance(data, dict):
        return
    fields = model.model_fields
    for key, value in data.items():
        dotted = f"{prefix}{key}"
        if key not in fields:
            hint = did_you_mean(str(key), fields)
            raise ConfigError(f"unknown key{hint}; valid keys: {', '.join(fields)}", path, dotted)
        members = _section_types(fields[key].annotation)
        for marker in fields[key].metadata:  # pydantic keeps Annotated markers here
            if isinstance(marker, ByRegistry):
                members = list(marker.members())
        for sub in _pick_members(value, members):
            check_unknown_keys(value, sub, path, dotted + ".")
        for sub in _mapping_values(fields[key].annotation):  # dict[str, Section]
            for name, item in value.items() if isinstance(value, dict) else ():
                check_unknown_keys(item, sub, path, f"{dotted}.{name}.")
        items = _sequence_members(fields[key].annotation)  # tuple[Section, ...]
        for i, item in enumerate(value) if items and isinstance(value, (list, tuple)) else ():
            for sub in _pick_members(item, items):
                check_unknown_keys(item, sub, path, f"{dotted}.{i}.")


def _pick_members(value: Any, members: list[type[BaseModel]]) -> list[type[BaseModel]]:
    """The union member that ``value`` is meant for: the one whose ``type`` matches (none
    when no member has that type: pydantic reports it), else the first member that knows
    every key, else the one that knows most keys (its unknown key is reported)."""
    if len(members) < 2 or not isinstance(value, dict):
        return members
    tags: dict[Any, type[BaseModel]] = {}
    for member in members:
        field = member.model_fields.get("type")
        if field is not None:
            for literal in typing.get_args(field.annotation):
                tags.setdefault(literal, member)
    if tags and "type" in value:
        return [tags[value["type"]]] if value["type"] in tags else []
    known = [(len(set(value) & set(m.model_fields)), -i, m) for i, m in enumerate(members)]
    full = [m for m in members if set(value) <= set(m.model_fields)]
    return full[:1] or [max(known, key=lambda x: x[:2])[2]]


def _sequence_members(annotation: Any) -> list[type[BaseModel]]:
    """Section classes of the items of a ``tuple[X, ...]`` field whose items are a
    registry's sections (``Annotated[Any, ByRegistry(...)]``) or sections."""
    if typing.get_origin(annotation) is not tuple:
        return []
    item = typing.get_args(annotation)[0]
    if typing.get_origin(item) is Annotated:
        for marker in typing.get_args(item)[1:]:
            if isinstance(marker, ByRegistry):
                return list(marker.members())
    return _section_types(item)


def _mapping_values(annotation: Any) -> list[type[BaseModel]]:
    """Section classes of the values of a ``dict[str, Section]`` field."""
    if typing.get_origin(annotation) is dict:
        return _section_types(typing.get_args(annotation)[1])
    return []


def _section_types(annotation: Any) -> list[type[BaseModel]]:
    """Section classes a field annotation may hold (through Optional / Union); worked
    out once per annotation (a sweep checks the keys of every point)."""
    try:
        return list(_cached_section_types(annotation))
    except TypeError:  # an annotation that cannot be hashed
        return list(_walk_section_types(annotation))


@functools.lru_cache(maxsize=1024)
def _cached_section_types(annotation: Any) -> tuple[type[BaseModel], ...]:
    return _walk_section_types(annotation)


def _walk_section_types(annotation: Any) -> tuple[type[BaseModel], ...]:
    return tuple(_find_section_types(annotation))


def _find_section_types(annotation: Any) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    origin = typing.get_origin(annotation)
    if origin in (Union, types.UnionType):
        return [t for arg in typing.get_args(annotation) for t in _find_section_types(arg)]
    if origin is Annotated:
        return _find_section_types(typing.get_args(annotation)[0])
    return []


def _other_union_member(error: Any, chosen: Any) -> bool:
    """Whether ``error`` comes from another member of a union that ``chosen`` went into:
    those are alternatives the value did not mean, not further mistakes."""
    for a, b in zip(error["loc"], chosen["loc"], strict=False):
        if a != b:
            return is_union_tag(a) and is_union_tag(b)
    return False


def error_key(error: Any) -> str:
    parts = [str(p) for p in error["loc"] if not is_union_tag(p)]
    return ".".join(parts)


def is_union_tag(part: Any) -> bool:
    # pydantic inserts the chosen union member into loc ("float", "list[...]", a section
    # class name such as "MountedRobotConfig", a tag "type[line]"); drop it.
    if isinstance(part, str) and part[:1].isupper() and part.endswith("Config"):
        return True
    return isinstance(part, str) and (
        "[" in part
        or part in {"float", "function-before[parse_real(), float]", "constrained-float"}
    )


def most_specific_error(exc: pydantic.ValidationError) -> Any:
    """The deepest error (for a union, the member that got furthest into the value)."""
    errors = exc.errors()
    return max(errors, key=lambda e: len(e["loc"]))


def format_error(exc: pydantic.ValidationError, error: Any) -> str:
    msg = error["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    got = error.get("input")
    if (
        error["type"] not in ("missing",)
        and not isinstance(got, (dict, list))
        and repr(got) not in msg
    ):
        shown = repr(got)
        msg += f" (got {shown if len(shown) <= 80 else shown[:60] + '...' + shown[-12:]})"
    elif error["type"] == "invalid_type" and isinstance(got, dict) and "type" in got:
        valid = msg.rsplit("valid types: ", 1)[-1]
        hint = did_you_mean(str(got["type"]), valid.split(", "))
        msg = f"unknown type {got['type']!r}{hint}; valid types: {valid}"
    other_keys = {error_key(e) for e in exc.errors() if not _other_union_member(e, error)} - {
        error_key(error)
    }
    if other_keys:
        msg += f" [also invalid: {', '.join(sorted(other_keys))}]"
    return msg
