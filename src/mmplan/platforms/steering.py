"""Steering geometry of a steered platform: which steering angles make the base drive a
path of a given curvature (the inverse of the car-like rows' instantaneous centre).

In the platform frame the rear axle is the line through ``m`` along the unit ``a``
(pointing left; forward ``f = a x z``). The rear wheels' no-slip rows put the
instantaneous centre of rotation (ICR) on that line, at ``m + R a``; the path of ``m``
then has curvature ``kappa = 1/R = theta' / v`` (``v = f . V_m`` the forward speed of
``m``; ``kappa > 0`` turns left going forward). A steered wheel ``i`` (pivot ``p``, its
contact line through ``p + S d`` along ``n = S b``, ``S = Rz(psi)``, ``psi = s delta``,
``d``, ``b`` at ``delta = 0``) does not slip sideways iff its line passes through the
ICR: ``((m + R a) - (p + S d)) x S b = 0``. With ``S d x S b = d x b`` and, for any
``u``, ``u x S b = cos(psi) (u x b) + sin(psi) (u . b)``, multiplying by ``kappa``::

    A cos(psi) + B sin(psi) = C,
    A = kappa ((p - m) x b) - (a x b),  B = kappa ((p - m) . b) - (a . b),  C = -kappa (d x b)

(``x`` the planar cross product ``u_x v_y - u_y v_x``), solved in closed form:
``psi = atan2(B, A) +- acos(C / hypot(A, B))``, the root of smallest ``|psi|``. For the
bicycle geometry (``b = a``, ``p - m = L f``, ``d = 0``) it is ``tan(psi) = L kappa``.
The one-joint turntable has one steered line (its front axle); each Ackermann hinge its
own, so the two angles returned meet the Ackermann condition (one ICR) by construction.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np


def _cross(u: np.ndarray, v: np.ndarray) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


class SteeringGeometry(NamedTuple):
    """What the rest of mmplan reads of a steered platform (see the module docstring).

    Attributes:
        indices: Steering coordinates in ``q``, (s,).
        point: ``m``, the rear axle midpoint in the platform frame, (2,) [m].
        lateral: ``a``, the rear axle's unit direction (left), (2,).
        pivots: ``p_i``, (s, 2) [m]. offsets: ``d_i``, pivot to the steered contact line's
            point at ``delta = 0``, (s, 2) [m]. axles: ``b_i``, the steered line's unit
            direction at ``delta = 0``, (s, 2). signs: ``s_i = +-1`` (axis up: +1), (s,).
        steering_range: ``(lo, hi)`` of every steering angle [rad].
    """

    indices: np.ndarray
    point: np.ndarray
    lateral: np.ndarray
    pivots: np.ndarray
    offsets: np.ndarray
    axles: np.ndarray
    signs: np.ndarray
    steering_range: tuple[float, float]

    @property
    def forward(self) -> np.ndarray:
        """``f = a x z``, the forward direction in the platform frame, (2,)."""
        return np.array((self.lateral[1], -self.lateral[0]))

    def coefficients(self) -> list[tuple[float, float, float, float, float, float]]:
        """Per steering coordinate ``((p - m) x b, (p - m) . b, a x b, a . b, d x b, s)``,
        the constants of the module docstring's equation (floats, for a fast loop)."""
        out = []
        for i in range(len(self.indices)):
            p_m, b = self.pivots[i] - self.point, self.axles[i]
            out.append(
                (
                    _cross(p_m, b),
                    float(p_m @ b),
                    _cross(self.lateral, b),
                    float(self.lateral @ b),
                    _cross(self.offsets[i], b),
                    float(self.signs[i]),
                )
            )
        return out

    def angles(self, kappa: float) -> np.ndarray:
        """Steering angles (s,) [rad] for which ``m`` drives a path of curvature ``kappa``
        [1/m] (module docstring), each the root nearest 0; where no angle reaches
        ``kappa`` (beyond a quarter turn), the angle of the closest curvature."""
        return np.array([angle_of(kappa, *c) for c in self.coefficients()])


def angle_of(kappa: float, c1: float, d1: float, c2: float, d2: float, k: float, sign: float):
    """The steering angle [rad] of curvature ``kappa`` for one steered line with the
    constants of :meth:`SteeringGeometry.coefficients`: the root of
    ``A cos(psi) + B sin(psi) = C`` nearest 0, over ``sign``."""
    A, B, C = kappa * c1 - c2, kappa * d1 - d2, -kappa * k
    rho = math.hypot(A, B)
    phase = math.atan2(B, A)
    spread = math.acos(max(-1.0, min(1.0, C / rho))) if rho > 0 else 0.0
    psi = min(_wrap(phase + spread), _wrap(phase - spread), key=abs)
    if abs(psi) > math.pi / 2:  # the same line, the wheel turned round
        psi = _wrap(psi + math.pi)
    return psi * sign


def _wrap(angle: float) -> float:
    """``angle`` in ``(-pi, pi]``."""
    return math.atan2(math.sin(angle), math.cos(angle))


__all__ = ["SteeringGeometry", "angle_of"]
