<!--
  The robot's head for gaze (every scene whose robot has no head of its own includes it; the iCub
  brings its own, with the same names): a pan-tilt head on a post, joints/actuators "head_pan" and
  "head_tilt", gaze axis = +x of site "head_gaze", camera "head_camera" along that axis; a face of
  geoms "head_mouth_1..5" and "head_brow_left/right" that scenes/face.py shapes into an
  expression. Uses the workcell's classes and materials (include common/workcell.xml first).
-->
<mujoco>
  <worldbody>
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
  </worldbody>

  <actuator>
    <position name="head_pan" joint="head_pan" kp="20" kv="1.2" ctrlrange="-2.6 2.6" forcerange="-10 10"/>
    <position name="head_tilt" joint="head_tilt" kp="20" kv="1.2" ctrlrange="-1.2 1.2" forcerange="-10 10"/>
  </actuator>
</mujoco>
