"""Planning latency of the motion stack: IK + trajectory + torque check of a move from home to a
random reachable pose above the table (the tool pointing down, at any yaw).

Targets are drawn from a seeded generator in a box in front of the Panda, 5-30 cm above the table
top; targets IK cannot reach are dropped before timing. Each plan is
``MotionPlanner.to_pose(home, pos, rot, speed=1.0)``, timed with ``time.perf_counter`` around the
call (garbage collection off); the stages are the plan's own ``ik_ms``, ``trajectory_ms`` and
``dynamics_ms``. Figures are medians (and the 90th percentile of the whole plan) in milliseconds.
"""

from __future__ import annotations

import gc
import math
import statistics
import time

import numpy as np

from hrc.scenes.robot import load_robot_spec
from hrc.skills.motion import MotionPlanner, Unreachable

#: (plans timed, warm-up plans)
_QUICK = (40, 3)
_FULL = (400, 10)

#: Box of tool positions above the table (m), in front of the robot base at the origin.
BOX_LOW = np.array([0.30, -0.30, 0.05])
BOX_HIGH = np.array([0.65, 0.30, 0.30])


def _down(yaw: float) -> np.ndarray:
    """Tool z axis pointing down, turned by ``yaw`` about the vertical."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])


def targets(planner: MotionPlanner, n: int, seed: int = 0) -> list[tuple[np.ndarray, np.ndarray]]:
    """``n`` poses above the table that IK reaches from home."""
    rng = np.random.default_rng(seed)
    home = planner.spec.home
    found: list[tuple[np.ndarray, np.ndarray]] = []
    while len(found) < n:
        pos, rot = rng.uniform(BOX_LOW, BOX_HIGH), _down(rng.uniform(-math.pi / 2, math.pi / 2))
        try:
            planner.ik.solve(pos, rot, home)
        except Unreachable:
            continue
        found.append((pos, rot))
    return found


def measure(quick: bool) -> dict[str, float]:
    """Run the benchmark; returns its figures in milliseconds."""
    plans, warmup = _QUICK if quick else _FULL
    planner = MotionPlanner(load_robot_spec("panda"))
    home = planner.spec.home
    poses = targets(planner, plans + warmup)
    for pos, rot in poses[:warmup]:
        planner.to_pose(home, pos, rot)
    total, ik, trajectory, dynamics = [], [], [], []
    gc.disable()
    try:
        for pos, rot in poses[warmup:]:
            start = time.perf_counter()
            plan = planner.to_pose(home, pos, rot, speed=1.0)
            total.append((time.perf_counter() - start) * 1e3)
            ik.append(plan.ik_ms)
            trajectory.append(plan.trajectory_ms)
            dynamics.append(plan.dynamics_ms)
    finally:
        gc.enable()
    figures = {
        "plan_latency_ms_median": statistics.median(total),
        "plan_latency_ms_p90": float(np.percentile(total, 90)),
        "ik_ms_median": statistics.median(ik),
        "trajectory_ms_median": statistics.median(trajectory),
        "dynamics_ms_median": statistics.median(dynamics),
    }
    return {key: float(f"{value:.6g}") for key, value in figures.items()}


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(measure("--quick" in sys.argv[1:]), indent=2))
