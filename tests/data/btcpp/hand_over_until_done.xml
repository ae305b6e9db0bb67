<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="hand_over_until_done">
  <BehaviorTree ID="hand_over_until_done">
    <Sequence name="hrc_start">
      <Script name="hrc_blackboard" code="parts_left := 'json:[&quot;base&quot;,&quot;front_panel&quot;,&quot;roof_left&quot;]'; refused := 'json:[]'" />
      <Sequence name="hand_over_until_done">
        <RetryUntilSuccessful name="until_all_taken" num_attempts="9">
          <Fallback name="hrc_repeat_until">
            <Sequence name="all_taken">
              <length key="{parts_left}" count="{left}" />
              <check key="{left}" op="==" value="0" />
            </Sequence>
            <ForceFailure>
              <Sequence name="offer_next">
                <request_part parts="{parts_left}" part="{wanted}" />
                <pop key="{parts_left}" value="{part}" />
                <append key="{parts_left}" value="{part}" />
                <pick part="{part}" speed="0.6" />
                <Fallback name="give">
                  <Sequence name="taken">
                    <handover part="{part}" requested="{wanted}" speed="0.5" drop_off_distance="middle" />
                    <remove key="{parts_left}" value="{part}" />
                  </Sequence>
                  <Sequence name="refused">
                    <place part="{part}" place="start" speed="0.6" />
                    <append key="{refused}" value="{part}" />
                  </Sequence>
                </Fallback>
              </Sequence>
            </ForceFailure>
          </Fallback>
        </RetryUntilSuccessful>
        <go_home speed="0.6" />
      </Sequence>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="append">
      <output_port name="key" type="BT::AnyTypeAllowed">the key of the list</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to append (a literal or a {key})</input_port>
    </Action>
    <Condition ID="check">
      <input_port name="key" type="BT::AnyTypeAllowed">the blackboard key to look at</input_port>
      <input_port name="op" type="std::string" default="==">comparison: exists, ==, !=, &lt;, &lt;=, &gt;, &gt;=, in, not in</input_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the value to compare with (a literal or a {key})</input_port>
    </Condition>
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
    <Action ID="length">
      <input_port name="key" type="BT::AnyTypeAllowed">the key of the list</input_port>
      <output_port name="count" type="BT::AnyTypeAllowed">the key that receives the number of items</output_port>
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
    <Action ID="pop">
      <output_port name="key" type="BT::AnyTypeAllowed">the key of the list</output_port>
      <output_port name="value" type="BT::AnyTypeAllowed">the key that receives the item taken</output_port>
    </Action>
    <Action ID="remove">
      <output_port name="key" type="BT::AnyTypeAllowed">the key of the list</output_port>
      <input_port name="value" type="BT::AnyTypeAllowed">the item to remove (a literal or a {key})</input_port>
    </Action>
    <Action ID="request_part">
      <input_port name="parts" type="BT::AnyTypeAllowed">the parts they may ask for (a list or a {key})</input_port>
      <input_port name="done" type="BT::AnyTypeAllowed" default="json:[]">parts already handed over, which they do not ask for again</input_port>
      <output_port name="part" type="BT::AnyTypeAllowed">the key that receives the requested part</output_port>
      <output_port name="other" type="BT::AnyTypeAllowed">the key that receives another part still to hand over (the requested one if none)</output_port>
    </Action>
  </TreeNodesModel>
  <hrc version="1">
{description: 'The robot hands three birdhouse parts over in its own order — the front of `parts_left`
    — while the person says which part they need now and refuses any other. A refused part goes back on
    the table and stays in `parts_left`, to be offered again in a later round; only a part the person
    took leaves it. The loop runs until `parts_left` is empty, so the episode succeeds only once the person
    has every part, and fails (after 9 rounds) if they never take one. A for_each would offer each part
    once, so a refused part would never be offered again.

    ', scene: birdhouse, participant: picky}
</hrc>
</root>
