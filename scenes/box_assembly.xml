<!--
  eIRL (paper 002, learning to handle deviations from user preferences): heater, tray, ring
  and base are placed into a box. Fig. 5: step 1 the user puts the base in (heavy, only the
  user can do it), then the robot puts the heater, the tray and the ring in, in that order,
  each on its own spot of the box floor (so a deviation handling action can change the
  order). place_out_of_reach is where a deviation moves a part the robot cannot reach;
  place_person_side is where the person puts down a part they hand over.

  Names and conventions: scenes/SCENES.md. Parts: base, heater, tray, ring.
-->
<mujoco model="box_assembly">
  <include file="robots/ur10.xml"/>
  <include file="common/workcell.xml"/>
  <include file="common/head.xml"/>

  <worldbody>
    <!-- where the person's hand waits for a part (the part held above the palm) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <!-- the box: open at the top, inside 27 x 24 cm (x in [0.34, 0.61], y in [-0.36, -0.12]),
         floor top at z = 0.01, walls 1 cm thick up to z = 0.05. Each part has its own spot on
         the floor (a 2 x 2 grid, rows x = 0.41 and 0.54, columns y = -0.19 and -0.29), so the
         steps can be done in any order: a part is at least 5 cm from its neighbours across the
         fingers' closing direction (y) and 3.5 cm along x, and the open fingers (4-5.2 cm either
         side of a part's centre along y, +-1 cm along x) keep 1.8 cm from the walls and 2.3 cm
         from a neighbour -->
    <geom name="box_bottom" class="fixture" type="box" size="0.145 0.13 0.005" pos="0.475 -0.24 0.005" rgba="0.55 0.42 0.3 1"/>
    <geom name="box_wall_near" class="fixture" type="box" size="0.005 0.13 0.02" pos="0.335 -0.24 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_far" class="fixture" type="box" size="0.005 0.13 0.02" pos="0.615 -0.24 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_left" class="fixture" type="box" size="0.135 0.005 0.02" pos="0.475 -0.115 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_right" class="fixture" type="box" size="0.135 0.005 0.02" pos="0.475 -0.365 0.03" rgba="0.6 0.47 0.34 1"/>

    <!-- base: heavy metal plate (only the user places it) -->
    <body name="base" pos="0.44 0.06 0.0125">
      <freejoint name="base"/>
      <geom name="base" class="part" type="box" size="0.055 0.025 0.0125" mass="0.4" rgba="0.35 0.36 0.4 1"/>
      <site name="base_grasp" class="grasp" pos="0 0 0.0025" quat="0 1 0 0"/>
    </body>
    <!-- heater: a block -->
    <body name="heater" pos="0.44 0.22 0.015">
      <freejoint name="heater"/>
      <geom name="heater" class="part" type="box" size="0.045 0.025 0.015" mass="0.15" rgba="0.85 0.3 0.1 1"/>
      <site name="heater_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <!-- tray: 10 x 5 cm, 2 cm high (solid; the recess is drawn) -->
    <body name="tray" pos="0.6 0.06 0.01">
      <freejoint name="tray"/>
      <geom name="tray" class="part" type="box" size="0.05 0.025 0.01" mass="0.06" rgba="0.2 0.65 0.75 1"/>
      <geom name="tray_recess" class="part_deco" type="box" size="0.042 0.017 0.0005" pos="0 0 0.0103" rgba="0.12 0.45 0.55 1"/>
      <site name="tray_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>
    <!-- ring: 5 cm across, 2 cm high (solid; the bore is drawn) -->
    <body name="ring" pos="0.6 0.22 0.01">
      <freejoint name="ring"/>
      <geom name="ring" class="part" type="cylinder" size="0.025 0.01" mass="0.05" rgba="0.85 0.75 0.2 1"/>
      <geom name="ring_bore" class="part_deco" type="cylinder" size="0.012 0.0005" pos="0 0 0.0103" rgba="0.3 0.25 0.05 1"/>
      <site name="ring_grasp" class="grasp" pos="0 0 0.005" quat="0 1 0 0"/>
    </body>

    <!-- the parts' spots on the box floor (z = 0.01: a placed part's bottom rests there) -->
    <!-- the base (step 1, the person): far row, on the person's side -->
    <site name="place_box" class="place" pos="0.54 -0.19 0.01"/>
    <!-- the heater (step 2): far row, beside the base -->
    <site name="place_heater" class="place" pos="0.54 -0.29 0.01"/>
    <!-- the tray (step 3): near row, in front of the heater -->
    <site name="place_tray" class="place" pos="0.41 -0.29 0.01"/>
    <!-- the ring (step 4): near row, in front of the base -->
    <site name="place_ring" class="place" pos="0.41 -0.19 0.01"/>
    <!-- out of the robot's reach (deviation: object out of reach): 1.41 m from the base, past the
         UR10's 1.3 m; on the table's far corner, by the person -->
    <site name="place_out_of_reach" class="place" pos="1.25 -0.65 0"/>
    <!-- where the person puts down a part they hand over (reachable) -->
    <site name="place_person_side" class="place" pos="0.7 0.32 0"/>
  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_base" body1="person_hand" body2="base" active="false" solref="0.005 1"/>
    <weld name="person_grasp_heater" body1="person_hand" body2="heater" active="false" solref="0.005 1"/>
    <weld name="person_grasp_tray" body1="person_hand" body2="tray" active="false" solref="0.005 1"/>
    <weld name="person_grasp_ring" body1="person_hand" body2="ring" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
