"""Joint limits: viability bounds, the bounded generator (closed form when inactive),
the guarantee on every sample, task relaxation, damping, limit specs and shipped plans."""

from __future__ import annotations

import importlib.util
import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from mmplan.cli import main
from mmplan.config import load_task_file
from mmplan.exceptions import ConfigError
from mmplan.generators import PseudoInverse, VibrationReduction
from mmplan.limits import JointLimits, build_limits
from mmplan.planner import Planner
from mmplan.references import Circle
from mmplan.result import summarize
from mmplan.step import Controller
from mmplan.tasks import PositionTask

from .conftest import CONFIGS, PAPER_URDF, ROOT

GUARANTEE = 1e-6  # rad, m, rad/s


def paper_data(**limits):
    data = yaml.safe_load((CONFIGS / "paper_eq20.yaml").read_text())
    data["robot"]["urdf"] = str(PAPER_URDF)
    data["limits"] = limits
    return data


def write(tmp_path, data, name="task.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data))
    return path


def limits_of(lower, upper, velocity, acceleration):
    n = len(lower)
    return JointLimits(tuple(f"j{i}" for i in range(n)), lower, upper, velocity, acceleration)


# ----------------------------------------------------------------- viability bounds
@settings(max_examples=300, deadline=None)
@given(
    st.floats(-0.99, 0.99),
    st.floats(-3.0, 3.0),
    st.floats(1e-3, 0.05),
    st.floats(0.5, 50.0),
)
def test_bounds_keep_the_step_viable(q, v, dt, a_max):
    """Holding ub (or lb) over dt from a viable state ends inside the range and the
    velocity limit, and the limit can still be kept afterwards decelerating at a_max; a
    little above ub one of these fails (the bound is tight), unless ub is a_max itself."""
    v_max = 2.0
    v = max(-v_max, min(v_max, v))
    if v > 0 and v * v / (2 * a_max) > 1.0 - q or v < 0 and v * v / (2 * a_max) > q + 1.0:
        return  # not viable to begin with
    lim = limits_of([-1.0], [1.0], [v_max], [a_max])
    lb, ub = lim.constraints(None, np.array([q]), np.array([v]), dt)[:2]
    assert lb[0] <= ub[0]

    tol = 1e-12

    def ok(a):
        q1, v1 = q + dt * v + 0.5 * dt * dt * a, v + dt * a
        stop = v1 * v1 / (2 * a_max)
        return (
            -1.0 - tol <= q1 <= 1.0 + tol
            and abs(v1) <= v_max + tol
            and abs(a) <= a_max + tol
            and (q1 + stop <= 1.0 + tol if v1 > 0 else q1 - stop >= -1.0 - tol)
        )

    assert ok(ub[0]) and ok(lb[0]) and ok(0.5 * (lb[0] + ub[0]))
    bump = 1e-4 * max(1.0, abs(ub[0]))
    assert ub[0] >= a_max - 1e-12 or not ok(ub[0] + bump)


def test_bounds_past_a_limit_move_away():
    """A state already over its range gets lb = ub, the bound that brakes toward the inside."""
    lim = limits_of([-1.0], [1.0], [2.0], [5.0])
    lb, ub = lim.constraints(None, np.array([1.001]), np.array([1.0]), 0.01)[:2]
    assert lb[0] == ub[0] < 0


# ------------------------------------------------------- closed form when inactive
def random_state(rng, nv, arm):
    q = rng.uniform(-1.0, 1.0, nv)
    q[arm] = rng.uniform(-0.5, 0.5, arm.size)
    return q, rng.uniform(-0.3, 0.3, nv)


@pytest.fixture(scope="module")
def panda_planner():
    return Planner.from_yaml(CONFIGS / "panda_pose_eq20.yaml")


@pytest.mark.parametrize("cls", [PseudoInverse, VibrationReduction])
def test_qp_equals_the_closed_form_when_no_bound_is_active(
    cls, paper_model, paper_platform, panda_planner, rng
):
    """With limits on and none active the generator returns Eq. (20) / (13)'s closed form
    bit for bit (fast path), and the QP itself (hard rows, loose bounds) equals it to
    1e-9, on random states of the paper robot and the Panda."""
    wide = lambda n: limits_of(  # noqa: E731
        [-1e3] * n, [1e3] * n, [1e4] * n, [1e6] * n
    )
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    p = panda_planner
    cases = [
        (paper_model, task, paper_platform),
        (p.model, p.task, p.platform),
    ]
    for model, task, platform in cases:
        free = cls(model, task, platform)
        bounded = cls(model, task, platform, limits=wide(model.nv))
        arm = free.arm_indices
        for _ in range(10):
            q, v = random_state(rng, model.nv, arm)
            t = float(rng.uniform(0, 10))
            a = free.evaluate(t, q, v).q_ddot
            ev = bounded.evaluate(t, q, v)
            assert np.array_equal(ev.q_ddot, a) and ev.slack == 0.0
            model.update(q, v)
            ts = task.compute(model, v, t)
            q0, _, _ = bounded.null_space_acceleration(t, q, v, ts.error, ts.error_rate)
            q0 = np.zeros(model.nv) if q0 is None else q0
            A = platform.compute_matrix(q)
            b_J, b_A = bounded._rhs(ts, platform.compute_drift(q, v), A @ v)
            n = model.nv
            sol = bounded.solver.solve(
                t, q0, ts.jacobian, b_J, A, b_A, np.full(n, -1e6), np.full(n, 1e6)
            )
            assert np.max(np.abs(sol.q_ddot - a)) <= 1e-9 * max(1.0, np.max(np.abs(a)))


def test_active_bounds_give_the_bounded_minimiser(paper_model, paper_platform, rng):
    """Where the closed form leaves a bound the QP's answer keeps A q'' = -b_A exactly,
    the task rows, and the bounds (a tight |q''| limit on the arm)."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    n = paper_model.nv
    acc = np.full(n, np.inf)
    acc[5:] = 0.5
    lim = JointLimits(paper_model.coordinate_names, [-np.inf] * n, [np.inf] * n, [np.inf] * n, acc)
    gen = VibrationReduction(paper_model, task, paper_platform, limits=lim)
    free = VibrationReduction(paper_model, task, paper_platform)
    hits = 0
    for _ in range(20):
        q, v = random_state(rng, n, gen.arm_indices)
        a0 = free.evaluate(0.3, q, v).q_ddot
        ev = gen.evaluate(0.3, q, v)
        paper_model.update(q, v)
        ts = task.compute(paper_model, v, 0.3)
        A = paper_platform.compute_matrix(q)
        b_J, b_A = gen._rhs(ts, paper_platform.compute_drift(q, v), A @ v)
        assert np.allclose(A @ ev.q_ddot, -b_A, atol=1e-9)
        assert np.all(np.abs(ev.q_ddot[5:]) <= 0.5 + 1e-9)
        if np.max(np.abs(a0[5:])) > 0.5:
            hits += 1
            assert ev.bounded is not None and ev.bounded[5:].any()
            assert np.allclose(ts.jacobian @ ev.q_ddot, -b_J, atol=1e-6) or ev.slack > 0
    assert hits > 0


# -------------------------------------------------------------- the guarantee
def tight_paper(tmp_path, integrator, duration=12.0, **extra):
    joints = {"q_2": {"lower": -0.9, "upper": 0.2, "velocity": 2.0}, "q_1": {"velocity": 1.5}}
    data = paper_data(joints=joints, acceleration=20.0, **extra)
    data["simulation"].update(duration=duration, integrator=integrator)
    return write(tmp_path, data, f"tight_{integrator}.yaml")


@pytest.mark.parametrize("integrator", ["rk4", "sampled", "adaptive"])
def test_tight_range_is_never_left(tmp_path, integrator):
    """A tight range on q_2 (the free plan reaches 2.19 rad, 0.44 with these velocity
    limits) and velocity limits: on every sample, positions stay within their range and
    |q'| within its limit to 1e-6, with RK4, sampled and adaptive integration; the
    rolling residual settles to 1e-9 (the Pfaffian rows are hard constraints of the QP);
    summary.json reports it."""
    planner = Planner.from_yaml(tight_paper(tmp_path, integrator))
    result = planner.run()
    assert result.status == "ok", result.message
    lim = planner.generator.joint_limits
    q, v = result.q, result.q_dot
    assert np.all(q >= lim.lower - GUARANTEE) and np.all(q <= lim.upper + GUARANTEE)
    assert np.all(np.abs(v) <= lim.velocity + GUARANTEE)
    assert q[:, 6].max() > 0.2 - 1e-3  # the range binds
    if integrator != "sampled":  # a held q'' makes A(q) q' drift by O(dt^2) per step
        assert result.constraint_residual[result.t >= 11.0].max() <= 1e-9
    summary = summarize(result)["limits"]
    assert summary["enabled"] and summary["position"]["margin"] >= -GUARANTEE
    assert "q_2" in summary["bounds_touched"] and summary["bounds_touched"]["q_2"] > 0
    assert summary["velocity_ratio_max"] <= 1 + GUARANTEE


def test_step_api_honours_the_limits(tmp_path):
    """Controller.advance (sampled and rk4) keeps the same guarantee in a control loop."""
    for method in ("sampled", "rk4"):
        controller = Controller.from_task_file(tight_paper(tmp_path, "rk4", 6.0), method)
        lim = controller.generator.joint_limits
        q, v = controller.initial_state()
        for k in range(600):
            q, v = controller.advance(k * controller.dt, q, v).state
            assert np.all(q >= lim.lower - GUARANTEE) and np.all(q <= lim.upper + GUARANTEE)
            assert np.all(np.abs(v) <= lim.velocity + GUARANTEE)
        a = controller.step(6.0, q, v)
        assert np.all(np.abs(a[5:]) <= 20.0 + 1e-9)


def test_infeasible_task_is_relaxed_and_reported(tmp_path):
    """Wheels and arm too slow for the error dynamics: the run does not fail; the task rows
    are relaxed (slack recorded with its time span), the rolling rows stay exact."""
    joints = {
        "phi_1": {"acceleration": 0.5},
        "phi_2": {"acceleration": 0.5},
        "q_1": {"velocity": 0.2},
        "q_2": {"velocity": 0.2},
    }
    data = paper_data(joints=joints)
    data["simulation"].update(duration=4.0)
    result = Planner.from_yaml(write(tmp_path, data)).run()
    assert result.status == "ok", result.message
    relaxed = summarize(result)["limits"]["task_relaxation"]
    assert relaxed is not None and relaxed["slack_max"] > 0 and relaxed["time_s"] > 0
    assert relaxed["first_s"] <= relaxed["last_s"]
    assert np.all(np.abs(result.q_dot[:, 5:]) <= 0.2 + GUARANTEE)
    assert result.constraint_residual.max() <= 1e-6


def test_damping_keeps_the_wheels_rolling(tmp_path):
    """Issue 10 item 4: with generator.damping = 0.01 the paper example keeps ||A q'||
    <= 1e-9 after settling and stops the wheels (the task rows alone are damped)."""
    data = paper_data(enabled=False)
    data["generator"]["damping"] = 0.01
    result = Planner.from_yaml(write(tmp_path, data)).run()
    assert result.status == "ok"
    assert result.constraint_residual[result.t >= 10.0].max() <= 1e-9
    summary = summarize(result)
    assert summary["platform_stopped_at_s"] is not None
    assert summary["platform_stopped_at_s"] < 15.0


# ------------------------------------------------------------------ limit specs
@pytest.mark.parametrize(
    "limits,key,text",
    [
        ({"joints": {"q_2": {"lower": 1.0, "upper": 0.5}}}, "limits.joints.q_2", "exceeds"),
        ({"joints": {"q_2": {"lower": 200.0}}}, "limits.joints.q_2", "exceeds upper"),
        ({"joints": {"q_2": {"velocity": 0.0}}}, "limits.joints.q_2.velocity", "greater than 0"),
        ({"joints": {"q_2": {"acceleration": -1}}}, "limits.joints.q_2.acceleration", "greater"),
        ({"acceleration": 0}, "limits.acceleration", "greater than 0"),
        ({"margin": -0.1}, "limits.margin", "greater than or equal"),
        ({"margin": 150.0}, "limits.margin", "leaves no range"),
        ({"joints": {"q_3": {"velocity": 1.0}}}, "limits.joints.q_3", "did you mean"),
        ({"enabled": "maybe"}, "limits.enabled", "bool"),
    ],
)
def test_bad_limit_specs_name_the_key(tmp_path, limits, key, text):
    """lower > upper, non-positive limits, an unknown joint, a margin that empties a range:
    ConfigErrors naming the file and the key."""
    path = write(tmp_path, paper_data(**limits))
    with pytest.raises(ConfigError) as info:
        Planner.from_task_file(load_task_file(path))
    assert info.value.key == key, str(info.value)
    assert text in str(info.value) and str(info.value).startswith(str(path))


@pytest.mark.parametrize(
    "limits,key,suggestion",
    [
        ({"acceleraton": 5.0}, "limits.acceleraton", "acceleration"),
        ({"enable": False}, "limits.enable", "enabled"),
        ({"joints": {"q_2": {"veloctiy": 1.0}}}, "limits.joints.q_2.veloctiy", "velocity"),
    ],
)
def test_misspelt_limit_keys(tmp_path, limits, key, suggestion):
    """A misspelt key of limits (or of one joint's limits) suggests the right one."""
    with pytest.raises(ConfigError) as info:
        load_task_file(write(tmp_path, paper_data(**limits)))
    assert info.value.key == key
    assert f"did you mean '{suggestion}'?" in str(info.value)


def test_urdf_limits_and_overrides(paper_model):
    """URDF position / velocity mapped onto mmplan's coordinates: continuous joints have no
    range, the planar root none at all; the default a_max goes to limited coordinates;
    overrides and the margin apply."""
    cfg = load_task_file(CONFIGS / "paper_eq20.yaml").config.limits.model_copy(
        update={"enabled": True, "margin": 0.5}
    )
    lim = build_limits(paper_model, cfg, free=("x_c", "y_c", "theta"))
    i = paper_model.index
    assert lim.lower[i("q_1")] == -99.5 and lim.upper[i("q_1")] == 99.5
    assert lim.velocity[i("q_1")] == 100.0 and lim.acceleration[i("q_1")] == 10.0
    for name in ("x_c", "y_c", "theta", "phi_1", "phi_2"):
        assert not np.isfinite(lim.lower[i(name)]) and not np.isfinite(lim.velocity[i(name)])
        assert not np.isfinite(lim.acceleration[i(name)])


def test_disabled_limits_leave_the_generator_unbounded(tmp_path):
    """limits: enabled: false (the paper's configs) builds the paper's generator."""
    assert Planner.from_yaml(CONFIGS / "paper_eq20.yaml").generator.joint_limits is None
    planner = Planner.from_yaml(write(tmp_path, paper_data()))
    assert planner.generator.joint_limits is not None


# ------------------------------------------------------------------ validate
def test_validate_rejects_a_start_outside_a_range(tmp_path, capsys):
    """exit 2 naming the joint, its value and range; an initial rate over its limit warns."""
    data = paper_data(joints={"q_2": {"lower": -0.5, "upper": 0.5}})
    data["initial_state"]["q"]["q_2"] = 0.7
    assert main(["validate", str(write(tmp_path, data))]) == 2
    err = capsys.readouterr().err
    assert "initial_state.q.q_2" in err and "q_2 = 0.7" in err and "[-0.5, 0.5]" in err
    data = paper_data(joints={"q_2": {"velocity": 1.0}})
    data["initial_state"]["q_dot"] = {"q_2": 1.5}
    assert main(["validate", str(write(tmp_path, data, "fast.yaml"))]) == 0
    assert "initial_state.q_dot.q_2 = 1.5 exceeds its velocity limit 1" in capsys.readouterr().err


# --------------------------------------------------------- shipped plans vs URDF
def load_checker():
    spec = importlib.util.spec_from_file_location("limits_check", ROOT / "scripts/limits_check.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["limits_check"] = module
    spec.loader.exec_module(module)
    return module


def check_shipped_plan(config: Path, out: Path) -> dict:
    """scripts/limits_check.py's row of one task file (run in a worker process)."""
    return load_checker().check(config, out)


def test_shipped_plans_are_within_their_urdf_limits(tmp_path):
    """Every configs/*.yaml plan, read back from its trajectory.csv, stays within the
    <limit> elements of the URDF it was built from, parsed with xml.etree (not with
    mmplan.limits); Eq. (20) plans stop the platform. Every sample is collision-free by
    the independent check on the URDF's own meshes and the task's obstacles. The plans
    are independent: two worker processes share them (fresh interpreters, ``spawn``)."""
    configs = sorted(CONFIGS.glob("*.yaml"))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        rows = list(pool.map(check_shipped_plan, configs, [tmp_path] * len(configs)))
    for config, row in zip(configs, rows, strict=True):
        assert row["status"] == "ok", config.name
        assert row["samples_in_contact"] == 0, row
        assert row["position_margin"] >= -GUARANTEE, row
        assert row["velocity_ratio"] <= 1 + GUARANTEE, row
        if config.stem.endswith("eq20"):
            assert row["platform_stopped_at_s"] is not None, row
            assert row["tail_error_max"] < 1e-4, row  # max ||e|| over the last 10 %


# ------------------------------------------------------------------ info, figures
def test_info_lists_every_coordinate_limit(capsys):
    """`mmplan info` (task file and URDF) lists position, velocity and acceleration limits
    of every coordinate; a task file with limits off says so."""
    import json

    assert main(["info", "--json", str(CONFIGS / "z1_position_eq20.yaml")]) == 0
    info = json.loads(capsys.readouterr().out)
    by_name = {e["name"]: e for e in info["limits"]}
    assert [e["name"] for e in info["limits"]] == [c["name"] for c in info["coordinates"]]
    assert by_name["x_c"]["lower"] is None and by_name["x_c"]["velocity"] is None
    joint = by_name["joint1"]
    assert joint["lower"] < joint["upper"] and joint["velocity"] > 0
    assert joint["acceleration"] == 10.0
    assert main(["info", str(CONFIGS / "paper_eq20.yaml")]) == 0
    assert "limits: off" in capsys.readouterr().out
    assert main(["info", str(PAPER_URDF)]) == 0
    out = capsys.readouterr().out
    assert "q_1" in out and "[-100, 100]  v 100  a 10" in out


def test_joint_range_figure_in_run_and_compare(tmp_path, capsys):
    """run and compare draw joint positions normalised to their ranges, and the report
    embeds the figure; its lines are the normalised positions of trajectory.csv."""
    from mmplan.run_folder import load_run_dir

    paths = []
    for stem in ("z1_position_eq20", "z1_position_eq13"):
        data = yaml.safe_load((CONFIGS / f"{stem}.yaml").read_text())
        data["robot"]["arm"] = data["robot"]["arm"]
        data["simulation"]["duration"] = 1.0
        paths.append(write(tmp_path, data, f"{stem}.yaml"))
    assert main(["run", str(paths[0]), "--out", str(tmp_path / "run"), "--no-animation"]) == 0
    assert (tmp_path / "run" / "figures" / "joint_ranges.png").is_file()
    saved = load_run_dir(tmp_path / "run")
    lim = Planner.from_yaml(paths[0]).generator.joint_limits
    i = lim.names.index("joint1")
    j = saved.series.joint_range_names.index("joint1")
    q = np.array(
        [
            float(r.split(",")[1 + 3 * i])
            for r in (tmp_path / "run/trajectory.csv").read_text().splitlines()[1:]
        ]
    )
    expected = (q - lim.lower[i]) / (lim.upper[i] - lim.lower[i])
    assert np.allclose(saved.series.joint_positions[:, j], expected)
    args = [
        "compare",
        *map(str, paths),
        "--out",
        str(tmp_path / "cmp"),
        "--no-animation",
        "--quiet",
    ]
    assert main(args) == 0
    assert (tmp_path / "cmp" / "figures" / "joint_ranges.png").is_file()
    assert 'id="fig-joint_ranges"' in (tmp_path / "cmp" / "report.html").read_text()


def test_damped_bounded_problem_equals_the_damped_closed_form(paper_model, paper_platform, rng):
    """With damping lambda > 0 the bounded problem (slack weight 1/lambda^2) with loose
    bounds is the damped task-priority solution, so both paths agree."""
    task = PositionTask(paper_model, "ee", Circle([4.0, 3.0], 0.4), ("x", "y"))
    n = paper_model.nv
    wide = limits_of([-1e3] * n, [1e3] * n, [1e4] * n, [1e6] * n)
    gen = VibrationReduction(paper_model, task, paper_platform, damping=0.1, limits=wide)
    for _ in range(5):
        q, v = random_state(rng, n, gen.arm_indices)
        a = gen.evaluate(0.7, q, v).q_ddot
        paper_model.update(q, v)
        ts = task.compute(paper_model, v, 0.7)
        q0, _, _ = gen.null_space_acceleration(0.7, q, v, ts.error, ts.error_rate)
        A = paper_platform.compute_matrix(q)
        b_J, b_A = gen._rhs(ts, paper_platform.compute_drift(q, v), A @ v)
        sol = gen.solver.solve(0.7, q0, ts.jacobian, b_J, A, b_A, np.full(n, -1e6), np.full(n, 1e6))
        assert np.max(np.abs(sol.q_ddot - a)) <= 1e-8 * max(1.0, np.max(np.abs(a)))
        assert np.allclose(A @ sol.q_ddot, -b_A, atol=1e-9)


def test_independent_checker_sees_violations(tmp_path):
    """scripts/limits_check.py's URDF reading and CSV check flag a plan that leaves a
    range or a velocity limit (so the shipped-plan test can fail)."""
    checker = load_checker()
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(
        '<robot name="a"><link name="b"/><link name="l"/><link name="w"/>'
        '<joint name="j" type="revolute"><parent link="b"/><child link="l"/>'
        '<axis xyz="0 0 1"/><limit lower="0.2" upper="2.6" effort="1" velocity="1.5"/></joint>'
        '<joint name="c" type="continuous"><parent link="b"/><child link="w"/>'
        '<axis xyz="0 1 0"/><limit effort="1" velocity="4"/></joint></robot>'
    )
    limits = checker.urdf_joint_limits(str(urdf))
    assert limits == {"j": {"lower": 0.2, "upper": 2.6, "velocity": 1.5}, "c": {"velocity": 4.0}}
    csv_path = tmp_path / "trajectory.csv"
    rows = ["t,j,j_dot,j_ddot,c,c_dot,c_ddot", "0,0.5,0,0,10,1,0", "0.01,-3.08,2.0,0,20,6,0"]
    csv_path.write_text("\n".join(rows) + "\n")
    found = checker.trajectory_violations(csv_path, limits)
    assert found["position_joint"] == "j" and found["position_margin"] == pytest.approx(-3.28)
    assert found["velocity_joint"] == "c" and found["velocity_ratio"] == pytest.approx(1.5)


def test_bounds_that_contradict_rolling_stop_the_run_cleanly(tmp_path, capsys):
    """A platform that starts slipping (x_c' = 1 with theta = pi/2) and root / wheel
    accelerations limited to 1e-3: no acceleration keeps the Pfaffian rows' error dynamics
    within the bounds; the run stops with a message naming the time (exit 3, files kept),
    it never relaxes the rolling rows."""
    joints = {n: {"acceleration": 1e-3} for n in ("x_c", "y_c", "theta", "phi_1", "phi_2")}
    data = paper_data(joints=joints)
    data["initial_state"]["q_dot"] = {"x_c": 1.0}
    data["simulation"].update(duration=0.5)
    path = write(tmp_path, data)
    result = Planner.from_yaml(path).run()
    assert result.status == "diverged" and "joint limits cannot be met at t = 0.0000 s" in (
        result.message
    )
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-figures"]) == 3
    assert "joint limits cannot be met" in capsys.readouterr().err


def test_synthetic_arm_keeps_its_tight_range(tmp_path):
    """The issue's case: a hand-written 6-joint arm (mmplan.synthetic) whose j_2 is
    limited to [0.2, 2.6] rad and 0.05 rad/s. Without limits the plan takes j_2 to 0.05
    rad at 0.08 rad/s; with them every sample stays in range and under the velocity
    limit to 1e-6, and the task still converges."""
    from mmplan.synthetic import chain_urdf

    text = chain_urdf(6)
    start = text.index('<joint name="j_2"')
    k = text.index("<limit", start)
    end = text.index("/>", k) + 2
    text = text[:k] + '<limit lower="0.2" upper="2.6" effort="100" velocity="0.05"/>' + text[end:]
    (tmp_path / "arm6.urdf").write_text(text)
    cfg = {
        "robot": {"urdf": str(tmp_path / "arm6.urdf")},
        "platform": {"wheels": ["phi_1", "phi_2"], "wheel_radius": 0.1, "half_axle": 0.25},
        "task": {"type": "position", "frame": "ee", "components": ["x", "y", "z"]},
        "reference": {
            "type": "circle",
            "center": [1.6, 0.6, 0.5],
            "radius": 0.1,
            "angular_rate": 0.5,
            "axes": [[1, 0, 0], [0, 0.8, 0.6]],
        },
        "generator": {"type": "eq20", "gamma": 0.5},
        "initial_state": {
            "q": {"j_1": 0.3, "j_2": 0.5, "j_3": 0.4, "j_4": -0.6, "j_5": 0.5, "j_6": 0.2}
        },
        "simulation": {"duration": 10.0, "dt": 0.01},
    }
    runs = {}
    for enabled in (False, True):
        cfg["limits"] = {"enabled": enabled}
        planner = Planner.from_yaml(write(tmp_path, cfg, f"arm6_{enabled}.yaml"))
        runs[enabled] = (planner, planner.run())
    j = runs[True][0].model.index("j_2")
    free = runs[False][1]
    assert free.q[:, j].min() < 0.1 and np.abs(free.q_dot[:, j]).max() > 0.07
    result = runs[True][1]
    assert result.status == "ok"
    assert result.q[:, j].min() >= 0.2 - GUARANTEE and result.q[:, j].max() <= 2.6 + GUARANTEE
    assert np.abs(result.q_dot[:, j]).max() <= 0.05 + GUARANTEE
    assert result.error_norm[-1] < 1e-2 and result.error_norm[-1] < 0.1 * result.error_norm[0]


def test_runs_with_active_bounds_repeat_exactly(tmp_path):
    """Two runs of one planner with bounds active give the same samples to the last bit
    (no solver state carries over from one run to the next)."""
    planner = Planner.from_yaml(tight_paper(tmp_path, "rk4", 3.0))
    a, b = planner.run(), planner.run()
    assert a.bounded is not None and a.bounded.any()
    assert np.array_equal(a.q, b.q) and np.array_equal(a.q_ddot, b.q_ddot)


# ------------------------------------------------------------ compiled kernels
def _numpy_bounds(q, v, dt, lower, upper, vmax, amax):
    """Del Prete's bounds (METHOD.md) in plain numpy, the twin of the compiled kernel."""
    with np.errstate(invalid="ignore", divide="ignore"):
        ub = np.minimum(amax, (vmax - v) / dt)
        lb = np.maximum(-amax, (-vmax - v) / dt)
        gap_u, gap_l = upper - q, q - lower
        ub = np.minimum(ub, np.where(np.isfinite(upper), 2 * (gap_u - dt * v) / dt**2, np.inf))
        lb = np.maximum(lb, np.where(np.isfinite(lower), 2 * (-gap_l - dt * v) / dt**2, -np.inf))
        du = amax * (amax * dt**2 - 4 * dt * v + 8 * gap_u)
        dl = amax * (amax * dt**2 + 4 * dt * v + 8 * gap_l)
        vu = np.where(
            du >= 0, (-(2 * v + amax * dt) + np.sqrt(np.maximum(du, 0))) / (2 * dt), -amax
        )
        vl = np.where(
            dl >= 0, -(-(-2 * v + amax * dt) + np.sqrt(np.maximum(dl, 0))) / (2 * dt), amax
        )
        ub = np.where(np.isfinite(upper), np.minimum(ub, vu), ub)
        lb = np.where(np.isfinite(lower), np.maximum(lb, vl), lb)
    return lb, ub


def test_bounds_kernel_matches_numpy(rng):
    """The compiled bounds equal their numpy twin (viable random states, mixed limits)."""
    n = 40
    lower = np.where(rng.random(n) < 0.8, -1.0, -np.inf)
    upper = np.where(rng.random(n) < 0.8, 1.0, np.inf)
    vmax = np.where(rng.random(n) < 0.8, 2.0, np.inf)
    amax = rng.uniform(1, 20, n)
    q = rng.uniform(-0.9, 0.9, n)
    v = rng.uniform(-0.5, 0.5, n)
    lim = JointLimits(tuple(f"j{i}" for i in range(n)), lower, upper, vmax, amax)
    lb, ub = lim.constraints(None, q, v, 0.01)[:2]
    lb_np, ub_np = _numpy_bounds(q, v, 0.01, lower, upper, vmax, amax)
    assert np.all(lb <= ub)
    assert np.allclose(lb, lb_np, rtol=1e-12, atol=1e-12)
    assert np.allclose(ub, ub_np, rtol=1e-12, atol=1e-12)


def test_extended_rhs_matches_numpy(rng):
    """kernels.extended_rhs is b = [J' q' - d'' + Lv e' + Ll e; A' q' + Lc A q']."""
    from mmplan import kernels

    m, k = 3, 2
    d, de, e, ad, r = (rng.normal(size=s) for s in (m, m, m, k, k))
    Lv, Ll, Lc = rng.uniform(1, 3, m), rng.uniform(1, 3, m), rng.uniform(1, 3, k)
    b_J, b_A = np.empty(m), np.empty(k)
    kernels.extended_rhs(d, de, e, ad, r, Lv, Ll, Lc, b_J, b_A)
    assert np.allclose(b_J, d + Lv * de + Ll * e) and np.allclose(b_A, ad + Lc * r)
