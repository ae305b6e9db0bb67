"""Task nodes of the Jenga tower (MRLC, paper 004): what a tree reads of the tower, and the
person's own share of the building (Sec. 3.6: Motion_robot = Motion - Motion_user).

``tower_state`` reads the scene: the blocks on the tower by slot, the next free slot, the block
in the person's hand and in the gripper, the blocks left in the pile. ``person_fetch`` is the
person taking a block from the pile into their palm and holding it out (the robot ``receive``\\ s
it); ``person_stack`` is the person putting a block on the tower themselves::

    - tower_state: {on_tower: on_tower, next_slot: slot, person_holds: in_hand, next_block: block}
    - person_fetch: {part: jenga_3}
    - receive: {holding: held}
    - person_stack: {part: jenga_4}
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, cast

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input, Node, Output

from .tower import (
    NEXT,
    PLACEMENT_PORTS,
    TOWER_PORTS,
    TowerLayout,
    in_slot,
    layout_of,
    next_free_slot,
    tower_blocks,
)
from .world import PersonShareWorld, RobotWorld, node_needs


class _TowerNode(Node):
    """A node that reads the tower of a robot world (the layout from its ports)."""

    needs_world: ClassVar[tuple[type, ...]] = (RobotWorld,)

    def setup(self, **kwargs: Any) -> None:
        for protocol in self.needs_world:
            node_needs(self, protocol)

    @property
    def world(self) -> RobotWorld:
        return cast(RobotWorld, self.context.world)

    def layout(self) -> TowerLayout | None:
        """The tower's layout, or None after failing with ``object_missing`` (no such place)."""
        try:
            return layout_of(
                self.world, self.input("tower"), self.input("layer_height"), self.input("pitch"), self.path
            )
        except LookupError as exc:
            self.fail(FailureReason.OBJECT_MISSING, str(exc))
            return None


class TowerState(_TowerNode):
    """Read the tower and the blocks from the scene; always succeeds (``blocks`` empty: every part)."""

    type_name = "tower_state"
    ports = (
        *TOWER_PORTS,
        Input("blocks", list, [], "the blocks of the game (empty: every part of the scene)", names="part"),
        Output("on_tower", "the key that receives the blocks resting on the tower, slot by slot"),
        Output("next_slot", "the key that receives the lowest free slot"),
        Output("person_holds", "the key that receives the block in the person's hand (null: none)"),
        Output("gripper_holds", "the key that receives the block in the gripper (null: none)"),
        Output("pile", "the key that receives the blocks on neither the tower nor in a hand"),
        Output("next_block", "the key that receives the first block of the pile (null: none left)"),
    )

    def update(self) -> Status:
        world = self.world
        layout = self.layout()
        if layout is None:
            return Status.FAILURE
        blocks = list(self.input("blocks")) or list(world.parts)
        unknown = [b for b in blocks if b not in world.parts]
        if unknown:
            return self.fail(
                FailureReason.OBJECT_MISSING,
                f"{self.path}: 'blocks' names {unknown}, not parts of the scene ({', '.join(world.parts)})",
            )
        on_tower = tower_blocks(world, layout, blocks)
        person = next((b for b in blocks if world.has_person and world.in_person_hand(b)), None)
        gripper = next((b for b in blocks if world.in_gripper(b)), None)
        placed = set(on_tower.values())
        pile = [b for b in blocks if b not in placed and b not in (person, gripper)]
        self.output("on_tower", list(on_tower.values()))
        self.output("next_slot", next_free_slot(on_tower))
        self.output("person_holds", person)
        self.output("gripper_holds", gripper)
        self.output("pile", pile)
        self.output("next_block", pile[0] if pile else None)
        self.feedback_message = f"{len(on_tower)} on the tower, next slot {next_free_slot(on_tower)}"
        return Status.SUCCESS


class PersonNode(_TowerNode):
    """A node that has the person's hand do something (Jenga's and the letter assembly's)."""

    needs_world = (RobotWorld, PersonShareWorld)

    @property
    def person(self) -> PersonShareWorld:
        return cast(PersonShareWorld, self.context.world)

    def initialise(self) -> None:
        self.started = self.now
        self.asked = False

    def _start(self, part: str, start: Any) -> Status | None:
        """Ask the person once (``start()``); a refusal of the world is ``object_missing``."""
        if part not in self.world.parts:
            return self.fail(
                FailureReason.OBJECT_MISSING,
                f"no part '{part}' in the scene (parts: {', '.join(self.world.parts)})",
            )
        try:
            start()
        except ValueError as exc:
            return self.fail(FailureReason.OBJECT_MISSING, str(exc))
        return None

    def _timed_out(self, what: str) -> Status | None:
        if self.now - self.started >= self.input("timeout_s") - 1e-9:
            return self.fail(
                FailureReason.TIMEOUT, f"the person did not {what} within {self.input('timeout_s'):g} s"
            )
        return None


class PersonFetch(PersonNode):
    """The person takes ``part`` from where it lies into their palm and holds it out to the robot;
    succeeds once they hold it out (they keep holding it until the robot ``receive``\\ s it)."""

    type_name = "person_fetch"
    ports = (
        Input("part", str, doc="the block the person takes", names="part"),
        Input("timeout_s", float, 30.0, "how long to wait for it (simulated s)", minimum=0.0),
    )

    def update(self) -> Status:
        part = self.input("part")
        if not self.asked:
            self.asked = True
            failed = self._start(part, lambda: self.person.person_fetch(part))
            if failed is not None:
                return failed
        if self.person.person_holding_out() == part:
            return Status.SUCCESS
        return self._timed_out(f"hold '{part}' out") or Status.RUNNING


class PersonStack(PersonNode):
    """The person puts ``part`` on the tower in the next free slot the scene shows (or ``slot``):
    from their hand if they hold it, else from where it lies. Succeeds when the hand is free and
    the block rests in the slot; fails ``misplaced`` if it does not, ``tower_knocked`` if blocks
    on the tower moved more than ``knock_tolerance``, ``object_missing``, ``timeout``."""

    type_name = "person_stack"
    ports = (
        Input("part", str, doc="the block the person puts on the tower", names="part"),
        *TOWER_PORTS,
        *PLACEMENT_PORTS,
        Input("timeout_s", float, 60.0, "how long to wait for it (simulated s)", minimum=0.0),
    )

    def update(self) -> Status:
        world, part = self.world, self.input("part")
        if not self.asked:
            self.asked = True
            layout = self.layout()
            if layout is None:
                return Status.FAILURE
            on_tower = tower_blocks(world, layout, [p for p in world.parts if p != part])
            slot = self.input("slot")
            slot = next_free_slot(on_tower) if slot == NEXT else slot
            if slot in on_tower:
                return self.fail(
                    FailureReason.MISPLACED, f"slot {slot} of the tower holds '{on_tower[slot]}'"
                )
            self.slot, self.tower = slot, layout
            self.before = {b: world.part_pos(b) for b in on_tower.values()}
            centre, yaw = layout.slot(slot)
            failed = self._start(part, lambda: self.person.person_put(part, centre, yaw))
            return failed or Status.RUNNING
        if self.person.person_busy():
            return self._timed_out(f"put '{part}' on the tower") or Status.RUNNING
        knocked = sorted(
            b
            for b, p in self.before.items()
            if np.linalg.norm(world.part_pos(b) - p) > self.input("knock_tolerance")
        )
        if knocked:
            return self.fail(
                FailureReason.TOWER_KNOCKED, f"putting '{part}' on the tower moved {', '.join(knocked)}"
            )
        if not in_slot(world, self.tower, part, self.slot, self.input("tolerance"), math.radians(10.0)):
            return self.fail(
                FailureReason.MISPLACED, f"'{part}' does not rest in slot {self.slot} of the tower"
            )
        self.output("placed_slot", self.slot)
        return Status.SUCCESS
