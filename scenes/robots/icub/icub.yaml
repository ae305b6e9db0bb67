# iCub's upper body (torso, head with its eyes and face, a pointing right arm): example-robot-data's
# URDF (icub.urdf), its legs left out, its waist fixed 0.1 m above the table top (paper 003, line 113: "placed on a fixed metal support in
# front of a table"), facing +x;
# compiled by MuJoCo and completed by icub_additions.xml (actuators, the face of Table I, a pinch).
# Torque: the URDF's efforts (robotology's iCub model): torso 36/80/80, shoulder 84/84/34, elbow 20,
#   wrist 0.45/0.65/0.65 Nm.
# Velocity: the URDF's 100 rad/s is a placeholder, and iCub publishes no joint-speed table; we use
#   1.0 rad/s for the arm and 0.5 for the torso, our choice (paper 003's pointing gestures take
#   1-3 s). Acceleration 5 and 2.5 rad/s^2, jerk 500 times that (the Panda's ratio): also ours.
# Position limits: the URDF's joint ranges.
name: icub
model:
  urdf: example-robot-data/robots/icub_description/robots/icub.urdf
  additions: icub_additions.xml
  drop_links: [l_hip_1, r_hip_1]      # the legs: an upper body at a table
  base: [0.0, 0.0, 0.1]
  base_yaw: 3.141592653589793         # the URDF's root faces -x; the iCub faces the table (+x)
  armature: 0.1
  rest:                               # the left arm, its forearm held up in front of the chest
    l_shoulder_pitch: -0.6
    l_shoulder_roll: 0.35
    l_elbow: 1.8
arm:
  joints: [torso_pitch, torso_roll, torso_yaw, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow,
           r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
  actuators: [torso_pitch, torso_roll, torso_yaw, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow,
              r_wrist_prosup, r_wrist_pitch, r_wrist_yaw]
  home: [0.0, 0.0, 0.0, -0.9, 0.35, 0.0, 1.2, 0.0, 0.0, 0.0]
  limits:
    velocity: [0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]                  # rad/s
    acceleration: [2.5, 2.5, 2.5, 5, 5, 5, 5, 5, 5, 5]                            # rad/s^2
    jerk: [1250, 1250, 1250, 2500, 2500, 2500, 2500, 2500, 2500, 2500]            # rad/s^3
    torque: [36, 80, 80, 84, 84, 34, 20, 0.45, 0.65, 0.65]                        # Nm
tool:
  site: tool            # the tip of the pinch, in front of the palm
  approach_axis: x      # along the hand, out of the fingers: what it points with
gripper:
  joints: [r_index_joint, r_thumb_joint]
  actuators: [r_index, r_thumb]
  open: 0.02            # a finger's travel when open (m)
  closed: 0.0
  pads: [r_index_pad, r_thumb_pad]
  max_force: 10         # N per finger
