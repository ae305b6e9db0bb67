# Universal Robots UR10 (CB3) with a two-finger parallel gripper of the Robotiq 2F-85's size:
# example-robot-data's URDF (ur10_joint_limited_robot.urdf: every joint within +-pi, which keeps IK
# away from the +-2 pi turns that the real robot allows), compiled by MuJoCo and completed by
# ur10_additions.xml (actuators, gripper, tool site).
# Velocity: UR10 technical specifications, "Joint speed: base and shoulder 120 deg/s, all other
#   joints 180 deg/s" (2.094 and 3.142 rad/s).
# Torque: Universal Robots, "Max. joint torques" (CB3 UR10: size 4 base and shoulder 330 Nm, size 3
#   elbow 150 Nm, size 2 wrists 54 Nm), the URDF's efforts too.
# Acceleration: not in the data sheet. Universal Robots' own MoveIt configuration
#   (ur_moveit_config, joint_limits.yaml) says the robot "does not inherently have any limits on
#   joint accelerations (only on torques)" and uses 10 rad/s^2; so do we.
# Jerk: not published; 5000 rad/s^3, our choice: the Panda's ratio of jerk to acceleration (500/s).
name: ur10
model:
  urdf: example-robot-data/robots/ur_description/urdf/ur10_joint_limited_robot.urdf
  additions: ur10_additions.xml
  drop_collisions: [ee_link]      # a 1 cm placeholder box where the gripper goes
  drop_links: [base, tool0]       # ROS-I frames without mass; "base" is a part of two scenes
  armature: 0.1
arm:
  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
  actuators: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  home: [-0.373, -2.013, 2.168, -1.725, -1.571, 1.198]   # the tool 0.35 m above (0.45, 0), pointing down
  limits:
    velocity: [2.094, 2.094, 3.142, 3.142, 3.142, 3.142]   # rad/s
    acceleration: [10, 10, 10, 10, 10, 10]                  # rad/s^2
    jerk: [5000, 5000, 5000, 5000, 5000, 5000]              # rad/s^3
    torque: [330, 330, 150, 54, 54, 54]                     # Nm
tool:
  site: tool            # between the finger pads
  approach_axis: z      # out of the gripper
gripper:
  joints: [gripper_left_joint, gripper_right_joint]
  actuators: [gripper_left, gripper_right]
  open: 0.0425          # a finger's travel when open: the 2F-85's 85 mm stroke
  closed: 0.0
  pads: [gripper_left_pad, gripper_right_pad]
  max_force: 70         # N per finger, within the 2F-85's 20-235 N grip force
