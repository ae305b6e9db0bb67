"""Expressive behaviour of a learning robot (paper 003, Sec. III-F): its face, the thoughtful
mid-air movement of an uncertain action, and what an observer sees the robot do.

``face`` shows one of the face's expressions (Table I's five, doubt and neutral) and lets it go
back to neutral after ``hold_s``; ``hesitate`` is Fig. 3(2), the hand moving in mid-air in front
of the chosen ball before the final gaze and the pointing; ``robot_cues`` runs its child (the
action) and writes, every tick, what a person watching the robot can tell from it: the ball the
head looks at, the ball the arm points at, the ball the hand hovers in front of::

    - robot_cues:
        targets: [ball_red, ball_green, ball_blue]
        gaze: seen_gaze
        pointing: seen_pointing
        hand: seen_hand
        child:
          sequence:
            - face: {expression: doubt}
            - hesitate: {target: ball_red}
            - face: {expression: neutral}
            - gaze: {target: ball_red, hold_s: 2.0}
            - point: {target: ball_red, hold_s: 2.0}
    - face: {expression: happy, hold_s: 3.0}
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np
import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Context, Input, Node, NodeType, Output, TreeNode
from hrc.orchestrator.registry import BuildArgs

from .gaze import gaze_error_deg
from .poses import ray_miss
from .skill import Run, Skill, target_point
from .world import FACE_EXPRESSIONS, FaceWorld, RobotWorld, node_needs


class Face(Node):
    """Show a facial expression on the robot's head; back to neutral after ``hold_s`` (0: it stays).

    Always succeeds at once (the face changes while the tree goes on). Every change is a ``face``
    event of the log with its time: this node's, and the world's return to neutral
    (``because: held``).
    """

    type_name = "face"
    ports = (
        Input("expression", str, doc="one of " + ", ".join(FACE_EXPRESSIONS), choices=FACE_EXPRESSIONS),
        Input("hold_s", float, 0.0, "seconds until the face goes back to neutral (0: it stays)", minimum=0.0),
    )

    needs_world = (FaceWorld,)

    def setup(self, **kwargs: Any) -> None:
        node_needs(self, FaceWorld)

    def update(self) -> Status:
        world = cast(FaceWorld, self.context.world)
        expression, hold = self.input("expression"), self.input("hold_s")
        if expression not in FACE_EXPRESSIONS:  # a {key} that held something else
            return self.fail(
                FailureReason.FAILED,
                f"no facial expression {expression!r}; expected one of {', '.join(FACE_EXPRESSIONS)}",
            )
        if not world.has_face:
            return self.fail(FailureReason.OBJECT_MISSING, "the scene's robot has no face")
        world.show_face(expression, hold if hold > 0 else None)
        self.context.emit({"event": "face", "expression": expression, "hold_s": hold or None})
        self.feedback_message = f"face {expression}" + (f" for {hold:g} s" if hold > 0 else "")
        return Status.SUCCESS


class Hesitate(Skill):
    """The thoughtful mid-air movement of an uncertain action (Fig. 3(2)): the hand rises in
    front of ``target``, ``height`` above the table and ``standoff`` short of it along x (the
    robot faces +x), and
    sways there (``sway`` m to either side) until ``duration_s`` have passed since it started.

    It does not point: the tool looks forward and down (``droop``), over the target. Records
    ``hover_y_m`` (where across the table the hand hovered).
    """

    type_name = "hesitate"
    ports = (
        *Skill.ports,
        Input("target", str, doc="the part or site the robot hesitates over", names="frame"),
        Input("duration_s", float, 6.0, "how long the hesitation lasts from its start (s)", minimum=0.0),
        Input("height", float, 0.30, "height of the hand above the table (m)", minimum=0.05),
        Input(
            "standoff", float, 0.10, "how far short of the target the hand stays (m, along x)", minimum=0.0
        ),
        Input("sway", float, 0.03, "how far the hand sways to either side (m)", minimum=0.0),
        Input(
            "droop", float, 0.8, "how far the tool looks down: its slope below the horizontal", minimum=0.0
        ),
    )

    def run(self) -> Run:
        world, name = self.world, self.input("target")
        target = self.target_point(name, "to hesitate over")
        base = world.body_pose(world.robot_base)[0]
        towards = np.array([target[0] - base[0], target[1] - base[1], 0.0])
        towards /= np.linalg.norm(towards) or 1.0
        hover = np.array([target[0] - self.input("standoff"), target[1], self.input("height")])
        aim = np.array([towards[0], towards[1], -self.input("droop")])
        side = np.array([-towards[1], towards[0], 0.0]) * self.input("sway")
        self.measurements.update(target=name, hover_y_m=round(float(hover[1]), 4))
        deadline = self.started + self.input("duration_s")
        for pos in (hover, hover + side, hover - side, hover):
            yield from self.move_aimed(pos, aim)
            if self.now >= deadline:
                break
        yield from self.wait(max(0.0, deadline - self.now))
        return Status.SUCCESS


#: Slower than this (m/s), the tool is seen to have arrived: at the end of a pointing gesture, or
#: hovering; faster, it is on its way and shows nothing.
SETTLED_M_S = 0.08


def seen_cues(
    world: RobotWorld, targets: list[str], gaze_deg: float, pointing_m: float, hand_m: float
) -> dict[str, str | None]:
    """What a person watching the robot can tell now, of ``targets``: the one the head's gaze
    axis is within ``gaze_deg`` of; the one the tool's approach ray passes within ``pointing_m``
    of, from at most 0.4 m away; the one the tool hovers in front of, its centre within ``hand_m``
    horizontally, the tool at least 0.2 m above the table (each None when there is none). The
    pointing and the hovering show only once the tool has slowed below :data:`SETTLED_M_S`: on
    its way the arm passes over and aims across other targets."""
    centres = {t: target_point(world, t) for t in targets}
    gaze = pointing = hand = None
    if world.has_head:
        angles = {t: gaze_error_deg(world, c) for t, c in centres.items()}
        best = min(angles, key=lambda t: angles[t])
        gaze = best if angles[best] <= gaze_deg else None
    tool, rot = world.tool_pose()
    if world.tool_speed > SETTLED_M_S:
        return {"gaze": gaze, "pointing": None, "hand": None}
    ray = rot[:, world.robot.approach_axis]
    misses = {t: ray_miss(tool, ray, c) for t, c in centres.items() if np.linalg.norm(c - tool) <= 0.4}
    if misses:
        best = min(misses, key=lambda t: misses[t])
        pointing = best if misses[best] <= pointing_m else None
    flat = {t: float(np.hypot(*(c - tool)[:2])) for t, c in centres.items()}
    best = min(flat, key=lambda t: flat[t])
    hand = best if flat[best] <= hand_m and tool[2] >= 0.2 else None
    return {"gaze": gaze, "pointing": pointing, "hand": hand}


class RobotCues(TreeNode, py_trees.decorators.Decorator):
    """Run the child; after each of its ticks write what an observer sees of ``targets``."""

    def __init__(self, name: str, child: TreeNode, context: Context, args: BuildArgs):
        super().__init__(name=name, child=child)
        self.context = context
        self.targets = list(args.literal("targets"))
        self.gaze_deg, self.pointing_m, self.hand_m = (
            float(args.literal(k)) for k in ("gaze_deg", "pointing_m", "hand_m")
        )
        self.out = {k: args.keys[k] for k in ("gaze", "pointing", "hand")}

    def setup(self, **kwargs: Any) -> None:
        node_needs(self)

    def _write(self) -> None:
        world = cast(RobotWorld, self.context.world)
        cues = seen_cues(world, self.targets, self.gaze_deg, self.pointing_m, self.hand_m)
        for name, key in self.out.items():
            if key is not None:
                self.context.blackboard.data[key] = cues[name]

    def initialise(self) -> None:
        self._write()

    def update(self) -> Status:
        self._write()
        return self.decorated.status


def _robot_cues(args: BuildArgs) -> TreeNode:
    return RobotCues(args.name, args.children[0], args.context, args)


#: The ``robot_cues`` decorator (registered through the ``hrc_orchestrator.nodes`` entry points).
ROBOT_CUES = NodeType(
    "robot_cues",
    "decorator",
    (
        Input("targets", list, doc="the parts or sites an observer tells apart", names="frame", static=True),
        Input(
            "gaze_deg",
            float,
            5.0,
            "how close the head's gaze must be to a target (deg)",
            minimum=0.1,
            static=True,
        ),
        Input(
            "pointing_m",
            float,
            0.03,
            "how close the pointing ray must pass a target (m)",
            minimum=0.001,
            static=True,
        ),
        Input(
            "hand_m",
            float,
            0.12,
            "how close above a target the hand must hover (m)",
            minimum=0.001,
            static=True,
        ),
        Output("gaze", "the key that receives the target the head looks at (null: none)"),
        Output("pointing", "the key that receives the target the arm points at (null: none)"),
        Output("hand", "the key that receives the target the hand hovers in front of (null: none)"),
    ),
    "Run the child; write each tick which target the head looks at, the arm points at, the hand hovers over.",
    _robot_cues,
    needs_world=(RobotWorld,),
)
