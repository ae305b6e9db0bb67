"""Torques: plans stay within the torque limits, and a plan over them is slowed down or refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hrc.skills.motion import MotionPlanner, TorqueLimit, plan_joint_motion
from hrc.skills.motion.robot_spec import Limits

GOAL = np.array([0.45, -0.2, 0.25])  # above the table, in front of the robot


def _with_torque_limits(spec, torque):
    limits = spec.limits
    return dataclasses.replace(spec, limits=Limits(limits.velocity, limits.acceleration, limits.jerk, torque))


def test_a_normal_plan_is_within_the_torque_limits(planner, spec, down):
    plan = planner.to_pose(spec.home, GOAL, down, speed=1.0)
    assert plan.speed == 1.0
    assert plan.dynamics.within_limits, plan.dynamics
    assert 0.05 < plan.dynamics.max_ratio <= 1.0  # gravity alone needs some torque
    assert plan.ik_ms > 0 and plan.trajectory_ms > 0 and plan.dynamics_ms > 0


def test_a_plan_over_a_reduced_torque_limit_is_slowed_down(planner, spec, down):
    # Torque limits just above what the plan needs at 70 % speed: at full speed it needs more.
    q_goal = planner.to_pose(spec.home, GOAL, down).q_end
    slower = plan_joint_motion(spec.home, q_goal, spec.limits, 0.7, planner.arm.lower, planner.arm.upper)
    needed = planner.dynamics.check(slower).peak_torque
    weak = MotionPlanner(_with_torque_limits(spec, needed * 1.001 + 1e-3))

    plan = weak.to_pose(spec.home, GOAL, down, speed=1.0)
    assert plan.speed == pytest.approx(0.7)
    assert plan.dynamics.within_limits
    assert weak.dynamics.check(planner.to_joints(spec.home, q_goal, 1.0).trajectory).max_ratio > 1.0


def test_a_tiny_torque_limit_is_refused(spec, down):
    weak = MotionPlanner(_with_torque_limits(spec, np.full(spec.dof, 0.5)))
    with pytest.raises(TorqueLimit) as info:
        weak.to_pose(spec.home, GOAL, down, speed=1.0)
    exc = info.value
    assert exc.reason == "torque_limit"
    assert exc.joint in spec.arm_joints and abs(exc.torque) > exc.limit == 0.5
    assert exc.speed == pytest.approx(0.7**3)
    assert exc.joint in str(exc) and "Nm" in str(exc)


# pinocchio's tool frame and gravity torques against MuJoCo's: tests/robots/test_robots.py, for
# every shipped robot
