"""scripts/bench.py --quick --json: the report has every documented key, all values
positive and finite (no timing is asserted)."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import subprocess
import sys

import pytest

from .conftest import BACKGROUND_BENCH, ROOT, WARM_UP_TIMEOUT, load_script


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The report of the quick benchmark: the one a plain session started in the
    background (tests/conftest.py), once it has ended, or (an xdist worker) run here."""
    if "process" not in BACKGROUND_BENCH:
        path = tmp_path_factory.mktemp("bench") / "bench.json"
        done = subprocess.run(
            [sys.executable, str(ROOT / "scripts" / "bench.py"), "--quick", "--json", str(path)],
            env={**os.environ, "PYTHONPATH": str(ROOT / "src")},
            capture_output=True,
            text=True,
            timeout=WARM_UP_TIMEOUT,
        )
        assert done.returncode == 0, done.stderr
        return json.loads(path.read_text())
    process = BACKGROUND_BENCH["process"]
    _, stderr = process.communicate(timeout=WARM_UP_TIMEOUT)
    assert process.returncode == 0, stderr
    return json.loads(BACKGROUND_BENCH["report"].read_text())


def positive(value):
    return isinstance(value, (int, float)) and math.isfinite(value) and value > 0


def test_paper_keys(report):
    """paper: Eq. (13)/(20) evaluation, RK4 step and both real-time factors are measured."""
    for key in (
        "eq13_eval_us",
        "eq20_eval_us",
        "rk4_step_us",
        "real_time_factor_rk4",
        "real_time_factor_sampled",
    ):
        assert positive(report["paper"][key]), key


def test_panda_and_scaling_keys(report):
    """panda Eq. (20) evaluation, and one scaling row per arm size with its cost."""
    assert positive(report["panda"]["eq20_eval_us"])
    rows = report["scaling"]
    assert {row["arm_joints"] for row in rows} >= {2, 4, 8, 12}
    assert all(positive(row["eq20_eval_us"]) for row in rows)


def test_limits_keys(report):
    """Eq. (20) with joint limits (none active / bounds active) beside the unlimited
    evaluation, and the panda_pose_eq20 run time with and without limits."""
    for robot in ("paper", "panda"):
        for key in ("eq20_limits_eval_us", "eq20_limits_active_eval_us", "eq20_unlimited_eval_us"):
            assert positive(report[robot][key]), (robot, key)
    pose = report["panda_pose_eq20"]
    assert positive(pose["run_limits_s"]["median"]) and pose["run_limits_s"]["status"] == "ok"
    assert positive(pose["run_no_limits_s"]["median"])


def test_collision_keys(report):
    """Collision: RK4 steps of the Panda with self-collision (no row in force, default
    distances) and an obstacle row, beside panda.rk4_step_us, and their ratios."""
    block = report["collision"]
    for key in (
        "panda_step_us",
        "panda_active_step_us",
        "panda_step_ratio",
        "panda_active_step_ratio",
        "panda_rk4_step_us",
        "panda_baseline_step_us",
    ):
        assert positive(block[key]), key
    in_force = block["details"]["in_force"]
    assert in_force["step"]["rows"] == 0 and in_force["active_step"]["obstacle_rows"] >= 1


def test_pink_and_machine_keys(report):
    """pink step and the ratio are measured when pink is installed (the bench extra);
    the machine section names the processor and core count."""
    assert report["machine"]["cores"] >= 1 and report["machine"]["cpu"]
    if importlib.util.find_spec("pink") is None:
        assert "pip install" in report["pink"]["error"]
        return
    assert positive(report["pink"]["step_us"])
    assert positive(report["pink"]["ratio_mmplan_over_pink"])
    assert "rolling" in report["pink"]["computes"]["pink"]


def test_vibration_key(report):
    """vibration: the paper run's dynamic execution time is measured (vibration.paper_s)."""
    assert positive(report["vibration"]["paper_s"])
    assert report["vibration"]["steps"] == 30000


def test_sweep_keys(report):
    """sweep: runs per second on the warm LocalCluster, its speedup over a loop in one
    process, and the conditions (workers, load average) it was measured under."""
    sweep = report["sweep"]
    assert positive(sweep["runs_per_s"]) and positive(sweep["speedup_over_loop"])
    assert positive(sweep["loop_runs_per_s"]) and sweep["workers"] >= 1
    assert len(sweep["load_average_before"]) == 3


def test_speed_ratio_keys(report):
    """Every target ratio is a key (measured side by side), with the cold first run and
    the sweep's overhead a point."""
    for key in (
        "eq20_over_pink_paper",
        "limits_inactive_over_unlimited_paper",
        "limits_active_over_unlimited_paper",
        "limits_inactive_over_unlimited_panda",
        "limits_active_over_unlimited_panda",
        "rk4_step_over_four_evals_paper",
        "rk4_step_over_four_same_state_evals_paper",
        "validate_over_bare_python",
        "validate_bytecode_over_bare_python",
    ):
        assert positive(report["ratios"][key]), key
    assert positive(report["startup"]["first_run_s"])
    assert isinstance(report["sweep"]["overhead_per_point_ms"], float)


def test_compare_prints_each_figure_over_the_saved_one(report, capsys):
    bench = load_script("bench")
    old = json.loads(json.dumps(report))
    old["paper"]["eq20_eval_us"] = 2 * report["paper"]["eq20_eval_us"]
    bench.print_compare(report, old)
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("paper.eq20_eval"))
    assert line.split()[-1] == "0.500"


def test_only_runs_the_sections_named(tmp_path):
    """--only rk4: the paired RK4 ratios of the paper robot (and the Panda) alone, with
    the machine; an unknown section is refused."""
    bench = load_script("bench")
    path = tmp_path / "only.json"
    assert bench.main(["--only", "rk4", "--quick", "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    assert report["only"] == ["rk4"] and "startup" not in report and "sweep" not in report
    assert positive(report["ratios"]["rk4_step_over_four_evals_paper"])
    assert positive(report["paper"]["rk4_over_four_same_state_evals"])
    assert report["machine"]["cores"] >= 1
    with pytest.raises(SystemExit):
        bench.main(["--only", "rk5"])


def test_only_eval_pairs_the_evaluation_with_pink(tmp_path):
    """--only eval: Eq. (20) evaluation and pink's step timed in turn, for the paper
    robot and the Panda, each ratio the median of the per-repeat ratios (or the reason
    pink is missing)."""
    bench = load_script("bench")
    path = tmp_path / "eval.json"
    assert bench.main(["--only", "eval", "--quick", "--json", str(path)]) == 0
    report = json.loads(path.read_text())
    for name in ("paper", "panda"):
        block = report["eval"][name]
        if "error" in block:
            assert "pink" in block["error"]
            continue
        assert positive(block["eq20_eval_us"]) and positive(block["pink_step_us"])
        assert report["ratios"][f"eq20_over_pink_{name}"] == block["eq20_over_pink"] > 0
        # the Pinocchio calls alone, timed beside them: a part of the evaluation
        share = report["ratios"][f"kinematics_over_pink_{name}"]
        assert share == block["kinematics_over_pink"] and 0 < share < block["eq20_over_pink"]
        assert 0 < block["kinematics_us"] < block["eq20_eval_us"]
