"""The motion planner the skills use: joint, pose and straight-line motions that respect the
robot's kinematic and torque limits, and a stop."""

from __future__ import annotations

import dataclasses
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .arm_model import ArmModel
from .cartesian import line_path, time_line
from .dynamics import DynamicsChecker, DynamicsReport
from .exceptions import TorqueLimit
from .ik import IKSolver
from .orientation import as_rotation_matrix, rotation_angle
from .robot_spec import RobotSpec
from .trajectory import Trajectory, check_speed, plan_brake, plan_joint_motion


@dataclass(frozen=True)
class Plan:
    """A planned motion and what it took.

    Attributes:
        trajectory: The joint trajectory, from rest to rest.
        speed: Speed scale actually used: the one asked for, or lower when the torques needed it.
        pos_error: Remaining tool position error of the IK goal, m (0 for a joint goal).
        rot_error: Remaining tool orientation error of the IK goal, rad (0 for a joint goal).
        dynamics: The torque check of ``trajectory``.
        ik_ms: Time spent in inverse kinematics, ms.
        trajectory_ms: Time spent planning trajectories (all the speeds tried), ms.
        dynamics_ms: Time spent checking torques, ms.
    """

    trajectory: Trajectory
    speed: float
    pos_error: float
    rot_error: float
    dynamics: DynamicsReport
    ik_ms: float
    trajectory_ms: float
    dynamics_ms: float
    #: The same plan as one made before from the same arguments, taken from the planner's cache
    #: (its times are then 0: nothing was computed).
    cached: bool = False

    @property
    def duration(self) -> float:
        return self.trajectory.duration

    @property
    def q_end(self) -> np.ndarray:
        return self.trajectory.q_end

    @property
    def planning_ms(self) -> float:
        return self.ik_ms + self.trajectory_ms + self.dynamics_ms


def _ms_since(start: float) -> float:
    return (time.perf_counter() - start) * 1e3


class MotionPlanner:
    """Plan arm motions for a robot from its spec: to joint positions, to a tool pose, along a
    straight tool line, and a stop.

    Every plan is jerk-limited within the spec's limits scaled by ``speed`` and is checked by
    inverse dynamics against the torque limits; a plan over them is re-planned ``slowdown`` times
    slower, up to ``max_slowdowns`` times, and then refused with :class:`TorqueLimit`.

    Example:

    .. code-block:: python

        planner = MotionPlanner(load_robot_spec("panda"))
        down = np.diag([1.0, -1.0, -1.0])                      # tool pointing down
        plan = planner.to_pose(q, [0.5, 0.0, 0.15], down, speed=0.5)
        approach = planner.line(plan.q_end, [0.5, 0.0, 0.05], down, speed=0.3)
        q_ref, qd_ref, qdd_ref = approach.trajectory.sample(t)

    Args:
        spec: The robot spec (its MJCF, joints, tool site and limits).
        slowdown: Factor applied to the speed of a plan over the torque limits.
        max_slowdowns: How many times a plan is slowed down before it is refused.
        max_deviation: Largest distance of the tool from the line of :meth:`line`, m.
        cache_plans: How many plans are kept to be given again for the same arguments (bit for
            bit): a plan depends on nothing else, so a kept plan is the plan. 0 keeps none; the
            shared planners of :func:`planner_for` keep :data:`SHARED_CACHE_PLANS`.
    """

    def __init__(
        self,
        spec: RobotSpec,
        *,
        slowdown: float = 0.7,
        max_slowdowns: int = 3,
        max_deviation: float = 0.002,
        cache_plans: int = 0,
    ):
        if not 0.0 < slowdown < 1.0 or max_slowdowns < 0:
            raise ValueError(
                f"slowdown must be in (0, 1) and max_slowdowns at least 0, got {slowdown} and {max_slowdowns}"
            )
        self.spec = spec
        self.arm = ArmModel(spec)
        self.ik = IKSolver(self.arm)
        self.dynamics = DynamicsChecker(spec)
        self.slowdown = slowdown
        self.max_slowdowns = max_slowdowns
        self.max_deviation = max_deviation
        self.cache_plans = cache_plans
        self._cache: OrderedDict[tuple[object, ...], Plan] = OrderedDict()

    def _cached(self, key: tuple[object, ...], make: Callable[[], Plan]) -> Plan:
        """The plan of ``key`` made before (a plan depends only on its arguments, compared bit
        for bit), else ``make()``, kept among the last ``cache_plans`` (0: none kept). An episode
        that starts where the last one did plans the same motions again: this is where a repeated
        experiment's planning time goes."""
        if self.cache_plans <= 0:
            return make()
        plan = self._cache.get(key)
        if plan is not None:
            self._cache.move_to_end(key)
            return dataclasses.replace(plan, ik_ms=0.0, trajectory_ms=0.0, dynamics_ms=0.0, cached=True)
        plan = make()  # a refused plan raises here, and is planned again next time
        self._cache[key] = plan
        if len(self._cache) > self.cache_plans:
            self._cache.popitem(last=False)
        return plan

    def to_joints(self, q0: npt.ArrayLike, q_goal: npt.ArrayLike, speed: float = 1.0) -> Plan:
        """A joint motion from rest at ``q0`` to rest at ``q_goal``.

        Raises:
            JointLimitViolation: ``q_goal`` is outside the position limits (reason ``unreachable``).
            TorqueLimit: Over the torque limits even slowed down (reason ``torque_limit``).
        """
        key = ("joints", _bits(q0), _bits(q_goal), float(speed))
        return self._cached(
            key, lambda: self._plan(lambda s: self._joint_motion(q0, q_goal, s), speed, 0.0, 0.0, 0.0)
        )

    def to_pose(
        self,
        q0: npt.ArrayLike,
        pos: npt.ArrayLike,
        rot: npt.ArrayLike,
        speed: float = 1.0,
        posture: npt.ArrayLike | None = None,
        min_duration: float = 0.0,
    ) -> Plan:
        """IK for the tool pose (``pos``, ``rot``), started from ``q0``, then a joint motion there
        (lasting at least ``min_duration`` s: a gesture of a set length).

        Raises:
            Unreachable: IK failed (reason ``unreachable``).
            TorqueLimit: Over the torque limits even slowed down (reason ``torque_limit``).
        """
        key = ("pose", _bits(q0), _bits(pos), _bits(rot), float(speed), _bits(posture), float(min_duration))
        return self._cached(key, lambda: self._to_pose(q0, pos, rot, speed, posture, min_duration))

    def _to_pose(
        self,
        q0: npt.ArrayLike,
        pos: npt.ArrayLike,
        rot: npt.ArrayLike,
        speed: float,
        posture: npt.ArrayLike | None,
        min_duration: float = 0.0,
    ) -> Plan:
        check_speed(speed)
        start = time.perf_counter()
        result = self.ik.solve(pos, rot, q0, posture=posture)
        ik_ms = _ms_since(start)
        return self._plan(
            lambda s: self._joint_motion(q0, result.q, s, min_duration),
            speed,
            result.pos_error,
            result.rot_error,
            ik_ms,
        )

    def line(
        self, q0: npt.ArrayLike, pos: npt.ArrayLike, rot: npt.ArrayLike | None, speed: float = 1.0
    ) -> Plan:
        """The tool straight from where it is at ``q0`` to ``pos``, turning to ``rot`` (None: held).

        Raises:
            Unreachable: A point of the line is out of reach.
            PlanningError: The tool cannot be kept within ``max_deviation`` of the line.
            TorqueLimit: Over the torque limits even slowed down.
        """
        key = ("line", _bits(q0), _bits(pos), _bits(rot), float(speed))
        return self._cached(key, lambda: self._line(q0, pos, rot, speed))

    def _line(self, q0: npt.ArrayLike, pos: npt.ArrayLike, rot: npt.ArrayLike | None, speed: float) -> Plan:
        check_speed(speed)
        start = time.perf_counter()
        path = line_path(self.ik, q0, pos, rot, self.max_deviation)
        ik_ms = _ms_since(start)
        p, r = self.arm.fk(path.q_end)
        pos_error = float(np.linalg.norm(p - np.asarray(pos, dtype=float)))
        rot_error = 0.0 if rot is None else rotation_angle(r, as_rotation_matrix(rot))
        return self._plan(
            lambda s: time_line(self.ik, path, self.spec.limits, s), speed, pos_error, rot_error, ik_ms
        )

    def brake(self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike) -> Trajectory:
        """The quickest jerk-limited stop from a moving state, with the robot's full limits.

        A stop is not optional, so it is neither slowed down nor refused over the torque limits.
        """
        return plan_brake(q, qd, qdd, self.spec.limits)

    def _joint_motion(
        self, q0: npt.ArrayLike, q_goal: npt.ArrayLike, speed: float, min_duration: float = 0.0
    ) -> Trajectory:
        return plan_joint_motion(
            q0,
            q_goal,
            self.spec.limits,
            speed,
            self.arm.lower,
            self.arm.upper,
            joint_names=self.spec.arm_joints,
            min_duration=min_duration,
        )

    def _plan(
        self,
        make: Callable[[float], Trajectory],
        speed: float,
        pos_error: float,
        rot_error: float,
        ik_ms: float,
    ) -> Plan:
        speed = check_speed(speed)
        trajectory_ms = dynamics_ms = 0.0
        for attempt in range(self.max_slowdowns + 1):
            if attempt:
                speed *= self.slowdown
            start = time.perf_counter()
            trajectory = make(speed)
            trajectory_ms += _ms_since(start)
            start = time.perf_counter()
            report = self.dynamics.check(trajectory)
            dynamics_ms += _ms_since(start)
            if report.within_limits:
                return Plan(
                    trajectory, speed, pos_error, rot_error, report, ik_ms, trajectory_ms, dynamics_ms
                )
        limit = float(self.dynamics.torque_limits[self.spec.arm_joints.index(report.joint)])
        raise TorqueLimit(report.joint, report.torque, limit, speed)


def _bits(value: npt.ArrayLike | None) -> object:
    """An argument as a cache key: an array's shape and bytes (equal keys: equal bits)."""
    if value is None:
        return None
    array = np.ascontiguousarray(value, dtype=float)
    return (array.shape, array.tobytes())


#: How many plans a shared planner (:func:`planner_for`) keeps.
SHARED_CACHE_PLANS = 256

_PLANNERS: dict[tuple[object, ...], MotionPlanner] = {}


def planner_for(spec: RobotSpec) -> MotionPlanner:
    """The motion planner of a robot, built on first use and shared by every world and skill of
    that robot (a plan depends only on its arguments: the planner keeps nothing between plans)::

        plan = planner_for(world.robot).to_joints(q0, world.robot.home, speed=0.5)
    """
    key = spec.identity()
    planner = _PLANNERS.get(key)
    if planner is None:
        planner = _PLANNERS[key] = MotionPlanner(spec, cache_plans=SHARED_CACHE_PLANS)
    return planner
