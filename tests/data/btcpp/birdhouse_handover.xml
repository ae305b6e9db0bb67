<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="birdhouse_handover">
  <BehaviorTree ID="birdhouse_handover">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="parts := 'json:[&quot;base&quot;,&quot;front_panel&quot;,&quot;back_panel&quot;,&quot;left_panel&quot;,&quot;right_panel&quot;,&quot;roof_left&quot;,&quot;roof_right&quot;,&quot;perch&quot;]'; done := 'json:[]'; emotion := 'neutral'; speed := 0.6; halt := 0.0; drop_off := 'middle'; delay := 0.0" />
      <Repeat num_cycles="8">
        <Sequence name="one_part">
          <request_part parts="{parts}" done="{done}" part="{wanted}" other="{other}" />
          <set key="{fetch}" value="{wanted}" />
          <choose policy="adjustment" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}">
            <choose name="movement_speed" policy="movement_speed" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}">
              <Sequence name="stop">
                <set key="{speed}" value="0.3" />
                <set key="{halt}" value="0.15" />
              </Sequence>
              <Sequence name="slow">
                <set key="{speed}" value="0.3" />
                <set key="{halt}" value="0.0" />
              </Sequence>
              <Sequence name="default">
                <set key="{speed}" value="0.6" />
                <set key="{halt}" value="0.0" />
              </Sequence>
            </choose>
            <choose name="drop_off_distance" policy="drop_off_distance" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}">
              <set name="close" key="{drop_off}" value="close" />
              <set name="middle" key="{drop_off}" value="middle" />
              <set name="far" key="{drop_off}" value="far" />
            </choose>
            <choose name="reaction_time" policy="reaction_time" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}">
              <set name="no_delay" key="{delay}" value="0.0" />
              <set name="slight_delay" key="{delay}" value="1.0" />
              <set name="heavy_delay" key="{delay}" value="3.0" />
            </choose>
            <choose name="success_rate" policy="success_rate" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}">
              <set name="correct" key="{fetch}" value="{wanted}" />
              <set name="incorrect" key="{fetch}" value="{other}" />
            </choose>
          </choose>
          <Fallback name="deliver">
            <SubTree ID="give" part="{fetch}" requested="{wanted}" speed="{speed}" halt="{halt}" drop_off="{drop_off}" delay="{delay}" experience="{experience}" />
            <Sequence name="fetch_the_right_part">
              <place part="{fetch}" place="start" speed="0.6" />
              <SubTree ID="give" part="{wanted}" requested="{wanted}" speed="{speed}" halt="{halt}" drop_off="{drop_off}" delay="{delay}" experience="{recovered}" />
            </Sequence>
          </Fallback>
          <react experience="{experience}" emotion="{emotion}" />
          <reward signal="{emotion}" observe="json:{&quot;emotion&quot;:&quot;{emotion}&quot;}" table="json:{&quot;happiness&quot;:1,&quot;neutral&quot;:0,&quot;surprise&quot;:-1,&quot;anger&quot;:-1,&quot;disgust&quot;:-1,&quot;fear&quot;:-1,&quot;sadness&quot;:-1}" />
          <append key="{done}" value="{wanted}" />
        </Sequence>
      </Repeat>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="give">
    <Sequence>
      <pick part="{part}" speed="0.6" />
      <handover part="{part}" requested="{requested}" speed="{speed}" halt_m="{halt}" drop_off_distance="{drop_off}" delay_s="{delay}" experience="{experience}" />
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="append">
      <output_port name="key" type="BT::AnyTypeAllowed">the key of the list</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to append (a literal or a {key})</input_port>
    </Action>
    <Control ID="choose">
      <input_port name="policy" type="std::string">the policy that chooses (declared under 'policies:')</input_port>
      <input_port name="observe" type="BT::AnyTypeAllowed" default="json:{}">the observation: names mapped to the blackboard keys they are read from</input_port>
      <output_port name="decision" type="BT::AnyTypeAllowed">the key that receives the name of the chosen branch</output_port>
    </Control>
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
    <Action ID="place">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the held part to place</input_port>
      <input_port name="place" type="std::string">the place: a place_* site of the scene, e.g. place_a; 'start': where the part was</input_port>
      <input_port name="approach" type="double" default="0.1">height of the straight-line descent (m)</input_port>
      <input_port name="tolerance" type="double" default="0.01">how far from the place the part may come to rest (m)</input_port>
    </Action>
    <Action ID="react">
      <input_port name="experience" type="BT::AnyTypeAllowed">what the robot did, as measured (a handover's experience output)</input_port>
      <output_port name="emotion" type="BT::AnyTypeAllowed">the key that receives the emotion</output_port>
    </Action>
    <Action ID="request_part">
      <input_port name="parts" type="BT::AnyTypeAllowed">the parts they may ask for (a list or a {key})</input_port>
      <input_port name="done" type="BT::AnyTypeAllowed" default="json:[]">parts already handed over, which they do not ask for again</input_port>
      <output_port name="part" type="BT::AnyTypeAllowed">the key that receives the requested part</output_port>
      <output_port name="other" type="BT::AnyTypeAllowed">the key that receives another part still to hand over (the requested one if none)</output_port>
    </Action>
    <Action ID="reward">
      <input_port name="value" type="double" default="0.0">the reward (a number or a {key}); unused when 'signal' is given</input_port>
      <input_port name="signal" type="BT::AnyTypeAllowed">a signal to turn into the reward through 'table' (e.g. an emotion)</input_port>
      <input_port name="table" type="BT::AnyTypeAllowed" default="json:{}">reward of each value of 'signal', e.g. {happiness: 1, anger: -1}</input_port>
      <input_port name="policies" type="BT::AnyTypeAllowed" default="json:[]">the policies to reward (empty: every policy with a decision awaiting one)</input_port>
      <input_port name="observe" type="BT::AnyTypeAllowed" default="json:{}">the observation after the decision (names to keys), for the update</input_port>
      <input_port name="final" type="bool" default="false">true: the decision ended the episode, so there is no next observation (no bootstrap)</input_port>
    </Action>
    <Action ID="set">
      <output_port name="key" type="BT::AnyTypeAllowed">the key to write</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to write (a literal or a {key} to copy)</input_port>
    </Action>
    <SubTree ID="give">
      <input_port name="part" type="std::string" />
      <input_port name="requested" type="std::string" />
      <input_port name="speed" type="double" />
      <input_port name="halt" type="double" />
      <input_port name="drop_off" type="std::string" />
      <input_port name="delay" type="double" />
      <output_port name="experience" />
      <description>Pick a part and hand it over as the adjustment says.</description>
    </SubTree>
  </TreeNodesModel>
  <hrc version="1">
description: 'The person asks for the birdhouse parts one at a time. For each request, nested choose nodes
  — ERAO''s two layers of Q-tables over the person''s emotion — pick the adjustment type and then its
  sub-action, which sets the handover''s speed (or a stop: halting near the person until they are ready),
  drop-off distance or delay before moving, or makes the robot fetch the wrong part; the person refuses
  a wrong part, so the robot puts it back where it was and fetches the right one. The person''s next emotion,
  from what the handover measurably did and as the emotion recogniser reports it, is the reward of both
  layers (the paper''s Eq. 1).

  '
scene: birdhouse
blackboard: {fetch: null}
carry: [emotion, speed, halt, drop_off, delay]
participant: cautious
policies:
  adjustment: {kind: erao, layer: high, alpha: 0.4, gamma: 0.6}
  movement_speed:
    kind: erao
    prior: {fear: stop}
    alpha: 0.4
    gamma: 0.6
  drop_off_distance:
    kind: erao
    prior: {disgust: far}
    alpha: 0.4
    gamma: 0.6
  reaction_time:
    kind: erao
    prior: {anger: no_delay}
    alpha: 0.4
    gamma: 0.6
  success_rate:
    kind: erao
    prior: {surprise: correct}
    alpha: 0.4
    gamma: 0.6
</hrc>
</root>
