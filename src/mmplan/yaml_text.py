"""Writing plain data as YAML: PyYAML's text, without most of its representer's cost.

mmplan writes resolved task files (a run folder's ``config.resolved.yaml``, the
points of a sweep) from plain data: mappings with string keys, lists, strings, numbers,
booleans and null, as ``model_dump(mode="json")`` gives them. PyYAML turns such data
into nodes in Python (its representer looks each object's type up along its MRO and
tracks every object for aliases) and then emits them; the representing is most of a
small dump's time. :func:`dump_plain` builds the same nodes directly and hands them to
the same emitter, so the text is PyYAML's to the byte (a sweep of short runs writes a
section of text per point: ``sweep.overhead_per_point_ms``).
"""

from __future__ import annotations

import io
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

#: libyaml's emitter where PyYAML has it (the same text as the Python one, ~5x faster).
YAML_DUMPER: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)

_TAG = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_TAG + t for t in ("str", "int", "float", "bool", "null"))
_SEQ, _MAP = _TAG + "seq", _TAG + "map"
_INF = float("inf")

#: Most scalar texts whose implicit tag :class:`_PlainDumper` keeps.
MAX_REMEMBERED = 4096


class _PlainDumper(YAML_DUMPER):
    """:data:`YAML_DUMPER` that remembers the implicit tag of each scalar text: the
    emitter asks twice per scalar, and a resolved task file's texts repeat (keys,
    ``type`` names). Without path resolvers (a safe dumper has none unless one is
    added) PyYAML's answer depends on the text alone, so it is kept, for
    :data:`MAX_REMEMBERED` texts at most."""

    _tags: dict[tuple[Any, ...], Any] = {}

    def resolve(self, kind: Any, value: Any, implicit: Any) -> Any:
        if kind is not ScalarNode or self.yaml_path_resolvers:
            return super().resolve(kind, value, implicit)
        key = (value, implicit)
        tag = self._tags.get(key)
        if tag is None:
            tag = super().resolve(kind, value, implicit)
            if len(self._tags) < MAX_REMEMBERED:
                self._tags[key] = tag
        return tag


class _NotPlain(Exception):
    """A value :func:`_node` does not write as SafeRepresenter would (PyYAML writes it)."""


def dump_plain(data: Any) -> str:
    """``yaml.dump(data, Dumper=YAML_DUMPER, sort_keys=False)``, the same text: block
    style, keys in their order. Data other than plain mappings (string keys), lists,
    ``str``, ``int``, ``float``, ``bool`` and None, or a list or mapping met twice (which
    PyYAML writes as an anchor and its aliases), is handed to ``yaml.dump`` itself."""
    try:
        node = _node(data, set())
    except _NotPlain:
        return yaml.dump(data, Dumper=YAML_DUMPER, sort_keys=False)
    stream = io.StringIO()
    dumper = _PlainDumper(stream, default_flow_style=False, sort_keys=False)
    try:
        dumper.open()
        dumper.serialize(node)
        dumper.close()
    finally:
        dumper.dispose()
    return stream.getvalue()


def _node(value: Any, seen: set[int]) -> Node:
    """The node SafeRepresenter makes of ``value`` (``default_flow_style=False``);
    ``seen``: ids of the lists and mappings already written."""
    kind = type(value)
    if kind is str:
        return ScalarNode(_STR, value)
    if kind is bool:
        return ScalarNode(_BOOL, "true" if value else "false")
    if kind is int:
        return ScalarNode(_INT, str(value))
    if kind is float:
        return ScalarNode(_FLOAT, _float_text(value))
    if value is None:
        return ScalarNode(_NULL, "null")
    if kind is not list and kind is not dict:
        raise _NotPlain
    if id(value) in seen:
        raise _NotPlain
    seen.add(id(value))
    if kind is list:
        return SequenceNode(_SEQ, [_node(item, seen) for item in value], flow_style=False)
    pairs = []
    for key, item in value.items():
        if type(key) is not str:
            raise _NotPlain
        pairs.append((ScalarNode(_STR, key), _node(item, seen)))
    return MappingNode(_MAP, pairs, flow_style=False)


def _float_text(value: float) -> str:
    """SafeRepresenter.represent_float's text of ``value``."""
    if value != value:
        return ".nan"
    if value == _INF:
        return ".inf"
    if value == -_INF:
        return "-.inf"
    text = repr(value).lower()
    if "." not in text and "e" in text:  # 1e17 is no YAML float; 1.0e17 is
        text = text.replace("e", ".0e", 1)
    return text
