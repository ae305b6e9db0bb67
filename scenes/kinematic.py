"""The kinematic backend: the arm follows its trajectories exactly and held parts move rigidly
with the hand that holds them, without contact dynamics — for long learning runs where contact
physics is not the point."""

from __future__ import annotations

import mujoco
import numpy as np

from .lookups import pose_matrix
from .physics import Physics, WorldParts
from .slips import GRASP_RADIUS


class KinematicPhysics(Physics):
    """Sets the joint positions from the trajectory every control period and runs
    ``mj_kinematics``; a part is attached to the gripper when the fingers close around its grasp
    point, and to the person's hand when it takes it."""

    name = "kinematic"

    def __init__(self, parts: WorldParts):
        super().__init__(parts)
        self.reset()

    def reset(self) -> None:
        self.attached: str | None = None  # the part moving with the gripper
        self.attached_rel: np.ndarray | None = None
        self.person_attached_rel: dict[str, np.ndarray] = {}

    def step(self) -> None:
        d, parts = self.data, self.parts
        robot, controller = parts.scene.robot, parts.controller
        d.time += parts.period_s
        if controller.scaled:  # the speed override is at work: the trajectory's own time
            controller.advance_clock(parts.substeps)
            q, qd, _ = controller.reference_state()
        else:
            q, qd, _ = controller.trajectory.sample(d.time - controller.t0)
        d.qpos[robot.arm_qpos] = q
        d.qvel[robot.arm_qvel] = qd
        d.qpos[robot.grip_qpos] = parts.fingers.command
        mujoco.mj_kinematics(self.model, d)
        self._carry()

    def after_person(self) -> None:
        mujoco.mj_kinematics(self.model, self.data)

    def _carry(self) -> None:
        d = self.data
        if self.attached is not None and self.attached_rel is not None:
            hand = self.scene.robot.hand_body
            self.set_part_pose(self.attached, pose_matrix(d.xpos[hand], d.xmat[hand]) @ self.attached_rel)
        if self.person_attached_rel:
            T = pose_matrix(d.mocap_pos[self.scene.person_mocap], d.xmat[self.scene.person_hand])
            for part, rel in self.person_attached_rel.items():
                self.set_part_pose(part, T @ rel)

    def set_part_pose(self, part: str, T: np.ndarray) -> None:
        adr = self.scene.part_qpos[part]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, T[:3, :3].flatten())
        self.data.qpos[adr : adr + 3] = T[:3, 3]
        self.data.qpos[adr + 3 : adr + 7] = quat

    def set_gripper(self, closing: bool) -> None:
        if not closing:
            self.attached = None
            return
        d, lookups = self.data, self.parts.lookups
        tool = d.site_xpos[self.scene.robot.tool_site]
        best, best_dist = None, GRASP_RADIUS  # a part whose grasp point is between the fingers
        for part in self.scene.parts:  # a part the person holds too: they let go once the robot has it
            dist = float(np.linalg.norm(lookups.grasp_point(part) - tool))
            if dist < best_dist:
                best, best_dist = part, dist
        if best is not None and self.parts.slips.take(best):
            best = None  # make_slip: this grasp slips, the fingers close on nothing
        self.attached = best
        if best is not None:
            hand = self.scene.robot.hand_body
            T_hand = pose_matrix(d.xpos[hand], d.xmat[hand])
            self.attached_rel = np.linalg.inv(T_hand) @ lookups.part_matrix(best)

    def in_gripper(self, part: str) -> bool:
        return self.attached == part

    def robot_collisions(self, allowed: set[str] | frozenset[str]) -> list[str]:
        return []  # no contact dynamics, no collisions

    def head_commanded(self, pan: float, tilt: float) -> None:
        self.parts.head.place(pan, tilt)  # the head is there at once

    def hand_grasps(self, part: str, rel: np.ndarray) -> None:
        self.person_attached_rel[part] = rel

    def in_person_hand(self, part: str) -> bool:
        return part in self.person_attached_rel

    def hand_puts_down(self, part: str) -> None:
        if self.person_attached_rel.pop(part, None) is not None:  # no gravity: set down on the table
            adr = self.scene.part_qpos[part]
            self.data.qpos[adr + 2] = self.model.qpos0[adr + 2]

    def hand_releases(self, part: str, place: str | None) -> None:
        rel = self.person_attached_rel.pop(part, None)
        if rel is None:
            return
        d, lookups = self.data, self.parts.lookups
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, d.mocap_quat[self.scene.person_mocap])
        self.set_part_pose(part, pose_matrix(d.mocap_pos[self.scene.person_mocap], mat) @ rel)
        if place is not None:  # no gravity: the part is set on the place
            adr = self.scene.part_qpos[part]
            d.qpos[adr + 2] = lookups.site_pos(place)[2] + lookups.rest_height(part)

    def settle(self) -> None:
        mujoco.mj_kinematics(self.model, self.data)
