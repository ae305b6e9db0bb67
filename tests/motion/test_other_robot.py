"""Nothing is hard-wired to the Panda: a different arm, described by its own spec and MJCF,
gets the same motions."""

from __future__ import annotations

import dataclasses
import textwrap

import numpy as np
import pytest

from hrc.scenes.robot import load_robot_spec
from hrc.skills.motion import ArmDefinitionError, ArmModel, MotionPlanner

ARM6_XML = """
<mujoco model="arm6">
  <compiler angle="radian" autolimits="true"/>
  <worldbody>
    <body name="base">
      <inertial pos="0 0 0.05" mass="4" diaginertia="0.02 0.02 0.02"/>
      <body name="l1" pos="0 0 0.15">
        <joint name="shoulder_pan" axis="0 0 1" range="-3 3"/>
        <inertial pos="0 0 0.05" mass="3" diaginertia="0.02 0.02 0.01"/>
        <body name="l2" pos="0 0.1 0.1">
          <joint name="shoulder_lift" axis="0 1 0" range="-2 2"/>
          <inertial pos="0 0 0.15" mass="3" diaginertia="0.03 0.03 0.005"/>
          <body name="l3" pos="0 -0.08 0.35">
            <joint name="elbow" axis="0 1 0" range="-2.6 2.6"/>
            <inertial pos="0 0 0.15" mass="2" diaginertia="0.02 0.02 0.003"/>
            <body name="l4" pos="0 0 0.3">
              <joint name="wrist1" axis="0 1 0" range="-3 3"/>
              <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.002 0.002 0.001"/>
              <body name="l5" pos="0 0.07 0.05">
                <joint name="wrist2" axis="0 0 1" range="-3 3"/>
                <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.002 0.002 0.001"/>
                <body name="l6" pos="0 0 0.06">
                  <joint name="wrist3" axis="0 1 0" range="-3 3"/>
                  <inertial pos="0 0.03 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
                  <site name="tcp" pos="0 0.15 0"/>
                  <body name="jaw" pos="0 0.1 0">
                    <joint name="jaw" type="slide" axis="1 0 0" range="0 0.03"/>
                    <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                    <geom name="jaw_pad" type="box" size="0.005 0.01 0.01"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="a1" joint="shoulder_pan" kp="1000"/>
    <position name="jaw" joint="jaw" kp="100"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0.3 1.2 0.4 0 0 0.03"/>
  </keyframe>
</mujoco>
"""

ARM6_YAML = """
name: arm6
mjcf: arm6.xml
arm:
  joints: [shoulder_pan, shoulder_lift, elbow, wrist1, wrist2, wrist3]
  actuators: [a1, a2, a3, a4, a5, a6]
  home: [0.0, 0.3, 1.2, 0.4, 0.0, 0.0]
  limits:
    velocity: [2.0, 2.0, 2.5, 3.0, 3.0, 3.0]
    acceleration: [8, 8, 10, 15, 15, 15]
    jerk: [4000, 4000, 5000, 8000, 8000, 8000]
    torque: [150, 150, 80, 30, 30, 30]
tool:
  site: tcp
  approach_axis: y
gripper:
  joints: [jaw]
  actuators: [jaw]
  open: 0.03
  closed: 0.0
  pads: [jaw_pad]
  max_force: 40
"""


@pytest.fixture(scope="module")
def arm6(tmp_path_factory):
    folder = tmp_path_factory.mktemp("arm6")
    (folder / "arm6.xml").write_text(ARM6_XML, encoding="utf-8")
    (folder / "arm6.yaml").write_text(textwrap.dedent(ARM6_YAML), encoding="utf-8")
    return load_robot_spec(folder / "arm6.yaml")


def test_the_arm_model_keeps_only_the_arm_joints(arm6, spec):
    for robot in (arm6, spec):
        arm = ArmModel(robot)
        assert arm.model.nq == arm.model.nv == robot.dof
        assert [arm.model.joint(i).name for i in range(arm.model.njnt)] == list(robot.arm_joints)
        assert arm.model.nu == 0 and arm.model.nkey == 0


def test_another_arm_plans_pose_joint_and_line_motions(arm6, finite_difference_ratios):
    planner = MotionPlanner(arm6)
    arm = planner.arm
    rng = np.random.default_rng(8)
    q_target = np.clip(arm6.home + rng.uniform(-0.6, 0.6, arm6.dof), arm.lower + 0.1, arm.upper - 0.1)
    pos, rot = arm.fk(q_target)

    plan = planner.to_pose(arm6.home, pos, rot, speed=0.6)
    reached, _ = arm.fk(plan.q_end)
    assert np.linalg.norm(reached - pos) <= 1e-3 and plan.dynamics.within_limits
    assert max(finite_difference_ratios(plan.trajectory, arm6.limits.scaled(plan.speed))) <= 1.01

    back = planner.to_joints(plan.q_end, arm6.home, speed=1.0)
    assert np.array_equal(back.q_end, arm6.home)

    lower = pos - np.array([0.0, 0.0, 0.05])
    line = planner.line(plan.q_end, lower, None, speed=0.5)
    assert np.linalg.norm(arm.fk(line.q_end)[0] - lower) <= 1e-3
    assert max(finite_difference_ratios(line.trajectory, arm6.limits.scaled(line.speed))) <= 1.01

    q, qd, qdd = plan.trajectory.sample(0.5 * plan.duration)
    stop = planner.brake(q, qd, qdd)
    assert not stop.sample(stop.duration)[1].any()


def test_a_spec_naming_a_joint_the_mjcf_lacks_is_refused(arm6):
    bad = dataclasses.replace(arm6, arm_joints=(*arm6.arm_joints[:5], "wrist_four"))
    with pytest.raises(ArmDefinitionError, match="wrist_four"):
        ArmModel(bad)
