"""The simulated person's body: a hand that comes to take parts, and takes them physically.

The hand is a mocap body (``person_hand``) that the world moves every control period. It rests
at ``person_rest``; when the person expects a part it comes to ``handover_region``; when the
robot holds a part out to it — the part in the gripper, near the region, the tool nearly still
— it reaches for the part and, once the palm is within ``grasp_distance`` of the part's grasp
site, takes it: the world welds the part to the palm (a MuJoCo equality constraint, so the part
is carried by constraint forces, not teleported). Then the hand goes back to rest with the part.

The scripted motions of the same hand — a step only the person does, such as the eIRL box
assembly's base, their share of the Jenga tower, building with what they are handed — are
hand tasks (:class:`~hrc.scenes.person_blocks.HandTask`, :mod:`hrc.scenes.person_tasks`). Their arm
follows the hand (:mod:`hrc.scenes.person_arm`).

>>> body = PersonBody(PersonParams(reach_speed=0.4))
>>> body.state
'rest'
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PersonParams:
    """How the simulated person's hand moves."""

    reach_speed: float = 0.35  # m/s, hand speed when coming to the region or reaching for a part
    retract_speed: float = 0.30  # m/s, back to rest with the part
    reaction_time_s: float = 0.3  # from "the part is offered" to starting the reach
    grasp_distance: float = 0.02  # m, palm to grasp site when the part is taken
    offer_radius: float = 0.25  # m, the tool this close to the handover region counts as offering
    offer_speed: float = 0.05  # m/s, the tool slower than this counts as holding the part out
    hold_time_s: float = 1.0  # how long the person holds a part at rest before putting it down
    palm_below: float = 0.04  # m, the palm (its centre) comes this far under the part's grasp point


class PersonBody:
    """The state machine of the hand: rest → expecting → reaching → holding → rest.

    ``step`` returns the hand's new position and an event for the world to carry out:
    ``("take", part)`` (weld the part to the palm; where the person builds, they carry it to
    the assembly at once), ``("put_down", part)`` (they put it on the table by their side, and
    the hand is free for the next part) or ``("reject", part)`` (it is not the part they asked
    for: they do not take it).
    """

    def __init__(self, params: PersonParams | None = None):
        self.params = params or PersonParams()
        #: ``accepts(part, requested)``: whether they take an offered part (a participant's rule,
        #: kept across episodes); None: only the part they asked for.
        self.accepts: Callable[[str, str | None], bool] | None = None
        self.reset()

    def reset(self) -> None:
        self.state = "rest"
        self.holding: str | None = None
        self.expected: str | None = None
        self.offered_since: float | None = None
        self.expect_since: float | None = None
        self.took_at: float | None = None
        self.waited_s: float | None = None
        self.rest_since: float | None = None
        self.rejected: str | None = None  # the last part they refused
        self.wanting = False  # they want a part: they come to the region as soon as their hand is free
        self.ready_since: float | None = None  # the hand waits in the region, expecting, since then

    def refuses(self, part: str) -> bool:
        """Whether they refuse the offered ``part``: by :attr:`accepts` when a participant set it,
        else any part but the one they asked for."""
        if self.accepts is not None:
            return not self.accepts(part, self.expected)
        return self.expected is not None and part != self.expected

    def expect(self, part: str | None, now: float) -> None:
        """The person wants a part (None: any part) and brings the hand to the handover region."""
        self.expected = part
        self.rejected = None
        self.wanting = True
        self.expect_since = now
        self.ready_since = None

    def ready(self, now: float, still_since: float | None) -> bool:
        """The person is ready for the part: their hand waits in the handover region and they have
        seen the robot hold still (since ``still_since``) for their reaction time."""
        if self.state != "expecting" or self.ready_since is None or still_since is None:
            return False
        return now - max(self.ready_since, still_since) >= self.params.reaction_time_s - 1e-9

    def relax(self) -> None:
        """The person stops expecting: the hand goes back to rest (keeping what it holds)."""
        self.expected = None
        self.wanting = False
        self.ready_since = None
        if self.state in ("expecting", "reaching"):
            self.state = "rest"
        self.offered_since = None

    def step(
        self,
        now: float,
        dt: float,
        hand: np.ndarray,
        region: np.ndarray,
        rest: np.ndarray,
        offered_part: str | None,
        offered_at: np.ndarray | None,
    ) -> tuple[np.ndarray, tuple[str, str] | None]:
        """Advance by ``dt``: the new hand position, and an event (see the class docstring).

        ``offered_part``/``offered_at``: the part the robot holds out and its grasp point, or
        None when the robot offers nothing.
        """
        p = self.params
        event = None
        if self.wanting and self.state == "rest":
            if self.holding is not None:
                event = ("put_down", self.holding)  # a free hand for the next part
                self.holding = None
            self.state = "expecting"
        if self.state == "expecting":
            target = region
            if offered_part is not None:
                if self.offered_since is None:
                    self.offered_since = now
                if now - self.offered_since >= p.reaction_time_s - 1e-9:
                    if self.refuses(offered_part):
                        if self.rejected != offered_part:  # not the part they asked for: they refuse it
                            self.rejected = offered_part
                            event = ("reject", offered_part)
                    else:
                        self.state = "reaching"
            else:
                self.offered_since = None
            hand = _toward(hand, target, p.reach_speed * dt)
            if self.ready_since is None and math.dist(hand, region) < 1e-3:
                self.ready_since = now + dt  # the hand is there at the end of this step
        elif self.state == "reaching":
            if offered_part is None or offered_at is None:
                self.state = "expecting"
                self.offered_since = None
                hand = _toward(hand, region, p.reach_speed * dt)
            else:
                palm_target = offered_at - np.array([0.0, 0.0, p.palm_below])
                hand = _toward(hand, palm_target, p.reach_speed * dt)
                if math.dist(hand, palm_target) <= p.grasp_distance:
                    event = ("take", offered_part)
                    self.wanting = False
                    self.ready_since = None
                    self.holding = offered_part
                    self.state = "holding"
                    self.took_at = now
                    if self.expect_since is not None:
                        self.waited_s = now - self.expect_since
        elif self.state == "holding":
            hand = _toward(hand, rest, p.retract_speed * dt)
            if math.dist(hand, rest) < 1e-3:
                self.state = "rest"
                self.expected = None
                self.offered_since = None
                self.rest_since = now
        else:  # rest
            hand = _toward(hand, rest, p.retract_speed * dt)
            if self.holding is not None and self.rest_since is not None:
                if now - self.rest_since >= p.hold_time_s - 1e-9:
                    event = ("put_down", self.holding)
                    self.holding = None
        return hand, event


def _toward(current: np.ndarray, target: np.ndarray, step: float) -> np.ndarray:
    delta = target - current
    dist = math.dist(target, current)
    if dist <= step or dist == 0.0:
        return target.copy()
    return current + delta * (step / dist)
