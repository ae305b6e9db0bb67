<!--
  What the Panda's URDF does not say, merged into MuJoCo's model of it (hrc.skills.motion.robot_build):
  the position actuators, the tool site, the finger pads that hold a grasp, and the fingers' joints.
  Gains: kp 4500/4500/3500/3500/2000/2000/2000, kv = kp / 10 (see ../../../docs/robots.md); the
  actuators' force ranges are the data sheet's torques, the finger force the Franka Hand's 70 N.
-->
<mujoco>
  <default>
    <default class="panda_pad">
      <!-- the contact settings that make grasps hold (elliptic cones and impratio are in the scenes) -->
      <geom type="box" condim="4" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.95 0.99 0.001"
            priority="1" contype="1" conaffinity="1" group="3" density="0" rgba="0.25 0.25 0.25 1"/>
    </default>
    <default class="panda_finger_body">
      <geom type="box" contype="2" conaffinity="1" group="3" density="0" rgba="0.3 0.3 0.3 1"/>
    </default>
  </default>
  <worldbody>
    <attach body="panda_hand_tcp">
      <site name="tool" size="0.006" rgba="1 0.2 0.2 1" group="4"/>
    </attach>
    <!-- each finger: the URDF's collision boxes (its screw mount and diagonal), and its rubber tip as
         the pad, inner face at the joint's position (the tips meet at 0) -->
    <attach body="panda_leftfinger">
      <geom name="left_mount" class="panda_finger_body" size="0.011 0.0075 0.01" pos="0 0.0185 0.011"/>
      <geom name="left_finger" class="panda_finger_body" size="0.00875 0.0035 0.01175" pos="0 0.0159 0.02835"
            euler="0.5235987755982988 0 0"/>
      <geom name="left_pad" class="panda_pad" size="0.00875 0.0076 0.00925" pos="0 0.0076 0.04525"/>
    </attach>
    <attach body="panda_rightfinger">
      <geom name="right_mount" class="panda_finger_body" size="0.011 0.0075 0.01" pos="0 -0.0185 0.011"/>
      <geom name="right_finger" class="panda_finger_body" size="0.00875 0.0035 0.01175" pos="0 -0.0159 0.02835"
            euler="-0.5235987755982988 0 0"/>
      <geom name="right_pad" class="panda_pad" size="0.00875 0.0076 0.00925" pos="0 -0.0076 0.04525"/>
    </attach>
    <edit joint="panda_finger_joint1" armature="0.01" damping="2"/>
    <edit joint="panda_finger_joint2" armature="0.01" damping="2"/>
  </worldbody>
  <actuator>
    <position name="actuator1" joint="panda_joint1" kp="4500" kv="450" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator2" joint="panda_joint2" kp="4500" kv="450" ctrlrange="-1.7628 1.7628" forcerange="-87 87"/>
    <position name="actuator3" joint="panda_joint3" kp="3500" kv="350" ctrlrange="-2.8973 2.8973" forcerange="-87 87"/>
    <position name="actuator4" joint="panda_joint4" kp="3500" kv="350" ctrlrange="-3.0718 -0.0698" forcerange="-87 87"/>
    <position name="actuator5" joint="panda_joint5" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="actuator6" joint="panda_joint6" kp="2000" kv="200" ctrlrange="-0.0175 3.7525" forcerange="-12 12"/>
    <position name="actuator7" joint="panda_joint7" kp="2000" kv="200" ctrlrange="-2.8973 2.8973" forcerange="-12 12"/>
    <position name="finger_actuator1" joint="panda_finger_joint1" kp="1000" kv="20" ctrlrange="0 0.04" forcerange="-70 70"/>
    <position name="finger_actuator2" joint="panda_finger_joint2" kp="1000" kv="20" ctrlrange="0 0.04" forcerange="-70 70"/>
  </actuator>
</mujoco>
