"""``point``: point the gripper at a target, certainly or hesitantly."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from hrc.orchestrator import Input

from .poses import ray_miss
from .skill import Run, Skill


class Point(Skill):
    """Point the tool's approach axis at a target (a site, body or part) from ``distance`` away.

    ``certain`` goes straight to the pointing pose; ``uncertain`` stops half-way, hesitates for
    ``hesitation_s`` while already aiming at the target, then commits. The gesture to the pointing
    pose takes at least ``gesture_s`` (0: as fast as ``speed`` allows; paper 003 made it last as
    long as the maintenance phase), and the pose is held still for ``hold_s`` (the maintenance
    phase). Records ``gesture_s``, how long the gesture took, and ``ray_miss_m``, how far the
    pointing ray passes from the target's centre::

        - point: {target: ball_red, gesture_s: 2.0, hold_s: 2.0}
    """

    type_name = "point"
    ports = (
        *Skill.ports,
        Input("target", str, doc="what to point at: a site, body or part name", names="frame"),
        Input("style", str, "certain", "certain or uncertain", choices=("certain", "uncertain")),
        Input("distance", float, 0.22, "distance of the tool from the target (m)", minimum=0.05),
        Input(
            "elevation_deg",
            float,
            45.0,
            "how high above the target the tool is, seen from it (degrees)",
            minimum=0.0,
        ),
        Input("hesitation_s", float, 0.8, "how long an uncertain point hesitates (s)", minimum=0.0),
        Input("hold_s", float, 0.1, "how long to hold the pointing pose still (s)", minimum=0.0),
        Input(
            "gesture_s",
            float,
            0.0,
            "the gesture to the pointing pose lasts at least this long (s; 0: as fast as speed allows)",
            minimum=0.0,
        ),
    )

    def run(self) -> Run:
        world, name = self.world, self.input("target")
        target = self.target_point(name, "to point at")
        base = world.body_pose(world.robot_base)[0]
        back = np.array([base[0] - target[0], base[1] - target[1], 0.0])
        back = back / (np.linalg.norm(back) or 1.0)
        elevation = np.radians(self.input("elevation_deg"))
        direction = back * np.cos(elevation) + np.array([0.0, 0.0, np.sin(elevation)])
        pose = target + self.input("distance") * direction
        self.measurements.update(target=name, style=self.input("style"))
        if self.input("style") == "uncertain":
            tool, _ = world.tool_pose()
            halfway = tool + 0.5 * (pose - tool)
            yield from self.move_aimed(halfway, target - halfway)
            yield from self.wait(self.input("hesitation_s"))
        gesture_from = self.now
        yield from self.move_aimed(pose, target - pose, min_duration=self.input("gesture_s"))
        self.measurements["gesture_s"] = round(self.now - gesture_from, 4)
        yield from self.wait(self.input("hold_s"))
        tool, rot = world.tool_pose()
        self.measurements["ray_miss_m"] = round(ray_miss(tool, rot[:, world.robot.approach_axis], target), 4)
        return Status.SUCCESS
