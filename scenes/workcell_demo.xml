<!--
  The built-in default scene: three 4 cm cubes and two places, for demos and tests of pick,
  place and handover.

  Names and conventions: scenes/SCENES.md. Parts: block_red, block_green, block_blue.
-->
<mujoco model="workcell_demo">
  <include file="robots/panda.xml"/>
  <include file="common/workcell.xml"/>
  <include file="common/head.xml"/>

  <worldbody>
    <!-- where the person's hand waits for a part (the part held above the palm) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <body name="block_red" pos="0.45 -0.12 0.02">
      <freejoint name="block_red"/>
      <geom name="block_red" class="part" type="box" size="0.02 0.02 0.02" mass="0.09" rgba="0.85 0.15 0.12 1"/>
      <site name="block_red_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_green" pos="0.45 0 0.02">
      <freejoint name="block_green"/>
      <geom name="block_green" class="part" type="box" size="0.02 0.02 0.02" mass="0.09" rgba="0.15 0.7 0.2 1"/>
      <site name="block_green_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_blue" pos="0.45 0.12 0.02">
      <freejoint name="block_blue"/>
      <geom name="block_blue" class="part" type="box" size="0.02 0.02 0.02" mass="0.09" rgba="0.15 0.3 0.85 1"/>
      <site name="block_blue_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>

    <site name="place_a" class="place" pos="0.6 -0.22 0"/>
    <site name="place_b" class="place" pos="0.6 0.22 0"/>
  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_block_red" body1="person_hand" body2="block_red" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_green" body1="person_hand" body2="block_green" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_blue" body1="person_hand" body2="block_blue" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
