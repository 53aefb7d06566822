"""Points of a sweep as task files: the base file with the swept keys set, validated
like a task file, and keyed by a content hash of the resolved file.

The hash is the SHA-256 of :func:`resolved_text` (the resolved task file with every
default filled and the robot's path absolute, without the ``# resolved from`` line), so
two points that resolve to the same file are the same run, wherever they came from, and
a finished point is recognised when the sweep is run again.
"""

from __future__ import annotations

import copy
import hashlib
import json
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..config import LoadedTaskFile, load_task_file, resolved_data, validate_task_data
from ..exceptions import ConfigError, MmplanError, SweepError
from ..yaml_text import dump_plain
from .worker import cached_model, cached_planner

#: Hex digits of the SHA-256 kept as a point's key (64 bits: no collision in practice).
HASH_CHARS = 16


@dataclass(frozen=True)
class Point:
    """One point of a sweep.

    Attributes:
        index: Position in the sweep (0-based; the order of the product or the draws).
        params: ``{key: value}`` of the swept keys.
        key: Content hash of the resolved task file (:data:`HASH_CHARS` hex digits).
        text: The resolved task file (YAML) the run uses.
        sections: JSON of the top-level sections ``text`` writes for this point alone
            (``{name: value}``, the values whose YAML ``text`` holds), so that a worker
            validates them without parsing that YAML
            (:func:`~mmplan.sweep.worker.load_point`); empty where the robot section
            changes (its paths are resolved in ``text`` only).
    """

    index: int
    params: dict[str, Any]
    key: str
    text: str
    sections: str = ""


def read_base(path: Path) -> tuple[dict[str, Any], LoadedTaskFile]:
    """The base task file as a mapping and validated (its errors name the file and key)."""
    loaded = load_task_file(path)  # the base file itself must be valid
    data = yaml.safe_load(Path(path).read_text())
    if not isinstance(data, dict):  # load_task_file refused it already; for type checkers
        raise ConfigError("expected a mapping of sections", str(path))
    return data, loaded


def set_key(data: dict[str, Any], key: str, value: Any) -> None:
    """Set dotted ``key`` in nested mapping ``data`` (missing sections are created); a
    value in the way (``generator.gamma.x`` with a number at ``generator.gamma``) is a
    SweepError naming it."""
    parts = key.split(".")
    node = data
    for depth, part in enumerate(parts[:-1]):
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        if not isinstance(child, dict):
            inner = ".".join(parts[: depth + 1])
            raise SweepError(f"--set {key}: {inner} is a value ({child!r}), not a section")
        node = child
    node[parts[-1]] = copy.deepcopy(value)


def resolved_text(loaded: LoadedTaskFile, sections: dict[str, str] | None = None) -> str:
    """The resolved task file of :func:`mmplan.config.dump_resolved` without its
    ``# resolved from`` header (the text that is hashed and run). ``sections``: YAML of
    top-level sections already written, by their JSON (the YAML of a mapping is that of
    its entries one after the other), so the points of a sweep write only the sections
    they change."""
    if sections is None:
        return dump_plain(resolved_data(loaded))
    data = loaded.config.model_dump(mode="json")
    # the robot's paths are made absolute (files looked up) once per robot section
    robot = json.dumps(["robot as given", str(loaded.path), data["robot"]])
    if robot not in sections:
        sections[robot] = _section_yaml("robot", resolved_data(loaded)["robot"])
    parts = []
    for name, value in data.items():
        if name == "robot":
            parts.append(sections[robot])
            continue
        key = json.dumps([name, value])
        text = sections.get(key)
        if text is None:
            text = sections[key] = _section_yaml(name, value)
        parts.append(text)
    return "".join(parts)


def section_texts(loaded: LoadedTaskFile) -> dict[str, str]:
    """The YAML of each top-level section of :func:`resolved_text` of ``loaded``, by name,
    in the file's order."""
    resolved = resolved_data(loaded)
    return {name: _section_yaml(name, value) for name, value in resolved.items()}


def point_text(loaded: LoadedTaskFile, base: dict[str, str], changed: set[str]) -> tuple[str, str]:
    """:func:`resolved_text` of a point whose sections other than ``changed`` are those
    of the task file ``base`` holds the texts of (:func:`section_texts`; the same
    validated sections, so the same text): only ``changed`` ones are written. Returns
    ``(text, sections)``: ``sections`` the JSON of the values written
    (:attr:`Point.sections`), empty where the robot section changes."""
    if "robot" in changed:
        return resolved_text(loaded), ""  # its paths are resolved afresh
    dump = loaded.config.model_dump(mode="json", include=changed)
    text = "".join(
        _section_yaml(name, dump[name]) if name in changed else text for name, text in base.items()
    )
    return text, json.dumps({name: dump[name] for name in base if name in changed})


def _section_yaml(name: str, value: Any) -> str:
    return dump_plain({name: value})


def content_key(text: str) -> str:
    """The point key: the first :data:`HASH_CHARS` hex digits of SHA-256(``text``)."""
    return hashlib.sha256(text.encode()).hexdigest()[:HASH_CHARS]


def build_points(
    path: Path,
    points: list[dict[str, Any]],
    progress: Callable[[int, int], None] | None = None,
) -> list[Point]:
    """Validate every point as a task file (the base file once, then each point in the
    sections it sets) and build its planner (as ``mmplan validate`` does) before
    anything runs: a bad key or value raises SweepError naming the task
    file, the key and the point's ``--set`` values. ``progress(done, total)``: called
    after each point."""
    base, base_loaded = read_base(path)
    loaded_path = Path(path).resolve()
    texts = section_texts(LoadedTaskFile(base_loaded.config, loaded_path))
    built = []
    for index, params in enumerate(points):
        data = point_data(base, params)
        changed = {key.split(".")[0] for key in params}
        known = {k: getattr(base_loaded.config, k) for k in base if k not in changed}
        where = ", ".join(f"{k}={_show(v)}" for k, v in params.items())
        try:
            loaded = LoadedTaskFile(validate_task_data(data, str(path), known), loaded_path)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # geometry notes: printed once by the caller
                cached_planner(loaded, _model(loaded))
        except MmplanError as exc:
            raise SweepError(f"point {index} ({where}): {exc}") from None
        text, sections = point_text(loaded, texts, changed)
        built.append(Point(index, dict(params), content_key(text), text, sections))
        if progress is not None:
            progress(index + 1, len(points))
    return built


def point_data(base: dict[str, Any], params: dict[str, Any]) -> dict[str, Any]:
    """The task file ``base`` with the dotted keys of ``params`` set: the sections they
    change are copied, the others shared with ``base`` (validation does not change them)."""
    data = dict(base)
    for name in dict.fromkeys(key.split(".")[0] for key in params):
        if name in data:
            data[name] = copy.deepcopy(data[name])
    for key, value in params.items():
        set_key(data, key, value)
    return data


def _model(loaded: LoadedTaskFile) -> Any:
    """The robot model, built once per distinct ``robot`` section; None when it does not
    load (then :meth:`Planner.from_task_file` raises the error naming its key)."""
    try:
        return cached_model(loaded)
    except MmplanError:
        return None


def _show(value: Any) -> str:
    return repr(value) if isinstance(value, str) else str(value)
