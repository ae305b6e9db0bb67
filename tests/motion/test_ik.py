"""Inverse kinematics: reachable poses are reached within 1 mm and 1 degree, unreachable ones are
refused with the remaining error."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hrc.skills.motion import IKSolver, Unreachable


@pytest.fixture(scope="module")
def ik(planner) -> IKSolver:
    return planner.ik


def test_random_reachable_poses_are_solved_from_home(ik, spec):
    arm = ik.arm
    rng = np.random.default_rng(2024)
    margin = 0.1
    solved, worst_pos, worst_rot, failures = 0, 0.0, 0.0, []
    for _ in range(100):
        q_true = rng.uniform(arm.lower + margin, arm.upper - margin)
        pos, rot = arm.fk(q_true)
        try:
            result = ik.solve(pos, rot, spec.home)
        except Unreachable as exc:
            failures.append(str(exc))
            continue
        reached_pos, reached_rot = arm.fk(result.q)
        pos_error = np.linalg.norm(reached_pos - pos)
        rot_error = np.arccos(np.clip((np.trace(reached_rot.T @ rot) - 1) / 2, -1, 1))
        assert np.all(result.q >= arm.lower) and np.all(result.q <= arm.upper), result.q
        if pos_error <= 1e-3 and rot_error <= np.deg2rad(1.0):
            solved += 1
            worst_pos, worst_rot = max(worst_pos, pos_error), max(worst_rot, rot_error)
    assert solved >= 99, f"{solved}/100 poses solved within 1 mm and 1 deg; failures: {failures}"
    assert worst_pos <= 1e-3 and worst_rot <= np.deg2rad(1.0)


def test_a_target_two_metres_away_is_unreachable_with_a_large_remaining_error(ik, spec):
    with pytest.raises(Unreachable) as info:
        ik.solve([2.0, 0.0, 0.4], np.eye(3), spec.home)
    exc = info.value
    assert exc.reason == "unreachable"
    assert exc.iterations <= ik.max_iters
    assert exc.pos_error > 0.9, f"remaining error {exc.pos_error:.3f} m"
    assert "mm" in str(exc) and "iterations" in str(exc)


def test_a_small_iteration_cap_is_respected(ik, spec):
    with pytest.raises(Unreachable) as info:
        ik.solve([2.0, 0.0, 0.4], np.eye(3), spec.home, max_iters=25)
    assert info.value.iterations <= 25


def test_a_quaternion_target_is_the_same_as_its_matrix(ik, spec, down):
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, down.reshape(9))
    by_matrix = ik.solve([0.5, 0.1, 0.2], down, spec.home)
    by_quaternion = ik.solve([0.5, 0.1, 0.2], quat, spec.home)
    np.testing.assert_allclose(by_quaternion.q, by_matrix.q, atol=1e-9)
    assert by_matrix.pos_error <= 1e-3 and by_matrix.rot_error <= np.deg2rad(1.0)


def test_a_bad_orientation_is_a_clear_error(ik, spec):
    with pytest.raises(ValueError, match="rotation matrix"):
        ik.solve([0.5, 0.0, 0.3], np.ones((3, 3)), spec.home)
    with pytest.raises(ValueError, match="shape"):
        ik.solve([0.5, 0.0, 0.3], np.ones(5), spec.home)
    with pytest.raises(ValueError, match="target position"):
        ik.solve([0.5, np.nan, 0.3], np.eye(3), spec.home)
