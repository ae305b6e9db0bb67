<!--
  ERAO (paper 000, emotion-based robotic action optimisation): the robot hands birdhouse parts
  over on the person's voice request. The paper does not list the parts; this is a reduced-
  scale birdhouse kit of 8 wooden pieces (pine, 500 kg/m^3), 2 cm thick, lying flat, at
  most 5 cm wide across the closing direction (y).

  Names and conventions: scenes/SCENES.md. Parts: base, front_panel, back_panel, left_panel, right_panel, roof_left, roof_right, perch.
-->
<mujoco model="birdhouse">
  <include file="robots/panda.xml"/>
  <include file="common/workcell.xml"/>
  <include file="common/head.xml"/>

  <worldbody>
    <!-- where the person's hand waits for a part (the part held above the palm) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <!-- the floor of the birdhouse -->
    <body name="base" pos="0.43 -0.24 0.01">
      <freejoint name="base"/>
      <geom name="base" class="part" type="box" size="0.06 0.025 0.01" density="500" rgba="0.78 0.6 0.38 1"/>
      <site name="base_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- front wall, with the entrance hole -->
    <body name="front_panel" pos="0.43 -0.08 0.01">
      <freejoint name="front_panel"/>
      <geom name="front_panel" class="part" type="box" size="0.05 0.025 0.01" density="500" rgba="0.86 0.72 0.5 1"/>
      <geom name="front_panel_hole" class="part_deco" type="cylinder" size="0.014 0.0005" pos="-0.01 0 0.0103" rgba="0.12 0.08 0.05 1"/>
      <site name="front_panel_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- back wall -->
    <body name="back_panel" pos="0.43 0.08 0.01">
      <freejoint name="back_panel"/>
      <geom name="back_panel" class="part" type="box" size="0.05 0.025 0.01" density="500" rgba="0.74 0.56 0.34 1"/>
      <site name="back_panel_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- left side wall -->
    <body name="left_panel" pos="0.43 0.24 0.01">
      <freejoint name="left_panel"/>
      <geom name="left_panel" class="part" type="box" size="0.04 0.0225 0.01" density="500" rgba="0.92 0.78 0.55 1"/>
      <site name="left_panel_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- right side wall -->
    <body name="right_panel" pos="0.58 -0.24 0.01">
      <freejoint name="right_panel"/>
      <geom name="right_panel" class="part" type="box" size="0.04 0.0225 0.01" density="500" rgba="0.66 0.46 0.26 1"/>
      <site name="right_panel_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- roof, left half -->
    <body name="roof_left" pos="0.58 -0.08 0.01">
      <freejoint name="roof_left"/>
      <geom name="roof_left" class="part" type="box" size="0.065 0.025 0.01" density="500" rgba="0.62 0.22 0.16 1"/>
      <site name="roof_left_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- roof, right half -->
    <body name="roof_right" pos="0.58 0.08 0.01">
      <freejoint name="roof_right"/>
      <geom name="roof_right" class="part" type="box" size="0.065 0.025 0.01" density="500" rgba="0.72 0.3 0.2 1"/>
      <site name="roof_right_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- perch: a square hardwood dowel (a round one would roll) -->
    <body name="perch" pos="0.58 0.24 0.01">
      <freejoint name="perch"/>
      <geom name="perch" class="part" type="box" size="0.045 0.01 0.01" density="750" rgba="0.45 0.3 0.15 1"/>
      <site name="perch_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>

    <!-- where the robot puts a part down for the person (drop-off) -->
    <site name="place_assembly" class="place" pos="0.72 0 0"/>
    <!-- where a rejected (incorrect) part is put back -->
    <site name="place_return" class="place" pos="0.35 -0.42 0"/>

    <!-- where the person builds the birdhouse, board by board, in front of them (the paper's
         Fig. 4 (d): "the user continues assembly"): each site is the pose of its part's body in
         the finished birdhouse (scenes/person_build.py). A crib of flat boards around (1.10, 0),
         its front towards the person: the floor (base) along x; the front and back panels across
         its ends; the side panels on them, along x; each roof half on its side panel; the perch
         on the table in front. Each slot rests on the slots below it, so the person builds in
         the order they ask for the parts (a part asked for early waits by their side). -->
    <site name="build_base" pos="1.10 0 0.01" group="4" type="box" size="0.06 0.025 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_front_panel" pos="1.135 0 0.03" quat="0.70710678 0 0 0.70710678" group="4" type="box" size="0.05 0.025 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_back_panel" pos="1.065 0 0.03" quat="0.70710678 0 0 0.70710678" group="4" type="box" size="0.05 0.025 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_left_panel" pos="1.10 -0.0275 0.05" group="4" type="box" size="0.04 0.0225 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_right_panel" pos="1.10 0.0275 0.05" group="4" type="box" size="0.04 0.0225 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_roof_left" pos="1.10 -0.0255 0.07" group="4" type="box" size="0.065 0.025 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_roof_right" pos="1.10 0.0255 0.07" group="4" type="box" size="0.065 0.025 0.01" rgba="0.2 0.6 1 0.2"/>
    <site name="build_perch" pos="1.175 0 0.01" quat="0.70710678 0 0 0.70710678" group="4" type="box" size="0.045 0.01 0.01" rgba="0.2 0.6 1 0.2"/>
  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_base" body1="person_hand" body2="base" active="false" solref="0.005 1"/>
    <weld name="person_grasp_front_panel" body1="person_hand" body2="front_panel" active="false" solref="0.005 1"/>
    <weld name="person_grasp_back_panel" body1="person_hand" body2="back_panel" active="false" solref="0.005 1"/>
    <weld name="person_grasp_left_panel" body1="person_hand" body2="left_panel" active="false" solref="0.005 1"/>
    <weld name="person_grasp_right_panel" body1="person_hand" body2="right_panel" active="false" solref="0.005 1"/>
    <weld name="person_grasp_roof_left" body1="person_hand" body2="roof_left" active="false" solref="0.005 1"/>
    <weld name="person_grasp_roof_right" body1="person_hand" body2="roof_right" active="false" solref="0.005 1"/>
    <weld name="person_grasp_perch" body1="person_hand" body2="perch" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
