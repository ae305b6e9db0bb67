"""The robot's face: a mouth of five segments and two brows on the pan-tilt head's face plate,
moved into one of seven expressions (paper 003's Table I, doubt, and neutral).

The geoms are visual only (``head_mouth_1..5``, ``head_brow_left/right`` in
``common/workcell.xml``); an expression is the mouth's curve, its thickness and the brows'
height and slant, so it shows in every rendered frame::

    face = Face(lookups)
    if face.present:
        face.show("happy")          # corners of the mouth up
        face.expression             # 'happy'

==============  ================================================
expression      shape
==============  ================================================
very_sad        mouth strongly curved down, brows raised inside
sad             mouth curved down
neutral         a straight mouth, level brows
happy           mouth curved up
very_happy      mouth strongly curved up and open, brows raised
doubt           a slanted mouth, one brow raised (Fig. 4)
==============  ================================================
"""

from __future__ import annotations

import mujoco
import numpy as np

from .lookups import Lookups

MOUTH = tuple(f"head_mouth_{i}" for i in range(1, 6))
BROWS = ("head_brow_left", "head_brow_right")

#: Per expression: the mouth's curvature (m of rise at the corners), slant (m across its half
#: width), half thickness (m), the brows' lift (m) and inner rotation (rad; + raises the inner end).
SHAPES: dict[str, tuple[float, float, float, float, float]] = {
    "very_sad": (-0.009, 0.0, 0.0022, 0.002, 0.45),
    "sad": (-0.005, 0.0, 0.0022, 0.0, 0.25),
    "neutral": (0.0, 0.0, 0.0022, 0.0, 0.0),
    "happy": (0.005, 0.0, 0.0022, 0.0, 0.0),
    "very_happy": (0.009, 0.0, 0.0045, 0.004, -0.15),
    "doubt": (0.0, 0.004, 0.0022, 0.0, 0.0),
}


class Face:
    """The face's geoms in a MuJoCo model; :meth:`show` moves them into an expression."""

    def __init__(self, lookups: Lookups):
        self.model = lookups.model
        m = self.model
        ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name) for name in (*MOUTH, *BROWS)]
        self.present = all(i >= 0 for i in ids)
        self.expression = "neutral"
        if not self.present:
            return
        self.mouth, self.brows = ids[: len(MOUTH)], ids[len(MOUTH) :]
        self.base_pos = m.geom_pos[ids].copy()
        self.base_size = m.geom_size[ids].copy()
        self.base_quat = m.geom_quat[ids].copy()
        self.show("neutral")

    def show(self, expression: str) -> None:
        """Move the geoms into ``expression`` (one of :data:`SHAPES`)."""
        if expression not in SHAPES:
            raise ValueError(f"no facial expression {expression!r}; expected one of {', '.join(SHAPES)}")
        self.expression = expression
        if not self.present:
            return
        m = self.model
        curve, slant, thick, lift, turn = SHAPES[expression]
        n = len(self.mouth)
        half = max(abs(self.base_pos[i, 1]) for i in range(n)) or 1.0
        for i, gid in enumerate(self.mouth):
            u = self.base_pos[i, 1] / half  # -1 .. 1 across the mouth
            m.geom_pos[gid] = self.base_pos[i] + np.array([0.0, 0.0, curve * u * u + slant * u])
            m.geom_size[gid] = [self.base_size[i, 0], self.base_size[i, 1], thick]
        for k, gid in enumerate(self.brows):
            j = n + k
            side = 1.0 if self.base_pos[j, 1] > 0 else -1.0
            raised = lift + (0.006 if expression == "doubt" and side > 0 else 0.0)
            m.geom_pos[gid] = self.base_pos[j] + np.array([0.0, 0.0, raised])
            angle = -side * turn  # the inner end (towards y = 0) up for a positive turn
            m.geom_quat[gid] = [np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0]

    def mouth_heights(self) -> list[float]:
        """The mouth segments' heights on the face plate (m, left to right as the face sees it),
        what an observer reads the expression from."""
        if not self.present:
            return []
        order = np.argsort(self.base_pos[: len(self.mouth), 1])
        return [float(self.model.geom_pos[self.mouth[i], 2]) for i in order]
