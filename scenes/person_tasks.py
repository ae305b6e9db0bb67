"""Scripted tasks of the person's hand, run on the world's clock: a step only the person does (the
heavy base into the box), their share of the Jenga tower (:mod:`~hrc.scenes.person_blocks`), and
what they do with a part they are handed — build with it, or set it down by their side
(:mod:`~hrc.scenes.person_build`)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .person_blocks import HandTask, PersonShare
from .person_build import BuildPlan
from .person_hand import PersonHand


class PersonTasks:
    """The person's scripted task now, if any::

    tasks.pick_place("base", "place_box")   # starts it
    tasks.step(events)                      # every control period while tasks.busy()

    It also keeps what the hand is handed (it is the hand's ``keeper``): in a scene where the
    person builds (``build_<part>`` sites), a part they take goes to its slot at once, or by
    their side until its slot is ready; elsewhere a part they put down after holding it goes by
    their side.
    """

    def __init__(self, hand: PersonHand):
        self.hand = hand
        self.lookups, self.scene = hand.lookups, hand.scene
        self.task: HandTask | None = None
        self.share = PersonShare(hand)  # the person's share of the Jenga tower
        self.plan = BuildPlan(hand.scene, hand.lookups)
        self.waiting: list[str] = []  # parts set aside until their slot is ready, in order
        hand.keeper = self.keep

    def reset(self) -> None:
        self.task = None
        self.waiting = []
        self.share.taking = self.share.robot_moved_at = None

    def busy(self) -> bool:
        """The person's hand is doing a task (placing, fetching, building with a part)."""
        return self.task is not None

    def pick_place(self, part: str, place: str, events: list[dict[str, Any]]) -> None:
        """Start the hand putting ``part`` onto ``place`` (e.g. the heavy base into the box).

        A scripted motion of the hand on the world's clock (:meth:`PersonShare.put`): it turns
        palm down above the part, comes down onto its top, takes it (the weld
        ``person_grasp_<part>`` as in a handover; kinematic physics: the part moves with the
        hand), lifts and carries it above the place, lowers it until its bottom is 2 mm above the
        place, lets go (it settles on the place, as the robot's ``place`` sets parts down) and
        goes back to rest, at the person's reach speed (``PersonParams``); the part keeps its
        yaw. :meth:`busy` is True until the hand is back at rest; while the task runs, the
        handover behaviour waits. Raises ``ValueError`` if the part or place is unknown, the part
        is held, or the hand is busy.
        """
        hand, lookups, scene = self.hand, self.lookups, self.scene
        scene.require_part(part)
        if not scene.has_person:
            raise ValueError(f"{scene.path.name} has no person")
        if not lookups.has_site(place):
            raise ValueError(f"no place '{place}' in the scene (places: {', '.join(scene.places)})")
        body = hand.body
        if self.task is not None or body.state != "rest" or body.holding is not None:
            raise ValueError(f"the person's hand is busy; cannot pick and place '{part}' now")
        if hand.physics.in_gripper(part) or hand.holds(part):
            raise ValueError(f"'{part}' is held; the person takes only a part that lies somewhere")
        y_axis = lookups.part_matrix(part)[:3, 1]
        self.task = self.share.put(
            part, lookups.site_pos(place), math.atan2(y_axis[1], y_axis[0]), None, surface=True, place=place
        )
        events.append({"event": "person", "action": "pick_place", "part": part, "place": place})

    def step(self, events: list[dict[str, Any]]) -> None:
        task = self.task
        assert task is not None
        self.task = self.share.step(task, events)
        if self.task is None and task.purpose == "build":
            self._build_waiting(events)

    # -- what the person does with a part they are handed (the hand's keeper) ----------------------
    def keep(self, kind: str, part: str, events: list[dict[str, Any]]) -> bool:
        """The hand took ``part`` (``kind`` "take") or puts it down ("put_down"): start carrying it
        where it goes; False if the hand just lets go of it there (the hand's old behaviour)."""
        plan = self.plan
        if kind == "take" and plan.slot(part) is not None:
            self._set_down(part, events, wait_for_robot=True)
            return True
        if kind == "put_down":
            self._set_down(part, events, wait_for_robot=False)
            return True
        return False

    def _set_down(self, part: str, events: list[dict[str, Any]], wait_for_robot: bool) -> None:
        """Carry the held part to its slot if it is ready, else by the person's side."""
        plan, hand = self.plan, self.hand
        slot = plan.slot(part)
        if slot is not None and plan.ready(part):
            pos, yaw = slot
            self.task = self.share.keep(part, pos, yaw, purpose="build", wait_for_robot=wait_for_robot)
            events.append({"event": "person", "action": "build", "part": part, "at": _rounded(pos)})
            return
        spot = plan.side_spot(part, hand.rest)
        if slot is not None:
            self.waiting.append(part)
        self.task = self.share.keep(
            part, spot, math.pi / 2, surface=True, purpose="aside", wait_for_robot=wait_for_robot
        )
        events.append({"event": "person", "action": "set_aside", "part": part, "at": _rounded(spot)})

    def _build_waiting(self, events: list[dict[str, Any]]) -> None:
        """After a part went into the assembly: move the first waiting part whose slot is now ready."""
        plan = self.plan
        for part in self.waiting:
            slot = plan.slot(part)
            if slot is None or not plan.ready(part) or self.hand.holds(part):
                continue
            self.waiting.remove(part)
            self.task = self.share.put(part, slot[0], slot[1], None, purpose="build")
            events.append({"event": "person", "action": "build", "part": part, "at": _rounded(slot[0])})
            return

    # -- the person's share of the Jenga tower (MRLC; scenes/person_blocks.py) -------------------
    def fetch(self, part: str, events: list[dict[str, Any]]) -> None:
        """Start the hand taking ``part`` and holding it out (:meth:`PersonShare.fetch`)."""
        self.task = self.share.fetch(part, busy=self.task is not None)
        events.append({"event": "person", "action": "fetch", "part": part})

    def put(self, part: str, pos: np.ndarray, yaw: float, events: list[dict[str, Any]]) -> None:
        """Start the hand setting ``part`` down at ``pos``, turned to ``yaw`` (:meth:`PersonShare.put`)."""
        self.task = self.share.put(part, np.asarray(pos, dtype=float), yaw, self.task)
        events.append({"event": "person", "action": "put", "part": part, "at": _rounded(pos)})

    def holding_out(self) -> str | None:
        """The part the hand holds out to the robot now (:meth:`fetch`), if any."""
        task = self.task
        return task.part if isinstance(task, HandTask) and task.holding_out else None

    def expect_taker(self, part: str | None) -> None:
        """The robot comes to take ``part`` from the hand (None: no more): the hand holds it out
        even while the robot moves (:meth:`PersonShare.step`)."""
        self.share.taking = part

    def let_go(self, part: str) -> None:
        """The person lets go of the part they hold out (the robot has it); ValueError if they
        hold out no such part."""
        task = self.task
        if not isinstance(task, HandTask) or not task.holding_out or task.part != part:
            raise ValueError(f"the person does not hold out '{part}'")
        task.release()


def _rounded(pos: np.ndarray) -> list[float]:
    return [round(float(v), 4) for v in pos]
