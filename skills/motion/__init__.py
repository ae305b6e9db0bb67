"""Motion planning for the arm skills: IK (mink), jerk-limited trajectories (ruckig), straight
tool lines, and a torque check by inverse dynamics (pinocchio).

Everything is built from a :class:`~hrc.skills.motion.robot_spec.RobotSpec` (read from the
robot's spec file) and the robot's MJCF; nothing is specific to one robot::

    planner = planner_for(read_robot_spec("scenes/robots/panda/panda.yaml"))
    plan = planner.to_pose(q, pos, rot, speed=0.5)    # raises Unreachable, TorqueLimit, ...
    approach = planner.line(plan.q_end, pos - [0, 0, 0.1], rot, speed=0.3)
    stop = planner.brake(q, qd, qdd)                  # on preemption
    q_ref, qd_ref, qdd_ref = plan.trajectory.sample(t)
"""

from .arm_model import ArmModel
from .cartesian import line_path, plan_line, time_line
from .dynamics import DynamicsChecker, DynamicsReport
from .exceptions import (
    ArmDefinitionError,
    JointLimitViolation,
    MotionError,
    PlanningError,
    TorqueLimit,
    Unreachable,
)
from .ik import IKResult, IKSolver
from .joint_path import CubicJointPath
from .orientation import as_rotation_matrix, rotation_angle, slerp
from .path_motion import PathMotion, limit_ratios, time_path
from .planner import MotionPlanner, Plan, planner_for
from .reach import can_reach
from .robot_spec import Limits, RobotSpec, position_limits, read_robot_spec
from .trajectory import JointMotion, Trajectory, plan_brake, plan_joint_motion

__all__ = [
    "ArmDefinitionError",
    "ArmModel",
    "CubicJointPath",
    "DynamicsChecker",
    "DynamicsReport",
    "IKResult",
    "IKSolver",
    "JointLimitViolation",
    "JointMotion",
    "Limits",
    "MotionError",
    "MotionPlanner",
    "PathMotion",
    "Plan",
    "PlanningError",
    "RobotSpec",
    "TorqueLimit",
    "Trajectory",
    "Unreachable",
    "as_rotation_matrix",
    "can_reach",
    "limit_ratios",
    "line_path",
    "plan_brake",
    "plan_joint_motion",
    "plan_line",
    "planner_for",
    "position_limits",
    "read_robot_spec",
    "rotation_angle",
    "slerp",
    "time_line",
    "time_path",
]
