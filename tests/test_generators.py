"""Generators of Eq. (13) and Eq. (20): imposed error dynamics, projector, weights, damping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mmplan.exceptions import MmplanError, SingularityError
from mmplan.generators import Gains, PseudoInverse, VibrationReduction
from mmplan.references import Circle
from mmplan.tasks import PositionTask

LL, LV, LC = 1.0, 2.0, 3.0


@pytest.fixture(scope="module")
def planar_task(paper_model):
    return PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))


def build(cls, model, task, platform, **kw):
    return cls(model, task, platform, Gains(LL, LV, LC), **kw)


def random_state(rng):
    q = rng.normal(size=7) * 2
    q[6] = rng.uniform(0.3, 2.8)  # away from the arm singularity
    return q, rng.normal(size=7)


def extended_system(model, task, platform, t, q, v):
    """Jx and b of Eq. (13), assembled here from the parts independently of the generator."""
    model.update(q, v)
    ts = task.compute(model, v, t)
    d, dd, ddd = task.reference.sample(t)
    kin = model.frame_kinematics(task.frame_id, q, v)
    e = kin.position[:2] - d
    J = kin.jacobian[:2]
    assert np.allclose(ts.error, e) and np.allclose(ts.jacobian, J)
    A = platform.compute_matrix(q)
    b = np.concatenate(
        [
            kin.drift[:2] - ddd + LV * (J @ v - dd) + LL * e,
            platform.compute_drift(q, v) + LC * (A @ v),
        ]
    )
    return np.vstack([J, A]), b


@pytest.mark.parametrize("cls", [PseudoInverse, VibrationReduction])
def test_acceleration_imposes_the_error_dynamics(
    paper_model, planar_task, paper_platform, rng, cls
):
    """Jx q'' = -b: e'' + Lv e' + Ll e = 0 and (A q')' + Lc A q' = 0 hold for both generators."""
    gen = build(cls, paper_model, planar_task, paper_platform)
    for _ in range(10):
        q, v = random_state(rng)
        t = rng.uniform(0, 30)
        Jx, b = extended_system(paper_model, planar_task, paper_platform, t, q, v)
        a = gen.acceleration(t, q, v)
        assert np.allclose(Jx @ a, -b, atol=1e-9)


def test_eq13_is_the_minimum_norm_solution(paper_model, planar_task, paper_platform, rng):
    """Eq. (13) returns -Jx# b, the least-norm solution (equal to numpy's pinv)."""
    gen = build(PseudoInverse, paper_model, planar_task, paper_platform)
    q, v = random_state(rng)
    Jx, b = extended_system(paper_model, planar_task, paper_platform, 1.0, q, v)
    assert np.allclose(gen.acceleration(1.0, q, v), -np.linalg.pinv(Jx) @ b, atol=1e-10)


def test_eq20_adds_the_projected_null_space_term(paper_model, planar_task, paper_platform, rng):
    """Eq. (20) - Eq. (13) = (I - Jx# Jx) (c/(c+1) grad v - 1/(gamma (c+1)) [q_p'; 0])."""
    gamma = 0.7
    g13 = build(PseudoInverse, paper_model, planar_task, paper_platform)
    g20 = build(VibrationReduction, paper_model, planar_task, paper_platform, gamma=gamma)
    for _ in range(5):
        q, v = random_state(rng)
        Jx, _ = extended_system(paper_model, planar_task, paper_platform, 2.0, q, v)
        ev = g20.evaluate(2.0, q, v)
        s = np.hypot(np.linalg.norm(ev.error), np.linalg.norm(ev.error_rate))
        c = s / (1 + s)
        paper_model.update(q)
        _, grad = g20.manipulability.gradient(paper_model.frame_jacobian(planar_task.frame_id))
        qp_dot = v.copy()
        qp_dot[5:] = 0
        q0 = c / (c + 1) * grad - qp_dot / (gamma * (c + 1))
        projector = np.eye(7) - np.linalg.pinv(Jx) @ Jx
        expected = g13.acceleration(2.0, q, v) + projector @ q0
        assert ev.switching == pytest.approx(c)
        assert np.allclose(ev.q_ddot, expected, atol=1e-9)


def test_damping_term_removes_platform_energy(paper_model, planar_task, paper_platform):
    """On the reference (c = 0) the null-space term alone decelerates a moving platform."""
    gen = build(VibrationReduction, paper_model, planar_task, paper_platform)
    q = np.zeros(7)
    q[5], q[6] = 0.3, 1.2
    q0, _, c = gen.null_space_acceleration(0.0, q, np.ones(7), np.zeros(2), np.zeros(2))
    assert c == 0.0
    assert np.array_equal(q0, -np.array([1, 1, 1, 1, 1, 0, 0.0]))


@settings(max_examples=60, deadline=None)
@given(arrays(float, (5, 7), elements=st.floats(-10, 10)), st.floats(0.0, 1.0))
def test_projector_identities(Jx, damping):
    """Jx (I - Jx# Jx) = 0 and the projector is idempotent whenever Jx has full row rank."""
    sv = np.linalg.svd(Jx, compute_uv=False)
    if not sv[-1] > 1e-2 * sv[0]:
        return  # ill-conditioned: the normal equations below lose too many digits
    pinv = Jx.T @ np.linalg.solve(Jx @ Jx.T, np.eye(5))
    P = np.eye(7) - pinv @ Jx
    assert np.allclose(Jx @ P, 0, atol=1e-8)
    assert np.allclose(P @ P, P, atol=1e-8)
    # Damped form used by the generator: q0 - Jx^T G^-1 Jx q0 with G = Jx Jx^T + l^2 I.
    q0 = np.arange(7.0)
    G = Jx @ Jx.T + damping**2 * np.eye(5)
    damped = q0 - Jx.T @ np.linalg.solve(G, Jx @ q0)
    U, S, Vt = np.linalg.svd(Jx, full_matrices=False)
    damped_pinv = Vt.T @ np.diag(S / (S**2 + damping**2)) @ U.T  # SVD form, independent
    assert np.allclose(damped, q0 - damped_pinv @ Jx @ q0, atol=1e-8)
    if damping == 0:
        assert np.allclose(damped, P @ q0, atol=1e-8)


def test_damped_pseudo_inverse(paper_model, planar_task, paper_platform, rng):
    """lambda > 0 damps the task rows only (METHOD.md): A q'' = -b_A exactly, and q'' is
    the minimiser of ||x - q0''||^2 + ||J x + b_J||^2 / lambda^2 on A x = -b_A (solved
    here independently through a null-space basis of A); lambda = 0 is Eq. (13)."""
    gen = build(PseudoInverse, paper_model, planar_task, paper_platform, damping=0.1)
    q, v = random_state(rng)
    Jx, b = extended_system(paper_model, planar_task, paper_platform, 0.5, q, v)
    J, A, b_J, b_A = Jx[:2], Jx[2:], b[:2], b[2:]
    a = gen.acceleration(0.5, q, v)
    assert np.allclose(A @ a, -b_A, atol=1e-12)
    x_p = np.linalg.lstsq(A, -b_A, rcond=None)[0]
    Z = np.linalg.svd(A)[2][3:].T  # orthonormal basis of null(A), (7, 4)
    # min_z ||x_p + Z z||^2 + ||J (x_p + Z z) + b_J||^2 / lambda^2
    M = np.vstack([Z, J @ Z / 0.1])
    rhs = -np.r_[x_p, (J @ x_p + b_J) / 0.1]
    expected = x_p + Z @ np.linalg.lstsq(M, rhs, rcond=None)[0]
    assert np.allclose(a, expected, atol=1e-10)
    exact = build(PseudoInverse, paper_model, planar_task, paper_platform).acceleration(0.5, q, v)
    assert np.allclose(exact, -Jx.T @ np.linalg.solve(Jx @ Jx.T, b), atol=1e-10)


def test_rank_loss_raises_singularity_error(paper_model, paper_platform):
    """A task row the robot cannot move (z of the planar SCARA) makes Jx rank-deficient:
    SingularityError without damping, a finite solution with damping."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0, 0.3], 0.4), ("x", "y", "z"))
    with pytest.raises(SingularityError, match="lost rank.*damping"):
        build(PseudoInverse, paper_model, task, paper_platform).acceleration(
            0.0, np.zeros(7), np.zeros(7)
        )
    a = build(PseudoInverse, paper_model, task, paper_platform, damping=0.05).acceleration(
        0.0, np.zeros(7), np.zeros(7)
    )
    assert np.all(np.isfinite(a))


def test_invalid_parameters(paper_model, planar_task, paper_platform):
    """Non-positive gains, negative damping and gains of the wrong length are rejected."""
    with pytest.raises(MmplanError, match="gain Lv must be positive"):
        Gains(Lv=0.0)
    with pytest.raises(MmplanError, match="gain Ll has 3 values, expected 1 or 2"):
        PseudoInverse(paper_model, planar_task, paper_platform, Gains(Ll=[1, 2, 3]))
    with pytest.raises(MmplanError, match="damping must be >= 0"):
        PseudoInverse(paper_model, planar_task, paper_platform, damping=-1)


def test_numerical_rank_loss_is_detected(rng):
    """Exactly dependent task rows (row 2 = 3 x row 1) give a singular Jx: the compiled
    solve reports it (round-off leaves a tiny positive pivot) instead of a wrong q''."""
    from mmplan import kernels

    J = rng.normal(size=(2, 7))
    J[1] = 3.0 * J[0]
    A = rng.normal(size=(3, 7))
    args = (
        rng.normal(size=2),
        rng.normal(size=2),
        rng.normal(size=2),
        A,
        rng.normal(size=3),
        rng.normal(size=7),
        np.ones(2),
        np.ones(2),
        np.ones(3),
        np.zeros(7),
    )
    out = (np.empty(7), np.empty(3))
    assert not kernels.solve_extended(J, *args, 0.0, *out)
    assert kernels.solve_extended(J, *args, 1e-2, *out)  # damped: well posed
    J[1, 0] += 1e-2  # independent rows again: solved
    assert kernels.solve_extended(J, *args, 0.0, *out)
