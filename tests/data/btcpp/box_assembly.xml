<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="box_assembly">
  <BehaviorTree ID="box_assembly">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="deviation_chance := 0.0; deviation_kinds := 'json:[&quot;slip&quot;,&quot;out_of_reach&quot;,&quot;taken&quot;]'; deviation_plan := 'json:{}'" />
      <Sequence name="box_assembly">
        <person_place part="base" place="place_box" />
        <deviate parts="json:[&quot;heater&quot;]" chance="{deviation_chance}" kinds="{deviation_kinds}" plan="{deviation_plan}" leave_on="json:[&quot;place_heater&quot;]" />
        <recover step="heater" policy="deviations">
          <SubTree ID="pick_place" part="heater" place="place_heater" />
        </recover>
        <deviate parts="json:[&quot;tray&quot;]" chance="{deviation_chance}" kinds="{deviation_kinds}" plan="{deviation_plan}" leave_on="json:[&quot;place_tray&quot;]" />
        <recover step="tray" policy="deviations">
          <SubTree ID="pick_place" part="tray" place="place_tray" />
        </recover>
        <deviate parts="json:[&quot;ring&quot;]" chance="{deviation_chance}" kinds="{deviation_kinds}" plan="{deviation_plan}" leave_on="json:[&quot;place_ring&quot;]" />
        <recover step="ring" policy="deviations">
          <SubTree ID="pick_place" part="ring" place="place_ring" />
        </recover>
        <go_home speed="0.6" />
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="pick_place">
    <Sequence>
      <pick part="{part}" speed="0.6" />
      <place part="{part}" place="{place}" speed="0.6" />
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="deviate">
      <input_port name="parts" type="BT::AnyTypeAllowed">the parts that may be affected</input_port>
      <input_port name="chance" type="double" default="0.0">probability that a part gets a deviation</input_port>
      <input_port name="kinds" type="BT::AnyTypeAllowed" default="json:[&quot;out_of_reach&quot;,&quot;taken&quot;,&quot;slip&quot;]">the kinds to draw from: out_of_reach, taken, slip</input_port>
      <input_port name="plan" type="BT::AnyTypeAllowed" default="json:{}">forced deviations: part -&gt; kind (overrides chance)</input_port>
      <input_port name="far_place" type="std::string" default="place_out_of_reach">where an out-of-reach part is moved</input_port>
      <input_port name="leave_on" type="BT::AnyTypeAllowed" default="json:[]">places: a part already resting on one of them is left alone (it has been assembled)</input_port>
      <output_port name="injected" type="BT::AnyTypeAllowed">the key that receives {part: kind} of what was injected</output_port>
    </Action>
    <Action ID="go_home">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
    </Action>
    <Action ID="person_place">
      <input_port name="part" type="std::string">the part the person places</input_port>
      <input_port name="place" type="std::string">where it goes</input_port>
      <input_port name="timeout_s" type="double" default="60.0">how long to wait for it (simulated s)</input_port>
    </Action>
    <Action ID="pick">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the part to pick</input_port>
      <input_port name="approach" type="double" default="0.1">height of the straight-line approach above the grasp point (m)</input_port>
      <input_port name="lift" type="double" default="0.12">how high to lift the part above where it was grasped (m)</input_port>
      <output_port name="holding" type="BT::AnyTypeAllowed">the key that receives the part's name once it is held</output_port>
    </Action>
    <Action ID="place">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the held part to place</input_port>
      <input_port name="place" type="std::string">the place: a place_* site of the scene, e.g. place_a; 'start': where the part was</input_port>
      <input_port name="approach" type="double" default="0.1">height of the straight-line descent (m)</input_port>
      <input_port name="tolerance" type="double" default="0.01">how far from the place the part may come to rest (m)</input_port>
    </Action>
    <Control ID="recover">
      <input_port name="step" type="std::string">the target of this step's relation in the task's 'knowledge:'</input_port>
      <input_port name="policy" type="std::string">the deviation-handling policy (e.g. kind: eirl)</input_port>
      <input_port name="deviations" type="BT::AnyTypeAllowed" default="json:[&quot;unreachable&quot;,&quot;object_missing&quot;,&quot;grasp_missed&quot;,&quot;grasp_lost&quot;]">the failure reasons that are deviations to handle</input_port>
      <input_port name="home" type="std::string" default="go_home">the node type that gives up: the robot goes home</input_port>
      <output_port name="handling" type="BT::AnyTypeAllowed">the key that receives the handling action taken</output_port>
    </Control>
    <SubTree ID="pick_place">
      <input_port name="part" type="std::string" description="the part" />
      <input_port name="place" type="std::string" description="its place in the box" />
      <description>The robot picks a part from the table and places it in the box.</description>
    </SubTree>
  </TreeNodesModel>
  <hrc version="1">
description: 'The eIRL paper''s box assembly (Fig. 5): the person puts the base into the box (only they
  can: it is heavy; the robot waits, watching it happen), then the robot picks and places the heater,
  the tray and the ring into the box. Each robot step is wrapped in a recover node: when it fails with
  a deviation (a part out of reach, taken away, a grasp that slips), the robot proposes the handling actions
  feasible now — retry (only while the part is there and within reach), pick &amp; place another part that
  is left and reachable, give up — asks the participant which one while the step''s one deviation Q-vector
  knows nothing (kind: eirl, papers/002 Fig. 3), and then does what it was taught; the participant likes
  or dislikes it, and the vector learns from that. Each step''s deviation is injected physically just
  before the robot starts that step (a deviation of a_ti happens while a_ti is executed; a part assembled
  already is left alone): --set deviation_chance=0.3 draws them at random (seeded), --set ''deviation_plan={heater:
  out_of_reach}'' forces one.

  '
scene: box_assembly
knowledge:
  relations:
  - [person, pick_place, base]
  - [robot, pick_place, heater]
  - [robot, pick_place, tray]
  - [robot, pick_place, ring]
  places: {base: place_box, heater: place_heater, tray: place_tray, ring: place_ring}
participant: alex
policies:
  deviations: {kind: eirl, r_max: 1.0}
</hrc>
</root>
