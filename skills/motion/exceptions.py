"""Exceptions of the motion stack.

Every exception carries ``reason``: the failure reason a skill reports when the motion is refused
(``unreachable``, ``torque_limit``, ...), so that a skill can fail with ``self.fail(exc.reason)``.
"""

from __future__ import annotations

import numpy as np

from hrc.errors import FailureReason, HrcError, InputError


class MotionError(HrcError):
    """Base class of the motion stack's exceptions."""

    reason: FailureReason = FailureReason.MOTION_FAILED


class Unreachable(MotionError):
    """Inverse kinematics did not reach the target pose.

    Attributes:
        pos_error: Remaining distance of the tool from the target position, in m.
        rot_error: Remaining angle between the tool and the target orientation, in rad.
        iterations: Iterations the solver ran before it gave up.
    """

    reason = FailureReason.UNREACHABLE

    def __init__(self, pos_error: float, rot_error: float, iterations: int, what: str = "the target pose"):
        self.pos_error = float(pos_error)
        self.rot_error = float(rot_error)
        self.iterations = int(iterations)
        super().__init__(
            f"IK could not reach {what}: {self.pos_error * 1e3:.1f} mm and "
            f"{np.rad2deg(self.rot_error):.2f} deg remain after {self.iterations} iterations"
        )


class JointLimitViolation(MotionError):
    """A joint goal (or a motion) lies outside the joint's position limits.

    Joint goals outside the limits are unreachable too, hence the reason ``unreachable``.

    Attributes:
        joint: Name of the joint.
        value: The offending position, in rad (or m for a slide joint).
        lower: Lower position limit of the joint.
        upper: Upper position limit of the joint.
    """

    reason = FailureReason.UNREACHABLE

    def __init__(self, joint: str, value: float, lower: float, upper: float, what: str = "goal"):
        self.joint = joint
        self.value = float(value)
        self.lower = float(lower)
        self.upper = float(upper)
        super().__init__(
            f"joint '{joint}' {what} {self.value:.4f} is outside its position limits "
            f"[{self.lower:.4f}, {self.upper:.4f}]"
        )


class TorqueLimit(MotionError):
    """A plan exceeds a joint torque limit even when slowed down.

    Attributes:
        joint: Name of the joint with the largest torque-to-limit ratio.
        torque: The joint torque at that point of the slowest plan tried, in Nm.
        limit: The joint's torque limit, in Nm.
        speed: The slowest speed scale tried.
    """

    reason = FailureReason.TORQUE_LIMIT

    def __init__(self, joint: str, torque: float, limit: float, speed: float):
        self.joint = joint
        self.torque = float(torque)
        self.limit = float(limit)
        self.speed = float(speed)
        super().__init__(
            f"joint '{joint}' needs {abs(self.torque):.1f} Nm, over its torque limit of {self.limit:.1f} Nm, "
            f"even at speed {self.speed:.2f}"
        )


class PlanningError(MotionError):
    """A motion could not be planned (e.g. a time parametrisation failed or a path could not be
    kept within its tolerance)."""

    reason = FailureReason.PLANNING_FAILED


class ArmDefinitionError(MotionError, InputError):
    """The robot's spec and MJCF do not describe an arm the motion stack can plan for."""

    reason = FailureReason.INVALID_ROBOT
