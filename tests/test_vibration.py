"""Physics of the compliant model (mmplan.vibration): statics, frequency, energy, rest,
seeds, an independent hand-written model, Hermite and contact Jacobians."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.config import VibrationConfig
from mmplan.model import RobotModel
from mmplan.vibration import (
    CompliantModel,
    FloorSpectrum,
    Plan,
    WheelSpec,
    floor_profiles,
    simulate,
)
from mmplan.vibration.hermite import hermite
from mmplan.vibration.simulate import energy

from .conftest import CONFIGS, PAPER_URDF

G = 9.81
_JOINT = (
    '<joint name="{n}" type="{t}"><parent link="{p}"/><child link="{c}"/>{o}'
    '<axis xyz="{a}"/>{lim}</joint>'
)
_LIMIT = '<limit lower="-10" upper="10" effort="1" velocity="1"/>'


def _inertial(mass, xyz="0 0 0", i=0.1):
    return (
        f'<inertial><origin xyz="{xyz}"/><mass value="{mass}"/><inertia ixx="{i}" ixy="0" '
        f'ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'
    )


def body_urdf(tmp_path, mass=40.0, arm=None):
    """A planar root (x_c, y_c, theta) carrying base_link of ``mass`` (COM at the
    origin); ``arm = (m, l_c, inertia)``: one link on a joint about y at z = 0.5."""
    links = [
        '<link name="world"/><link name="xl"/><link name="yl"/>',
        f'<link name="base_link">{_inertial(mass, "0 0 0.2")}</link>',
    ]
    joints = [
        _JOINT.format(n="x_c", t="prismatic", p="world", c="xl", o="", a="1 0 0", lim=_LIMIT),
        _JOINT.format(n="y_c", t="prismatic", p="xl", c="yl", o="", a="0 1 0", lim=_LIMIT),
        _JOINT.format(n="theta", t="continuous", p="yl", c="base_link", o="", a="0 0 1", lim=""),
    ]
    if arm is not None:
        m, lc, inertia = arm
        links.append(f'<link name="link_1">{_inertial(m, f"{lc} 0 0", inertia)}</link>')
        joints.append(
            _JOINT.format(
                n="q_1",
                t="revolute",
                p="base_link",
                c="link_1",
                o='<origin xyz="0 0 0.5"/>',
                a="0 1 0",
                lim=_LIMIT,
            )
        )
    path = tmp_path / "body.urdf"
    path.write_text(f'<robot name="b">{"".join(links)}{"".join(joints)}</robot>')
    return RobotModel(path)


def still_plan(model, duration, q=None, dt=0.01):
    times = np.arange(int(round(duration / dt)) + 1) * dt
    q = np.zeros(model.nv) if q is None else q
    Q = np.tile(q, (len(times), 1))
    return Plan(times, Q, np.zeros_like(Q), np.zeros_like(Q), 0, 1, 2)


CORNERS = [(0.3, 0.2), (0.3, -0.2), (-0.3, 0.2), (-0.3, -0.2)]


def lumped(tmp_path, damping=0.0, k=2.5e4):
    rigid = body_urdf(tmp_path)
    settings = VibrationConfig(contacts=[], casters=CORNERS, stiffness=k, damping=damping)
    return CompliantModel(rigid, "theta", [], np.zeros(rigid.nv), settings)


def test_static_deflection_and_frequency(tmp_path):
    """A lumped body on four springs sags m g / k_total and rings at sqrt(k/m)/(2 pi)."""
    k, m = 2.5e4, 40.0
    model = lumped(tmp_path, k=k)
    q_eq = model.static_equilibrium(np.zeros(3))
    assert q_eq[0] == pytest.approx(-m * G / (4 * k), rel=1e-2)
    plan = still_plan(model.rigid, 3.0)
    run = simulate(model, plan, "base_link", 1e-3, q_c0=q_eq + [1e-3, 0, 0])
    z = run.q_c[:, 0] - q_eq[0]
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    crossings = run.t[up] - z[up] / (z[up + 1] - z[up]) * run.dt
    measured = (len(crossings) - 1) / (crossings[-1] - crossings[0])
    assert measured == pytest.approx(math.sqrt(4 * k / m) / (2 * math.pi), rel=1e-2)


def test_zero_damping_conserves_energy(tmp_path):
    """Without damping the energy drifts by <= 1e-6 (relative) over 10 s."""
    model = lumped(tmp_path)
    q_eq = model.static_equilibrium(np.zeros(3))
    run = simulate(
        model, still_plan(model.rigid, 10.0), "base_link", 1e-3, q_c0=q_eq + [2e-3, 3e-3, -2e-3]
    )
    e = [
        energy(model, np.zeros(3), q, v)
        for q, v in zip(run.q_c[::500], run.v_c[::500], strict=True)
    ]
    swing = energy(model, np.zeros(3), run.q_c[0], run.v_c[0]) - energy(
        model, np.zeros(3), q_eq, np.zeros(3)
    )
    assert np.max(np.abs(np.array(e) - e[0])) / abs(e[0]) <= 1e-6
    assert np.max(np.abs(np.array(e) - e[0])) <= 1e-3 * swing  # and relative to the motion's


PAPER_WHEELS = [WheelSpec(n, np.zeros(3), 0.075, True) for n in ("phi_1", "phi_2")]


def paper_model(**settings):
    """The paper robot's compliant model of the ``vibration`` keys ``settings``."""
    rigid = RobotModel(PAPER_URDF)
    q0 = np.zeros(rigid.nv)
    q0[2], q0[5], q0[6] = math.pi / 2, math.pi / 4, -math.pi / 4
    return (
        rigid,
        q0,
        CompliantModel(rigid, "theta", PAPER_WHEELS, q0, VibrationConfig(**settings)),
    )


def test_rest_on_rough_floor_is_not_excited():
    """A platform at rest on a rough floor with a still arm does not move at all."""
    rigid, q0, model = paper_model()
    profiles = floor_profiles(FloorSpectrum(), 3, len(model.contacts))
    run = simulate(model, still_plan(rigid, 2.0, q0), "ee", 1e-3, profiles)
    assert np.max(np.abs(run.floor)) == 0.0
    assert np.max(np.abs(run.deviation)) < 1e-12


def moving_plan(rigid, q0, duration=2.0, dt=0.01):
    times = np.arange(int(round(duration / dt)) + 1) * dt
    q = np.tile(q0, (len(times), 1))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    w = 3.0  # both wheels and the arm's first joint: a smooth sine
    for j, amp in ((3, 4.0), (4, 4.0), (5, 0.3)):
        q[:, j] += amp * (1 - np.cos(w * times))
        qd[:, j] = amp * w * np.sin(w * times)
        qdd[:, j] = amp * w * w * np.cos(w * times)
    v = 0.075 * 0.5 * (qd[:, 3] + qd[:, 4])  # roll straight ahead (theta = pi/2: +y)
    q[:, 1] = 0.075 * 0.5 * (q[:, 3] + q[:, 4] - 2 * q0[3])
    qd[:, 1], qdd[:, 1] = v, 0.075 * 0.5 * (qdd[:, 3] + qdd[:, 4])
    return Plan(times, q, qd, qdd, 0, 1, 2)


def test_same_seed_same_numbers():
    """The same seed gives the same floor and the same run; another seed another floor."""
    rigid, q0, model = paper_model()
    plan = moving_plan(rigid, q0)
    runs = [
        simulate(model, plan, "ee", 2e-3, floor_profiles(FloorSpectrum(), s, 4)) for s in (5, 5, 6)
    ]
    assert np.array_equal(runs[0].deviation, runs[1].deviation)
    assert not np.array_equal(runs[0].floor, runs[2].floor)
    assert np.max(np.abs(runs[0].floor)) > 0
    spectrum = FloorSpectrum()
    heights = floor_profiles(spectrum, 0, 1)[0].heights
    assert np.std(heights) == pytest.approx(spectrum.rms(), rel=0.3)


def test_matches_hand_written_one_link_arm_on_heave_base(tmp_path):
    """A 1-link arm (joint about y) on a 1-DOF heave base, written out by hand, matches."""
    from scipy.integrate import solve_ivp

    mb, ma, lc, inertia, k, c = 30.0, 5.0, 0.4, 0.2, 4e4, 150.0
    rigid = body_urdf(tmp_path, mb, arm=(ma, lc, inertia))
    settings = VibrationConfig(
        coordinates=("heave",), contacts=[], casters=[(0.0, 0.0)], stiffness=k, damping=c
    )
    model = CompliantModel(rigid, "theta", [], np.zeros(rigid.nv), settings)
    amp, w = 0.8, 4.0
    times = np.arange(301) * 0.01
    Q = np.zeros((301, rigid.nv))
    Qd, Qdd = np.zeros_like(Q), np.zeros_like(Q)
    Q[:, 3], Qd[:, 3], Qdd[:, 3] = (
        amp * np.sin(w * times),
        amp * w * np.cos(w * times),
        -amp * w * w * np.sin(w * times),
    )
    run = simulate(model, Plan(times, Q, Qd, Qdd, 0, 1, 2), "link_1", 1e-3)
    M = mb + ma

    def rhs(t, y):  # M z'' - ma lc (cos q q'' - sin q q'^2) = -M g - k z - c z'
        q, qd, qdd = (
            amp * math.sin(w * t),
            amp * w * math.cos(w * t),
            -amp * w * w * math.sin(w * t),
        )
        return [
            y[1],
            (-M * G - k * y[0] - c * y[1] + ma * lc * (math.cos(q) * qdd - math.sin(q) * qd**2))
            / M,
        ]

    ref = solve_ivp(rhs, (0, 3.0), [-M * G / k, 0.0], t_eval=run.t, rtol=1e-11, atol=1e-13)
    motion = np.max(np.abs(ref.y[0] - ref.y[0][0]))
    assert motion > 1e-4
    assert np.max(np.abs(run.q_c[:, 0] - ref.y[0])) < 5e-4 * motion  # measured 1.3e-4


def test_hermite_matches_samples_and_derivatives():
    """Quintic Hermite reproduces a quintic, and its q' is the derivative of its q."""
    times = np.linspace(0.0, 1.0, 11)
    p = np.poly1d([0.3, -1.0, 0.5, 2.0, -1.0, 0.7])
    q, qd, qdd = (f(times)[:, None] for f in (p, p.deriv(), p.deriv(2)))
    t = np.linspace(0.0, 1.0, 997)
    a, b, cc = hermite(times, q, qd, qdd, t)
    assert np.allclose(a[:, 0], p(t), atol=1e-12) and np.allclose(
        cc[:, 0], p.deriv(2)(t), atol=1e-9
    )
    eps = 1e-6
    fd = (
        hermite(times, q, qd, qdd, t[1:-1] + eps)[0] - hermite(times, q, qd, qdd, t[1:-1] - eps)[0]
    ) / (2 * eps)
    assert np.allclose(fd, b[1:-1], atol=1e-7)


def test_contact_kinematics_against_pinocchio_and_finite_differences():
    """z_i(q_c) is the height of the contact point by Pinocchio's FK; G = dz/dq_c by FD."""
    import pinocchio as pin

    from mmplan.vibration import kernels

    rigid, q0, model = paper_model()
    q_c = np.array([0.01, -0.03, 0.02])
    heights, G = model.contact_kinematics(q_c)
    q = model.configuration(q0, q_c)
    pin.forwardKinematics(model.model, model.data, q)
    pose = model.data.oMi[model.chassis_joint]
    assert np.allclose([(pose * p)[2] for p in model.points], heights, atol=1e-14)
    eps = 1e-7
    fd = np.column_stack(
        [
            (model.contact_heights(q_c + e) - model.contact_heights(q_c - e)) / (2 * eps)
            for e in np.eye(3) * eps
        ]
    )
    assert np.allclose(fd, G, atol=1e-8)
    h2, G2 = np.empty(len(heights)), np.zeros_like(G)
    kernels.contact_kinematics(q_c, np.array([0, 1, 2]), model.points, model.z0, h2, G2)
    assert np.allclose(h2, heights, atol=1e-15) and np.allclose(G2, G, atol=1e-15)


def test_midpoint_kernel_equals_numpy():
    """The compiled step (chassis and a compliant arm mount) equals its numpy statement."""
    import pinocchio as pin

    from mmplan.vibration import kernels

    rng = np.random.default_rng(1)
    rigid, q0, model = paper_model(mount={"joint": "q_1", "stiffness": 5e3})
    nc = model.nc
    assert nc == 5
    q_c, v_c, a_prev = (rng.normal(size=nc) * s for s in (1e-3, 1e-2, 1.0))
    h = 1e-3
    qp, vp = q_c + h / 2 * v_c, v_c + h / 2 * a_prev
    full = pin.crba(model.model, model.data, model.configuration(q0, qp))
    M = model.mass_matrix_cc(model.configuration(q0, qp))
    bias, floor, rate = rng.normal(size=nc), rng.normal(size=4) * 1e-4, rng.normal(size=4) * 1e-3
    z, G = model.contact_kinematics(qp)
    f = model.k * (model.rest_heights - z + floor) + model.c * (rate - G @ vp)
    D = G.T @ (model.c[:, None] * G) + np.diag(model.joint_c)
    K = G.T @ (model.k[:, None] * G) + np.diag(model.joint_k)
    Q = G.T @ f - model.joint_k * qp - model.joint_c * vp
    a = np.linalg.solve(M + h / 2 * D + h * h / 4 * K, Q - bias + h / 2 * D @ a_prev)
    force = np.empty(4)
    qk, vk, ak = q_c.copy(), v_c.copy(), a_prev.copy()
    kernels.midpoint_step(
        qk, vk, ak, full, np.asarray(model.compliant, dtype=np.int64), bias, floor, rate,
        np.array([0, 1, 2]), model.points, model.z0, model.k, model.c, model.rest_heights,
        model.joint_k, model.joint_c, h, force,
    )  # fmt: skip
    assert np.allclose(ak, a, rtol=1e-10) and np.allclose(force, f, rtol=1e-12)
    assert np.allclose(vk, v_c + h * a) and np.allclose(qk, q_c + h * (v_c + h / 2 * a))


def test_compliant_mount_static_deflection_and_energy():
    """A compliant arm mount sags by the arm's gravity moment / k and conserves energy."""
    import pinocchio as pin

    rigid, q0, model = paper_model(
        mount={"joint": "q_1", "stiffness": 2e4, "damping": 0.0}, damping=0.0
    )
    q_eq = model.static_equilibrium(q0)
    pin.centerOfMass(model.model, model.data, model.configuration(q0, np.zeros(5)))
    j = model.model.getJointId("q_1")
    pin.computeSubtreeMasses(model.model, model.data)
    arm_mass = model.data.mass[j]
    com = model.data.com[j]  # in q_1's frame, which is the mount frame rotated by q_1
    moment_y = arm_mass * 9.81 * (np.cos(q0[5]) * com[0] - np.sin(q0[5]) * com[1])
    assert q_eq[4] == pytest.approx(moment_y / 2e4, rel=2e-2)
    plan = still_plan(rigid, 2.0, q0)
    lumped_mount = simulate(model, plan, "ee", 1e-3, q_c0=q_eq + [0, 0, 0, 1e-3, -1e-3])
    e = [
        energy(model, q0, q, v)
        for q, v in zip(lumped_mount.q_c[::250], lumped_mount.v_c[::250], strict=True)
    ]
    assert np.max(np.abs(np.array(e) - e[0])) / abs(e[0]) <= 1e-6


@pytest.mark.parametrize("name", sorted(p.name for p in CONFIGS.glob("*_eq20.yaml")))
def test_every_shipped_robot_stands_on_its_contacts(name):
    """Every shipped task file's robot gets a compliant model that holds it at rest."""
    from mmplan.config import load_task_file
    from mmplan.planner import Planner
    from mmplan.vibration.execute import compliant_model, modes_hz

    loaded = load_task_file(CONFIGS / name)
    planner = Planner.from_task_file(loaded)
    model = compliant_model(loaded, planner, planner.q0)
    q_eq = model.static_equilibrium(planner.q0)
    assert abs(q_eq[0]) < 0.01 and np.all(np.abs(q_eq[1:]) < 0.02)
    assert 1.0 < min(modes_hz(model, planner.q0, q_eq)) and len(model.contacts) >= 3
    run = simulate(model, still_plan(planner.model, 0.1, planner.q0), loaded.config.task.frame)
    assert run.status == "ok" and np.max(np.abs(run.deviation)) < 1e-12


def test_vectorised_configurations_equal_pinocchio_integrate():
    """configurations() (the loop's fast path) equals configuration() row by row."""
    rigid, q0, model = paper_model(mount={"joint": "q_1", "stiffness": 5e3})
    rows = q0 + np.random.default_rng(2).normal(size=(5, rigid.nv))
    q_c = np.array([0.01, 0.02, -0.03, 0.04, -0.05])
    fast = model.configurations(rows)
    fast[:, model.compliant_q] = q_c
    slow = np.array([model.configuration(r, q_c) for r in rows])
    assert np.allclose(fast, slow, atol=1e-15)


def test_excitations_switch_independently():
    """Driving with a still arm: no excitation with both switched off; each alone excites."""
    rigid, q0, model = paper_model()
    plan = moving_plan(rigid, q0)
    still_arm = Plan(plan.times, plan.q.copy(), plan.q_dot.copy(), plan.q_ddot.copy(), 0, 1, 2)
    for array, value in ((still_arm.q, q0[5]), (still_arm.q_dot, 0.0), (still_arm.q_ddot, 0.0)):
        array[:, 5] = value
    profiles = floor_profiles(FloorSpectrum(), 1, len(model.contacts))

    def peak(floor, inertial):
        run = simulate(model, still_arm, "ee", 2e-3, profiles if floor else None, inertial)
        return np.max(np.abs(run.deviation))

    assert peak(False, False) < 1e-12
    assert peak(True, False) > 1e-5 and peak(False, True) > 1e-5


@pytest.mark.parametrize(
    "name", ["z1_mecanum_pose_eq20.yaml", "z1_car_like_pose_eq20.yaml", "paper_eq20.yaml"]
)
def test_floor_is_read_at_each_contacts_ground_speed(tmp_path, name):
    """Each contact reads the floor at the distance it covers on the ground: the rate of
    its floor distance is the speed of its contact point (from the base twist, written
    out here), so a mecanum wheel, whose contact slides along its rollers, is read at
    its path length (not at r phi: on a diagonal drive phi' = 0). (1e-4: ||A q'|| of the
    paper's RK4 run reaches 1.6e-5 m/s at its q_2 = 0 crossing.)"""
    import yaml

    from mmplan.config import load_task_file
    from mmplan.planner import Planner
    from mmplan.vibration.execute import compliant_model, plan_of_task_file
    from mmplan.vibration.simulate import contact_distances

    data = yaml.safe_load((CONFIGS / name).read_text())
    data["robot"]["urdf"] = str((CONFIGS / data["robot"]["urdf"]).resolve())
    data["simulation"].update(duration=1.0, dt=0.01)
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    loaded = load_task_file(path)
    planner = Planner.from_task_file(loaded)
    run = plan_of_task_file("r", loaded, planner)
    model = compliant_model(loaded, planner, planner.q0)
    plan = run.plan
    _, rate = contact_distances(model, plan, plan.times, plan.q, plan.q_dot, 0.01)
    th, w = plan.q[:, plan.theta_index], plan.q_dot[:, plan.theta_index]
    for i, contact in enumerate(model.contacts):
        px, py = contact.point[0], contact.point[1]  # in the chassis frame
        vx = plan.q_dot[:, plan.x_index] - w * (np.sin(th) * px + np.cos(th) * py)
        vy = plan.q_dot[:, plan.y_index] + w * (np.cos(th) * px - np.sin(th) * py)
        np.testing.assert_allclose(np.abs(rate[:, i]), np.hypot(vx, vy), rtol=0, atol=1e-4)
    assert np.max(np.abs(rate)) > 1e-3  # the base moves
