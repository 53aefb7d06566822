"""The car-like base and its steering objective in compiled code
(mmplan.kernels.steering): each kernel gives its Python method's numbers to the bit,
edge cases of the steering angle included, and the platform keeps the Python path where
its methods are replaced or the compiled rows would not give their bits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmplan.kernels import generators as generator_kernels
from mmplan.kernels import steering as steering_kernels
from mmplan.objectives.steering import Steering
from mmplan.planner import Planner
from mmplan.platforms import CarLike
from mmplan.platforms import car_like as car_like_module
from mmplan.platforms.steering import angle_of

from .conftest import CONFIGS


@pytest.fixture(scope="module")
def car():
    return Planner.from_yaml(CONFIGS / "z1_car_like_position_eq20.yaml")


def test_angle_of_is_the_python_function_to_the_bit(rng):
    """Random curvatures and lines, a curvature no angle reaches (the acos clipped), a
    line through the centre (rho = 0), roots beyond a quarter turn and two roots as
    near 0 (the first kept)."""
    cases = [tuple(rng.normal(size=6)) + (rng.choice([-1.0, 1.0]),) for _ in range(3000)]
    cases = [(float(rng.normal() * 10 ** rng.uniform(-3, 2)), *c[:6]) for c in cases]
    cases += [(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0), (5.0, 1.0, 0.2, 5.0, 1.0, 9.0, -1.0)]
    cases += [(-2.0, 0.1, -3.0, 0.4, -1.0, 0.5, 1.0), (1e3, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0)]
    cases += [(1.0, 2.0, 0.0, 0.0, 0.0, -1.0, 1.0)]  # roots +-pi/3: the first one, as min()
    for kappa, c1, d1, c2, d2, k, sign in cases:
        assert steering_kernels.angle_of(kappa, c1, d1, c2, d2, k, sign) == angle_of(
            kappa, c1, d1, c2, d2, k, sign
        )


def test_steering_update_is_the_objective_to_the_bit(car, rng):
    """``g`` of the steering objective at random states about the start: the compiled
    update from its kernel form's data equals Steering.update, the clip to the range
    reached both ways."""
    gen, model = car.generator, car.model
    steering = next(o for o in gen.objectives if isinstance(o, Steering))
    update, weight, _, floats, ints = steering.kernel_form()
    assert (update, weight) == (generator_kernels.UPDATE_STEERING, generator_kernels.WEIGHT_ONE)
    fdata, idata = np.array(floats), np.array(ints, dtype=np.int64)
    q_start, clipped = np.asarray(car.q0, dtype=float), set()
    for _ in range(400):
        q = q_start + rng.uniform(-2.0, 2.0, model.nv)
        error = rng.normal(size=gen.m) * rng.choice([1e-3, 1.0, 10.0])
        model.update(q)
        expected, got = np.zeros(model.nv), np.zeros(model.nv)
        steering.update(model, 0.0, q, np.zeros(model.nv), error, error, expected)
        origin = model.frame_placement(steering.frame_id).translation.copy()
        steering_kernels.steering_update(origin, error, q, fdata, idata, got)
        assert np.array_equal(got, expected)
        for angle in steering.target_angles(model, q, error):
            clipped.add(min(steering.bounds, key=lambda b: abs(b - angle)) == angle)
    assert clipped == {True, False}


def test_the_car_keeps_the_python_path_where_its_rows_are_not_its_own(car, monkeypatch):
    """A subclass that changes the rows, or compiled rows a bit off the methods' (as a
    BLAS that sums otherwise would give): no compiled form."""
    platform = car.platform
    assert isinstance(platform, CarLike) and platform.kernel_form() is not None

    class Tilted(CarLike):
        def compute_matrix(self, q):
            return super().compute_matrix(q) * 1.0

    tilted = object.__new__(Tilted)
    tilted.__dict__.update(platform.__dict__)
    assert tilted.kernel_form() is None

    exact = steering_kernels.car_like_rows

    def off_by_one_ulp(q, q_dot, x, y, theta, delta, constants, pfaffian, A, A_drift):
        exact(q, q_dot, x, y, theta, delta, constants, pfaffian, A, A_drift)
        A_drift[3] = math.nextafter(A_drift[3], math.inf)

    monkeypatch.setattr(car_like_module, "car_like_rows", off_by_one_ulp)
    assert platform.kernel_form() is None
