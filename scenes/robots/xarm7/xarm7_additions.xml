<!--
  What the xArm 7's URDF does not say, merged into MuJoCo's model of it (hrc.skills.motion.robot_build).

  The gripper: a two-finger parallel gripper of the xArm Gripper's size and mass (86 mm stroke,
  0.8 kg, tool point 0.172 m from the flange, the tool offset UFACTORY gives for it), built of
  primitives. Its fingers slide in parallel (the xArm Gripper's fingertips are carried by a linkage;
  the simulation's are not). It hangs from link7, whose z axis points out of the flange.
  Gains: kp per joint, kv = kp / 10; force ranges are the URDF's efforts.
-->
<mujoco>
  <default>
    <default class="gripper_pad">
      <geom type="box" condim="4" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.95 0.99 0.001"
            priority="1" contype="1" conaffinity="1" group="3" density="0" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="gripper_shell">
      <geom contype="2" conaffinity="1" group="3" density="0" rgba="0.85 0.85 0.87 1"/>
    </default>
    <default class="gripper_look">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
  </default>
  <worldbody>
    <attach body="link7">
      <body name="gripper">
        <inertial pos="0 0 0.05" mass="0.68" diaginertia="0.0012 0.0012 0.0006"/>
        <geom class="gripper_look" type="cylinder" size="0.038 0.006" pos="0 0 0.006" rgba="0.75 0.75 0.78 1"/>
        <geom class="gripper_look" type="box" size="0.03 0.05 0.045" pos="0 0 0.057" rgba="0.92 0.92 0.94 1"/>
        <geom class="gripper_look" type="box" size="0.018 0.055 0.006" pos="0 0 0.104" rgba="0.3 0.3 0.32 1"/>
        <geom name="gripper_housing" class="gripper_shell" type="box" size="0.03 0.05 0.055" pos="0 0 0.055"/>
        <site name="tool" pos="0 0 0.172" size="0.006" rgba="1 0.2 0.2 1" group="4"/>
        <body name="gripper_left" pos="0 0 0.11">
          <joint name="gripper_left_joint" type="slide" axis="0 1 0" range="0 0.043" armature="0.01" damping="2"/>
          <inertial pos="0 0.008 0.03" mass="0.06" diaginertia="3e-5 3e-5 5e-6"/>
          <geom class="gripper_look" type="box" size="0.01 0.005 0.025" pos="0 0.011 0.025" rgba="0.3 0.3 0.32 1"/>
          <geom class="gripper_look" type="box" size="0.01 0.004 0.01" pos="0 0.004 0.062" rgba="0.1 0.1 0.1 1"/>
          <geom name="gripper_left_finger" class="gripper_shell" type="box" size="0.01 0.005 0.025" pos="0 0.011 0.025"/>
          <geom name="gripper_left_pad" class="gripper_pad" size="0.01 0.004 0.01" pos="0 0.004 0.062"/>
        </body>
        <body name="gripper_right" pos="0 0 0.11">
          <joint name="gripper_right_joint" type="slide" axis="0 -1 0" range="0 0.043" armature="0.01" damping="2"/>
          <inertial pos="0 -0.008 0.03" mass="0.06" diaginertia="3e-5 3e-5 5e-6"/>
          <geom class="gripper_look" type="box" size="0.01 0.005 0.025" pos="0 -0.011 0.025" rgba="0.3 0.3 0.32 1"/>
          <geom class="gripper_look" type="box" size="0.01 0.004 0.01" pos="0 -0.004 0.062" rgba="0.1 0.1 0.1 1"/>
          <geom name="gripper_right_finger" class="gripper_shell" type="box" size="0.01 0.005 0.025" pos="0 -0.011 0.025"/>
          <geom name="gripper_right_pad" class="gripper_pad" size="0.01 0.004 0.01" pos="0 -0.004 0.062"/>
        </body>
      </body>
    </attach>
  </worldbody>
  <actuator>
    <position name="actuator1" joint="joint1" kp="3000" kv="300" ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-50 50"/>
    <position name="actuator2" joint="joint2" kp="3000" kv="300" ctrlrange="-2.059 2.0944" forcerange="-50 50"/>
    <position name="actuator3" joint="joint3" kp="2000" kv="200" ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-30 30"/>
    <position name="actuator4" joint="joint4" kp="2000" kv="200" ctrlrange="-0.19198 3.927" forcerange="-30 30"/>
    <position name="actuator5" joint="joint5" kp="1500" kv="150" ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-30 30"/>
    <position name="actuator6" joint="joint6" kp="1000" kv="100" ctrlrange="-1.69297 3.141592653589793" forcerange="-20 20"/>
    <position name="actuator7" joint="joint7" kp="1000" kv="100" ctrlrange="-6.283185307179586 6.283185307179586" forcerange="-20 20"/>
    <position name="gripper_left" joint="gripper_left_joint" kp="1000" kv="20" ctrlrange="0 0.043" forcerange="-50 50"/>
    <position name="gripper_right" joint="gripper_right_joint" kp="1000" kv="20" ctrlrange="0 0.043" forcerange="-50 50"/>
  </actuator>
</mujoco>
