"""One dynamic execution from a task file or a ``run`` folder: the data path of
``mmplan vibration`` (task file -> Planner -> plan -> compliant model -> DynamicRun).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..config import LoadedTaskFile
from ..exceptions import ConfigError, MmplanError, RunFileError, VibrationModelError
from ..planner import Planner
from ..run_folder import RESOLVED_CONFIG, load_run_dir, plan_and_summarize
from ..series import RunSeries
from .compliant import CompliantModel, WheelSpec
from .floor import FloorSpectrum, floor_profiles
from .simulate import DIVERGENCE_BOUND, DynamicRun, Plan, simulate


@dataclass
class PlannedRun:
    """A plan to execute: its task file, planner, samples, summary and plotted series."""

    label: str
    loaded: LoadedTaskFile
    planner: Planner
    plan: Plan
    summary: dict[str, Any]
    series: RunSeries
    source: str


def plan_of_task_file(label: str, loaded: LoadedTaskFile, planner: Planner) -> PlannedRun:
    """Plan a task file (:func:`mmplan.run_folder.plan_and_summarize`) and keep what the
    dynamic execution needs."""
    result, summary = plan_and_summarize(loaded, planner)
    series = RunSeries.from_result(result, summary, loaded.config, label)
    plan = Plan(result.t, result.q, result.q_dot, result.q_ddot, *planar_indices(loaded, planner))
    return PlannedRun(label, loaded, planner, plan, summary, series, str(loaded.path))


def plan_of_run_folder(directory: Path, label: str | None = None) -> PlannedRun:
    """Read a ``mmplan run`` folder (its ``config.resolved.yaml`` is required)."""
    config = directory / RESOLVED_CONFIG
    if not config.is_file():
        raise RunFileError(
            config, "missing: a run folder needs the config.resolved.yaml that 'mmplan run' writes"
        )
    saved = load_run_dir(directory, label=label)
    plan = Plan(saved.table[:, 0], *saved.motion(), *planar_indices(saved.loaded, saved.planner))
    name = label or saved.series.label
    return PlannedRun(
        name, saved.loaded, saved.planner, plan, dict(saved.summary), saved.series, str(directory)
    )


def planar_indices(loaded: LoadedTaskFile, planner: Planner) -> tuple[int, int, int]:
    """Indices in ``q`` of the platform's ``x``, ``y``, ``theta`` coordinates."""
    x, y, theta = (int(i) for i in planner.platform.planar_indices)
    return x, y, theta


def wheel_specs(planner: Planner) -> list[WheelSpec]:
    """The platform's wheel contacts (its plugin's ``wheel_contacts``): a wheel rolls
    (floor read at ``r phi``) when its body's joint is one of the platform's wheel
    coordinates and its contact neither slides nor skids (all 3 directions constrained:
    then ``r |phi'|`` is the contact's ground speed). A mecanum wheel's contact also
    slides along its rollers (one constrained direction; ``phi' = 0`` on a diagonal
    drive), so its floor is read at the contact's path length, as a caster's. A plugin
    that lists no contacts gives none (the task file's ``vibration.contacts`` and
    ``casters`` must then hold the chassis)."""
    platform = planner.platform
    wheels = {planner.model.coordinate_names[i] for i in platform.wheel_indices}
    try:
        contacts = platform.wheel_contacts()
    except NotImplementedError:  # a plugin without them: vibration.contacts / casters
        return []
    return [
        WheelSpec(
            c.body,
            np.asarray(c.centre, dtype=float),
            float(c.radius),
            c.body in wheels and np.asarray(c.directions).reshape(-1, 3).shape[0] == 3,
        )
        for c in contacts
    ]


def compliant_model(
    loaded: LoadedTaskFile, planner: Planner, q_start: np.ndarray
) -> CompliantModel:
    """The compliant model of a task file's ``vibration`` section at the plan's start
    ``q_start`` (n_a,); errors name the key."""
    cfg = loaded.config.vibration
    path = str(loaded.path) if loaded.path else None
    try:
        compliant = CompliantModel(
            planner.model, loaded.config.platform.theta, wheel_specs(planner), q_start, cfg, path
        )
    except VibrationModelError:
        raise
    except MmplanError as exc:
        raise ConfigError(str(exc), path, "vibration") from None
    check_resolution(compliant, q_start, cfg.dt, path)
    return compliant


#: Fewest integration steps per period of the compliant model's highest mode.
STEPS_PER_PERIOD = 10


def check_resolution(
    model: CompliantModel, q_start: np.ndarray, dt: float, path: str | None = None
) -> None:
    """Refuse a compliant model that ``dt`` [s] cannot integrate meaningfully: its static
    sag at ``q_start`` (n_a,) already beyond the springs' range (|q_c| >=
    :data:`~mmplan.vibration.simulate.DIVERGENCE_BOUND`: springs far too soft), or its
    highest undamped mode ``f`` with fewer than :data:`STEPS_PER_PERIOD` steps a period
    (``f dt > 1/10``: springs too stiff for ``dt``; the implicit midpoint rule stays
    stable there, but its frequency error ``(2 pi f dt)^2 / 24`` passes 1.6 % and a mode
    above ``1/(2 dt)`` is not seen at all). ConfigError naming the key."""
    try:
        q_eq = model.static_equilibrium(q_start)
    except MmplanError as exc:
        raise ConfigError(str(exc), path, "vibration.stiffness") from None
    sag = float(np.max(np.abs(q_eq))) if q_eq.size else 0.0
    if not sag < DIVERGENCE_BOUND:
        raise ConfigError(
            f"the chassis' static sag at the start, |q_c| = {sag:.3g}, is beyond the "
            f"springs' range {DIVERGENCE_BOUND:g}: the contact (or mount) springs are far "
            "too soft for the robot's weight",
            path,
            "vibration.stiffness",
        )
    highest = max(modes_hz(model, q_start, q_eq), default=0.0)
    if highest * dt > 1.0 / STEPS_PER_PERIOD:
        raise ConfigError(
            f"{dt:g} s is too coarse for the compliant model's highest mode, {highest:.4g} Hz "
            f"(at least {STEPS_PER_PERIOD} steps a period: vibration.dt <= "
            f"{1.0 / (STEPS_PER_PERIOD * highest):.3g} s), or soften vibration.stiffness / "
            "vibration.mount.stiffness",
            path,
            "vibration.dt",
        )


#: Largest set of fine-step arrays a dynamic execution may hold [bytes].
MAX_DYNAMIC_BYTES = 2 * 2**30


def check_settings(
    loaded: LoadedTaskFile, plan_dt: float, duration: float | None = None, n_a: int = 0
) -> None:
    """Numbers of a ``vibration`` section that pydantic alone cannot check (``plan_dt``
    the plan's sample step [s]; ``duration`` [s] and ``n_a`` coordinates for the size of
    the fine-step arrays, about ``(6 n_a + 3 C + 3 n_c + 16)`` floats per step)."""
    cfg = loaded.config.vibration
    path = str(loaded.path) if loaded.path else None
    if cfg.dt > plan_dt + 1e-12:
        raise ConfigError(f"{cfg.dt:g} s exceeds the plan's dt {plan_dt:g} s", path, "vibration.dt")
    if duration is not None:
        steps = duration / cfg.dt
        stored = steps * (6 * n_a + 3 * 8 + 3 * 5 + 16) * 8
        if stored > MAX_DYNAMIC_BYTES:
            raise ConfigError(
                f"{steps:.3g} steps of {cfg.dt:g} s would need {stored / 2**30:.1f} GiB (at "
                f"most {MAX_DYNAMIC_BYTES / 2**30:.0f} GiB): use a larger vibration.dt or a "
                "shorter run",
                path,
                "vibration.dt",
            )
    floor = cfg.floor
    if floor.wavelength_min >= floor.wavelength_max:
        raise ConfigError(
            f"{floor.wavelength_min:g} m is not below wavelength_max {floor.wavelength_max:g} m",
            path,
            "vibration.floor.wavelength_min",
        )
    if floor.length < floor.wavelength_max:
        raise ConfigError(
            f"{floor.length:g} m is shorter than wavelength_max {floor.wavelength_max:g} m",
            path,
            "vibration.floor.length",
        )


def spectrum_of(cfg) -> FloorSpectrum:
    """:class:`FloorSpectrum` of a ``vibration.floor`` section."""
    return FloorSpectrum(
        cfg.roughness,
        cfg.reference_wavenumber,
        cfg.waviness,
        cfg.wavelength_min,
        cfg.wavelength_max,
        cfg.length,
    )


def execute(run: PlannedRun, model: CompliantModel) -> DynamicRun:
    """The dynamic execution of ``run`` on ``model`` with its task file's settings."""
    cfg = run.loaded.config.vibration
    profiles = (
        floor_profiles(spectrum_of(cfg.floor), cfg.floor.seed, len(model.contacts))
        if cfg.floor.enabled
        else None
    )
    frame = run.loaded.config.task.frame
    return simulate(model, run.plan, frame, cfg.dt, profiles, cfg.inertial)


def modes_hz(model: CompliantModel, q_a: np.ndarray, q_c: np.ndarray) -> list[float]:
    """Undamped natural frequencies [Hz] of the compliant coordinates at ``(q_a, q_c)``:
    ``sqrt(eig(M_cc^-1 G^T K G)) / 2 pi`` (contact stiffness only), ascending."""
    M = model.mass_matrix_cc(model.configuration(q_a, q_c))
    _, G = model.contact_kinematics(q_c)
    K = G.T @ (model.k[:, None] * G) + np.diag(model.joint_k)
    values = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return sorted(float(math.sqrt(max(v, 0.0)) / (2 * math.pi)) for v in values)
