"""``open_gripper`` and ``close_gripper``."""

from __future__ import annotations

from py_trees.common import Status

from .skill import Run, Skill


class OpenGripper(Skill):
    """Open the gripper and wait until the fingers stop."""

    type_name = "open_gripper"
    ports = (Skill.REASON,)

    def run(self) -> Run:
        yield from self.grip(self.world.robot.gripper_open)
        return Status.SUCCESS


class CloseGripper(Skill):
    """Close the gripper (on whatever is between the fingers) and wait until the fingers stop."""

    type_name = "close_gripper"
    ports = (Skill.REASON,)

    def run(self) -> Run:
        yield from self.grip(self.world.robot.gripper_closed)
        return Status.SUCCESS
