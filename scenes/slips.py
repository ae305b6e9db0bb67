"""Slipping grasps (the eIRL ``slip`` deviation): a part whose next grasp slips, physically by a
near-zero friction between the finger pads and the part while the fingers hold it (an oily
part: it slides out of the fingers, not across the table)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .scene_model import SceneModel

SLIP_FRICTION = (1e-4, 1e-6, 1e-6)  # the slipping pads' sliding, torsional and rolling friction
GRASP_RADIUS = 0.025  # m, a part whose grasp point is this close to the tool is the one grasped


class Slips:
    """Which parts' next grasp slips (``armed``) or slips now (``slipping``)::

    slips.arm("heater")                                  # the next grasp slips
    slips.on_grip(closing=True, tool=..., grasp_point=lookups.grasp_point)
    """

    def __init__(self, scene: SceneModel):
        self.scene = scene
        m = scene.model
        self.friction0 = m.geom_friction.copy()  # changed while a part slips, restored after
        self.state: dict[str, str] = {}  # part -> "armed" or "slipping"

    def reset(self) -> None:
        m = self.scene.model
        m.geom_friction[:] = self.friction0  # the last episode's slips are undone
        self.state = {}

    def arm(self, part: str, tool: np.ndarray, grasp_point: Callable[[str], np.ndarray]) -> None:
        """The next grasp of ``part`` slips (once); a grasp slipping now stops slipping first."""
        if self.state.get(part) == "slipping":
            self.on_grip(False, tool, grasp_point)
        self.state[part] = "armed"

    def take(self, part: str) -> bool:
        """Whether ``part``'s grasp slips now, forgetting it (kinematic physics: the grasp is refused)."""
        return self.state.pop(part, None) is not None

    def on_grip(self, closing: bool, tool: np.ndarray, grasp_point: Callable[[str], np.ndarray]) -> None:
        """The fingers close on an armed part at the tool (the pads get slippery: their contact
        priority is above the part's, so theirs is the friction of a pad-part contact) or open
        (friction restored)."""
        m = self.scene.model
        pads = sorted(self.scene.robot.pad_geoms)
        for part, state in list(self.state.items()):
            if closing and state == "armed":
                if float(np.linalg.norm(grasp_point(part) - tool)) < GRASP_RADIUS:
                    m.geom_friction[pads] = SLIP_FRICTION
                    self.state[part] = "slipping"
            elif not closing and state == "slipping":
                m.geom_friction[pads] = self.friction0[pads]
                del self.state[part]
