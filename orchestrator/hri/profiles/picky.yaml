# A scripted person (docs/participants.md, "A scripted participant") for
# trees/hand_over_until_done.yaml: they need the birdhouse parts in their own order and refuse
# any other part the robot holds out.
model: scripted
name: picky
asks_for: [roof_left, base, front_panel]   # not the robot's order: two refusals on the way
accepts: requested
emotion:
  rules:
    - {when: {right_part: false}, feel: surprise}
    - {when: {peak_tool_speed: {above: 0.5}}, feel: fear}
  otherwise: happiness
