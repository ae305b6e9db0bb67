"""Joint torques along a trajectory by inverse dynamics (pinocchio's RNEA), against the torque limits."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from .exceptions import ArmDefinitionError
from .robot_spec import RobotSpec
from .trajectory import Trajectory

#: Sample period of the torque check, s: RNEA itself is cheap, the Python loop around it is not, so
#: torques are checked every 8 ms (a peak shorter than that between two samples can be missed).
CHECK_DT = 0.008


@dataclass(frozen=True)
class DynamicsReport:
    """The torques a trajectory needs, against the torque limits.

    Attributes:
        max_ratio: Largest |torque| / limit over every joint and sample; over 1.0 is too much.
        joint: The joint where it occurs.
        time: When it occurs, s from the start.
        torque: The torque there, Nm (signed).
        peak_torque: Largest |torque| of each joint over the trajectory, Nm, shape (dof,).
    """

    max_ratio: float
    joint: str
    time: float
    torque: float
    peak_torque: np.ndarray

    @property
    def within_limits(self) -> bool:
        return self.max_ratio <= 1.0


def pinocchio_model(spec: RobotSpec) -> pin.Model:
    """pinocchio's model of the robot: its URDF, with what its additions attached, or its MJCF.

    A robot built from a URDF (:mod:`hrc.skills.motion.robot_build`) carries bodies, sites and rotor
    inertia the URDF does not have (a gripper, the tool site). They are read from MuJoCo's model
    of the robot, with the gripper open, and added to the URDF's: each body's inertia to the joint
    of the nearest URDF link above it (``appendBodyToJoint``), each body and site as a frame.
    """
    if spec.urdf_path is None:
        try:
            return pin.buildModelFromMJCF(str(spec.mjcf_path))
        except (RuntimeError, ValueError) as exc:
            raise ArmDefinitionError(f"pinocchio cannot read {spec.mjcf_path}: {exc}") from None
    try:
        model = pin.buildModelFromUrdf(str(spec.urdf_path))
    except (RuntimeError, ValueError) as exc:
        raise ArmDefinitionError(f"pinocchio cannot read {spec.urdf_path}: {exc}") from None
    mj = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    root = int(mj.body_rootid[mj.jnt_bodyid[mj.joint(spec.arm_joints[0]).id]])
    turn = np.zeros(9)
    mujoco.mju_quat2Mat(turn, mj.body_quat[root])
    base = pin.SE3(turn.reshape(3, 3), mj.body_pos[root].copy())  # where the robot stands (model.base)
    if not base.isIdentity():
        for joint in range(1, model.njoints):
            if model.parents[joint] == 0:
                model.jointPlacements[joint] = base * model.jointPlacements[joint]
        for i in range(model.nframes):
            frame = model.frames[i]
            if frame.parentJoint == 0:
                frame.placement = base * frame.placement
                model.frames[i] = frame
    data = mujoco.MjData(mj)
    for name in spec.gripper_joints:
        data.qpos[mj.jnt_qposadr[mj.joint(name).id]] = spec.gripper_open
    for name, value in spec.rest:
        data.qpos[mj.jnt_qposadr[mj.joint(name).id]] = value
    mujoco.mj_kinematics(mj, data)

    def pose(pos: np.ndarray, mat: np.ndarray) -> pin.SE3:
        return pin.SE3(np.asarray(mat, dtype=float).reshape(3, 3), np.asarray(pos, dtype=float))

    def link_above(body: int) -> tuple[pin.Frame, pin.SE3]:
        """The nearest URDF link at or above a MuJoCo body, and the body's pose relative to it."""
        anchor = body
        while not model.existBodyName(mj.body(anchor).name):
            anchor = int(mj.body_parentid[anchor])
        frame = model.frames[model.getBodyId(mj.body(anchor).name)]
        relative = pose(data.xpos[anchor], data.xmat[anchor]).actInv(pose(data.xpos[body], data.xmat[body]))
        return frame, relative

    for body in range(1, mj.nbody):
        if model.existBodyName(mj.body(body).name):
            continue
        frame, relative = link_above(body)
        placement = frame.placement * relative  # relative to the joint the link moves with
        if mj.body_mass[body] > 0:
            rot = np.zeros(9)
            mujoco.mju_quat2Mat(rot, mj.body_iquat[body])
            r = rot.reshape(3, 3)
            inertia = pin.Inertia(float(mj.body_mass[body]), mj.body_ipos[body].copy(),
                                  r @ np.diag(mj.body_inertia[body]) @ r.T)  # fmt: skip
            model.appendBodyToJoint(frame.parentJoint, inertia, placement)
        model.addFrame(pin.Frame(mj.body(body).name, frame.parentJoint, placement, pin.FrameType.OP_FRAME))
    for site in range(mj.nsite):
        name = mj.site(site).name
        if not name or model.existFrame(name):
            continue
        body = int(mj.site_bodyid[site])
        frame, relative = link_above(body)
        at_site = pose(data.xpos[body], data.xmat[body]).actInv(
            pose(data.site_xpos[site], data.site_xmat[site])
        )
        model.addFrame(
            pin.Frame(name, frame.parentJoint, frame.placement * relative * at_site, pin.FrameType.OP_FRAME)
        )
    for joint in range(mj.njnt):  # rotor inertia, which MuJoCo's model has from the build
        name = mj.joint(joint).name
        if model.existJointName(name):
            model.armature[model.joints[model.getJointId(name)].idx_v] = mj.dof_armature[mj.jnt_dofadr[joint]]
    return model


class DynamicsChecker:
    """Inverse dynamics of the robot (gravity, inertia including rotor armature, Coriolis) along
    trajectories, from the robot's own MJCF read by pinocchio.

    pinocchio reads the robot's URDF (:func:`pinocchio_model`), or its hand-written MJCF (the first
    root body, with all its joints); the joints that are not arm joints (the gripper fingers) are
    held still, the gripper at its open position.

    Example:

    .. code-block:: python

        checker = DynamicsChecker(load_robot_spec("panda"))
        report = checker.check(plan_joint_motion(q0, q1, spec.limits, 1.0, lower, upper))
        report.within_limits, report.max_ratio, report.joint, report.time
        tau = checker.torques(q, qd, qdd)         # arrays (n, dof) in, (n, dof) out

    Args:
        spec: The robot spec; its ``limits.torque`` are the limits checked.
        dt: Sample period of :meth:`check`, s.
    """

    def __init__(self, spec: RobotSpec, dt: float = CHECK_DT):
        if not dt > 0.0:
            raise ValueError(f"dt must be positive, got {dt}")
        self.spec = spec
        self.dt = dt
        self.model = pinocchio_model(spec)
        self.data = self.model.createData()
        idx_q, idx_v = [], []
        for name in spec.arm_joints:
            if not self.model.existJointName(name):
                raise ArmDefinitionError(
                    f"arm joint '{name}' is not in pinocchio's model of {spec.mjcf_path} "
                    "(it reads only the first root body of <worldbody>)"
                )
            joint = self.model.joints[self.model.getJointId(name)]
            if joint.nq != 1 or joint.nv != 1:
                raise ArmDefinitionError(f"arm joint '{name}' must have one degree of freedom")
            idx_q.append(joint.idx_q)
            idx_v.append(joint.idx_v)
        self.idx_q = np.array(idx_q)
        self.idx_v = np.array(idx_v)
        self.q_rest = pin.neutral(self.model)
        for name, value in spec.rest:  # the other joints where the robot keeps them (its spec's rest)
            if self.model.existJointName(name):
                self.q_rest[self.model.joints[self.model.getJointId(name)].idx_q] = value
        for name in spec.gripper_joints:
            if self.model.existJointName(name):
                i = self.model.joints[self.model.getJointId(name)].idx_q
                lo, hi = self.model.lowerPositionLimit[i], self.model.upperPositionLimit[i]
                self.q_rest[i] = min(max(spec.gripper_open, lo), hi)
        self.tool_frame = self.model.getFrameId(spec.tool_site)
        if self.tool_frame >= self.model.nframes:
            raise ArmDefinitionError(f"tool site '{spec.tool_site}' is not a frame of pinocchio's model")
        self.torque_limits = np.asarray(spec.limits.torque, dtype=float)

    def torques(self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike) -> np.ndarray:
        """Arm joint torques (n, dof) for arm joint positions, velocities, accelerations (n, dof)."""
        q, qd, qdd = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (q, qd, qdd))
        n = len(q)
        q_full = np.tile(self.q_rest, (n, 1))
        v_full = np.zeros((n, self.model.nv))
        a_full = np.zeros((n, self.model.nv))
        q_full[:, self.idx_q] = q
        v_full[:, self.idx_v] = qd
        a_full[:, self.idx_v] = qdd
        tau = np.empty((n, len(self.idx_v)))
        model, data, idx_v = self.model, self.data, self.idx_v
        for i in range(n):
            tau[i] = pin.rnea(model, data, q_full[i], v_full[i], a_full[i])[idx_v]
        return tau

    def check(self, trajectory: Trajectory, torque_limits: npt.ArrayLike | None = None) -> DynamicsReport:
        """The torques along ``trajectory``, sampled every ``dt``, against the torque limits."""
        limits = self.torque_limits if torque_limits is None else np.asarray(torque_limits, dtype=float)
        times = trajectory.times(self.dt)
        tau = self.torques(*trajectory.sample_many(times))
        ratio = np.abs(tau) / limits
        k, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        return DynamicsReport(
            max_ratio=float(ratio[k, j]),
            joint=self.spec.arm_joints[j],
            time=float(times[k]),
            torque=float(tau[k, j]),
            peak_torque=np.abs(tau).max(axis=0),
        )

    def tool_pose(self, q: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Position (3,) and rotation (3, 3) of the tool frame at arm joint positions ``q``."""
        q_full = self.q_rest.copy()
        q_full[self.idx_q] = q
        pin.framesForwardKinematics(self.model, self.data, q_full)
        pose = self.data.oMf[self.tool_frame]
        return pose.translation.copy(), pose.rotation.copy()
