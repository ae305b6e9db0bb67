<!--
  Franka Emika Panda built from the published modified-DH table (Craig convention): every link
  frame is placed by RotX(alpha) TransX(a) TransZ(d) of the table, so forward kinematics match
  the DH model exactly. Primitive geometry only (no meshes), explicit inertials (pinocchio
  ignores masses inherited from defaults), position actuators on the arm and a two-finger
  parallel gripper. The tool frame is the site "tool", 0.1034 m beyond the hand flange.

  This file is a complete model of the robot alone: pinocchio reads it directly, and the scenes
  include it (the robot's base sits at the world origin, on the table top).
-->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="panda">
      <joint armature="0.1" damping="0"/>
      <geom type="capsule" contype="2" conaffinity="1" group="2" rgba="0.92 0.92 0.95 1" density="0"/>
      <default class="panda_finger">
        <joint type="slide" axis="0 1 0" range="0 0.04" armature="0.01" damping="2"/>
        <!-- the contact settings that make grasps hold (elliptic cones and impratio are in the scenes) -->
        <geom type="box" condim="4" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.95 0.99 0.001"
              priority="1" contype="1" conaffinity="1" rgba="0.25 0.25 0.25 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="link0" childclass="panda">
      <inertial pos="-0.041 0 0.05" mass="3.06" diaginertia="0.012 0.015 0.012"/>
      <geom name="link0" type="cylinder" size="0.075 0.07" pos="0 0 0.07" rgba="0.92 0.92 0.95 1"/>
      <body name="link1" pos="0 0 0.333" gravcomp="1">
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <inertial pos="0 -0.032 -0.07" mass="4.97" diaginertia="0.070 0.070 0.009"/>
        <geom name="link1" size="0.06" fromto="0 0 -0.19 0 0 -0.03"/>
        <body name="link2" quat="1 -1 0 0" gravcomp="1">
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <inertial pos="0 -0.07 0.03" mass="0.646" diaginertia="0.0028 0.0029 0.0008"/>
          <geom name="link2" size="0.06" fromto="0 0 -0.06 0 0 0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0" gravcomp="1">
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <inertial pos="0.044 0.025 -0.04" mass="3.228" diaginertia="0.037 0.036 0.011"/>
            <geom name="link3" size="0.055" fromto="0 0 -0.2 0 0 -0.06"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0" gravcomp="1">
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <inertial pos="-0.039 0.053 0.027" mass="3.587" diaginertia="0.026 0.020 0.011"/>
              <geom name="link4" size="0.055" fromto="0 0 -0.06 0 0 0.06"/>
              <geom name="link4_elbow" size="0.05" fromto="0 0 0 -0.08 0.1 0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0" gravcomp="1">
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973"/>
                <inertial pos="0 0.038 -0.11" mass="1.226" diaginertia="0.036 0.033 0.004"/>
                <geom name="link5" size="0.05" fromto="0 0 -0.26 0 0 -0.08"/>
                <geom name="link5_wrist" size="0.035" fromto="0 0.08 -0.13 0 0.04 -0.03"/>
                <body name="link6" quat="1 1 0 0" gravcomp="1">
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525"/>
                  <inertial pos="0.051 0.009 0.011" mass="1.666" diaginertia="0.002 0.004 0.005"/>
                  <geom name="link6" size="0.05" fromto="0 0 -0.03 0 0 0.03"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0" gravcomp="1">
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973"/>
                    <inertial pos="0 0 0.08" mass="0.735" diaginertia="0.012 0.010 0.005"/>
                    <geom name="link7" size="0.045" fromto="0 0 0.0 0 0 0.09"/>
                    <body name="hand" pos="0 0 0.107" euler="0 0 -0.7853981633974483" gravcomp="1">
                      <inertial pos="0 0 0.03" mass="0.73" diaginertia="0.0025 0.0005 0.0023"/>
                      <geom name="hand" type="box" size="0.02 0.095 0.03" pos="0 0 0.03"/>
                      <site name="tool" pos="0 0 0.1034" size="0.006" rgba="1 0.2 0.2 1" group="4"/>
                      <body name="left_finger" pos="0 0 0.0584" gravcomp="1">
                        <joint name="finger_joint1" class="panda_finger"/>
                        <inertial pos="0 0.01 0.02" mass="0.015" diaginertia="2e-6 2e-6 1e-6"/>
                        <geom name="left_finger" class="panda_finger" size="0.01 0.006 0.026" pos="0 0.006 0.026"
                              rgba="0.3 0.3 0.3 1" contype="2" conaffinity="1" priority="0"/>
                        <geom name="left_pad" class="panda_finger" size="0.009 0.003 0.012" pos="0 0.003 0.045"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1" gravcomp="1">
                        <joint name="finger_joint2" class="panda_finger"/>
                        <inertial pos="0 0.01 0.02" mass="0.015" diaginertia="2e-6 2e-6 1e-6"/>
                        <geom name="right_finger" class="panda_finger" size="0.01 0.006 0.026" pos="0 0.006 0.026"
                              rgba="0.3 0.3 0.3 1" contype="2" conaffinity="1" priority="0"/>
                        <geom name="right_pad" class="panda_finger" size="0.009 0.003 0.012" pos="0 0.003 0.045"/>
                      </body>
                    </body>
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
    <position name="actuator1" joint="joint1" kp="4500" kv="450" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator2" joint="joint2" kp="4500" kv="450" ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <position name="actuator3" joint="joint3" kp="3500" kv="350" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator4" joint="joint4" kp="3500" kv="350" ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <position name="actuator5" joint="joint5" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="actuator6" joint="joint6" kp="2000" kv="200" ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <position name="actuator7" joint="joint7" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="finger_actuator1" joint="finger_joint1" kp="1000" kv="20" ctrlrange="0 0.04" forcerange="-70 70"/>
    <position name="finger_actuator2" joint="finger_joint2" kp="1000" kv="20" ctrlrange="0 0.04" forcerange="-70 70"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 -0.785 0 -2.356 0 1.571 0.785 0.04 0.04" ctrl="0 -0.785 0 -2.356 0 1.571 0.785 0.04 0.04"/>
  </keyframe>
</mujoco>
