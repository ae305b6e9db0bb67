"""Straight-line approach and retreat: the tool stays within 2 mm of the line at every sample,
on a jerk-limited motion."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.skills.motion import Unreachable

TABLE_POINT = np.array([0.5, 0.1, 0.0])  # on the table top, in front of the robot
HIGH = TABLE_POINT + np.array([0.0, 0.0, 0.15])
LOW = TABLE_POINT + np.array([0.0, 0.0, 0.05])
MAX_DEVIATION = 0.002


def _deviation(arm, trajectory, start, end, dt=0.002):
    """Largest distance of the tool from the segment start-end, sampled every dt by FK."""
    axis = (end - start) / np.linalg.norm(end - start)
    worst = 0.0
    for t in np.append(np.arange(0.0, trajectory.duration, dt), trajectory.duration):
        pos, _ = arm.fk(trajectory.sample(float(t))[0])
        along = np.clip((pos - start) @ axis, 0.0, np.linalg.norm(end - start))
        worst = max(worst, float(np.linalg.norm(pos - (start + along * axis))))
    return worst


@pytest.fixture(scope="module")
def above(planner, spec, down):
    """Rest 15 cm above the table point, the tool pointing down."""
    return planner.to_pose(spec.home, HIGH, down).q_end


@pytest.mark.parametrize("speed", [1.0, 0.4])
def test_approach_down_and_retreat_up_stay_on_the_line(
    planner, spec, down, above, speed, finite_difference_ratios
):
    arm = planner.arm
    high, low = HIGH, LOW
    approach = planner.line(above, low, down, speed)
    retreat = planner.line(approach.q_end, high, None, speed)
    start, _ = arm.fk(above)
    for name, plan, a, b in (("approach", approach, start, low), ("retreat", retreat, low, high)):
        deviation = _deviation(arm, plan.trajectory, a, b)
        assert deviation <= MAX_DEVIATION, f"{name}: the tool strays {deviation * 1e3:.3f} mm from the line"
        rv, ra, rj = finite_difference_ratios(plan.trajectory, spec.limits.scaled(plan.speed))
        assert max(rv, ra, rj) <= 1.01, f"{name}: v x{rv:.3f}, a x{ra:.3f}, j x{rj:.3f} of the limits"
        assert plan.speed == speed and plan.dynamics.within_limits
    end, end_rot = arm.fk(approach.q_end)
    assert np.linalg.norm(end - low) < 1e-3 and approach.pos_error < 1e-3
    assert np.rad2deg(np.arccos(np.clip((np.trace(end_rot.T @ down) - 1) / 2, -1, 1))) < 1.0
    assert approach.duration > 0.1


def test_a_line_out_of_reach_is_unreachable(planner, down, above):
    with pytest.raises(Unreachable) as info:
        planner.line(above, HIGH + np.array([1.5, 0.0, 0.0]), down, 0.5)
    assert info.value.reason == "unreachable"
    assert "line" in str(info.value)


def test_a_line_to_where_the_tool_is_does_not_move(planner, above):
    pos, _ = planner.arm.fk(above)
    plan = planner.line(above, pos, None, 1.0)
    assert plan.duration == 0.0
    np.testing.assert_allclose(plan.q_end, above, atol=1e-9)


def test_the_vectorised_timing_equals_ruckigs_own(planner, down):
    from hrc.skills.motion.path_motion import PathMotion

    q0 = planner.spec.home
    pos, _ = planner.arm.fk(q0)
    plan = planner.line(q0, pos + np.array([0.0, 0.0, -0.08]), down, speed=0.7)
    motion = plan.trajectory
    assert isinstance(motion, PathMotion)
    times = np.linspace(0.0, motion.duration, 257)
    s, sd, sdd = motion.timing(times)
    exact = np.array([motion._timing.at_time(t) for t in times])[:, :, 0]
    assert np.allclose(s, exact[:, 0], atol=1e-12) and np.allclose(sd, exact[:, 1], atol=1e-10)
    assert np.allclose(sdd, exact[:, 2], atol=1e-8)
