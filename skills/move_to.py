"""``move_to`` and ``go_home``: move the arm to a named pose, a frame, or a joint configuration."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input

from .poses import top_down
from .skill import Run, Skill, SkillFailed


class MoveTo(Skill):
    """Move to ``home``, to a frame (a site, body or part, plus ``offset``), or to ``joints``.

    With a frame the tool points down (``orientation: down``) or keeps its orientation
    (``keep``). Fails with ``unreachable`` or ``object_missing`` (no such frame).
    """

    type_name = "move_to"
    ports = (
        *Skill.ports,
        Input("target", str, "", "home, or a site, body or part name", names="frame", keywords=("", "home")),
        Input("joints", list, [], "a joint configuration instead of a target (rad)"),
        Input("offset", list, [0.0, 0.0, 0.0], "added to the frame's position (m, world axes)"),
        Input("orientation", str, "down", "tool orientation at a frame", choices=("down", "keep")),
    )

    def run(self) -> Run:
        world, target, joints = self.world, self.input("target"), self.input("joints")
        if joints:
            if len(joints) != world.robot.dof:
                raise SkillFailed(
                    FailureReason.UNREACHABLE, f"'joints' needs {world.robot.dof} values, got {len(joints)}"
                )
            yield from self.go(np.asarray(joints, dtype=float))
            return Status.SUCCESS
        if target in ("", "home"):
            yield from self.go(world.robot.home)
            return Status.SUCCESS
        try:
            pos = world.grasp_point(target) if target in world.parts else world.frame(target)[0]
        except KeyError:
            raise SkillFailed(
                FailureReason.OBJECT_MISSING, f"nothing named '{target}' in the scene"
            ) from None
        offset = np.asarray(self.input("offset"), dtype=float)
        rot = (
            world.tool_pose()[1]
            if self.input("orientation") == "keep"
            else top_down(0.0, world.robot.approach_axis)
        )
        self.measurements["target"] = target
        yield from self.move_pose(pos + offset, rot)
        return Status.SUCCESS


class GoHome(Skill):
    """Move the arm to its home configuration (from the robot spec)."""

    type_name = "go_home"

    def run(self) -> Run:
        yield from self.go(self.world.robot.home)
        return Status.SUCCESS
