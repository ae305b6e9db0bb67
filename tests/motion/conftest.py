"""Shared fixtures of the motion tests: the Panda spec, its planner, and a finite-difference check."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import pytest

from hrc.scenes.robot import load_robot_spec
from hrc.skills.motion.robot_spec import Limits, RobotSpec

if TYPE_CHECKING:
    from hrc.skills.motion import MotionPlanner, Trajectory

#: Tool pointing straight down (the tool z axis along -z of the world).
DOWN = np.diag([1.0, -1.0, -1.0])


@pytest.fixture(scope="session")
def spec() -> RobotSpec:
    return load_robot_spec("panda")


@pytest.fixture(scope="session")
def planner(spec: RobotSpec) -> MotionPlanner:
    from hrc.skills.motion import MotionPlanner

    return MotionPlanner(spec)


@pytest.fixture(scope="session")
def down() -> np.ndarray:
    return DOWN.copy()


def _positions(trajectory: Trajectory, dt: float, around_ends: bool) -> np.ndarray:
    start, stop = (-3 * dt, trajectory.duration + 4 * dt) if around_ends else (0.0, trajectory.duration + dt)
    return np.array([trajectory.sample(float(t))[0] for t in np.arange(start, stop, dt)])


def fd_ratios(
    trajectory: Trajectory, limits: Limits, dt: float = 1e-3, around_ends: bool = True
) -> tuple[float, float, float]:
    """Largest |velocity|, |acceleration| and |jerk| over their limits, by finite differences of
    positions sampled every ``dt`` (a few samples before and after a rest-to-rest motion too, so
    that starting and stopping count)."""
    q = _positions(trajectory, dt, around_ends)
    qd = np.diff(q, axis=0) / dt
    qdd = np.diff(qd, axis=0) / dt
    jerk = np.diff(qdd, axis=0) / dt
    return (
        float(np.max(np.abs(qd) / limits.velocity)),
        float(np.max(np.abs(qdd) / limits.acceleration)),
        float(np.max(np.abs(jerk) / limits.jerk)),
    )


@pytest.fixture(scope="session")
def finite_difference_ratios() -> Callable[..., tuple[float, float, float]]:
    return fd_ratios
