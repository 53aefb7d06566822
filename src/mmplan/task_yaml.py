"""Reading task files: PyYAML made strict.

The YAML is read strictly (:class:`StrictLoader`): a key given twice is an error naming
both lines, only plain mappings, lists and scalars (strings, numbers, booleans, null) are
accepted (no ``!!set``, ``!!binary``, dates or other tags), nesting deeper than
:data:`MAX_YAML_DEPTH` and integers longer than :data:`MAX_INT_DIGITS` digits are errors,
so no input costs unbounded time or memory.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from .exceptions import ConfigError

#: Deepest nesting of YAML mappings / lists accepted in a task file.
MAX_YAML_DEPTH = 32

#: Most digits of a YAML integer (a float carries 17 significant digits).
MAX_INT_DIGITS = 40


class StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader made strict for task files: duplicate keys, tags other than
    plain mappings / lists / scalars, nesting deeper than :data:`MAX_YAML_DEPTH` and
    integers longer than :data:`MAX_INT_DIGITS` raise :class:`_YamlRefusal` (with the
    line), which :func:`read_task_yaml` turns into a ConfigError naming the file."""

    #: Tags a value may resolve to: plain scalars, lists and mappings.
    PLAIN_TAGS = frozenset(
        "tag:yaml.org,2002:" + t for t in ("str", "int", "float", "bool", "null", "seq", "map")
    )

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        self._depth += 1
        try:
            if self._depth > MAX_YAML_DEPTH:
                mark = self.peek_event().start_mark
                raise _YamlRefusal(f"nested deeper than {MAX_YAML_DEPTH} levels", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_object(self, node: Any, deep: bool = False) -> Any:
        if node.tag not in self.PLAIN_TAGS:
            tag = node.tag.replace("tag:yaml.org,2002:", "!!")
            raise _YamlRefusal(
                f"{tag} value not accepted (only mappings, lists, strings, numbers, "
                "booleans and null; quote it to make it a string)",
                node.start_mark,
            )
        return super().construct_object(node, deep=deep)

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else id(key_node)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise _YamlRefusal(
                    f"duplicate key '{key}' at lines {seen[key]} and {line} (a second "
                    "entry would silently replace the first)",
                    None,
                )
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: Any) -> Any:
        digits = sum(c.isdigit() for c in str(node.value))
        if digits > MAX_INT_DIGITS:
            raise _YamlRefusal(
                f"integer of {digits} digits (at most {MAX_INT_DIGITS})", node.start_mark
            )
        return super().construct_yaml_int(node)


StrictLoader.add_constructor("tag:yaml.org,2002:int", StrictLoader.construct_yaml_int)


class _YamlRefusal(Exception):
    """A YAML construct :class:`StrictLoader` refuses, with where it is."""

    def __init__(self, message: str, mark: Any):
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        super().__init__(f"{message}{where}")


def load_yaml(text: str) -> Any:
    """Parse task-file YAML with :class:`StrictLoader`; raises ``yaml.YAMLError`` or
    ``_YamlRefusal``."""
    loader = StrictLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def read_task_yaml(path: str | os.PathLike[str]) -> Any:
    """The parsed YAML of a task file; a ConfigError naming the file when it is missing,
    unreadable, malformed or refused by :class:`StrictLoader`."""
    path = Path(path)
    if path.is_dir():
        raise ConfigError("is a folder, not a task file", str(path))
    if not path.is_file():
        raise ConfigError("task file does not exist", str(path))
    try:
        return load_yaml(path.read_text())
    except _YamlRefusal as exc:
        raise ConfigError(str(exc), str(path)) from None
    except RecursionError:
        raise ConfigError(f"nested deeper than {MAX_YAML_DEPTH} levels", str(path)) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"malformed YAML{where}: {problem}", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read: {exc}", str(path)) from None
