"""A scene compiled for a robot: the MuJoCo model and data, the parts (its free bodies), the
places (its ``place_*`` sites) and the welds that let the person's hand carry each part."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from hrc.errors import SceneError
from hrc.skills.motion.robot_spec import RobotSpec

from .robot_index import RobotIndex
from .scene_names import parts_of, scene_spec


def _add_person_welds(spec: mujoco.MjSpec, parts: list[str]) -> None:
    """An inactive weld ``person_grasp_<part>`` of every part to the person's hand (a scene may
    declare its welds itself)."""
    existing = {e.name for e in spec.equalities}
    for part in parts:
        if f"person_grasp_{part}" in existing:
            continue
        spec.add_equality(
            name=f"person_grasp_{part}",
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1="person_hand",
            name2=part,
            active=0,
            solref=[0.005, 1.0],
        )


class SceneModel:
    """The compiled scene and the indices every part of the world shares::

        scene = SceneModel(Path("scenes/workcell_demo.xml"), load_robot_spec("panda"))
        scene.parts, scene.places, scene.robot.tool_site
        scene.data.xpos[scene.part_bodies["block_red"]]

    Raises :class:`SceneError` if the scene does not compile or lacks the robot's names.
    """

    def __init__(self, path: Path, robot: RobotSpec):
        self.path = path
        spec, _ = scene_spec(path, robot)
        self.parts = parts_of(spec)
        self.has_person = any(b.name == "person_hand" for b in spec.bodies)
        if self.has_person:
            _add_person_welds(spec, self.parts)
        try:
            self.model = spec.compile()
        except Exception as exc:
            raise SceneError(f"{path}: {exc}") from None
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.robot = RobotIndex(m, robot, path)
        self.places = [m.site(i).name for i in range(m.nsite) if m.site(i).name.startswith("place_")]
        welds = self.parts if self.has_person else []
        self.person_welds = {p: m.equality(f"person_grasp_{p}").id for p in welds}
        self.part_bodies = {p: m.body(p).id for p in self.parts}
        self.part_qpos = {p: m.jnt_qposadr[m.body_jntadr[bid]] for p, bid in self.part_bodies.items()}
        self.part_dofs = {p: m.jnt_dofadr[m.body_jntadr[bid]] for p, bid in self.part_bodies.items()}
        colliding = (m.geom_contype != 0) | (m.geom_conaffinity != 0)
        self.part_geoms = {
            p: np.flatnonzero((m.geom_bodyid == bid) & colliding) for p, bid in self.part_bodies.items()
        }
        self.person_hand = m.body("person_hand").id if self.has_person else -1
        self.person_mocap = int(m.body_mocapid[self.person_hand]) if self.has_person else -1

    def require_part(self, part: str) -> None:
        """Raise ``ValueError`` unless ``part`` is a part of the scene."""
        if part not in self.part_bodies:
            raise ValueError(f"no part '{part}' in the scene (parts: {', '.join(self.parts)})")
