"""Straight-line tool motions (approach and retreat): the tool moves along a line segment, within
a set distance of it, on a jerk-limited trajectory."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from .exceptions import PlanningError, Unreachable
from .ik import IKSolver
from .joint_path import CubicJointPath
from .orientation import as_rotation_matrix, rotation_angle, slerp
from .path_motion import time_path
from .robot_spec import Limits
from .trajectory import START_TOLERANCE, Trajectory, check_speed, check_within, plan_joint_motion

#: Line length per waypoint at the first try, m (the path is made denser if it strays from the line).
STEP = 0.1
#: Tool rotation per waypoint at the first try, rad.
ROT_STEP = math.radians(8.0)
#: Times the waypoints are made twice as dense when the path strays from the line.
MAX_REFINEMENTS = 4
#: Path samples per waypoint interval for the deviation check.
CHECK_SAMPLES = 8


def line_deviation(ik: IKSolver, path: CubicJointPath, start: np.ndarray, end: np.ndarray) -> float:
    """Largest distance in m of the tool from the segment ``start``-``end`` along ``path``
    (sampled :data:`CHECK_SAMPLES` times per waypoint interval)."""
    s = np.linspace(0.0, 1.0, CHECK_SAMPLES * (len(path.knots) - 1) + 1)
    q, _, _, _ = path.evaluate(s)
    segment = end - start
    length2 = float(segment @ segment)
    worst = 0.0
    for qk in q:
        p, _ = ik.arm.fk(qk)
        t = 0.0 if length2 == 0.0 else min(1.0, max(0.0, float((p - start) @ segment) / length2))
        worst = max(worst, float(np.linalg.norm(p - (start + t * segment))))
    return worst


def line_path(
    ik: IKSolver,
    q0: npt.ArrayLike,
    pos_goal: npt.ArrayLike,
    rot_goal: npt.ArrayLike | None = None,
    max_deviation: float = 0.002,
) -> CubicJointPath:
    """A joint path along which the tool goes straight from where it is at ``q0`` to ``pos_goal``,
    turning from its orientation at ``q0`` to ``rot_goal`` on the geodesic (held if None).

    Waypoints along the line are solved by IK, each warm-started from the one before and kept on
    its branch; the natural cubic spline through them is checked against the line by forward
    kinematics, and the waypoints are made denser until it stays within ``max_deviation``.

    Raises:
        Unreachable: IK failed at a waypoint.
        JointLimitViolation: ``q0`` or the path leaves the position limits.
        PlanningError: The path stays off the line even with the densest waypoints.
    """
    arm = ik.arm
    q_start = np.asarray(q0, dtype=float)
    if q_start.shape != (arm.dof,) or not np.all(np.isfinite(q_start)):
        raise ValueError(f"q0 must be {arm.dof} finite numbers, got {np.asarray(q0).tolist()}")
    check_within(q_start, arm.lower, arm.upper, arm.spec.arm_joints, "start", START_TOLERANCE)
    goal = np.asarray(pos_goal, dtype=float)
    if goal.shape != (3,) or not np.all(np.isfinite(goal)):
        raise ValueError(f"pos_goal must be 3 finite numbers, got {np.asarray(pos_goal).tolist()}")
    if not max_deviation > 0.0:
        raise ValueError(f"max_deviation must be positive, got {max_deviation}")
    p0, r0 = arm.fk(q_start)
    r1 = r0 if rot_goal is None else as_rotation_matrix(rot_goal)
    n = max(2, math.ceil(np.linalg.norm(goal - p0) / STEP), math.ceil(rotation_angle(r0, r1) / ROT_STEP))
    pos_tol, rot_tol = 0.25 * max_deviation, math.radians(0.5)
    for _ in range(MAX_REFINEMENTS + 1):
        s = np.linspace(0.0, 1.0, n + 1)
        waypoints = [q_start]
        for k in range(1, n + 1):
            point = p0 + s[k] * (goal - p0)
            rot = slerp(r0, r1, s[k])
            # warm start: the waypoints are evenly spaced, so the last step repeated is nearly there
            guess = waypoints[-1] if k == 1 else 2.0 * waypoints[-1] - waypoints[-2]
            try:
                result = ik.solve(point, rot, guess, pos_tol, rot_tol, posture=waypoints[-1], restarts=0)
            except Unreachable as exc:
                where = f"the line at {s[k]:.0%} of the way, {point.round(4).tolist()}"
                raise Unreachable(exc.pos_error, exc.rot_error, exc.iterations, where) from None
            waypoints.append(result.q)
        path = CubicJointPath(s, np.array(waypoints))
        deviation = line_deviation(ik, path, p0, goal)
        if deviation <= max_deviation:
            q, _, _, _ = path.evaluate(np.linspace(0.0, 1.0, CHECK_SAMPLES * n + 1))
            outside = np.flatnonzero(np.any((q < arm.lower) | (q > arm.upper), axis=1))
            if outside.size:  # name the joint at the first sample that leaves its range
                check_within(q[outside[0]], arm.lower, arm.upper, arm.spec.arm_joints, "path")
            return path
        n *= 2
    raise PlanningError(
        f"the tool strays {deviation * 1e3:.1f} mm from the line (allowed {max_deviation * 1e3:.1f} mm) "
        f"even with {n // 2} waypoints"
    )


def plan_line(
    ik: IKSolver,
    q0: npt.ArrayLike,
    pos_goal: npt.ArrayLike,
    rot_goal: npt.ArrayLike | None,
    limits: Limits,
    speed: float,
    max_deviation: float = 0.002,
) -> Trajectory:
    """A jerk-limited straight-line tool motion from rest at ``q0`` to rest at ``pos_goal``.

    Example:

    .. code-block:: python

        ik = IKSolver(ArmModel(spec))
        pos, rot = ik.arm.fk(q_above)                    # 10 cm above the part
        down = plan_line(ik, q_above, pos - [0, 0, 0.1], rot, spec.limits, speed=0.5)
        down.duration, down.q_end

    Args:
        ik: IK solver of the arm.
        q0: Start joint positions (at rest).
        pos_goal: End position of the tool, m.
        rot_goal: End orientation of the tool (matrix or wxyz); None holds the start orientation.
        limits: Joint limits, scaled by ``speed`` (position limits are the arm's).
        speed: Speed scale in (0, 1].
        max_deviation: Largest distance of the tool from the line, m.

    Raises:
        Unreachable: A point of the line is out of reach.
        JointLimitViolation: The motion would leave the position limits.
        PlanningError: No path within ``max_deviation``, or no timing within the limits.
    """
    path = line_path(ik, q0, pos_goal, rot_goal, max_deviation)
    return time_line(ik, path, limits, speed)


def time_line(ik: IKSolver, path: CubicJointPath, limits: Limits, speed: float) -> Trajectory:
    """The jerk-limited timing of a path made by :func:`line_path` (a path that does not move,
    because the tool is at the goal already, becomes a motion of duration zero)."""
    speed = check_speed(speed)
    if np.abs(path.q_end - path.q_start).max() < 1e-12:
        return plan_joint_motion(path.q_start, path.q_start, limits, speed, ik.arm.lower, ik.arm.upper)
    return time_path(path, limits, speed)
