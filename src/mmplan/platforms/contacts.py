"""Wheel contacts against the URDF's own kinematics: how much a plugin's rows let slip.

For a velocity ``q'`` in ``ker A(q)`` every contact the rows constrain must have zero
velocity along its constrained directions. The velocity of the contact point ``c`` (wheel
centre minus ``r`` along the world's z) of body ``B`` comes from Pinocchio's
forward kinematics of the URDF, ``v_c = R_B (v_B + w_B x c_B)`` in the world (``v_B, w_B``
the body twist in its joint frame, ``c_B`` the point in that frame), never from the
plugin's formulas; the constrained directions ``R_F u`` are the plugin's data.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..model import RobotModel
from .platform import PlatformConstraint, WheelContact


def contact_velocities(
    model: RobotModel, contacts: list[WheelContact], q: np.ndarray, q_dot: np.ndarray
) -> list[np.ndarray]:
    """Velocity of each contact point along its constrained directions, from Pinocchio.

    Returns:
        One array per contact, shape (d,) [m/s].
    """
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, model.to_pinocchio(q).copy(), q_dot)
    out = []
    for contact in contacts:
        body = model.model.getJointId(contact.body)
        frame = model.model.getJointId(contact.frame)
        placement = data.oMi[body]
        centre_world = placement.act(np.asarray(contact.centre, dtype=float))
        point_world = centre_world - np.array([0.0, 0.0, contact.radius])
        local = placement.actInv(point_world)  # contact point in the body's joint frame
        twist = data.v[body]  # body twist in its joint frame
        velocity = placement.rotation @ (twist.linear + np.cross(twist.angular, local))
        directions = np.asarray(contact.directions, dtype=float) @ data.oMi[frame].rotation.T
        out.append(directions @ velocity)
    return out


def contact_slip(
    model: RobotModel, platform: PlatformConstraint, samples: int = 4, seed: int = 0
) -> dict[str, float]:
    """Largest constrained contact speed of each wheel over motions ``ker A`` allows.

    ``samples`` random configurations (platform coordinates in [-pi, pi], the others at
    0), every unit vector of an orthonormal basis of ``ker A(q)``.

    Returns:
        ``{contact body joint: max speed}`` [m/s per unit ``||q'||``]; a body with two
        contacts (two front wheels on one steering link) reports the larger.
    """
    rng = np.random.default_rng(seed)
    contacts = platform.wheel_contacts()
    slip = dict.fromkeys((c.body for c in contacts), 0.0)
    for _ in range(samples):
        q = np.zeros(model.nv)
        q[platform.platform_indices] = rng.uniform(-np.pi, np.pi, platform.platform_indices.size)
        A = platform.compute_matrix(q)
        null = np.linalg.svd(A)[2][A.shape[0] :]
        for v in null:
            for contact, speed in zip(
                contacts, contact_velocities(model, contacts, q, v), strict=True
            ):
                slip[contact.body] = max(slip[contact.body], float(np.abs(speed).max()))
    return slip
