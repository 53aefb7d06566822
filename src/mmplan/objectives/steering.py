"""Steering toward the reference: a null-space acceleration on a car's steering angles.

Under Eq. (13) / (20) a car-like base keeps its steering angle: no task row and no
rolling row needs ``delta''``, so the minimum-norm solution leaves it at its start value
and the base drives arcs of one radius. This objective gives the steering coordinates
the curvature an unconstrained base would take toward the task, by pure pursuit
(Coulter, "Implementation of the pure pursuit path tracking algorithm", CMU-RI-TR-92-01,
1992) of the planar reference, within the steering range:

1. The target ``T``: the planar reference position ``d_xy = f_xy(q) - e_xy`` (the task
   frame's world position less the task error of its ``x``, ``y`` components; a
   component the task does not constrain is the frame's own coordinate).
2. The circle through the rear axle midpoint ``m`` (world ``m_w = (x_c, y_c) + R m``)
   tangent to the heading ``f`` that passes through ``T``: with ``r = R^T (T - m_w)``
   in the platform frame, its curvature is ``kappa = 2 (f x r) / |r|^2`` (``2 sin(alpha)
   / l``, ``alpha`` the bearing of ``T``, ``l = |r|``), with ``|r|^2`` kept at least
   ``lookahead^2`` so a target at the axle asks no infinite curvature.
3. The steering angles of that curvature, ``delta* = SteeringGeometry.angles(kappa)``
   (the exact inverse of the rows' instantaneous centre, :mod:`mmplan.platforms.steering`;
   for a bicycle ``delta* = atan(L kappa)``, ``L`` the wheelbase; the two Ackermann
   hinges meet the Ackermann condition), clipped to ``[lo + margin, hi - margin]``.
4. A critically damped PD acceleration on each steering coordinate ``j``::

       a_j = k_p (delta*_j - delta_j) - k_d delta_j',    a = 0 elsewhere,

   weight ``w(c) = 1`` at every switching value (the base must steer wherever it moves).
   With ``delta*`` frozen, ``a`` is ``-grad U - k_d delta'`` of the potential
   ``U = (k_p / 2) ||delta - delta*||^2``.

The null-space projection of Eq. (20) (METHOD.md, "Generator of Eq. (20): vibration
reduction") passes ``a`` unchanged where no row of ``[J; A]`` involves the steering
coordinates (the turntable with its axle through the pivot) and projects it onto the
Ackermann row otherwise; the joint limits (METHOD.md, "Joint bounds") keep the steering
angle and rate within the steering range and the URDF's velocity limit.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from ..exceptions import MmplanError
from ..kernels.generators import UPDATE_STEERING, WEIGHT_ONE
from ..model import RobotModel
from ..platforms.steering import SteeringGeometry, angle_of
from ..schema import NonNegativeReal, PositiveReal
from .objective import Objective, ObjectiveContext, ObjectiveSection


class SteeringConfig(ObjectiveSection):
    """``generator.objectives[i]`` of type ``steering``: steer a car-like base toward the
    reference (pure pursuit), weight 1; it drops out on a platform that does not steer."""

    type: Literal["steering"] = "steering"
    stiffness: PositiveReal = Field(4.0, description="k_p of the steering PD [1/s^2]")
    damping: PositiveReal = Field(4.0, description="k_d of the steering PD [1/s]")
    lookahead: PositiveReal = Field(0.5, description="smallest target distance [m]")
    margin: NonNegativeReal = Field(0.05, description="delta* inside the range by [rad]")


class Steering(Objective):
    """Pure-pursuit steering of a car-like base (module docstring).

    Args:
        geometry: The platform's :class:`~mmplan.platforms.steering.SteeringGeometry`.
        planar: Indices of ``x_c, y_c, theta`` in ``q``, (3,).
        nv: Number of coordinates.
        frame_id: Pinocchio id of the task frame.
        components: The task's component names (``x``, ``y`` give the target).
        stiffness, damping: ``k_p`` [1/s^2], ``k_d`` [1/s].
        lookahead: Smallest ``|r|`` [m] in the curvature.
        margin: ``delta*`` stays this far inside the steering range [rad].
    """

    type_name = "steering"
    Config = SteeringConfig

    def __init__(
        self,
        geometry: SteeringGeometry,
        planar: np.ndarray,
        nv: int,
        frame_id: int,
        components: tuple[str, ...],
        stiffness: float = 4.0,
        damping: float = 4.0,
        lookahead: float = 0.5,
        margin: float = 0.05,
    ):
        lo, hi = geometry.steering_range
        if not (stiffness > 0 and damping > 0 and lookahead > 0 and 0 <= margin < (hi - lo) / 2):
            raise MmplanError(
                f"steering: stiffness, damping, lookahead must be positive and margin in "
                f"[0, {(hi - lo) / 2:g}) rad, got {stiffness}, {damping}, {lookahead}, {margin}"
            )
        self.geometry = geometry
        self.indices = np.asarray(geometry.indices, dtype=int)
        self.ix, self.iy, self.itheta = (int(i) for i in planar)
        self.frame_id = frame_id
        self.target_rows = [
            (axis, components.index(name)) for axis, name in enumerate("xy") if name in components
        ]
        self.stiffness, self.damping = float(stiffness), float(damping)
        self.lookahead_sq = float(lookahead) ** 2
        self.bounds = (lo + margin, hi - margin)
        self.velocity_gain = np.zeros(nv)
        self.velocity_gain[self.indices] = -self.damping
        self._forward = tuple(float(v) for v in geometry.forward)
        self._point = tuple(float(v) for v in geometry.point)
        self._lines = tuple(
            (int(j), c) for j, c in zip(self.indices, geometry.coefficients(), strict=True)
        )

    def curvature(self, model: RobotModel, q: np.ndarray, error: np.ndarray) -> float:
        """``kappa`` [1/m] of the circle from ``m`` along the heading through the target
        (steps 1-2 of the module docstring) at the state of the last ``model.update``."""
        position = model.frame_placement(self.frame_id).translation
        target = [float(position[0]), float(position[1])]
        for axis, row in self.target_rows:
            target[axis] -= float(error[row])
        theta = float(q[self.itheta])
        c, s = math.cos(theta), math.sin(theta)
        mx, my = self._point
        dx = target[0] - (float(q[self.ix]) + c * mx - s * my)
        dy = target[1] - (float(q[self.iy]) + s * mx + c * my)
        rx, ry = c * dx + s * dy, -s * dx + c * dy  # R^T (T - m_w)
        f = self._forward
        return 2.0 * (f[0] * ry - f[1] * rx) / max(rx * rx + ry * ry, self.lookahead_sq)

    def target_angles(self, model: RobotModel, q: np.ndarray, error: np.ndarray) -> np.ndarray:
        """``delta*`` (s,) [rad], clipped to the range less the margin."""
        kappa = self.curvature(model, q, error)
        lo, hi = self.bounds
        return np.array([min(hi, max(lo, angle_of(kappa, *c))) for _, c in self._lines])

    def update(self, model, t, q, q_dot, error, error_rate, out) -> None:
        """``g = k_p (delta* - delta)`` on the steering coordinates into ``out``."""
        kappa = self.curvature(model, q, error)
        lo, hi = self.bounds
        k_p = self.stiffness
        for j, c in self._lines:
            out[j] = k_p * (min(hi, max(lo, angle_of(kappa, *c))) - q[j])
        return None

    def weight(self, c: float) -> float:
        return 1.0

    def kernel_form(self) -> tuple | None:
        """``g`` of :meth:`update` computed in the compiled call, weight 1: the codes,
        then the float and integer data of :func:`mmplan.kernels.steering.steering_update`."""
        cls = type(self)
        if (cls.update, cls.weight, cls.curvature) != (
            Steering.update,
            Steering.weight,
            Steering.curvature,
        ):
            return None
        floats = [self.stiffness, self.lookahead_sq, *self.bounds, *self._point, *self._forward]
        ints = [self.ix, self.iy, self.itheta, len(self.target_rows)]
        for axis, row in self.target_rows:
            ints += [axis, row]
        ints.append(len(self._lines))
        for j, coefficients in self._lines:
            ints.append(j)
            floats += coefficients
        return UPDATE_STEERING, WEIGHT_ONE, 0.0, floats, ints

    @classmethod
    def from_config(cls, cfg: ObjectiveSection, context: ObjectiveContext) -> Steering | None:
        """None on a platform without steering (:meth:`PlatformConstraint.steering_geometry`)."""
        geometry = context.platform.steering_geometry()
        if geometry is None:
            return None
        return cls(
            geometry,
            context.platform.planar_indices,
            context.model.nv,
            context.task.frame_id,
            tuple(context.task.component_names),
            stiffness=cfg.stiffness,  # type: ignore[attr-defined]
            damping=cfg.damping,  # type: ignore[attr-defined]
            lookahead=cfg.lookahead,  # type: ignore[attr-defined]
            margin=cfg.margin,  # type: ignore[attr-defined]
        )
