"""Secondary objectives: manipulability and its analytic gradient, damping, switching."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mmplan.exceptions import MmplanError
from mmplan.objectives import Manipulability, PaperWeights, PlatformDamping, switching_function

ARM = np.array([5, 6])


def manipulability_at(model, manip, q):
    model.update(q)
    return manip.value(model.frame_jacobian(manip.frame_id))


@pytest.fixture(scope="module")
def planar_manip(paper_model):
    return Manipulability(paper_model, paper_model.frame_id("ee"), np.array([0, 1]), ARM)


def test_platform_frame_is_the_heading_joint(planar_manip, paper_model):
    """Jr is expressed in the frame of theta, the last platform joint moving the ee."""
    assert paper_model.model.names[planar_manip.base_joint] == "theta"


def test_value_is_l1_l2_sin_q2(paper_model, planar_manip, rng):
    """For the SCARA arm, v = l1 l2 |sin q2| (independent of the platform and of q1)."""
    for _ in range(10):
        q = rng.normal(size=7) * 3
        assert manipulability_at(paper_model, planar_manip, q) == pytest.approx(
            abs(np.sin(q[6])), abs=1e-12
        )


@pytest.mark.parametrize("rows", [[0, 1], [0, 1, 2], [0, 5], [1, 5], [0, 1, 3, 4, 5]])
def test_gradient_matches_finite_differences(paper_model, rng, rows):
    """grad_q v equals central differences of v in every coordinate, platform ones ~ 0."""
    manip = Manipulability(paper_model, paper_model.frame_id("ee"), np.array(rows), ARM)
    h = 1e-6
    checked = 0
    for _ in range(20):
        q = rng.normal(size=7) * 2
        paper_model.update(q)
        v, grad = manip.gradient(paper_model.frame_jacobian(manip.frame_id))
        if v < 1e-2:
            continue  # singular rows (e.g. z) have v = 0 and no gradient
        fd = np.zeros(7)
        for i in range(7):
            dq = np.zeros(7)
            dq[i] = h
            fd[i] = (
                manipulability_at(paper_model, manip, q + dq)
                - manipulability_at(paper_model, manip, q - dq)
            ) / (2 * h)
        assert np.allclose(grad, fd, atol=1e-7)
        checked += 1
    # Rows the 2-joint arm cannot serve (z, or 5 rows) give v = 0 everywhere.
    assert checked > 5 if len(rows) == 2 else checked == 0


def test_jacobian_derivative_matches_finite_differences(paper_model, planar_manip, rng):
    """The kinematic Hessian (dJr/dq over the arm chain) equals differences of Jr."""
    h = 1e-6
    q = rng.normal(size=7)
    paper_model.update(q)
    dJ = planar_manip.jacobian_derivative(paper_model.frame_jacobian(planar_manip.frame_id))
    for a, i in enumerate(planar_manip.chain):
        dq = np.zeros(7)
        dq[i] = h
        paper_model.update(q + dq)
        plus = planar_manip.arm_jacobian(paper_model.frame_jacobian(planar_manip.frame_id))
        paper_model.update(q - dq)
        minus = planar_manip.arm_jacobian(paper_model.frame_jacobian(planar_manip.frame_id))
        assert np.allclose(dJ[a], (plus - minus) / (2 * h), atol=1e-7)


def test_accuracy_near_singularity(paper_model, planar_manip):
    """Close to the stretched arm, v = |sin q2| and dv/dq2 = cos q2 stay accurate (QR
    path), where forming Jr Jr^T would lose half the digits."""
    for q2 in (1e-4, 1e-7, 1e-9):
        q = np.zeros(7)
        q[2], q[5], q[6] = 1.0, 0.3, q2
        paper_model.update(q)
        v, grad = planar_manip.gradient(paper_model.frame_jacobian(planar_manip.frame_id))
        assert v == pytest.approx(np.sin(q2), rel=1e-6)
        assert grad[6] == pytest.approx(np.cos(q2), rel=1e-6)
        assert np.all(grad[:5] == 0) and abs(grad[5]) < 1e-9  # dv/dq_1 = 0


def test_loose_chain_joint_is_rejected(paper_model):
    """A joint moving the task frame that is neither platform nor arm is an error."""
    with pytest.raises(MmplanError, match=r"\['q_1'\] move frame 'ee'.*arm_joints"):
        Manipulability(
            paper_model, paper_model.frame_id("ee"), np.array([0, 1]), np.array([6]), np.arange(5)
        )


def test_platform_damping_selects_platform_rates():
    """[q_p'; 0] keeps the platform rates and zeroes the arm's; energy is half its square."""
    damping = PlatformDamping(7, np.arange(5))
    v = np.arange(1.0, 8.0)
    assert np.array_equal(damping.velocity(v), [1, 2, 3, 4, 5, 0, 0])
    assert damping.energy(v) == pytest.approx(0.5 * (1 + 4 + 9 + 16 + 25))


@given(st.floats(0, 1e6), st.floats(0, 1e6))
def test_switching_function_range(e, de):
    """c = s/(1+s) lies in [0, 1), is 0 on the reference and grows with the error."""
    c = switching_function(e, de)
    assert 0 <= c < 1
    assert c == pytest.approx(np.hypot(e, de) / (1 + np.hypot(e, de)))
    assert switching_function(e + 1, de) >= c


@settings(max_examples=50)
@given(st.floats(0, 0.999999), st.floats(1e-3, 1e3))
def test_paper_weights(c, gamma):
    """alpha = c/(c+1) and beta = 1/(gamma (c+1)) (Eq. (20), METHOD.md form)."""
    alpha, beta = PaperWeights(gamma)(c)
    assert alpha == pytest.approx(c / (c + 1))
    assert beta == pytest.approx(1 / (gamma * (c + 1)))


def test_weights_reject_non_positive_gamma():
    """gamma must be a positive coefficient."""
    with pytest.raises(ValueError, match="gamma must be positive"):
        PaperWeights(0.0)


def test_generators_on_one_model_share_its_manipulability(paper_model, paper_platform):
    """Manipulability.of builds one manipulability per model and arguments
    (RobotModel.shared): two generators of one task share it (a sweep's points do not
    each rebuild and re-check it), other rows or another model get their own, and it
    computes what a manipulability built afresh does, to the bit."""
    from mmplan.generators import VibrationReduction
    from mmplan.model import RobotModel
    from mmplan.references import Circle
    from mmplan.tasks import PositionTask

    from .conftest import PAPER_URDF

    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    first, second = (VibrationReduction(paper_model, task, paper_platform) for _ in range(2))
    assert first.manipulability is second.manipulability
    ee, arm, base = paper_model.frame_id("ee"), first.arm_indices, paper_platform.platform_indices
    assert Manipulability.of(paper_model, ee, np.array([0, 1]), arm, base) is first.manipulability
    assert Manipulability.of(paper_model, ee, np.array([0, 1, 2]), arm, base) is not (
        first.manipulability
    )
    other = RobotModel(PAPER_URDF)
    fresh = Manipulability(other, ee, np.array([0, 1]), arm, base)
    q = np.array([0.2, -0.4, 0.7, 0.1, -0.3, 0.9, -1.1])
    results = []
    for model, manip in ((paper_model, first.manipulability), (other, fresh)):
        model.update(q)
        results.append(manip.gradient(model.frame_jacobian(ee)))
    assert results[0][0] == results[1][0] and np.array_equal(results[0][1], results[1][1])
    reader = paper_model.frame_terms_reader(ee)
    assert paper_model.frame_terms_reader(ee) is reader
    assert other.frame_terms_reader(ee) is not reader
