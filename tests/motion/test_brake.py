"""Braking on preemption: from a moving state to rest, within the acceleration and jerk limits,
with no jump in the commanded velocity."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture(scope="module")
def motion(planner, spec):
    goal = spec.home + np.array([1.2, 0.5, -0.8, 0.9, 1.0, -0.6, 1.1])
    return planner.to_joints(spec.home, goal, speed=1.0).trajectory


@pytest.mark.parametrize("fraction", [0.05, 0.5, 0.8])
def test_braking_stops_smoothly_within_the_limits(planner, spec, motion, fraction, finite_difference_ratios):
    q, qd, qdd = motion.sample(fraction * motion.duration)
    assert np.abs(qd).max() > 0.1, "the arm is moving"
    stop = planner.brake(q, qd, qdd)

    q0, qd0, qdd0 = stop.sample(0.0)
    np.testing.assert_allclose(q0, q, atol=1e-12)
    np.testing.assert_allclose(qd0, qd, atol=1e-12)  # no jump in the commanded velocity
    np.testing.assert_allclose(qdd0, qdd, atol=1e-9)
    dt = 1e-3
    _, qd_next, _ = stop.sample(dt)
    assert np.all(np.abs(qd_next - qd) <= spec.limits.acceleration * dt * 1.001)

    q_end, qd_end, qdd_end = stop.sample(stop.duration)
    assert not qd_end.any() and not qdd_end.any()
    np.testing.assert_allclose(q_end, stop.q_end)
    _, ra, rj = finite_difference_ratios(stop, spec.limits, dt, around_ends=False)
    assert max(ra, rj) <= 1.01, f"a x{ra:.3f}, j x{rj:.3f} of the limits"
    # The quickest stop: not longer than braking the fastest joint at full deceleration, plus the jerk ramps.
    bound = np.max(np.abs(qd) / spec.limits.acceleration + 3 * spec.limits.acceleration / spec.limits.jerk)
    assert 0.0 < stop.duration <= bound + 0.01, f"stops in {stop.duration:.3f} s"


def test_braking_at_rest_takes_no_time(planner, spec):
    stop = planner.brake(spec.home, np.zeros(7), np.zeros(7))
    assert stop.duration == 0.0
    np.testing.assert_allclose(stop.q_end, spec.home)
