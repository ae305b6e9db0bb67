"""``handover``: give the held part to the person, releasing it only once they hold it."""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input, Output

from .motion import Unreachable
from .poses import rotation_about
from .skill import Run, Skill, SkillFailed

#: How far short of the person's waiting hand the part is offered (m): the person reaches the rest.
DROP_OFF_DISTANCES = {"close": 0.0, "middle": 0.10, "far": 0.20}
#: Tool speeds count as "near the person" within this distance of their hand (m).
NEAR_PERSON_M = 0.5


class Handover(Skill):
    """Hand the held part to the person.

    After ``delay_s`` (the robot's reaction time) it carries the part towards the handover
    region, stopping ``drop_off_distance`` short of the person's waiting hand (``close``,
    ``middle``, ``far``). With ``halt_m`` > 0 it first halts that far short of the offer point,
    the tool still, until the person is ready — their hand waits in the handover region and they
    have seen the robot hold still for their reaction time — and only then makes the final
    approach (the ERAO paper's "stop"; ``halt_s`` records how long it stood). It holds the part
    at the offer point until the person has taken it — the part welded to
    their palm — and only then opens and retreats. Fails with ``object_missing`` (nothing held),
    ``rejected`` (the person refuses a part other than ``requested``; the part stays in the
    gripper and ``experience`` says ``right_part: false``), ``timeout`` (nobody took it within
    ``max_wait_s``), ``grasp_lost`` or ``unreachable``.

    It records what the person experienced — ``peak_tool_speed`` near them (m/s), ``halt_s``,
    ``release_distance_m`` (their palm to the part at release), ``reach_m`` (how far they had to
    reach, from where their hand waited to under the part), ``waited_s`` (from when they
    expected a part until they had it) and ``right_part`` — in the report's ``skills`` list,
    the event log, and the ``experience`` output (which has the ``delay_s`` it ran with too).
    """

    type_name = "handover"
    ports = (
        *Skill.ports,
        Input("part", str, doc="the held part to hand over", names="part"),
        Input(
            "drop_off_distance",
            str,
            "close",
            "how far from the person's hand the part is offered",
            choices=tuple(DROP_OFF_DISTANCES),
        ),
        Input("delay_s", float, 0.0, "reaction time before the robot moves (s)", minimum=0.0),
        Input(
            "requested",
            str,
            "",
            "the part the person asked for (empty: the part given)",
            names="part",
            keywords=("",),
        ),
        Input(
            "halt_m",
            float,
            0.0,
            "halt this far short of the offer point until the person is ready, then approach (m; 0: no halt)",
            minimum=0.0,
        ),
        Input("max_wait_s", float, 15.0, "how long to hold the part out before giving up (s)", minimum=0.0),
        Output("experience", "the key that receives the measurements (a mapping)"),
    )

    def run(self) -> Run:
        world, part = self.world, self.input("part")
        self.require_part(part)
        if not world.has_person:
            raise SkillFailed(FailureReason.OBJECT_MISSING, "the scene has no person to hand over to")
        if not world.in_gripper(part):
            raise SkillFailed(FailureReason.OBJECT_MISSING, f"'{part}' is not in the gripper")
        requested = self.input("requested") or part
        drop_off = self.input("drop_off_distance")
        self.measurements.update(part=part, requested=requested, drop_off_distance=drop_off, speed=self.speed)
        self.allowed_contacts = {part}
        self.carrying = part
        self.peak = 0.0
        world.person_expect(requested)
        yield from self.wait(self.input("delay_s"))
        tool, rot = world.tool_pose()
        grasp_to_tool = tool - world.grasp_point(part)
        region = world.site_pos("handover_region")
        toward_robot = np.array([-region[0], -region[1], 0.0])
        toward_robot /= np.linalg.norm(toward_robot)
        offer = region + np.array([0.0, 0.0, world.person_palm_below()])
        offer = offer + DROP_OFF_DISTANCES[drop_off] * toward_robot
        halt_m = self.input("halt_m")
        first = offer + halt_m * toward_robot  # where the robot halts (the offer point: no halt)
        try:
            yield from self.move_pose(first + grasp_to_tool, rot)
        except Unreachable:  # the gripper is symmetric: offer it turned half a turn about its axis
            axis = rot[:, world.robot.approach_axis]
            rot = rotation_about(axis, np.pi) @ rot
            yield from self.move_pose(first + grasp_to_tool, rot)
        self.measurements["halt_s"] = 0.0
        if halt_m > 0:  # "stop": stand still near the person until they are ready
            halted_at = self.now
            self.measurements["halt_at_s"] = round(halted_at, 6)
            while not world.person_ready():
                if self.now - halted_at >= self.input("max_wait_s") - 1e-9:
                    raise SkillFailed(
                        FailureReason.TIMEOUT,
                        f"the person was not ready for '{part}' within {self.input('max_wait_s'):g} s",
                    )
                yield
            self.measurements["halt_s"] = round(self.now - halted_at, 6)
            self.context.emit(
                {
                    "event": "handover",
                    "action": "halt",
                    "path": self.path,
                    "part": part,
                    "t_start": round(halted_at, 6),
                    "duration_s": self.measurements["halt_s"],
                }
            )
            yield from self.move_line(offer + grasp_to_tool, rot)  # the final approach
        waited_from, lost_since = self.now, None
        # how far the person has to reach: from where their hand waits to under the part
        under_part = world.grasp_point(part) - np.array([0.0, 0.0, world.person_palm_below()])
        self.measurements["reach_m"] = round(float(np.linalg.norm(under_part - region)), 4)
        world.offer(part)
        while not world.in_person_hand(part):
            if world.person_rejected() == part:  # the person refuses a part they did not ask for
                self.measurements.update(right_part=False, waited_s=round(self.now - self.started, 4))
                self.output(
                    "experience",
                    {
                        "peak_tool_speed": round(self.peak, 4),
                        "release_distance_m": None,
                        "reach_m": self.measurements["reach_m"],
                        "waited_s": self.measurements["waited_s"],
                        "right_part": False,
                        "drop_off_distance": drop_off,
                        "speed": self.speed,
                        "halt_s": self.measurements["halt_s"],
                        "delay_s": float(self.input("delay_s")),
                    },
                )
                raise SkillFailed(
                    FailureReason.REJECTED, f"the person refused '{part}': they asked for '{requested}'"
                )
            if self.now - waited_from >= self.input("max_wait_s") - 1e-9:
                raise SkillFailed(
                    FailureReason.TIMEOUT, f"nobody took '{part}' within {self.input('max_wait_s'):g} s"
                )
            if world.in_gripper(part):
                lost_since = None
            else:  # contacts flicker now and then: lost means gone for 0.1 s, as while moving
                lost_since = self.now if lost_since is None else lost_since
                if self.now - lost_since >= 0.1 - 1e-9:
                    raise SkillFailed(FailureReason.GRASP_LOST, f"'{part}' fell before the person took it")
            yield
        world.offer(None)
        palm = world.body_pose("person_hand")[0]
        self.measurements["release_distance_m"] = round(
            float(np.linalg.norm(world.grasp_point(part) - palm)), 4
        )
        self.carrying = None
        yield from self.grip(world.robot.gripper_open)
        # judged at the release: during a slow retreat the person may already have put it down
        if not world.in_person_hand(part):
            raise SkillFailed(
                FailureReason.GRASP_LOST, f"the person does not hold '{part}' after the release"
            )
        tool, rot = world.tool_pose()
        yield from self.move_line(tool + 0.15 * toward_robot + np.array([0.0, 0.0, 0.05]), rot)
        self.measurements.update(
            peak_tool_speed=round(self.peak, 4),
            waited_s=round(waited, 4) if (waited := world.person_waited_s()) is not None else None,
            right_part=part == requested,
        )
        self.output(
            "experience",
            {
                k: self.measurements[k]
                for k in (
                    "peak_tool_speed",
                    "release_distance_m",
                    "reach_m",
                    "waited_s",
                    "right_part",
                    "drop_off_distance",
                    "speed",
                    "halt_s",
                )
            }
            | {"delay_s": float(self.input("delay_s"))},
        )
        return Status.SUCCESS

    def terminate(self, new_status) -> None:
        self.world.offer(None)
        if new_status.name != "SUCCESS" and self.reason != FailureReason.REJECTED and self.world.has_person:
            self.world.person_relax()  # nothing is coming: the person stops waiting for it
        super().terminate(new_status)

    def on_tick(self) -> None:
        world = self.world
        if world.tool_speed > self.peak:
            if math.dist(world.tool_pose()[0], world.person_hand_pos()) <= NEAR_PERSON_M:
                self.peak = world.tool_speed
