# Robot spec of a Franka Panda built by hand from its modified-DH table out of capsules (the
# robot of every scene before the example-robot-data models): an example of a hand-written MJCF robot.
name: panda_dh
mjcf: panda_dh.xml
arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  actuators: [actuator1, actuator2, actuator3, actuator4, actuator5, actuator6, actuator7]
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  limits:
    velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]          # rad/s
    acceleration: [15, 7.5, 10, 12.5, 15, 20, 20]                      # rad/s^2
    jerk: [7500, 3750, 5000, 6250, 7500, 10000, 10000]                 # rad/s^3
    torque: [87, 87, 87, 87, 12, 12, 12]                               # Nm
tool:
  site: tool            # the tool centre point, between the finger pads
  approach_axis: z      # the tool frame axis that points out of the gripper
gripper:
  joints: [finger_joint1, finger_joint2]
  actuators: [finger_actuator1, finger_actuator2]
  open: 0.04            # finger joint position when open (m)
  closed: 0.0
  pads: [left_pad, right_pad]
  max_force: 70         # N per finger
