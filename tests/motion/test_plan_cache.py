"""The shared planners keep their last plans (issue 25's faster round): a plan asked again with
the same arguments, bit for bit, is the plan made before; anything else is planned anew."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.skills.motion import MotionPlanner, planner_for
from hrc.skills.motion.exceptions import Unreachable
from hrc.skills.motion.planner import SHARED_CACHE_PLANS

GOAL = np.array([0.5, 0.05, 0.25])


def samples(plan):
    return plan.trajectory.sample_many(np.linspace(0.0, plan.duration, 50))


def test_a_plan_asked_again_is_the_plan_made_before(spec, down):
    fresh = MotionPlanner(spec)  # keeps none: what a cached plan must equal
    kept = MotionPlanner(spec, cache_plans=8)
    for ask in (
        lambda p: p.to_pose(spec.home, GOAL, down, speed=0.8),
        lambda p: p.line(spec.home, GOAL, down, speed=0.5),
        lambda p: p.to_joints(spec.home, spec.home + 0.1, speed=0.6),
    ):
        first, again, made = ask(kept), ask(kept), ask(fresh)
        assert not first.cached and again.cached and not made.cached
        assert again.ik_ms == again.trajectory_ms == again.dynamics_ms == 0.0
        assert again.duration == made.duration and again.speed == made.speed
        for a, b in zip(samples(again), samples(made), strict=True):
            assert np.array_equal(a, b)


def test_arguments_one_bit_apart_are_planned_anew(spec, down):
    kept = MotionPlanner(spec, cache_plans=8)
    kept.to_pose(spec.home, GOAL, down)
    assert not kept.to_pose(spec.home, np.nextafter(GOAL, 1.0), down).cached
    assert not kept.to_pose(spec.home, GOAL, down, speed=0.9).cached
    q = spec.home.copy()
    q[0] = np.nextafter(q[0], 1.0)
    assert not kept.to_pose(q, GOAL, down).cached
    assert kept.to_pose(spec.home.copy(), GOAL.copy(), down.copy()).cached  # equal bits, other arrays


def test_the_cache_is_bounded_and_a_refused_plan_is_not_kept(spec, down):
    kept = MotionPlanner(spec, cache_plans=2)
    goals = [GOAL + np.array([0.0, 0.02 * k, 0.0]) for k in range(3)]
    for goal in goals:
        kept.to_pose(spec.home, goal, down)
    assert not kept.to_pose(spec.home, goals[0], down).cached  # the oldest was dropped
    assert kept.to_pose(spec.home, goals[2], down).cached
    far = np.array([3.0, 0.0, 0.3])
    for _ in range(2):
        with pytest.raises(Unreachable):
            kept.to_pose(spec.home, far, down)


def test_the_skills_shared_planner_keeps_plans_and_a_new_one_keeps_none(spec):
    assert planner_for(spec).cache_plans == SHARED_CACHE_PLANS > 0
    assert MotionPlanner(spec).cache_plans == 0
