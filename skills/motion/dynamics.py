"""Joint torques along a trajectory by inverse dynamics (pinocchio's RNEA), against the torque limits."""

from __future__ import annotations

from dataclasses import dataclass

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


class DynamicsChecker:
    """Inverse dynamics of the robot (gravity, inertia including rotor armature, Coriolis) along
    trajectories, from the robot's own MJCF read by pinocchio.

    pinocchio reads the first root body of the MJCF with all its joints; the joints that are not
    arm joints (the gripper fingers) are held still, the gripper at its open position.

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
        try:
            self.model = pin.buildModelFromMJCF(str(spec.mjcf_path))
        except (RuntimeError, ValueError) as exc:
            raise ArmDefinitionError(f"pinocchio cannot read {spec.mjcf_path}: {exc}") from None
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
