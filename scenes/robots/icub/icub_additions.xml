<!--
  What the iCub's URDF does not say, merged into MuJoCo's model of it (hrc.skills.motion.robot_build).

  - The head: the neck's yaw and pitch are the scene's head_pan and head_tilt (the pitch's axis
    turned so that a positive tilt looks down, as the workcell's head does); the neck's roll is
    held straight. The URDF's eyes do not move; two eyes that tilt together (eyes_tilt, +-30
    degrees, the iCub's) are added in front of them, carrying the gaze site and the head camera
    (the iCub's cameras are its eyes): hrc.scenes.head gives the eyes the tilt the neck cannot.
  - The face of paper 003's Table I: the iCub shows its expressions with red LEDs behind the face
    cover, a mouth and two eyebrows; here a mouth of five segments and two brows in front of the
    cover, which hrc.scenes.face moves (the same names as the workcell head's face).
  - The right hand: the URDF has no finger joints (the real hand has nine); a thumb and an index
    finger that pinch across the palm are added, 10 g each, so that the iCub can hold what the
    other robots hold; the shipped tree only points with it.
  - Position actuators on every joint (the left arm held hanging); force ranges are the URDF's
    efforts, kv = kp / 10 (the wrists' kp is low: their motors give 0.45-0.65 Nm).
-->
<mujoco>
  <asset>
    <material name="icub_led" rgba="1 0.18 0.08 1" emission="1"/>
  </asset>
  <default>
    <default class="icub_face">
      <geom type="box" contype="0" conaffinity="0" group="2" density="0" material="icub_led"/>
    </default>
    <default class="icub_pad">
      <geom type="box" condim="4" friction="1.5 0.02 0.002" solref="0.01 1" solimp="0.95 0.99 0.001"
            priority="1" contype="1" conaffinity="1" group="3" density="0" rgba="0.3 0.3 0.35 1"/>
    </default>
  </default>
  <worldbody>
    <edit joint="neck_yaw" name="head_pan" armature="0.01"/>
    <edit joint="neck_pitch" name="head_tilt" axis="0 -1 0" range="-0.523599 0.698132" armature="0.01"/>
    <edit joint="neck_roll" armature="0.01"/>
    <!-- the torso leans a little into a gesture, not a contortion: ranges well inside the URDF's -->
    <edit joint="torso_pitch" range="-0.05 0.4"/>
    <edit joint="torso_roll" range="-0.15 0.15"/>
    <edit joint="torso_yaw" range="-0.5 0.5"/>
    <!-- the face frame: x forward, y to the iCub's left, z up, at the height of the eyes -->
    <attach body="head">
      <body name="icub_face" pos="0 -0.107 0" quat="0 0 0.7071067811865476 -0.7071067811865476">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>
        <!-- the eyes tilt together (the iCub's eyes: +-30 degrees), carrying the gaze and the camera -->
        <body name="icub_eyes" pos="0.062 0 0">
          <joint name="eyes_tilt" type="hinge" axis="0 1 0" range="-0.52 0.52" armature="0.0005" damping="0.01"/>
          <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
          <geom name="icub_eye_left" type="sphere" size="0.0125" pos="0 0.034 0" contype="0" conaffinity="0"
                group="2" density="0" rgba="0.95 0.95 0.95 1"/>
          <geom name="icub_eye_right" type="sphere" size="0.0125" pos="0 -0.034 0" contype="0" conaffinity="0"
                group="2" density="0" rgba="0.95 0.95 0.95 1"/>
          <geom name="icub_pupil_left" type="sphere" size="0.006" pos="0.009 0.034 0" contype="0" conaffinity="0"
                group="2" density="0" rgba="0.05 0.05 0.08 1"/>
          <geom name="icub_pupil_right" type="sphere" size="0.006" pos="0.009 -0.034 0" contype="0" conaffinity="0"
                group="2" density="0" rgba="0.05 0.05 0.08 1"/>
          <site name="head_gaze" type="box" size="0.06 0.002 0.002" pos="0 0 0" group="4" rgba="0.3 0.8 1 0.8"/>
          <!-- cameras look along their -z: xyaxes makes -z = +x of the eyes, up = +z -->
          <camera name="head_camera" pos="0.015 0 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>
        </body>
        <geom name="head_mouth_1" class="icub_face" size="0.0015 0.0052 0.0022" pos="0.104 -0.02 -0.048"/>
        <geom name="head_mouth_2" class="icub_face" size="0.0015 0.0052 0.0022" pos="0.106 -0.01 -0.048"/>
        <geom name="head_mouth_3" class="icub_face" size="0.0015 0.0052 0.0022" pos="0.107 0 -0.048"/>
        <geom name="head_mouth_4" class="icub_face" size="0.0015 0.0052 0.0022" pos="0.106 0.01 -0.048"/>
        <geom name="head_mouth_5" class="icub_face" size="0.0015 0.0052 0.0022" pos="0.104 0.02 -0.048"/>
        <geom name="head_brow_left" class="icub_face" size="0.0015 0.013 0.0018" pos="0.098 0.034 0.032"/>
        <geom name="head_brow_right" class="icub_face" size="0.0015 0.013 0.0018" pos="0.098 -0.034 0.032"/>
      </body>
    </attach>
    <!-- the pinch: x out of the hand, the fingers close along its z (the axis after the approach axis) -->
    <attach body="r_hand">
      <site name="tool" pos="0.085 0 0" size="0.006" rgba="1 0.2 0.2 1" group="4"/>
      <body name="r_index" pos="0.085 0 0">
        <joint name="r_index_joint" type="slide" axis="0 0 1" range="0 0.02" armature="0.001" damping="0.5"/>
        <inertial pos="0 0 0.006" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
        <geom type="capsule" size="0.006" fromto="-0.035 0 0.008 0.012 0 0.008" contype="0" conaffinity="0"
              group="2" density="0" rgba="0.45 0.47 0.55 1"/>
        <geom name="r_index_pad" class="icub_pad" size="0.01 0.007 0.002" pos="0 0 0.002"/>
      </body>
      <body name="r_thumb" pos="0.085 0 0">
        <joint name="r_thumb_joint" type="slide" axis="0 0 -1" range="0 0.02" armature="0.001" damping="0.5"/>
        <inertial pos="0 0 -0.006" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
        <geom type="capsule" size="0.006" fromto="-0.03 0 -0.008 0.008 0 -0.008" contype="0" conaffinity="0"
              group="2" density="0" rgba="0.45 0.47 0.55 1"/>
        <geom name="r_thumb_pad" class="icub_pad" size="0.01 0.007 0.002" pos="0 0 -0.002"/>
      </body>
    </attach>
  </worldbody>
  <contact>
    <!-- the waist stands at the table top: the lower torso is inside the table's volume, as the
         real one stands in front of its table -->
    <exclude body1="world" body2="torso_1"/>
    <exclude body1="world" body2="torso_2"/>
  </contact>
  <actuator>
    <position name="torso_pitch" joint="torso_pitch" kp="2000" kv="200" ctrlrange="-0.05 0.4" forcerange="-36 36"/>
    <position name="torso_roll" joint="torso_roll" kp="2000" kv="200" ctrlrange="-0.15 0.15" forcerange="-80 80"/>
    <position name="torso_yaw" joint="torso_yaw" kp="2000" kv="200" ctrlrange="-0.5 0.5" forcerange="-80 80"/>
    <position name="r_shoulder_pitch" joint="r_shoulder_pitch" kp="1000" kv="100" ctrlrange="-1.65806 0.0872665" forcerange="-84 84"/>
    <position name="r_shoulder_roll" joint="r_shoulder_roll" kp="1000" kv="100" ctrlrange="0 2.80649" forcerange="-84 84"/>
    <position name="r_shoulder_yaw" joint="r_shoulder_yaw" kp="500" kv="50" ctrlrange="-0.645772 1.74533" forcerange="-34 34"/>
    <position name="r_elbow" joint="r_elbow" kp="300" kv="30" ctrlrange="0.0959931 1.85005" forcerange="-20 20"/>
    <position name="r_wrist_prosup" joint="r_wrist_prosup" kp="20" kv="2" ctrlrange="-0.872665 0.872665" forcerange="-0.45 0.45"/>
    <position name="r_wrist_pitch" joint="r_wrist_pitch" kp="20" kv="2" ctrlrange="-1.13446 0.174533" forcerange="-0.65 0.65"/>
    <position name="r_wrist_yaw" joint="r_wrist_yaw" kp="20" kv="2" ctrlrange="-0.436332 0.436332" forcerange="-0.65 0.65"/>
    <position name="r_index" joint="r_index_joint" kp="200" kv="5" ctrlrange="0 0.02" forcerange="-10 10"/>
    <position name="r_thumb" joint="r_thumb_joint" kp="200" kv="5" ctrlrange="0 0.02" forcerange="-10 10"/>
    <position name="head_pan" joint="head_pan" kp="20" kv="1.5" ctrlrange="-0.959931 0.959931" forcerange="-20 20"/>
    <position name="head_tilt" joint="head_tilt" kp="20" kv="1.5" ctrlrange="-0.523599 0.698132" forcerange="-20 20"/>
    <position name="eyes_tilt" joint="eyes_tilt" kp="2" kv="0.05" ctrlrange="-0.52 0.52" forcerange="-1 1"/>
    <position name="head_roll" joint="neck_roll" kp="20" kv="1.5" ctrlrange="-1.22173 1.0472" forcerange="-20 20"/>
    <position name="l_shoulder_pitch" joint="l_shoulder_pitch" kp="300" kv="30" ctrlrange="-1.65806 0.0872665" forcerange="-84 84"/>
    <position name="l_shoulder_roll" joint="l_shoulder_roll" kp="300" kv="30" ctrlrange="0 2.80649" forcerange="-84 84"/>
    <position name="l_shoulder_yaw" joint="l_shoulder_yaw" kp="300" kv="30" ctrlrange="-0.645772 1.74533" forcerange="-34 34"/>
    <position name="l_elbow" joint="l_elbow" kp="200" kv="20" ctrlrange="0.0959931 1.85005" forcerange="-20 20"/>
    <position name="l_wrist_prosup" joint="l_wrist_prosup" kp="10" kv="1" ctrlrange="-0.872665 0.872665" forcerange="-0.45 0.45"/>
    <position name="l_wrist_pitch" joint="l_wrist_pitch" kp="10" kv="1" ctrlrange="-1.13446 0.174533" forcerange="-0.65 0.65"/>
    <position name="l_wrist_yaw" joint="l_wrist_yaw" kp="10" kv="1" ctrlrange="-0.436332 0.436332" forcerange="-0.65 0.65"/>
  </actuator>
</mujoco>
