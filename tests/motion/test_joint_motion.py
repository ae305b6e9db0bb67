"""Joint motions: jerk-limited within the (speed-scaled) limits, ending exactly at the goal at
rest, never leaving the position limits, and refusing goals outside them."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.skills.motion import JointLimitViolation, plan_joint_motion

TOLERANCE = 1.01  # finite differences of samples, 1 % over a limit at most


def _random_pairs(arm, rng, n):
    for _ in range(n):
        yield rng.uniform(arm.lower, arm.upper), rng.uniform(arm.lower, arm.upper)


def test_motions_respect_velocity_acceleration_and_jerk_limits(planner, spec, finite_difference_ratios):
    arm = planner.arm
    rng = np.random.default_rng(11)
    for (q0, q1), speed in zip(_random_pairs(arm, rng, 6), (1.0, 0.8, 0.5, 0.3, 0.15, 1.0), strict=True):
        traj = plan_joint_motion(q0, q1, spec.limits, speed, arm.lower, arm.upper)
        rv, ra, rj = finite_difference_ratios(traj, spec.limits.scaled(speed))
        assert max(rv, ra, rj) <= TOLERANCE, (
            f"speed {speed}: v x{rv:.3f}, a x{ra:.3f}, j x{rj:.3f} of the limits"
        )
        assert max(rv, ra) > 0.5, "a time-optimal motion uses its limits"


def test_a_motion_ends_exactly_at_the_goal_at_rest(planner, spec):
    arm = planner.arm
    q_goal = arm.lower + 0.3 * (arm.upper - arm.lower)
    traj = plan_joint_motion(spec.home, q_goal, spec.limits, 0.7, arm.lower, arm.upper)
    q, qd, qdd = traj.sample(traj.duration)
    assert np.array_equal(q, q_goal) and np.array_equal(traj.q_end, q_goal)
    assert not qd.any() and not qdd.any()
    q_late, qd_late, _ = traj.sample(traj.duration + 5.0)  # clamped
    assert np.array_equal(q_late, q_goal) and not qd_late.any()
    q_before, qd_before, _ = traj.sample(traj.duration - 1e-6)
    assert np.abs(q_before - q_goal).max() < 1e-9 and np.abs(qd_before).max() < 1e-4
    q_start, qd_start, _ = traj.sample(-1.0)
    np.testing.assert_allclose(q_start, spec.home, atol=1e-15)
    assert np.abs(qd_start).max() == 0.0


def test_at_30_percent_speed_the_motion_is_slower(planner, spec):
    arm = planner.arm
    q_goal = spec.home + np.array([0.8, 0.4, -0.5, 0.6, 0.7, -0.5, 0.9])
    fast = plan_joint_motion(spec.home, q_goal, spec.limits, 1.0, arm.lower, arm.upper)
    slow = plan_joint_motion(spec.home, q_goal, spec.limits, 0.3, arm.lower, arm.upper)
    assert slow.duration > 3.0 * fast.duration * 0.99, (fast.duration, slow.duration)
    np.testing.assert_allclose(slow.duration, fast.duration / 0.3, rtol=1e-6)


def test_no_sample_leaves_the_position_limits(planner, spec):
    arm = planner.arm
    rng = np.random.default_rng(5)
    goals = [arm.lower.copy(), arm.upper.copy(), *(rng.uniform(arm.lower, arm.upper) for _ in range(4))]
    starts = [arm.upper.copy(), arm.lower.copy(), *(rng.uniform(arm.lower, arm.upper) for _ in range(4))]
    for q0, q1 in zip(starts, goals, strict=True):
        for speed in (1.0, 0.4):
            traj = plan_joint_motion(q0, q1, spec.limits, speed, arm.lower, arm.upper)
            q, _, _ = traj.sample_many(traj.times(0.002))
            assert np.all(q >= arm.lower) and np.all(q <= arm.upper)


def test_a_goal_outside_the_limits_is_refused_naming_the_joint(planner, spec):
    goal = spec.home.copy()
    goal[3] = 0.2  # joint4 of the Panda must stay below -0.0698
    with pytest.raises(JointLimitViolation) as info:
        planner.to_joints(spec.home, goal, speed=0.5)
    exc = info.value
    assert exc.reason == "unreachable"
    assert exc.joint == spec.arm_joints[3] and exc.value == 0.2
    assert spec.arm_joints[3] in str(exc) and "0.2000" in str(exc)


def test_a_moving_start_that_would_overshoot_a_limit_is_refused(planner, spec):
    arm = planner.arm
    q0 = spec.home.copy()
    q0[0] = arm.upper[0] - 0.01
    v0 = np.zeros(arm.dof)
    v0[0] = 2.0  # towards the upper limit, 1 cm before it: it cannot stop in time
    with pytest.raises(JointLimitViolation, match=spec.arm_joints[0]):
        plan_joint_motion(
            q0, spec.home, spec.limits, 1.0, arm.lower, arm.upper, v0=v0, joint_names=spec.arm_joints
        )


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"speed": 0.0}, "speed"),
        ({"speed": 1.5}, "speed"),
        ({"q_goal": np.zeros(6)}, "q_goal"),
        ({"q0": np.full(7, np.nan)}, "q0"),
    ],
)
def test_bad_inputs_are_clear_value_errors(planner, spec, change, message):
    arm = planner.arm
    args = {"q0": spec.home, "q_goal": spec.home + 0.1, "speed": 0.5}
    args.update(change)
    with pytest.raises(ValueError, match=message):
        plan_joint_motion(args["q0"], args["q_goal"], spec.limits, args["speed"], arm.lower, arm.upper)


def test_vectorised_sampling_equals_ruckigs_own(planner):
    rng = np.random.default_rng(3)
    lower, upper = planner.arm.lower, planner.arm.upper
    for _ in range(5):
        q0, q1 = (rng.uniform(lower + 0.2, upper - 0.2) for _ in range(2))
        motion = planner.to_joints(q0, q1, speed=float(rng.uniform(0.2, 1.0))).trajectory
        times = np.linspace(0.0, motion.duration, 301)
        q, qd, qdd = motion.sample_many(times)
        exact = np.array([motion._trajectory.at_time(t) for t in times])
        assert np.allclose(q[:-1], exact[:-1, 0], atol=1e-10)
        assert np.allclose(qd[:-1], exact[:-1, 1], atol=1e-9)
        assert np.allclose(qdd[:-1], exact[:-1, 2], atol=1e-7)


def test_a_minimum_duration_stretches_a_motion_within_the_same_limits(
    planner, spec, finite_difference_ratios
):
    arm = planner.arm
    q_goal = arm.lower + 0.4 * (arm.upper - arm.lower)
    fastest = plan_joint_motion(spec.home, q_goal, spec.limits, 0.5, arm.lower, arm.upper)
    wanted = fastest.duration + 1.5
    slow = plan_joint_motion(spec.home, q_goal, spec.limits, 0.5, arm.lower, arm.upper, min_duration=wanted)
    assert slow.duration == pytest.approx(wanted, abs=1e-6)
    assert np.array_equal(slow.q_end, q_goal)
    assert max(finite_difference_ratios(slow, spec.limits.scaled(0.5))) <= TOLERANCE
    shorter = plan_joint_motion(spec.home, q_goal, spec.limits, 0.5, arm.lower, arm.upper, min_duration=0.1)
    assert shorter.duration == pytest.approx(fastest.duration)  # a slower motion is unchanged
    with pytest.raises(ValueError, match="min_duration"):
        plan_joint_motion(spec.home, q_goal, spec.limits, 0.5, arm.lower, arm.upper, min_duration=-1.0)
