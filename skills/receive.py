"""``receive``: take the block the person holds out in their palm; the person lets go of it."""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input, Output

from .motion import Unreachable
from .poses import closing_yaw, rotation_about, top_down
from .skill import Run, Skill, SkillFailed
from .world import PersonShareWorld, RobotWorld, node_needs


class Receive(Skill):
    """Take a part from the person's hand (MRLC's intention 4, "the robot takes the block from
    the user"): wait until they hold it out still (``person_fetch``), come down on it from above
    with open fingers, close them, and only once it is between the fingers does the person let
    go; then lift it ``lift`` up.

    ``part`` empty (the default) takes whatever the person holds. Fails with ``object_missing``
    (the person's hand is empty, holds another part, or there is no person), ``gripper_full``
    (the gripper holds a part), ``timeout`` (they did not hold it out within ``max_wait_s``),
    ``grasp_missed`` (the fingers closed beside it; the person keeps it), ``unreachable``,
    ``grasp_lost``. Records ``part`` and ``waited_s`` (until they held it out).
    """

    type_name = "receive"
    ports = (
        *Skill.ports,
        Input(
            "part",
            str,
            "",
            "the part to take (empty: the one the person holds)",
            names="part",
            keywords=("",),
        ),
        Input(
            "approach", float, 0.08, "height of the straight-line approach above the part (m)", minimum=0.0
        ),
        Input("lift", float, 0.10, "how high to lift the part once the person let go (m)", minimum=0.0),
        Input("max_wait_s", float, 15.0, "how long to wait for the person to hold it out (s)", minimum=0.0),
        Output("holding", "the key that receives the part's name once it is held"),
    )

    needs_world = (RobotWorld, PersonShareWorld)

    def setup(self, **kwargs: Any) -> None:
        super().setup(**kwargs)
        node_needs(self, PersonShareWorld)

    def run(self) -> Run:
        world = self.world
        person = cast(PersonShareWorld, world)
        if not world.has_person:
            raise SkillFailed(FailureReason.OBJECT_MISSING, "the scene has no person to take a part from")
        held = [p for p in world.parts if world.in_person_hand(p)]
        part = self.input("part")
        if part:
            self.require_part(part)
            if part not in held:
                raise SkillFailed(FailureReason.OBJECT_MISSING, f"the person does not hold '{part}'")
        elif not held:
            raise SkillFailed(FailureReason.OBJECT_MISSING, "the person's hand is empty")
        else:
            part = held[0]
        self.require_free_gripper()
        self.measurements["part"] = part
        self.allowed_contacts = {part}
        person.person_expect_taker(part)  # the person holds it out for the robot, moving or not
        try:
            yield from self._take(part)
        finally:
            person.person_expect_taker(None)
        self.output("holding", part)
        return Status.SUCCESS

    def _take(self, part: str) -> Run:
        world = self.world
        person = cast(PersonShareWorld, world)
        while person.person_holding_out() != part:
            if not world.in_person_hand(part):
                raise SkillFailed(FailureReason.OBJECT_MISSING, f"the person put '{part}' away")
            if self.now - self.started >= self.input("max_wait_s") - 1e-9:
                raise SkillFailed(
                    FailureReason.TIMEOUT,
                    f"the person did not hold '{part}' out within {self.input('max_wait_s'):g} s",
                )
            yield
        self.measurements["waited_s"] = round(self.now - self.started, 4)
        yield from self.grip(world.robot.gripper_open)
        grasp = world.grasp_point(part)
        axis = world.robot.approach_axis
        rot = top_down(closing_yaw(world.body_pose(part)[1], world.tool_pose()[1], axis), axis)
        up = np.array([0.0, 0.0, 1.0])
        try:
            yield from self.move_pose(grasp + self.input("approach") * up, rot)
        except Unreachable:  # the gripper is symmetric: half a turn about its axis grasps alike
            rot = rotation_about(rot[:, axis], np.pi) @ rot
            yield from self.move_pose(grasp + self.input("approach") * up, rot)
        yield from self.move_line(grasp, rot, speed=min(self.speed, 0.3))
        yield from self.grip(world.robot.gripper_closed)
        if not world.in_gripper(part):
            yield from self.grip(world.robot.gripper_open)
            raise SkillFailed(
                FailureReason.GRASP_MISSED, f"the fingers closed but '{part}' is not between them"
            )
        person.person_let_go(part)
        while world.in_person_hand(part):  # the hand opens on the next control period
            yield
        self.carrying = part
        yield from self.move_line(grasp + self.input("lift") * up, rot, speed=min(self.speed, 0.4))
        return Status.SUCCESS
