<?xml version="1.0" encoding="UTF-8"?>
<!-- As Groot2 saves a tree: no hrc marks, a SubTree model, an Action written by its ID. -->
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence name="main">
      <SubTree ID="fetch" part="ring" done="{fetched}"/>
      <Fallback>
        <check key="{fetched}" value="ring"/>
        <AlwaysFailure/>
      </Fallback>
      <Action ID="set" key="{count}" value="2"/>
      <Parallel success_count="1" failure_count="2">
        <Sleep msec="100"/>
        <running/>
      </Parallel>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="fetch">
    <RetryUntilSuccessful num_attempts="2">
      <Timeout msec="1500">
        <Sequence>
          <Sleep msec="250"/>
          <set key="{done}" value="{part}"/>
        </Sequence>
      </Timeout>
    </RetryUntilSuccessful>
  </BehaviorTree>

  <!-- Description of Node Models (used by Groot) -->
  <TreeNodesModel>
    <Condition ID="check">
      <input_port name="key"/>
      <input_port name="op" type="std::string" default="=="/>
      <input_port name="value"/>
    </Condition>
    <Action ID="running"/>
    <Action ID="set">
      <output_port name="key"/>
      <input_port name="value"/>
    </Action>
    <SubTree ID="fetch">
      <input_port name="part" type="std::string" description="the part to fetch"/>
      <output_port name="done" description="where the part fetched is written"/>
      <description>Fetch a part, twice at most.</description>
    </SubTree>
  </TreeNodesModel>
</root>
