"""The physics backends of the world: what differs between contact dynamics and kinematics.

The world picks one at construction (``physics="dynamic"`` or ``"kinematic"``); everything else
(trees, skills, planning, the person's behaviour) is the same in both. A backend steps the arm
one control period, says what holds a part, and carries out what the person's hand does to one.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np

from .contacts import Contacts
from .controller import TrajectoryController
from .fingers import Fingers
from .head import Head
from .lookups import Lookups
from .scene_model import SceneModel
from .slips import Slips


@dataclass
class WorldParts:
    """The parts of a world that a backend drives."""

    scene: SceneModel
    lookups: Lookups
    controller: TrajectoryController
    fingers: Fingers
    slips: Slips
    contacts: Contacts
    head: Head
    period_s: float
    substeps: int


class Physics(abc.ABC):
    """A physics backend (see the module docstring)."""

    #: The name ``physics=`` chooses it by.
    name: str = ""

    def __init__(self, parts: WorldParts):
        self.parts = parts
        self.scene, self.model, self.data = parts.scene, parts.scene.model, parts.scene.data
        #: When a list, every physics step's inputs are appended to it (to replay the physics alone).
        self.tape: list[tuple[np.ndarray, ...]] | None = None

    def reset(self) -> None:  # noqa: B027 - only the kinematic backend keeps state
        """Forget what the last episode attached."""

    @abc.abstractmethod
    def step(self) -> None:
        """Move the arm and the gripper by one control period."""

    def after_person(self) -> None:  # noqa: B027 - the dynamic backend has nothing to do
        """The person's hand moved (its mocap body): bring the positions up to date if needed."""

    @abc.abstractmethod
    def set_gripper(self, closing: bool) -> None:
        """The fingers were commanded to close (``closing``) or open."""

    @abc.abstractmethod
    def in_gripper(self, part: str) -> bool:
        """The part is held between the fingers."""

    @abc.abstractmethod
    def robot_collisions(self, allowed: set[str] | frozenset[str]) -> list[str]:
        """Names of what the arm touches, other than the parts in ``allowed``."""

    def head_commanded(self, pan: float, tilt: float) -> None:  # noqa: B027 - dynamic: actuators move it
        """The head was commanded to pan and tilt."""

    @abc.abstractmethod
    def hand_grasps(self, part: str, rel: np.ndarray) -> None:
        """The person's hand holds ``part`` at ``rel`` (the part's pose in the hand's frame)."""

    @abc.abstractmethod
    def in_person_hand(self, part: str) -> bool:
        """The person's hand holds the part."""

    @abc.abstractmethod
    def hand_puts_down(self, part: str) -> None:
        """The person puts the part down by their side (after a handover)."""

    @abc.abstractmethod
    def hand_releases(self, part: str, place: str | None) -> None:
        """The person lets go of the part above ``place``: it settles there."""

    @abc.abstractmethod
    def settle(self) -> None:
        """Bring what is derived from the state (positions, contacts) up to date after a part moved."""
