<!--
  Transparent TD learning (paper 003): the robot points at five coloured balls aligned in
  fixed positions, in a taught sequence. The paper does not name the colours; these are red,
  green, blue, yellow, purple. Each 5 cm ball (50 g) rests on three pegs of a static cup, so
  it stays in place; ball_<colour>_target is the pointing target at its centre.

  Names and conventions: scenes/SCENES.md. Parts: ball_red, ball_green, ball_blue, ball_yellow, ball_purple.
-->
<mujoco model="coloured_balls">
  <include file="robots/icub.xml"/>
  <include file="common/workcell.xml"/>

  <worldbody>
    <!-- where the person's hand waits for a part (the part held above the palm) -->
    <site name="handover_region" type="sphere" size="0.05" pos="0.62 0.0 0.30" group="4" rgba="1 0.8 0.1 0.25"/>
    <!-- where the head looks at rest: straight ahead from the head, at its height (pan 0, tilt 0) -->
    <site name="head_rest" type="sphere" size="0.01" pos="1.2 0.35 0.61" group="4" rgba="0.3 0.8 1 0.3"/>
    <!-- what the teacher sees: from beside the person's head, the robot's face, arm and the balls
         (hrc run pointing_sequence --video run.mp4 --camera teacher_view) -->
    <camera name="teacher_view" pos="1.30 0.05 0.82" xyaxes="0.0635 0.9980 0 -0.4771 0.0304 0.8783" fovy="55"/>
    <!-- cup of the red ball: a foot and three pegs the ball rests on -->
    <geom name="cup_red" class="fixture" type="cylinder" size="0.03 0.004" pos="0.3 -0.16 0.004" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_red_peg_1" class="fixture" type="sphere" size="0.006" pos="0.316 -0.16 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_red_peg_2" class="fixture" type="sphere" size="0.006" pos="0.292 -0.14614 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_red_peg_3" class="fixture" type="sphere" size="0.006" pos="0.292 -0.17386 0.014" rgba="0.3 0.3 0.32 1"/>
    <!-- cup of the green ball: a foot and three pegs the ball rests on -->
    <geom name="cup_green" class="fixture" type="cylinder" size="0.03 0.004" pos="0.3 -0.08 0.004" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_green_peg_1" class="fixture" type="sphere" size="0.006" pos="0.316 -0.08 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_green_peg_2" class="fixture" type="sphere" size="0.006" pos="0.292 -0.06614 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_green_peg_3" class="fixture" type="sphere" size="0.006" pos="0.292 -0.09386 0.014" rgba="0.3 0.3 0.32 1"/>
    <!-- cup of the blue ball: a foot and three pegs the ball rests on -->
    <geom name="cup_blue" class="fixture" type="cylinder" size="0.03 0.004" pos="0.3 0 0.004" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_blue_peg_1" class="fixture" type="sphere" size="0.006" pos="0.316 0 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_blue_peg_2" class="fixture" type="sphere" size="0.006" pos="0.292 0.01386 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_blue_peg_3" class="fixture" type="sphere" size="0.006" pos="0.292 -0.01386 0.014" rgba="0.3 0.3 0.32 1"/>
    <!-- cup of the yellow ball: a foot and three pegs the ball rests on -->
    <geom name="cup_yellow" class="fixture" type="cylinder" size="0.03 0.004" pos="0.3 0.08 0.004" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_yellow_peg_1" class="fixture" type="sphere" size="0.006" pos="0.316 0.08 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_yellow_peg_2" class="fixture" type="sphere" size="0.006" pos="0.292 0.09386 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_yellow_peg_3" class="fixture" type="sphere" size="0.006" pos="0.292 0.06614 0.014" rgba="0.3 0.3 0.32 1"/>
    <!-- cup of the purple ball: a foot and three pegs the ball rests on -->
    <geom name="cup_purple" class="fixture" type="cylinder" size="0.03 0.004" pos="0.3 0.16 0.004" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_purple_peg_1" class="fixture" type="sphere" size="0.006" pos="0.316 0.16 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_purple_peg_2" class="fixture" type="sphere" size="0.006" pos="0.292 0.17386 0.014" rgba="0.3 0.3 0.32 1"/>
    <geom name="cup_purple_peg_3" class="fixture" type="sphere" size="0.006" pos="0.292 0.14614 0.014" rgba="0.3 0.3 0.32 1"/>

    <body name="ball_red" pos="0.3 -0.16 0.04055">
      <freejoint name="ball_red"/>
      <geom name="ball_red" class="part" type="sphere" size="0.025" mass="0.05" rgba="0.9 0.12 0.1 1"/>
      <site name="ball_red_grasp" class="grasp" quat="0 1 0 0"/>
      <site name="ball_red_target" class="target"/>
    </body>
    <body name="ball_green" pos="0.3 -0.08 0.04055">
      <freejoint name="ball_green"/>
      <geom name="ball_green" class="part" type="sphere" size="0.025" mass="0.05" rgba="0.1 0.75 0.2 1"/>
      <site name="ball_green_grasp" class="grasp" quat="0 1 0 0"/>
      <site name="ball_green_target" class="target"/>
    </body>
    <body name="ball_blue" pos="0.3 0 0.04055">
      <freejoint name="ball_blue"/>
      <geom name="ball_blue" class="part" type="sphere" size="0.025" mass="0.05" rgba="0.12 0.3 0.9 1"/>
      <site name="ball_blue_grasp" class="grasp" quat="0 1 0 0"/>
      <site name="ball_blue_target" class="target"/>
    </body>
    <body name="ball_yellow" pos="0.3 0.08 0.04055">
      <freejoint name="ball_yellow"/>
      <geom name="ball_yellow" class="part" type="sphere" size="0.025" mass="0.05" rgba="0.95 0.85 0.1 1"/>
      <site name="ball_yellow_grasp" class="grasp" quat="0 1 0 0"/>
      <site name="ball_yellow_target" class="target"/>
    </body>
    <body name="ball_purple" pos="0.3 0.16 0.04055">
      <freejoint name="ball_purple"/>
      <geom name="ball_purple" class="part" type="sphere" size="0.025" mass="0.05" rgba="0.55 0.2 0.75 1"/>
      <site name="ball_purple_grasp" class="grasp" quat="0 1 0 0"/>
      <site name="ball_purple_target" class="target"/>
    </body>


  </worldbody>

  <!-- the person takes a part by activating its weld to the hand (set eq_data's relative pose
       to the current one first: without it the weld pulls the part to its qpos0 offset) -->
  <equality>
    <weld name="person_grasp_ball_red" body1="person_hand" body2="ball_red" active="false" solref="0.005 1"/>
    <weld name="person_grasp_ball_green" body1="person_hand" body2="ball_green" active="false" solref="0.005 1"/>
    <weld name="person_grasp_ball_blue" body1="person_hand" body2="ball_blue" active="false" solref="0.005 1"/>
    <weld name="person_grasp_ball_yellow" body1="person_hand" body2="ball_yellow" active="false" solref="0.005 1"/>
    <weld name="person_grasp_ball_purple" body1="person_hand" body2="ball_purple" active="false" solref="0.005 1"/>
  </equality>
</mujoco>
