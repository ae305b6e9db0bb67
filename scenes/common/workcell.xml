<!--
  The workcell every task scene includes (a fragment: its sections are merged into the scene).

  World frame: the robot's base (link0 of robots/panda/panda.xml) is at the origin, standing on
  the table top, which is the plane z = 0; the robot faces +x. The person stands across the
  table at x = 1.45, facing -x. Units: m, kg, rad (the robot file sets angle="radian").

  What is here (names other code relies on, see scenes/SCENES.md):
    - physics options (timestep 0.002, implicitfast, elliptic cones, impratio 10: grasps hold)
    - table (geom "table", top at z = 0), floor at z = -0.75, lights, video cameras
      "overview" and "top"
    - the simulated person: static torso/head/legs (non-colliding), the mocap hand
      "person_hand" (palm "person_palm", site "person_hand_site"), sites "person_rest" and
      "handover_region"
    - a pan-tilt head for gaze: joints/actuators "head_pan" and "head_tilt", gaze axis = +x of
      site "head_gaze", camera "head_camera" along that axis; a face of geoms "head_mouth_1..5"
      and "head_brow_left/right" that scenes/face.py shapes into an expression
    - default classes for the scenes: "part", "part_deco", "fixture", "grasp", "place", "target"
-->
<mujoco>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="960" azimuth="-60" elevation="-25"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.3 0.3 0.3" specular="0.1 0.1 0.1"/>
    <map znear="0.01" zfar="30"/>
  </visual>

  <asset>
    <texture name="wc_sky" type="skybox" builtin="gradient" rgb1="0.62 0.72 0.84" rgb2="0.1 0.12 0.16"
             width="256" height="256"/>
    <texture name="wc_floor" type="2d" builtin="checker" rgb1="0.32 0.34 0.36" rgb2="0.26 0.28 0.3"
             width="256" height="256" mark="edge" markrgb="0.2 0.2 0.2"/>
    <material name="wc_floor" texture="wc_floor" texrepeat="8 8" texuniform="true" reflectance="0.05"/>
    <texture name="wc_table" type="2d" builtin="checker" rgb1="0.78 0.7 0.58" rgb2="0.74 0.66 0.54"
             width="256" height="256"/>
    <material name="wc_table" texture="wc_table" texrepeat="16 16" texuniform="true" reflectance="0.02"/>
    <material name="wc_skin" rgba="0.87 0.7 0.58 1"/>
    <material name="wc_cloth" rgba="0.25 0.38 0.6 1"/>
    <material name="wc_trousers" rgba="0.2 0.2 0.25 1"/>
    <material name="wc_metal" rgba="0.45 0.47 0.5 1" specular="0.6" shininess="0.6"/>
  </asset>

  <default>
    <!-- a part: a free body's colliding geoms (wood-like contact; give mass or density) -->
    <default class="part">
      <geom contype="1" conaffinity="1" condim="4" friction="0.9 0.01 0.001" group="0"/>
    </default>
    <!-- decoration on a part (letters, holes): never collides, weighs nothing -->
    <default class="part_deco">
      <geom contype="0" conaffinity="0" mass="0" group="1" rgba="0.1 0.1 0.1 1"/>
    </default>
    <!-- static scene furniture that parts rest on or against (box walls, cups) -->
    <default class="fixture">
      <geom contype="1" conaffinity="1" condim="3" friction="0.9 0.01 0.001" group="0"/>
    </default>
    <!-- where the tool point goes for a top-down grasp: z points down (the tool's approach
         axis), y is the closing direction of the fingers -->
    <default class="grasp">
      <site type="sphere" size="0.005" group="4" rgba="1 0.5 0 0.6"/>
    </default>
    <!-- a place on a support surface: where a placed part's bottom centre lands -->
    <default class="place">
      <site type="cylinder" size="0.02 0.0008" group="4" rgba="0.1 0.8 0.2 0.5"/>
    </default>
    <!-- a pointing / gaze target -->
    <default class="target">
      <site type="sphere" size="0.006" group="4" rgba="0.9 0.1 0.9 0.6"/>
    </default>
    <default class="wc_visual">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="0.6 -0.8 2.5" dir="-0.1 0.35 -1" directional="true" diffuse="0.45 0.45 0.45"
           specular="0.1 0.1 0.1" castshadow="true"/>
    <light name="fill" pos="-0.6 0.8 2.0" dir="0.4 -0.3 -1" directional="true" diffuse="0.25 0.25 0.25"
           specular="0 0 0" castshadow="false"/>

    <geom name="floor" type="plane" size="4 4 0.05" pos="0 0 -0.75" material="wc_floor"
          contype="1" conaffinity="1"/>

    <!-- the table: top surface exactly at z = 0, x in [-0.3, 1.3], y in [-0.8, 0.8] -->
    <geom name="table" type="box" size="0.8 0.8 0.025" pos="0.5 0 -0.025" material="wc_table"
          contype="1" conaffinity="1" condim="3" friction="0.9 0.01 0.001"/>
    <geom name="table_leg_1" class="wc_visual" type="box" size="0.03 0.03 0.3625" pos="-0.25 -0.75 -0.3875" rgba="0.4 0.3 0.22 1"/>
    <geom name="table_leg_2" class="wc_visual" type="box" size="0.03 0.03 0.3625" pos="-0.25 0.75 -0.3875" rgba="0.4 0.3 0.22 1"/>
    <geom name="table_leg_3" class="wc_visual" type="box" size="0.03 0.03 0.3625" pos="1.25 -0.75 -0.3875" rgba="0.4 0.3 0.22 1"/>
    <geom name="table_leg_4" class="wc_visual" type="box" size="0.03 0.03 0.3625" pos="1.25 0.75 -0.3875" rgba="0.4 0.3 0.22 1"/>

    <!-- the person, standing across the table at x = 1.45, facing -x (static, non-colliding) -->
    <geom name="person_torso" class="wc_visual" type="capsule" size="0.15" fromto="1.45 0 0.05 1.45 0 0.5"
          material="wc_cloth"/>
    <geom name="person_shoulders" class="wc_visual" type="capsule" size="0.06" fromto="1.45 -0.2 0.55 1.45 0.2 0.55"
          material="wc_cloth"/>
    <geom name="person_neck" class="wc_visual" type="cylinder" size="0.045 0.04" pos="1.45 0 0.64" material="wc_skin"/>
    <geom name="person_head" class="wc_visual" type="sphere" size="0.1" pos="1.45 0 0.76" material="wc_skin"/>
    <geom name="person_eye_left" class="wc_visual" type="sphere" size="0.012" pos="1.36 0.035 0.78" rgba="0.1 0.1 0.1 1"/>
    <geom name="person_eye_right" class="wc_visual" type="sphere" size="0.012" pos="1.36 -0.035 0.78" rgba="0.1 0.1 0.1 1"/>
    <geom name="person_leg_left" class="wc_visual" type="capsule" size="0.07" fromto="1.45 0.09 0.0 1.45 0.09 -0.7"
          material="wc_trousers"/>
    <geom name="person_leg_right" class="wc_visual" type="capsule" size="0.07" fromto="1.45 -0.09 0.0 1.45 -0.09 -0.7"
          material="wc_trousers"/>
    <geom name="person_arm_left" class="wc_visual" type="capsule" size="0.045" fromto="1.45 -0.24 0.52 1.43 -0.26 0.1"
          material="wc_cloth"/>

    <!-- the person's (right) hand: a mocap body the world moves. The palm never pushes parts
         (contype 0 conaffinity 0); a part is taken by activating the weld person_grasp_<part>
         of the scene. The hand's origin, site person_hand_site, is the palm centre. -->
    <body name="person_hand" mocap="true" pos="1.0 0.15 0.05">
      <site name="person_hand_site" type="sphere" size="0.008" group="4" rgba="1 0.3 0.3 0.6"/>
      <geom name="person_palm" type="box" size="0.04 0.05 0.0125" contype="0" conaffinity="0" density="0"
            material="wc_skin"/>
      <geom name="person_finger_1" class="wc_visual" type="capsule" size="0.009" fromto="-0.04 -0.036 0.002 -0.085 -0.036 0.012" material="wc_skin"/>
      <geom name="person_finger_2" class="wc_visual" type="capsule" size="0.009" fromto="-0.04 -0.012 0.002 -0.092 -0.012 0.012" material="wc_skin"/>
      <geom name="person_finger_3" class="wc_visual" type="capsule" size="0.009" fromto="-0.04 0.012 0.002 -0.088 0.012 0.012" material="wc_skin"/>
      <geom name="person_finger_4" class="wc_visual" type="capsule" size="0.008" fromto="-0.04 0.036 0.002 -0.078 0.036 0.012" material="wc_skin"/>
      <geom name="person_thumb" class="wc_visual" type="capsule" size="0.01" fromto="0.0 -0.05 0.0 -0.04 -0.075 0.012" material="wc_skin"/>
      <geom name="person_forearm" class="wc_visual" type="capsule" size="0.035" fromto="0.045 0 0 0.32 0.02 0.12" material="wc_cloth"/>
    </body>
    <!-- the hand's rest pose, and where it waits for a part (the part held above the palm) -->
    <site name="person_rest" type="sphere" size="0.012" pos="1.0 0.15 0.05" group="4" rgba="0.3 0.3 1 0.4"/>
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>

    <!-- pan-tilt head on a post at (-0.15, 0.35): the gaze axis is +x of site head_gaze, at the
         head's centre (-0.15, 0.35, 0.61) (pan about z, then tilt about the pan body's y: a
         positive tilt looks down) -->
    <geom name="head_post_foot" class="wc_visual" type="cylinder" size="0.06 0.006" pos="-0.15 0.35 0.006" material="wc_metal"/>
    <geom name="head_post" class="wc_visual" type="cylinder" size="0.015 0.27" pos="-0.15 0.35 0.28" material="wc_metal"/>
    <body name="head_pan" pos="-0.15 0.35 0.55" gravcomp="1">
      <joint name="head_pan" type="hinge" axis="0 0 1" range="-2.6 2.6" armature="0.005" damping="0.05"/>
      <inertial pos="0 0 0.01" mass="0.25" diaginertia="2e-4 2e-4 2e-4"/>
      <geom name="head_neck" class="wc_visual" type="cylinder" size="0.025 0.02" pos="0 0 0.01" material="wc_metal"/>
      <body name="head_tilt" pos="0 0 0.06" gravcomp="1">
        <joint name="head_tilt" type="hinge" axis="0 1 0" range="-1.2 1.2" armature="0.005" damping="0.05"/>
        <inertial pos="0 0 0" mass="0.4" diaginertia="9e-4 1.1e-3 1.4e-3"/>
        <geom name="head_shell" class="wc_visual" type="box" size="0.045 0.07 0.04" rgba="0.85 0.85 0.88 1"/>
        <geom name="head_face" class="wc_visual" type="box" size="0.002 0.06 0.032" pos="0.046 0 0" rgba="0.1 0.12 0.15 1"/>
        <geom name="head_eye_left" class="wc_visual" type="sphere" size="0.011" pos="0.046 0.025 0.005" rgba="0.3 0.8 1 1"/>
        <geom name="head_eye_right" class="wc_visual" type="sphere" size="0.011" pos="0.046 -0.025 0.005" rgba="0.3 0.8 1 1"/>
        <!-- the face (scenes/face.py moves these to show an expression): a mouth of five segments
             and two brows, drawn in front of the face plate -->
        <geom name="head_mouth_1" class="wc_visual" type="box" size="0.0015 0.0052 0.0022" pos="0.0485 -0.02 -0.017" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_mouth_2" class="wc_visual" type="box" size="0.0015 0.0052 0.0022" pos="0.0485 -0.01 -0.017" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_mouth_3" class="wc_visual" type="box" size="0.0015 0.0052 0.0022" pos="0.0485 0 -0.017" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_mouth_4" class="wc_visual" type="box" size="0.0015 0.0052 0.0022" pos="0.0485 0.01 -0.017" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_mouth_5" class="wc_visual" type="box" size="0.0015 0.0052 0.0022" pos="0.0485 0.02 -0.017" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_brow_left" class="wc_visual" type="box" size="0.0015 0.012 0.0018" pos="0.0485 0.025 0.022" rgba="0.95 0.95 0.95 1"/>
        <geom name="head_brow_right" class="wc_visual" type="box" size="0.0015 0.012 0.0018" pos="0.0485 -0.025 0.022" rgba="0.95 0.95 0.95 1"/>
        <!-- the gaze frame sits where the pan and tilt axes cross, so that for a target at (dx, dy, dz)
             from it, pan = atan2(dy, dx) and tilt = atan2(-dz, hypot(dx, dy)) exactly -->
        <site name="head_gaze" type="box" size="0.06 0.002 0.002" pos="0 0 0" group="4" rgba="0.3 0.8 1 0.8"/>
        <!-- cameras look along their -z: xyaxes makes -z = +x of the body, up = +z -->
        <camera name="head_camera" pos="0.05 0 0.005" xyaxes="0 -1 0 0 0 1" fovy="60"/>
      </body>
    </body>

    <!-- video cameras -->
    <camera name="overview" pos="-0.1 -1.45 1.0" xyaxes="0.8872 -0.4614 0 0.2130 0.4096 0.8870" fovy="55"/>
    <camera name="top" pos="0.55 0 2.3" xyaxes="0 -1 0 1 0 0" fovy="45"/>
  </worldbody>

  <actuator>
    <position name="head_pan" joint="head_pan" kp="20" kv="1.2" ctrlrange="-2.6 2.6" forcerange="-10 10"/>
    <position name="head_tilt" joint="head_tilt" kp="20" kv="1.2" ctrlrange="-1.2 1.2" forcerange="-10 10"/>
  </actuator>
</mujoco>
