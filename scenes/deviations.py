"""Deviations injected into the world itself (the eIRL paper's), so that the skills find the
failures with their own checks: a part moved (e.g. out of reach), a part taken away, a grasp
that slips. ``MujocoWorld.reset`` undoes all of them."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from hrc.errors import SceneError

from .contacts import Contacts
from .lookups import Lookups
from .physics import Physics
from .slips import Slips

STORAGE_X, STORAGE_Y0, STORAGE_DY = 1.75, -0.45, 0.15  # where taken parts lie on the floor (m)


class Deviations:
    """Injects deviations; each adds a ``deviation`` event to ``events``::

        deviations.displace("heater", "place_out_of_reach")
        deviations.take_away("ring")
        deviations.make_slip("tray")

    ``held(part)`` says whether the robot or the person holds a part (only a part that lies
    somewhere can be moved); ``busy_with(part)`` whether the person's hand is placing it.
    """

    def __init__(
        self,
        lookups: Lookups,
        physics: Physics,
        slips: Slips,
        contacts: Contacts,
        held: Callable[[str], bool],
        busy_with: Callable[[str], bool],
    ):
        self.lookups, self.physics, self.slips, self.contacts = lookups, physics, slips, contacts
        self.scene = lookups.scene
        self.held, self.busy_with = held, busy_with

    def displace(self, part: str, place: str, events: list[dict[str, Any]]) -> None:
        """Move a resting part at once onto a place (e.g. ``place_out_of_reach``), at rest.

        The part keeps its orientation; its origin goes to the place's height plus its rest
        height, so that it rests on the place as it rested on the table at the start. If another
        part already lies there (two parts moved out of reach), it goes beside it instead, along
        y, where its footprint keeps 1 cm from every other part. Adds a ``deviation`` event of
        kind ``out_of_reach`` (to ``place_out_of_reach``) or ``displaced``. Raises ``ValueError``
        for an unknown part or place, or a part that someone holds.
        """
        self._require_loose(part)
        lookups = self.lookups
        if not lookups.has_site(place):
            raise ValueError(f"no place '{place}' in the scene (places: {', '.join(self.scene.places)})")
        to = self._free_spot(part, lookups.site_pos(place) + np.array([0.0, 0.0, lookups.rest_height(part)]))
        self._teleport(part, to)
        kind = "out_of_reach" if place == "place_out_of_reach" else "displaced"
        events.append({"event": "deviation", "kind": kind, "part": part, "place": place})

    def take_away(self, part: str, events: list[dict[str, Any]]) -> None:
        """The part leaves the workspace: someone takes it away (a resting part only).

        It is put down on the floor behind the person (x = 1.75 m, each part at its own y, so
        that taken parts do not touch), where it rests under gravity like any part: nothing
        needs to hold it, and ``part_present`` is False for it. Adds a ``deviation`` event of
        kind ``taken``. Raises ``ValueError`` for an unknown part or a part that someone holds.
        """
        self._require_loose(part)
        m = self.scene.model
        floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        if floor < 0:
            raise SceneError(
                f"{self.scene.path.name}: take_away puts parts on the geom 'floor', which is missing"
            )
        y = STORAGE_Y0 + STORAGE_DY * self.scene.parts.index(part)
        floor_z = m.geom_pos[floor][2] + self.lookups.rest_height(part)
        self._teleport(part, np.array([STORAGE_X, y, floor_z]))
        events.append({"event": "deviation", "kind": "taken", "part": part})

    def make_slip(self, part: str, events: list[dict[str, Any]]) -> None:
        """The next grasp of the part slips (once); a later grasp holds again.

        Dynamic physics: when the fingers next close on the part (the tool within 2.5 cm of its
        grasp point), the finger pads get a near-zero friction (their contact priority is above
        the part's, so theirs is the friction of a pad-part contact; the part keeps its grip on
        the table); the fingers squeeze it but cannot hold it up, so ``pick`` finds
        ``grasp_missed`` or ``grasp_lost`` itself. The pads' friction is restored when the
        gripper is next commanded open. Kinematic physics: the next
        attach of the part is refused, so the fingers close on nothing (``grasp_missed``). Adds a
        ``deviation`` event of kind ``slip``.
        """
        self.scene.require_part(part)
        tool = self.scene.data.site_xpos[self.scene.robot.tool_site]
        self.slips.arm(part, tool, self.lookups.grasp_point)
        events.append({"event": "deviation", "kind": "slip", "part": part})

    def _require_loose(self, part: str) -> None:
        self.scene.require_part(part)
        if self.held(part):
            raise ValueError(f"'{part}' is held; only a part that lies somewhere can be moved")
        if self.busy_with(part):
            raise ValueError(f"the person is placing '{part}'")

    def _free_spot(self, part: str, pos: np.ndarray, clearance: float = 0.01) -> np.ndarray:
        """``pos`` for the part's origin, or the nearest spot beside it along y (±1, ±2, ... part
        widths) where the part's footprint keeps ``clearance`` from every other part's."""
        lookups = self.lookups
        lo, hi = lookups.part_box(part)
        origin = lookups.part_pos(part)
        lo, hi = lo - origin, hi - origin  # the footprint about the origin, orientation kept
        others = [lookups.part_box(p) for p in self.scene.parts if p != part]
        step = float(hi[1] - lo[1]) + 2 * clearance
        for k in range(13):
            candidate = pos + np.array([0.0, step * ((k + 1) // 2) * (1 if k % 2 else -1), 0.0])
            a_lo, a_hi = candidate + lo - clearance, candidate + hi + clearance
            if not any(np.all(a_lo[:2] < o_hi[:2]) and np.all(o_lo[:2] < a_hi[:2]) for o_lo, o_hi in others):
                return candidate
        return pos

    def _teleport(self, part: str, pos: np.ndarray) -> None:
        """Put a part's origin at ``pos``, keeping its orientation, at rest."""
        d, scene = self.scene.data, self.scene
        adr, dof = scene.part_qpos[part], scene.part_dofs[part]
        d.qpos[adr : adr + 3] = pos
        d.qvel[dof : dof + 6] = 0.0
        self.physics.settle()
        self.contacts.forget()
