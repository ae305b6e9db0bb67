"""The dynamic backend: contact physics. The arm's position actuators track the trajectory, the
fingers squeeze parts, the person's hand carries a part by a weld constraint."""

from __future__ import annotations

import mujoco
import numpy as np

from .physics import Physics

PERSON_HOLD_RADIUS = 0.15  # m, the palm this close to a welded part holds it


class DynamicPhysics(Physics):
    """Steps ``mj_step`` ``substeps`` times per control period, the arm's command taken from the
    controller's table at every step."""

    name = "dynamic"

    def step(self) -> None:
        m, d, parts = self.model, self.data, self.parts
        controller = parts.controller
        ref, last, n = controller.ref_ctrl, len(controller.ref_ctrl) - 1, parts.substeps
        ctrl, arm = d.ctrl, parts.scene.robot.arm_ctrl
        parts.fingers.ramp(ctrl, parts.period_s)
        tape = self.tape
        if controller.scaled:  # the speed override is at work: commands at the trajectory's own time
            for row in controller.scaled_rows(n):
                ctrl[arm] = row
                if tape is not None:
                    tape.append((ctrl.copy(), d.mocap_pos.copy(), d.eq_active.copy(), m.eq_data.copy()))
                mujoco.mj_step(m, d)
        elif controller.ref_step >= last and tape is None:  # holding still: one call for all steps
            ctrl[arm] = ref[last]
            controller.ref_step += n
            mujoco.mj_step(m, d, n)
        elif tape is None:
            step, first = mujoco.mj_step, controller.ref_step
            rows = ref[first : first + n]  # the reference at each physics step
            for row in rows:
                ctrl[arm] = row
                step(m, d)
            rest = n - len(rows)  # steps past the trajectory's end hold its last point
            if rest > 0:
                ctrl[arm] = ref[last]
                step(m, d, rest)
            controller.ref_step = first + n
        else:
            for _ in range(n):
                ctrl[arm] = ref[min(controller.ref_step, last)]
                controller.ref_step += 1
                # what drives this step, to replay the physics alone
                tape.append((ctrl.copy(), d.mocap_pos.copy(), d.eq_active.copy(), m.eq_data.copy()))
                mujoco.mj_step(m, d)

    def set_gripper(self, closing: bool) -> None:
        slips = self.parts.slips
        if slips.state:
            tool = self.data.site_xpos[self.scene.robot.tool_site]
            slips.on_grip(closing, tool, self.parts.lookups.grasp_point)

    def in_gripper(self, part: str) -> bool:
        return self.scene.part_bodies[part] in self.parts.contacts.pinched_bodies()

    def robot_collisions(self, allowed: set[str] | frozenset[str]) -> list[str]:
        return self.parts.contacts.robot_collisions(allowed)

    def hand_grasps(self, part: str, rel: np.ndarray) -> None:
        m, d = self.model, self.data
        eq = self.scene.person_welds[part]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rel[:3, :3].flatten())
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = rel[:3, 3]
        m.eq_data[eq, 6:10] = quat
        d.eq_active[eq] = 1

    def in_person_hand(self, part: str) -> bool:
        d = self.data
        if not d.eq_active[self.scene.person_welds[part]]:
            return False
        hand = d.xpos[self.scene.person_hand]
        return float(np.linalg.norm(d.xpos[self.scene.part_bodies[part]] - hand)) < PERSON_HOLD_RADIUS

    def hand_puts_down(self, part: str) -> None:
        self.data.eq_active[self.scene.person_welds[part]] = 0

    def hand_releases(self, part: str, place: str | None) -> None:
        self.data.eq_active[self.scene.person_welds[part]] = 0

    def settle(self) -> None:
        mujoco.mj_forward(self.model, self.data)  # contacts and positions, for what is asked next
