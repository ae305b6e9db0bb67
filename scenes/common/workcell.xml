<!--
  The workcell every task scene includes (a fragment: its sections are merged into the scene).

  World frame: the robot's base (link0 of robots/panda/panda.xml) is at the origin, standing on
  the table top, which is the plane z = 0; the robot faces +x. The person stands across the
  table at x = 1.45, facing -x (a scene's numeric hrc_person_x stands them elsewhere: the hand,
  its rest and the table's far edge move with them). Units: m, kg, rad (the robot file sets
  angle="radian").

  What is here (names other code relies on, see scenes/SCENES.md):
    - physics options (timestep 0.002, implicitfast, elliptic cones, impratio 10: grasps hold)
    - table (geom "table", top at z = 0), floor at z = -0.75, lights, video cameras
      "overview" and "top"
    - the simulated person (their body is added by scenes/person_model.py), the mocap hand
      "person_hand" (palm "person_palm", site "person_hand_site"), site "person_rest" (each
      scene has its site "handover_region", within reach of its robot)
    - (the robot's head is common/head.xml, a pan-tilt head on a post, which every scene but the
      iCub's includes: the iCub brings its own)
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

    <!-- the person stands across the table at x = 1.45, facing -x: their body is the human model
         of example-robot-data, which scene_spec (scenes/scene_names.py) adds to every scene with a
         person's hand (scenes/person_model.py; bodies, geoms and sites named person_*). -->

    <!-- the person's (right) hand's target: a mocap body the world moves; the body's right arm
         follows it (scenes/person_arm.py: its palm, site person_right_palm, is kept on this
         body's frame). A part is taken by activating the weld person_grasp_<part> of the scene.
         The origin, site person_hand_site, is the palm centre; the palm box person_palm says how
         thick the palm is (1.25 cm to its surface) and is not drawn (group 4, never collides). -->
    <body name="person_hand" mocap="true" pos="1.12 0.2 0.22">
      <site name="person_hand_site" type="sphere" size="0.008" group="4" rgba="1 0.3 0.3 0.6"/>
      <geom name="person_palm" type="box" size="0.04 0.05 0.0125" contype="0" conaffinity="0" density="0"
            group="4" rgba="0.87 0.7 0.58 0.3"/>
    </body>
    <!-- the hand's rest pose (where it waits for a part, handover_region, is the scene's: it lies
         within reach of the scene's robot) -->
    <site name="person_rest" type="sphere" size="0.012" pos="1.12 0.2 0.22" group="4" rgba="0.3 0.3 1 0.4"/>

    <!-- video cameras -->
    <camera name="overview" pos="-0.1 -1.45 1.0" xyaxes="0.8872 -0.4614 0 0.2130 0.4096 0.8870" fovy="55"/>
    <camera name="top" pos="0.55 0 2.3" xyaxes="0 -1 0 1 0 0" fovy="45"/>
  </worldbody>

</mujoco>
