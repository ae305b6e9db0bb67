<!--
  TLPC (paper 001, deep-Q teaching-learning-prediction-collaboration): fifteen wooden parts
  with letters on them; the user demonstrates orderings such as ROBOT and ROMOT and the robot
  fetches the predicted next part. The paper names only the letters R, O, B, T, M; its action
  space has 14 entries for 15 parts, read here as 14 letters with O twice (ROBOT has two O's),
  so the O blocks are block_O1 and block_O2; the other nine letters are a free choice.
  4.5 cm wooden cubes (pine, 500 kg/m^3, about 46 g), letters drawn on the top face, upright
  for the person across the table.

  Names and conventions: scenes/SCENES.md. Parts: block_R, block_O1, block_B, block_O2, block_T, block_M, block_A, block_C, block_E, block_H, block_I, block_L, block_N, block_S, block_U.
-->
<mujoco model="lettered_blocks">
  <include file="robots/panda.xml"/>
  <include file="common/workcell.xml"/>
  <include file="common/head.xml"/>

  <worldbody>
    <!-- where the person's hand waits for a part (the part held above the palm) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <body name="block_R" pos="0.4 -0.26 0.0225">
      <freejoint name="block_R"/>
      <geom name="block_R" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.9 0.495 0.495 1"/>
      <geom name="block_R_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_R_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 -0.013 0.004 0.0228"/>
      <geom name="block_R_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.004 0.0228 -0.0091 0.01 0.0228"/>
      <geom name="block_R_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.0091 0.01 0.0228 -0.0039 0.01 0.0228"/>
      <geom name="block_R_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.0039 0.01 0.0228 0 0.004 0.0228"/>
      <geom name="block_R_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="0 0.004 0.0228 0 -0.01 0.0228"/>
      <geom name="block_R_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="0 -0.001 0.0228 0.013 0.01 0.0228"/>
      <site name="block_R_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_O1" pos="0.4 -0.13 0.0225">
      <freejoint name="block_O1"/>
      <geom name="block_O1" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.9 0.657 0.495 1"/>
      <geom name="block_O1_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.004 0.0228 0.013 0.004 0.0228"/>
      <geom name="block_O1_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.004 0.0228 0.0065 0.01 0.0228"/>
      <geom name="block_O1_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 0.01 0.0228 -0.0065 0.01 0.0228"/>
      <geom name="block_O1_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.0065 0.01 0.0228 -0.013 0.004 0.0228"/>
      <geom name="block_O1_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.004 0.0228 -0.013 -0.004 0.0228"/>
      <geom name="block_O1_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.004 0.0228 -0.0065 -0.01 0.0228"/>
      <geom name="block_O1_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="-0.0065 -0.01 0.0228 0.0065 -0.01 0.0228"/>
      <geom name="block_O1_stroke_7" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 -0.01 0.0228 0.013 -0.004 0.0228"/>
      <site name="block_O1_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_B" pos="0.4 0 0.0225">
      <freejoint name="block_B"/>
      <geom name="block_B" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.9 0.819 0.495 1"/>
      <geom name="block_B_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_B_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 -0.013 0.004 0.0228"/>
      <geom name="block_B_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.004 0.0228 -0.00962 0.008 0.0228"/>
      <geom name="block_B_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.00962 0.008 0.0228 -0.00338 0.008 0.0228"/>
      <geom name="block_B_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.00338 0.008 0.0228 0 0.004 0.0228"/>
      <geom name="block_B_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="0 0.004 0.0228 0 -0.01 0.0228"/>
      <geom name="block_B_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="0 0.004 0.0228 0.00338 0.01 0.0228"/>
      <geom name="block_B_stroke_7" class="part_deco" type="capsule" size="0.0016" fromto="0.00338 0.01 0.0228 0.00962 0.01 0.0228"/>
      <geom name="block_B_stroke_8" class="part_deco" type="capsule" size="0.0016" fromto="0.00962 0.01 0.0228 0.013 0.005 0.0228"/>
      <geom name="block_B_stroke_9" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.005 0.0228 0.013 -0.01 0.0228"/>
      <site name="block_B_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_O2" pos="0.4 0.13 0.0225">
      <freejoint name="block_O2"/>
      <geom name="block_O2" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.819 0.9 0.495 1"/>
      <geom name="block_O2_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.004 0.0228 0.013 0.004 0.0228"/>
      <geom name="block_O2_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.004 0.0228 0.0065 0.01 0.0228"/>
      <geom name="block_O2_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 0.01 0.0228 -0.0065 0.01 0.0228"/>
      <geom name="block_O2_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.0065 0.01 0.0228 -0.013 0.004 0.0228"/>
      <geom name="block_O2_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.004 0.0228 -0.013 -0.004 0.0228"/>
      <geom name="block_O2_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.004 0.0228 -0.0065 -0.01 0.0228"/>
      <geom name="block_O2_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="-0.0065 -0.01 0.0228 0.0065 -0.01 0.0228"/>
      <geom name="block_O2_stroke_7" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 -0.01 0.0228 0.013 -0.004 0.0228"/>
      <site name="block_O2_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_T" pos="0.4 0.26 0.0225">
      <freejoint name="block_T"/>
      <geom name="block_T" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.657 0.9 0.495 1"/>
      <geom name="block_T_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 -0.013 0.01 0.0228"/>
      <geom name="block_T_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0 0.0228 0.013 0 0.0228"/>
      <site name="block_T_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_M" pos="0.5 -0.26 0.0225">
      <freejoint name="block_M"/>
      <geom name="block_M" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.9 0.495 1"/>
      <geom name="block_M_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_M_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 0.0013 0 0.0228"/>
      <geom name="block_M_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.0013 0 0.0228 -0.013 0.01 0.0228"/>
      <geom name="block_M_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.01 0.0228 0.013 0.01 0.0228"/>
      <site name="block_M_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_A" pos="0.5 -0.13 0.0225">
      <freejoint name="block_A"/>
      <geom name="block_A" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.9 0.657 1"/>
      <geom name="block_A_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 0 0.0228"/>
      <geom name="block_A_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0 0.0228 0.013 0.01 0.0228"/>
      <geom name="block_A_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.00208 -0.0056 0.0228 0.00208 0.0056 0.0228"/>
      <site name="block_A_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_C" pos="0.5 0 0.0225">
      <freejoint name="block_C"/>
      <geom name="block_C" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.9 0.819 1"/>
      <geom name="block_C_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.0078 0.01 0.0228 0.013 0.004 0.0228"/>
      <geom name="block_C_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.004 0.0228 0.013 -0.004 0.0228"/>
      <geom name="block_C_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.004 0.0228 0.0065 -0.01 0.0228"/>
      <geom name="block_C_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 -0.01 0.0228 -0.0065 -0.01 0.0228"/>
      <geom name="block_C_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.0065 -0.01 0.0228 -0.013 -0.004 0.0228"/>
      <geom name="block_C_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.004 0.0228 -0.013 0.004 0.0228"/>
      <geom name="block_C_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.004 0.0228 -0.0078 0.01 0.0228"/>
      <site name="block_C_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_E" pos="0.5 0.13 0.0225">
      <freejoint name="block_E"/>
      <geom name="block_E" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.819 0.9 1"/>
      <geom name="block_E_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.01 0.0228 0.013 -0.01 0.0228"/>
      <geom name="block_E_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_E_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 -0.013 0.01 0.0228"/>
      <geom name="block_E_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="0 -0.01 0.0228 0 0.005 0.0228"/>
      <site name="block_E_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_H" pos="0.5 0.26 0.0225">
      <freejoint name="block_H"/>
      <geom name="block_H" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.657 0.9 1"/>
      <geom name="block_H_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_H_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.01 0.0228 -0.013 0.01 0.0228"/>
      <geom name="block_H_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0 -0.01 0.0228 0 0.01 0.0228"/>
      <site name="block_H_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_I" pos="0.6 -0.26 0.0225">
      <freejoint name="block_I"/>
      <geom name="block_I" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.495 0.495 0.9 1"/>
      <geom name="block_I_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0 0.0228 -0.013 0 0.0228"/>
      <geom name="block_I_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.006 0.0228 0.013 0.006 0.0228"/>
      <geom name="block_I_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.006 0.0228 -0.013 0.006 0.0228"/>
      <site name="block_I_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_L" pos="0.6 -0.13 0.0225">
      <freejoint name="block_L"/>
      <geom name="block_L" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.657 0.495 0.9 1"/>
      <geom name="block_L_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 0.013 -0.01 0.0228"/>
      <geom name="block_L_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 0.013 0.01 0.0228"/>
      <site name="block_L_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_N" pos="0.6 0 0.0225">
      <freejoint name="block_N"/>
      <geom name="block_N" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.819 0.495 0.9 1"/>
      <geom name="block_N_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.01 0.0228 -0.013 -0.01 0.0228"/>
      <geom name="block_N_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 0.013 0.01 0.0228"/>
      <geom name="block_N_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.01 0.0228 -0.013 0.01 0.0228"/>
      <site name="block_N_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_S" pos="0.6 0.13 0.0225">
      <freejoint name="block_S"/>
      <geom name="block_S" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.9 0.495 0.819 1"/>
      <geom name="block_S_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="-0.0091 0.01 0.0228 -0.013 0.005 0.0228"/>
      <geom name="block_S_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 0.005 0.0228 -0.013 -0.005 0.0228"/>
      <geom name="block_S_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.005 0.0228 -0.00832 -0.01 0.0228"/>
      <geom name="block_S_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="-0.00832 -0.01 0.0228 -0.00312 -0.01 0.0228"/>
      <geom name="block_S_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="-0.00312 -0.01 0.0228 0 -0.006 0.0228"/>
      <geom name="block_S_stroke_5" class="part_deco" type="capsule" size="0.0016" fromto="0 -0.006 0.0228 0 0.006 0.0228"/>
      <geom name="block_S_stroke_6" class="part_deco" type="capsule" size="0.0016" fromto="0 0.006 0.0228 0.00312 0.01 0.0228"/>
      <geom name="block_S_stroke_7" class="part_deco" type="capsule" size="0.0016" fromto="0.00312 0.01 0.0228 0.00832 0.01 0.0228"/>
      <geom name="block_S_stroke_8" class="part_deco" type="capsule" size="0.0016" fromto="0.00832 0.01 0.0228 0.013 0.005 0.0228"/>
      <geom name="block_S_stroke_9" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.005 0.0228 0.013 -0.005 0.0228"/>
      <geom name="block_S_stroke_10" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.005 0.0228 0.0091 -0.01 0.0228"/>
      <site name="block_S_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>
    <body name="block_U" pos="0.6 0.26 0.0225">
      <freejoint name="block_U"/>
      <geom name="block_U" class="part" type="box" size="0.0225 0.0225 0.0225" density="500" rgba="0.9 0.495 0.657 1"/>
      <geom name="block_U_stroke_0" class="part_deco" type="capsule" size="0.0016" fromto="-0.013 -0.01 0.0228 0.0065 -0.01 0.0228"/>
      <geom name="block_U_stroke_1" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 -0.01 0.0228 0.013 -0.005 0.0228"/>
      <geom name="block_U_stroke_2" class="part_deco" type="capsule" size="0.0016" fromto="0.013 -0.005 0.0228 0.013 0.005 0.0228"/>
      <geom name="block_U_stroke_3" class="part_deco" type="capsule" size="0.0016" fromto="0.013 0.005 0.0228 0.0065 0.01 0.0228"/>
      <geom name="block_U_stroke_4" class="part_deco" type="capsule" size="0.0016" fromto="0.0065 0.01 0.0228 -0.013 0.01 0.0228"/>
      <site name="block_U_grasp" class="grasp" pos="0 0 0" quat="0 1 0 0"/>
    </body>

    <!-- the user's primary workspace (accepted parts, a row along y), at the robot's reach -->
    <site name="place_primary" class="place" pos="0.74 0 0"/>
    <!-- the centre of the secondary workspace: the grid the parts start in; a rejected part
         goes back onto its own spot there -->
    <site name="place_secondary" class="place" pos="0.5 0 0"/>
  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_block_R" body1="person_hand" body2="block_R" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_O1" body1="person_hand" body2="block_O1" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_B" body1="person_hand" body2="block_B" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_O2" body1="person_hand" body2="block_O2" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_T" body1="person_hand" body2="block_T" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_M" body1="person_hand" body2="block_M" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_A" body1="person_hand" body2="block_A" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_C" body1="person_hand" body2="block_C" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_E" body1="person_hand" body2="block_E" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_H" body1="person_hand" body2="block_H" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_I" body1="person_hand" body2="block_I" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_L" body1="person_hand" body2="block_L" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_N" body1="person_hand" body2="block_N" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_S" body1="person_hand" body2="block_S" active="false" solref="0.005 1"/>
    <weld name="person_grasp_block_U" body1="person_hand" body2="block_U" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
