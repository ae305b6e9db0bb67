"""``stack``: put the held block onto the Jenga tower, in the next free slot the scene shows."""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input

from .motion import Unreachable
from .poses import rotation_about
from .skill import Run, Skill, SkillFailed
from .tower import (
    NEXT,
    PLACEMENT_PORTS,
    TOWER_PORTS,
    in_slot,
    layout_of,
    next_free_slot,
    part_yaw,
    tower_blocks,
    yaw_error,
)

#: The slot value that means "the next free one" (the lowest slot no block rests in now).


class Stack(Skill):
    """Put the held block on the tower (``tower``: a place site) in a standard Jenga layout:
    three blocks side by side per layer, each layer turned 90° from the one below.

    ``slot: -1`` (the default) takes the lowest slot in which no block rests now, read from the
    scene (what is on the tower, whoever put it there), not from a counter. The block is turned
    about the vertical to the layer's direction (the shorter way; the gripper is symmetric),
    lowered until it is 2 mm above its slot, released, and the arm retreats up. Then the skill
    checks physically: the block rests within ``tolerance`` of the slot's centre, 5 mm of its
    height and 10° of its direction, else ``misplaced``; no block that stood on the tower before
    moved more than ``knock_tolerance``, else ``tower_knocked`` (checked first). Fails too with
    ``object_missing`` (not in the gripper, no such place), ``unreachable``, ``grasp_lost``,
    ``collision``. Records ``slot``, ``place_error_m``, ``yaw_error_deg`` and ``tower_moved_m``.
    """

    type_name = "stack"
    ports = (
        *Skill.ports,
        Input("part", str, doc="the held block to put on the tower", names="part"),
        *TOWER_PORTS,
        Input("approach", float, 0.08, "height of the straight-line descent (m)", minimum=0.0),
        *PLACEMENT_PORTS,
    )

    def run(self) -> Run:
        world, part = self.world, self.input("part")
        self.require_part(part)
        try:
            layout = layout_of(
                world, self.input("tower"), self.input("layer_height"), self.input("pitch"), self.path
            )
        except LookupError as exc:
            raise SkillFailed(FailureReason.OBJECT_MISSING, str(exc)) from None
        if not world.in_gripper(part):
            raise SkillFailed(FailureReason.OBJECT_MISSING, f"'{part}' is not in the gripper")
        on_tower = tower_blocks(world, layout, [p for p in world.parts if p != part])
        slot = self.input("slot")
        if slot == NEXT:
            slot = next_free_slot(on_tower)
        elif slot in on_tower:
            raise SkillFailed(FailureReason.MISPLACED, f"slot {slot} of the tower holds '{on_tower[slot]}'")
        self.measurements.update(part=part, slot=slot, on_tower_before=len(on_tower))
        before = {block: world.part_pos(block) for block in on_tower.values()}
        self.allowed_contacts = {part}
        self.carrying = part
        centre, yaw = layout.slot(slot)
        turn = float(np.angle(np.exp(2j * (yaw - part_yaw(world, part))))) / 2  # an axis: mod pi
        tool, rot = world.tool_pose()
        body = world.part_pos(part)
        goal_tool = rot_goal = None
        up = np.array([0.0, 0.0, self.input("approach")])
        for angle in (turn, turn + math.pi if turn < 0 else turn - math.pi):
            turned = rotation_about(np.array([0.0, 0.0, 1.0]), angle)
            goal_tool = centre + np.array([0.0, 0.0, 0.002]) + turned @ (tool - body)
            rot_goal = turned @ rot
            try:
                yield from self.move_pose(goal_tool + up, rot_goal)
                break
            except Unreachable:
                if angle != turn:
                    raise
        assert goal_tool is not None and rot_goal is not None
        # the block may have shifted in the fingers on the way: aim the descent by where it is now
        goal_tool = centre + np.array([0.0, 0.0, 0.002]) + (world.tool_pose()[0] - world.part_pos(part))
        yield from self.move_line(goal_tool, rot_goal, speed=min(self.speed, 0.3))
        self.carrying = None
        yield from self.grip(world.robot.gripper_open)
        yield from self.move_line(goal_tool + up, rot_goal, speed=min(self.speed, 0.4))
        yield from self.wait(0.3)  # let the tower settle before judging it
        moved = {block: float(np.linalg.norm(world.part_pos(block) - p)) for block, p in before.items()}
        worst = max(moved.values(), default=0.0)
        pos = world.part_pos(part)
        error = float(np.linalg.norm(pos[:2] - centre[:2]))
        turned_off = math.degrees(yaw_error(part_yaw(world, part), yaw))
        self.measurements.update(
            place_error_m=round(error, 4), yaw_error_deg=round(turned_off, 2), tower_moved_m=round(worst, 4)
        )
        knocked = sorted(block for block, d in moved.items() if d > self.input("knock_tolerance"))
        if knocked:
            raise SkillFailed(
                FailureReason.TOWER_KNOCKED,
                f"stacking '{part}' moved {', '.join(knocked)} of the tower (up to {worst * 100:.1f} cm)",
            )
        if not in_slot(world, layout, part, slot, self.input("tolerance"), math.radians(10.0)):
            raise SkillFailed(
                FailureReason.MISPLACED,
                f"'{part}' rests {error * 100:.1f} cm, {turned_off:.0f}° and "
                f"{abs(pos[2] - centre[2]) * 100:.1f} cm in height from slot {slot} of the tower",
            )
        self.output("placed_slot", slot)
        return Status.SUCCESS
