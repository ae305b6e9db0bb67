<!--
  MRLC (paper 004, multimodal RL human-robot collaboration): the robot and the person build a
  Jenga tower. Twelve blocks (1.5 x 2.5 x 7.5 cm, wood 600 kg/m^3, about 17 g) lie flat in the
  pile area on the robot's side (+y), long side along x. Each body is turned 90 degrees about
  z so that its y axis (the grasp axis) is the block's 7.5 cm length: the fingers take a block
  by its ends and never come between two blocks of a tower layer. The tower is built at
  place_tower (skills/tower.py), blocks put aside go to place_aside.

  Names and conventions: scenes/SCENES.md. Parts: jenga_1, jenga_2, jenga_3, jenga_4, jenga_5, jenga_6, jenga_7, jenga_8, jenga_9, jenga_10, jenga_11, jenga_12.
-->
<mujoco model="jenga">
  <include file="robots/xarm7.xml"/>
  <include file="common/workcell.xml"/>
  <include file="common/head.xml"/>

  <!-- the robot and the person face each other across a Jenga-sized table (Sec. 4.2: "in a
       face-to-face position"): the person stands at x = 1.1, where both reach the tower and the
       pile; the workcell's 1.45 m puts the tower 0.95 m from them, a 70 degree lean -->
  <custom>
    <numeric name="hrc_person_x" data="1.1"/>
  </custom>

  <worldbody>
    <!-- where the person's hand waits for a block: 0.52 m out, within the xArm 7's 0.7 m reach with a
         10 cm lift above it (the workcell's usual 0.62 m is not) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.52 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <body name="jenga_1" pos="0.4 0.1 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_1"/>
      <geom name="jenga_1" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.92 0.65596 0.598 1"/>
      <site name="jenga_1_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_2" pos="0.5 0.1 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_2"/>
      <geom name="jenga_2" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.92 0.81696 0.598 1"/>
      <site name="jenga_2_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_3" pos="0.6 0.1 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_3"/>
      <geom name="jenga_3" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.86204 0.92 0.598 1"/>
      <site name="jenga_3_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_4" pos="0.4 0.18 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_4"/>
      <geom name="jenga_4" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.70104 0.92 0.598 1"/>
      <site name="jenga_4_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_5" pos="0.5 0.18 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_5"/>
      <geom name="jenga_5" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.598 0.92 0.65596 1"/>
      <site name="jenga_5_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_6" pos="0.6 0.18 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_6"/>
      <geom name="jenga_6" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.598 0.92 0.81696 1"/>
      <site name="jenga_6_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_7" pos="0.4 0.26 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_7"/>
      <geom name="jenga_7" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.598 0.86204 0.92 1"/>
      <site name="jenga_7_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_8" pos="0.5 0.26 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_8"/>
      <geom name="jenga_8" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.598 0.70104 0.92 1"/>
      <site name="jenga_8_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_9" pos="0.6 0.26 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_9"/>
      <geom name="jenga_9" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.65596 0.598 0.92 1"/>
      <site name="jenga_9_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_10" pos="0.4 0.34 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_10"/>
      <geom name="jenga_10" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.81696 0.598 0.92 1"/>
      <site name="jenga_10_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_11" pos="0.5 0.34 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_11"/>
      <geom name="jenga_11" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.92 0.598 0.86204 1"/>
      <site name="jenga_11_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>
    <body name="jenga_12" pos="0.6 0.34 0.0075" quat="0.70710678 0 0 0.70710678">
      <freejoint name="jenga_12"/>
      <geom name="jenga_12" class="part" type="box" size="0.0125 0.0375 0.0075" density="600" rgba="0.92 0.598 0.70104 1"/>
      <site name="jenga_12_grasp" class="grasp" pos="0 0 0.0075" quat="0 1 0 0"/>
    </body>

    <!-- the tower is built here -->
    <site name="place_tower" class="place" pos="0.5 -0.2 0"/>
    <!-- blocks put aside (intention 5) -->
    <site name="place_aside" class="place" pos="0.36 -0.4 0"/>
  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_jenga_1" body1="person_hand" body2="jenga_1" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_2" body1="person_hand" body2="jenga_2" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_3" body1="person_hand" body2="jenga_3" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_4" body1="person_hand" body2="jenga_4" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_5" body1="person_hand" body2="jenga_5" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_6" body1="person_hand" body2="jenga_6" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_7" body1="person_hand" body2="jenga_7" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_8" body1="person_hand" body2="jenga_8" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_9" body1="person_hand" body2="jenga_9" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_10" body1="person_hand" body2="jenga_10" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_11" body1="person_hand" body2="jenga_11" active="false" solref="0.005 1"/>
    <weld name="person_grasp_jenga_12" body1="person_hand" body2="jenga_12" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
