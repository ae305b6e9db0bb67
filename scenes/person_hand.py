"""The person's hand in the world: the mocap body that :class:`~hrc.scenes.person.PersonBody`
moves, the part the robot offers it, and what the hand does to parts (take, put down)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import mujoco
import numpy as np

from .lookups import Lookups, pose_matrix
from .monitor import ArmMonitor
from .person import PersonBody, PersonParams
from .physics import Physics


class PersonHand:
    """The hand of the simulated person, stepped once per control period::

    hand.offer("block_red")          # the robot presents the part
    hand.step(events)                # the hand moves; it may take the part (a weld)
    hand.pos(), hand.holds("block_red")
    """

    def __init__(
        self,
        lookups: Lookups,
        physics: Physics,
        monitor: ArmMonitor,
        params: PersonParams | None,
        period_s: float,
    ):
        self.lookups, self.physics, self.monitor, self.period_s = lookups, physics, monitor, period_s
        self.scene = lookups.scene
        self.model, self.data = lookups.model, lookups.data
        self.present = self.scene.has_person
        self.body = PersonBody(params)
        self.offering: str | None = None
        self.region = self.rest = np.zeros(3)
        self.still_since: float | None = None  # the robot's tool has been still since then
        #: What the person does with a part they take or put down: ``keeper(kind, part, events)``
        #: starts carrying it where it goes and says so (PersonTasks is it: they build with it, or
        #: set it by their side); without one, or when it returns False, a part put down is let go
        #: where the hand is.
        self.keeper: Callable[[str, str, list[dict[str, Any]]], bool] | None = None

    def reset(self) -> None:
        """The hand at rest, nothing offered (after the model's reset and kinematics)."""
        self.body.reset()
        self.offering = None
        self.still_since = None
        for eq in self.scene.person_welds.values():
            self.data.eq_active[eq] = 0
        if self.present:
            self.data.mocap_pos[self.scene.person_mocap] = self.lookups.site_pos("person_rest")
            self.region = self.lookups.site_pos("handover_region")
            self.rest = self.lookups.site_pos("person_rest")

    @property
    def params(self) -> PersonParams:
        return self.body.params

    def set_body(self, body: Mapping[str, float]) -> None:
        """Move the hand with these values (a participant profile's ``body:``) over the defaults."""
        self.body.params = PersonParams(**body)

    def pos(self) -> np.ndarray:
        """Where the palm is."""
        return self.data.xpos[self.scene.person_hand].copy()

    def mocap_pos(self) -> np.ndarray:
        return self.data.mocap_pos[self.scene.person_mocap].copy()

    def mocap_matrix(self) -> np.ndarray:
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, self.data.mocap_quat[self.scene.person_mocap])
        return mat.reshape(3, 3)

    def holds(self, part: str) -> bool:
        """The person holds the part."""
        return self.present and self.physics.in_person_hand(part)

    def offer(self, part: str | None) -> None:
        """The robot presents ``part`` (None: nothing any more). The person reaches only for a part
        that is presented, held in the gripper near the handover region and nearly still."""
        self.offering = part

    def ready(self) -> bool:
        """The person is ready to take a part (see :meth:`PersonBody.ready`)."""
        return self.present and self.body.ready(float(self.data.time), self.still_since)

    def _offered(self) -> tuple[str | None, np.ndarray | None]:
        """The part the robot holds out to the person, if it does."""
        if self.offering is None:
            return None, None
        if self.monitor.tool_speed > self.params.offer_speed:
            return None, None
        tool = self.data.site_xpos[self.scene.robot.tool_site]
        if math.dist(tool, self.region) > self.params.offer_radius:
            return None, None
        part = self.offering
        if self.physics.in_gripper(part) and not self.holds(part):
            return part, self.lookups.grasp_point(part)
        return None, None

    def step(self, events: list[dict[str, Any]]) -> None:
        """One control period of the handover behaviour (see :class:`PersonBody`)."""
        d, body = self.data, self.body
        mocap = self.scene.person_mocap
        if self.monitor.tool_speed > self.params.offer_speed:  # what the person sees of the robot
            self.still_since = None
        elif self.still_since is None:
            self.still_since = float(d.time)
        if body.state == "rest" and not body.wanting and body.holding is None and body.rest_since is None:
            if np.array_equal(d.mocap_pos[mocap], self.rest):
                return  # at rest with nothing to do: nothing moves
        part, at = self._offered()
        hand, event = body.step(
            d.time, self.period_s, d.mocap_pos[mocap].copy(), self.region, self.rest, part, at
        )
        d.mocap_pos[mocap] = hand
        if event is None:
            return
        kind, which = event
        if kind == "take":
            self.grasp(which, pose_matrix(d.xpos[self.scene.person_hand], d.xmat[self.scene.person_hand]))
        events.append({"event": "person", "action": kind, "part": which})
        kept = kind in ("take", "put_down") and self.keeper is not None and self.keeper(kind, which, events)
        if kind == "put_down" and not kept:
            self.physics.hand_puts_down(which)

    def grasp(self, part: str, T_hand: np.ndarray) -> None:
        """The part moves with the hand (at ``T_hand``) from now on, where it is now."""
        rel = np.linalg.inv(T_hand) @ self.lookups.part_matrix(part)
        self.physics.hand_grasps(part, rel)
