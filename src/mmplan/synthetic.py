"""Synthetic robots for scaling studies and tests: an n-joint serial arm on the paper's
differential-drive base, as URDF text.

Coordinates ``x_c, y_c, theta, phi_1, phi_2, j_1 ... j_n`` as in
``robots/unicycle_scara.urdf`` (prismatic x, y and continuous heading from the world, two
continuous wheels), then ``n`` revolute arm joints with links of length ``link`` [m]
along x and an end-effector frame ``ee`` at the tip. ``planar`` chains turn every joint
about z (a planar task (x, y) is natural); spatial chains alternate z and y axes (a 3-D
position task needs at least three joints to have non-zero manipulability).
"""

from __future__ import annotations

from mmplan.exceptions import MmplanError

_INERTIAL = (
    '<inertial><mass value="1"/>'
    '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
)


def chain_urdf(n_joints: int, planar: bool = False, link: float = 0.3) -> str:
    """URDF text of an ``n_joints``-joint arm on a differential-drive base (see module
    docstring); wheel radius 0.1 m, half axle 0.25 m."""
    if n_joints < 1:
        raise MmplanError(f"a chain needs at least one arm joint, got {n_joints}")
    parts = [
        '<?xml version="1.0"?>',
        f'<robot name="chain_{n_joints}{"_planar" if planar else ""}">',
        '<link name="world"/>',
        f'<link name="x_link">{_INERTIAL}</link>',
        f'<link name="y_link">{_INERTIAL}</link>',
        f'<link name="base_link">{_INERTIAL}</link>',
        _joint("x_c", "prismatic", "world", "x_link", "0 0 0", "1 0 0"),
        _joint("y_c", "prismatic", "x_link", "y_link", "0 0 0", "0 1 0"),
        _joint("theta", "continuous", "y_link", "base_link", "0 0 0", "0 0 1"),
    ]
    for name, side in (("phi_1", -1), ("phi_2", 1)):
        wheel = f"wheel_{name}"
        parts.append(
            f'<link name="{wheel}">{_INERTIAL}<visual><origin xyz="0 0 0" '
            'rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/>'
            "</geometry></visual></link>"
        )
        parts.append(
            _joint(name, "continuous", "base_link", wheel, f"0 {0.25 * side} 0.1", "0 1 0")
        )
    parent = "base_link"
    for i in range(1, n_joints + 1):
        child = f"link_{i}"
        origin = "0.2 0 0.4" if i == 1 else f"{link} 0 0"
        axis = "0 0 1" if planar or i % 2 == 1 else "0 1 0"
        parts.append(f'<link name="{child}">{_INERTIAL}</link>')
        parts.append(
            _joint(
                f"j_{i}",
                "revolute",
                parent,
                child,
                origin,
                axis,
                '<limit lower="-6.3" upper="6.3" effort="100" velocity="5"/>',
            )
        )
        parent = child
    parts.append('<link name="ee"/>')
    parts.append(_joint("ee_joint", "fixed", parent, "ee", f"{link} 0 0", None))
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def _joint(name, kind, parent, child, xyz, axis, extra=""):
    axis_tag = f'<axis xyz="{axis}"/>' if axis else ""
    limit = extra or (
        '<limit lower="-1000" upper="1000" effort="1000" velocity="10"/>'
        if kind == "prismatic"
        else ""
    )
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}" rpy="0 0 0"/>{axis_tag}{limit}</joint>'
    )


__all__ = ["chain_urdf"]
