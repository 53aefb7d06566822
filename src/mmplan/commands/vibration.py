"""``mmplan vibration A.yaml [B.yaml ...] --out DIR``: execute plans on a compliant model.

Each argument is a task file (planned first), a ``mmplan run`` folder (its
``trajectory.csv`` and ``config.resolved.yaml``) or a ``mmplan compare`` folder (its
runs). Every plan is executed on the URDF's rigid-body model with compliant chassis
coordinates (:mod:`mmplan.vibration`), and DIR gets ``vibration.json``
(``{"runs": [{"name", "generator", "window_s", "ee_vibration_rms_m",
"ee_vibration_peak_m", "dominant_frequency_hz", ...}]}``), one ``<run>/vibration.csv``
per run, ``figures/vibration_time.png`` and ``figures/vibration_psd.png`` (both runs
overlaid) and ``report.html``. Everything is validated and the compliant models built
before any planning; a dynamic divergence is reported (exit 3) with the samples up to it.

DIR is built all-or-nothing (:func:`mmplan.output.output_folder`, locked from before
the planning): an error, Ctrl-C, SIGTERM or a second mmplan on DIR leaves an older DIR
exactly as it was. DIR may not hold one of the inputs (it is replaced whole).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import __version__
from ..comparison import stage_window
from ..config import dump_resolved
from ..exceptions import MmplanError, RunFileError
from ..output import output_folder, write_atomic
from ..vibration.execute import (
    check_settings,
    compliant_model,
    execute,
    modes_hz,
    plan_of_run_folder,
    plan_of_task_file,
)
from ..vibration.metrics import vibration_metrics
from ..vibration.report import render_vibration_report
from .common import (
    EXIT_DIVERGED,
    EXIT_OK,
    check_out_dir,
    format_value,
    load_planner,
    unique_labels,
)

MANIFEST = "vibration.json"
REPORT = "report.html"
FIGURES = "figures"
CSV = "vibration.csv"


@dataclass
class VibrationEntry:
    """One executed run: its label, generator, dynamic run, metrics and JSON entry."""

    label: str
    generator: str
    dynamic: Any  # mmplan.vibration.DynamicRun
    metrics: dict[str, Any]
    entry: dict[str, Any]


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = sub.add_parser(
        "vibration",
        help="execute plans on a compliant model; end-effector vibration, spectra, report",
        description="Execute each plan (a task file, or a 'mmplan run' folder) on the URDF's "
        "rigid-body model with compliant chassis heave/roll/pitch on a rough floor, and "
        "report the end-effector vibration (vibration.json, CSV, figures, report.html).",
    )
    parser.add_argument(
        "inputs", type=Path, nargs="+", metavar="INPUT", help="task files or run folders"
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="output folder (default: out/vibration)"
    )
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def run(args: argparse.Namespace) -> int:
    out = check_out_dir(args.out or Path("out") / "vibration")
    sources = expand_inputs([Path(p) for p in args.inputs])
    # read and check every input (task files, run folders) before planning anything
    tasks = {i: load_planner(p) for i, p in enumerate(sources) if not p.is_dir()}
    names = [
        tasks[i][0].config.name or p.stem if i in tasks else p.name for i, p in enumerate(sources)
    ]
    labels = unique_labels(names)
    folders = {i: plan_of_run_folder(p, labels[i]) for i, p in enumerate(sources) if i not in tasks}
    for loaded, planner in tasks.values():
        check_settings(loaded, planner.dt, planner.duration, planner.model.nv)
        compliant_model(loaded, planner, planner.q0)
    models = {}
    for i, item in folders.items():
        times = item.plan.times
        step = float(times[1] - times[0]) if len(times) > 1 else 1.0
        check_settings(item.loaded, step, float(times[-1]), item.planner.model.nv)
        models[i] = compliant_model(item.loaded, item.planner, item.plan.q[0])
    with output_folder(out, inputs=sources) as folder:  # all-or-nothing: see mmplan.output
        built = []
        for i in range(len(sources)):
            if i in tasks:
                if not args.quiet:
                    print(f"planning {labels[i]} ...", file=sys.stderr)
                item = plan_of_task_file(labels[i], *tasks[i])
                model = compliant_model(item.loaded, item.planner, item.plan.q[0])
            else:
                item, model = folders[i], models[i]
            built.append((item, model))
        window = stage_window([p.series for p, _ in built])
        entries = []
        for planned_run, model in built:
            entries.append(execute_one(planned_run, model, (window.start_s, window.end_s)))
        write_outputs(folder, entries, window, [dump_resolved(p.loaded) for p, _ in built])
    if not args.quiet:
        print_table(entries)
        print(f"wrote {out / REPORT}, {out / MANIFEST}, figures in {out / FIGURES}")
    failed = [e for e in entries if e.entry["status"] != "ok"]
    for e in failed:
        print(f"error: {e.label}: {e.entry['message']}", file=sys.stderr)
    return EXIT_DIVERGED if failed else EXIT_OK


def expand_inputs(paths: list[Path]) -> list[Path]:
    """Task files and run folders as given; a ``mmplan compare`` folder (``compare.json``,
    no ``trajectory.csv``) stands for its run folders, in its order."""
    out: list[Path] = []
    for path in paths:
        if not path.exists():
            raise MmplanError(f"{path}: no such task file or run folder")
        manifest = path / "compare.json"
        if path.is_dir() and manifest.is_file() and not (path / "trajectory.csv").is_file():
            try:
                runs = json.loads(manifest.read_text())["runs"]
                out += [path / str(run["dir"]) for run in runs]
            except (ValueError, KeyError, TypeError) as exc:
                raise RunFileError(manifest, f"is not a compare manifest ({exc})") from None
        else:
            out.append(path)
    return out


def execute_one(planned, model, window: tuple[float, float]) -> VibrationEntry:
    """Execute one plan and build its ``vibration.json`` entry."""
    started = time.perf_counter()
    dynamic = execute(planned, model)
    wall = time.perf_counter() - started
    end = float(dynamic.t[-1]) if len(dynamic.t) else 0.0
    run_window = (min(window[0], end), min(window[1], end))
    metrics = vibration_metrics(dynamic.t, dynamic.deviation, run_window, dynamic.dt)
    cfg = planned.loaded.config.vibration
    forces = dynamic.forces
    lift = float(np.count_nonzero(np.any(forces < 0, axis=1)) * dynamic.dt)
    entry: dict[str, Any] = {
        "name": planned.label,
        "generator": str(planned.summary.get("generator", planned.loaded.config.generator.type)),
        "source": planned.source,
        "window_s": [run_window[0], run_window[1]],
        **metrics,
        "status": dynamic.status,
        "message": dynamic.message,
        "diverged_at": dynamic.diverged_at,
        "plan_status": str(planned.summary.get("status", "ok")),
        "dt_s": dynamic.dt,
        "steps": max(len(dynamic.t) - 1, 0),
        "wall_time_s": wall,
        "excitation": {"floor": cfg.floor.enabled, "inertial": cfg.inertial},
        "floor_seed": cfg.floor.seed,
        "coordinates": [*model.coordinates, *model.mount_coordinates],
        "q_c_start": dynamic.q_c_start.tolist(),
        "ee_sag_m": dynamic.ee_offset.tolist(),
        "supported_mass_kg": model.supported_mass,
        "modes_hz": modes_hz(model, planned.plan.q[0], dynamic.q_c_start),
        "contact_force_min_n": float(forces.min()) if forces.size else None,
        "lift_off_s": lift,
        "contacts": [
            {
                "name": c.name,
                "point_m": c.point.tolist(),
                "stiffness_n_per_m": c.stiffness,
                "damping_n_s_per_m": c.damping,
                "wheel": c.wheel >= 0,
            }
            for c in model.contacts
        ],
        "csv": f"{planned.label}/{CSV}",
    }
    entry = _finite(entry)
    return VibrationEntry(planned.label, entry["generator"], dynamic, metrics, entry)


def _finite(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become None (never a NaN in an output)."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def time_series_csv(entry: VibrationEntry, contact_names: list[str]) -> str:
    """``vibration.csv``: t, compliant coordinates and rates, the vibration u (x, y, z,
    norm) [m], and each contact's force [N] and floor height [m]."""
    d = entry.dynamic
    coords = entry.entry["coordinates"]
    names = ["t", *coords, *(f"{c}_dot" for c in coords), "u_x", "u_y", "u_z", "u_norm"]
    names += [f"force_{c}" for c in contact_names] + [f"floor_{c}" for c in contact_names]
    table = np.column_stack(
        [d.t, d.q_c, d.v_c, d.deviation, np.linalg.norm(d.deviation, axis=1), d.forces, d.floor]
    )
    lines = [",".join(names)]
    lines += [",".join(f"{v:.9g}" for v in row) for row in table]
    return "\n".join(lines) + "\n"


def write_outputs(out: Path, entries: list[VibrationEntry], window, configs: list[str]) -> None:
    """CSV per run, figures, ``report.html`` and ``vibration.json`` (written last)."""
    from ..figures.export import render
    from ..vibration.figures import vibration_figures

    for e in entries:
        contacts = [c["name"] for c in e.entry["contacts"]]
        write_atomic(out / e.label / CSV, time_series_csv(e, contacts))
    figures = vibration_figures(entries, (window.start_s, window.end_s))
    png = {}
    for name, figure in figures.items():
        png[name] = render(figure, "png")
        write_atomic(out / FIGURES / f"{name}.png", png[name])
    html = render_vibration_report(
        [e.entry for e in entries], configs, png, window.reason, __version__
    )
    write_atomic(out / REPORT, html)
    manifest = {
        "mmplan": __version__,
        "window": {"start_s": window.start_s, "end_s": window.end_s, "reason": window.reason},
        "runs": [e.entry for e in entries],
    }
    write_atomic(out / MANIFEST, json.dumps(manifest, indent=2, allow_nan=False) + "\n")


PRINT_KEYS = (
    "status",
    "generator",
    "ee_vibration_rms_m",
    "ee_vibration_peak_m",
    "ee_vibration_std_m",
    "dominant_frequency_hz",
    "ee_vibration_rms_whole_m",
    "contact_force_min_n",
    "wall_time_s",
)


def print_table(entries: list[VibrationEntry]) -> None:
    """Key vibration metrics side by side on stdout."""
    width = max(len(k) for k in PRINT_KEYS)
    col = max(12, *(len(e.label) for e in entries))
    print(f"  {'':<{width}}  " + "  ".join(f"{e.label:>{col}}" for e in entries))
    for key in PRINT_KEYS:
        values = "  ".join(f"{format_value(e.entry.get(key)):>{col}}" for e in entries)
        print(f"  {key:<{width}}  {values}")
