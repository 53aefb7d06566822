#!/usr/bin/env python
"""Write docs/task-file.md, the task-file reference, from the schema itself.

    python scripts/docs_reference.py            # rewrite docs/task-file.md
    python scripts/docs_reference.py --check    # exit 1 when the committed page is stale

The page is the narrative of docs/includes/task-file-intro.md followed by one table per
section of ``mmplan.config.TaskFile.model_json_schema()`` (field, type, default,
description), sections chosen by ``type`` one table per member, and one table per
registered platform plugin (``mmplan.platforms.PLATFORMS``, each plugin's ``Config``).
Only those public names are used, so the script survives a reorganisation of the schema's
modules; tests/test_docs_reference.py fails when the committed page differs from its output.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "task-file.md"
INTRO = ROOT / "docs" / "includes" / "task-file-intro.md"


def anchor(name: str) -> str:
    """The heading id of a schema definition's section."""
    return "schema-" + name.lower()


def ref_name(schema: dict) -> str | None:
    ref = schema.get("$ref")
    return ref.rsplit("/", 1)[-1] if ref else None


def type_text(schema: dict) -> str:
    """A field's type in a few words, with links to the sections of nested definitions."""
    name = ref_name(schema)
    if name:
        return f"[{name}](#{anchor(name)})"
    for key in ("anyOf", "oneOf"):
        if key in schema:
            return " | ".join(type_text(s) for s in schema[key])
    if "const" in schema:
        return f"`{json.dumps(schema['const'])}`"
    if "enum" in schema:
        return " | ".join(f"`{json.dumps(v)}`" for v in schema["enum"])
    kind = schema.get("type", "any")
    if kind == "array":
        if "prefixItems" in schema:
            return "[" + ", ".join(type_text(s) for s in schema["prefixItems"]) + "]"
        return "list of " + type_text(schema.get("items", {}))
    if kind == "object" and "additionalProperties" in schema:
        return "mapping to " + type_text(schema["additionalProperties"])
    bounds = [
        f"{op} {schema[key]}"
        for key, op in (
            ("exclusiveMinimum", ">"),
            ("minimum", ">="),
            ("exclusiveMaximum", "<"),
            ("maximum", "<="),
        )
        if key in schema
    ]
    return kind + (f" ({', '.join(bounds)})" if bounds else "")


def default_text(name: str, schema: dict, required: list[str]) -> str:
    if name in required:
        return "required"
    if "default" not in schema:
        return "optional"
    return f"`{json.dumps(schema['default'])}`"


def prose(text: str) -> str:
    """A docstring or description as Markdown: one line, ``code`` and :role:`x` as `x`."""
    text = re.sub(r":\w+:`~?([^`]+)`", r"`\1`", " ".join(text.split()))
    return text.replace("``", "`")


def cell(text: str) -> str:
    return prose(text).replace("|", "\\|")


def nested(schema: dict) -> list[str]:
    """The definitions a field refers to, in order."""
    name = ref_name(schema)
    if name:
        return [name]
    found = []
    for key in ("anyOf", "oneOf", "prefixItems"):
        for sub in schema.get(key, []):
            found += nested(sub)
    for key in ("items", "additionalProperties"):
        if isinstance(schema.get(key), dict):
            found += nested(schema[key])
    return found


def section(name: str, schema: dict, where: str, level: int) -> list[str]:
    """One definition's heading, description and field table."""
    kind = schema.get("properties", {}).get("type", {}).get("const")
    title = (where if " " in where else f"`{where}`") + (f", type `{kind}`" if kind else "")
    lines = [f"{'#' * level} {title} {{#{anchor(name)}}}", ""]
    if schema.get("description"):
        lines += [prose(schema["description"]), ""]
    lines += [
        f"Schema `{name}`.",
        "",
        "| key | type | default | description |",
        "|---|---|---|---|",
    ]
    required = schema.get("required", [])
    for key, field in schema.get("properties", {}).items():
        lines.append(
            f"| `{key}` | {cell(type_text(field))} | "
            f"{cell(default_text(key, field, required))} | "
            f"{cell(field.get('description', ''))} |"
        )
    return lines + [""]


def walk(defs: dict, name: str, where: str, level: int, done: set[str]) -> list[str]:
    """The section of ``name`` and then those of the definitions it refers to."""
    if name in done:
        return []
    done.add(name)
    schema = defs[name]
    lines = section(name, schema, where, level)
    for key, field in schema.get("properties", {}).items():
        for sub in nested(field):
            lines += walk(defs, sub, f"{where}.{key}", level + 1, done)
    return lines


def render() -> str:
    """The whole page."""
    from mmplan.config import task_file_schema
    from mmplan.platforms import PLATFORMS

    schema = task_file_schema()
    defs = dict(schema.get("$defs", {}))
    for plugin in PLATFORMS.values():
        plugin_schema = plugin.Config.model_json_schema()
        defs.update(plugin_schema.pop("$defs", {}))
        defs.setdefault(plugin.Config.__name__, plugin_schema)
    lines = [
        "<!-- Generated by scripts/docs_reference.py from mmplan.config.TaskFile and",
        "     mmplan.platforms.PLATFORMS: edit docs/includes/task-file-intro.md or the",
        "     schema's descriptions, then run `python scripts/docs_reference.py`. -->",
        "",
        "# Task files",
        "",
        INTRO.read_text().rstrip(),
        "",
        "## Reference",
        "",
        "Every key of a task file, generated from the schema. *required*: the key must "
        "be given; *optional*: a section whose keys all have defaults (its table gives them); "
        "`null`: left out, the value is derived when the robot is built. "
        "Numbers may be written as arithmetic of `pi`.",
        "",
    ]
    lines += section(
        "TaskFile",
        {**schema, "description": "The whole task file: its sections."},
        "the whole file",
        3,
    )
    lines += [
        "### Platform plugins",
        "",
        "`platform.type` picks one of the registered plugins (`mmplan.platforms.PLATFORMS`):",
        "",
        "| `platform.type` | plugin | schema |",
        "|---|---|---|",
    ]
    for type_name, plugin in PLATFORMS.items():
        config = plugin.Config.__name__
        lines.append(f"| `{type_name}` | `{plugin.__name__}` | [{config}](#{anchor(config)}) |")
    lines.append("")
    done: set[str] = set()
    for plugin in PLATFORMS.values():
        lines += walk(defs, plugin.Config.__name__, "platform", 3, done)
    for key, field in schema["properties"].items():
        for sub in nested(field):
            lines += walk(defs, sub, key, 3, done)
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the page is stale")
    args = parser.parse_args(argv)
    text = render()
    if args.check:
        if not PAGE.exists() or PAGE.read_text() != text:
            print(f"{PAGE.relative_to(ROOT)} is stale: run python scripts/docs_reference.py")
            return 1
        return 0
    PAGE.write_text(text)
    print(f"wrote {PAGE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
