"""Why a robot action fails: the one enumeration of the skills' and the motion stack's failure
reasons (documented in docs/skills.md). The values are the strings of the event log and the
report; a member is a ``str`` and compares equal to its value::

    raise SkillFailed(FailureReason.GRASP_MISSED, "the fingers closed on nothing")
    FailureReason.UNREACHABLE == "unreachable"          # True
"""

from __future__ import annotations

from enum import StrEnum


class FailureReason(StrEnum):
    """A skill's (or a motion's) failure reason."""

    #: IK did not reach the pose, a joint goal is outside the limits, or the head cannot look there.
    UNREACHABLE = "unreachable"
    #: The plan needs more torque than a joint has, even slowed down.
    TORQUE_LIMIT = "torque_limit"
    #: A trajectory could not be planned (time parametrisation, line tolerance).
    PLANNING_FAILED = "planning_failed"
    #: Any other refusal of the motion stack.
    MOTION_FAILED = "motion_failed"
    #: The robot's spec and MJCF do not describe an arm the motion stack can plan for.
    INVALID_ROBOT = "invalid_robot"
    #: No such part, place or target; the part is not where it must be (held by someone else,
    #: taken away, not in the gripper); no head or person in the scene.
    OBJECT_MISSING = "object_missing"
    #: The gripper already holds another part.
    GRIPPER_FULL = "gripper_full"
    #: The fingers closed but the part is not between them.
    GRASP_MISSED = "grasp_missed"
    #: The part slipped out of the gripper (for 0.1 s) while moving or waiting.
    GRASP_LOST = "grasp_lost"
    #: The arm touched something other than the part it handles (dynamic physics).
    COLLISION = "collision"
    #: The part came to rest farther from the place than the tolerance.
    MISPLACED = "misplaced"
    #: The person refused the part (they asked for another one).
    REJECTED = "rejected"
    #: What was awaited did not happen in time (nobody took the part, the head did not settle,
    #: the person did not finish their step).
    TIMEOUT = "timeout"
