"""The compiled evaluation (mmplan.generators.compiled): one kernel call gives what the
Python path gives, to the bit, wherever the platform and the objectives have a compiled
form (a task without one, the pose task, hands its Python terms in); anything else (a
plugged-in objective, a damped generator) keeps the Python path."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.exceptions import MmplanError
from mmplan.generators import Gains, PseudoInverse, VibrationReduction
from mmplan.generators.compiled import FusedEvaluation
from mmplan.kernels import generators as generator_kernels
from mmplan.planner import Planner
from mmplan.references import Circle
from mmplan.tasks import PositionTask

from .conftest import CONFIGS
from .test_objective_family import ElbowSpring


def python_path(gen, t, q, v, step=None):
    """The same evaluation without the compiled call."""
    fused, gen._fused = gen._fused, None
    try:
        return gen._evaluate(t, q, v, step, True)
    finally:
        gen._fused = fused


def same(a, b) -> bool:
    """Equal to the bit, nan equal to nan, None to None."""
    if a is None or b is None:
        return a is b
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def outcome(evaluate, *args):
    """``evaluate(*args)``, or the text of the MmplanError it raised (at random states a
    base's joint limits may contradict its rows: both paths must say so alike)."""
    try:
        return evaluate(*args)
    except MmplanError as exc:
        return f"{type(exc).__name__}: {exc}"


def assert_same(fused_ev, python_ev) -> None:
    for name, a, b in zip(fused_ev._fields, fused_ev, python_ev, strict=True):
        assert same(a, b), name


@pytest.fixture(scope="module")
def planar_task(paper_model):
    return PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))


@pytest.mark.parametrize("cls", [PseudoInverse, VibrationReduction])
@pytest.mark.parametrize("gamma", [1.0, 0.3])
def test_the_compiled_call_is_the_python_path_to_the_bit(
    paper_model, planar_task, paper_platform, rng, cls, gamma
):
    """Eq. (13) and Eq. (20) on the paper robot: every recorded quantity equal to the
    bit at random states, with and without recording (RK4's stages), near the arm's
    singularity (the QR path of the manipulability) and on it (v = 0)."""
    kw = {"gamma": gamma} if cls is VibrationReduction else {}
    gen = cls(paper_model, planar_task, paper_platform, Gains(1.0, 2.0, 3.0), **kw)
    assert gen.evaluate(0.0, np.zeros(7), np.zeros(7)) is not None
    assert isinstance(gen._fused, FusedEvaluation)
    for i in range(300):
        q, v = rng.uniform(-3, 3, 7), rng.uniform(-1, 1, 7)
        if i % 10 == 0:
            q[6] = (0.0, 1e-9, 1e-4, -2e-3, math.pi)[i // 10 % 5]
        t = rng.uniform(0, 30)
        assert_same(gen.evaluate(t, q, v), python_path(gen, t, q, v))
        assert same(gen.acceleration(t, q, v), python_path(gen, t, q, v).q_ddot)
        fused = gen._evaluate(t, q, v, None, False)
        assert math.isnan(fused.manipulability) or cls is VibrationReduction
        assert same(fused.q_ddot, python_path(gen, t, q, v).q_ddot)


@pytest.mark.parametrize("name", ["panda_position_eq20"])
def test_the_bounded_solve_sees_the_same_terms(name, rng):
    """With joint limits (the bounded solve where the closed form breaks them), two
    generators of one task file, one compiled and one not, fed the same states, give
    the same evaluations to the bit (the solver keeps a warm start: each its own)."""
    compiled = Planner.from_yaml(CONFIGS / f"{name}.yaml").generator
    plain = Planner.from_yaml(CONFIGS / f"{name}.yaml").generator
    plain._fused = None
    bounded = 0
    for _ in range(150):
        q = rng.uniform(-2, 2, compiled.nv)
        v = rng.uniform(-1, 1, compiled.nv) * rng.choice([1e-3, 1.0])
        t = rng.uniform(0, 30)
        step = compiled.step_constraints(q, v)
        a = compiled.evaluate(t, q, v, step)
        assert_same(a, plain.evaluate(t, q, v, step))
        bounded += a.bounded is not None
    assert isinstance(compiled._fused, FusedEvaluation) and plain._fused is None
    assert bounded > 0


def test_a_plan_is_the_same_to_the_bit(tmp_path):
    """A short paper plan, compiled and not: every sample equal."""
    a = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    b = Planner.from_yaml(CONFIGS / "paper_eq20.yaml")
    b.generator._fused = None
    import dataclasses

    ra = dataclasses.replace(a, duration=2.0).run()
    rb = dataclasses.replace(b, duration=2.0).run()
    assert isinstance(a.generator._fused, FusedEvaluation) and b.generator._fused is None
    for field in ("q", "q_dot", "q_ddot", "error", "manipulability", "constraint_residual"):
        assert np.array_equal(getattr(ra, field), getattr(rb, field)), field


def test_what_has_no_compiled_form_keeps_the_python_path(paper_model, planar_task, paper_platform):
    """A plugged-in objective without a compiled form, a damped generator: no compiled
    call, the Python path."""
    q, v = np.full(7, 0.3), np.full(7, 0.1)

    def fused_of(gen):
        gen.evaluate(0.5, q, v)
        return gen._fused

    spring = ElbowSpring(7, 6, 2.0)
    gen = VibrationReduction(paper_model, planar_task, paper_platform, objectives=[spring])
    assert fused_of(gen) is None
    gen = VibrationReduction(paper_model, planar_task, paper_platform, damping=0.01)
    assert fused_of(gen) is None

    assert isinstance(
        fused_of(VibrationReduction(paper_model, planar_task, paper_platform)), FusedEvaluation
    )


def test_python_norm_is_math_hypot_to_the_bit(rng):
    """The kernel's ``math.hypot`` (CPython's vector_norm): equal to the bit over sizes
    1 to 6 and magnitudes 1e-300 to 1e200, and for zeros, infinities and nans."""
    for n in (1, 2, 3, 6):
        for scale in (1e-300, 1e-8, 1e-3, 1.0, 1e3, 1e200):
            x = rng.standard_normal((2000, n)) * scale * np.exp(rng.uniform(-5, 5, (2000, n)))
            for row in x:
                assert generator_kernels.python_norm(row) == math.hypot(*row.tolist())
    for row in ([0.0, 0.0], [0.0, -0.0, 0.0], [3.0, -4.0], [np.inf, np.nan], [-np.inf, 1.0]):
        assert same(generator_kernels.python_norm(np.array(row)), math.hypot(*row))
    assert math.isnan(generator_kernels.python_norm(np.array([1.0, np.nan])))


def test_frame_terms_are_the_separate_queries(paper_model, rng):
    """RobotModel.frame_terms: update, then the frame's Jacobian, origin and drift, each
    equal to the bit to what frame_jacobian, frame_placement and frame_drift give."""
    frame = paper_model.frame_id("ee")
    for _ in range(20):
        q, v = rng.uniform(-3, 3, 7), rng.uniform(-1, 1, 7)
        J, p, a = (x.copy() for x in paper_model.frame_terms(q, v, frame))
        paper_model.update(q, v)
        assert np.array_equal(J, paper_model.frame_jacobian(frame))
        assert np.array_equal(p, paper_model.frame_placement(frame).translation)
        assert np.array_equal(a, paper_model.frame_drift(frame))


@pytest.mark.parametrize(
    "name",
    [
        "z1_mecanum_position_eq20",
        "z1_mecanum_position_eq13",
        "z1_skid_steer_position_eq20",
        "z1_mecanum_pose_eq20",
        "ur5_pose_eq13",
        "panda_pose_eq20",
        "z1_car_like_position_eq20",
        "z1_car_like_position_eq13",
        "z1_car_like_pose_eq13",
        "z1_car_like_pose_eq20",
        "z1_ackermann_position_eq20",
        "z1_ackermann_turn_eq20",
    ],
)
def test_more_platforms_are_compiled_to_the_bit(name, rng):
    """The mecanum base (omnidirectional), the skid-steer base (a differential drive
    with follower rows) and the pose task (its terms handed in): compiled, and every
    recorded quantity equal to the bit to the Python path at states about the task
    file's start, recording or not, with its limits (two generators fed the same
    states: each bounded solve keeps its own warm start); and a short plan, every
    sample equal."""
    import dataclasses

    a = Planner.from_yaml(CONFIGS / f"{name}.yaml")
    b = Planner.from_yaml(CONFIGS / f"{name}.yaml")
    compiled, plain = a.generator, b.generator
    plain._fused = None
    nv = compiled.nv
    q_start = np.asarray(a.q0, dtype=float)
    for i in range(120):
        q = q_start + rng.uniform(-0.5, 0.5, nv)
        v = rng.uniform(-1, 1, nv) * rng.choice([1e-3, 1.0])
        t = rng.uniform(0, 20)
        step = compiled.step_constraints(q, v)
        if i % 2:
            got, expected = (
                outcome(compiled.evaluate, t, q, v, step),
                outcome(plain.evaluate, t, q, v, step),
            )
            if isinstance(expected, str):  # the same error (an Ackermann base's limits)
                assert got == expected
            else:
                assert_same(got, expected)
        else:
            got, expected = (
                outcome(compiled.acceleration, t, q, v, step),
                outcome(plain.acceleration, t, q, v, step),
            )
            assert got == expected if isinstance(expected, str) else same(got, expected)
    assert isinstance(compiled._fused, FusedEvaluation) and plain._fused is None
    ra = dataclasses.replace(a, duration=1.0).run()
    rb = dataclasses.replace(b, duration=1.0).run()
    for field in ("q", "q_dot", "q_ddot", "error", "manipulability", "constraint_residual"):
        assert np.array_equal(getattr(ra, field), getattr(rb, field)), field


def test_the_call_checks_the_joint_limits_as_the_python_path(rng):
    """The Panda with its joint limits only (model free): the compiled call checks the
    closed form against them itself; admitted or not (then the bounded solve), the
    evaluation equals the Python path's to the bit."""
    from mmplan.limits import JointLimits

    compiled = Planner.from_yaml(CONFIGS / "panda_position_eq20.yaml").generator
    plain = Planner.from_yaml(CONFIGS / "panda_position_eq20.yaml").generator
    for gen in (compiled, plain):
        gen.limits = tuple(lim for lim in gen.limits if isinstance(lim, JointLimits))
        gen._model_free = True
    plain._fused = None
    nv = compiled.nv
    for gen in (compiled, plain):  # the same first state: the same warm start
        gen.evaluate(0.0, np.zeros(nv), np.zeros(nv))
    assert compiled._fused.checks_limits
    kinds = set()
    for _ in range(150):
        q = rng.uniform(-2, 2, nv)
        v = rng.uniform(-1, 1, nv) * rng.choice([1e-3, 1.0])
        t = rng.uniform(0, 30)
        a = compiled.evaluate(t, q, v)
        assert_same(a, plain.evaluate(t, q, v))
        kinds.add(a.bounded is None)
    assert kinds == {True, False}


@pytest.mark.parametrize("name", ["paper_eq20", "panda_position_eq20", "ur5_pose_eq20"])
def test_the_frame_terms_reader_is_frame_terms(name, rng):
    """RobotModel.frame_terms_reader: the origin read from the placement that
    getFrameJacobian writes (a live view, checked at build) equals, to the bit, what
    frame_terms gives, state after state."""
    gen = Planner.from_yaml(CONFIGS / f"{name}.yaml").generator
    model, frame = gen.model, gen.task.frame_id
    read = model.frame_terms_reader(frame)
    from mmplan.model import _written_origin

    assert _written_origin(model, frame) is not None  # the fast path is the one tested
    for _ in range(50):
        q, v = rng.uniform(-3, 3, model.nv), rng.uniform(-1, 1, model.nv)
        got = [x.copy() for x in read(q, v)]
        for a, b in zip(got, model.frame_terms(q, v, frame), strict=True):
            assert np.array_equal(a, b)


def test_a_task_without_a_compiled_form_hands_its_terms_in(
    paper_model, planar_task, paper_platform, rng
):
    """A task subclass that changes compute: its own terms (Python) go into the call,
    and the evaluation equals the Python path's to the bit."""

    class Shifted(PositionTask):
        def compute(self, model, q_dot, t):
            ts = super().compute(model, q_dot, t)
            return ts._replace(error=ts.error + 0.25)

    task = Shifted(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    for cls in (PseudoInverse, VibrationReduction):
        gen = cls(paper_model, task, paper_platform)
        for _ in range(50):
            q, v = rng.uniform(-3, 3, 7), rng.uniform(-1, 1, 7)
            t = rng.uniform(0, 30)
            assert_same(gen.evaluate(t, q, v), python_path(gen, t, q, v))
        assert isinstance(gen._fused, FusedEvaluation) and gen._fused.task is task
