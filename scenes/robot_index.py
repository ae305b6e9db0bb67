"""Where a robot's joints, actuators, tool and finger pads are in a compiled scene."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from hrc.errors import SceneError
from hrc.skills.motion.robot_spec import RobotSpec, position_limits


def as_slice(index: np.ndarray) -> slice | np.ndarray:
    """A slice for consecutive indices (cheaper to assign through), else the indices."""
    if len(index) and np.all(np.diff(index) == 1):
        return slice(int(index[0]), int(index[-1]) + 1)
    return index


class RobotIndex:
    """The robot of a spec, found in a compiled scene's model by the spec's names::

        index = RobotIndex(model, load_robot_spec("panda"), path)
        data.qpos[index.arm_qpos], data.site_xpos[index.tool_site]

    It also makes the spec's finger force limit the one that holds (the model's actuators).
    Raises :class:`SceneError` if a name of the spec is missing from the scene.
    """

    def __init__(self, m: mujoco.MjModel, spec: RobotSpec, scene_path: Path):
        self.spec = spec
        try:
            joints = [m.joint(n).id for n in spec.arm_joints]
            actuators = [m.actuator(n).id for n in spec.arm_actuators]
            self.tool_site: int = m.site(spec.tool_site).id
            self.gripper_joints = [m.joint(n).id for n in spec.gripper_joints]
            self.gripper_actuators = [m.actuator(n).id for n in spec.gripper_actuators]
            self.pad_geoms = {m.geom(n).id for n in spec.gripper_pads}
        except KeyError as exc:
            raise SceneError(f"{scene_path}: the robot '{spec.name}' needs {exc} in the scene") from None
        self.arm_qpos = np.array([m.jnt_qposadr[j] for j in joints])
        self.arm_qvel = np.array([m.jnt_dofadr[j] for j in joints])
        self.arm_act = np.array(actuators)
        self.grip_qpos = np.array([m.jnt_qposadr[j] for j in self.gripper_joints])
        for a in self.gripper_actuators:  # the spec's finger force limit is the one that holds
            m.actuator_forcelimited[a] = 1
            m.actuator_forcerange[a] = (-spec.gripper_max_force, spec.gripper_max_force)
        self.arm_ctrl = as_slice(self.arm_act)  # basic slices index faster in the control loop
        self.arm_qpos_slice = as_slice(self.arm_qpos)
        self.grip_ctrl = as_slice(np.array(self.gripper_actuators))
        kp = m.actuator_gainprm[self.arm_act, 0]
        kv = -m.actuator_biasprm[self.arm_act, 2]
        self.kv_over_kp = kv / kp  # feed-forward of the reference velocity
        self.lower, self.upper = position_limits(m, spec)
        self.hand_body = int(m.site_bodyid[self.tool_site])
        self.base = m.body(m.body_parentid[m.jnt_bodyid[joints[0]]]).name
        arm_bodies = {int(m.jnt_bodyid[j]) for j in joints}
        for b in range(m.nbody):  # the hand and fingers hang below the last arm joint
            parent = b
            while parent > 0 and parent not in arm_bodies:
                parent = m.body_parentid[parent]
            if parent in arm_bodies:
                arm_bodies.add(b)
        self.arm_bodies = arm_bodies
        self.arm_geom_mask = np.isin(m.geom_bodyid, list(arm_bodies))
