"""Compiled kernels: Cholesky, the Eq. (13)/(20) solve and the O(n) manipulability
gradient against independent numpy forms, on the paper's robot and generated chains."""

from __future__ import annotations

import numpy as np
import pytest

from mmplan import kernels
from mmplan.model import RobotModel
from mmplan.objectives import Manipulability
from mmplan.synthetic import chain_urdf


@pytest.fixture(scope="module")
def chains(tmp_path_factory):
    """Spatial chains of 3, 6 and 12 joints on the differential-drive base."""
    folder = tmp_path_factory.mktemp("chains")
    models = {}
    for n in (3, 6, 12):
        path = folder / f"chain_{n}.urdf"
        path.write_text(chain_urdf(n))
        models[n] = RobotModel(path)
    return models


def arm_of(model):
    """Indices of the arm joints j_1 ... j_n (Pinocchio may order them before the wheels)."""
    return model.indices([n for n in model.coordinate_names if n.startswith("j_")])


def test_cholesky_solves_spd_systems(rng):
    """cholesky_in_place + cholesky_solve_in_place solve G x = y like numpy for SPD G."""
    for s in (1, 2, 5, 9):
        B = rng.normal(size=(s, s + 2))
        G = B @ B.T + 0.1 * np.eye(s)
        y = rng.normal(size=s)
        L = G.copy()
        assert kernels.cholesky_in_place(L)
        x = y.copy()
        kernels.cholesky_solve_in_place(L, x)
        assert np.allclose(x, np.linalg.solve(G, y), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize(
    "G", [np.diag([1.0, 0.0, 2.0]), np.diag([1.0, -1.0]), np.array([[1.0, np.nan], [np.nan, 1.0]])]
)
def test_cholesky_rejects_non_positive_definite(G):
    """A zero, negative or NaN pivot reports failure (the generator's SingularityError)."""
    assert not kernels.cholesky_in_place(G.copy())


def test_solve_extended_matches_the_formula(rng):
    """solve_extended = q0 - Jx^T (Jx Jx^T + l^2 I)^-1 (b + Jx q0) and returns A q'."""
    m, k, nv = 3, 3, 12
    J, A = rng.normal(size=(m, nv)), rng.normal(size=(k, nv))
    drift, e, de = rng.normal(size=m), rng.normal(size=m), rng.normal(size=m)
    a_drift, v, q0 = rng.normal(size=k), rng.normal(size=nv), rng.normal(size=nv)
    Ll, Lv, Lc = np.array([1.0, 2, 3]), np.array([2.0, 3, 4]), np.array([3.0, 1, 2])
    for damping in (0.0, 0.3):
        out, residual = np.empty(nv), np.empty(k)
        assert kernels.solve_extended(
            J, drift, e, de, A, a_drift, v, Ll, Lv, Lc, q0, damping**2, out, residual
        )
        Jx = np.vstack([J, A])
        b = np.concatenate([drift + Lv * de + Ll * e, a_drift + Lc * (A @ v)])
        G = Jx @ Jx.T + damping**2 * np.eye(m + k)
        assert np.allclose(out, q0 - Jx.T @ np.linalg.solve(G, b + Jx @ q0), atol=1e-10)
        assert np.allclose(residual, A @ v, atol=1e-12)


def einsum_gradient(manip, jacobian):
    """The O(n^2) reference: v * sum(K * dJr/dq_i) from the full kinematic Hessian."""
    Jr = manip.arm_jacobian(jacobian)
    M = Jr @ Jr.T
    v = np.sqrt(np.linalg.det(M))
    K = np.linalg.solve(M, Jr)[:, manip._chain_in_arm]
    grad = np.zeros(manip.nv)
    grad[manip.chain] = v * np.einsum("imj,mj->i", manip.jacobian_derivative(jacobian), K)
    return v, grad


ROW_SETS = ([0, 1, 2], [0, 1], [0, 1, 2, 3, 4, 5], [2, 4])


@pytest.mark.parametrize("n,rows", [(n, r) for n in (3, 6, 12) for r in ROW_SETS if len(r) <= n])
def test_gradient_equals_the_hessian_form(chains, rng, n, rows):
    """The O(n) cumulative-sum gradient equals the O(n^2) Hessian einsum on spatial chains."""
    model = chains[n]
    arm = arm_of(model)
    manip = Manipulability(model, model.frame_id("ee"), np.array(rows), arm)
    for _ in range(5):
        q = rng.normal(size=model.nv)
        model.update(q)
        J = model.frame_jacobian(manip.frame_id)
        v, grad = manip.gradient(J)
        v_ref, grad_ref = einsum_gradient(manip, J)
        assert v == pytest.approx(v_ref, rel=1e-9)
        assert manip.value(J) == pytest.approx(v_ref, rel=1e-9)
        assert np.allclose(grad, grad_ref, rtol=1e-8, atol=1e-10 * max(1.0, abs(v)))


def test_gradient_of_a_long_chain_matches_finite_differences(chains, rng):
    """On the 12-joint chain, grad v equals central differences of v (3-D position rows)."""
    model = chains[12]
    manip = Manipulability(model, model.frame_id("ee"), np.array([0, 1, 2]), arm_of(model))
    q = rng.normal(size=model.nv)
    model.update(q)
    v, grad = manip.gradient(model.frame_jacobian(manip.frame_id))
    h = 1e-6
    fd = np.zeros(model.nv)
    for i in range(model.nv):
        dq = np.zeros(model.nv)
        dq[i] = h
        values = []
        for sign in (1, -1):
            model.update(q + sign * dq)
            values.append(manip.value(model.frame_jacobian(manip.frame_id)))
        fd[i] = (values[0] - values[1]) / (2 * h)
    assert v > 1e-3
    assert np.allclose(grad, fd, atol=1e-7)


def test_near_singular_gradient_uses_the_qr_fallback(paper_model):
    """At q2 = 1e-7 (pivot ratio below the threshold) v and grad are still right, finite."""
    manip = Manipulability(
        paper_model, paper_model.frame_id("ee"), np.array([0, 1]), np.array([5, 6])
    )
    q = np.zeros(7)
    q[6] = 1e-7
    paper_model.update(q)
    J = paper_model.frame_jacobian(manip.frame_id)
    assert (
        kernels.manipulability_gradient(
            J,
            paper_model.data.oMi[manip.base_joint].rotation,
            manip._arm64,
            manip._rows64,
            manip._chain_in_arm,
            manip._chain_coordinates,
            np.zeros(7),
            True,
        )
        == -1.0
    )
    v, grad = manip.gradient(J)
    assert v == pytest.approx(abs(np.sin(1e-7)), rel=1e-6)
    assert grad[6] == pytest.approx(np.cos(1e-7), rel=1e-6)
    assert np.all(grad[:5] == 0) and abs(grad[5]) < 1e-12  # dv/dq_1 = 0


def test_integrator_kernels_equal_the_numpy_formulas(rng):
    """rk4_step and sampled_step (compiled arithmetic) equal classical RK4 and the
    constant-acceleration hold written out in numpy, to round-off."""
    from mmplan.integrators import rk4_step, sampled_step

    K = rng.normal(size=(5, 5))

    def g(t, q, v):
        return -K @ q - 0.3 * v + np.sin(t)

    q, v, dt, t = rng.normal(size=5), rng.normal(size=5), 0.01, 0.4
    a1 = g(t, q, v)
    h = dt / 2
    k2v, k2a = v + h * a1, g(t + h, q + h * v, v + h * a1)
    k3v, k3a = v + h * k2a, g(t + h, q + h * k2v, v + h * k2a)
    k4v, k4a = v + dt * k3a, g(t + dt, q + dt * k3v, v + dt * k3a)
    q_ref = q + dt / 6 * (v + 2 * k2v + 2 * k3v + k4v)
    v_ref = v + dt / 6 * (a1 + 2 * k2a + 2 * k3a + k4a)
    q_next, v_next = rk4_step(g, t, q, v, dt, a1)
    assert np.allclose(q_next, q_ref, rtol=1e-14, atol=1e-15)
    assert np.allclose(v_next, v_ref, rtol=1e-14, atol=1e-15)
    q_hold, v_hold = sampled_step(q, v, a1, dt)
    assert np.allclose(q_hold, q + dt * v + dt**2 / 2 * a1, rtol=1e-15, atol=1e-16)
    assert np.allclose(v_hold, v + dt * a1, rtol=1e-15, atol=1e-16)
