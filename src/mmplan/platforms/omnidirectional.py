"""Omnidirectional platform on mecanum (Swedish) wheels, class (3,0).

Each wheel ``i`` turns about a horizontal axle ``a_i`` (its URDF joint axis) at ``p_i``
in the platform frame; ``f_i = a_i x z`` is the direction it rolls for ``phi_i' > 0``.
Its rollers (not joints of the URDF) turn freely about their own axis, so only one
component of the rim's contact velocity is constrained: the one along the roller axis at
the contact, ``u_i = cos(g_i) f_i + sin(g_i) a_i``, ``g_i`` the roller angle (Campion's
gamma; 0: an omniwheel, the rolling row of a conventional wheel without its no-slip
row, free along the axle; +-pi/4 mecanum). With the rim contact velocity
``v_c = v(p_i) - r phi_i' f_i`` and ``v(p_i) = (x_c', y_c') + theta' z x R p_i``::

    u_i . v_c = 0:   (R u_i) . (x_c', y_c') + (p_i x u_i)_z theta' - r cos(g_i) phi_i' = 0

one row per wheel (``R = Rz(theta)``), ``A`` of shape (w, nv); the platform is holonomic
(the base rows' (w x 3) part has rank 3), so Eq. (20)'s damping stops it once the arm
alone holds the task. Only ``R u_i`` depends on ``q``, so the drift is

    A' q' = theta' ((z x R u_i) . (x_c', y_c'))_i.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import Field

from ..exceptions import PlatformError
from ..kernels.generators import PLATFORM_OMNIDIRECTIONAL
from ..model import RobotModel
from ..schema import PositiveReal, Real
from .contacts import contact_slip
from .platform import (
    RADIUS_KEY,
    ROLLING_TOLERANCE,
    WHEELS_KEY,
    PlatformConstraint,
    PlatformSection,
    WheelContact,
    check_wheel_joints,
)
from .urdf_wheels import (
    cross2,
    horizontal,
    place_joints,
    unconstrained_wheels,
    wheel_joints,
    wheel_radius,
)


class OmnidirectionalConfig(PlatformSection):
    """``platform`` of type ``omnidirectional`` (mecanum / Swedish wheels, class (3,0))."""

    type: Literal["omnidirectional"] = "omnidirectional"
    wheels: tuple[str, ...] | None = Field(
        None, description="wheel joints (>= 3); None: detected in the URDF"
    )
    wheel_radius: PositiveReal | None = Field(None, description="r [m]; None: from the URDF")
    roller_angles: tuple[Real, ...] | None = Field(
        None,
        description="roller angle g_i [rad] per wheel; None: mecanum, -pi/4 sign(x_i y_i)",
    )
    wheel_positions: tuple[tuple[Real, Real], ...] | None = Field(
        None,
        description="wheel centres (x, y) [m] in the platform frame; None: the URDF's joints",
    )


class Omnidirectional(PlatformConstraint):
    """Pfaffian rows of a mecanum base, one per wheel (see the module docstring).

    Args:
        model: The robot model that holds the coordinates.
        wheels: Wheel joint names, w >= 3.
        wheel_radius: ``r`` [m].
        positions: Wheel centres ``p_i`` in the platform frame, (w, 2) [m].
        axles: Wheel axles ``a_i`` in the platform frame, (w, 2), unit.
        roller_angles: ``g_i`` [rad], (w,); ``|g_i| < pi/2``.
        x, y, theta: Names of the planar platform coordinates.
    """

    type_name = "omnidirectional"
    Config = OmnidirectionalConfig
    campion_class = (3, 0)

    def __init__(
        self,
        model: RobotModel,
        wheels: tuple[str, ...],
        wheel_radius: float,
        positions: np.ndarray,
        axles: np.ndarray,
        roller_angles: np.ndarray,
        x: str = "x_c",
        y: str = "y_c",
        theta: str = "theta",
    ):
        w = len(wheels)
        positions = np.asarray(positions, dtype=float).reshape(w, 2)
        axles = np.asarray(axles, dtype=float).reshape(w, 2)
        gammas = np.asarray(roller_angles, dtype=float).reshape(w)
        if w < 3:
            raise PlatformError(
                f"an omnidirectional base needs >= 3 wheel joints, got {wheels}", key=WHEELS_KEY
            )
        if not wheel_radius > 0:
            raise PlatformError(
                f"wheel_radius must be positive, got {wheel_radius}", key=RADIUS_KEY
            )
        if len(set(wheels)) != len(wheels):
            raise PlatformError(f"wheel joints {list(wheels)} repeat a joint", key=WHEELS_KEY)
        for name, g in zip(wheels, gammas, strict=True):
            check_wheel_joints(model, (name,))
            if not abs(g) < math.pi / 2 - 1e-6:
                raise PlatformError(
                    f"roller angle {g:g} rad of wheel '{name}' must lie in (-pi/2, pi/2): at "
                    "+-pi/2 the wheel's rate does not enter its row"
                )
        self.nv = model.nv
        self.r = float(wheel_radius)
        self.wheels = tuple(wheels)
        self.x_index, self.y_index, self.theta_index = (int(model.index(n)) for n in (x, y, theta))
        self.wheel_indices = model.indices(list(wheels))
        self.platform_indices = np.array(
            [self.x_index, self.y_index, self.theta_index, *self.wheel_indices], dtype=int
        )
        self.positions, self.axles, self.roller_angles = positions, axles, gammas
        forward = np.column_stack((axles[:, 1], -axles[:, 0]))  # f = a x z
        c, s = np.cos(gammas)[:, None], np.sin(gammas)[:, None]
        self.rollers = c * forward + s * axles  # u_i in the platform frame, (w, 2)
        self._theta_column = np.array(
            [cross2(p, u) for p, u in zip(positions, self.rollers, strict=True)]
        )
        base = np.column_stack((self.rollers, self._theta_column))
        if np.linalg.matrix_rank(base, tol=1e-9) < 3:
            raise PlatformError(
                f"wheels {list(wheels)} with roller angles {np.round(gammas, 6).tolist()} rad "
                "do not make the base omnidirectional (their rows' base part has rank < 3)"
            )
        self._names = model.coordinate_names
        self._theta_name = theta
        self._matrix = np.zeros((w, self.nv))
        self._matrix[:, self.theta_index] = self._theta_column
        self._matrix[np.arange(w), self.wheel_indices] = -self.r * np.cos(gammas)

    @property
    def num_constraints(self) -> int:
        return len(self.wheels)

    def kernel_form(self) -> tuple | None:
        """``(PLATFORM_OMNIDIRECTIONAL, (x, y, theta), (u_x..., u_y...), rows)`` (see
        :meth:`PlatformConstraint.kernel_form`): the compiled evaluation forms these
        rows and their drift with the arithmetic of the two methods below."""
        if (type(self).compute_matrix, type(self).compute_drift) != (
            Omnidirectional.compute_matrix,
            Omnidirectional.compute_drift,
        ):
            return None

        columns = (self.x_index, self.y_index, self.theta_index)
        constants = np.concatenate([self.rollers[:, 0], self.rollers[:, 1]])
        return PLATFORM_OMNIDIRECTIONAL, columns, constants, self._matrix.copy()

    def compute_matrix(self, q: np.ndarray) -> np.ndarray:
        """``A(q)``, shape (w, nv): columns x_c, y_c hold ``R(theta) u_i``."""
        th = float(q[self.theta_index])
        c, s = math.cos(th), math.sin(th)
        ux, uy = self.rollers[:, 0], self.rollers[:, 1]
        A = self._matrix.copy()
        A[:, self.x_index] = c * ux - s * uy
        A[:, self.y_index] = s * ux + c * uy
        return A

    def compute_drift(self, q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
        """``A' q' = theta' (z x R u_i) . (x_c', y_c')``, shape (w,)."""
        th = float(q[self.theta_index])
        c, s = math.cos(th), math.sin(th)
        ux, uy = self.rollers[:, 0], self.rollers[:, 1]
        rx, ry = c * ux - s * uy, s * ux + c * uy  # R u_i
        vx, vy, w = (float(q_dot[i]) for i in (self.x_index, self.y_index, self.theta_index))
        return w * (-ry * vx + rx * vy)

    def wheel_contacts(self) -> list[WheelContact]:
        """Each wheel's contact (below its joint origin) is fixed along its roller axis
        ``u_i`` (a direction of the platform frame)."""
        return [
            WheelContact(name, np.zeros(3), self.r, self._theta_name, np.array([[u[0], u[1], 0.0]]))
            for name, u in zip(self.wheels, self.rollers, strict=True)
        ]

    def describe(self) -> dict[str, float | str | list]:
        return {
            "wheel_radius": self.r,
            "wheel_positions": self.positions.tolist(),
            "roller_angles": self.roller_angles.tolist(),
        }

    @classmethod
    def from_config(  # type: ignore[override]
        cls, model: RobotModel, cfg: OmnidirectionalConfig
    ) -> tuple[Omnidirectional, list[str]]:
        """Wheels (detected: continuous joints carrying a cylinder about their axis), their
        positions (unless given) and axles from the URDF's joint placements, radius from
        the cylinders unless given; the rows are then checked against the URDF's kinematics
        (:func:`~mmplan.platforms.contacts.contact_slip`)."""
        for name in (cfg.x, cfg.y, cfg.theta):
            model.index(name)
        found = dict(wheel_joints(model, exclude=(cfg.x, cfg.y, cfg.theta)))
        wheels = tuple(cfg.wheels) if cfg.wheels is not None else tuple(found)
        if len(wheels) < 3:
            raise PlatformError(
                f"wheel detection in {model.source_label}: an omnidirectional base needs >= 3 "
                f"continuous joints whose child link carries a cylinder about the joint axis, "
                f"found {list(found)}; name them in platform.wheels"
            )
        check_wheel_joints(model, wheels)
        notes = unconstrained_wheels(model, found, wheels)
        radius = wheel_radius(model, wheels, found, cfg.wheel_radius)
        placed = place_joints(model, wheels, cfg.theta)
        positions = np.array([p.origin[:2] for p in placed])
        axles = np.array(
            [horizontal(p.axis, f"axis of wheel joint '{p.name}'", WHEELS_KEY) for p in placed]
        )
        if cfg.wheel_positions is not None:  # checked against the URDF by the slip test
            if len(cfg.wheel_positions) != len(wheels):
                raise PlatformError(
                    f"wheel_positions has {len(cfg.wheel_positions)} entries for "
                    f"{len(wheels)} wheels {list(wheels)}"
                )
            given = np.array(cfg.wheel_positions, dtype=float)
            for name, p, urdf in zip(wheels, given, positions, strict=True):
                if np.linalg.norm(p - urdf) > 1e-4:
                    notes.append(
                        f"wheel_positions {p.tolist()} m of wheel '{name}' differ from "
                        f"{np.round(urdf, 6).tolist()} m, its joint in {model.source_label}"
                    )
            positions = given
        if cfg.roller_angles is not None:
            if len(cfg.roller_angles) != len(wheels):
                raise PlatformError(
                    f"roller_angles has {len(cfg.roller_angles)} values for "
                    f"{len(wheels)} wheels {list(wheels)}"
                )
            gammas = np.array(cfg.roller_angles, dtype=float)
        else:
            signs = np.sign(positions[:, 0] * positions[:, 1])
            on_axis = [n for n, s in zip(wheels, signs, strict=True) if s == 0]
            if on_axis:
                raise PlatformError(
                    f"wheels {on_axis} lie on an axis of the platform frame: the mecanum "
                    "default roller angle -pi/4 sign(x y) is undefined; give roller_angles"
                )
            gammas = -0.25 * math.pi * signs
        platform = cls(model, wheels, radius, positions, axles, gammas, cfg.x, cfg.y, cfg.theta)
        slip = contact_slip(model, platform)
        if max(slip.values()) > ROLLING_TOLERANCE:
            worst = ", ".join(f"'{k}' at {v:.3g} m/s" for k, v in slip.items())
            raise PlatformError(
                f"the omnidirectional constraints do not match {model.source_label}: for motions "
                f"they allow, the wheel contacts slip along the rollers ({worst} per unit "
                f"|q'|); check the wheels {list(wheels)}, their positions and the planar joints "
                f"{cfg.x}, {cfg.y}, {cfg.theta}"
            )
        return platform, notes
