<!--
  eIRL (paper 002, learning to handle deviations from user preferences): heater, tray, ring
  and base are placed into a box. Fig. 5: step 1 the user puts the base in (heavy, only the
  user can do it), then the robot puts the heater, the tray and the ring, stacked in that
  order on the base. place_out_of_reach is where a deviation moves a part the robot cannot
  reach; place_person_side is where the person puts down a part they hand over.

  Names and conventions: scenes/SCENES.md. Parts: base, heater, tray, ring.
-->
<mujoco model="box_assembly">
  <include file="robots/panda/panda.xml"/>
  <include file="common/workcell.xml"/>

  <worldbody>
    <!-- the box: open at the top, inside 14 x 12 cm, floor top at z = 0.01, walls to z = 0.05 -->
    <geom name="box_bottom" class="fixture" type="box" size="0.08 0.07 0.005" pos="0.47 -0.24 0.005" rgba="0.55 0.42 0.3 1"/>
    <geom name="box_wall_near" class="fixture" type="box" size="0.005 0.07 0.02" pos="0.395 -0.24 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_far" class="fixture" type="box" size="0.005 0.07 0.02" pos="0.545 -0.24 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_left" class="fixture" type="box" size="0.07 0.005 0.02" pos="0.47 -0.175 0.03" rgba="0.6 0.47 0.34 1"/>
    <geom name="box_wall_right" class="fixture" type="box" size="0.07 0.005 0.02" pos="0.47 -0.305 0.03" rgba="0.6 0.47 0.34 1"/>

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

    <!-- inside the box, on its floor: the base goes here (step 1) -->
    <site name="place_box" class="place" pos="0.47 -0.24 0.01"/>
    <!-- on the base (step 2) -->
    <site name="place_heater" class="place" pos="0.47 -0.24 0.035"/>
    <!-- on the heater (step 3) -->
    <site name="place_tray" class="place" pos="0.47 -0.24 0.065"/>
    <!-- on the tray (step 4) -->
    <site name="place_ring" class="place" pos="0.47 -0.24 0.085"/>
    <!-- out of the robot's reach (deviation: object out of reach) -->
    <site name="place_out_of_reach" class="place" pos="1.05 -0.25 0"/>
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
