# The main job: `hrc run` (or `hrc run pick_and_handover`) runs it headless.
version: 1
name: pick_and_handover
description: >
  The robot looks at a part on the table, picks it, looks at the person and hands the part
  over — holding it out until the person has taken it — then goes home. Real motion: IK with
  mink, jerk-limited trajectories with ruckig, torque checks with pinocchio, executed in MuJoCo;
  the part ends physically in the person's hand.
scene: workcell_demo

blackboard:
  part: block_red

root:
  sequence:
    name: pick_and_handover
    children:
      - gaze: {target: "{part}"}
      - pick: {part: "{part}", speed: 0.6}
      - gaze: {target: person_hand}
      - handover: {part: "{part}", speed: 0.5, drop_off_distance: middle, experience: experience}
      - go_home: {speed: 0.6}
