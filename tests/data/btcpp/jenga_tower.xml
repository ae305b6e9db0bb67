<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="jenga_tower">
  <BehaviorTree ID="jenga_tower">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="keywords := 'json:{&quot;stop&quot;:1,&quot;take a block&quot;:2,&quot;put the block on&quot;:3,&quot;hand me the block&quot;:4,&quot;take the block&quot;:5,&quot;put the block aside&quot;:6,&quot;there is your block&quot;:7}'; reward := 0.0; complete := false; blocks := 12" />
      <Sequence>
        <ForceSuccess>
          <Repeat num_cycles="150">
            <Sequence name="round">
              <tower_state next_slot="{slot}" person_holds="{in_hand}" gripper_holds="{held}" />
              <check key="{slot}" op="&lt;" value="{blocks}" />
              <perceive situation="json:{&quot;robot_holding&quot;:&quot;held&quot;,&quot;person_holding&quot;:&quot;in_hand&quot;}" keywords="{keywords}" speech="{speech}" body="{body}" hand="{hand}" user_motions="{user_motions}" />
              <reward value="{reward}" observe="json:{&quot;speech&quot;:&quot;speech&quot;,&quot;body&quot;:&quot;body&quot;,&quot;hand&quot;:&quot;hand&quot;}" />
              <ForceSuccess>
                <for_each items="{user_motions}" as="{motion}">
                  <SubTree ID="person_motion" motion="{motion}" />
                </for_each>
              </ForceSuccess>
              <ForceSuccess>
                <choose policy="intent" observe="json:{&quot;speech&quot;:&quot;speech&quot;,&quot;body&quot;:&quot;body&quot;,&quot;hand&quot;:&quot;hand&quot;}" decision="{done}">
                  <SubTree ID="intention" name="stop" intention="stop" />
                  <SubTree ID="intention" name="give_block" intention="give_block" />
                  <SubTree ID="intention" name="pick_block" intention="pick_block" />
                  <SubTree ID="intention" name="take_from_user" intention="take_from_user" />
                  <SubTree ID="intention" name="put_aside" intention="put_aside" />
                  <SubTree ID="intention" name="put_on_tower" intention="put_on_tower" />
                </choose>
              </ForceSuccess>
              <spoken_feedback done="{done}" reward="{reward}" />
              <ForceSuccess>
                <Sequence>
                  <tower_state person_holds="{in_hand}" />
                  <check key="{in_hand}" op="exists" />
                  <person_stack part="{in_hand}" />
                </Sequence>
              </ForceSuccess>
            </Sequence>
          </Repeat>
        </ForceSuccess>
        <reward value="{reward}" final="true" />
        <tower_state next_slot="{slot}" />
        <check key="{slot}" op="&gt;=" value="{blocks}" />
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="robot_motion">
    <Sequence>
      <tower_state gripper_holds="{held}" next_block="{block}" />
      <Fallback name="motion">
        <Sequence name="stops">
          <check key="{motion}" op="==" value="robot stops" />
          <stop hold_s="0.5" />
        </Sequence>
        <Sequence name="picks">
          <check key="{motion}" op="==" value="robot picks up a block" />
          <Fallback>
            <check key="{held}" op="exists" />
            <Sequence>
              <check key="{block}" op="exists" />
              <pick part="{block}" />
            </Sequence>
          </Fallback>
        </Sequence>
        <Sequence name="hands_over">
          <check key="{motion}" op="==" value="robot hands the block to the user" />
          <check key="{held}" op="exists" />
          <Fallback>
            <handover part="{held}" />
            <Sequence>
              <go_home speed="0.25" />
              <always_failure reason="failed" />
            </Sequence>
          </Fallback>
        </Sequence>
        <Sequence name="takes">
          <check key="{motion}" op="==" value="robot takes the block from the user's hand" />
          <receive max_wait_s="2.0" />
        </Sequence>
        <Sequence name="puts_aside">
          <check key="{motion}" op="==" value="robot puts the block aside" />
          <check key="{held}" op="exists" />
          <place part="{held}" place="place_aside" />
          <go_home />
        </Sequence>
        <Sequence name="stacks">
          <check key="{motion}" op="==" value="robot puts the block on the tower" />
          <check key="{held}" op="exists" />
          <stack part="{held}" />
          <go_home />
        </Sequence>
        <always_failure reason="unreachable" />
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="intention">
    <Sequence>
      <tower_state person_holds="{in_hand}" />
      <Fallback>
        <Sequence>
          <check key="{in_hand}" op="exists" />
          <set key="{user_done}" value="json:[&quot;user picks up a block&quot;]" />
        </Sequence>
        <set key="{user_done}" value="json:[]" />
      </Fallback>
      <assign intention="{intention}" user_done="{user_done}" motions="{motions}" />
      <for_each items="{motions}" as="{motion}">
        <SubTree ID="robot_motion" motion="{motion}" />
      </for_each>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="person_motion">
    <Fallback>
      <Sequence>
        <check key="{motion}" op="==" value="user picks up a block" />
        <tower_state next_block="{block}" />
        <check key="{block}" op="exists" />
        <person_fetch part="{block}" />
      </Sequence>
      <always_failure reason="unreachable" />
    </Fallback>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="always_failure">
      <input_port name="reason" type="std::string" default="failed">the failure reason to report</input_port>
    </Action>
    <Action ID="assign">
      <input_port name="intention" type="std::string">the intention (e.g. the choose node's decision)</input_port>
      <input_port name="user_done" type="BT::AnyTypeAllowed" default="json:[]">the motions the person has already done (Motion_user)</input_port>
      <output_port name="motions" type="BT::AnyTypeAllowed">the key that receives the robot's motions, in order</output_port>
    </Action>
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
    <Decorator ID="for_each">
      <input_port name="items" type="BT::AnyTypeAllowed">the list to go through (a literal list or a {key})</input_port>
      <output_port name="as" type="BT::AnyTypeAllowed">the key each item is written to while the child runs for it</output_port>
      <output_port name="index" type="BT::AnyTypeAllowed">the key the item's 0-based position is written to</output_port>
    </Decorator>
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
    <Action ID="perceive">
      <input_port name="situation" type="BT::AnyTypeAllowed" default="json:{}">what the person sees of the task: names mapped to blackboard keys</input_port>
      <input_port name="keywords" type="BT::AnyTypeAllowed">the keyword table: phrase -&gt; category number (Table 1)</input_port>
      <output_port name="speech" type="BT::AnyTypeAllowed">the key that receives the keyword class (0: none)</output_port>
      <output_port name="body" type="BT::AnyTypeAllowed">the key that receives the body gesture read (0: none)</output_port>
      <output_port name="hand" type="BT::AnyTypeAllowed">the key that receives the hand gesture read (0: none)</output_port>
      <output_port name="utterance" type="BT::AnyTypeAllowed">the key that receives what they said (text)</output_port>
      <output_port name="user_motions" type="BT::AnyTypeAllowed">the key that receives the motions the person does themselves before the robot acts: those of their intention's Motion (the tree's 'assignment:') that start with 'user ', up to its first robot motion</output_port>
    </Action>
    <Action ID="person_fetch">
      <input_port name="part" type="std::string">the block the person takes</input_port>
      <input_port name="timeout_s" type="double" default="30.0">how long to wait for it (simulated s)</input_port>
    </Action>
    <Action ID="person_stack">
      <input_port name="part" type="std::string">the block the person puts on the tower</input_port>
      <input_port name="tower" type="std::string" default="place_tower">the place the tower stands on (its footprint centre)</input_port>
      <input_port name="layer_height" type="double" default="0.015">height of a layer, the blocks' thickness (m)</input_port>
      <input_port name="pitch" type="double" default="0.026">centre-to-centre distance of two blocks side by side in a layer (m)</input_port>
      <input_port name="slot" type="int" default="-1">the slot (0: layer 0's middle block); -1: the next free one</input_port>
      <input_port name="tolerance" type="double" default="0.005">how far from its slot the block may come to rest (m)</input_port>
      <input_port name="knock_tolerance" type="double" default="0.005">how far a block already on the tower may move before the tower counts as knocked (m)</input_port>
      <output_port name="placed_slot" type="BT::AnyTypeAllowed">the key that receives the slot the block went to</output_port>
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
    <Action ID="receive">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string" default="">the part to take (empty: the one the person holds)</input_port>
      <input_port name="approach" type="double" default="0.08">height of the straight-line approach above the part (m)</input_port>
      <input_port name="lift" type="double" default="0.1">how high to lift the part once the person let go (m)</input_port>
      <input_port name="max_wait_s" type="double" default="15.0">how long to wait for the person to hold it out (s)</input_port>
      <output_port name="holding" type="BT::AnyTypeAllowed">the key that receives the part's name once it is held</output_port>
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
    <Action ID="spoken_feedback">
      <input_port name="done" type="std::string">the intention the robot acted on (the choose node's decision)</input_port>
      <input_port name="magnitude" type="double" default="10.0">Eq. 2's reward for approval (and its negative for disapproval)</input_port>
      <input_port name="neutral" type="std::string" default="positive">Eq. 2's reading of a sentence of sentiment exactly 0.5: 'positive' (Fig. 7 reads 'That is it' as positive) or 'negative'</input_port>
      <output_port name="reward" type="BT::AnyTypeAllowed">the key that receives Eq. 2's reward</output_port>
      <output_port name="sentence" type="BT::AnyTypeAllowed">the key that receives what they said (null: silence)</output_port>
      <output_port name="sentiment" type="BT::AnyTypeAllowed">the key that receives the sentence's sentiment in [0, 1] (null: silence)</output_port>
    </Action>
    <Action ID="stack">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the held block to put on the tower</input_port>
      <input_port name="tower" type="std::string" default="place_tower">the place the tower stands on (its footprint centre)</input_port>
      <input_port name="layer_height" type="double" default="0.015">height of a layer, the blocks' thickness (m)</input_port>
      <input_port name="pitch" type="double" default="0.026">centre-to-centre distance of two blocks side by side in a layer (m)</input_port>
      <input_port name="approach" type="double" default="0.08">height of the straight-line descent (m)</input_port>
      <input_port name="slot" type="int" default="-1">the slot (0: layer 0's middle block); -1: the next free one</input_port>
      <input_port name="tolerance" type="double" default="0.005">how far from its slot the block may come to rest (m)</input_port>
      <input_port name="knock_tolerance" type="double" default="0.005">how far a block already on the tower may move before the tower counts as knocked (m)</input_port>
      <output_port name="placed_slot" type="BT::AnyTypeAllowed">the key that receives the slot the block went to</output_port>
    </Action>
    <Action ID="stop">
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="hold_s" type="double" default="0.0">how long to hold still once stopped (s)</input_port>
    </Action>
    <Action ID="tower_state">
      <input_port name="tower" type="std::string" default="place_tower">the place the tower stands on (its footprint centre)</input_port>
      <input_port name="layer_height" type="double" default="0.015">height of a layer, the blocks' thickness (m)</input_port>
      <input_port name="pitch" type="double" default="0.026">centre-to-centre distance of two blocks side by side in a layer (m)</input_port>
      <input_port name="blocks" type="BT::AnyTypeAllowed" default="json:[]">the blocks of the game (empty: every part of the scene)</input_port>
      <output_port name="on_tower" type="BT::AnyTypeAllowed">the key that receives the blocks resting on the tower, slot by slot</output_port>
      <output_port name="next_slot" type="BT::AnyTypeAllowed">the key that receives the lowest free slot</output_port>
      <output_port name="person_holds" type="BT::AnyTypeAllowed">the key that receives the block in the person's hand (null: none)</output_port>
      <output_port name="gripper_holds" type="BT::AnyTypeAllowed">the key that receives the block in the gripper (null: none)</output_port>
      <output_port name="pile" type="BT::AnyTypeAllowed">the key that receives the blocks on neither the tower nor in a hand</output_port>
      <output_port name="next_block" type="BT::AnyTypeAllowed">the key that receives the first block of the pile (null: none left)</output_port>
    </Action>
    <SubTree ID="robot_motion">
      <input_port name="motion" type="std::string" description="a motion of M(subtask, motion)" />
      <description>One motion of the robot's share, as real skills (fails if it cannot be done now).</description>
    </SubTree>
    <SubTree ID="intention">
      <input_port name="intention" type="std::string" description="the intention (Table 2)" />
      <description>Carry out an intention - the robot's share of its motions (Sec. 3.6).</description>
    </SubTree>
    <SubTree ID="person_motion">
      <input_port name="motion" type="std::string" />
      <description>A motion the person does themselves (their share of Motion).</description>
    </SubTree>
  </TreeNodesModel>
  <hrc version="1">
description: 'Robot and person build a twelve-block Jenga tower together, one round at a time. Each round
  the person means one of Table 2''s six intentions and expresses it by their habits: a sentence (its
  keyword class, Table 1), a body gesture and a hand gesture, each read by a classifier that errs. A choose
  node with the Double-DQN policy picks the intention from the three classes; its branch turns the intention
  into the robot''s motions (Motion_robot = Motion - Motion_user, the assignment below) and runs them:
  stop, hand a block over, pick one, take one from the person''s hand, put the held one aside, put it
  on the tower. The person says what they think of it (or nothing) and the sentence''s sentiment is the
  reward (Eq. 2); a block left in their hand they put on the tower themselves. The episode ends when the
  tower is complete.

  '
scene: jenga
assignment:
  intentions:
    stop: [stop_immediately]
    give_block: [give_the_user_a_block]
    pick_block: [pick_up_a_block]
    take_from_user: [get_block_from_user]
    put_aside: [put_the_block_aside]
    put_on_tower: [put_the_block_on_the_tower]
  subtasks:
    stop_immediately: [robot stops]
    give_the_user_a_block: [robot picks up a block, robot hands the block to the user]
    pick_up_a_block: [robot picks up a block]
    get_block_from_user: [user picks up a block, robot takes the block from the user's hand]
    put_the_block_aside: [robot puts the block aside]
    put_the_block_on_the_tower: [robot puts the block on the tower]
participant: mrlc_01
policies:
  intent: {kind: ddqn}
</hrc>
</root>
