<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="pointing_sequence">
  <BehaviorTree ID="pointing_sequence">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="condition := 'transparent'; reward_window := 'action'; reward_sign := false; face_hold_s := 3.0; gaze_hold_s := 3.0; point_gesture_s := 2.5; point_hold_s := 2.5; hesitation_s := 6.0; point_distance := 0.15; point_elevation_deg := 20; hover_height := 0.12; hover_standoff := 0.05; hover_droop := 0.5" />
      <Sequence>
        <check key="{condition}" op="in" value="json:[&quot;mechanical&quot;,&quot;transparent&quot;]" />
        <for_each items="json:[1,2,3,4,5]" as="{next}" index="{step}">
          <Sequence name="action">
            <joystick sees="json:{&quot;step&quot;:&quot;{step}&quot;,&quot;gaze&quot;:&quot;{seen_gaze}&quot;,&quot;pointing&quot;:&quot;{seen_pointing}&quot;,&quot;hand&quot;:&quot;{seen_hand}&quot;}" samples="{feedback}">
              <robot_cues targets="json:[&quot;ball_red&quot;,&quot;ball_green&quot;,&quot;ball_blue&quot;,&quot;ball_yellow&quot;,&quot;ball_purple&quot;]" gaze="{seen_gaze}" pointing="{seen_pointing}" hand="{seen_hand}">
                <Sequence>
                  <choose policy="pointer" observe="json:{&quot;step&quot;:&quot;{step}&quot;}" decision="{chosen}">
                    <set name="red" key="{ball}" value="ball_red" />
                    <set name="green" key="{ball}" value="ball_green" />
                    <set name="blue" key="{ball}" value="ball_blue" />
                    <set name="yellow" key="{ball}" value="ball_yellow" />
                    <set name="purple" key="{ball}" value="ball_purple" />
                  </choose>
                  <expression policy="pointer" movement="{movement}" />
                  <Fallback>
                    <Sequence name="mechanical">
                      <check key="{condition}" op="==" value="mechanical" />
                      <stamp key="{signal_at}" />
                      <point target="{ball}" gesture_s="{point_gesture_s}" hold_s="{point_hold_s}" distance="{point_distance}" elevation_deg="{point_elevation_deg}" />
                    </Sequence>
                    <Sequence name="certain">
                      <check key="{movement}" op="==" value="certain" />
                      <stamp key="{signal_at}" />
                      <gaze target="{ball}" hold_s="{gaze_hold_s}" />
                      <point target="{ball}" gesture_s="{point_gesture_s}" hold_s="{point_hold_s}" distance="{point_distance}" elevation_deg="{point_elevation_deg}" />
                    </Sequence>
                    <Sequence name="uncertain">
                      <face expression="doubt" />
                      <hesitate target="{ball}" duration_s="{hesitation_s}" height="{hover_height}" standoff="{hover_standoff}" droop="{hover_droop}" />
                      <face expression="neutral" />
                      <stamp key="{signal_at}" />
                      <gaze target="{ball}" hold_s="{gaze_hold_s}" />
                      <point target="{ball}" gesture_s="{point_gesture_s}" hold_s="{point_hold_s}" distance="{point_distance}" elevation_deg="{point_elevation_deg}" />
                    </Sequence>
                  </Fallback>
                </Sequence>
              </robot_cues>
            </joystick>
            <joystick_reward samples="{feedback}" window="{reward_window}" signal_at="{signal_at}" sign="{reward_sign}" reward="{r}" />
            <reward value="{r}" observe="json:{&quot;step&quot;:&quot;{next}&quot;}" />
            <Fallback>
              <check key="{condition}" op="==" value="mechanical" />
              <Sequence name="show_td">
                <expression policy="pointer" face="{face}" />
                <face expression="{face}" hold_s="{face_hold_s}" />
              </Sequence>
            </Fallback>
            <gaze target="head_rest" />
            <go_home />
          </Sequence>
        </for_each>
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="check">
      <input_port name="key" type="BT::AnyTypeAllowed">the blackboard key to look at</input_port>
      <input_port name="op" type="std::string" default="==">comparison: exists, ==, !=, &lt;, &lt;=, &gt;, &gt;=, in, not in</input_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to compare with (a literal or a {key})</input_port>
    </Condition>
    <Control ID="choose">
      <input_port name="policy" type="std::string">the policy that chooses (declared under 'policies:')</input_port>
      <input_port name="observe" type="BT::AnyTypeAllowed" default="json:{}">the observation: names mapped to the blackboard keys they are read from</input_port>
      <output_port name="decision" type="BT::AnyTypeAllowed">the key that receives the name of the chosen branch</output_port>
    </Control>
    <Action ID="expression">
      <input_port name="policy" type="std::string">the policy whose expression it is (declared under 'policies:')</input_port>
      <output_port name="movement" type="BT::AnyTypeAllowed">the key that receives 'certain' or 'uncertain'</output_port>
      <output_port name="gaze" type="BT::AnyTypeAllowed">the key that receives 'anticipatory' or 'none'</output_port>
      <output_port name="face" type="BT::AnyTypeAllowed">the key that receives the face of the last update's TD error</output_port>
      <output_port name="td" type="BT::AnyTypeAllowed">the key that receives the last update's TD error (null: none yet)</output_port>
    </Action>
    <Action ID="face">
      <input_port name="expression" type="std::string">one of very_sad, sad, neutral, happy, very_happy, doubt</input_port>
      <input_port name="hold_s" type="double" default="0.0">seconds until the face goes back to neutral (0: it stays)</input_port>
    </Action>
    <Decorator ID="for_each">
      <input_port name="items" type="BT::AnyTypeAllowed">the list to go through (a literal list or a {key})</input_port>
      <output_port name="as" type="BT::AnyTypeAllowed">the key each item is written to while the child runs for it</output_port>
      <output_port name="index" type="BT::AnyTypeAllowed">the key the item's 0-based position is written to</output_port>
    </Decorator>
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
    <Action ID="hesitate">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="target" type="std::string">the part or site the robot hesitates over</input_port>
      <input_port name="duration_s" type="double" default="6.0">how long the hesitation lasts from its start (s)</input_port>
      <input_port name="height" type="double" default="0.3">height of the hand above the table (m)</input_port>
      <input_port name="standoff" type="double" default="0.1">how far short of the target the hand stays (m, along x)</input_port>
      <input_port name="sway" type="double" default="0.03">how far the hand sways to either side (m)</input_port>
      <input_port name="droop" type="double" default="0.8">how far the tool looks down: its slope below the horizontal</input_port>
    </Action>
    <Decorator ID="joystick">
      <input_port name="sees" type="BT::AnyTypeAllowed" default="json:{}">what the person sees of the robot: names mapped to blackboard keys</input_port>
      <input_port name="rate_hz" type="double" default="100.0">how often the joystick is read (the paper's 100 Hz)</input_port>
      <output_port name="samples" type="BT::AnyTypeAllowed">the key that receives the readings, a list of [t, value]</output_port>
    </Decorator>
    <Action ID="joystick_reward">
      <input_port name="samples" type="BT::AnyTypeAllowed">the readings, a list of [t, value] (a joystick node's samples)</input_port>
      <input_port name="window" type="std::string" default="action">action: Eq. 10's mean; anticipatory: the proposed window</input_port>
      <input_port name="signal_at" type="BT::AnyTypeAllowed">when the anticipatory signal began (s; null: when the action did)</input_port>
      <input_port name="sign" type="bool" default="false">with window anticipatory: the reward is the sign of the peak</input_port>
      <input_port name="scale" type="double" default="0.01">reward per joystick unit (0.01: full scale is 1)</input_port>
      <output_port name="reward" type="BT::AnyTypeAllowed">the key that receives the reward</output_port>
    </Action>
    <Action ID="point">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="target" type="std::string">what to point at: a site, body or part name</input_port>
      <input_port name="style" type="std::string" default="certain">certain or uncertain</input_port>
      <input_port name="distance" type="double" default="0.22">distance of the tool from the target (m)</input_port>
      <input_port name="elevation_deg" type="double" default="45.0">how high above the target the tool is, seen from it (degrees)</input_port>
      <input_port name="hesitation_s" type="double" default="0.8">how long an uncertain point hesitates (s)</input_port>
      <input_port name="hold_s" type="double" default="0.1">how long to hold the pointing pose still (s)</input_port>
      <input_port name="gesture_s" type="double" default="0.0">the gesture to the pointing pose lasts at least this long (s; 0: as fast as speed allows)</input_port>
    </Action>
    <Action ID="reward">
      <input_port name="value" type="double" default="0.0">the reward (a number or a {key}); unused when 'signal' is given</input_port>
      <input_port name="signal" type="BT::AnyTypeAllowed">a signal to turn into the reward through 'table' (e.g. an emotion)</input_port>
      <input_port name="table" type="BT::AnyTypeAllowed" default="json:{}">reward of each value of 'signal', e.g. {happiness: 1, anger: -1}</input_port>
      <input_port name="policies" type="BT::AnyTypeAllowed" default="json:[]">the policies to reward (empty: every policy with a decision awaiting one)</input_port>
      <input_port name="observe" type="BT::AnyTypeAllowed" default="json:{}">the observation after the decision (names to keys), for the update</input_port>
      <input_port name="final" type="bool" default="false">true: the decision ended the episode, so there is no next observation (no bootstrap)</input_port>
    </Action>
    <Decorator ID="robot_cues">
      <input_port name="targets" type="BT::AnyTypeAllowed">the parts or sites an observer tells apart</input_port>
      <input_port name="gaze_deg" type="double" default="5.0">how close the head's gaze must be to a target (deg)</input_port>
      <input_port name="pointing_m" type="double" default="0.03">how close the pointing ray must pass a target (m)</input_port>
      <input_port name="hand_m" type="double" default="0.12">how close above a target the hand must hover (m)</input_port>
      <output_port name="gaze" type="BT::AnyTypeAllowed">the key that receives the target the head looks at (null: none)</output_port>
      <output_port name="pointing" type="BT::AnyTypeAllowed">the key that receives the target the arm points at (null: none)</output_port>
      <output_port name="hand" type="BT::AnyTypeAllowed">the key that receives the target the hand hovers in front of (null: none)</output_port>
    </Decorator>
    <Action ID="set">
      <output_port name="key" type="BT::AnyTypeAllowed">the key to write</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to write (a literal or a {key} to copy)</input_port>
    </Action>
    <Action ID="stamp">
      <output_port name="key" type="BT::AnyTypeAllowed">the key that receives the time</output_port>
    </Action>
  </TreeNodesModel>
  <hrc version="1">
description: 'Each epoch the robot points at one ball after the other, five times. A td_expressive policy
  chooses the ball for the step the robot is at; the teacher moves the joystick while the robot acts,
  and the reward is the joystick over the action (Eq. 10) or over the window from the anticipatory signal
  (reward_window: anticipatory). Mechanical condition: the robot only points, never looks at the ball,
  and keeps a neutral face. Transparent condition: with the step''s last TD error &gt;= 0 the robot looks
  at the ball first (an anticipatory gaze) and points at once (certain); with TD &lt; 0, or none yet, it
  moves its hand in mid-air with a face of doubt, then looks at the ball and points (uncertain); after
  each action its face shows the TD error (Table I) for a few seconds.

  '
scene: coloured_balls
participant: td_01
policies:
  pointer: {kind: td_expressive}
</hrc>
</root>
