"""Task-file schema machinery: numbers as expressions of ``pi``, the frozen
:class:`Section` base and the unions of sections chosen by their ``type``.

A leaf module: every family's ``Config`` section (platforms, tasks, references,
generators, limits) is written with these types, and :mod:`mmplan.config` composes the
task file from the families' sections. Numbers may be written as arithmetic expressions
of ``pi`` (``pi/2``, ``-pi/4``, ``2*pi``) of at most :data:`MAX_EXPRESSION_CHARS`
characters, so no input costs unbounded time.
"""

from __future__ import annotations

import ast
import math
import operator
import typing
from collections.abc import Callable, Mapping
from typing import Annotated, Any, ClassVar, Literal, Union

import pydantic
import pydantic_core
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

_BINARY: dict[type[ast.operator], Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY: dict[type[ast.unaryop], Callable[[float], float]] = {
    ast.UAdd: operator.pos,
    ast.USub: operator.neg,
}
_NAMES = {"pi": math.pi, "tau": math.tau, "e": math.e}

#: Longest arithmetic expression accepted as a number [characters].
MAX_EXPRESSION_CHARS = 200

#: Deepest nesting of YAML mappings / lists accepted in a task file.
MAX_YAML_DEPTH = 32

#: Most digits of a YAML integer (a float carries 17 significant digits).
MAX_INT_DIGITS = 40


def parse_real(value: Any) -> Any:
    """Numbers pass through; strings such as ``"pi/2"`` are evaluated (arithmetic on
    numbers and ``pi``, ``tau``, ``e`` only). Anything else is left for pydantic to reject."""
    if isinstance(value, bool):
        raise ValueError("expected a number, got a boolean")
    if not isinstance(value, str):
        return value

    def ev(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return ev(node.body)
        if (
            isinstance(node, ast.Constant)
            and isinstance(node.value, (int, float))
            and not isinstance(node.value, bool)  # "True" is not the number 1
        ):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in _NAMES:
            return _NAMES[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](ev(node.left), ev(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
            return _UNARY[type(node.op)](ev(node.operand))
        raise ValueError(f"not a number or an expression of pi: {value!r}")

    text = value.strip()
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ValueError(
            f"not a number or an expression of pi: {len(text)} characters "
            f"(at most {MAX_EXPRESSION_CHARS})"
        )
    try:
        result = ev(ast.parse(text, mode="eval"))
    except (SyntaxError, ZeroDivisionError, ValueError, RecursionError, MemoryError) as exc:
        raise ValueError(f"not a number or an expression of pi: {value!r}") from exc
    except OverflowError:
        raise ValueError(f"{value!r} overflows a float (> 1.8e308)") from None
    if not math.isfinite(result):
        raise ValueError(f"{value!r} is not finite")
    return result


Real = Annotated[float, BeforeValidator(parse_real), Field(allow_inf_nan=False)]
PositiveReal = Annotated[Real, Field(gt=0)]
NonNegativeReal = Annotated[Real, Field(ge=0)]
Gain = PositiveReal | list[PositiveReal]


Vector3 = tuple[Real, Real, Real]
Timing = Literal["quintic", "cubic"]

#: The pydantic settings of every section: unknown keys are errors, values are frozen,
#: schemas are built on first validation (so plugins registered at import time join).
SECTION_CONFIG = ConfigDict(extra="forbid", frozen=True, defer_build=True)


class Section(BaseModel):
    """Base of every task-file section: unknown keys are errors, values are frozen.

    A family's base section lists in ``trailing_fields`` the fields it declares for all
    its members: a member's own fields come first, in its order, then those (so that a
    dump or a list of valid keys reads ``type`` and the member's keys first)."""

    model_config = SECTION_CONFIG
    trailing_fields: ClassVar[tuple[str, ...]] = ()

    @classmethod
    def __pydantic_init_subclass__(cls, **kwargs: Any) -> None:
        super().__pydantic_init_subclass__(**kwargs)
        if not cls.trailing_fields:
            return
        fields = cls.__pydantic_fields__
        own = [n for n in cls.__dict__.get("__annotations__", {}) if n in fields]
        trailing = [n for n in cls.trailing_fields if n in fields and n not in own]
        order = own + [n for n in fields if n not in own and n not in trailing] + trailing
        if order != list(fields):
            cls.__pydantic_fields__ = {n: fields[n] for n in order}  # schema not built yet


def tagged_union(
    *members: type[Section], default: str | None = None, unknown_at_type: bool = False
) -> Any:
    """A union of sections chosen by their ``type`` value (``default`` when absent).

    Tags are written ``type[<value>]`` so that error locations drop them (see
    :func:`mmplan.schema_errors.is_union_tag`). An unknown type is an error of the
    section (``unknown type 'x'; valid types: ...``), or with ``unknown_at_type`` one of
    its ``type`` key (``Input should be 'a' or 'b'``)."""
    names = [typing.get_args(m.model_fields["type"].annotation)[0] for m in members]
    choices: list[type[BaseModel]] = list(members)
    if unknown_at_type:
        choices.append(_type_check(names))

    def tag(value: Any) -> str | None:
        if isinstance(value, dict):
            kind = value.get("type", default)
        else:
            kind = getattr(value, "type", None)
        if unknown_at_type and kind not in names:
            return "type[?]"
        return f"type[{kind}]" if kind is not None else None

    tags = [f"type[{n}]" for n in names] + (["type[?]"] if unknown_at_type else [])
    tagged = tuple(Annotated[m, pydantic.Tag(t)] for m, t in zip(choices, tags, strict=True))
    return Annotated[
        Union[tagged],  # noqa: UP007
        pydantic.Discriminator(
            tag,
            custom_error_type="invalid_type",
            custom_error_message=f"unknown or missing type; valid types: {', '.join(names)}",
        ),
    ]


def _type_check(names: list[str]) -> type[BaseModel]:
    """A section that accepts any keys but only the ``type`` values ``names``: the union
    member of a value of unknown type, so that the error names its ``type`` key."""
    return pydantic.create_model(
        "UnknownTypeConfig",
        __config__=ConfigDict(extra="allow", frozen=True),
        type=(Literal[tuple(names)], ...),  # type: ignore[arg-type]
    )


class ByType:
    """Marker of a union of sections chosen by their ``type`` value:
    ``Annotated[A | B, ByType(default="a")]`` validates as :func:`tagged_union` of the
    members (the static type stays the plain union, for type checkers)."""

    def __init__(self, default: str | None = None):
        self.default = default

    def members(self, source: Any) -> tuple[type[Section], ...]:
        return typing.get_args(source)

    def __get_pydantic_core_schema__(
        self, source: Any, handler: pydantic.GetCoreSchemaHandler
    ) -> pydantic_core.CoreSchema:
        return handler.generate_schema(tagged_union(*typing.get_args(source), default=self.default))


class ByRegistry:
    """Marker of a union of a family's sections: the ``Config`` of each plugin in
    ``registry`` (or the registered section itself), chosen by ``type`` like
    :class:`ByType`. The members are read when the schema is built (deferred to the
    first validation), so a plugin registered at import time joins the union;
    :meth:`signature` tells :mod:`mmplan.config` when a registry changed since."""

    def __init__(
        self,
        registry: Mapping[str, Any],
        default: str | None = None,
        what: str = "plugin",
        unknown_at_type: bool = False,
    ):
        self.registry = registry
        self.default = default
        self.what = what
        self.unknown_at_type = unknown_at_type

    def members(self, source: Any = None) -> tuple[type[Section], ...]:
        members = []
        for name, plugin in self.registry.items():
            schema = getattr(plugin, "Config", plugin)
            if not (isinstance(schema, type) and issubclass(schema, Section)):
                raise TypeError(f"{self.what} {name!r}: Config must be a mmplan.schema.Section")
            members.append(schema)
        return tuple(members)

    def signature(self) -> tuple[int, ...]:
        """Identity of the registered sections (changes when a plugin is added; checked
        at every validation, so without :meth:`members`' checks, made when it is built)."""
        return tuple(id(getattr(plugin, "Config", plugin)) for plugin in self.registry.values())

    def __get_pydantic_core_schema__(
        self, source: Any, handler: pydantic.GetCoreSchemaHandler
    ) -> pydantic_core.CoreSchema:
        union = tagged_union(
            *self.members(), default=self.default, unknown_at_type=self.unknown_at_type
        )
        return handler.generate_schema(union)


def registry_markers(root: type[BaseModel]) -> tuple[list[ByRegistry], list[type[BaseModel]]]:
    """Every :class:`ByRegistry` marker reachable from ``root``'s fields (through nested
    sections, unions, tuples, mappings and the registered sections themselves), and the
    section classes met, children before the sections that hold them (the order in which
    to rebuild their schemas when a registry changed)."""
    markers: list[ByRegistry] = []
    order: list[type[BaseModel]] = []
    seen: set[type[BaseModel]] = set()

    def annotation(value: Any) -> None:
        if isinstance(value, type) and issubclass(value, BaseModel):
            section(value)
            return
        args = typing.get_args(value)
        if typing.get_origin(value) is Annotated:
            for marker in args[1:]:
                registry(marker)
            args = args[:1]
        for arg in args:
            annotation(arg)

    def registry(marker: Any) -> None:
        if isinstance(marker, ByRegistry) and marker not in markers:
            markers.append(marker)
            for member in marker.members():
                section(member)

    def section(cls: type[BaseModel]) -> None:
        if cls in seen:
            return
        seen.add(cls)
        for field in cls.model_fields.values():
            for marker in field.metadata:
                registry(marker)
            annotation(field.annotation)
        order.append(cls)

    section(root)
    return markers, order


def section_arguments(cfg: Section) -> dict[str, Any]:
    """A section's values as keyword arguments of the class it configures (``type`` left
    out): the default ``from_config`` of a family whose constructor takes the section's
    field names."""
    return {name: getattr(cfg, name) for name in type(cfg).model_fields if name != "type"}
