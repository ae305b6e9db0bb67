"""Where the person puts what they are handed: the assembly they build, or the table by their side.

A scene says where the person builds with sites ``build_<part>``: each is the pose of the part's
body in the finished assembly (the birdhouse of ``birdhouse.xml``, built board by board beside
the person). A part whose slot is *ready* — everything its slot rests on is in place — is set
there as soon as the person has it; a part whose slot is not ready yet, and a part in a scene
with nowhere to build, is set down on the table by their side, on the first free spot of a row
beside their hand's rest (:meth:`BuildPlan.side_spot`), and a waiting part is moved into its
slot as soon as that slot is ready. What a slot rests on follows from the geometry: the slots
whose top is its bottom, their footprints overlapping::

    plan = BuildPlan(scene, lookups)
    plan.slot("roof_left")            # (origin, yaw) in the assembly, or None
    plan.ready("roof_left")           # every slot under it holds its part
    plan.side_spot("perch", rest)     # a free spot on the table by the person's side
    plan.built()                      # the parts resting in their slots
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .lookups import Lookups
from .person_blocks import part_corners
from .scene_model import SceneModel

#: The prefix of a site that is a part's pose in the person's assembly.
BUILD_PREFIX = "build_"
#: A part rests in its slot when its origin is this close to the slot's (m).
IN_SLOT_M = 0.01
#: One slot rests on another when its bottom is within this of the other's top (m).
TOUCH_M = 0.003
#: The spots by the person's side: from their hand's rest, this far to their right (+y, m), one
#: every ``SIDE_PITCH``, in two rows (``SIDE_ROWS``: offsets along x from the rest).
SIDE_FIRST, SIDE_PITCH, SIDE_COUNT, SIDE_ROWS = 0.12, 0.1, 3, (0.0, -0.15)
#: A spot is free when no part's origin is nearer than this (m).
SIDE_FREE_M = 0.075


class BuildPlan:
    """The scene's ``build_<part>`` slots and the spots by the person's side (see the module
    docstring)."""

    def __init__(self, scene: SceneModel, lookups: Lookups):
        self.scene, self.lookups = scene, lookups
        m = scene.model
        self.slots: dict[str, tuple[np.ndarray, float]] = {}
        boxes: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for i in range(m.nsite):
            name = m.site(i).name
            part = name[len(BUILD_PREFIX) :]
            if not name.startswith(BUILD_PREFIX) or part not in scene.part_bodies:
                continue
            pos, flat = m.site_pos[i].copy(), np.zeros(9)
            mujoco.mju_quat2Mat(flat, m.site_quat[i])
            rot = flat.reshape(3, 3)
            self.slots[part] = (pos, math.atan2(rot[1, 1], rot[0, 1]))  # its y axis: the grasp axis
            corners = part_corners(scene, part) @ rot.T + pos
            boxes[part] = (corners.min(axis=0), corners.max(axis=0))
        #: What each slot rests on: the slots whose top is its bottom, the footprints overlapping.
        self.supports: dict[str, list[str]] = {
            part: [
                other
                for other, (olo, ohi) in boxes.items()
                if other != part
                and abs(ohi[2] - lo[2]) <= TOUCH_M
                and bool(np.all(olo[:2] < hi[:2]) and np.all(lo[:2] < ohi[:2]))
            ]
            for part, (lo, hi) in boxes.items()
        }

    @property
    def present(self) -> bool:
        """The scene says where the person builds."""
        return bool(self.slots)

    def slot(self, part: str) -> tuple[np.ndarray, float] | None:
        """Where ``part``'s origin goes in the assembly and the yaw of its y axis, or None."""
        return self.slots.get(part)

    def in_slot(self, part: str) -> bool:
        """The part rests in its slot (its origin within :data:`IN_SLOT_M`)."""
        slot = self.slots.get(part)
        return slot is not None and float(np.linalg.norm(self.lookups.part_pos(part) - slot[0])) <= IN_SLOT_M

    def ready(self, part: str) -> bool:
        """Every slot that ``part``'s slot rests on holds its part."""
        return all(self.in_slot(other) for other in self.supports.get(part, []))

    def built(self) -> list[str]:
        """The parts that rest in their slots."""
        return [p for p in self.slots if self.in_slot(p)]

    def side_spot(self, part: str, rest: np.ndarray) -> np.ndarray:
        """The first free spot on the table by the person's side (x, y and the table's height);
        the last one when none is free."""
        top = self.lookups.table_bounds()
        z = top[2] if top is not None else 0.0
        others = [self.lookups.part_pos(p)[:2] for p in self.scene.parts if p != part]
        spot = np.zeros(3)
        for row in SIDE_ROWS:
            for k in range(SIDE_COUNT):
                spot = np.array([rest[0] + row, rest[1] + SIDE_FIRST + k * SIDE_PITCH, z])
                if all(float(np.linalg.norm(spot[:2] - o)) >= SIDE_FREE_M for o in others):
                    return spot
        return spot
