<!--
  What the UR10's URDF does not say, merged into MuJoCo's model of it (hrc.skills.motion.robot_build).

  The gripper: a two-finger parallel gripper of the Robotiq 2F-85's size and mass (85 mm stroke,
  0.925 kg, tool point 0.156 m from the flange, at the middle of its 20 mm pads), built of primitives. Its fingers slide in parallel
  (the 2F-85's fingertips follow a four-bar linkage's arc; the simulation does not). It hangs from
  the URDF's ee_link, whose x axis points out of the flange: the gripper's z axis is turned onto it.
  Gains: kp per joint, kv = kp / 10; force ranges are the data sheet's torques.
-->
<mujoco>
  <default>
    <default class="gripper_pad">
      <geom type="box" condim="4" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.95 0.99 0.001"
            priority="1" contype="1" conaffinity="1" group="3" density="0" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="gripper_shell">
      <geom contype="2" conaffinity="1" group="3" density="0" rgba="0.2 0.2 0.22 1"/>
    </default>
    <default class="gripper_look">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
  </default>
  <worldbody>
    <attach body="ee_link">
      <body name="gripper" quat="0.7071067811865476 0 0.7071067811865476 0">
        <inertial pos="0 0 0.04" mass="0.805" diaginertia="0.0011 0.0011 0.0006"/>
        <!-- the coupling and the body of the gripper -->
        <geom class="gripper_look" type="cylinder" size="0.0375 0.005" pos="0 0 0.005" rgba="0.2 0.2 0.22 1"/>
        <geom class="gripper_look" type="box" size="0.033 0.045 0.03" pos="0 0 0.04" rgba="0.12 0.12 0.13 1"/>
        <geom class="gripper_look" type="box" size="0.02 0.05 0.008" pos="0 0 0.078" rgba="0.55 0.55 0.58 1"/>
        <geom name="gripper_housing" class="gripper_shell" type="box" size="0.033 0.045 0.043" pos="0 0 0.043"/>
        <site name="tool" pos="0 0 0.156" size="0.006" rgba="1 0.2 0.2 1" group="4"/>
        <body name="gripper_left" pos="0 0 0.086">
          <joint name="gripper_left_joint" type="slide" axis="0 1 0" range="0 0.0425" armature="0.01" damping="2"/>
          <inertial pos="0 0.008 0.035" mass="0.06" diaginertia="3e-5 3e-5 5e-6"/>
          <geom class="gripper_look" type="box" size="0.011 0.005 0.03" pos="0 0.011 0.03" rgba="0.55 0.55 0.58 1"/>
          <geom class="gripper_look" type="box" size="0.011 0.004 0.01" pos="0 0.004 0.07" rgba="0.1 0.1 0.1 1"/>
          <geom name="gripper_left_finger" class="gripper_shell" type="box" size="0.011 0.005 0.03" pos="0 0.011 0.03"/>
          <geom name="gripper_left_pad" class="gripper_pad" size="0.011 0.004 0.01" pos="0 0.004 0.07"/>
        </body>
        <body name="gripper_right" pos="0 0 0.086">
          <joint name="gripper_right_joint" type="slide" axis="0 -1 0" range="0 0.0425" armature="0.01" damping="2"/>
          <inertial pos="0 -0.008 0.035" mass="0.06" diaginertia="3e-5 3e-5 5e-6"/>
          <geom class="gripper_look" type="box" size="0.011 0.005 0.03" pos="0 -0.011 0.03" rgba="0.55 0.55 0.58 1"/>
          <geom class="gripper_look" type="box" size="0.011 0.004 0.01" pos="0 -0.004 0.07" rgba="0.1 0.1 0.1 1"/>
          <geom name="gripper_right_finger" class="gripper_shell" type="box" size="0.011 0.005 0.03" pos="0 -0.011 0.03"/>
          <geom name="gripper_right_pad" class="gripper_pad" size="0.011 0.004 0.01" pos="0 -0.004 0.07"/>
        </body>
      </body>
    </attach>
    <!-- the arm works elbow up above the table: the shoulder never lowers the upper arm to the
         table, the elbow bends one way only (an integrator's joint-limit setting, well inside the
         UR10's +-2 pi; it keeps IK on the one branch that clears the table) -->
    <edit joint="shoulder_lift_joint" range="-3.14159265359 -0.35"/>
    <edit joint="elbow_joint" range="0 3.14159265359"/>
  </worldbody>
  <contact>
    <exclude body1="base_link" body2="shoulder_link"/>
  </contact>
  <actuator>
    <position name="shoulder_pan" joint="shoulder_pan_joint" kp="6000" kv="600" ctrlrange="-3.14159265359 3.14159265359" forcerange="-330 330"/>
    <position name="shoulder_lift" joint="shoulder_lift_joint" kp="6000" kv="600" ctrlrange="-3.14159265359 -0.35" forcerange="-330 330"/>
    <position name="elbow" joint="elbow_joint" kp="4000" kv="400" ctrlrange="0 3.14159265359" forcerange="-150 150"/>
    <position name="wrist_1" joint="wrist_1_joint" kp="2000" kv="200" ctrlrange="-3.14159265359 3.14159265359" forcerange="-54 54"/>
    <position name="wrist_2" joint="wrist_2_joint" kp="2000" kv="200" ctrlrange="-3.14159265359 3.14159265359" forcerange="-54 54"/>
    <position name="wrist_3" joint="wrist_3_joint" kp="2000" kv="200" ctrlrange="-3.14159265359 3.14159265359" forcerange="-54 54"/>
    <position name="gripper_left" joint="gripper_left_joint" kp="1000" kv="20" ctrlrange="0 0.0425" forcerange="-100 100"/>
    <position name="gripper_right" joint="gripper_right_joint" kp="1000" kv="20" ctrlrange="0 0.0425" forcerange="-100 100"/>
  </actuator>
</mujoco>
