"""Joint limits of a robot: the URDF's numbers (through Pinocchio's model) with a task
file's ``limits`` section applied."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from ..exceptions import ConfigError, JointNotFound
from ..model import RobotModel
from .config import LimitsConfig


def urdf_limits(model: RobotModel, free: Iterable[str] = ()) -> dict[str, list[float]]:
    """``name -> [lower, upper, velocity]`` of every coordinate from the URDF, mapped onto
    mmplan's unwrapped coordinates: continuous joints have no position limit, and the
    coordinates in ``free`` (the planar root ``x_c, y_c, theta``: virtual joints) none at
    all. A URDF range with ``lower >= upper`` or a velocity that is not positive counts
    as not given (``-inf, inf`` / ``inf``)."""
    free = set(free)
    pin_model = model.model
    out: dict[str, list[float]] = {}
    for joint_id in range(1, pin_model.njoints):
        joint = pin_model.joints[joint_id]
        if joint.nv != 1:
            continue
        name = pin_model.names[joint_id]
        lower, upper, velocity = -np.inf, np.inf, np.inf
        if name not in free:
            if joint.nq == 1:
                lo = float(pin_model.lowerPositionLimit[joint.idx_q])
                hi = float(pin_model.upperPositionLimit[joint.idx_q])
                if np.isfinite(lo) and np.isfinite(hi) and lo < hi:
                    lower, upper = lo, hi
            v = float(pin_model.velocityLimit[joint.idx_v])
            if np.isfinite(v) and v > 0:
                velocity = v
        out[name] = [lower, upper, velocity]
    return out


def joint_limit_fields(
    model: RobotModel,
    cfg: LimitsConfig,
    free: Iterable[str] = (),
    path: str | None = None,
    ranges: dict[str, tuple[float, float]] | None = None,
) -> dict[str, Any] | None:
    """The fields of :class:`~mmplan.limits.JointLimits` for ``model`` with the
    ``limits`` section ``cfg`` (:class:`mmplan.limits.config.LimitsConfig`); None when
    ``cfg.enabled`` is false. ``ranges``: position ranges the platform sets in place of
    the URDF's (a car's ``platform.steering_range``); the task file's ``limits.joints``
    still override them. Errors are ConfigErrors naming ``limits.<key>``."""
    if not cfg.enabled:
        return None
    table = urdf_limits(model, free)
    names = model.coordinate_names
    lower = np.array([table[n][0] for n in names])
    upper = np.array([table[n][1] for n in names])
    velocity = np.array([table[n][2] for n in names])
    acceleration = np.full(len(names), np.inf)
    sources = ["urdf"] * len(names)
    for name, (lo, hi) in (ranges or {}).items():
        i = model.index(name)
        lower[i], upper[i] = lo, hi
        sources[i] = "platform"
    for name, joint in cfg.joints.items():
        try:
            i = model.index(name)
        except JointNotFound as exc:
            raise ConfigError(str(exc), path, f"limits.joints.{name}") from None
        for field, array in (
            ("lower", lower),
            ("upper", upper),
            ("velocity", velocity),
            ("acceleration", acceleration),
        ):
            value = getattr(joint, field)
            if value is not None:
                array[i] = value
                sources[i] = "task file"
        if lower[i] > upper[i]:
            raise ConfigError(
                f"lower position limit {lower[i]:g} exceeds upper {upper[i]:g} (after the "
                "URDF's numbers)",
                path,
                f"limits.joints.{name}",
            )
    bounded = np.isfinite(lower) | np.isfinite(upper) | np.isfinite(velocity)
    defaulted = bounded & ~np.isfinite(acceleration)
    acceleration[defaulted] = cfg.acceleration
    for j in np.flatnonzero(defaulted).tolist():
        sources[j] += ", limits.acceleration"
    margin = float(cfg.margin)
    if margin > 0:
        finite = np.isfinite(lower) & np.isfinite(upper)
        narrow = finite & (upper - lower < 2 * margin)
        if np.any(narrow):
            i = int(np.flatnonzero(narrow)[0])
            raise ConfigError(
                f"margin {margin:g} leaves no range for '{names[i]}' [{lower[i]:g}, {upper[i]:g}]",
                path,
                "limits.margin",
            )
        lower = np.where(np.isfinite(lower), lower + margin, lower)
        upper = np.where(np.isfinite(upper), upper - margin, upper)
    return {
        "names": names,
        "lower": lower,
        "upper": upper,
        "velocity": velocity,
        "acceleration": acceleration,
        "margin": margin,
        "sources": tuple(sources),
    }


__all__ = ["joint_limit_fields", "urdf_limits"]
