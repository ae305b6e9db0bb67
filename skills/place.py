"""``place``: put the held part down on a place."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input

from .skill import Run, Skill, SkillFailed

#: The place that puts a part back where it was at the start of the episode.
START = "start"


class Place(Skill):
    """Place the held part on a place (a ``place_*`` site, or ``start``: back where it was at the
    start of the episode): above it, down a straight line, release.

    The part is set down so that it rests on the place as it rested on the table at the start.
    Fails with ``object_missing`` (the part is not in the gripper), ``unreachable``,
    ``grasp_lost`` (it slipped on the way) or ``misplaced`` (it came to rest more than
    ``tolerance`` from the place).
    """

    type_name = "place"
    ports = (
        *Skill.ports,
        Input("part", str, doc="the held part to place", names="part"),
        Input(
            "place",
            str,
            doc="the place: a place_* site of the scene, e.g. place_a; 'start': where the part was",
            names="place",
            keywords=(START,),
        ),
        Input("approach", float, 0.10, "height of the straight-line descent (m)", minimum=0.0),
        Input("tolerance", float, 0.01, "how far from the place the part may come to rest (m)", minimum=0.0),
    )

    def run(self) -> Run:
        world, part, place = self.world, self.input("part"), self.input("place")
        self.require_part(part)
        if place != START and not world.has_site(place):
            raise SkillFailed(
                FailureReason.OBJECT_MISSING,
                f"no place '{place}' in the scene (places: {', '.join(world.places)})",
            )
        if not world.in_gripper(part):
            raise SkillFailed(FailureReason.OBJECT_MISSING, f"'{part}' is not in the gripper")
        self.measurements.update(part=part, place=place)
        self.allowed_contacts = {part}
        self.carrying = part
        tool, rot = world.tool_pose()
        body = world.part_pos(part)
        if place == START:  # back where it was: that spot is free, the part was picked from it
            spot = world.start_pos(part)
            goal_body = spot + np.array([0.0, 0.0, 0.002])
        else:
            spot = world.site_pos(place)
            goal_body = spot + np.array([0.0, 0.0, world.rest_height(part) + 0.002])
        goal_tool = goal_body + (tool - body)
        up = np.array([0.0, 0.0, self.input("approach")])
        yield from self.move_pose(goal_tool + up, rot)
        yield from self.move_line(goal_tool, rot, speed=min(self.speed, 0.3))
        self.carrying = None
        yield from self.grip(world.robot.gripper_open)
        yield from self.move_line(goal_tool + up, rot, speed=min(self.speed, 0.4))
        yield from self.wait(0.2)  # let the part settle before judging where it rests
        error = float(np.linalg.norm(world.part_pos(part)[:2] - spot[:2]))
        self.measurements["place_error_m"] = round(error, 4)
        if error > self.input("tolerance"):
            raise SkillFailed(FailureReason.MISPLACED, f"'{part}' rests {error * 100:.1f} cm from {place}")
        return Status.SUCCESS
