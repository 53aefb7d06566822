"""Run every shipped arm task file (Eq. (20) and its Eq. (13) twin) and print the README's
table: settling time, error after 15 s, constraint residual and final wheel-speed norm,
and against the joint limits (summary.json ``limits``): the worst position margin [rad or
m] and velocity ratio ``|q'| / v_max`` of either generator, and how long the Eq. (20)
plan relaxed its task rows because the bounds allowed no exact solution.

    python scripts/arms_table.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from mmplan import Planner, summarize

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def measure(path: Path) -> dict[str, float | None]:
    planner = Planner.from_yaml(path)
    result = planner.run()
    summary = summarize(result, 1e-4, 0.1)
    late = result.t >= 15.0
    return {
        "status": result.status,
        "settled_s": summary["tracking_start_s"],
        "error_after_15s": float(result.error_norm[late].max()),
        "residual_max": float(result.constraint_residual.max()),
        "residual_after_15s": float(result.constraint_residual[late].max()),
        "final_wheel_speed": float(result.wheel_speed_norm[-1]),
        "platform_travel_m": float(np.linalg.norm(result.q[-1, :2] - result.q[0, :2])),
        "position_margin": (summary["limits"].get("position") or {}).get("margin"),
        "velocity_ratio": summary["limits"].get("velocity_ratio_max"),
        "relaxed_s": (summary["limits"].get("task_relaxation") or {}).get("time_s", 0.0),
    }


def _worst(a: dict, b: dict, key: str, pick) -> str:
    values = [x[key] for x in (a, b) if x[key] is not None]
    return f"{pick(values):.2g}" if values else "-"


def main() -> int:
    rows = []
    for eq20 in sorted(CONFIGS.glob("*_eq20.yaml")):
        if eq20.name.startswith("paper_"):
            continue
        eq13 = eq20.with_name(eq20.name.replace("_eq20", "_eq13"))
        rows.append((eq20.stem.removesuffix("_eq20"), measure(eq20), measure(eq13)))
    print(
        "| task | settles [s] | max ‖e‖ after 15 s | max ‖A q'‖ after 15 s | platform travel [m] "
        "| final wheel speed, Eq. (20) [rad/s] | Eq. (13) [rad/s] "
        "| worst position margin [rad] | worst velocity ratio | task relaxed [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, a, b in rows:
        print(
            f"| {name} | {a['settled_s']:.2f} | {a['error_after_15s']:.1e} "
            f"| {a['residual_after_15s']:.1e} | {a['platform_travel_m']:.2f} "
            f"| {a['final_wheel_speed']:.3f} | {b['final_wheel_speed']:.3f} "
            f"| {_worst(a, b, 'position_margin', min)} | {_worst(a, b, 'velocity_ratio', max)} "
            f"| {a['relaxed_s']:.2f} |"
        )
    worst = max(max(a["residual_max"], b["residual_max"]) for _, a, b in rows)
    print(f"\nlargest ||A q'|| over any whole run (either generator): {worst:.1e}")
    bad = [n for n, a, b in rows if a["status"] != "ok" or b["status"] != "ok"]
    if bad:
        print(f"runs that did not finish: {bad}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
