# Franka Emika Panda with the Franka Hand: example-robot-data's URDF (the Pinocchio ecosystem's
# robot descriptions), compiled by MuJoCo and completed by panda_additions.xml.
# Limits: Franka Control Interface documentation, "Robot and interface specifications"
# (https://frankaemika.github.io/docs/control_parameters.html, the table of joint-space limits);
# position limits are the URDF's joint ranges, which are the same table's q_min / q_max.
# Franka Hand: 80 mm stroke (0.04 m a finger), 70 N continuous grasp force (same page).
name: panda
model:
  urdf: example-robot-data/robots/panda_description/urdf/panda.urdf
  additions: panda_additions.xml
  drop_collisions: [panda_leftfinger, panda_rightfinger]   # replaced by the additions' pads
  armature: 0.1
arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  actuators: [actuator1, actuator2, actuator3, actuator4, actuator5, actuator6, actuator7]
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  limits:
    velocity: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]          # rad/s
    acceleration: [15, 7.5, 10, 12.5, 15, 20, 20]                      # rad/s^2
    jerk: [7500, 3750, 5000, 6250, 7500, 10000, 10000]                 # rad/s^3
    torque: [87, 87, 87, 87, 12, 12, 12]                               # Nm
tool:
  site: tool            # the URDF's panda_hand_tcp, between the finger pads
  approach_axis: z      # the tool frame axis that points out of the gripper
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  actuators: [finger_actuator1, finger_actuator2]
  open: 0.04            # finger joint position when open (m)
  closed: 0.0
  pads: [left_pad, right_pad]
  max_force: 70         # N per finger
