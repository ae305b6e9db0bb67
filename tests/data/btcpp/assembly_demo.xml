<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="assembly_demo">
  <BehaviorTree ID="assembly_demo">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="parts := 'json:[&quot;base&quot;,&quot;tray&quot;,&quot;ring&quot;]'" />
      <Parallel name="assembly" success_count="2" failure_count="1">
        <Sequence name="person">
          <Sleep msec="500" />
          <set key="{person_ready}" value="true" />
        </Sequence>
        <Sequence name="robot">
          <for_each items="{parts}" as="{part}">
            <SubTree ID="fetch_part" part="{part}" ready="{person_ready}" handed_over="{last_part}" />
          </for_each>
          <Fallback name="confirm">
            <check key="{last_part}" value="ring" />
            <always_failure reason="wrong_last_part" />
          </Fallback>
        </Sequence>
      </Parallel>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="fetch_part">
    <Timeout msec="3000">
      <Sequence>
        <Sleep name="pick" msec="400" />
        <RetryUntilSuccessful num_attempts="2">
          <Sequence name="handover">
            <wait_for key="{ready}" op="==" value="true" />
            <Sleep msec="300" />
          </Sequence>
        </RetryUntilSuccessful>
        <set key="{handed_over}" value="{part}" />
      </Sequence>
    </Timeout>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="always_failure">
      <input_port name="reason" type="std::string" default="failed">the failure reason to report</input_port>
    </Action>
    <Condition ID="check">
      <input_port name="key" type="BT::AnyTypeAllowed">the blackboard key to look at</input_port>
      <input_port name="op" type="std::string" default="==">comparison: exists, ==, !=, &lt;, &lt;=, &gt;, &gt;=, in, not in</input_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to compare with (a literal or a {key})</input_port>
    </Condition>
    <Decorator ID="for_each">
      <input_port name="items" type="BT::AnyTypeAllowed">the list to go through (a literal list or a {key})</input_port>
      <output_port name="as" type="BT::AnyTypeAllowed">the key each item is written to while the child runs for it</output_port>
      <output_port name="index" type="BT::AnyTypeAllowed">the key the item's 0-based position is written to</output_port>
    </Decorator>
    <Action ID="set">
      <output_port name="key" type="BT::AnyTypeAllowed">the key to write</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to write (a literal or a {key} to copy)</input_port>
    </Action>
    <Action ID="wait_for">
      <input_port name="key" type="BT::AnyTypeAllowed">the blackboard key to look at</input_port>
      <input_port name="op" type="std::string" default="exists">comparison: exists, ==, !=, &lt;, &lt;=, &gt;, &gt;=, in, not in</input_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to compare with (a literal or a {key})</input_port>
    </Action>
    <SubTree ID="fetch_part">
      <input_port name="part" type="std::string" description="the part to fetch" />
      <input_port name="ready" description="the key that says the person is ready to take a part" />
      <output_port name="handed_over" description="the key that receives the part once handed over" />
      <description>Fetch one part and hand it over; give up on it after 3 simulated seconds.</description>
    </SubTree>
  </TreeNodesModel>
  <hrc version="1">
description: 'The robot fetches three parts in turn and hands each over once the person is ready. The
  person is stood in for by a parallel branch that becomes ready after half a second; waits stand in for
  the motions that the skill library adds. Shows blackboard values, a subtree with ports, for_each, parallel,
  retry, timeout, a selector as a fallback and checks.

  '
blackboard: {person_ready: null, last_part: null}
</hrc>
</root>
