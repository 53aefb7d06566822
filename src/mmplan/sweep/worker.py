"""What runs on a Dask worker: one point of a sweep, on a warm worker.

A worker process imports mmplan and loads the compiled kernels once
(:func:`warm_up`, run by the Dask worker plugin
:class:`mmplan.sweep.plugin.WarmUpPlugin` when the worker joins), and keeps each robot
model it built (:func:`cached_model`, keyed by the ``robot`` section), so a run costs
its integration and nothing else. Runs hold the GIL, so a worker has one thread and the
cluster one worker process per core.

:func:`run_point` never raises for a run that goes wrong: a diverged or singular run is a
row with its status and message, and any other error a row with status ``failed``.
"""

from __future__ import annotations

import dataclasses
import json
import time
import traceback
import warnings
from pathlib import Path
from typing import Any

import yaml

from ..built_base import BASE_SECTIONS
from ..config import LoadedTaskFile, dump_resolved, validate_task_data
from ..planner import Planner
from ..run_folder import plan_and_summarize, run_files

STATUS_FAILED = "failed"

#: libyaml's parser where PyYAML has it (a point's text is mmplan's own resolved YAML).
YAML_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

_MODELS: dict[str, Any] = {}
"""Robot models of this process, by the JSON of their ``robot`` section."""


def cached_model(loaded) -> Any:
    """The :class:`~mmplan.model.RobotModel` of ``loaded`` (:meth:`Planner.load_model
    <mmplan.planner.Planner.load_model>`), built once per process for each distinct
    ``robot`` and ``platform`` section (a model holds no state between runs: every
    evaluation recomputes its kinematics from ``q``)."""
    cfg = loaded.config
    key = json.dumps(
        [cfg.robot.model_dump(mode="json"), cfg.platform.model_dump(mode="json"), str(loaded.path)]
    )
    model = _MODELS.get(key)
    if model is None:
        model = _MODELS[key] = Planner.load_model(loaded)
    return model


_BASES: dict[str, Any] = {}
"""Platform, task and arm of this process (:class:`mmplan.built_base.BuiltBase`), by the
JSON of their sections (:data:`mmplan.built_base.BASE_SECTIONS`)."""

#: Most bases kept (a sweep over a base section builds a new one a point).
MAX_BASES = 16


def cached_planner(loaded, model: Any) -> Planner:
    """:meth:`Planner.from_task_file` of ``loaded`` on ``model``, reusing the platform,
    task and arm built for an earlier point with the same :data:`BASE_SECTIONS` (a sweep
    over generator, limits, simulation or initial-state keys builds only those)."""
    dump = loaded.config.model_dump(mode="json", include=set(BASE_SECTIONS))
    key = json.dumps([[dump.get(name) for name in BASE_SECTIONS], str(loaded.path)])
    base = _BASES.get(key) if model is not None else None
    planner = Planner.from_task_file(loaded, model=model, base=base)
    if base is None and planner.base is not None:
        if len(_BASES) >= MAX_BASES:
            _BASES.clear()
        _BASES[key] = planner.base
    return planner


def load_point(text: str, task_path: str | None, sections: str = ""):
    """The validated task file of a point's resolved YAML ``text`` (relative paths, if
    any are left, resolve against ``task_path``, the sweep's task file). Each top-level
    section of ``text`` (its lines from one at the margin to the next) is parsed and
    validated once per process: a point differs from the others in a few sections.
    ``sections``: JSON of the values of sections ``text`` writes
    (:attr:`~mmplan.sweep.points.Point.sections`), read in place of parsing their YAML
    (JSON's parser is some 20 times faster than PyYAML's on a section)."""
    where = task_path or "<sweep point>"
    data: dict[str, Any] = {}
    known: dict[str, Any] = {}
    fresh: dict[str, str] = {}
    given = json.loads(sections) if sections else {}
    chunks = _top_level_chunks(text)
    if not chunks:  # an empty text: refused as the whole file
        data = yaml.load(text, Loader=YAML_LOADER)
    for chunk in chunks:
        hit = _SECTIONS.get(chunk)
        if hit is not None:
            name, data[name], known[name] = hit
            continue
        name = chunk.split(":", 1)[0]
        if name in given and name not in data and chunk.startswith(name + ":\n"):
            data[name] = given[name]
            fresh[name] = chunk
            continue
        try:
            parsed = yaml.load(chunk, Loader=YAML_LOADER)
        except yaml.YAMLError:
            parsed = None  # not a section on its own: the whole text is read below
        if not (isinstance(parsed, dict) and len(parsed) == 1) or next(iter(parsed)) in data:
            data, known, fresh = yaml.load(text, Loader=YAML_LOADER), {}, {}  # not one per chunk
            break
        name, data[name] = next(iter(parsed.items()))
        fresh[name] = chunk
    config = validate_task_data(data, where, known, name_unknown_keys=False)  # client's check
    if len(_SECTIONS) > MAX_SECTIONS:
        _SECTIONS.clear()
    for name, chunk in fresh.items():
        _SECTIONS[chunk] = (name, data[name], getattr(config, name))
    return LoadedTaskFile(config, Path(task_path) if task_path else None)


_SECTIONS: dict[str, tuple[str, Any, Any]] = {}
"""This process's top-level sections of points, by their YAML text: ``(name, data,
validated section)``; a section a point shares with an earlier one is not parsed or
validated again."""

#: Most sections kept (a sweep over one key makes one new section a point).
MAX_SECTIONS = 4096


def _top_level_chunks(text: str) -> list[str]:
    """``text`` cut before each line that starts at the margin with a key (not a
    space, a list dash, a comment or a blank): one chunk per top-level section."""
    chunks: list[list[str]] = []
    for line in text.splitlines(keepends=True):
        if not chunks or line[:1] not in (" ", "-", "#", "\n", "\r", "\t"):
            chunks.append([])
        chunks[-1].append(line)
    return ["".join(lines) for lines in chunks]


def build_planner(text: str, task_path: str | None, sections: str = ""):
    """The planner of a point (:func:`load_point`), on this process's cached robot model."""
    loaded = load_point(text, task_path, sections)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # geometry notes were printed when validating
        return loaded, cached_planner(loaded, cached_model(loaded))


def run_point(
    text: str, task_path: str | None, keep_files: bool = False, sections: str = ""
) -> dict[str, Any]:
    """Plan one point (``sections``: as :func:`load_point`): ``{"summary": summary.json's
    dict (``config`` left out)}``, plus ``"files"``, the texts of the run folder's files
    (:func:`mmplan.run_folder.run_files`), with ``keep_files`` (written by the client,
    :func:`mmplan.run_folder.write_run_files`, so a remote worker needs no shared
    folder). An exception gives status ``failed`` and its message."""
    try:
        loaded, planner = build_planner(text, task_path, sections)
        result, summary = plan_and_summarize(loaded, planner, provenance=False)
        out: dict[str, Any] = {"summary": {k: v for k, v in summary.items() if k != "config"}}
        if keep_files:
            out["files"] = run_files(result, summary, dump_resolved(loaded), stream=False)
        return out
    except Exception as exc:  # a row, not a crash: the sweep goes on
        return failed(exc)


def failed(exc: BaseException) -> dict[str, Any]:
    """The outcome of a point that raised ``exc``: status ``failed``, ``Type: message``
    and the innermost frame, in ``summary``."""
    frames = traceback.extract_tb(exc.__traceback__)
    at = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    message = f"{type(exc).__name__}: {exc}{at}"
    return {"summary": {"status": STATUS_FAILED, "message": message}}


def warm_up(text: str, task_path: str | None) -> float:
    """Import mmplan, load the compiled kernels and build ``text``'s model in this
    process by running two steps of it; returns the wall time [s] it took."""
    start = time.perf_counter()
    _, planner = build_planner(text, task_path)
    dataclasses.replace(planner, duration=2 * planner.dt).run()
    return time.perf_counter() - start
