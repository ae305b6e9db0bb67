# UFACTORY xArm 7 with a parallel gripper of the xArm Gripper's size: example-robot-data's URDF,
# compiled by MuJoCo and completed by xarm7_additions.xml (actuators, gripper, tool site).
# Velocity: xArm 7 specifications, "Maximum speed 180 deg/s" per joint (3.14 rad/s, the URDF's too).
# Acceleration: 20 rad/s^2, the largest joint acceleration the xArm controller accepts
#   (xArm-Python-SDK, set_joint_maxacc / joint_acc_limit: 1145 deg/s^2).
# Jerk: not published; 10000 rad/s^3, our choice: the Panda's ratio of jerk to acceleration (500/s).
# Torque: the URDF's efforts (UFACTORY's xarm_description): 50, 50, 30, 30, 30, 20, 20 Nm.
name: xarm7
model:
  urdf: example-robot-data/robots/xarm_description/urdf/xarm7.urdf
  additions: xarm7_additions.xml
  armature: 0.1
arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  actuators: [actuator1, actuator2, actuator3, actuator4, actuator5, actuator6, actuator7]
  home: [0.0, -0.087, 0.0, 1.419, 0.0, 1.506, 0.0]   # the tool 0.35 m above (0.45, 0), pointing down
  limits:
    velocity: [3.14, 3.14, 3.14, 3.14, 3.14, 3.14, 3.14]              # rad/s
    acceleration: [20, 20, 20, 20, 20, 20, 20]                        # rad/s^2
    jerk: [10000, 10000, 10000, 10000, 10000, 10000, 10000]           # rad/s^3
    torque: [50, 50, 30, 30, 30, 20, 20]                              # Nm
tool:
  site: tool            # between the finger pads
  approach_axis: z      # out of the gripper
gripper:
  joints: [gripper_left_joint, gripper_right_joint]
  actuators: [gripper_left, gripper_right]
  open: 0.043           # a finger's travel when open: the xArm Gripper's 86 mm stroke
  closed: 0.0
  pads: [gripper_left_pad, gripper_right_pad]
  max_force: 50         # N per finger
