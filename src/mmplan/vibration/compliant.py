"""The compliant model: the plan's rigid-body robot with passive chassis coordinates.

The URDF's tree is kept, with its masses and inertias, and passive joints are inserted
between the platform's heading joint ``theta`` and the chassis link it carries (every
wheel, caster, arm and sensor hangs below it)::

    ... -theta-> [heave: prismatic z] -> [roll: revolute x] -> [pitch: revolute y] -> chassis

(only the coordinates listed in ``vibration.coordinates``). The chassis rests on one
vertical spring-damper per contact ``i`` at the point ``p_i = (x_i, y_i, z_i)`` of the
chassis frame (under a contact link's origin, on the floor plane ``z = 0`` of the start;
or a caster point ``(x, y)``). With ``q_c = (h, phi, psi)`` the contact's height is

    z_i(q_c) = z_0 + h + y_i sin(phi) + cos(phi) (z_i cos(psi) - x_i sin(psi))      [m]

(yaw does not change heights), its compression ``delta_i = z_i(0) - z_i(q_c) + r_i``
(``r_i`` the floor height under it) and its upward force ``f_i = k_i delta_i + c_i
delta_i'`` [N], the generalised force ``Q_c = G^T f`` with ``G = dz/dq_c`` (C, n_c). The
contacts are bilateral (a negative ``f_i`` is reported as lift-off, not modelled).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import MmplanError, MountJointError, VibrationModelError, did_you_mean
from ..model import RobotModel

if TYPE_CHECKING:
    from ..config import VibrationConfig

#: Names of the inserted joints, by compliant coordinate.
JOINT_NAMES = {"heave": "chassis_heave", "roll": "chassis_roll", "pitch": "chassis_pitch"}
#: Names of the inserted joints of a compliant arm mount (about its x and y axes).
MOUNT_JOINTS = ("arm_mount_roll", "arm_mount_pitch")
_AXES = {
    "heave": ("prismatic", "0 0 1"),
    "roll": ("revolute", "1 0 0"),
    "pitch": ("revolute", "0 1 0"),
}


class WheelSpec(NamedTuple):
    """A platform wheel's ground contact (from the platform plugin's ``wheel_contacts``).

    Attributes:
        joint: Joint whose body carries the wheel (the wheel joint, or a steering joint).
        centre: Wheel centre in that joint's frame, (3,) [m].
        radius: Wheel radius r [m].
        rolls: Whether ``joint``'s coordinate is the wheel's spin angle phi (then the
            floor is read at ``r phi``; otherwise at the contact point's path length).
    """

    joint: str
    centre: np.ndarray
    radius: float
    rolls: bool


@dataclass(frozen=True)
class Contact:
    """One spring-damper contact.

    Attributes:
        name: Its link, or ``caster_<i>`` for a caster point.
        point: (3,) position in the chassis frame [m].
        stiffness: k [N/m]; damping: c [N s/m].
        wheel: Index in ``q`` (rigid model) of its wheel's spin coordinate, or -1 for a
            caster or a wheel without one (whose floor distance is the path length of its
            contact point).
        radius: Wheel radius [m] (0 for a caster point).
    """

    name: str
    point: np.ndarray
    stiffness: float
    damping: float
    wheel: int
    radius: float = 0.0


def compliant_urdf(
    text: str,
    theta_joint: str,
    coordinates: Sequence[str],
    source: str,
    mount_joint: str | None = None,
) -> str:
    """URDF text with the passive chassis joints inserted below joint ``theta_joint``
    and, with ``mount_joint``, two passive revolute joints (x, then y) at that joint's
    origin, above it (the joint itself then sits at their origin)."""
    root = ET.fromstring(text)
    joints = {j.get("name"): j for j in root.iter("joint")}
    if theta_joint not in joints:
        raise MmplanError(f"{source}: no joint '{theta_joint}' (the platform's heading)")
    if mount_joint is not None:
        if mount_joint not in joints:
            hint = did_you_mean(mount_joint, [str(n) for n in joints])
            raise MountJointError(f"unknown joint '{mount_joint}'{hint} of {source}")
        _insert_mount(root, joints[mount_joint])
    for name in JOINT_NAMES.values():
        if name in joints or any(link.get("name") == f"{name}_link" for link in root.iter("link")):
            raise MmplanError(f"{source}: already has a joint or link named '{name}'")
    child = joints[theta_joint].find("child")
    if child is None:
        raise MmplanError(f"{source}: joint '{theta_joint}' has no child link")
    chassis = str(child.get("link"))
    parent = f"{JOINT_NAMES[coordinates[0]]}_link"
    child.set("link", parent)
    for i, coordinate in enumerate(coordinates):
        name = JOINT_NAMES[coordinate]
        ET.SubElement(root, "link", name=f"{name}_link")
        kind, axis = _AXES[coordinate]
        joint = ET.SubElement(root, "joint", name=name, type=kind)
        ET.SubElement(joint, "parent", link=f"{name}_link")
        following = (
            chassis if i == len(coordinates) - 1 else f"{JOINT_NAMES[coordinates[i + 1]]}_link"
        )
        ET.SubElement(joint, "child", link=following)
        ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz=axis)
        ET.SubElement(joint, "limit", lower="-1", upper="1", effort="1e9", velocity="1e9")
    return ET.tostring(root, encoding="unicode")


def _insert_mount(root: ET.Element, joint: ET.Element) -> None:
    """parent -[arm_mount_roll: x, at the joint's origin]-> -[arm_mount_pitch: y]-> joint."""
    parent = joint.find("parent")
    if parent is None:
        raise MountJointError(f"joint '{joint.get('name')}' has no parent link")
    origin = joint.find("origin")
    xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
    rpy = origin.get("rpy", "0 0 0") if origin is not None else "0 0 0"
    previous = str(parent.get("link"))
    for name, axis, where in (
        (MOUNT_JOINTS[0], "1 0 0", (xyz, rpy)),
        (MOUNT_JOINTS[1], "0 1 0", ("0 0 0", "0 0 0")),
    ):
        ET.SubElement(root, "link", name=f"{name}_link")
        new = ET.SubElement(root, "joint", name=name, type="revolute")
        ET.SubElement(new, "parent", link=previous)
        ET.SubElement(new, "child", link=f"{name}_link")
        ET.SubElement(new, "origin", xyz=where[0], rpy=where[1])
        ET.SubElement(new, "axis", xyz=axis)
        ET.SubElement(new, "limit", lower="-1", upper="1", effort="1e9", velocity="1e9")
        previous = f"{name}_link"
    parent.set("link", previous)
    if origin is None:
        origin = ET.SubElement(joint, "origin")
    origin.set("xyz", "0 0 0")
    origin.set("rpy", "0 0 0")


class CompliantModel:
    """The rigid model ``rigid`` extended with compliant chassis coordinates.

    Args:
        rigid: The plan's robot model (coordinates ``q_a``, size ``n_a``).
        theta: Name of the platform's heading coordinate.
        wheels: The platform's wheel contacts (:class:`WheelSpec`), each a contact under its
            centre (at the start) unless ``settings.contacts`` is given.
        q_start: (n_a,) rigid configuration at which contacts and defaults are computed.
        settings: The task file's ``vibration`` section
            (:class:`mmplan.config.VibrationConfig`; the fields below are its keys).
        path: Task file, for errors.

    The section's keys the model reads:

    - ``coordinates``: compliant coordinates, a subset of ``heave, roll, pitch``.
    - ``contacts``: contact link names (under each link's origin; a rolling wheel's link
      reads the floor at ``r phi``), or None for the wheels and every link whose name
      contains ``caster`` and that has no such child.
    - ``casters``: extra contact points (x, y) in the chassis frame, or None: when the
      contacts alone do not hold the chassis' roll and pitch (two coaxial wheels), two
      casters at ``x = 2 x_G``, ``y = +-`` the wheels' half track (``x_G`` the supported
      centre of mass at ``q_start``), so the robot at rest stands in the middle of a
      rectangle of four contacts.
    - ``stiffness``, ``damping``: per-contact k [N/m] and c [N s/m] (a scalar for all), or
      None for ``k = M (2 pi frequency)^2 / C``, ``c = 2 damping_ratio (2 pi frequency) M / C``
      (``M`` the supported mass, ``C`` the number of contacts: the heave mode of the whole
      robot as a rigid body at ``frequency`` with ``damping_ratio``).
    - ``mount``: optional compliant arm mount, two torsional springs about the x and y axes
      of joint ``mount.joint``'s origin frame (the arm's first joint, or the fixed joint
      that mounts it), stiffness ``mount.stiffness`` [N m/rad] and damping
      ``mount.damping`` [N m s/rad] (None: ``2 damping_ratio sqrt(k I)``, ``I`` the mass
      matrix's diagonal entry of the mount coordinate at ``q_start``).

    The compliant coordinates ``q_c`` are ``coordinates`` then, with a mount,
    ``arm_mount_roll, arm_mount_pitch`` [m, rad].
    """

    def __init__(
        self,
        rigid: RobotModel,
        theta: str,
        wheels: Sequence[WheelSpec],
        q_start: np.ndarray,
        settings: VibrationConfig,
        path: str | None = None,
    ):
        mount = settings.mount
        mount_joint = mount.joint if mount is not None else None
        order = self._build(rigid, theta, settings.coordinates, mount_joint, path)
        count = self.nc
        chassis_pose = self._rest_state(q_start)
        names, points, wheel_of, radii = self._contact_points(
            wheels, settings.contacts, settings.casters, chassis_pose, path
        )
        n = len(points)
        mass = self.supported_mass
        omega = 2 * math.pi * settings.frequency
        ratio = settings.damping_ratio
        k = self._per_contact(settings.stiffness, n, mass * omega**2 / n, "stiffness", path)
        c = self._per_contact(settings.damping, n, 2 * ratio * omega * mass / n, "damping", path)
        self.contacts = tuple(
            Contact(name, np.asarray(p, dtype=float), float(ki), float(ci), w, r)
            for name, p, ki, ci, w, r in zip(names, points, k, c, wheel_of, radii, strict=True)
        )
        self.points = np.array([ct.point for ct in self.contacts])  # (C, 3)
        self.k = np.array([ct.stiffness for ct in self.contacts])  # (C,)
        self.c = np.array([ct.damping for ct in self.contacts])  # (C,)
        self.rest_heights = self.contact_heights(np.zeros(count))  # z_i(0), (C,)
        _, G = self.contact_kinematics(np.zeros(count))
        G = G[:, : self.n_chassis]
        stiffness_matrix = G.T @ (self.k[:, None] * G)
        # torsional springs of the mount (0 for the chassis coordinates), (n_c,)
        self.joint_k = np.zeros(count)
        self.joint_c = np.zeros(count)
        if mount is not None:
            self._mount_springs(q_start, mount.stiffness, mount.damping, ratio)
        if np.linalg.eigvalsh(stiffness_matrix).min() <= 1e-9 * max(1.0, stiffness_matrix.max()):
            raise VibrationModelError(
                f"the contacts {names} at {np.round(self.points[:, :2], 3).tolist()} (chassis "
                f"x, y) do not hold the chassis' {', '.join(order)}: add casters",
                path,
                "vibration.casters",
            )

    # ------------------------------------------------------------------ set-up helpers
    def _build(
        self,
        rigid: RobotModel,
        theta: str,
        coordinates: Sequence[str],
        mount_joint: str | None,
        path: str | None,
    ) -> list[str]:
        """Build the Pinocchio model with the compliant joints inserted (its indices in
        ``self``); returns the chassis coordinates in tree order."""
        order = [c for c in ("heave", "roll", "pitch") if c in coordinates]
        if len(set(coordinates)) != len(coordinates):
            raise VibrationModelError(
                f"repeated coordinates {list(coordinates)}", path, "vibration.coordinates"
            )
        self.coordinates = tuple(order)
        self.rigid = rigid
        self.mount_coordinates = MOUNT_JOINTS if mount_joint is not None else ()
        with open(rigid.urdf_path) as handle:
            try:
                text = compliant_urdf(handle.read(), theta, order, rigid.urdf_path, mount_joint)
            except MountJointError as exc:
                raise VibrationModelError(str(exc), path, "vibration.mount.joint") from None
        model = pin.buildModelFromXML(text)
        self.full = RobotModel(rigid.urdf_path, model=model)
        self.model, self.data = model, self.full.data
        self.actuated = self.full.indices(rigid.coordinate_names)  # (n_a,)
        names_c = [JOINT_NAMES[c] for c in order] + list(self.mount_coordinates)
        self.compliant = self.full.indices(names_c)  # (n_c,), ascending
        self.compliant_names = tuple(names_c)
        self.n_chassis = len(order)
        self.nv, self.nc = model.nv, len(names_c)
        if mount_joint is not None:
            roll_id = model.getJointId(MOUNT_JOINTS[0])
            chassis_id = model.getJointId(JOINT_NAMES[order[-1]])
            if chassis_id not in list(model.supports[roll_id]):
                raise VibrationModelError(
                    f"joint '{mount_joint}' is not carried by the chassis", path,
                    "vibration.mount.joint",
                )  # fmt: skip
        if list(self.compliant) != sorted(self.compliant):
            raise MmplanError("compliant joints are not in tree order")
        self.theta_index = int(rigid.index(theta))
        self.heave_joint = model.getJointId(JOINT_NAMES[order[0]])
        self.chassis_joint = model.getJointId(JOINT_NAMES[order[-1]])
        return order

    def _rest_state(self, q_start: np.ndarray) -> pin.SE3:
        """Kinematics at ``(q_start, q_c = 0)``: the supported mass, the chassis height
        ``z0`` and its centre of mass; returns the chassis pose."""
        model = self.model
        q = self.configuration(q_start, np.zeros(self.nc))
        pin.forwardKinematics(model, self.data, q)
        pin.updateFramePlacements(model, self.data)
        pin.centerOfMass(model, self.data, q)
        pin.computeSubtreeMasses(model, self.data)
        self.supported_mass = float(self.data.mass[self.heave_joint])
        chassis_pose = self.data.oMi[self.chassis_joint]
        self.z0 = float(chassis_pose.translation[2])
        # data.com[j] is in joint j's frame: the chassis frame at q_c = 0 (the inserted
        # joints have identity origins)
        self.com_in_chassis = np.asarray(self.data.com[self.heave_joint], dtype=float).copy()
        return chassis_pose

    def _contact_points(self, wheels, contacts, casters, chassis_pose, path):
        """Names, chassis-frame points (3,), wheel coordinates (-1: none) and radii of
        the contacts: the wheels (or the ``contacts`` links), then the casters."""
        rigid, model = self.rigid, self.model
        by_joint = {w.joint: w for w in wheels}
        points: list[np.ndarray] = []
        wheel_of: list[int] = []
        radii: list[float] = []
        names: list[str] = []

        def add(name: str, world: np.ndarray, spec: WheelSpec | None) -> None:
            world = np.array(world, dtype=float)
            world[2] = 0.0  # on the floor (z = 0) under the point
            points.append(chassis_pose.actInv(world))
            rolls = spec is not None and spec.rolls
            wheel_of.append(int(rigid.index(spec.joint)) if rolls and spec else -1)
            radii.append(spec.radius if spec is not None else 0.0)
            names.append(name if name not in names else f"{name}_{names.count(name) + 1}")

        if contacts is None:
            for spec in wheels:
                joint_id = model.getJointId(spec.joint)
                add(self._body_name(joint_id), self.data.oMi[joint_id].act(spec.centre), spec)
        for link in self._contact_links(contacts, wheels, path):
            frame_id = model.getFrameId(link)
            joint_name = model.names[model.frames[frame_id].parentJoint]
            add(link, self.data.oMf[frame_id].translation, by_joint.get(joint_name))
        if casters is None:
            casters = []
            if not self._supports(points) and abs(self.com_in_chassis[0]) > 0.01:
                track = max((abs(float(p[1])) for p in points), default=0.0) or 0.25
                casters = [
                    (2.0 * self.com_in_chassis[0], -track),
                    (2.0 * self.com_in_chassis[0], track),
                ]
        for i, (x, y) in enumerate(casters):
            points.append(np.array([x, y, -self.z0]))
            wheel_of.append(-1)
            radii.append(0.0)
            names.append(f"caster_{i + 1}")
        if not points:
            raise VibrationModelError("no contacts", path, "vibration.contacts")
        return names, points, wheel_of, radii

    def _mount_springs(
        self,
        q_start: np.ndarray,
        stiffness: float,
        damping: float | None,
        damping_ratio: float,
    ) -> None:
        """The mount's torsional springs in ``joint_k`` / ``joint_c``; damping None:
        ``2 damping_ratio sqrt(k I)``, ``I`` the mass matrix's diagonal at ``q_start``."""
        self.joint_k[self.n_chassis :] = stiffness
        if damping is None:
            M = self.mass_matrix_cc(self.configuration(q_start, np.zeros(self.nc)))
            inertia = np.diag(M)[self.n_chassis :]
            self.joint_c[self.n_chassis :] = 2 * damping_ratio * np.sqrt(stiffness * inertia)
        else:
            self.joint_c[self.n_chassis :] = damping

    def _contact_links(self, contacts, wheels, path) -> list[str]:
        frames = [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]
        if contacts is not None:
            for name in contacts:
                if name not in frames:
                    raise VibrationModelError(
                        f"unknown contact link '{name}'{did_you_mean(name, frames)}",
                        path,
                        "vibration.contacts",
                    )
                joint = self.model.frames[self.model.getFrameId(name)].parentJoint
                carriers = {self.chassis_joint, *(self.model.getJointId(w.joint) for w in wheels)}
                if joint not in carriers:
                    raise VibrationModelError(
                        f"contact link '{name}' moves with joint '{self.model.names[joint]}': "
                        "a contact must be carried by the chassis (or be a wheel's link)",
                        path,
                        "vibration.contacts",
                    )
            return list(contacts)
        casters = [name for name in frames if "caster" in name.lower()]
        # the lowest link of each caster chain: a caster link no caster link hangs from
        return [n for n in casters if not any(_child_of(self.model, o, n) for o in casters)]

    def _body_name(self, joint_id: int) -> str:
        """The link (BODY frame) of joint ``joint_id``."""
        for frame in self.model.frames:
            if frame.type == pin.FrameType.BODY and frame.parentJoint == joint_id:
                return str(frame.name)
        return str(self.model.names[joint_id])

    def _supports(self, points) -> bool:
        if len(points) < 3:
            return len(self.coordinates) == 1 and len(points) > 0 and self.coordinates == ("heave",)
        xy1 = np.column_stack([np.array(points)[:, :2], np.ones(len(points))])
        return bool(np.linalg.matrix_rank(xy1, tol=1e-6) == 3)

    @staticmethod
    def _per_contact(value, n, default, key, path) -> np.ndarray:
        if value is None:
            return np.full(n, default)
        if isinstance(value, (int, float)):
            return np.full(n, float(value))
        if len(value) != n:
            raise VibrationModelError(
                f"{len(value)} values for {n} contacts", path, f"vibration.{key}"
            )
        return np.asarray(value, dtype=float)

    # ------------------------------------------------------------------ kinematics
    def configuration(self, q_a: np.ndarray, q_c: np.ndarray) -> np.ndarray:
        """Pinocchio configuration of the compliant model at ``(q_a, q_c)``."""
        q = np.zeros(self.nv)
        q[self.actuated] = q_a
        q[self.compliant] = q_c
        return self.full.to_pinocchio(q)

    def configurations(self, q_a: np.ndarray) -> np.ndarray:
        """Pinocchio configurations (T, nq) of actuated rows ``q_a`` (T, n_a) with
        ``q_c = 0``: the rows of :meth:`configuration`, vectorised. The compliant
        coordinates are plain (one entry each, at :attr:`compliant_q`), so a step only
        writes ``q_c`` there."""
        full = self.full
        q = np.zeros((len(q_a), self.nv))
        q[:, self.actuated] = q_a
        out = np.zeros((len(q_a), full.nq_pin))
        out[:, full._plain_q] = q[:, full._plain_v]
        out[:, full._cont_q] = np.cos(q[:, full._cont_v])
        out[:, full._cont_q + 1] = np.sin(q[:, full._cont_v])
        return out

    @property
    def compliant_q(self) -> np.ndarray:
        """Indices of the compliant coordinates in Pinocchio's configuration vector."""
        return np.array([self.model.joints[self.model.getJointId(n)].idx_q
                         for n in self.compliant_names], dtype=int)  # fmt: skip

    def _angles(self, q_c: np.ndarray) -> tuple[float, float, float]:
        values = dict(zip(self.coordinates, q_c[: self.n_chassis].tolist(), strict=True))
        return values.get("heave", 0.0), values.get("roll", 0.0), values.get("pitch", 0.0)

    def contact_heights(self, q_c: np.ndarray) -> np.ndarray:
        """World heights ``z_i(q_c)`` [m] of the contact points, (C,)."""
        return self.contact_kinematics(q_c)[0]

    def contact_kinematics(self, q_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Heights ``z_i`` (C,) [m] and their Jacobian ``G = dz/dq_c`` (C, n_c)."""
        h, phi, psi = self._angles(np.asarray(q_c, dtype=float))
        x, y, z = self.points[:, 0], self.points[:, 1], self.points[:, 2]
        cf, sf, cp, sp = math.cos(phi), math.sin(phi), math.cos(psi), math.sin(psi)
        inner = z * cp - x * sp
        heights = self.z0 + h + y * sf + cf * inner
        columns = {
            "heave": np.ones_like(x),
            "roll": y * cf - sf * inner,
            "pitch": cf * (-z * sp - x * cp),
        }
        G = np.zeros((len(x), self.nc))
        for j, coordinate in enumerate(self.coordinates):
            G[:, j] = columns[coordinate]
        return heights, G

    def mass_matrix_cc(self, q: np.ndarray) -> np.ndarray:
        """``M_cc`` (n_c, n_c) [kg, kg m, kg m^2] at Pinocchio configuration ``q``."""
        M = pin.crba(self.model, self.data, q)
        block = M[np.ix_(self.compliant, self.compliant)]  # ascending: upper triangle
        return np.triu(block) + np.triu(block, 1).T

    def generalized_bias(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """``M_c. a + h_c(q, v)`` (n_c,) by RNEA: the compliant rows of the inverse
        dynamics at Pinocchio configuration ``q``, velocity ``v`` and acceleration ``a``
        (nv,) whose compliant entries are 0: ``M_ca q_a'' + h_c``."""
        return pin.rnea(self.model, self.data, q, v, a)[self.compliant]

    def static_equilibrium(
        self, q_a: np.ndarray, tol: float = 1e-13, max_iter: int = 100
    ) -> np.ndarray:
        """``q_c`` at which the springs carry the robot at rest at ``q_a`` on a flat floor
        (``G^T f = g_c``), by Newton steps with the contact stiffness ``G^T K G``; an
        MmplanError when they do not converge (springs too soft: no equilibrium)."""
        q_c = np.zeros(self.nc)
        zeros = np.zeros(self.nv)
        for _ in range(max_iter):
            q = self.configuration(q_a, q_c)
            gravity = self.generalized_bias(q, zeros, zeros)
            heights, G = self.contact_kinematics(q_c)
            force = self.k * (self.rest_heights - heights)
            residual = G.T @ force - self.joint_k * q_c - gravity
            stiffness = G.T @ (self.k[:, None] * G) + np.diag(self.joint_k)
            step = np.linalg.solve(stiffness, residual)
            q_c = q_c + step
            if np.max(np.abs(step)) < tol:
                return q_c
        raise MmplanError(
            f"the compliant model has no static equilibrium: {max_iter} Newton steps did "
            f"not converge (last step {np.max(np.abs(step)):.3g}, |q_c| = "
            f"{np.max(np.abs(q_c)):.3g}); the springs are too soft for the robot's weight"
        )

    def frame_position(self, frame_id: int, q: np.ndarray) -> np.ndarray:
        """World position (3,) [m] of a frame at Pinocchio configuration ``q``."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, frame_id).translation.copy()


def _child_of(model: pin.Model, child: str, parent: str) -> bool:
    """Whether frame ``child`` hangs (directly or not) from frame ``parent``."""
    fid = model.getFrameId(child)
    target = model.getFrameId(parent)
    while fid != 0:
        fid = model.frames[fid].parentFrame
        if fid == target:
            return True
        if model.frames[fid].parentFrame == fid:
            break
    return False
