<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="pick_and_handover">
  <BehaviorTree ID="pick_and_handover">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="part := 'block_red'" />
      <Sequence name="pick_and_handover">
        <gaze target="{part}" />
        <pick part="{part}" speed="0.6" />
        <gaze target="person_hand" />
        <handover part="{part}" speed="0.5" drop_off_distance="middle" experience="{experience}" />
        <go_home speed="0.6" />
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="gaze">
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="target" type="std::string">what to look at: a site, body or part name</input_port>
      <input_port name="tolerance_deg" type="double" default="2.0">how close the gaze must come (degrees)</input_port>
      <input_port name="max_time_s" type="double" default="3.0">how long the head may take (s)</input_port>
      <input_port name="hold_s" type="double" default="0.0">how long to keep looking once on the target (s)</input_port>
    </Action>
    <Action ID="go_home">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
    </Action>
    <Action ID="handover">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the held part to hand over</input_port>
      <input_port name="drop_off_distance" type="std::string" default="close">how far from the person's hand the part is offered</input_port>
      <input_port name="delay_s" type="double" default="0.0">reaction time before the robot moves (s)</input_port>
      <input_port name="requested" type="std::string" default="">the part the person asked for (empty: the part given)</input_port>
      <input_port name="halt_m" type="double" default="0.0">halt this far short of the offer point until the person is ready, then approach (m; 0: no halt)</input_port>
      <input_port name="max_wait_s" type="double" default="15.0">how long to hold the part out before giving up (s)</input_port>
      <output_port name="experience" type="BT::AnyTypeAllowed">the key that receives the measurements (a mapping)</output_port>
    </Action>
    <Action ID="pick">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the part to pick</input_port>
      <input_port name="approach" type="double" default="0.1">height of the straight-line approach above the grasp point (m)</input_port>
      <input_port name="lift" type="double" default="0.12">how high to lift the part above where it was grasped (m)</input_port>
      <output_port name="holding" type="BT::AnyTypeAllowed">the key that receives the part's name once it is held</output_port>
    </Action>
  </TreeNodesModel>
  <hrc version="1">
{description: 'The robot looks at a part on the table, picks it, looks at the person and hands the part
    over — holding it out until the person has taken it — then goes home. Real motion: IK with mink, jerk-limited
    trajectories with ruckig, torque checks with pinocchio, executed in MuJoCo; the part ends physically
    in the person''s hand.

    ', scene: workcell_demo}
</hrc>
</root>
