"""Task nodes of the letter assembly (TLPC, paper 001): what a tree reads of the person's
workspace, and what the person does with the lettered parts.

The person builds a word of lettered parts in a row in their **primary workspace** (the place
``place_primary``), left to right as they see it (from -y to +y: they stand at +x, facing the
robot); the parts lie in the **secondary workspace** (the grid they start in), each on its own
spot. ``workspace_state`` reads the row from the scene — the letters in order, the sequence the
robot's learner sees — and which letters still lie in the secondary workspace.
``person_add`` is the person putting a part into the next slot of their row (from their hand,
or taking it from where it lies); ``person_return`` is the person putting a part back on its
spot in the secondary workspace (a rejected part, or clearing the row)::

    - workspace_state: {sequence: seq, free: free, in_hand: in_hand, letter: O, part: part}
    - person_add: {letter: R}            # a free R, taken from the secondary workspace
    - person_add: {part: "{in_hand}"}    # the part the robot handed over: accepted
    - person_return: {part: "{in_hand}"} # rejected: back to its spot

A part's letter is its name without ``prefix`` and trailing digits (``block_O2`` -> ``O``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input, Output

from .jenga_nodes import PersonNode
from .world import RobotWorld

#: The direction of a part's y axis as it lies in the scene (its letter upright for the person).
UPRIGHT_YAW = math.pi / 2


def letter_of(part: str, prefix: str = "block_") -> str | None:
    """The letter of a lettered part (None: the part has no letter).

    >>> letter_of("block_O2"), letter_of("block_R"), letter_of("tray")
    ('O', 'R', None)
    """
    if not part.startswith(prefix) or len(part) == len(prefix):
        return None
    return part[len(prefix) :].rstrip("0123456789") or None


@dataclass(frozen=True)
class Row:
    """The person's row of slots, centred on ``centre`` along +y, ``pitch`` apart (m)."""

    centre: np.ndarray
    pitch: float = 0.06
    slots: int = 8

    def slot(self, n: int) -> np.ndarray:
        """The table point under slot ``n`` (0: the leftmost, for the person)."""
        if not 0 <= n < self.slots:
            raise ValueError(f"the row has slots 0 to {self.slots - 1}, not {n}")
        offset = (n - (self.slots - 1) / 2) * self.pitch
        return np.asarray(self.centre, dtype=float) + np.array([0.0, offset, 0.0])

    def contains(self, pos: np.ndarray, height: float = 0.06) -> bool:
        """``pos`` lies over the row (within half a pitch of its line and its ends, below ``height``)."""
        d = np.asarray(pos, dtype=float) - np.asarray(self.centre, dtype=float)
        half = self.pitch * self.slots / 2
        return abs(d[0]) <= self.pitch / 2 and abs(d[1]) <= half and -0.01 <= d[2] <= height

    def index(self, pos: np.ndarray) -> int:
        """The slot nearest to ``pos``."""
        offset = float(pos[1] - self.centre[1]) / self.pitch + (self.slots - 1) / 2
        return min(self.slots - 1, max(0, round(offset)))


ROW_PORTS = (
    Input(
        "workspace", str, "place_primary", "the person's primary workspace (the row's centre)", names="place"
    ),
    Input("pitch", float, 0.06, "distance of two slots of the row (m)", minimum=0.01),
    Input("slots", int, 8, "slots of the row (the longest word)", minimum=1),
    Input("prefix", str, "block_", "a part's letter is its name without this and trailing digits"),
)


def row_of(node: Any) -> Row | None:
    """The row a node's ports describe, or None after failing with ``object_missing``."""
    world: RobotWorld = node.world
    place = node.input("workspace")
    if not world.has_site(place):
        node.fail(
            FailureReason.OBJECT_MISSING,
            f"{node.path}: no place '{place}' in the scene (places: {', '.join(world.places)})",
        )
        return None
    return Row(world.site_pos(place), float(node.input("pitch")), int(node.input("slots")))


def row_parts(world: RobotWorld, row: Row) -> list[str]:
    """The parts resting in the row, left to right (for the person); held parts are not."""
    found = []
    for part in world.parts:
        if world.in_gripper(part) or (world.has_person and world.in_person_hand(part)):
            continue
        pos = world.part_pos(part)
        if row.contains(pos):
            found.append((float(pos[1]), part))
    return [part for _, part in sorted(found)]


def at_spot(world: RobotWorld, part: str, tolerance: float = 0.01) -> bool:
    """``part`` rests on its own spot of the secondary workspace (where it lay at the start)."""
    if world.in_gripper(part) or (world.has_person and world.in_person_hand(part)):
        return False
    return float(np.linalg.norm(world.part_pos(part) - world.start_pos(part))) <= tolerance


class WorkspaceState(PersonNode):
    """Read the person's workspace and the parts from the scene; fails only for a missing place
    (``letter`` given and no free part has it: ``part`` receives null)."""

    type_name = "workspace_state"
    ports = (
        *ROW_PORTS,
        Input("letter", str, "", "a letter to find a free part for (empty: none)"),
        Output("sequence", "the key that receives the letters in the row, left to right"),
        Output("parts", "the key that receives the parts in the row, left to right"),
        Output("next_slot", "the key that receives the slot after the row's last part"),
        Output("free", "the key that receives the letters with a part nobody holds outside the row"),
        Output("in_hand", "the key that receives the part in the person's hand (null: none)"),
        Output("held", "the key that receives the part in the gripper (null: none)"),
        Output("part", "the key that receives a free part with the letter 'letter' (null: none)"),
    )

    def update(self) -> Status:
        world, prefix = self.world, self.input("prefix")
        row = row_of(self)
        if row is None:
            return Status.FAILURE
        in_row = row_parts(world, row)
        in_hand = next((p for p in world.parts if world.has_person and world.in_person_hand(p)), None)
        held = next((p for p in world.parts if world.in_gripper(p)), None)
        free_parts = [p for p in world.parts if p not in in_row and p not in (in_hand, held)]
        letters = [letter_of(p, prefix) for p in in_row]
        sequence = [x for x in letters if x is not None]
        free: list[str] = []
        for p in free_parts:
            x = letter_of(p, prefix)
            if x is not None and x not in free:
                free.append(x)
        wanted = self.input("letter")
        part = next((p for p in free_parts if wanted and letter_of(p, prefix) == wanted), None)
        last = row.index(world.part_pos(in_row[-1])) if in_row else -1
        self.output("sequence", sequence)
        self.output("parts", in_row)
        self.output("next_slot", last + 1)
        self.output("free", free)
        self.output("in_hand", in_hand)
        self.output("held", held)
        self.output("part", part)
        self.feedback_message = f"row {''.join(sequence) or '(empty)'}"
        return Status.SUCCESS


class PersonAdd(PersonNode):
    """The person puts a part into the next free slot of their row: ``part`` (from their hand if
    they hold it, else from where it lies), or a free part with ``letter``. Succeeds once it
    rests there and their hand is free; fails ``object_missing`` (no such part free), ``misplaced``
    (it came to rest elsewhere), ``timeout``."""

    type_name = "person_add"
    ports = (
        *ROW_PORTS,
        Input("part", str, "", "the part they add (empty: a free part with 'letter')", names="part"),
        Input("letter", str, "", "the letter of the part they add, when no 'part' is given"),
        Input("tolerance", float, 0.01, "how far from its slot the part may come to rest (m)", minimum=0.0),
        Input("timeout_s", float, 60.0, "how long to wait for it (simulated s)", minimum=0.0),
        Output("added", "the key that receives the part they added"),
    )

    def update(self) -> Status:
        world = self.world
        if not self.asked:
            self.asked = True
            row = row_of(self)
            if row is None:
                return Status.FAILURE
            part, letter, prefix = self.input("part"), self.input("letter"), self.input("prefix")
            in_row = row_parts(world, row)
            if not part:
                part = next(
                    (
                        p
                        for p in world.parts
                        if letter_of(p, prefix) == letter
                        and p not in in_row
                        and not world.in_gripper(p)
                        and not (world.has_person and world.in_person_hand(p))
                    ),
                    "",
                )
                if not part:
                    return self.fail(
                        FailureReason.OBJECT_MISSING, f"no part with the letter {letter!r} is free"
                    )
            slot = row.index(world.part_pos(in_row[-1])) + 1 if in_row else 0
            if slot >= row.slots:
                return self.fail(FailureReason.MISPLACED, f"the row's {row.slots} slots are full")
            self.part, self.target = part, row.slot(slot) + np.array([0.0, 0.0, world.rest_height(part)])
            target = self.target
            started = self._start(part, lambda: self.person.person_put(part, target, UPRIGHT_YAW))
            return started or Status.RUNNING
        if self.person.person_busy():
            return self._timed_out(f"put '{self.part}' into their workspace") or Status.RUNNING
        if float(np.linalg.norm(world.part_pos(self.part)[:2] - self.target[:2])) > self.input("tolerance"):
            return self.fail(FailureReason.MISPLACED, f"'{self.part}' does not rest in its slot of the row")
        self.output("added", self.part)
        return Status.SUCCESS


class PersonReturn(PersonNode):
    """The person puts ``part`` back on its spot in the secondary workspace (where it lay at the
    start): a part they reject, or one of their row when they clear it. Succeeds once it rests
    there and their hand is free; fails ``misplaced``, ``object_missing``, ``timeout``."""

    type_name = "person_return"
    ports = (
        Input("part", str, doc="the part they put back", names="part"),
        Input("tolerance", float, 0.01, "how far from its spot the part may come to rest (m)", minimum=0.0),
        Input("timeout_s", float, 60.0, "how long to wait for it (simulated s)", minimum=0.0),
    )

    def update(self) -> Status:
        world, part = self.world, self.input("part")
        if not self.asked:
            self.asked = True
            if part in world.parts and at_spot(world, part, self.input("tolerance")):
                return Status.SUCCESS
            failed = self._start(
                part, lambda: self.person.person_put(part, world.start_pos(part), UPRIGHT_YAW)
            )
            return failed or Status.RUNNING
        if self.person.person_busy():
            return self._timed_out(f"put '{part}' back") or Status.RUNNING
        if not at_spot(world, part, self.input("tolerance")):
            return self.fail(FailureReason.MISPLACED, f"'{part}' does not rest on its spot")
        return Status.SUCCESS
