"""The arm-only kinematic model of a robot, built from its spec and its MJCF."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from .exceptions import ArmDefinitionError
from .robot_spec import RobotSpec, position_limits

_MOVABLE = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


def _arm_only_spec(spec: RobotSpec) -> mujoco.MjSpec:
    """The robot's MJCF with every joint that is not an arm joint made rigid.

    Actuators, tendons, equality constraints, sensors and keyframes go too: they may refer to the
    removed joints, and kinematics does not need them.
    """
    try:
        mjspec = mujoco.MjSpec.from_file(str(spec.mjcf_path))
    except ValueError as exc:
        raise ArmDefinitionError(
            f"the MJCF of robot '{spec.name}' ({spec.mjcf_path}) does not load: {exc}"
        ) from None
    arm = set(spec.arm_joints)
    names = {joint.name for joint in mjspec.joints}
    missing = [name for name in spec.arm_joints if name not in names]
    if missing:
        raise ArmDefinitionError(
            f"arm joints {missing} of robot '{spec.name}' are not in {spec.mjcf_path}; it has {sorted(names)}"
        )
    for joint in list(mjspec.joints):
        if joint.name not in arm:
            mjspec.delete(joint)
    for elements in (mjspec.actuators, mjspec.tendons, mjspec.equalities, mjspec.sensors, mjspec.keys):
        for element in list(elements):
            mjspec.delete(element)
    return mjspec


class ArmModel:
    """Kinematics of a robot's arm alone: its MJCF with the gripper (and any other non-arm joint)
    made rigid, so that ``nq == spec.dof`` and there are no free joints, as mink wants.

    Example:

    .. code-block:: python

        arm = ArmModel(load_robot_spec("panda"))
        pos, rot = arm.fk(arm.spec.home)      # tool site position (3,) and rotation (3, 3)
        arm.lower, arm.upper                  # position limits of the arm joints
        arm.model.nq == arm.spec.dof          # True

    Attributes:
        spec: The robot spec.
        model: Compiled MuJoCo model of the arm alone.
        data: MuJoCo data used by :meth:`fk`.
        tool_site_id: Id of the tool site in ``model``.
        lower: Lower position limits of the arm joints, shape (dof,).
        upper: Upper position limits of the arm joints, shape (dof,).
    """

    def __init__(self, spec: RobotSpec):
        self.spec = spec
        self.model = _arm_only_spec(spec).compile()
        self.data = mujoco.MjData(self.model)
        self.dof = spec.dof
        for i, name in enumerate(spec.arm_joints):
            joint = self.model.joint(name)
            if int(self.model.jnt_type[joint.id]) not in _MOVABLE:
                raise ArmDefinitionError(f"arm joint '{name}' must be a hinge or slide joint")
            if not self.model.jnt_limited[joint.id]:
                raise ArmDefinitionError(f"arm joint '{name}' needs a position range in {spec.mjcf_path}")
            if self.model.jnt_qposadr[joint.id] != i:
                raise ArmDefinitionError(
                    f"arm joints must be listed in kinematic order; '{name}' is joint {i} of the spec "
                    f"but joint {self.model.jnt_qposadr[joint.id]} of the MJCF"
                )
        site = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, spec.tool_site)
        if site < 0:
            raise ArmDefinitionError(f"tool site '{spec.tool_site}' is not in {spec.mjcf_path}")
        self.tool_site_id = site
        self.lower, self.upper = position_limits(self.model, spec)
        self.lower.setflags(write=False)
        self.upper.setflags(write=False)
        outside = np.flatnonzero((spec.home < self.lower) | (spec.home > self.upper))
        if outside.size:
            i = int(outside[0])
            raise ArmDefinitionError(
                f"home position {spec.home[i]:.4f} of joint '{spec.arm_joints[i]}' is outside its range "
                f"[{self.lower[i]:.4f}, {self.upper[i]:.4f}]"
            )

    def fk(self, q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation matrix (3, 3) of the tool site in the world at ``q``."""
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        site = self.tool_site_id
        return self.data.site_xpos[site].copy(), self.data.site_xmat[site].reshape(3, 3).copy()
