<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="letter_assembly">
  <BehaviorTree ID="letter_assembly">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="teach := true; pretrain_steps := 1000; verdict := 0.0" />
      <Sequence>
        <SubTree ID="teaching" teach="{teach}" steps="{pretrain_steps}" />
        <person_begins head_start="{head}" />
        <for_each items="{head}" as="{letter}">
          <person_add letter="{letter}" />
        </for_each>
        <ForceSuccess>
          <Repeat num_cycles="120">
            <Sequence name="fetch_round">
              <workspace_state sequence="{seq}" free="{free}" />
              <person_done sequence="{seq}" done="{complete}" />
              <check key="{complete}" op="==" value="false" />
              <ForceSuccess>
                <choose policy="next_part" observe="json:{&quot;sequence&quot;:&quot;seq&quot;,&quot;available&quot;:&quot;free&quot;}" decision="{fetched}">
                  <SubTree ID="fetch" name="R" letter="R" />
                  <SubTree ID="fetch" name="O" letter="O" />
                  <SubTree ID="fetch" name="B" letter="B" />
                  <SubTree ID="fetch" name="T" letter="T" />
                  <SubTree ID="fetch" name="M" letter="M" />
                  <SubTree ID="fetch" name="A" letter="A" />
                  <SubTree ID="fetch" name="C" letter="C" />
                  <SubTree ID="fetch" name="E" letter="E" />
                  <SubTree ID="fetch" name="H" letter="H" />
                  <SubTree ID="fetch" name="I" letter="I" />
                  <SubTree ID="fetch" name="L" letter="L" />
                  <SubTree ID="fetch" name="N" letter="N" />
                  <SubTree ID="fetch" name="S" letter="S" />
                  <SubTree ID="fetch" name="U" letter="U" />
                </choose>
              </ForceSuccess>
              <workspace_state in_hand="{in_hand}" />
              <person_verdict sequence="{seq}" letter="{fetched}" handed="{in_hand}" accepted="{accepted}" reward="{verdict}" />
              <ForceSuccess>
                <Sequence>
                  <check key="{in_hand}" op="exists" />
                  <SubTree ID="person_takes" part="{in_hand}" accepted="{accepted}" />
                </Sequence>
              </ForceSuccess>
              <workspace_state sequence="{after}" />
              <person_done sequence="{after}" done="{complete}" />
              <Fallback>
                <Sequence>
                  <check key="{complete}" op="==" value="true" />
                  <reward value="{verdict}" final="true" />
                </Sequence>
                <reward value="{verdict}" observe="json:{&quot;sequence&quot;:&quot;after&quot;}" />
              </Fallback>
            </Sequence>
          </Repeat>
        </ForceSuccess>
        <workspace_state sequence="{built}" />
        <person_done sequence="{built}" done="{complete}" />
        <check key="{complete}" op="==" value="true" />
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="fetch">
    <Sequence>
      <workspace_state letter="{letter}" part="{part}" />
      <check key="{part}" op="exists" />
      <pick part="{part}" />
      <handover part="{part}" />
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="clear">
    <Sequence>
      <workspace_state parts="{row}" />
      <for_each items="{row}" as="{part}">
        <person_return part="{part}" />
      </for_each>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="teaching">
    <Fallback>
      <check key="{teach}" op="==" value="false" />
      <Sequence name="taught">
        <demonstrations policy="next_part" count="{shown}" />
        <check key="{shown}" op="&gt;" value="0" />
      </Sequence>
      <Sequence name="teach">
        <ForceSuccess>
          <Repeat num_cycles="10">
            <Sequence name="demonstration">
              <person_demonstrates ordering="{word}" />
              <for_each items="{word}" as="{letter}">
                <person_add letter="{letter}" />
              </for_each>
              <workspace_state sequence="{demonstrated}" />
              <demonstrate policy="next_part" sequence="{demonstrated}" />
              <SubTree ID="clear" />
            </Sequence>
          </Repeat>
        </ForceSuccess>
        <pretrain policy="next_part" steps="{steps}" />
      </Sequence>
    </Fallback>
  </BehaviorTree>
  <BehaviorTree ID="person_takes">
    <Fallback>
      <Sequence name="accepts">
        <check key="{accepted}" op="==" value="true" />
        <person_add part="{part}" />
      </Sequence>
      <person_return part="{part}" />
    </Fallback>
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
    <Action ID="demonstrate">
      <input_port name="policy" type="std::string">the policy (declared under 'policies:')</input_port>
      <input_port name="sequence" type="BT::AnyTypeAllowed">the demonstrated sequence, read from the scene</input_port>
    </Action>
    <Action ID="demonstrations">
      <input_port name="policy" type="std::string">the policy (declared under 'policies:')</input_port>
      <output_port name="count" type="BT::AnyTypeAllowed">the key that receives the number of orderings it has been shown</output_port>
    </Action>
    <Decorator ID="for_each">
      <input_port name="items" type="BT::AnyTypeAllowed">the list to go through (a literal list or a {key})</input_port>
      <output_port name="as" type="BT::AnyTypeAllowed">the key each item is written to while the child runs for it</output_port>
      <output_port name="index" type="BT::AnyTypeAllowed">the key the item's 0-based position is written to</output_port>
    </Decorator>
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
    <Action ID="person_add">
      <input_port name="workspace" type="std::string" default="place_primary">the person's primary workspace (the row's centre)</input_port>
      <input_port name="pitch" type="double" default="0.06">distance of two slots of the row (m)</input_port>
      <input_port name="slots" type="int" default="8">slots of the row (the longest word)</input_port>
      <input_port name="prefix" type="std::string" default="block_">a part's letter is its name without this and trailing digits</input_port>
      <input_port name="part" type="std::string" default="">the part they add (empty: a free part with 'letter')</input_port>
      <input_port name="letter" type="std::string" default="">the letter of the part they add, when no 'part' is given</input_port>
      <input_port name="tolerance" type="double" default="0.01">how far from its slot the part may come to rest (m)</input_port>
      <input_port name="timeout_s" type="double" default="60.0">how long to wait for it (simulated s)</input_port>
      <output_port name="added" type="BT::AnyTypeAllowed">the key that receives the part they added</output_port>
    </Action>
    <Action ID="person_begins">
      <output_port name="head_start" type="BT::AnyTypeAllowed">the key that receives the letters they put down themselves</output_port>
    </Action>
    <Action ID="person_demonstrates">
      <output_port name="ordering" type="BT::AnyTypeAllowed">the key that receives the ordering's letters, in order</output_port>
    </Action>
    <Action ID="person_done">
      <input_port name="sequence" type="BT::AnyTypeAllowed">the letters in the person's workspace, in order</input_port>
      <output_port name="done" type="BT::AnyTypeAllowed">the key that receives true once their ordering is complete</output_port>
    </Action>
    <Action ID="person_return">
      <input_port name="part" type="std::string">the part they put back</input_port>
      <input_port name="tolerance" type="double" default="0.01">how far from its spot the part may come to rest (m)</input_port>
      <input_port name="timeout_s" type="double" default="60.0">how long to wait for it (simulated s)</input_port>
    </Action>
    <Action ID="person_verdict">
      <input_port name="sequence" type="BT::AnyTypeAllowed">the letters in their workspace before the fetch</input_port>
      <input_port name="letter" type="std::string">the letter of the part the robot chose to fetch</input_port>
      <input_port name="handed" type="BT::AnyTypeAllowed">the part in their hand after the fetch (null: nothing reached them)</input_port>
      <input_port name="accept_reward" type="double" default="1.0">the reward of an accepted part</input_port>
      <input_port name="reject_reward" type="double" default="-1.0">the reward of a rejected part</input_port>
      <output_port name="accepted" type="BT::AnyTypeAllowed">the key that receives true (accepted) or false (rejected)</output_port>
      <output_port name="reward" type="BT::AnyTypeAllowed">the key that receives the reward</output_port>
    </Action>
    <Action ID="pick">
      <input_port name="speed" type="double" default="0.5">speed scale of the motions, in (0, 1]</input_port>
      <output_port name="reason" type="BT::AnyTypeAllowed">the key that receives the failure reason (null on success)</output_port>
      <input_port name="part" type="std::string">the part to pick</input_port>
      <input_port name="approach" type="double" default="0.1">height of the straight-line approach above the grasp point (m)</input_port>
      <input_port name="lift" type="double" default="0.12">how high to lift the part above where it was grasped (m)</input_port>
      <output_port name="holding" type="BT::AnyTypeAllowed">the key that receives the part's name once it is held</output_port>
    </Action>
    <Action ID="pretrain">
      <input_port name="policy" type="std::string">the policy (declared under 'policies:')</input_port>
      <input_port name="steps" type="int" default="1000">pre-training steps</input_port>
      <input_port name="simulate" type="bool" default="true">first explore the demonstrated states (the simulated environment)</input_port>
    </Action>
    <Action ID="reward">
      <input_port name="value" type="double" default="0.0">the reward (a number or a {key}); unused when 'signal' is given</input_port>
      <input_port name="signal" type="BT::AnyTypeAllowed">a signal to turn into the reward through 'table' (e.g. an emotion)</input_port>
      <input_port name="table" type="BT::AnyTypeAllowed" default="json:{}">reward of each value of 'signal', e.g. {happiness: 1, anger: -1}</input_port>
      <input_port name="policies" type="BT::AnyTypeAllowed" default="json:[]">the policies to reward (empty: every policy with a decision awaiting one)</input_port>
      <input_port name="observe" type="BT::AnyTypeAllowed" default="json:{}">the observation after the decision (names to keys), for the update</input_port>
      <input_port name="final" type="bool" default="false">true: the decision ended the episode, so there is no next observation (no bootstrap)</input_port>
    </Action>
    <Action ID="workspace_state">
      <input_port name="workspace" type="std::string" default="place_primary">the person's primary workspace (the row's centre)</input_port>
      <input_port name="pitch" type="double" default="0.06">distance of two slots of the row (m)</input_port>
      <input_port name="slots" type="int" default="8">slots of the row (the longest word)</input_port>
      <input_port name="prefix" type="std::string" default="block_">a part's letter is its name without this and trailing digits</input_port>
      <input_port name="letter" type="std::string" default="">a letter to find a free part for (empty: none)</input_port>
      <output_port name="sequence" type="BT::AnyTypeAllowed">the key that receives the letters in the row, left to right</output_port>
      <output_port name="parts" type="BT::AnyTypeAllowed">the key that receives the parts in the row, left to right</output_port>
      <output_port name="next_slot" type="BT::AnyTypeAllowed">the key that receives the slot after the row's last part</output_port>
      <output_port name="free" type="BT::AnyTypeAllowed">the key that receives the letters with a part nobody holds outside the row</output_port>
      <output_port name="in_hand" type="BT::AnyTypeAllowed">the key that receives the part in the person's hand (null: none)</output_port>
      <output_port name="held" type="BT::AnyTypeAllowed">the key that receives the part in the gripper (null: none)</output_port>
      <output_port name="part" type="BT::AnyTypeAllowed">the key that receives a free part with the letter 'letter' (null: none)</output_port>
    </Action>
    <SubTree ID="fetch">
      <input_port name="letter" type="std::string" description="the letter of the part" />
      <description>The robot fetches a part with this letter from the secondary workspace and hands it over.</description>
    </SubTree>
    <SubTree ID="clear">
      <description>The person puts every part of their workspace back on its spot.</description>
    </SubTree>
    <SubTree ID="teaching">
      <input_port name="teach" type="bool" default="true" description="false: skip teaching (learn from accepts and rejects alone)" />
      <input_port name="steps" type="int" default="1000" description="pre-training steps" />
      <description>The teaching and learning phases, once per robot (a policy that was shown orderings skips them).</description>
    </SubTree>
    <SubTree ID="person_takes">
      <input_port name="part" type="std::string" description="the part in their hand" />
      <input_port name="accepted" type="bool" description="their verdict" />
      <description>The person takes the part handed to them into their workspace, or puts it back.</description>
    </SubTree>
  </TreeNodesModel>
  <hrc version="1">
description: 'The person and the robot build words of lettered wooden parts, one word per episode (a collaboration).
  Teaching phase (once per robot: a taught profile skips it): the person lays out each of their orderings
  in their primary workspace, the robot reads the sequence from the scene and adds it to its demonstrations,
  and the person puts the parts back. Learning phase: the robot pre-trains on the demonstrations while
  the person puts down the first part or few of the word they build now. Prediction-collaboration: the
  robot reads the sequence in the person''s workspace, its DQfD policy picks the next part, the robot
  picks it from the secondary workspace and hands it over; the person accepts it into their workspace
  (+1) or puts it back on its spot (-1), and the robot learns from that before the next fetch. The episode
  succeeds when the person''s word is complete.

  '
scene: lettered_blocks
participant: tlpc_01
policies:
  next_part: {kind: dqfd, max_length: 8}
</hrc>
</root>
